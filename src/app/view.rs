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

use std::sync::Arc;

use super::AppState;
use crate::control::CycleLog;
use crate::gait::Gait;
use crate::plugin::{AlongGround, Point, PointMode, Simulation, TheoryPoint, Worm, WormMotion};
use crate::terrain::Profile;

/// Colours: resting points, sliding points, links (contracted → extended), ghost.
const RESTING: Color = Color::srgb(0.30, 0.85, 0.45);
const SLIDING: Color = Color::srgb(1.00, 0.60, 0.15);
const SHORT: Color = Color::srgb(0.35, 0.55, 1.00);
const LONG: Color = Color::srgb(1.00, 0.35, 0.35);
/// A relaxed cell of a continuous body.
const RELAXED: Color = Color::srgb(0.62, 0.60, 0.64);
const GHOST: Color = Color::srgba(0.85, 0.85, 0.95, 0.45);
const GROUND: Color = Color::srgb(0.55, 0.50, 0.42);
/// Patches under the ground line: ice (no grip), friction laws, viscous ground.
const ICE: Color = Color::srgb(0.55, 0.85, 1.00);
const FRICTION: Color = Color::srgb(0.90, 0.75, 0.35);
const VISCOUS: Color = Color::srgb(0.35, 0.75, 0.70);
/// A controller's marks on the ground: cycle starts and gear shifts,
/// brakes, throttling (the panel's colours).
const GROUND_MARK: Color = Color::srgb(0.80, 0.80, 0.80);
const BRAKE_MARK: Color = Color::srgb(0.47, 0.70, 1.00);
const THROTTLE_MARK: Color = Color::srgb(1.00, 0.75, 0.24);

/// Ground samples drawn on either side of the view's centre, a tenth of l0 apart.
const GROUND_SAMPLES: i32 = 300;
/// Height of the theory's ghost worm above the simulated one, in rest lengths.
const GHOST_LIFT: f32 = 0.45;
/// Vertical distance between the lanes of several worms, in rest lengths.
const LANE: f32 = 1.2;
/// Window width in rest lengths at zoom 1.
const VIEW_WIDTH: f32 = 11.0;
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
    let Some((worm, motion)) = worms.iter().find(|(worm, _)| worm.index == 0) else {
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
    let l0 = view_unit(&worm.gait, worm.rest_length);
    let target = ViewGround::of(&state).at(motion.centre_of_mass as f32, 0.3 * l0)
        + Vec2::new(0.5 * SIDE_PANEL, -0.5 * BOTTOM_PANEL) * per_pixel;
    camera.translation.x += 0.2 * (target.x - camera.translation.x);
    camera.translation.y += 0.2 * (target.y - camera.translation.y);
}

/// The length the drawing scales with: a link's rest length, or for a
/// strain-wave worm of many cells a seventh of its body, so that any body
/// fills the view as a seven-point worm does.
fn view_unit(gait: &Gait, rest_length: f64) -> f32 {
    match gait {
        Gait::Soliton(wave) => (wave.body_length() / 7.0) as f32,
        _ => rest_length as f32,
    }
}

/// The terrain as the drawing sees it: positions along the ground (x on a
/// straight terrain, arc length s on a curve) and heights above it, mapped
/// into the view.
#[derive(Clone)]
enum ViewGround {
    /// A straight terrain, tilted by its inclination.
    Line(f32),
    /// A curved terrain: s and the height along its normal.
    Curve(Arc<Profile>),
}

impl ViewGround {
    fn of(state: &AppState) -> Self {
        let terrain = &state.scene.terrain;
        match terrain.shape.straight_inclination() {
            Some(beta) => ViewGround::Line(beta as f32),
            None => ViewGround::Curve(terrain.profile()),
        }
    }

    /// The view point `y` above the ground at `x` along it.
    fn at(&self, x: f32, y: f32) -> Vec2 {
        match self {
            ViewGround::Line(beta) => Vec2::from_angle(*beta).rotate(Vec2::new(x, y)),
            ViewGround::Curve(profile) => {
                let place = profile.at(x as f64);
                let [nx, ny] = place.normal();
                Vec2::new(
                    (place.x + y as f64 * nx) as f32,
                    (place.y + y as f64 * ny) as f32,
                )
            }
        }
    }

