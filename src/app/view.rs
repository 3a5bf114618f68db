//! The worm view: terrain, mass points and spikes, links as actuators, the
//! resting/sliding mode at a glance, the centre of mass, and the theory's
//! ghost worm beside the simulated one. A worm driven by a strain wave is
//! drawn as one continuous body instead, each cell shaded by its strain and
//! as thick as its area requires, so the wave is seen running through it.
//! Drawn with gizmos in the scene's length units; the camera follows the
//! worm, zooms and pans.

use bevy::camera::ScalingMode;
use bevy::input::mouse::{AccumulatedMouseMotion, AccumulatedMouseScroll};
use bevy::prelude::*;
use bevy_egui::input::egui_wants_any_pointer_input;

use super::AppState;
use crate::picture::{Colour, Foot, Pen, V2, VIEW_WIDTH, ViewGround, WormLook, view_unit};
use crate::plugin::{AlongGround, Point, PointMode, Simulation, TheoryPoint, Worm, WormMotion};

/// How far the ground is drawn either side of the view's centre, in rest
/// lengths: the view zoomed out three times.
const GROUND_REACH: f32 = 30.0;
/// The panels' sizes in logical pixels (see `panel` and `plots`): the camera
/// centres the worm in the part of the window they leave free.
pub const SIDE_PANEL: f32 = 330.0;
/// Height of the plot panel, logical pixels.
pub const BOTTOM_PANEL: f32 = 250.0;

/// The world camera and the drawing.
pub struct ViewPlugin;

impl Plugin for ViewPlugin {
    fn build(&self, app: &mut App) {
        app.add_systems(Startup, spawn_camera).add_systems(
            Update,
            (
                zoom_and_pan.run_if(not(egui_wants_any_pointer_input)),
                follow,
                draw,
            )
                .chain(),
        );
    }
}

#[derive(Component)]
struct WorldCamera;

fn spawn_camera(mut commands: Commands, state: Res<AppState>) {
    let l0 = state
        .scene
        .worms
        .iter()
        .map(|spec| view_unit(&spec.gait(), spec.rest_length))
        .fold(0.0, f32::max);
    // About 11 rest lengths across the window: a 7-point worm and room to move.
    let projection = OrthographicProjection {
        scaling_mode: ScalingMode::FixedHorizontal {
            viewport_width: VIEW_WIDTH * l0,
        },
        ..OrthographicProjection::default_2d()
    };
    commands.spawn((Camera2d, Projection::Orthographic(projection), WorldCamera));
}

fn zoom_and_pan(
    scroll: Res<AccumulatedMouseScroll>,
    motion: Res<AccumulatedMouseMotion>,
    buttons: Res<ButtonInput<MouseButton>>,
    mut state: ResMut<AppState>,
    mut camera: Single<(&mut Transform, &mut Projection), With<WorldCamera>>,
    window: Single<&Window>,
) {
    let (transform, projection) = &mut *camera;
    let Projection::Orthographic(ortho) = &mut **projection else {
        return;
    };
    if scroll.delta.y != 0.0 {
        ortho.scale = (ortho.scale * (-0.1 * scroll.delta.y).exp()).clamp(0.02, 50.0);
    }
    if buttons.pressed(MouseButton::Right) || buttons.pressed(MouseButton::Middle) {
        let per_pixel = world_per_pixel(ortho, window.width());
        transform.translation.x -= motion.delta.x * per_pixel;
        transform.translation.y += motion.delta.y * per_pixel;
        if motion.delta != Vec2::ZERO {
            state.follow = false;
        }
    }
}

/// World units per logical pixel of the window.
fn world_per_pixel(ortho: &OrthographicProjection, window_width: f32) -> f32 {
    ortho.scale * ortho.area.width() / window_width.max(1.0)
}

