//! What a validated scene means for the gait, theory and physics layers.

use std::f64::consts::FRAC_PI_2;
use std::path::Path;
use std::sync::Arc;

use super::schema::*;
use crate::control::{AdaptiveLaw, Adaptor, Tracking};
use crate::gait::{
    ConstructedGait, Drive as LinkDrive, Gait, HarmonicGait, MimicInput, Profile, Sine, SineForces,
    Soliton, Wave,
};
use crate::terrain::{self, ProfileError};
use crate::theory::dynamic::DynamicTheory;
use crate::theory::dynamic::{ActuatorInput, Actuators, DynamicModel};
use crate::theory::ground::{Coulomb, GroundLaw as PointLaw, GroundMap, Patch, Viscous};
use crate::theory::kinematic_ground::KinematicGroundTheory;
use crate::theory::kinematics::TerrainLoad;
use crate::theory::thresholds::{Bump, ConstructedGaitData, PeriodScan, scan_period};
use crate::theory::{CentralEquation, ClosedLoop, LinkProgram, WormModel, WormTheory};
use crate::time::{Interpolate, Scheduled, SpikeFailure, SpikeFailures};

impl Value {
    /// The datum as a function of time.
    pub fn scheduled(&self) -> Scheduled {
        match self {
            Value::Constant(value) => Scheduled::Constant(*value),
            Value::Schedule(schedule) => Scheduled::Points {
                points: schedule.points.clone(),
                interpolate: match schedule.interpolate {
                    InterpolateSpec::Step => Interpolate::Step,
                    InterpolateSpec::Linear => Interpolate::Linear,
                },
            },
        }
    }
}

impl ScheduleSpec {
    /// The value at t = 0 (the first point's before it).
    fn at_start(&self) -> f64 {
        Value::Schedule(self.clone()).scheduled().at(0.0)
    }
}

/// The adaptors' names in the scene and in the controller.
const ADAPTORS: [(AdaptorSpec, Adaptor); 5] = [
    (AdaptorSpec::A1, Adaptor::A1),
    (AdaptorSpec::A2, Adaptor::A2),
    (AdaptorSpec::A3, Adaptor::A3),
    (AdaptorSpec::A4, Adaptor::A4),
    (AdaptorSpec::A5, Adaptor::A5),
];

impl From<AdaptiveLaw> for Input {
    /// The `Adaptive(..)` input that has `law` (an edited one, in the app).
    fn from(law: AdaptiveLaw) -> Self {
        let adaptor = ADAPTORS
            .iter()
            .find(|(_, a)| *a == law.adaptor)
            .map_or(AdaptorSpec::A5, |(s, _)| *s);
        Input::Adaptive {
            adaptor,
            gamma: law.gamma,
            delta: law.delta,
            hold: law.hold,
            tolerance: law.tolerance,
            inner: Some(law.inner),
            kappa: law.kappa,
            gain: law.initial_gain,
        }
    }
}

impl Input {
    /// The controller's law, for an `Adaptive` input (`inner` defaults to
    /// the tolerance).
    pub fn adaptive_law(&self) -> Option<AdaptiveLaw> {
        let Input::Adaptive {
            adaptor,
            gamma,
            delta,
            hold,
            tolerance,
            inner,
            kappa,
            gain,
        } = *self
        else {
            return None;
        };
        Some(AdaptiveLaw {
            adaptor: ADAPTORS
                .iter()
                .find(|(spec, _)| *spec == adaptor)
                .map_or(Adaptor::A5, |(_, a)| *a),
            gamma,
            delta,
            hold,
            tolerance,
            inner: inner.unwrap_or(tolerance),
            kappa,
            initial_gain: gain,
        })
    }
}

impl From<SineSpec> for Sine {
    fn from(s: SineSpec) -> Self {
        Sine {
            mean: s.mean,
            amplitude: s.amplitude,
            period: s.period,
            delay: s.delay,
            phase: s.phase,
            power: s.power,
        }
    }
}

