//! The terrain as the drawing sees it: where a position along the ground
//! and a height above it land in the plane, the ground line with its
//! patches and hatching, and a controller's marks on it.

use std::sync::Arc;

use super::{BRAKE_MARK, FRICTION, GROUND, GROUND_MARK, ICE, Pen, THROTTLE_MARK, V2, VISCOUS};
use crate::control::Cycle;
use crate::scene::{GroundLaw, PatchSpec, Terrain};
use crate::terrain::Profile;

/// The stretch of ground a view shows: `reach` either side of `centre`
/// (positions along the ground), in a drawing of unit `l0`.
#[derive(Clone, Copy, Debug)]
pub struct Reach {
    /// The view's centre along the ground.
    pub centre: f32,
    /// How far the ground is drawn either side of it.
    pub reach: f32,
    /// The drawing's length unit.
    pub l0: f32,
}

/// Positions along the ground (x on a straight terrain, arc length s on a
/// curve) and heights above it, mapped into the plane.
#[derive(Clone)]
pub enum ViewGround {
    /// A straight terrain, tilted by its inclination (radians).
    Line(f32),
    /// A curved terrain: s and the height along its normal.
    Curve(Arc<Profile>),
}

impl ViewGround {
    /// The drawing's map of `terrain`.
    pub fn of(terrain: &Terrain) -> Self {
        match terrain.shape.straight_inclination() {
            Some(beta) => ViewGround::Line(beta as f32),
            None => ViewGround::Curve(terrain.profile()),
        }
    }

    /// The plane's point `y` above the ground at `x` along it.
    pub fn at(&self, x: f32, y: f32) -> V2 {
        match self {
            ViewGround::Line(beta) => {
                let (sin, cos) = beta.sin_cos();
                V2::new(cos * x - sin * y, sin * x + cos * y)
            }
            ViewGround::Curve(profile) => {
                let place = profile.at(x as f64);
                let [nx, ny] = place.normal();
                V2::new(
                    (place.x + y as f64 * nx) as f32,
                    (place.y + y as f64 * ny) as f32,
                )
            }
        }
    }

    /// The position along the ground under a point of the plane.
    pub fn along(&self, point: V2) -> f32 {
        match self {
            ViewGround::Line(beta) => {
                let (sin, cos) = beta.sin_cos();
                cos * point.x + sin * point.y
            }
            ViewGround::Curve(profile) => profile.foot([point.x as f64, point.y as f64]) as f32,
        }
    }

    /// The ground line of a lane (the terrain's curve), its patches, and a
    /// hatching that moves with the ground, so motion is visible when the
    /// view follows the worm; drawn `reach` either side of `centre` along
    /// the ground (`l0` is the drawing's unit).
    pub fn draw(&self, pen: &mut impl Pen, patches: &[PatchSpec], lane: f32, reach: Reach) {
        let Reach { centre, reach, l0 } = reach;
        let ground = |x: f32| self.at(x, lane);
        // Sampled every tenth of l0, so that a curve is drawn as it bends.
        let samples = (10.0 * reach / l0).ceil() as i32;
        pen.strip(
            (-samples..=samples).map(|k| ground(centre + 0.1 * l0 * k as f32)),
            GROUND,
        );
        self.draw_patches(pen, patches, lane, l0);
        let first = ((centre - reach) / (0.5 * l0)).floor() as i32;
        for k in first..=first + (4.0 * reach / l0).ceil() as i32 {
            let x = k as f32 * 0.5 * l0;
            pen.line(ground(x), self.at(x - 0.12 * l0, lane - 0.12 * l0), GROUND);
        }
    }

    /// Each friction patch as a coloured band just under the ground line,
    /// by its law (ideal spikes, the default ground, get none).
    fn draw_patches(&self, pen: &mut impl Pen, patches: &[PatchSpec], lane: f32, l0: f32) {
        for patch in patches {
            let colour = match patch.ground {
                GroundLaw::Spikes => continue,
                GroundLaw::Frictionless => ICE,
                GroundLaw::Viscous { .. } => VISCOUS,
                _ => FRICTION,
            };
            let (from, to) = (patch.from as f32, patch.to as f32);
            for k in 1..=4 {
                let y = lane - 0.03 * k as f32 * l0;
                pen.line(self.at(from, y), self.at(to, y), colour);
            }
        }
    }

    /// A controller's cycles on the ground, as the book's figures mark
    /// them: a circle where a cycle starts, a cross where the gear shifts,
    /// a tick down where it brakes and up where it is throttled.
    pub fn draw_cycles(&self, pen: &mut impl Pen, cycles: &[Cycle], lane: f32, l0: f32) {
        let mut gear = None;
        for cycle in cycles {
            let s = cycle.s as f32;
            let on_ground = self.at(s, lane);
            pen.circle(on_ground, 0.05 * l0, GROUND_MARK);
            if gear.is_some_and(|a| a != cycle.resting) {
                pen.cross(on_ground, 0.12 * l0, GROUND_MARK);
            }
            gear = Some(cycle.resting);
            if cycle.brake > 0.0 {
                pen.line(on_ground, self.at(s, lane - 0.35 * l0), BRAKE_MARK);
            }
            if cycle.throttle.is_some() {
                pen.line(on_ground, self.at(s, lane + 0.35 * l0), THROTTLE_MARK);
            }
        }
    }
}
