//! The terrain in the rapier world: the frame the points are measured in
//! and the collider they ride on.
//!
//! **Straight terrains** (Flat, Slope) are simulated in the frame of their
//! line: x along it, gravity tilted (spec 01 §7), the points' normal
//! translation locked (see [`super::worm`]).
//!
//! **Curved terrains** (Polyline, Function) are simulated in the plane,
//! under real gravity, on the profile's polyline as a one-sided
//! (`oriented`) collider. A double-sided polyline pushes a ball sideways
//! where it touches two segments at a vertex, even between collinear
//! segments: a worm that runs at 1e-5 of the theory's speed on a
//! two-vertex incline lifted off and slid away on the same incline cut
//! into segments of 1 or 0.01 (measured); one-sided, the cut incline and
//! a curved hill match the two-vertex incline to 1e-6. The outward side
//! of an oriented polyline is to the right of its direction, so the
//! vertices are handed over right to left. Each point is measured at the
//! foot of its ball on the profile: its arc length s, and along the
//! tangent there its velocity, loads and spike direction.

use std::sync::Arc;

use parry2d_f64::shape::{HalfSpace, Polyline, PolylineFlags, SharedShape};
use rapier2d::prelude::*;

use crate::terrain::{Place, Profile};

/// How the world's coordinates map onto the terrain.
#[derive(Clone, Debug)]
pub enum Frame {
    /// The world's x axis is the terrain (Flat, Slope), a line through the
    /// plane's origin inclined by this β (radians).
    Line(f64),
    /// The points ride on this profile in the plane.
    Curve(Arc<Profile>),
}

impl Frame {
    /// The terrain place under a point centred at `centre`: the foot of
    /// the normal through it.
    pub fn foot(&self, centre: Vector) -> Place {
        match self {
            Frame::Line(_) => Place {
                s: centre.x,
                x: centre.x,
                y: 0.0,
                tangent: [1.0, 0.0],
            },
            Frame::Curve(profile) => profile.foot_place([centre.x, centre.y]),
        }
    }

    /// [`Self::foot`], searching the terrain from `segment` (the segment of
    /// the point's foot the step before, or [`crate::terrain::NO_SEGMENT`]),
    /// which it updates.
    pub fn foot_near(&self, centre: Vector, segment: &mut usize) -> Place {
        match self {
            Frame::Line(_) => self.foot(centre),
            Frame::Curve(profile) => profile.foot_place_near([centre.x, centre.y], segment),
        }
    }

    /// How high a point's centre is above the terrain, along its normal
    /// (its support radius while it rests on it).
    pub fn height(&self, centre: Vector) -> f64 {
        match self {
            Frame::Line(_) => centre.y,
            Frame::Curve(_) => {
                let place = self.foot(centre);
                let [nx, ny] = place.normal();
                (centre.x - place.x) * nx + (centre.y - place.y) * ny
            }
        }
    }

    /// Where a ball of `radius` resting on the terrain at arc length `s`
    /// has its centre.
    pub fn centre_at(&self, s: f64, radius: f64) -> Vector {
        match self {
            Frame::Line(_) => Vector::new(s, radius),
            Frame::Curve(profile) => {
                let place = profile.at(s);
                let [nx, ny] = place.normal();
                Vector::new(place.x + radius * nx, place.y + radius * ny)
            }
        }
    }

    /// The gravity vector: tilted by a straight terrain's β, else down.
    pub fn gravity(&self, g: f64, straight_beta: f64) -> Vector {
        match self {
            Frame::Line(_) => Vector::new(-g * straight_beta.sin(), -g * straight_beta.cos()),
            Frame::Curve(_) => Vector::new(0.0, -g),
        }
    }

    /// A vector of the world (rapier's frame) in the plane, x right and y
    /// up: the line's frame turned by its β; a curve is simulated in the
    /// plane already.
    pub fn to_plane(&self, v: Vector) -> Vector {
        match self {
            Frame::Line(beta) => rotated(v, *beta),
            Frame::Curve(_) => v,
        }
    }

    /// A vector of the plane in the world's frame (see [`Self::to_plane`]).
    pub fn from_plane(&self, v: Vector) -> Vector {
        match self {
            Frame::Line(beta) => rotated(v, -beta),
            Frame::Curve(_) => v,
        }
    }

    /// Whether the points ride in the plane (a curved terrain).
    pub fn is_curved(&self) -> bool {
        matches!(self, Frame::Curve(_))
    }
}

/// `v` turned counter-clockwise by `angle`.
fn rotated(v: Vector, angle: f64) -> Vector {
    let (sin, cos) = angle.sin_cos();
    Vector::new(cos * v.x - sin * v.y, sin * v.x + cos * v.y)
}

/// The ground collider: a half-space below y = 0 on a line, the profile's
/// one-sided polyline on a curve, thinned to segments of at least
/// `min_segment`. A ball has a contact with every segment within its
/// reach: a formula's nodes 1/200 apart gave each point ~20 contacts and a
/// hill step 9× the cost of a flat one. The thinned polyline's chords
/// depart from the profile by κ d²/8 (1e-4 l0 for d = 0.1 l0 and a radius
/// of curvature of 10 l0), within the contacts' own give; the points are
/// still measured on the full profile.
///
/// The shapes are parry's, named directly (Vermis declares parry at
/// rapier's version): its polyline projection was measured against the
/// profile's own foot query for the points' feet, and lost (see the
/// `terrain` bench), so parry builds the colliders and the profile answers
/// the points' queries.
pub fn ground_shape(frame: &Frame, min_segment: f64) -> ColliderBuilder {
    let shape = match frame {
        Frame::Line(_) => SharedShape::new(HalfSpace::new(Vector::Y)),
        Frame::Curve(profile) => {
            let all: Vec<[f64; 2]> = profile.vertices().into_iter().flatten().collect();
            let mut vertices = vec![Vector::new(all[0][0], all[0][1])];
            for (k, &[x, y]) in all.iter().enumerate().skip(1) {
                let last = vertices[vertices.len() - 1];
                let end = k + 1 == all.len();
                if end || (x - last.x).hypot(y - last.y) >= min_segment {
                    vertices.push(Vector::new(x, y));
                }
            }
            vertices.reverse();
            SharedShape::new(Polyline::with_flags(
                vertices,
                None,
                PolylineFlags::ORIENTED,
            ))
        }
    };
    ColliderBuilder::new(shape)
}