impl From<GroundLaw> for PointLaw {
    fn from(law: GroundLaw) -> Self {
        let coulomb = |static_backward, static_forward, backward, forward| {
            PointLaw::Coulomb(Coulomb {
                static_backward,
                static_forward,
                backward,
                forward,
            })
        };
        match law {
            GroundLaw::Spikes => PointLaw::Ratchet,
            GroundLaw::FiniteSpikes { strength } => {
                PointLaw::Coulomb(Coulomb::finite_spike(strength))
            }
            GroundLaw::Coulomb {
                static_backward,
                static_forward,
                backward,
                forward,
            } => coulomb(static_backward, static_forward, backward, forward),
            GroundLaw::Sticky {
                static_backward,
                static_forward,
            } => coulomb(static_backward, static_forward, 0.0, 0.0),
            GroundLaw::Slidy { backward, forward } => coulomb(0.0, 0.0, backward, forward),
            GroundLaw::Viscous { backward, forward } => {
                PointLaw::Viscous(Viscous { backward, forward })
            }
            GroundLaw::Frictionless => PointLaw::Frictionless,
        }
    }
}

impl Terrain {
    /// The ground law along the terrain's arc length s, for the
    /// simulation and the theory alike. Patches are written over x: on a
    /// curve their ends are mapped to arc length here, once; along a
    /// straight terrain a worm's x is its s already.
    pub fn ground_map(&self) -> GroundMap {
        let curve = self.shape.straight_inclination().is_none();
        let profile = curve.then(|| self.profile());
        let along = |x: f64| profile.as_ref().map_or(x, |p| p.arc_length_at(x));
        GroundMap {
            default: self.ground.into(),
            patches: self
                .patches
                .iter()
                .map(|p| Patch {
                    from: along(p.from),
                    to: along(p.to),
                    law: p.ground.into(),
                    during: p.during.map(|w| (w.from, w.to)),
                })
                .collect(),
        }
    }

    /// Whether the ground is spikes (ideal or of finite strength)
    /// everywhere, so that σ and the thresholds of spec 01 describe it.
    pub fn spiky(&self) -> bool {
        matches!(
            self.ground,
            GroundLaw::Spikes | GroundLaw::FiniteSpikes { .. }
        ) && self.patches.is_empty()
    }

    /// Whether every point in K meets the ideal spike everywhere (the
    /// central equation's assumption).
    pub fn all_spikes(&self) -> bool {
        self.ground_map().laws().all(|l| l == PointLaw::Ratchet)
    }
}

impl GroundLaw {
    /// λ̂ of spikes of finite strength.
    pub fn strength(&self) -> Option<f64> {
        match self {
            GroundLaw::FiniteSpikes { strength } => Some(*strength),
            _ => None,
        }
    }
}

impl Shape {
    /// The terrain profile of this shape (refused shapes: see
    /// [`ProfileError`]).
    pub fn profile(&self) -> Result<terrain::Profile, ProfileError> {
        match self {
            Shape::Flat => Ok(terrain::Profile::flat()),
            Shape::Slope { degrees } => Ok(terrain::Profile::line(degrees.to_radians())),
            Shape::Polyline { points } => terrain::Profile::polyline(points),
            Shape::Function { expr, from, to } => terrain::Profile::function(expr, *from, *to),
            Shape::File { rows, .. } => terrain::Profile::polyline(&rows.points),
        }
    }

    /// Reads a `File` shape's rows, its path relative to `scene_file`'s
    /// folder (other shapes have nothing to read): [`crate::scene::Scene::load`]
    /// does it, a scene built in code calls it itself.
    pub fn read_file(&mut self, scene_file: &Path) -> Result<(), String> {
        self.read_file_with(scene_file, &mut super::profile_file::read)
    }

    /// [`Shape::read_file`] with the rows read by `read` (the path in the
    /// scene, the scene file).
    pub fn read_file_with(
        &mut self,
        scene_file: &Path,
        read: &mut super::profile_file::Reader<'_>,
    ) -> Result<(), String> {
        if let Shape::File { path, rows } = self {
            *rows = read(path, scene_file)?;
        }
        Ok(())
    }

    /// β of a straight shape (0 on Flat, the Slope's angle), `None` for a
    /// curved one. A straight shape is simulated in the frame of its line,
    /// with gravity tilted (spec 01 §7); a curved one in the plane.
    pub fn straight_inclination(&self) -> Option<f64> {
        match self {
            Shape::Flat => Some(0.0),
            Shape::Slope { degrees } => Some(degrees.to_radians()),
            Shape::Polyline { .. } | Shape::Function { .. } | Shape::File { .. } => None,
        }
    }
}

