//! Link programs l_j(t) (spec 01 §4): the book's constructed gaits and
//! per-link harmonic programs.
//!
//! - [`constructed`]: the gait construction algorithm of spec 01 §4.4 for any
//!   N ≥ 2 and 1 ≤ a ≤ N − 1, a wave of resting points head→tail or back,
//!   with D¹ (|sin|) or D² (sin²) bumps.
//! - [`harmonic`]: l_j(t) = mean + amplitude·sin^p(2π(t − delay)/T + phase)
//!   per link, held before its onset delay (Examples 2.13–2.15, the 2-point
//!   worm of §4.5).
//! - [`soliton`]: a travelling strain wave through the cells of the
//!   earthworm model (spec 02 §1.4–§1.7).
//! - [`commanded`]: link rates an outer loop (a learning agent) commands
//!   step by step.
//!
//! Both implement [`LinkProgram`], which is all the theory and the drives read.

pub mod commanded;
pub mod constructed;
pub mod drive;
pub mod harmonic;
pub mod shifting;
pub mod soliton;

pub use commanded::CommandedLinks;
pub use constructed::{ConstructedGait, Wave};
pub use drive::{Drive, MimicInput, SineForces};
pub use harmonic::{HarmonicGait, Sine};
pub use shifting::ShiftingGait;
pub use soliton::{Profile, Soliton};

use crate::theory::continuum::StrainField;
use crate::theory::{LinkProgram, LinkState};

/// Any gait the scene can name.
#[derive(Clone, Debug, PartialEq)]
pub enum Gait {
    /// The constructed gait of spec 01 §4.4.
    Constructed(ConstructedGait),
    /// One harmonic program per link.
    Harmonic(HarmonicGait),
    /// A travelling strain wave (spec 02 §1.5–§1.7).
    Soliton(Soliton),
    /// A constructed gait whose gear and stroke a controller changes at
    /// cycle ends.
    Shifting(ShiftingGait),
    /// Link rates commanded step by step (never in a scene file: set on a
    /// running session, see `Session::set_gait`).
    Commanded(CommandedLinks),
}

impl Gait {
    fn program(&self) -> &dyn LinkProgram {
        match self {
            Gait::Constructed(g) => g,
            Gait::Harmonic(g) => g,
            Gait::Soliton(g) => g,
            Gait::Shifting(g) => g,
            Gait::Commanded(g) => g,
        }
    }

    /// The range [min, max] that link `j` (0-based) sweeps over a period.
    pub fn length_range(&self, j: usize) -> (f64, f64) {
        match self {
            Gait::Constructed(g) => g.length_range(j),
            Gait::Harmonic(g) => g.links[j].range(),
            Gait::Soliton(g) => g.length_range(),
            Gait::Shifting(g) => g.length_range(j),
            Gait::Commanded(g) => g.stroke_of(j),
        }
    }

    /// How far a point typically moves in a period: the scale of its speed
    /// times T. Constructed gaits: the stroke ε l0; harmonic ones: the largest
    /// amplitude; strain waves: |ε̂| c T, c the phase speed.
    pub fn stroke(&self) -> f64 {
        match self {
            Gait::Constructed(g) => g.data().amplitude * g.data().rest_length,
            Gait::Harmonic(h) => h
                .links
                .iter()
                .map(|l| l.amplitude.abs())
                .fold(0.0, f64::max),
            Gait::Soliton(s) => s.speed_scale() * s.run_time(),
            Gait::Shifting(g) => g.base().amplitude * g.base().rest_length,
            Gait::Commanded(g) => g.largest_stroke(),
        }
    }
}

impl LinkProgram for Gait {
    fn link_count(&self) -> usize {
        self.program().link_count()
    }
    fn link(&self, j: usize, t: f64) -> LinkState {
        self.program().link(j, t)
    }
    fn links(&self, t: f64, out: &mut Vec<LinkState>) {
        self.program().links(t, out)
    }
    fn next_break(&self, t: f64) -> f64 {
        self.program().next_break(t)
    }
    fn period(&self) -> f64 {
        self.program().period()
    }
    fn periodic_from(&self) -> f64 {
        self.program().periodic_from()
    }
    fn time_scale(&self) -> f64 {
        self.program().time_scale()
    }
    fn resting_fixed_between_breaks(&self) -> bool {
        self.program().resting_fixed_between_breaks()
    }
    fn rates_constant_between_breaks(&self) -> bool {
        self.program().rates_constant_between_breaks()
    }
}
