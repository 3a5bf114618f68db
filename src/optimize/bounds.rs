//! Box bounds by a transform (Hansen's tutorial §B.3: repair by a
//! transformation, never by clipping, which piles samples on the bound and
//! stalls the step size). CMA-ES searches an unbounded coordinate y per
//! parameter; a parameter's value is LO + (HI − LO)·f(y), where f is the
//! periodic triangle wave that is the identity on [0, 1] and reflects at
//! its ends: f(y) = y on [0, 1], 2 − y on [1, 2], period 2. Inside the box
//! the search sees the objective unchanged, a sample beyond a bound lands
//! as far inside as it went outside, and the map is continuous, so an
//! optimum on a bound is approached from both sides (pycma's BoundTransform
//! is the same idea with quadratic pieces at the ends).

/// The reflecting wave: y ↦ [0, 1], the identity on [0, 1].
pub fn reflect(y: f64) -> f64 {
    let t = y.rem_euclid(2.0);
    if t <= 1.0 { t } else { 2.0 - t }
}

/// The value in [lo, hi] of the search coordinate y.
pub fn to_box(y: f64, lo: f64, hi: f64) -> f64 {
    (lo + (hi - lo) * reflect(y)).clamp(lo, hi)
}