impl Terrain {
    /// The profile of `shape`, built once and shared (nothing
    /// re-derives it). Validation has built it already; a shape changed
    /// in code since is rebuilt, and one that is invalid (a scene that was
    /// never validated) falls back to flat ground.
    pub fn profile(&self) -> Arc<terrain::Profile> {
        let mut cache = self.built.0.lock().unwrap_or_else(|e| e.into_inner());
        match cache.as_ref() {
            Some((shape, profile)) if *shape == self.shape => Arc::clone(profile),
            _ => {
                let profile = Arc::new(
                    self.shape
                        .profile()
                        .unwrap_or_else(|_| terrain::Profile::flat()),
                );
                *cache = Some((self.shape.clone(), Arc::clone(&profile)));
                profile
            }
        }
    }
}

impl WormSpec {
    /// The link program of this worm. Without a gait (dynamic drives with
    /// prescribed forces) every link holds l0, with the input's period.
    pub fn gait(&self) -> Gait {
        let Some(spec) = &self.gait else {
            let held = Sine {
                mean: self.rest_length,
                amplitude: 0.0,
                period: self.drive_period(),
                delay: 0.0,
                phase: 0.0,
                power: 1,
            };
            return Gait::Harmonic(HarmonicGait {
                links: vec![held; self.points - 1],
            });
        };
        match spec {
            GaitSpec::Inchworm { amplitude, omega } => Gait::Harmonic(HarmonicGait {
                links: vec![Sine {
                    mean: self.rest_length * (1.0 - amplitude),
                    amplitude: self.rest_length * amplitude,
                    period: std::f64::consts::TAU / omega,
                    delay: 0.0,
                    phase: FRAC_PI_2,
                    power: 1,
                }],
            }),
            GaitSpec::Constructed {
                resting,
                first_mode,
                wave,
                amplitude,
                period,
                smoothness,
            } => {
                let data = ConstructedGaitData {
                    points: self.points,
                    resting: *resting,
                    amplitude: *amplitude,
                    rest_length: self.rest_length,
                    period: *period,
                    bump: match smoothness {
                        Smoothness::D1 => Bump::D1,
                        Smoothness::D2 => Bump::D2,
                    },
                };
                let first_mode = first_mode
                    .clone()
                    .unwrap_or_else(|| (0..*resting).collect());
                Gait::Constructed(ConstructedGait::with_first_mode(
                    data,
                    wave_of(*wave),
                    first_mode,
                ))
            }
            GaitSpec::Links(links) => Gait::Harmonic(HarmonicGait {
                links: links.iter().map(|l| Sine::from(*l)).collect(),
            }),
            GaitSpec::Soliton {
                amplitude,
                wave_number,
                omega,
                direction,
                reflect,
                profile,
            } => Gait::Soliton(Soliton {
                profile: match profile {
                    ProfileSpec::SinSquared => Profile::SinSquared,
                    ProfileSpec::Quartic => Profile::Quartic,
                },
                amplitude: *amplitude,
                wave_number: *wave_number,
                omega: *omega,
                direction: wave_of(*direction),
                reflect: *reflect,
                cells: self.points,
                cell_length: self.rest_length,
            }),
        }
    }

    /// The longest period among the prescribed input forces (1 if there are none).
    pub fn drive_period(&self) -> f64 {
        let links = match &self.drive {
            Drive::Force { links }
            | Drive::ViscoElastic {
                input: Input::Links(links),
                ..
            } => links.as_slice(),
            _ => &[],
        };
        let period = links.iter().map(|l| l.period).fold(0.0, f64::max);
        if period > 0.0 { period } else { 1.0 }
    }

    /// The gait-mimicking input u_mimic(t) of an inch-worm on visco-elastic
    /// actuators (spec 03 §1.2): what a `Mimic` input applies, and what an
    /// adaptive input's u should approach. None for other worms.
    pub fn mimic(&self, gait: &Arc<Gait>, model: &WormModel) -> Option<MimicInput> {
        match &self.drive {
            Drive::ViscoElastic {
                stiffness, damping, ..
            } if self.points == 2 => Some(self.mimic_input(gait, model, stiffness, damping)),
            _ => None,
        }
    }

