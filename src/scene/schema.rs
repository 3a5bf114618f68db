//! Serde types of the scene file. Field names and variants are the public
//! contract (the guide's scene reference); every struct and every struct
//! variant of an enum refuses unknown fields.

use std::sync::{Arc, Mutex};

use serde::Deserialize;

use crate::terrain::Profile;

fn default_zero() -> f64 {
    0.0
}

/// An optional field written without `Some(..)`.
fn plain_some<'de, D: serde::Deserializer<'de>, T: Deserialize<'de>>(
    deserializer: D,
) -> Result<Option<T>, D::Error> {
    T::deserialize(deserializer).map(Some)
}

/// A whole scene: terrain, worms, physics settings and output sampling.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    /// Name used in reports and output directories.
    pub name: String,
    /// Simulated time to run (time units of the scene).
    pub duration: f64,
    /// Time step and solver settings.
    #[serde(default)]
    pub physics: PhysicsSettings,
    /// The ground: shape, law, patches.
    #[serde(default)]
    pub terrain: Terrain,
    /// The worms, each its own chain of points.
    pub worms: Vec<WormSpec>,
    /// What the recorder keeps.
    #[serde(default)]
    pub output: Output,
}

/// Time step and solver settings.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct PhysicsSettings {
    /// Fixed step dt. Default 1e-3: the accuracy targets of the product hold
    /// there (kinematic regime 1e-4 relative, skidding ~0.2 %); 1/60 runs
    /// 17× faster with a skidding-regime error of a few percent.
    pub dt: f64,
    /// Projected Gauss–Seidel iterations per step (rapier's internal PGS
    /// iterations in one solver iteration: substeps would put the whole motor
    /// velocity jump into the first substep and let the worm skid inside a
    /// step). Default: see [`PhysicsSettings::pgs_iterations`]. Written as a
    /// plain number (`solver_iterations: 8`), as the scene contract has it.
    #[serde(deserialize_with = "plain_some")]
    pub solver_iterations: Option<usize>,
    /// Gravity g (acceleration, > 0 points down into the ground).
    pub gravity: f64,
    /// Every worm in one rapier world, even a herd's. Worms never touch
    /// each other, so by default `vermis run` steps a herd (more than 10
    /// worms) as groups in parallel; ask for one world when bodies of your
    /// own are to meet several worms.
    pub one_world: bool,
}

impl PhysicsSettings {
    /// The PGS iterations to use: `solver_iterations` if given, else 16 up to
    /// dt = 2e-3 and 32 above. The motors' velocity change per step grows with
    /// dt and the sweeps needed to settle it with it. The same default holds
    /// on every ground: a kinematic worm's ground forces come from the
    /// exact chain solve ([`crate::physics::chain`]), which leaves PGS only
    /// round-off, so spikes that can give way need no more. Measured worst
    /// cases over the acceptance gaits on the f32 build (speed error,
    /// rest-set agreement, Σλ RMS, skidding error; µs per N = 7 step):
    /// - dt = 1e-3: 8 → 5.6e-5, 95.2 %, 2.0 %, 1.9e-3, 10.2 µs;
    ///   16 → 2.4e-5, 98.0 %, 1.1 %, 7.1e-4, 12.2 µs; 32 → 1.7e-5, 98.8 %, 0.7 %, 4.3e-4, 16.9 µs.
    /// - dt = 1/60: 16 → 1.6e-3, 83.6 %, 7.5 %, 1.8e-2; 32 → 1.2e-3, 91.1 %, 2.2 %, 2.2e-2.
    pub fn pgs_iterations(&self) -> usize {
        self.solver_iterations
            .unwrap_or(if self.dt <= 2e-3 { 16 } else { 32 })
    }
}

impl Default for PhysicsSettings {
    fn default() -> Self {
        Self {
            dt: 1e-3,
            solver_iterations: None,
            gravity: 9.81,
            one_world: false,
        }
    }
}

