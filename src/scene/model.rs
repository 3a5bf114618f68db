//! What a validated scene means for the gait, theory and physics layers.

use super::schema::*;
use crate::gait::{ConstructedGait, Gait, HarmonicGait, Sine, Wave};
use crate::theory::thresholds::{Bump, ConstructedGaitData};
use crate::theory::{LinkProgram, WormModel};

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

impl Shape {
    /// Inclination β in radians (0 on flat ground).
    pub fn inclination(&self) -> f64 {
        match self {
            Shape::Flat => 0.0,
            Shape::Slope { degrees } => degrees.to_radians(),
        }
    }
}

impl WormSpec {
    /// The link program of this worm.
    pub fn gait(&self) -> Gait {
        match &self.gait {
            GaitSpec::Constructed {
                resting,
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
                let wave = match wave {
                    WaveSpec::HeadToTail => Wave::HeadToTail,
                    WaveSpec::TailToHead => Wave::TailToHead,
                };
                Gait::Constructed(ConstructedGait::new(data, wave))
            }
            GaitSpec::Links(links) => Gait::Harmonic(HarmonicGait {
                links: links.iter().map(|l| Sine::from(*l)).collect(),
            }),
        }
    }

    /// Membership of each point in the spike set K.
    pub fn spike_mask(&self) -> Vec<bool> {
        match &self.spikes {
            Spikes::All => vec![true; self.points],
            Spikes::Points(list) => (0..self.points).map(|i| list.contains(&i)).collect(),
        }
    }

    /// Γ_i of each point from the scene's loads alone (no slope).
    pub fn loads(&self) -> Vec<f64> {
        match &self.load {
            Load::Uniform(load) => vec![*load; self.points],
            Load::Loads(loads) => loads.clone(),
        }
    }

    /// The theory's worm: loads plus the slope's m g sin β on every point (spec 01 §7).
    pub fn model(&self, physics: &PhysicsSettings, shape: Shape) -> WormModel {
        let slope = self.mass * physics.gravity * shape.inclination().sin();
        WormModel {
            mass: self.mass,
            drag: self.drag,
            loads: self.loads().iter().map(|l| l + slope).collect(),
            spiked: self.spike_mask(),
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