    fn mimic_input(
        &self,
        gait: &Arc<Gait>,
        model: &WormModel,
        stiffness: &Value,
        damping: &Value,
    ) -> MimicInput {
        MimicInput {
            gait: Arc::clone(gait),
            mass: self.mass,
            drag: self.drag,
            load: model.mean_load(),
            stiffness: stiffness.scheduled(),
            damping: damping.scheduled(),
            rest_length: self.rest_length,
        }
    }

    /// The adaptive controller's law, under an `Adaptive` input.
    pub fn adaptive_law(&self) -> Option<AdaptiveLaw> {
        match &self.drive {
            Drive::ViscoElastic { input, .. } => input.adaptive_law(),
            _ => None,
        }
    }

    /// A fresh λ-tracking loop on `gait`, under an `Adaptive` input (spec
    /// 03 §3): the simulation and the reference integrator each run their
    /// own, on their own state.
    pub fn tracking(&self, gait: &Arc<Gait>) -> Option<Tracking> {
        self.adaptive_law()
            .map(|law| Tracking::new(law, gait.clone()))
    }

    /// The link drive, with the gait it mimics or tracks where it has one
    /// and the worm's Γ* (slope included) for the mimicking input.
    pub fn drive(&self, gait: &Arc<Gait>, model: &WormModel) -> LinkDrive {
        let (stiffness, damping, input) = match &self.drive {
            Drive::Kinematic => return LinkDrive::Kinematic,
            Drive::Force { links } => (
                Scheduled::Constant(0.0),
                Scheduled::Constant(0.0),
                ActuatorInput::Open(Arc::new(sine_forces(links))),
            ),
            Drive::ViscoElastic {
                stiffness,
                damping,
                input,
            } => {
                let mimic = self.mimic_input(gait, model, stiffness, damping);
                let (stiffness, damping) = (stiffness.scheduled(), damping.scheduled());
                let input = match (input.adaptive_law(), input) {
                    (Some(_), _) => ActuatorInput::Closed,
                    (None, Input::Links(links)) => {
                        ActuatorInput::Open(Arc::new(sine_forces(links)))
                    }
                    (None, _) => ActuatorInput::Open(Arc::new(mimic)),
                };
                (stiffness, damping, input)
            }
        };
        LinkDrive::Actuated(Actuators {
            stiffness,
            damping,
            rest_length: self.rest_length,
            input,
        })
    }

    /// The dynamic-drive model of this worm, if its drive is dynamic.
    pub fn dynamic_model(&self, scene: &Scene, gait: &Arc<Gait>) -> Option<DynamicModel> {
        let model = self.model(&scene.physics, &scene.terrain);
        match self.drive(gait, &model) {
            LinkDrive::Kinematic => None,
            LinkDrive::Actuated(actuators) => Some(DynamicModel {
                mass: self.mass,
                drag: self.drag,
                ground: scene.terrain.ground_map(),
                contact: self.spike_mask(),
                failures: self.failures(),
                loads: model.loads,
                terrain: model.terrain,
                load_change: self.load_change(),
                changes: self.events(&scene.terrain).iter().map(|e| e.t).collect(),
                actuators,
            }),
        }
    }

    /// Initial position of every point: the head at `start`, links at the
    /// gait's l_j(0). Positions are arc lengths along the terrain (x on
    /// Flat): on a curve the links' l_j are the arcs between the points'
    /// feet, as in the book's HILLY (spec 02 §2.1).
    pub fn initial_positions(&self, gait: &Gait) -> Vec<f64> {
        let mut positions = vec![self.start];
        for j in 0..gait.link_count() {
            positions.push(positions[j] - gait.link(j, 0.0).length);
        }
        positions
    }

    /// F+ of a constant `Brake` (0 without one).
    pub fn brake_friction(&self) -> f64 {
        match self.control {
            Some(ControlSpec::Brake { friction }) => friction,
            _ => 0.0,
        }
    }