    /// The position along the ground under a view point.
    fn along(&self, point: Vec2) -> f32 {
        match self {
            ViewGround::Line(beta) => Vec2::from_angle(-*beta).rotate(point).x,
            ViewGround::Curve(profile) => profile.foot([point.x as f64, point.y as f64]) as f32,
        }
    }
}

/// One point as the plugin wrote it back.
type PointView<'a> = (&'a Point, &'a AlongGround, &'a PointMode, &'a TheoryPoint);

fn draw(
    state: Res<AppState>,
    worms: Query<(&Worm, &WormMotion, &Children)>,
    points: Query<PointView>,
    camera: Single<&Transform, With<WorldCamera>>,
    sim: Single<&Simulation>,
    mut gizmos: Gizmos,
) {
    let ground = ViewGround::of(&state);
    let centre = ground.along(camera.translation.truncate());
    for (worm, motion, children) in &worms {
        let mut worm_points: Vec<_> = points.iter_many(children).collect();
        worm_points.sort_by_key(|(p, ..)| p.index);
        let x: Vec<f64> = worm_points.iter().map(|(_, p, ..)| p.s).collect();
        let l0 = view_unit(&worm.gait, worm.rest_length);
        let lane = -(worm.index as f32) * LANE * l0;
        draw_ground(
            &mut gizmos,
            &state.scene.terrain.patches,
            (lane, &ground),
            (centre, l0),
        );
        if let Some(log) = sim
            .session()
            .controls
            .get(worm.index)
            .and_then(|c| c.cycles())
        {
            draw_cycles(&mut gizmos, log, (lane, &ground), l0);
        }
        let height = worm_points
            .first()
            .map_or(0.0, |(_, p, ..)| p.height as f32)
            + lane;
        let cell = worm.rest_length as f32;
        let radius = 0.07 * l0.min(3.0 * cell);
        let body = Body {
            height,
            lane,
            ground: ground.clone(),
            l0,
            cell,
        };
        let resting = |i: usize| *worm_points[i].2 == PointMode::Resting;
        match worm.gait.as_ref() {
            Gait::Soliton(wave) => body.continuous(&mut gizmos, &x, wave.amplitude),
            _ => body.actuators(&mut gizmos, &x, radius, &resting),
        }
        for (i, (_, p, mode, _)) in worm_points.iter().enumerate() {
            if **mode != PointMode::Free {
                body.spike(&mut gizmos, p.s as f32, radius, resting(i));
            }
        }
        gizmos.cross_2d(
            Isometry2d::from_translation(ground.at(motion.centre_of_mass as f32, height)),
            0.15 * l0,
            Color::WHITE,
        );
        let ghost: Vec<f64> = worm_points.iter().map(|(.., theory)| theory.x).collect();
        draw_ghost(
            &mut gizmos,
            &ghost,
            height + GHOST_LIFT * l0,
            (&ground, l0, radius),
        );
    }
}

/// The ground line (the terrain's curve), its patches, and a hatching that
/// moves with the ground, so motion is visible when the camera follows.
fn draw_ground(
    gizmos: &mut Gizmos,
    patches: &[crate::scene::PatchSpec],
    (lane, view): (f32, &ViewGround),
    (centre, l0): (f32, f32),
) {
    let ground = |x: f32| view.at(x, lane);
    // Sampled every tenth of l0, so that a curve is drawn as it bends.
    let samples = (-GROUND_SAMPLES..=GROUND_SAMPLES).map(|k| ground(centre + 0.1 * l0 * k as f32));
    gizmos.linestrip_2d(samples, GROUND);
    draw_patches(gizmos, patches, (lane, view), l0);
    let first = ((centre - 20.0 * l0) / (0.5 * l0)).floor() as i32;
    for k in first..first + 80 {
        let x = k as f32 * 0.5 * l0;
        gizmos.line_2d(ground(x), view.at(x - 0.12 * l0, lane - 0.12 * l0), GROUND);
    }
}

