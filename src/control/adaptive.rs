//! λ-tracking with one adaptive gain (spec 03 §2–§3): the feedback
//! u_j = k (e_j + κ ė_j), e = l − L(t) the links' error against the gait,
//! and an adaptor that raises k while ‖e‖ (Euclidean) is outside the strip
//! and, for Adaptors 4 and 5, lets it decay after a hold inside it.
//!
//! The controller knows nothing of the worm: it reads the error norm at the
//! instants it is given and treats ‖e‖ as linear between them. On each
//! such piece k̇ is integrated exactly: the growth laws d², d^½ of the
//! linear d = ‖e‖ − ε in closed form, the decays −δ k and −δ (1 − ‖e‖/ε) k
//! as exponentials. A piece is split where d crosses 0 or 1 (the adaptor
//! changes branch) and where the hold t_e + t_d ends, so a crossing between
//! two samples is located by linear interpolation and t_e is that instant.
//! The simulation observes once per step of dt, the reference once per
//! sub-step: the same law on two feedbacks, as the `control` layer
//! asks. The reference integrator reads the loop through the theory's
//! [`ClosedLoop`], which [`Tracking`] implements.

use std::sync::Arc;

use super::interface::{Command, Controller, Feedback, LinkFeedback};
use crate::gait::Gait;
use crate::theory::{ClosedLoop, LinkProgram, LinkState};

/// The five adaptors of spec 03 §3, (4.7) and (4.9)–(4.12).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Adaptor {
    /// k̇ = γ d₊², the classical law.
    A1,
    /// k̇ = γ d₊^½.
    A2,
    /// k̇ = γ d² for d ≥ 1, γ d^½ below.
    A3,
    /// A3, and after a hold t_d inside the strip k̇ = −δ k.
    A4,
    /// A3, and after the hold k̇ = −δ (1 − ‖e‖/ε) k (the book's recommendation).
    A5,
}

/// The controller's data (the scene's `Adaptive(..)` input).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AdaptiveLaw {
    /// Which adaptor.
    pub adaptor: Adaptor,
    /// γ > 0, the growth factor.
    pub gamma: f64,
    /// δ ≥ 0, the decay rate of Adaptors 4 and 5.
    pub delta: f64,
    /// t_d ≥ 0, how long k is held after the error entered the strip.
    pub hold: f64,
    /// λ > 0, the tube the error must end in.
    pub tolerance: f64,
    /// ε ∈ (0, λ], the strip the adaptor works with (Remark 4.2's ε < λ
    /// trick; ε = λ without it). It replaces λ everywhere in the adaptor,
    /// the 1 − ‖e‖/ε factor of Adaptor 5 included (spec 03 §3, inferred).
    pub inner: f64,
    /// κ, the weight of ė in the feedback.
    pub kappa: f64,
    /// k(0), any real.
    pub initial_gain: f64,
}

impl AdaptiveLaw {
    /// k̇ / γ on a growth branch at distance d ≥ 0 outside the strip.
    fn growth(&self, d: f64) -> f64 {
        match self.adaptor {
            Adaptor::A1 => d * d,
            Adaptor::A2 => d.sqrt(),
            Adaptor::A3 | Adaptor::A4 | Adaptor::A5 if d >= 1.0 => d * d,
            Adaptor::A3 | Adaptor::A4 | Adaptor::A5 => d.sqrt(),
        }
    }

    /// ∫ growth(d) over a piece on which d runs linearly from `d0` to `d1`
    /// (both ≥ 0 and on one side of 1), divided by the piece's length.
    fn mean_growth(&self, d0: f64, d1: f64) -> f64 {
        // Where d changes by less than 1e-6 of itself the midpoint rule is
        // exact to rounding (its error is (Δd/d)²/96 of the value, ≤ 1e-14):
        // the reference's usual sub-step, kept cheap.
        if (d1 - d0).abs() <= 1e-6 * d0.min(d1) {
            return self.growth(0.5 * (d0 + d1));
        }
        let antiderivative = |d: f64| match self.adaptor {
            Adaptor::A1 => d.powi(3) / 3.0,
            Adaptor::A2 => 2.0 / 3.0 * d * d.sqrt(),
            _ if d0.max(d1) > 1.0 => d.powi(3) / 3.0,
            _ => 2.0 / 3.0 * d * d.sqrt(),
        };
        (antiderivative(d1) - antiderivative(d0)) / (d1 - d0)
    }