    /// The spikes that are off for a while.
    pub fn failures(&self) -> SpikeFailures {
        SpikeFailures(
            self.spike_failures
                .iter()
                .map(|f| SpikeFailure {
                    point: f.point,
                    from: f.from,
                    to: f.to,
                })
                .collect(),
        )
    }

    /// Membership of each point in the spike set K.
    pub fn spike_mask(&self) -> Vec<bool> {
        match &self.spikes {
            Spikes::All => vec![true; self.points],
            Spikes::Points(list) => (0..self.points).map(|i| list.contains(&i)).collect(),
        }
    }

    /// Γ_i of each point from the scene's loads alone (no slope); a load
    /// Schedule's value at t = 0.
    pub fn loads(&self) -> Vec<f64> {
        match &self.load {
            Load::Uniform(load) => vec![*load; self.points],
            Load::Loads(loads) => loads.clone(),
            Load::Schedule(schedule) => vec![schedule.at_start(); self.points],
        }
    }

    /// How a load Schedule's Γ(t) differs from its t = 0 value (added to
    /// every point by the dynamic drives' theory and the simulation); 0 for
    /// constant loads.
    pub fn load_change(&self) -> Scheduled {
        match &self.load {
            Load::Schedule(schedule) => {
                let start = schedule.at_start();
                let changed = ScheduleSpec {
                    points: schedule
                        .points
                        .iter()
                        .map(|&(t, v)| (t, v - start))
                        .collect(),
                    interpolate: schedule.interpolate,
                };
                Value::Schedule(changed).scheduled()
            }
            _ => Scheduled::Constant(0.0),
        }
    }

    /// The theory's worm: loads plus a straight slope's m g sin β on every
    /// point (spec 01 §7). On a curved terrain the weight's share depends
    /// on where each point is and is added by the theory itself (spec 02 §2.1).
    pub fn model(&self, physics: &PhysicsSettings, terrain: &Terrain) -> WormModel {
        let beta = terrain.shape.straight_inclination().unwrap_or(0.0);
        let slope = self.mass * physics.gravity * beta.sin();
        let weight = self.mass * physics.gravity;
        let on_curve = terrain.shape.straight_inclination().is_none().then(|| {
            let profile = terrain.profile();
            TerrainLoad(Arc::new(move |s| weight * profile.at(s).sin_beta()))
        });
        WormModel {
            mass: self.mass,
            drag: self.drag,
            loads: self.loads().iter().map(|l| l + slope).collect(),
            spiked: self.spike_mask(),
            terrain: on_curve,
        }
    }

    /// Start of the averaging window of `mean_speed`: the first whole period
    /// is a transient, and so is any time before every link has started.
    pub fn gait_settle_time(&self) -> f64 {
        let gait = self.gait();
        let period = gait.period();
        period * (gait.periodic_from() / period).ceil().max(1.0)
    }
}

fn wave_of(wave: WaveSpec) -> Wave {
    match wave {
        WaveSpec::HeadToTail => Wave::HeadToTail,
        WaveSpec::TailToHead => Wave::TailToHead,
    }
}

fn sine_forces(links: &[SineSpec]) -> SineForces {
    SineForces(links.iter().map(|l| Sine::from(*l)).collect())
}

/// PGS iterations of a world whose worms are all kinematic, unless the
/// scene sets them: their chain solve leaves PGS only round-off (and a
/// user's bodies), so more sweeps change nothing measurable (1 to 16
/// sweeps agree to 1e-9 on the shipped scenes; each costs ~6 % of a
/// 200-cell step).
pub const KINEMATIC_PGS_ITERATIONS: usize = 4;

impl Scene {
    /// The PGS iterations of the world: the scene's `solver_iterations`,
    /// else [`KINEMATIC_PGS_ITERATIONS`] where every worm's drive is
    /// kinematic, else the dt rule of
    /// [`super::PhysicsSettings::pgs_iterations`] (dynamic drives' links
    /// are springs that PGS settles sweep by sweep).
    pub fn pgs_iterations(&self) -> usize {
        let kinematic = self.worms.iter().all(|w| w.drive == Drive::Kinematic);
        match self.physics.solver_iterations {
            None if kinematic => KINEMATIC_PGS_ITERATIONS,
            _ => self.physics.pgs_iterations(),
        }
    }

