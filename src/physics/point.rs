//! What a call that names a worm's point can find wrong with the name.

use rapier2d::prelude::RigidBodyHandle;

/// A worm or point the world does not have, or a point whose body was
/// removed from it: a call with such an index changes nothing.
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
pub enum PointError {
    /// A worm index past the world's (the scene's) worms.
    #[error("worm {worm}: the scene has {worms} worm(s), indices from 0")]
    NoWorm {
        /// The index asked for.
        worm: usize,
        /// The worms the world has.
        worms: usize,
    },
    /// A point index past the worm's points.
    #[error("point {point} of worm {worm}: the worm has {points} points, indices from 0 (head)")]
    NoPoint {
        /// The worm.
        worm: usize,
        /// The index asked for.
        point: usize,
        /// The points the worm has.
        points: usize,
    },
    /// The point's rigid body is no longer in the world's body set.
    #[error("point {point} of worm {worm}: its body {body:?} was removed from the world")]
    BodyGone {
        /// The worm.
        worm: usize,
        /// The point.
        point: usize,
        /// The handle it had.
        body: RigidBodyHandle,
    },
}

impl PointError {
    /// The worm index the call named.
    pub fn worm(&self) -> usize {
        match *self {
            PointError::NoWorm { worm, .. }
            | PointError::NoPoint { worm, .. }
            | PointError::BodyGone { worm, .. } => worm,
        }
    }
}