    /// Whether the adaptor lets k decay after the hold.
    fn decays(&self) -> bool {
        matches!(self.adaptor, Adaptor::A4 | Adaptor::A5)
    }
}

/// One controller instance: the gain k(t) and the adaptor's memory.
#[derive(Clone, Debug, PartialEq)]
pub struct AdaptiveGain {
    law: AdaptiveLaw,
    gain: f64,
    /// t_e: the last time the error entered the strip (0 if it starts inside).
    entered: f64,
    /// The last observation (t, ‖e‖), if any.
    last: Option<(f64, f64)>,
}

impl AdaptiveGain {
    /// k = k(0), nothing observed yet.
    pub fn new(law: AdaptiveLaw) -> Self {
        Self {
            law,
            gain: law.initial_gain,
            entered: 0.0,
            last: None,
        }
    }

    /// The data it runs with.
    pub fn law(&self) -> &AdaptiveLaw {
        &self.law
    }

    /// k now.
    pub fn gain(&self) -> f64 {
        self.gain
    }

    /// t_e, the last time the error entered the adaptor's strip.
    pub fn entered(&self) -> f64 {
        self.entered
    }

    /// u_j = k (e_j + κ ė_j) into `out`.
    pub fn inputs(&self, errors: &[f64], rates: &[f64], out: &mut Vec<f64>) {
        out.clear();
        out.extend(
            errors
                .iter()
                .zip(rates)
                .map(|(e, r)| self.gain * (e + self.law.kappa * r)),
        );
    }

    /// Takes ‖e‖ at `t`, integrating k from the last observation with ‖e‖
    /// linear in between (the first observation only starts the clock).
    pub fn observe(&mut self, t: f64, norm: f64) {
        if let Some((t0, n0)) = self.last
            && t > t0
        {
            self.integrate(t0, n0, t, norm);
        }
        self.last = Some((t, norm));
    }

    /// k over [t0, t1] with ‖e‖ linear from n0 to n1, piece by piece.
    fn integrate(&mut self, t0: f64, n0: f64, t1: f64, n1: f64) {
        let strip = self.law.inner;
        let (d0, d1) = (n0 - strip, n1 - strip);
        let at = |d: f64| t0 + (t1 - t0) * (d0 - d) / (d0 - d1);
        let mut cuts = [t1; 3];
        if d0 >= 0.0 && d1 < 0.0 {
            self.entered = at(0.0);
        }
        if (d0 < 0.0) != (d1 < 0.0) {
            cuts[0] = at(0.0);
        }
        if (d0 < 1.0) != (d1 < 1.0) {
            cuts[1] = at(1.0);
        }
        cuts[2] = self.entered + self.law.hold;
        if cuts.iter().all(|&cut| cut <= t0 || cut >= t1) {
            // No branch changes inside: one piece (the reference's usual
            // sub-step, which this keeps cheap).
            self.piece(t0, t1, n0, n1);
            return;
        }
        cuts.sort_by(f64::total_cmp);
        let norm_at = |t: f64| n0 + (n1 - n0) * (t - t0) / (t1 - t0);
        let mut from = t0;
        for cut in cuts.into_iter().chain([t1]) {
            let to = cut.clamp(from, t1);
            if to > from {
                self.piece(from, to, norm_at(from), norm_at(to));
                from = to;
            }
        }
    }

    /// k over one piece on which the adaptor keeps its branch.
    fn piece(&mut self, from: f64, to: f64, n_from: f64, n_to: f64) {
        let law = &self.law;
        let length = to - from;
        let d_middle = 0.5 * (n_from + n_to) - law.inner;
        if d_middle >= 0.0 {
            let (d0, d1) = ((n_from - law.inner).max(0.0), (n_to - law.inner).max(0.0));
            self.gain += law.gamma * law.mean_growth(d0, d1) * length;
        } else if law.decays() && 0.5 * (from + to) - self.entered > law.hold {
            let rate = match law.adaptor {
                Adaptor::A5 => -law.delta * d_middle / law.inner,
                _ => law.delta,
            };
            self.gain *= decay_factor(rate * length);
        }
    }
}

