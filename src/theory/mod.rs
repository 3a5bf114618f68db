//! The analytic theory of the spiked worm (spec 01, "SPIKY").
//!
//! Everything here is plain Rust over `f64`: no engine types, so every formula
//! can be tested against the book's numbers directly.
//!
//! - [`program`]: what the theory needs to know about a gait: the link
//!   lengths l_j(t) and their first two derivatives.
//! - [`kinematics`]: the kinematical theory (spec 01 §2 and §4.1, (2.32)):
//!   V_0, W_0, the resting set A(t) and the driving function σ(t) (2.34).
//! - [`central`]: the dynamics under kinematic drive (spec 01 §4.2): the
//!   central equation (2.33)–(2.34) with its complementarity w ≥ 0, λ* ≥ 0,
//!   w·λ* = 0, integrated in time. It predicts skidding phases and the motion
//!   of every point for any mass, Stokes drag and load.
//! - [`continuum`]: the continuous worm under a strain wave (spec 02 §1):
//!   head speed, mean speed per run and feasibility for any spike set.
//! - [`ground`]: the tangential ground laws (ratchet, finite spike,
//!   anisotropic Coulomb) as bounds on the ground force of a step.
//! - [`coulomb_block`]: one degree of freedom on Coulomb ground: the
//!   block of Example 3.1 (C8) and the stick-slip oscillator (C9).
//! - [`dynamic`]: worms under dynamic drives (spec 01 §5–§6): prescribed
//!   forces and visco-elastic actuators, by exact non-smooth time stepping.
//! - [`closed_loop`]: what the reference integrator needs of a controller
//!   that sets its inputs (λ-tracking, spec 03 §3), which `control` provides.
//! - [`kinematic_ground`]: kinematic drive on any ground (finite spikes,
//!   Coulomb, viscous, patches): one degree of freedom, solved exactly per step.
//! - [`stoky`]: the viscous worm's normalised ODE (3.20) and asymptotic
//!   mean speed (3.21) (spec 02 §3.5).
//! - [`thresholds`]: closed forms of spec 01 §4.4–§4.5: no-skid load (2.49),
//!   spike-strength bound (2.50), mean speed (2.53), maximal speed
//!   (2.54)–(2.56), and the two-point worm.
//!
//! Conventions (spec 01 §0): point 0 is the head with the largest x, link j
//! joins points j−1 and j with l_j = x_{j−1} − x_j, loads Γ_i > 0 oppose
//! forward motion. Links are indexed 0..n in code: `links[j - 1]` is link j.

pub mod central;
pub mod closed_loop;
pub mod continuum;
pub mod coulomb_block;
pub mod dynamic;
pub mod ground;
pub mod kinematic_ground;
pub mod kinematics;
pub mod program;
pub mod stoky;
pub mod substeps;
pub mod thresholds;
pub mod worm_theory;

pub use central::{CentralEquation, TheoryState};
pub use closed_loop::{ClosedLoop, FeedbackSample};
pub use kinematics::{KinematicState, WormModel};
pub use program::{LinkProgram, LinkState};
pub use worm_theory::WormTheory;