    /// Fills what the file may leave out and follows from what it says: a
    /// gear's a from its `first_mode`, in the gait and in a gear schedule.
    pub fn fill_defaults(&mut self) {
        let fill = |resting: &mut usize, first: &Option<Vec<usize>>| {
            if let Some(first) = first
                && *resting == 0
            {
                *resting = first.len();
            }
        };
        for worm in &mut self.worms {
            if let Some(GaitSpec::Constructed {
                resting,
                first_mode,
                ..
            }) = &mut worm.gait
            {
                fill(resting, first_mode);
            }
            if let Some(ControlSpec::GearSchedule(changes)) = &mut worm.control {
                for change in changes {
                    fill(&mut change.resting, &change.first_mode);
                }
            }
        }
    }

    /// The theory of worm `w`: the central equation under kinematic drive,
    /// the reference integrator under a dynamic drive.
    pub fn worm_theory(&self, w: usize, gait: &Arc<Gait>) -> WormTheory {
        self.worm_theory_scanned(w, gait, None)
    }

    /// [`Self::worm_theory`] with the gait's period scan at hand if the
    /// caller has it (the central equation reads it to move in closed form
    /// where the worm provably never skids; without it, it scans).
    pub fn worm_theory_scanned(
        &self,
        w: usize,
        gait: &Arc<Gait>,
        scan: Option<&PeriodScan>,
    ) -> WormTheory {
        let spec = &self.worms[w];
        let brake = spec.brake_friction();
        let mut theory = match spec.dynamic_model(self, gait) {
            Some(model) => WormTheory::Dynamic(DynamicTheory::new(
                model,
                spec.initial_positions(gait),
                gait.period(),
                spec.tracking(gait)
                    .map(|tracking| Box::new(tracking) as Box<dyn ClosedLoop>),
            )),
            None => {
                let model = spec.model(&self.physics, &self.terrain);
                let program: Arc<dyn LinkProgram> = gait.clone();
                if self.terrain.all_spikes() && brake == 0.0 {
                    let scan = scan
                        .copied()
                        .unwrap_or_else(|| scan_period(gait.as_ref(), &model));
                    WormTheory::Kinematic(
                        CentralEquation::new(model, program, spec.start)
                            .beside_steps_of(self.physics.dt)
                            .closed_form_without_skidding(&scan),
                    )
                } else {
                    WormTheory::Ground(KinematicGroundTheory::new(
                        model,
                        self.terrain.ground_map(),
                        program,
                        spec.start,
                    ))
                }
            }
        };
        theory.set_brake(brake);
        theory
    }

    /// The name of the theory worm `w` is compared with (`report.json`'s
    /// `theory.model`): the ground (`spiky`, `finite-spikes`, `couly`,
    /// `sticky`, `slidy`, `stoky`, `patches`, `frictionless`) and the drive
    /// (on spikes `kinematic` or `skidding` by the sign of σ_min; on other
    /// ground `kinematic-drive`; `force`, `viscoelastic`).
    pub fn theory_model(&self, w: usize, sigma_min: f64) -> String {
        let ground = match self.terrain.ground {
            _ if !self.terrain.patches.is_empty() => "patches",
            GroundLaw::Spikes => "spiky",
            GroundLaw::FiniteSpikes { .. } => "finite-spikes",
            GroundLaw::Coulomb { .. } => "couly",
            GroundLaw::Sticky { .. } => "sticky",
            GroundLaw::Slidy { .. } => "slidy",
            GroundLaw::Viscous { .. } => "stoky",
            GroundLaw::Frictionless => "frictionless",
        };
        let braked = self.worms[w].brake_friction() > 0.0;
        let drive = match &self.worms[w].drive {
            Drive::Kinematic if braked => "braked-kinematic-drive",
            Drive::Kinematic if !self.terrain.spiky() => "kinematic-drive",
            Drive::Kinematic if sigma_min >= 0.0 => "kinematic",
            Drive::Kinematic => "skidding",
            Drive::Force { .. } => "force",
            Drive::ViscoElastic { .. } => "viscoelastic",
        };
        format!("{ground}-{drive}")
    }
}