/// The camera keeps the first worm's centre of mass in the middle of the
/// region the panels leave free.
fn follow(
    state: Res<AppState>,
    worms: Query<(&Worm, &WormMotion)>,
    mut camera: Single<(&mut Transform, &Projection), With<WorldCamera>>,
    window: Single<&Window>,
) {
    let Some((worm, motion)) = worms.iter().find(|(worm, _)| worm.index() == 0) else {
        return;
    };
    if !state.follow {
        return;
    }
    let (camera, projection) = &mut *camera;
    let Projection::Orthographic(ortho) = projection else {
        return;
    };
    let per_pixel = world_per_pixel(ortho, window.width());
    let l0 = view_unit(worm.gait(), worm.rest_length());
    let target =
        to_vec2(ViewGround::of(&state.scene.terrain).at(motion.centre_of_mass as f32, 0.3 * l0))
            + Vec2::new(0.5 * SIDE_PANEL, -0.5 * BOTTOM_PANEL) * per_pixel;
    camera.translation.x += 0.2 * (target.x - camera.translation.x);
    camera.translation.y += 0.2 * (target.y - camera.translation.y);
}

/// One point as the plugin wrote it back.
type PointView<'a> = (&'a Point, &'a AlongGround, &'a PointMode, &'a TheoryPoint);

fn draw(
    state: Res<AppState>,
    worms: Query<(&Worm, &Children)>,
    points: Query<PointView>,
    camera: Single<&Transform, With<WorldCamera>>,
    sim: Single<&Simulation>,
    mut gizmos: Gizmos,
) {
    let ground = ViewGround::of(&state.scene.terrain);
    let centre = ground.along(to_v2(camera.translation.truncate()));
    for (worm, children) in &worms {
        let mut worm_points: Vec<_> = points.iter_many(children).collect();
        worm_points.sort_by_key(|(p, ..)| p.index());
        let positions: Vec<f64> = worm_points.iter().map(|(_, p, ..)| p.s).collect();
        let theory: Vec<f64> = worm_points.iter().map(|(.., t)| t.x).collect();
        let feet: Vec<Foot> = worm_points
            .iter()
            .map(|(_, _, m, _)| Foot::from(**m))
            .collect();
        let log = sim
            .session()
            .controls
            .get(worm.index())
            .and_then(|c| c.cycles());
        let look = WormLook {
            index: worm.index(),
            gait: worm.gait(),
            rest_length: worm.rest_length(),
            positions: &positions,
            feet: &feet,
            height: worm_points.first().map_or(0.0, |(_, p, ..)| p.height),
            theory: &theory,
            cycles: log.map_or(&[], |log| &log.cycles),
        };
        look.draw(
            &mut GizmoPen(&mut gizmos),
            &ground,
            &state.scene.terrain.patches,
            (centre, GROUND_REACH),
        );
    }
}

/// The drawing stroked with the app's gizmos.
struct GizmoPen<'a, 'w, 's>(&'a mut Gizmos<'w, 's>);

impl Pen for GizmoPen<'_, '_, '_> {
    fn line(&mut self, from: V2, to: V2, colour: Colour) {
        self.0.line_2d(to_vec2(from), to_vec2(to), to_color(colour));
    }

    fn circle(&mut self, centre: V2, radius: f32, colour: Colour) {
        self.0.circle_2d(to_vec2(centre), radius, to_color(colour));
    }

    fn strip(&mut self, points: impl IntoIterator<Item = V2>, colour: Colour) {
        self.0
            .linestrip_2d(points.into_iter().map(to_vec2), to_color(colour));
    }
}

fn to_vec2(v: V2) -> Vec2 {
    Vec2::new(v.x, v.y)
}

fn to_v2(v: Vec2) -> V2 {
    V2::new(v.x, v.y)
}

/// The picture's colours as Bevy's.
pub fn to_color(colour: Colour) -> Color {
    let [r, g, b, a] = colour.rgba;
    Color::srgba(r, g, b, a)
}