/// The ground: its shape and its law.
#[derive(Clone, Debug, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Terrain {
    /// The profile built from `shape` (see [`Terrain::profile`]).
    #[serde(skip)]
    pub(crate) built: BuiltProfile,
    /// The terrain's shape.
    #[serde(default)]
    pub shape: Shape,
    /// The ground law where no patch is.
    #[serde(default)]
    pub ground: GroundLaw,
    /// Friction patches over `ground` (the first one containing x wins).
    #[serde(default)]
    pub patches: Vec<PatchSpec>,
}

/// Shape of the terrain along the worm's path.
#[derive(Clone, Debug, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub enum Shape {
    /// Level ground.
    #[default]
    Flat,
    /// A straight incline; positive degrees go uphill in the worm's forward
    /// direction and add Γ = m g sin β to every point (spec 01 §7).
    Slope {
        /// β in degrees, |β| < 90.
        degrees: f64,
    },
    /// A profile through measured points (x, y), x strictly increasing:
    /// straight between them. The points ride on it under real gravity,
    /// bending at its vertices; Γ_i = m g sin β(s_i) (spec 02 §2.1).
    Polyline {
        /// The vertices, x increasing.
        points: Vec<(f64, f64)>,
    },
    /// The profile y = h(x) on [from, to], h a formula in x (docs/src/scenes.md:
    /// `+ − * / ^`, parentheses, `sin cos tan exp ln sqrt abs`, `pi`).
    Function {
        /// h(x).
        expr: String,
        /// Left end.
        from: f64,
        /// Right end.
        to: f64,
    },
    /// A `Polyline` read from a CSV file of `x,y` rows (an optional header
    /// line, `#` comments), `path` relative to the scene file: a measured
    /// profile. Validated like a `Polyline`; errors name the file's line.
    File {
        /// The CSV file.
        path: std::path::PathBuf,
        /// Its rows, read when the scene file is loaded ([`Shape::read_file`]).
        #[serde(skip)]
        rows: super::profile_file::ProfileRows,
    },
}

/// The profile of a terrain's shape, built on first use and rebuilt if
/// the shape was changed since (a scene is validated before it is run,
/// and validation builds the profile).
#[derive(Clone, Debug, Default)]
pub struct BuiltProfile(pub(crate) Arc<Mutex<Option<ShapeProfile>>>);

/// A shape and the profile built from it.
pub(crate) type ShapeProfile = (Shape, Arc<Profile>);

/// A cache is no part of a scene's meaning.
impl PartialEq for BuiltProfile {
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

/// The contact law between spiked points and the ground.
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub enum GroundLaw {
    /// Ideal spikes: one-way ratchets, ẋ ≥ 0 with a reaction λ ≥ 0 (spec 01 (2.2), (2.12)).
    #[default]
    Spikes,
    /// Spikes of finite strength λ̂ (spec 01 §4.3, (2.39)): a spike holds while
    /// the force it must carry stays ≤ λ̂; beyond that it gives way and the
    /// point slides backward against λ̂ until it comes to rest again.
    FiniteSpikes {
        /// λ̂.
        strength: f64,
    },
    /// Anisotropic Coulomb friction (COULY, spec 02 §3.2, (3.1)), absolute
    /// forces per contact point as in the book: stiction bounds F0− (holding
    /// against backward motion) and F0+ (against forward motion), sliding
    /// forces F− (while sliding backward) and F+ (while sliding forward).
    /// `static_backward: inf` with the rest 0 is the ideal spike.
    Coulomb {
        /// F0−: the most it holds against backward motion.
        static_backward: f64,
        /// F0+: the most it holds against forward motion.
        static_forward: f64,
        /// F−: friction while sliding backward.
        backward: f64,
        /// F+: friction while sliding forward.
        forward: f64,
    },
    /// Stiction only (STICKY): `Coulomb` with F± = 0.
    Sticky {
        /// F0−: the most it holds against backward motion.
        static_backward: f64,
        /// F0+: the most it holds against forward motion.
        static_forward: f64,
    },
    /// Sliding friction only (SLIDY): `Coulomb` with F0± = 0.
    Slidy {
        /// F−: friction while sliding backward.
        backward: f64,
        /// F+: friction while sliding forward.
        forward: f64,
    },
    /// Anisotropic viscous friction (STOKY, spec 02 §3.5): force −k v with
    /// k = k− (`backward`) for v < 0 and k+ (`forward`) for v > 0.
    Viscous {
        /// k−.
        backward: f64,
        /// k+.
        forward: f64,
    },
    /// No tangential force at all.
    Frictionless,
}

/// A stretch [from, to) of the ground with its own law.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, rename = "Patch")]
pub struct PatchSpec {
    /// Start of the patch, x.
    pub from: f64,
    /// End of the patch (exclusive), x.
    pub to: f64,
    /// Its law.
    pub ground: GroundLaw,
    /// The time window in which the patch holds, `(from: t0, to: t1)`, t1
    /// exclusive and possibly inf; always if left out.
    #[serde(default, deserialize_with = "plain_some")]
    pub during: Option<Window>,
}

/// A time window [from, to).
#[derive(Clone, Copy, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Window {
    /// Start.
    pub from: f64,
    /// End (exclusive; may be inf).
    pub to: f64,
}

