//! What a worm on its terrain looks like: the shapes and colours of the
//! app's worm view, without Bevy. The app strokes them live with gizmos;
//! an animation ([`crate::animate`]) strokes the same shapes into its
//! frames, so a film of a run looks as the app showed it.
//!
//! - [`ground`]: the terrain as the drawing maps it, its line, patches and
//!   a controller's marks;
//! - [`worm`]: a worm at one instant (points, links or a continuous body,
//!   spikes, centre of mass) and the theory's ghost beside it.
//!
//! Everything is drawn in the scene's length units through a [`Pen`].

pub mod ground;
pub mod worm;

pub use ground::ViewGround;
pub use worm::{Foot, LANE, WormLook, view_unit};

/// The view's width in drawing units (rest lengths): a seven-point worm
/// and room to move.
pub const VIEW_WIDTH: f32 = 11.0;

/// A point of the drawing's plane, in the scene's length units.
pub type V2 = nalgebra::Vector2<f32>;

/// An sRGB colour with straight alpha, each channel in [0, 1].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Colour {
    /// Red, green, blue and alpha.
    pub rgba: [f32; 4],
}

impl Colour {
    /// An opaque colour.
    pub const fn rgb(r: f32, g: f32, b: f32) -> Self {
        Self {
            rgba: [r, g, b, 1.0],
        }
    }

    /// A colour seen through: `a` is its opacity.
    pub const fn rgba(r: f32, g: f32, b: f32, a: f32) -> Self {
        Self { rgba: [r, g, b, a] }
    }

    /// The colour `t` of the way from `self` to `other` (channel by
    /// channel, `t` in [0, 1]).
    pub fn mix(self, other: Colour, t: f32) -> Colour {
        let mut rgba = self.rgba;
        for (c, o) in rgba.iter_mut().zip(other.rgba) {
            *c += (o - *c) * t;
        }
        Colour { rgba }
    }
}

/// Behind everything.
pub const BACKGROUND: Colour = Colour::rgb(0.09, 0.10, 0.12);
/// Resting points and their spikes.
pub const RESTING: Colour = Colour::rgb(0.30, 0.85, 0.45);
/// Sliding points and their spikes.
pub const SLIDING: Colour = Colour::rgb(1.00, 0.60, 0.15);
/// A fully contracted link or cell.
pub const SHORT: Colour = Colour::rgb(0.35, 0.55, 1.00);
/// A fully extended link or cell.
pub const LONG: Colour = Colour::rgb(1.00, 0.35, 0.35);
/// A relaxed cell of a continuous body.
pub const RELAXED: Colour = Colour::rgb(0.62, 0.60, 0.64);
/// The theory's ghost worm.
pub const GHOST: Colour = Colour::rgba(0.85, 0.85, 0.95, 0.45);
/// The ground line and its hatching.
pub const GROUND: Colour = Colour::rgb(0.55, 0.50, 0.42);
/// Patches of ice (no grip).
pub const ICE: Colour = Colour::rgb(0.55, 0.85, 1.00);
/// Patches of a friction law.
pub const FRICTION: Colour = Colour::rgb(0.90, 0.75, 0.35);
/// Patches of viscous ground.
pub const VISCOUS: Colour = Colour::rgb(0.35, 0.75, 0.70);
/// A controller's cycle starts and gear shifts on the ground.
pub const GROUND_MARK: Colour = Colour::rgb(0.80, 0.80, 0.80);
/// Where a controller brakes.
pub const BRAKE_MARK: Colour = Colour::rgb(0.47, 0.70, 1.00);
/// Where a controller throttles.
pub const THROTTLE_MARK: Colour = Colour::rgb(1.00, 0.75, 0.24);
/// Centres of mass and a continuous body's outline.
pub const WHITE: Colour = Colour::rgb(1.0, 1.0, 1.0);

/// What the drawing strokes with: the app's gizmos or an animation's frame.
pub trait Pen {
    /// A straight line from `from` to `to`.
    fn line(&mut self, from: V2, to: V2, colour: Colour);

    /// A circle's outline.
    fn circle(&mut self, centre: V2, radius: f32, colour: Colour);

    /// A polyline through `points`.
    fn strip(&mut self, points: impl IntoIterator<Item = V2>, colour: Colour) {
        let mut points = points.into_iter();
        let Some(mut last) = points.next() else {
            return;
        };
        for next in points {
            self.line(last, next, colour);
            last = next;
        }
    }

    /// An upright cross, its arms `half_size` long.
    fn cross(&mut self, centre: V2, half_size: f32, colour: Colour) {
        for arm in [V2::new(half_size, 0.0), V2::new(0.0, half_size)] {
            self.line(centre + arm, centre - arm, colour);
        }
    }
}