/// A controller's cycles on the ground, as the book's figures mark them:
/// a circle where a cycle starts, a cross where the gear shifts, a tick
/// down where it brakes and up where it is throttled.
fn draw_cycles(gizmos: &mut Gizmos, log: &CycleLog, (lane, view): (f32, &ViewGround), l0: f32) {
    let mut gear = None;
    for cycle in &log.cycles {
        let s = cycle.s as f32;
        let on_ground = view.at(s, lane);
        gizmos.circle_2d(
            Isometry2d::from_translation(on_ground),
            0.05 * l0,
            GROUND_MARK,
        );
        if gear.is_some_and(|a| a != cycle.resting) {
            gizmos.cross_2d(
                Isometry2d::from_translation(on_ground),
                0.12 * l0,
                GROUND_MARK,
            );
        }
        gear = Some(cycle.resting);
        if cycle.brake > 0.0 {
            gizmos.line_2d(on_ground, view.at(s, lane - 0.35 * l0), BRAKE_MARK);
        }
        if cycle.throttle.is_some() {
            gizmos.line_2d(on_ground, view.at(s, lane + 0.35 * l0), THROTTLE_MARK);
        }
    }
}

/// The theory's ghost worm, lifted above the simulated one.
fn draw_ghost(
    gizmos: &mut Gizmos,
    ghost: &[f64],
    lift: f32,
    (view, l0, radius): (&ViewGround, f32, f32),
) {
    gizmos.linestrip_2d(ghost.iter().map(|&x| view.at(x as f32, lift)), GHOST);
    for &x in ghost {
        gizmos.circle_2d(view.at(x as f32, lift), 0.6 * radius, GHOST);
    }
    let ghost_com = ghost.iter().sum::<f64>() as f32 / ghost.len() as f32;
    gizmos.cross_2d(
        Isometry2d::from_translation(view.at(ghost_com, lift)),
        0.1 * l0,
        GHOST,
    );
}

/// Where one worm is drawn: its support height and lane, the terrain, the
/// drawing's length unit and the worm's rest length.
struct Body {
    height: f32,
    lane: f32,
    ground: ViewGround,
    l0: f32,
    cell: f32,
}

impl Body {
    fn at(&self, x: f32, y: f32) -> Vec2 {
        self.ground.at(x, y)
    }

    /// Points as circles (green resting, orange sliding) and links as actuators.
    fn actuators(
        &self,
        gizmos: &mut Gizmos,
        x: &[f64],
        radius: f32,
        resting: &dyn Fn(usize) -> bool,
    ) {
        for pair in x.windows(2) {
            let (a, b) = (pair[0] as f32, pair[1] as f32);
            // Blue when contracted, red when extended (±10 % of l0 spans the scale).
            let stretch = ((a - b) / self.l0 - 1.0) * 5.0;
            let color = SHORT.mix(&LONG, (0.5 + stretch).clamp(0.0, 1.0));
            let (rear, front) = (self.at(b, self.height), self.at(a, self.height));
            draw_actuator(gizmos, rear, front, radius, color);
        }
        for (i, &x) in x.iter().enumerate() {
            let color = if resting(i) { RESTING } else { SLIDING };
            gizmos.circle_2d(self.at(x as f32, self.height), radius, color);
        }
    }