/// One worm: a straight chain of `points` equal masses.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, rename = "Worm")]
pub struct WormSpec {
    /// Name used in reports and as the CSV column prefix.
    pub name: String,
    /// N = n + 1 mass points.
    pub points: usize,
    /// Mass m of every point.
    pub mass: f64,
    /// Rest length l0 of a link.
    pub rest_length: f64,
    /// x of the head at t = 0.
    #[serde(default = "default_zero")]
    pub start: f64,
    /// Which points touch the ground law (the set K).
    #[serde(default)]
    pub spikes: Spikes,
    /// Spikes that are off for a while: point i touches no ground law for
    /// t ∈ [from, to) (spec 03 §4.3).
    #[serde(default)]
    pub spike_failures: Vec<SpikeFailureSpec>,
    /// Stokes drag k0 on every point (force per speed).
    #[serde(default = "default_zero")]
    pub drag: f64,
    /// Γ_i: constant backward force on the points.
    #[serde(default)]
    pub load: Load,
    /// The link program: the lengths a kinematic drive prescribes, or the gait
    /// a `Mimic` input realises. Dynamic drives with prescribed forces take
    /// none: their links start at l0.
    #[serde(default, deserialize_with = "plain_some")]
    pub gait: Option<GaitSpec>,
    /// How the links are actuated.
    #[serde(default)]
    pub drive: Drive,
    /// A controller that changes the constructed gait's gear (and stroke)
    /// at cycle ends (spec 02 §2.4–§2.5).
    #[serde(default, deserialize_with = "plain_some")]
    pub control: Option<ControlSpec>,
}

/// A controller of a constructed gait.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, rename = "Control")]
pub enum ControlSpec {
    /// HILLY: gear shift (2.93), brake and throttle (2.94) from a forecast
    /// of the terrain ahead; λ̂ is the ground's spike strength.
    Hilly {
        /// HILLY 1: choose a per cycle.
        #[serde(default)]
        gear_shift: bool,
        /// HILLY 2: brake where the ground falls away.
        #[serde(default)]
        brake: bool,
        /// HILLY 2: throttle ε down where the spikes would be overloaded.
        #[serde(default)]
        throttle: bool,
        /// HILLY 2: brake instead of throttling ε below this share of the
        /// gait's ε, in [0, 0.8) (0, the default, is the book's rule).
        #[serde(default)]
        throttle_floor: f64,
    },
    /// Gears changed at given times, each from the first cycle starting at
    /// or after it.
    GearSchedule(Vec<GearChange>),
    /// A constant brake: the forward sliding friction F+ (and the stiction
    /// F0+ with it) of every spike grows by `friction` for the whole run,
    /// in the simulation and the theory alike (HILLY 2's brake held
    /// fixed, spec 02 §2.5; on ideal spikes a ratchet with forward
    /// friction, spec 02 M4).
    Brake {
        /// F+ added, in force units per point, ≥ 0.
        friction: f64,
    },
}

