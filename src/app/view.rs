//! The worm view: terrain, mass points and spikes, links as actuators, the
//! resting/sliding mode at a glance, the centre of mass, and the theory's
//! ghost worm beside the simulated one. Drawn with gizmos in the scene's
//! length units; the camera follows the worm, zooms and pans.

use bevy::camera::ScalingMode;
use bevy::input::mouse::{AccumulatedMouseMotion, AccumulatedMouseScroll};
use bevy::prelude::*;
use bevy_egui::input::egui_wants_any_pointer_input;

use super::AppState;
use crate::plugin::Simulation;

/// Colours: resting points, sliding points, links (contracted → extended), ghost.
const RESTING: Color = Color::srgb(0.30, 0.85, 0.45);
const SLIDING: Color = Color::srgb(1.00, 0.60, 0.15);
const SHORT: Color = Color::srgb(0.35, 0.55, 1.00);
const LONG: Color = Color::srgb(1.00, 0.35, 0.35);
const GHOST: Color = Color::srgba(0.85, 0.85, 0.95, 0.45);
const GROUND: Color = Color::srgb(0.55, 0.50, 0.42);
/// Patches under the ground line: ice (no grip), friction laws, viscous ground.
const ICE: Color = Color::srgb(0.55, 0.85, 1.00);
const FRICTION: Color = Color::srgb(0.90, 0.75, 0.35);
const VISCOUS: Color = Color::srgb(0.35, 0.75, 0.70);

/// Height of the theory's ghost worm above the simulated one, in rest lengths.
const GHOST_LIFT: f32 = 0.45;
/// Vertical distance between the lanes of several worms, in rest lengths.
const LANE: f32 = 1.2;
/// Window width in rest lengths at zoom 1.
const VIEW_WIDTH: f32 = 11.0;
/// The panels' sizes in logical pixels (see `panel` and `plots`): the camera
/// centres the worm in the part of the window they leave free.
pub const SIDE_PANEL: f32 = 330.0;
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

fn spawn_camera(mut commands: Commands, sim: Res<Simulation>) {
    let l0 = sim
        .0
        .world
        .worms
        .iter()
        .map(|w| w.rest_length)
        .fold(0.0, f64::max) as f32;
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
    sim: Res<Simulation>,
    mut camera: Single<(&mut Transform, &Projection), With<WorldCamera>>,
    window: Single<&Window>,
) {
    if !state.follow || sim.0.theories.is_empty() {
        return;
    }
    let (camera, projection) = &mut *camera;
    let Projection::Orthographic(ortho) = projection else {
        return;
    };
    let per_pixel = world_per_pixel(ortho, window.width());
    let m = sim.0.world.measure(0);
    let l0 = sim.0.world.worms[0].rest_length as f32;
    let worm = to_view(m.centre_of_mass() as f32, 0.3 * l0, inclination(&sim));
    let target = worm + Vec2::new(0.5 * SIDE_PANEL, -0.5 * BOTTOM_PANEL) * per_pixel;
    camera.translation.x += 0.2 * (target.x - camera.translation.x);
    camera.translation.y += 0.2 * (target.y - camera.translation.y);
}

fn inclination(sim: &Simulation) -> f32 {
    sim.0.scene.terrain.shape.inclination() as f32
}

/// Simulation frame (x along the ground, y up from it) to the view, tilted by the slope.
fn to_view(x: f32, y: f32, beta: f32) -> Vec2 {
    Vec2::from_angle(beta).rotate(Vec2::new(x, y))
}

fn draw(sim: Res<Simulation>, camera: Single<&Transform, With<WorldCamera>>, mut gizmos: Gizmos) {
    let session = &sim.0;
    let beta = inclination(&sim);
    let centre = Vec2::from_angle(-beta)
        .rotate(camera.translation.truncate())
        .x;
    for (w, worm) in session.world.worms.iter().enumerate() {
        let l0 = worm.rest_length as f32;
        let lane = -(w as f32) * LANE * l0;
        let ground = |x: f32| to_view(x, lane, beta);
        gizmos.line_2d(
            ground(centre - 100.0 * l0),
            ground(centre + 100.0 * l0),
            GROUND,
        );
        draw_patches(
            &mut gizmos,
            &session.scene.terrain.patches,
            (lane, beta),
            l0,
        );
        // Ground hatching moves with the ground, so motion is visible when the camera follows.
        let first = ((centre - 20.0 * l0) / (0.5 * l0)).floor() as i32;
        for k in first..first + 80 {
            let x = k as f32 * 0.5 * l0;
            gizmos.line_2d(
                ground(x),
                to_view(x - 0.12 * l0, lane - 0.12 * l0, beta),
                GROUND,
            );
        }
        let m = session.world.measure(w);
        let height = worm.support_height as f32 + lane;
        let rest_speed = session.tracks[w].setup().rest_speed;
        let spiked = &session.tracks[w].setup().spiked;
        let radius = 0.07 * l0;
        for pair in m.positions.windows(2) {
            let (a, b) = (pair[0] as f32, pair[1] as f32);
            // Blue when contracted, red when extended (±10 % of l0 spans the scale).
            let stretch = ((a - b) / l0 - 1.0) * 5.0;
            let color = SHORT.mix(&LONG, (0.5 + stretch).clamp(0.0, 1.0));
            draw_actuator(
                &mut gizmos,
                to_view(b, height, beta),
                to_view(a, height, beta),
                radius,
                color,
            );
        }
        for (i, &x) in m.positions.iter().enumerate() {
            let x = x as f32;
            let resting = spiked[i] && m.velocities[i].abs() < rest_speed;
            let color = if resting { RESTING } else { SLIDING };
            gizmos.circle_2d(to_view(x, height, beta), radius, color);
            if spiked[i] {
                // The spike: a barb pointing backward, which is the way it digs in.
                let tip = to_view(x - 0.12 * l0, lane, beta);
                gizmos.line_2d(to_view(x, height - radius, beta), tip, color);
                gizmos.line_2d(tip, to_view(x + 0.02 * l0, lane, beta), color);
            }
        }
        let com = m.centre_of_mass() as f32;
        gizmos.cross_2d(
            Isometry2d::from_translation(to_view(com, height, beta)),
            0.15 * l0,
            Color::WHITE,
        );
        // The theory's ghost worm, lifted above the simulated one.
        let ghost = session.theories[w].positions();
        let lift = height + GHOST_LIFT * l0;
        gizmos.linestrip_2d(ghost.iter().map(|&x| to_view(x as f32, lift, beta)), GHOST);
        for &x in &ghost {
            gizmos.circle_2d(to_view(x as f32, lift, beta), 0.6 * radius, GHOST);
        }
        let ghost_com = ghost.iter().sum::<f64>() as f32 / ghost.len() as f32;
        gizmos.cross_2d(
            Isometry2d::from_translation(to_view(ghost_com, lift, beta)),
            0.1 * l0,
            GHOST,
        );
    }
}

/// Each friction patch as a coloured band just under the ground line, by
/// its law (ideal spikes, the default ground, get none).
fn draw_patches(
    gizmos: &mut Gizmos,
    patches: &[crate::scene::PatchSpec],
    (lane, beta): (f32, f32),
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
            gizmos.line_2d(to_view(from, y, beta), to_view(to, y, beta), color);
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
