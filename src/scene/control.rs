//! The controllers a scene asks for: for every controlled worm one
//! instance on the simulation's state and one on the theory's, each
//! changing its own gait (built here, as the scene builds everything else).

use std::sync::Arc;

use super::{ControlSpec, Scene};
use crate::control::{GearController, Hilly, HillyWorm, Rule, Tools};
use crate::gait::{Gait, ShiftingGait};
use crate::theory::thresholds::ConstructedGaitData;
use crate::time::GearSchedule;

/// The simulation's and the theory's controller of one worm.
#[derive(Clone)]
pub struct WormControl {
    /// On the simulation's centre of mass.
    pub sim: GearController,
    /// On the theory's.
    pub theory: GearController,
}

impl WormControl {
    /// The controllers of worm `w`, and the gait they start from; `None` if
    /// the worm has no controller (a validated scene's controlled worm has a
    /// constructed gait).
    pub fn of(scene: &Scene, w: usize) -> Option<(Self, Gait)> {
        let spec = &scene.worms[w];
        let (Some(control), Gait::Constructed(first)) = (&spec.control, spec.gait()) else {
            return None;
        };
        let ConstructedGaitData {
            resting,
            amplitude,
            period,
            ..
        } = *first.data();
        let gait = ShiftingGait::new(first);
        let rule = match control {
            ControlSpec::Hilly {
                gear_shift,
                brake,
                throttle,
                throttle_floor,
            } => {
                let model = spec.model(&scene.physics, &scene.terrain);
                let constant = model.mean_load();
                let terrain = model.terrain.clone();
                let load =
                    Arc::new(move |s: f64| constant + terrain.as_ref().map_or(0.0, |t| (t.0)(s)));
                let worm = HillyWorm {
                    points: spec.points,
                    mass: spec.mass,
                    rest_length: spec.rest_length,
                    amplitude,
                    period,
                    strength: scene.terrain.ground.strength().unwrap_or(f64::INFINITY),
                };
                let tools = Tools {
                    gear_shift: *gear_shift,
                    brake: *brake,
                    throttle: *throttle,
                    throttle_floor: *throttle_floor,
                };
                Rule::Hilly(Hilly::new(worm, tools, resting), load)
            }
            // A constant brake is part of the worm's law from the start
            // (world and theory), not a gear controller.
            ControlSpec::Brake { .. } => return None,
            ControlSpec::GearSchedule(changes) => Rule::Schedule(GearSchedule::new(
                changes.iter().map(|c| (c.at, c.first_mode())).collect(),
            )),
        };
        let controller = GearController::new(rule, gait.clone());
        Some((
            Self {
                sim: controller.clone(),
                theory: controller,
            },
            Gait::Shifting(gait),
        ))
    }
}
