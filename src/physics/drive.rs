//! Per-step actuation: kinematic link drive, loads Γ_i and Stokes drag k0.
//!
//! **Kinematic drive (spec 01 §4).** Each link's prismatic joint has a
//! velocity motor with position feedback: every step its target velocity is
//! (L_j(t + dt) − l_j(t)) / dt, with l_j(t) the *measured* length. Rapier
//! integrates positions with the post-solve velocity (symplectic Euler), so a
//! rigid motor lands the link exactly on L_j(t + dt) and tracking errors do
//! not accumulate. The motor is a velocity constraint with compliance
//! 1/(dt · [`MOTOR_GAIN`](super::worm::MOTOR_GAIN)) and unlimited force, so
//! the link force μ_j is a reaction, as the book's kinematic drive has it.
//! (Soft position motors lag and cost 1–9 % of the speed; stiff position
//! motors with substeps overshoot.)
//!
//! **Dynamic drives (spec 01 §5, §6).** The actuator's spring and damper
//! are the link joint's force-based position motor (built once, see
//! [`LinkMotor`](super::worm::LinkMotor)); the input u_j(t) is an impressed
//! force pair, +u_j on the rear point j and −u_j on the front point j − 1
//! (tension positive), evaluated at the step's midpoint.
//!
//! **Loads.** Γ_i are forces, reset every step. The Stokes drag is not a
//! force here but a damper joint inside the solve ([`super::worm`]'s
//! `drag` joints), so that it acts on the end-of-step velocity together with
//! the spikes and links.

use rapier2d::prelude::*;

use super::worm::{MOTOR_GAIN, WormBodies};
use crate::control::Tracking;
use crate::theory::LinkProgram;
use crate::theory::dynamic::{ActuatorInput, Actuators};

/// Sets the link motors of one worm so that l_j, measured now as
/// `lengths`, reaches L_j(`t_next`) after a step of `dt`.
pub fn drive_links(
    worm: &WormBodies,
    program: &dyn LinkProgram,
    t_next: f64,
    dt: f64,
    lengths: &[f64],
    joints: &mut ImpulseJointSet,
) {
    let mut targets = Vec::with_capacity(worm.links.len());
    program.links(t_next, &mut targets);
    for ((&handle, target), length) in worm.links.iter().zip(&targets).zip(lengths) {
        let target = target.length;
        if let Some(joint) = joints.get_mut(handle, false) {
            joint
                .data
                .set_motor_velocity(JointAxis::LinX, (target - length) / dt, MOTOR_GAIN);
        }
    }
}

/// What a λ-tracking actuator needs for its coming step.
pub struct Feedback<'a> {
    /// The loop, with the gain of the last measurement.
    pub tracking: &'a Tracking,
    /// The gait the links track.
    pub reference: &'a dyn LinkProgram,
    /// The step's end.
    pub t_next: f64,
}

/// Sets each link's force-based motor for the coming step: the spring c and
/// damper k00 averaged over the step (they may fail in time, spec 03 §4.2,
/// and a change inside a step then weighs by its share of it)
/// and, under λ-tracking, the feedback u = k (e + κ ė) folded into the same
/// implicit spring-damper. Rapier's motor applies
/// K (P − l) + D V' − D l̇ at the end of the step, with its target velocity
/// V = D V' / (dt K + D) (see `motor_linear_generic`); so
///
/// ```text
/// c (l − l0) + k00 l̇ + k (l − L) + κ k (l̇ − L̇)  =  K (l − P) + D (l̇ − V')
/// K = c + k,  D = k00 + κ k,  P = (c l0 + k L)/K,  D V' = κ k L̇
/// ```
///
/// with L, L̇ at the step's end. An explicit u from the last measurement
/// would put the feedback's damping κ k (hundreds) outside the step, where
/// it lags a step and overshoots.
pub fn drive_actuators(
    worm: &WormBodies,
    actuators: &Actuators,
    feedback: Option<Feedback>,
    middle: f64,
    dt: f64,
    joints: &mut ImpulseJointSet,
) {
    if !actuators.is_visco_elastic() && feedback.is_none() {
        return;
    }
    let (from, to) = (middle - 0.5 * dt, middle + 0.5 * dt);
    let c = actuators.stiffness.mean_over(from, to);
    let damping = actuators.damping.mean_over(from, to);
    let l0 = actuators.rest_length;
    let (k, kappa) = feedback.as_ref().map_or((0.0, 0.0), |f| {
        (f.tracking.gain().gain(), f.tracking.gain().law().kappa)
    });
    for (j, &handle) in worm.links.iter().enumerate() {
        // Link by link: no per-step buffer on the physics' hot path.
        let wanted = feedback
            .as_ref()
            .map_or_else(Default::default, |f| f.reference.link(j, f.t_next));
        let stiffness = c + k;
        let damping = damping + kappa * k;
        let target = if stiffness != 0.0 {
            (c * l0 + k * wanted.length) / stiffness
        } else {
            l0
        };
        let implicit = dt * stiffness + damping;
        let velocity = if implicit != 0.0 {
            kappa * k * wanted.rate / implicit
        } else {
            0.0
        };
        // A motor without stiffness and damping would be a rigid velocity
        // lock (rapier's compliance is their inverse): switch it off instead.
        let max_force = if stiffness == 0.0 && damping == 0.0 {
            0.0
        } else {
            f64::INFINITY
        };
        if let Some(joint) = joints.get_mut(handle, false) {
            joint
                .data
                .set_motor(JointAxis::LinX, target, velocity, stiffness, damping)
                .set_motor_max_force(JointAxis::LinX, max_force);
        }
    }
}

/// The input forces u_j of a dynamic drive at `t` (0-based links).
pub fn input_forces(actuators: &Actuators, links: usize, t: f64) -> Vec<f64> {
    match &actuators.input {
        ActuatorInput::Open(program) => (0..links).map(|j| program.force(j, t)).collect(),
        ActuatorInput::Adaptive { .. } => vec![0.0; links],
    }
}

/// The impressed forces of one step on a worm: Γ_i (backward) and the
/// input pairs ±u_j, replacing last step's forces.
pub struct ImpressedForces<'a> {
    /// Γ_i of every point, head first.
    pub loads: &'a [f64],
    /// Added to every Γ_i at this step (a load Schedule's change).
    pub load_change: f64,
    /// u_j of every link (empty under kinematic drive).
    pub inputs: &'a [f64],
    /// The terrain's forward tangent under every point: the direction the
    /// loads and inputs act along (x on a straight terrain).
    pub tangents: &'a [Vector],
}

impl ImpressedForces<'_> {
    /// Replaces the bodies' forces with these for the coming step.
    pub fn apply(&self, worm: &WormBodies, bodies: &mut RigidBodySet) {
        for (i, &handle) in worm.points.iter().enumerate() {
            // Point i is the front of link i (0-based) and the rear of link i − 1.
            let front_of = self.inputs.get(i).copied().unwrap_or(0.0);
            let rear_of = i.checked_sub(1).and_then(|j| self.inputs.get(j)).copied();
            let force = -self.loads[i] - self.load_change - front_of + rear_of.unwrap_or(0.0);
            if let Some(body) = bodies.get_mut(handle) {
                body.reset_forces(false);
                body.add_force(force * self.tangents[i], false);
            }
        }
    }
}

/// x of a body's centre, in f64.
pub fn x_of(bodies: &RigidBodySet, handle: RigidBodyHandle) -> f64 {
    bodies.get(handle).map_or(f64::NAN, |b| b.translation().x)
}