/// One entry of a `GearSchedule`.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, rename = "Gear")]
pub struct GearChange {
    /// From this time on.
    pub at: f64,
    /// The new a; may be left out when `first_mode` is given.
    #[serde(default)]
    pub resting: usize,
    /// The new gear's A_1 (gaps allowed); default the block {0, …, a − 1}.
    #[serde(default, deserialize_with = "plain_some")]
    pub first_mode: Option<Vec<usize>>,
}

impl GearChange {
    /// The new gear's A_1.
    pub fn first_mode(&self) -> Vec<usize> {
        self.first_mode
            .clone()
            .unwrap_or_else(|| (0..self.resting).collect())
    }
}

/// One entry of `spike_failures`.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, rename = "SpikeFailure")]
pub struct SpikeFailureSpec {
    /// The point (head 0); it must have a spike.
    pub point: usize,
    /// Off from this time.
    pub from: f64,
    /// Until this time (exclusive; `inf` for good).
    pub to: f64,
}

/// The spike set K.
#[derive(Clone, Debug, Default, Deserialize, PartialEq)]
pub enum Spikes {
    /// Every point.
    #[default]
    All,
    /// The listed points (head 0).
    Points(Vec<usize>),
}

/// Γ_i: one number for every point, `Loads([Γ_0, …, Γ_n])`, or the same
/// Γ(t) on every point as `Schedule(points: [(t, Γ), …], interpolate: ..)`.
#[derive(Clone, Debug, PartialEq)]
pub enum Load {
    /// The same Γ on every point.
    Uniform(f64),
    /// Γ_i per point, head first.
    Loads(Vec<f64>),
    /// The same Γ(t) on every point (spec 03 §4.4's hill: 4.14, 6.31, 8.04).
    Schedule(ScheduleSpec),
}

impl Default for Load {
    fn default() -> Self {
        Load::Uniform(0.0)
    }
}

impl<'de> Deserialize<'de> for Load {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct LoadVisitor;
        impl<'de> serde::de::Visitor<'de> for LoadVisitor {
            type Value = Load;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a number (the same load on every point), Loads([Γ_0, ..., Γ_n]) or Schedule(points: [(t, Γ), ...], interpolate: Step | Linear)")
            }
            fn visit_f64<E>(self, v: f64) -> Result<Load, E> {
                Ok(Load::Uniform(v))
            }
            fn visit_i64<E>(self, v: i64) -> Result<Load, E> {
                Ok(Load::Uniform(v as f64))
            }
            fn visit_u64<E>(self, v: u64) -> Result<Load, E> {
                Ok(Load::Uniform(v as f64))
            }
            // ron hands `Loads([..])` over as a one-element tuple holding the list.
            fn visit_seq<A: serde::de::SeqAccess<'de>>(self, mut seq: A) -> Result<Load, A::Error> {
                let loads: Vec<f64> = seq
                    .next_element()?
                    .ok_or_else(|| serde::de::Error::invalid_length(0, &self))?;
                if seq.next_element::<serde::de::IgnoredAny>()?.is_some() {
                    return Err(serde::de::Error::invalid_length(2, &self));
                }
                Ok(Load::Loads(loads))
            }
            fn visit_map<A: serde::de::MapAccess<'de>>(self, map: A) -> Result<Load, A::Error> {
                ScheduleSpec::deserialize(serde::de::value::MapAccessDeserializer::new(map))
                    .map(Load::Schedule)
            }
        }
        deserializer.deserialize_any(LoadVisitor)
    }
}