/// e^(−x) for x ≥ 0: by its series where x < 1e-4 (the reference's
/// sub-steps give x ~ 1e-6; the fourth term is below 1e-17 there), so the
/// common case costs no exponential.
fn decay_factor(x: f64) -> f64 {
    if x < 1e-4 {
        1.0 - x * (1.0 - x * (0.5 - x / 6.0))
    } else {
        (-x).exp()
    }
}

/// ‖e‖, the Euclidean norm the controller tracks with (spec 03 §2, (C.3)).
pub fn error_norm(errors: &[f64]) -> f64 {
    errors.iter().map(|e| e * e).sum::<f64>().sqrt()
}

/// One λ-tracking loop on one worm: the reference gait, the gain, and the
/// error and input of the last observation. As the simulation's
/// [`Controller`] it reads the measured links before every step; the
/// reference integrator reads its own after every sub-step through
/// [`ClosedLoop`].
pub struct Tracking {
    gain: AdaptiveGain,
    reference: Arc<dyn LinkProgram>,
    program: Vec<LinkState>,
    errors: Vec<f64>,
    error_rates: Vec<f64>,
    inputs: Vec<f64>,
}

impl Tracking {
    /// Tracks `reference` with `law`; nothing observed yet (u = 0).
    pub fn new(law: AdaptiveLaw, reference: Arc<dyn LinkProgram>) -> Self {
        let n = reference.link_count();
        Self {
            gain: AdaptiveGain::new(law),
            reference,
            program: Vec::with_capacity(n),
            errors: vec![0.0; n],
            error_rates: vec![0.0; n],
            inputs: vec![0.0; n],
        }
    }

    /// The gain and its memory.
    pub fn adaptive_gain(&self) -> &AdaptiveGain {
        &self.gain
    }
}

impl ClosedLoop for Tracking {
    /// Reads the points' positions and velocities (head first) at `t`: the
    /// links' e = l − L(t) and ė = l̇ − L̇(t), k integrated up to `t`, and
    /// u = k (e + κ ė).
    fn observe(&mut self, t: f64, positions: &[f64], velocities: &[f64]) {
        self.reference.links(t, &mut self.program);
        for (j, wanted) in self.program.iter().enumerate() {
            self.errors[j] = positions[j] - positions[j + 1] - wanted.length;
            self.error_rates[j] = velocities[j] - velocities[j + 1] - wanted.rate;
        }
        self.gain.observe(t, error_norm(&self.errors));
        self.gain
            .inputs(&self.errors, &self.error_rates, &mut self.inputs);
    }

    /// Tracks `reference` from now on (a gear schedule changed the gait at
    /// a cycle end, where the two agree).
    fn set_reference(&mut self, reference: Arc<dyn LinkProgram>) {
        self.reference = reference;
    }

    fn inputs(&self) -> &[f64] {
        &self.inputs
    }

    /// e_j = l_j − L_j(t) of the last observation.
    fn errors(&self) -> &[f64] {
        &self.errors
    }

    fn gain(&self) -> f64 {
        self.gain.gain()
    }
}

impl Controller for Tracking {
    /// Integrates k up to the feedback's time and hands the drive the law
    /// u = k (e + κ ė) for the coming step, which the drive solves
    /// implicitly against the gait at the step's end.
    fn control(&mut self, feedback: &Feedback<'_>, command: &mut Command) {
        self.observe(feedback.t, feedback.positions, feedback.velocities);
        command.link_feedback = Some(LinkFeedback {
            gain: self.gain.gain(),
            kappa: self.gain.law().kappa,
        });
    }

    fn gait_changed(&mut self, gait: &Arc<Gait>) {
        self.set_reference(gait.clone());
    }

    fn closed_loop(&self) -> Option<&dyn ClosedLoop> {
        Some(self)
    }
}
