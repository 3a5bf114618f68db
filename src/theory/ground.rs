//! Tangential ground laws of one contact point, as bounds on the ground force.
//!
//! Every law here is a *bounded velocity constraint*: over a time step the
//! ground force g (positive = forward) takes whatever value in [−a, b] brings
//! the point to rest, and saturates at a bound when it cannot. The bounds
//! depend only on the point's state at the start of the step:
//!
//! | state | a (most backward force) | b (most forward force) |
//! |---|---|---|
//! | at rest | max(F0+, F+) | max(F0−, F−) |
//! | sliding forward | F+ | max(F0−, F−) |
//! | sliding backward | max(F0+, F+) | F− |
//!
//! This is the exact Coulomb law (3.1) of spec 02 §3.2 on a time grid: a
//! point at rest stays at rest while the other forces f stay within
//! [−max(F0−,F−), max(F0+,F+)] (stiction; with F0± < F± sliding friction
//! itself holds the point, Filippov sticking, so SLIDY does not chatter);
//! otherwise it breaks loose. A sliding point feels ∓F± until its velocity
//! would cross zero inside a step, where the constraint stops it exactly
//! instead of letting it chatter about v = 0. Special cases:
//! - the ideal spike (spec 01 (2.12)–(2.14)): F0− = ∞, everything else 0,
//!   so g = max(0, needed): the ratchet;
//! - a spike of finite strength λ̂ (spec 01 §4.3, (2.39)): F0− = F− = λ̂. It
//!   holds while the force it must carry stays ≤ λ̂; beyond that it gives way
//!   and the point slides backward against a resistance of λ̂ (a rigid-plastic
//!   spike), until it comes to rest again.
//!
//! The rapier contact modifier (`physics::ground`) and the reference
//! integrator ([`super::dynamic`]) both take their bounds from here.

/// Anisotropic Coulomb friction of one contact point, in force units (spec 02 M4).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Coulomb {
    /// F0−: the largest forward force stiction can exert on a point at rest.
    pub static_backward: f64,
    /// F0+: the largest backward force stiction can exert on a point at rest.
    pub static_forward: f64,
    /// F−: the forward force on a point sliding backward.
    pub backward: f64,
    /// F+: the backward force on a point sliding forward.
    pub forward: f64,
}

impl Coulomb {
    /// A spike of strength λ̂ (spec 02 M5): holds up to λ̂, slides back against λ̂.
    pub fn finite_spike(strength: f64) -> Self {
        Self {
            static_backward: strength,
            static_forward: 0.0,
            backward: strength,
            forward: 0.0,
        }
    }
}

/// How a contact point moves relative to the ground at the start of a step.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Slip {
    #[default]
    Resting,
    Forward,
    Backward,
}

/// The tangential law of one contact point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum GroundLaw {
    /// No tangential force (points without spikes).
    Frictionless,
    /// The ideal spike: ẋ ≥ 0, reaction ≥ 0 (spec 01 (2.12)).
    Ratchet,
    Coulomb(Coulomb),
}

/// The bounds [−a, b] on the ground force during one step, as (a, b).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ForceBounds {
    pub backward: f64,
    pub forward: f64,
}

impl GroundLaw {
    /// The force bounds for a step that starts in `slip` (table in the module docs).
    pub fn bounds(&self, slip: Slip) -> ForceBounds {
        match self {
            GroundLaw::Frictionless => ForceBounds {
                backward: 0.0,
                forward: 0.0,
            },
            GroundLaw::Ratchet => ForceBounds {
                backward: 0.0,
                forward: f64::INFINITY,
            },
            GroundLaw::Coulomb(c) => {
                let hold_backward = c.static_backward.max(c.backward);
                let hold_forward = c.static_forward.max(c.forward);
                match slip {
                    Slip::Resting => ForceBounds {
                        backward: hold_forward,
                        forward: hold_backward,
                    },
                    Slip::Forward => ForceBounds {
                        backward: c.forward,
                        forward: hold_backward,
                    },
                    Slip::Backward => ForceBounds {
                        backward: hold_forward,
                        forward: c.backward,
                    },
                }
            }
        }
    }

    /// Whether the law can hold a point at all (else the point never rests on it).
    pub fn touches(&self) -> bool {
        *self != GroundLaw::Frictionless
    }
}

impl ForceBounds {
    /// The ground force of a step: `needed` (the force that brings the point
    /// to rest by the end of the step) clamped to the bounds, and the slip
    /// state the step ends in.
    pub fn resolve(&self, needed: f64, velocity_after: impl Fn(f64) -> f64) -> (f64, Slip) {
        let force = needed.clamp(-self.backward, self.forward);
        if force == needed {
            return (force, Slip::Resting);
        }
        let v = velocity_after(force);
        let slip = if v > 0.0 {
            Slip::Forward
        } else if v < 0.0 {
            Slip::Backward
        } else {
            Slip::Resting
        };
        (force, slip)
    }
}