/// The link program.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, rename = "Gait")]
pub enum GaitSpec {
    /// The gait construction of spec 01 §4.4.
    Constructed {
        /// a: number of resting points per step, 1 ≤ a ≤ N − 1; may be left
        /// out when `first_mode` is given (it is then its size).
        #[serde(default)]
        resting: usize,
        /// A_1, the resting points of the first step, any a of them, gaps
        /// allowed (spec 03 §6.2); default the block {0, …, a − 1}.
        #[serde(default, deserialize_with = "plain_some")]
        first_mode: Option<Vec<usize>>,
        /// Direction of the resting wave.
        #[serde(default)]
        wave: WaveSpec,
        /// ε: relative stroke per step, 0 < ε < 1.
        amplitude: f64,
        /// T: period of the cycle of N steps.
        period: f64,
        /// Bump shape.
        #[serde(default)]
        smoothness: Smoothness,
    },
    /// One harmonic program per link, head link first.
    Links(Vec<SineSpec>),
    /// The inch-worm gait of spec 01 §6.2 (N = 2): l(t) = l0 [1 − amplitude (1 − cos(omega t))].
    Inchworm {
        /// ε.
        amplitude: f64,
        /// ω.
        omega: f64,
    },
    /// A travelling strain wave ε = amplitude · p(wave_number · ξ − omega · t)
    /// (spec 02 §1.5–§1.7) through a body of N cells of length `rest_length`,
    /// the N points at the cell centres (the earthworm model, §1.4).
    Soliton {
        /// ε̂: < 0 a contraction wave, > 0 an extension wave, |ε̂| < 1.
        amplitude: f64,
        /// κ > 0.
        wave_number: f64,
        /// ω > 0.
        omega: f64,
        /// Head to tail or tail to head.
        #[serde(default)]
        direction: WaveSpec,
        /// Reflected at the far end with a phase jump (Example 2.33).
        #[serde(default)]
        reflect: bool,
        /// The strain profile.
        #[serde(default)]
        profile: ProfileSpec,
    },
}

/// The strain profile p of a `Soliton` on [−π, 0].
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq)]
#[serde(rename = "Profile")]
pub enum ProfileSpec {
    /// sin² u, the book's.
    #[default]
    SinSquared,
    /// 16 v² (1 − v)², v = (u + π)/π.
    Quartic,
}

/// Direction of the resting-point wave.
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq)]
pub enum WaveSpec {
    /// The resting (or strain) wave runs from the head to the tail.
    #[default]
    HeadToTail,
    /// It runs from the tail to the head.
    TailToHead,
}

/// Bump shape of a constructed gait.
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq)]
pub enum Smoothness {
    /// sin bumps: C¹ lengths.
    D1,
    /// sin² bumps: C² lengths.
    #[default]
    D2,
}

/// l(t) = mean + amplitude · sin^power(2π (t − delay)/period + phase), held before `delay`.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, rename = "Sine")]
pub struct SineSpec {
    /// Mean length (or force).
    pub mean: f64,
    /// Amplitude.
    pub amplitude: f64,
    /// Period.
    pub period: f64,
    /// Start time; held at the t = 0 value before it.
    #[serde(default = "default_zero")]
    pub delay: f64,
    /// Phase offset (radians).
    #[serde(default = "default_zero")]
    pub phase: f64,
    /// Power of the sine (odd powers keep the sign).
    #[serde(default = "default_power")]
    pub power: u32,
}

fn default_power() -> u32 {
    1
}

/// How the links are actuated.
#[derive(Clone, Debug, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub enum Drive {
    /// Joint motors track the gait's lengths (spec 01 §4, kinematic drive).
    #[default]
    Kinematic,
    /// Prescribed link forces μ_j(t), tension positive (spec 01 §5, dynamic
    /// drive I); the joints only keep the worm straight.
    Force {
        /// μ_j(t), head link first.
        links: Vec<SineSpec>,
    },
    /// Spring c with rest length l0, damper k00 and an input force u_j(t) per
    /// link (spec 01 §6, (2.58)): μ_j = c (l_j − l0) + k00 l̇_j + u_j(t).
    #[serde(rename = "ViscoElastic")]
    ViscoElastic {
        /// Spring constant c: a number or a `Schedule`.
        stiffness: Value,
        /// Damper k00: a number or a `Schedule`.
        damping: Value,
        /// The input force u_j(t).
        input: Input,
    },
}

