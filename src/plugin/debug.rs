//! Worms drawn with gizmos in your own windowed app (feature `debug-draw`):
//! `app.add_plugins(VermisDebugPlugin)` draws every simulation's terrain,
//! each worm's links and points coloured by mode (resting green, sliding
//! orange, free grey), and the theory's worm as a ghost above it: the
//! same points at the theory's arc lengths, so where the two part is where
//! simulation and theory disagree. Everything is drawn where the points'
//! `GlobalTransform`s are, so a simulation entity's own `Transform` moves
//! its picture.

use bevy::prelude::*;
use bevy::transform::TransformSystems;

use super::Simulation;
use super::entities::{AlongGround, Point, PointMode, TheoryPoint, Worm};
use crate::terrain::Profile;

/// Draws every simulation with gizmos, after the transforms are propagated.
pub struct VermisDebugPlugin;

impl Plugin for VermisDebugPlugin {
    fn build(&self, app: &mut App) {
        app.init_resource::<DebugDraw>().add_systems(
            PostUpdate,
            draw_simulations.after(TransformSystems::Propagate),
        );
    }
}

/// What [`VermisDebugPlugin`] draws; change the resource to turn parts off.
#[derive(Resource, Clone, Debug, PartialEq)]
pub struct DebugDraw {
    /// The terrain under the worms.
    pub terrain: bool,
    /// The theory's worm as a ghost.
    pub ghost: bool,
    /// Colour of resting points (in K, at rest).
    pub resting: Color,
    /// Colour of sliding points.
    pub sliding: Color,
    /// Colour of points outside K.
    pub free: Color,
}

impl Default for DebugDraw {
    fn default() -> Self {
        Self {
            terrain: true,
            ghost: true,
            resting: Color::srgb(0.35, 0.85, 0.45),
            sliding: Color::srgb(1.0, 0.6, 0.15),
            free: Color::srgb(0.6, 0.65, 0.75),
        }
    }
}

const LINK: Color = Color::srgb(0.8, 0.8, 0.85);
const GHOST: Color = Color::srgba(1.0, 1.0, 1.0, 0.45);
const TERRAIN: Color = Color::srgb(0.55, 0.5, 0.42);
/// Ground drawn beyond a worm's ends, in rest lengths.
const TERRAIN_MARGIN: f64 = 4.0;
/// The ghost's lift above the worm, in rest lengths.
const GHOST_LIFT: f64 = 0.6;

type DrawnPoint<'a> = (
    &'a Point,
    &'a GlobalTransform,
    &'a PointMode,
    &'a AlongGround,
    &'a TheoryPoint,
);

fn draw_simulations(
    config: Res<DebugDraw>,
    sims: Query<(&Simulation, &GlobalTransform)>,
    worms: Query<(&Worm, &Children)>,
    points: Query<DrawnPoint>,
    mut gizmos: Gizmos,
) {
    for (worm, children) in &worms {
        let Ok((sim, origin)) = sims.get(worm.simulation()) else {
            continue;
        };
        let mut drawn: Vec<DrawnPoint> = points.iter_many(children).collect();
        drawn.sort_by_key(|(p, ..)| p.index());
        let l0 = worm.rest_length();
        let radius = (0.08 * l0) as f32;
        let centres: Vec<Vec2> = drawn
            .iter()
            .map(|(_, g, ..)| g.translation().truncate())
            .collect();
        gizmos.linestrip_2d(centres.iter().copied(), LINK);
        for ((_, _, mode, ..), centre) in drawn.iter().zip(&centres) {
            let colour = match mode {
                PointMode::Resting => config.resting,
                PointMode::Sliding => config.sliding,
                PointMode::Free => config.free,
            };
            gizmos.circle_2d(Isometry2d::from_translation(*centre), radius, colour);
        }
        let profile = sim.session().scene.terrain.profile();
        let place = |s: f64, height: f64| on_profile(&profile, origin, s, height);
        if config.ghost {
            let ghost: Vec<Vec2> = (drawn.iter())
                .map(|(.., along, theory)| place(theory.x, along.height + GHOST_LIFT * l0))
                .collect();
            gizmos.linestrip_2d(ghost.iter().copied(), GHOST);
            for point in ghost {
                gizmos.circle_2d(Isometry2d::from_translation(point), 0.5 * radius, GHOST);
            }
        }
        if config.terrain {
            let arcs = drawn.iter().map(|(.., along, _)| along.s);
            let (lo, hi) = arcs.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), s| {
                (lo.min(s), hi.max(s))
            });
            let samples = ((hi - lo) / (0.1 * l0)).ceil() as usize + 80;
            let from = lo - TERRAIN_MARGIN * l0;
            let step = (hi - lo + 2.0 * TERRAIN_MARGIN * l0) / samples as f64;
            let ground = (0..=samples).map(|k| place(from + k as f64 * step, 0.0));
            gizmos.linestrip_2d(ground, TERRAIN);
        }
    }
}

/// The point `height` above the terrain at arc length `s`, in the window
/// (the simulation entity's transform applied).
fn on_profile(profile: &Profile, origin: &GlobalTransform, s: f64, height: f64) -> Vec2 {
    let foot = profile.at(s);
    let [nx, ny] = foot.normal();
    let local = Vec3::new(
        (foot.x + height * nx) as f32,
        (foot.y + height * ny) as f32,
        0.0,
    );
    origin.transform_point(local).truncate()
}