    /// The body as one band: cell i spans the midpoints to its neighbours
    /// (half a link beyond the end centres), its strain ε = length/r − 1
    /// colours it from blue (contracted by |ε̂|) to red (extended by |ε̂|),
    /// and its thickness is inversely proportional to its length: a cell
    /// keeps its area, as a fluid-filled segment keeps its volume.
    fn continuous(&self, gizmos: &mut Gizmos, x: &[f64], amplitude: f64) {
        let x: Vec<f32> = x.iter().map(|&x| x as f32).collect();
        let n = x.len();
        let edge = |i: usize| match i {
            0 => x[0] + 0.5 * (x[0] - x[1]),
            _ if i == n => x[n - 1] - 0.5 * (x[n - 2] - x[n - 1]),
            _ => 0.5 * (x[i - 1] + x[i]),
        };
        let thickness = 0.25 * self.l0;
        let scale = amplitude.abs().max(1e-3) as f32;
        let (mut top, mut bottom) = (Vec::with_capacity(n + 1), Vec::with_capacity(n + 1));
        for i in 0..n {
            let (front, rear) = (edge(i), edge(i + 1));
            let length = (front - rear).max(1e-6 * self.cell);
            let strain = length / self.cell - 1.0;
            let color = strain_color((strain / scale).clamp(-1.0, 1.0));
            let half = 0.5 * thickness * self.cell / length;
            let (y0, y1) = (
                self.height + 0.2 * thickness - half,
                self.height + 0.2 * thickness + half,
            );
            // Fill the cell with vertical strokes: three, or more for long cells.
            let strokes = 3.max((40.0 * length / self.l0) as usize);
            for k in 0..=strokes {
                let xs = rear + (front - rear) * k as f32 / strokes as f32;
                gizmos.line_2d(self.at(xs, y0), self.at(xs, y1), color);
            }
            top.push(self.at(front, y1));
            bottom.push(self.at(front, y0));
            if i + 1 == n {
                top.push(self.at(rear, y1));
                bottom.push(self.at(rear, y0));
            }
        }
        gizmos.linestrip_2d(top, Color::WHITE);
        gizmos.linestrip_2d(bottom, Color::WHITE);
    }

    /// A spike: a barb pointing backward, the way it digs in, green while it rests.
    fn spike(&self, gizmos: &mut Gizmos, x: f32, radius: f32, resting: bool) {
        let color = if resting { RESTING } else { SLIDING };
        let size = self.l0.min(3.0 * self.cell);
        let tip = self.at(x - 0.12 * size, self.lane);
        gizmos.line_2d(self.at(x, self.height - radius), tip, color);
        gizmos.line_2d(tip, self.at(x + 0.02 * size, self.lane), color);
    }
}

/// Blue at full contraction (−1), grey at rest (0), red at full extension (+1).
fn strain_color(relative: f32) -> Color {
    if relative < 0.0 {
        RELAXED.mix(&SHORT, -relative)
    } else {
        RELAXED.mix(&LONG, relative)
    }
}

/// Each friction patch as a coloured band just under the ground line, by
/// its law (ideal spikes, the default ground, get none).
fn draw_patches(
    gizmos: &mut Gizmos,
    patches: &[crate::scene::PatchSpec],
    (lane, view): (f32, &ViewGround),
    l0: f32,
) {
    use crate::scene::GroundLaw;
    for patch in patches {
        let color = match patch.ground {
            GroundLaw::Spikes => continue,
            GroundLaw::Frictionless => ICE,
            GroundLaw::Viscous { .. } => VISCOUS,
            _ => FRICTION,
        };
        let (from, to) = (patch.from as f32, patch.to as f32);
        for k in 1..=4 {
            let y = lane - 0.03 * k as f32 * l0;
            gizmos.line_2d(view.at(from, y), view.at(to, y), color);
        }
    }
}

/// A link drawn as an actuator: rods from both points and a sleeve whose
/// overlap shows the length change.
fn draw_actuator(gizmos: &mut Gizmos, rear: Vec2, front: Vec2, radius: f32, color: Color) {
    let along = (front - rear).normalize_or_zero();
    let across = along.perp() * radius * 0.6;
    let (a, b) = (rear + along * radius, front - along * radius);
    let mid = 0.5 * (a + b);
    let sleeve = 0.25 * (b - a).length();
    gizmos.line_2d(a, b, color);
    let (s0, s1) = (mid - along * sleeve, mid + along * sleeve);
    gizmos.linestrip_2d(
        [
            s0 + across,
            s1 + across,
            s1 - across,
            s0 - across,
            s0 + across,
        ],
        color,
    );
}
