//! STOKY, the worm in a strongly viscous medium (spec 02 §3.5): the
//! normalised two-point ODE (3.20) and its asymptotic mean speed (3.21).
//!
//! With r = −k(v) v = −k0 v + k1 |v|, k0 = (k− + k+)/2, k1 = (k− − k+)/2,
//! the gait l = l0 [1 + ε (1 − cos Ωt)] and a0 = l0 ε Ω / 2, the centre of
//! mass obeys, with s = Ωt, v* = a0 w(s), M = mΩ/k0 and k = k1/(2 k0):
//!
//! ```text
//! M w' = −w + k ( |w + sin s| + |w − sin s| )                       (3.20)
//! w̄∞ [π − 4k arcsin w̄∞] − 4k sqrt(1 − w̄∞²) = 0                    (3.21)
//! ```
//!
//! (3.21) averages (3.20) over a period, dropping the ripple; the exact
//! motion of any STOKY worm is the kinematic-ground theory
//! ([`super::kinematic_ground`]), which integrates (3.16) itself.

use std::f64::consts::PI;

/// k = ½ (k− − k+)/(k− + k+) ∈ [0, ½] of a viscous law.
pub fn anisotropy(backward: f64, forward: f64) -> f64 {
    0.5 * (backward - forward) / (backward + forward)
}

/// The root w̄∞ ∈ [0, 1] of (3.21), by bisection (the left side rises from
/// −4k at 0 to π − 2πk ≥ 0 at 1).
pub fn asymptotic_speed(k: f64) -> f64 {
    let f = |w: f64| w * (PI - 4.0 * k * w.asin()) - 4.0 * k * (1.0 - w * w).max(0.0).sqrt();
    let (mut lo, mut hi) = (0.0, 1.0);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if f(mid) < 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// The mean actuator power of the periodic state from (3.21), spec 02's
/// corrected form 2 k0 a0² [½ − (2k/π)(arcsin w̄ + w̄ sqrt(1 − w̄²))].
pub fn asymptotic_actuator_power(k: f64, k0: f64, a0: f64) -> f64 {
    let w = asymptotic_speed(k);
    2.0 * k0 * a0 * a0 * (0.5 - (2.0 * k / PI) * (w.asin() + w * (1.0 - w * w).sqrt()))
}

/// The mean of w over the last of `periods` periods (π in s) of (3.20)
/// from w = 0, by classical Runge–Kutta with `steps` steps per period.
pub fn normalised_mean(m: f64, k: f64, periods: usize, steps: usize) -> f64 {
    let rate = |s: f64, w: f64| (-w + k * ((w + s.sin()).abs() + (w - s.sin()).abs())) / m;
    let h = PI / steps as f64;
    let (mut s, mut w, mut mean) = (0.0, 0.0, 0.0);
    for period in 0..periods {
        for _ in 0..steps {
            let k1 = rate(s, w);
            let k2 = rate(s + 0.5 * h, w + 0.5 * h * k1);
            let k3 = rate(s + 0.5 * h, w + 0.5 * h * k2);
            let k4 = rate(s + h, w + h * k3);
            let next = w + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
            if period + 1 == periods {
                mean += 0.5 * (w + next) / steps as f64;
            }
            w = next;
            s += h;
        }
    }
    mean
}
