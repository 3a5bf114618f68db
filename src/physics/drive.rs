//! Per-step actuation: kinematic link drive, loads Γ_i and Stokes drag k0.
//!
//! **Kinematic drive (spec 01 §4).** Each link's joint has a rigid
//! velocity motor (compliance 1/(dt · [`MOTOR_GAIN`]),
//! unlimited force, so the link force μ_j is a reaction, as the book's
//! kinematic drive has it). A step is planned with the exact chain solve
//! ([`super::chain`]): [`LinkDrive::plan`] reads the program's rates,
//! the solve finds the points' velocities and forces, and
//! [`LinkDrive::steer`] asks each motor for the rate that moves its points
//! so, plus the feedback (L_j(t) − l_j)/dt on the *measured* length.
//! Rapier integrates positions with the post-solve velocity (symplectic
//! Euler), so a rigid motor lands the link on L_j(t + dt) and tracking
//! errors do not accumulate. (Soft position motors lag and cost 1–9 % of
//! the speed; stiff position motors with substeps overshoot.)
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

use super::worm::{MOTOR_GAIN, WormBodies, aim_along};
use crate::control::LinkFeedback;
use crate::theory::dynamic::{ActuatorInput, Actuators};
use crate::theory::{LinkProgram, LinkState};

/// The kinematic drive of one worm's links, with its buffers (reused step
/// after step). It plans a step in two parts: [`Self::plan`] reads the
/// program and the measured lengths, the chain solve ([`super::chain`])
/// finds the points' velocities from the program's rates, and
/// [`Self::steer`] sets the motors to move the points so.
#[derive(Clone, Debug, Default)]
pub struct LinkDrive {
    /// L_j(t) and L_j(t + dt) of the coming step.
    now: Vec<LinkState>,
    targets: Vec<LinkState>,
    /// The time `targets` were read for, while the program stays the same
    /// (the next step's `now`: one program evaluation a step, not two).
    read_at: Option<f64>,
    /// The program's own rate over the coming step, (L_j(t + dt) −
    /// L_j(t))/dt, link 1 first: exactly 0 for a link that rests, so that
    /// a resting block rests as one and round-off never reads as a spike
    /// sliding back.
    pub rates: Vec<f64>,
    /// The feedback on the measured lengths, (L_j(t) − l_j)/dt: what the
    /// motors add to the program's rate so that errors do not accumulate.
    feedback: Vec<f64>,
    /// The points' velocities relative to the head's at the step's end,
    /// by the program's rates L̇_j then.
    end_offsets: Vec<f64>,
    /// Which points rest at the step's end.
    at_rest: Vec<bool>,
}

impl LinkDrive {
    /// Reads L_j at both ends of the step to `t_next` (of length `dt`)
    /// and the feedback on `lengths`, measured now.
    pub fn plan(&mut self, program: &dyn LinkProgram, (t_next, dt): (f64, f64), lengths: &[f64]) {
        let t = t_next - dt;
        if self.read_at == Some(t) {
            std::mem::swap(&mut self.now, &mut self.targets);
        } else {
            program.links(t, &mut self.now);
        }
        program.links(t_next, &mut self.targets);
        self.read_at = Some(t_next);
        self.rates.clear();
        self.feedback.clear();
        for ((now, target), length) in self.now.iter().zip(&self.targets).zip(lengths) {
            self.rates.push((target.length - now.length) / dt);
            self.feedback.push((now.length - length) / dt);
        }
    }

    /// Forgets what was read of the program: it changed (a new gear).
    pub fn forget(&mut self) {
        self.read_at = None;
    }

    /// Which points rest at the step's end: those the chain solve rests
    /// (`resting`), and those that move with them then by the program's
    /// rates L̇_j (velocities within `tolerance`). A step in which a
    /// stroke ends moves the stroking point a little over it, and it rests
    /// after it: read as sliding, a spike's hold would drop to its sliding
    /// friction.
    pub fn rest_at_end(&mut self, resting: &[bool], tolerance: f64) -> &[bool] {
        self.at_rest.clear();
        self.at_rest.extend_from_slice(resting);
        let Some(anchor) = resting.iter().position(|&r| r) else {
            return &self.at_rest;
        };
        self.end_offsets.clear();
        self.end_offsets.push(0.0);
        for target in &self.targets {
            let last = self.end_offsets[self.end_offsets.len() - 1];
            self.end_offsets.push(last - target.rate);
        }
        let base = self.end_offsets[anchor];
        for (rest, offset) in self.at_rest.iter_mut().zip(&self.end_offsets) {
            *rest |= (offset - base).abs() <= tolerance;
        }
        &self.at_rest
    }

    /// Turns each link's motor (a rigid velocity motor on the distance of
    /// its points' centres) onto their chord `chords[j]`, rear to front,
    /// and sets it so that
    /// the points move with `velocities` along `tangents`, plus the
    /// feedback. On a straight terrain that is the link's rate; on a curve
    /// a chord's rate differs from its arc's (moving over a changing
    /// curvature a resting link's chord stretches), and a motor asked for
    /// the arc's rate would push the points by that difference.
    pub fn steer(
        &self,
        worm: &WormBodies,
        velocities: &[f64],
        (tangents, chords): (&[Vector], &[Vector]),
        joints: &mut ImpulseJointSet,
    ) {
        for (j, &handle) in worm.links.iter().enumerate() {
            let moved = tangents[j] * velocities[j] - tangents[j + 1] * velocities[j + 1];
            let rate = chords[j].dot(moved) + self.feedback[j];
            if let Some(joint) = joints.get_mut(handle, false) {
                aim_along(&mut joint.data, chords[j]);
                joint
                    .data
                    .set_motor_velocity(JointAxis::LinX, rate, MOTOR_GAIN);
            }
        }
    }
}

/// What a λ-tracking actuator needs for its coming step.
pub struct Feedback<'a> {
    /// The loop's law, with the gain its controller read last.
    pub law: LinkFeedback,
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
    let (k, kappa) = feedback
        .as_ref()
        .map_or((0.0, 0.0), |f| (f.law.gain, f.law.kappa));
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

/// The input forces u_j of a dynamic drive at `t` (0-based links), into
/// `forces`.
pub fn input_forces(actuators: &Actuators, links: usize, t: f64, forces: &mut Vec<f64>) {
    forces.clear();
    match &actuators.input {
        ActuatorInput::Open(program) => forces.extend((0..links).map(|j| program.force(j, t))),
        ActuatorInput::Closed => forces.resize(links, 0.0),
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