/// The input force u_j(t) of a visco-elastic drive.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub enum Input {
    /// The gait-mimicking input of spec 01 §6.2 for the worm's gait (N = 2).
    Mimic,
    /// u_j(t) per link.
    Links(Vec<SineSpec>),
    /// λ-tracking of the worm's gait, u = k (e + κ ė) (spec 03 §3).
    Adaptive {
        /// Adaptor 1–5.
        adaptor: AdaptorSpec,
        /// γ > 0.
        gamma: f64,
        /// δ ≥ 0 (Adaptors 4 and 5).
        #[serde(default = "default_zero")]
        delta: f64,
        /// t_d ≥ 0 (Adaptors 4 and 5).
        #[serde(default = "default_zero")]
        hold: f64,
        /// λ > 0.
        tolerance: f64,
        /// The ε < λ trick (Remark 4.2); default λ.
        #[serde(default, deserialize_with = "plain_some")]
        inner: Option<f64>,
        /// κ, the weight of ė.
        #[serde(default = "default_one")]
        kappa: f64,
        /// k(0).
        #[serde(default = "default_zero")]
        gain: f64,
    },
}

fn default_one() -> f64 {
    1.0
}

/// The adaptors of spec 03 §3.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename = "Adaptor")]
pub enum AdaptorSpec {
    /// k̇ = γ d₊².
    A1,
    /// k̇ = γ d₊^½.
    A2,
    /// A1 for d ≥ 1, A2 below.
    A3,
    /// A3 with exponential decay after a hold.
    A4,
    /// A3 with decay weighted by 1 − ‖e‖/ε after a hold.
    A5,
}

/// A worm datum that may change in time: a number, or
/// `Schedule(points: [(t, value), ...], interpolate: Step | Linear)`.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    /// The same at all times.
    Constant(f64),
    /// Given at increasing times.
    Schedule(ScheduleSpec),
}

/// `Schedule(points: [(t, value), ...], interpolate: Step | Linear)`.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, rename = "Schedule")]
pub struct ScheduleSpec {
    /// (t, value), t strictly increasing.
    pub points: Vec<(f64, f64)>,
    /// Between the points; default Step.
    #[serde(default)]
    pub interpolate: InterpolateSpec,
}

/// How a schedule runs between its points.
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq)]
#[serde(rename = "Interpolate")]
pub enum InterpolateSpec {
    /// Each value holds until the next point.
    #[default]
    Step,
    /// Straight lines.
    Linear,
}

impl From<f64> for Value {
    fn from(value: f64) -> Self {
        Value::Constant(value)
    }
}

impl<'de> Deserialize<'de> for Value {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct ValueVisitor;
        impl<'de> serde::de::Visitor<'de> for ValueVisitor {
            type Value = Value;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str(
                    "a number or Schedule(points: [(t, value), ...], interpolate: Step | Linear)",
                )
            }
            fn visit_f64<E>(self, v: f64) -> Result<Value, E> {
                Ok(Value::Constant(v))
            }
            fn visit_i64<E>(self, v: i64) -> Result<Value, E> {
                Ok(Value::Constant(v as f64))
            }
            fn visit_u64<E>(self, v: u64) -> Result<Value, E> {
                Ok(Value::Constant(v as f64))
            }
            fn visit_map<A: serde::de::MapAccess<'de>>(self, map: A) -> Result<Value, A::Error> {
                ScheduleSpec::deserialize(serde::de::value::MapAccessDeserializer::new(map))
                    .map(Value::Schedule)
            }
        }
        deserializer.deserialize_any(ValueVisitor)
    }
}

/// What the recorder keeps.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct Output {
    /// Interval between trajectory samples.
    pub sample_every: f64,
    /// Samples, or the summary statistics only.
    pub record: Recording,
}

impl Default for Output {
    fn default() -> Self {
        Self {
            sample_every: 0.01,
            record: Recording::Samples,
        }
    }
}

/// What a run keeps of its trajectory (`output.record`).
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq)]
pub enum Recording {
    /// A sample every `sample_every` (trajectory.csv, plots, the app).
    #[default]
    Samples,
    /// The report's statistics only: a worm's memory stays bounded for any
    /// duration (herds, optimisers). `vermis run` writes no trajectory.
    Summary,
}
