//! `vermis.Simulation`: one scene stepped from Python, its state as numpy
//! arrays.

use numpy::{PyArrayDyn, PyReadonlyArrayDyn};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use crate::arrays::{flat, shaped};
use crate::errors::simulation_error;
use crate::run::report_dict;
use crate::scene::Scene;
use crate::stepper::Stepper;

/// A scene's simulation, stepped from Python, with its theory beside it.
///
/// State arrays have shape (worms, points): row w is the scene's worm w,
/// head (point 0) first. They are along the ground: x_i is a point's arc
/// length along the terrain (x on flat ground and slopes), forward
/// positive; a worm with fewer points than the widest has NaN in the rest
/// of its row.
#[pyclass(module = "vermis")]
pub struct Simulation {
    pub stepper: Stepper,
}

impl Simulation {
    fn points_shape(&self) -> [usize; 2] {
        [self.stepper.points.len(), self.stepper.width]
    }

    fn links_shape(&self) -> [usize; 2] {
        [
            self.stepper.points.len(),
            self.stepper.width.saturating_sub(1),
        ]
    }

    fn per_point<'py>(
        &self,
        py: Python<'py>,
        value: impl Fn(usize, usize) -> f64,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let mut out = Vec::new();
        self.stepper.fill(&mut out, value);
        shaped(py, out, &self.points_shape())
    }
}

#[pymethods]
impl Simulation {
    /// The scene's worlds at t = 0.
    #[new]
    fn new(py: Python<'_>, scene: PyRef<'_, Scene>) -> Self {
        let valid = scene.valid.clone();
        drop(scene);
        Self {
            stepper: py.detach(|| Stepper::new(valid)),
        }
    }

    /// Steps `n` times (fewer at the run's end), without holding the GIL.
    /// Returns whether the run goes on; raises SimulationError on a
    /// blow-up.
    #[pyo3(signature = (n = 1))]
    fn step(&mut self, py: Python<'_>, n: u64) -> PyResult<bool> {
        let stepper = &mut self.stepper;
        py.detach(|| stepper.advance(n))
            .map_err(|e| simulation_error(&e))?;
        Ok(self.stepper.session.is_running())
    }

    /// Simulated time, s.
    #[getter]
    fn t(&self) -> f64 {
        self.stepper.session.world.time()
    }

    /// Steps taken.
    #[getter]
    fn steps(&self) -> u64 {
        self.stepper.session.world.steps()
    }

    /// Steps the whole run takes (duration / dt).
    #[getter]
    fn total_steps(&self) -> u64 {
        self.stepper.session.total_steps()
    }

    /// The time step, s.
    #[getter]
    fn dt(&self) -> f64 {
        self.stepper.session.world.dt()
    }

    /// True until the duration is reached (or the run blew up).
    #[getter]
    fn running(&self) -> bool {
        self.stepper.session.is_running()
    }

    /// x_i, m along the ground, shape (worms, points).
    #[getter]
    fn positions<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let latest = &self.stepper.session.latest;
        self.per_point(py, |w, i| latest[w].positions[i])
    }

    /// ẋ_i, m/s along the ground, shape (worms, points).
    #[getter]
    fn velocities<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let latest = &self.stepper.session.latest;
        self.per_point(py, |w, i| latest[w].velocities[i])
    }

    /// Each point's mode, int8 of shape (worms, points): 0 free (the
    /// ground law does not hold it), 1 resting, 2 sliding; −1 past a
    /// worm's points.
    #[getter]
    fn modes<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<i8>>> {
        shaped(py, self.stepper.modes(), &self.points_shape())
    }

    /// The ground's reaction on each point along it, N (the spike force
    /// λ_i ≥ 0 holding it back; 0 for points without spikes), shape
    /// (worms, points).
    #[getter]
    fn ground_forces<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let latest = &self.stepper.session.latest;
        self.per_point(py, |w, i| latest[w].spike_forces[i])
    }

    /// The points' centres in the plane (x right, y up), m, shape
    /// (worms, points, 2).
    #[getter]
    fn plane_positions<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let (worms, width) = (self.stepper.points.len(), self.stepper.width);
        let mut out = Vec::with_capacity(worms * width * 2);
        for (w, &n) in self.stepper.points.iter().enumerate() {
            for i in 0..width {
                let world = &self.stepper.session.world;
                let (centre, _) = match i < n {
                    // A point of the worm: its body is in the world.
                    true => (world.point_in_plane(w, i))
                        .map_err(|e| PyValueError::new_err(e.to_string()))?,
                    false => Default::default(),
                };
                out.extend([centre.x, centre.y].map(|c| if i < n { c } else { f64::NAN }));
            }
        }
        shaped(py, out, &[worms, width, 2])
    }

    /// The theory's x_i of the same worms (the scene's drive, without the
    /// forces set from Python), shape (worms, points).
    #[getter]
    fn theory_positions<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        shaped(py, self.stepper.theory(false), &self.points_shape())
    }

    /// The theory's ẋ_i, shape (worms, points).
    #[getter]
    fn theory_velocities<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        shaped(py, self.stepper.theory(true), &self.points_shape())
    }

    /// Link forces μ_j, N, tension positive, shape (worms, points − 1).
    #[getter]
    fn link_forces<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let latest = &self.stepper.session.latest;
        let width = self.stepper.width.saturating_sub(1);
        let mut out = Vec::new();
        for (w, &n) in self.stepper.points.iter().enumerate() {
            out.extend((0..width).map(|j| match j + 1 < n {
                true => latest[w].link_forces[j],
                false => f64::NAN,
            }));
        }
        shaped(py, out, &self.links_shape())
    }

    /// Forces along the ground on every point from the next step on, N,
    /// forward positive, shape (worms, points); they stay until set again.
    fn set_point_forces(&mut self, forces: PyReadonlyArrayDyn<'_, f64>) -> PyResult<()> {
        let forces = flat(&forces, &self.points_shape(), "set_point_forces")?;
        self.stepper.set_point_forces(&forces);
        Ok(())
    }

    /// Input forces u_j on every link from the next step on, N, tension
    /// positive (pulling its points together), on top of the drive's own;
    /// shape (worms, points − 1). Only for dynamic drives (`Force`,
    /// `ViscoElastic`): a kinematic drive's motors would cancel them.
    fn set_link_inputs(&mut self, inputs: PyReadonlyArrayDyn<'_, f64>) -> PyResult<()> {
        if let Some(w) = (0..self.stepper.points.len()).find(|&w| self.stepper.is_kinematic(w)) {
            return Err(PyValueError::new_err(format!(
                "set_link_inputs: worm {w} has a kinematic drive, whose motors set the lengths; use set_link_rates"
            )));
        }
        let inputs = flat(&inputs, &self.links_shape(), "set_link_inputs")?;
        self.stepper.set_link_inputs(&inputs);
        Ok(())
    }

    /// Rates l̇_j of every link from the next step on, m/s, shape
    /// (worms, points − 1): each link moves at its rate until set again,
    /// and stops at the ends of the scene gait's stroke. Only for the
    /// kinematic drive; the theory follows the same rates.
    fn set_link_rates(&mut self, rates: PyReadonlyArrayDyn<'_, f64>) -> PyResult<()> {
        if let Some(w) = (0..self.stepper.points.len()).find(|&w| !self.stepper.is_kinematic(w)) {
            return Err(PyValueError::new_err(format!(
                "set_link_rates: worm {w} has a dynamic drive; use set_link_inputs"
            )));
        }
        let rates = flat(&rates, &self.links_shape(), "set_link_rates")?;
        let width = self.stepper.width - 1;
        for w in 0..self.stepper.points.len() {
            self.stepper
                .set_link_rates(w, &rates[w * width..(w + 1) * width])
                .map_err(|e| PyValueError::new_err(format!("set_link_rates: {e}")))?;
        }
        Ok(())
    }

    /// Brakes every spike of every worm from the next step on: their
    /// forward sliding friction F+ (and stiction F0+) grow by `friction`,
    /// N, in the simulation and in its theory alike, as a scene's
    /// `control: Brake(friction: F)` does from t = 0; 0 releases it.
    /// ValueError, with nothing changed, for F < 0, a NaN or an infinity,
    /// or a worm whose ground or drive cannot take a brake.
    fn set_brake(&mut self, friction: f64) -> PyResult<()> {
        let session = &mut self.stepper.session;
        let worms = 0..session.world.worms.len();
        for w in worms.clone() {
            session
                .world
                .check_brake(w, friction)
                .map_err(|e| PyValueError::new_err(format!("set_brake: {e}")))?;
        }
        for w in worms {
            session
                .set_brake(w, friction)
                .map_err(|e| PyValueError::new_err(format!("set_brake: {e}")))?;
        }
        Ok(())
    }

    /// Each worm's actuator work since the last call, J (∫ −Σ μ_j l̇_j dt
    /// over the steps), shape (worms,).
    fn take_work<'py>(&mut self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let worms = self.stepper.points.len();
        let values = (0..worms).map(|w| self.stepper.take_work(w)).collect();
        shaped(py, values, &[worms])
    }

    /// Each worm's actuator energy since the last call, J (∫ Σ_j |μ_j l̇_j| dt
    /// over the steps: what the links spend pushing or braking, none of it
    /// recovered), shape (worms,).
    fn take_energy<'py>(&mut self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let worms = self.stepper.points.len();
        let values = (0..worms).map(|w| self.stepper.take_energy(w)).collect();
        shaped(py, values, &[worms])
    }

    /// The link rates, m/s, shape (worms, points − 1), that take every
    /// kinematic worm's links from their lengths now to those of the
    /// scene's own gait `span` s later: that gait's mean rates over the
    /// span, as `set_link_rates` takes them (NaN for a dynamic drive's
    /// worm). ValueError for a span that is not positive and finite.
    fn gait_rates<'py>(&self, py: Python<'py>, span: f64) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        if !(span.is_finite() && span > 0.0) {
            return Err(PyValueError::new_err(format!(
                "gait_rates: span {span} must be a positive number of seconds"
            )));
        }
        let [worms, width] = self.links_shape();
        let mut values = vec![f64::NAN; worms * width];
        for w in (0..worms).filter(|&w| self.stepper.is_kinematic(w)) {
            let rates = self.stepper.gait_rates(w, span);
            values[w * width..w * width + rates.len()].copy_from_slice(&rates);
        }
        shaped(py, values, &[worms, width])
    }

    /// The simulation now as an RGB image of `width` × `height` pixels,
    /// shape (height, width, 3), uint8, drawn as `vermis run --animate`
    /// draws its frames (the first worm centred; the scale never shrinks
    /// between this simulation's frames).
    #[pyo3(signature = (width = 640, height = 360))]
    fn render<'py>(
        &mut self,
        py: Python<'py>,
        width: u32,
        height: u32,
    ) -> PyResult<Bound<'py, PyArrayDyn<u8>>> {
        crate::arrays::frame(py, &mut self.stepper, (width, height))
    }

    /// What each worm's own drive does over a period, per link: the largest
    /// rate |l̇| of any of its links (kinematic drive, m/s; the same for all)
    /// or each link's largest |u_j| (dynamic, N), shape (worms, points − 1):
    /// the scale of actions in its place.
    #[getter]
    fn action_scale<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let width = self.stepper.width.saturating_sub(1);
        let values = (self.stepper.bounds.iter())
            .flat_map(|b| (0..width).map(|j| b.scale.get(j).copied().unwrap_or(f64::NAN)))
            .collect();
        shaped(py, values, &self.links_shape())
    }

    /// [min, max] of every link's length under the scene's gait, m, shape
    /// (worms, points − 1, 2): where commanded rates stop.
    #[getter]
    fn link_strokes<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let width = self.stepper.width.saturating_sub(1);
        let nan = (f64::NAN, f64::NAN);
        let values = (self.stepper.bounds.iter())
            .flat_map(|b| (0..width).map(|j| b.strokes.get(j).copied().unwrap_or(nan)))
            .flat_map(|(min, max)| [min, max])
            .collect();
        let [worms, links] = self.links_shape();
        shaped(py, values, &[worms, links, 2])
    }

    /// Each worm's drive period T, s (its gait's, or its input forces'
    /// longest), shape (worms,).
    #[getter]
    fn drive_period(&self) -> Vec<f64> {
        self.stepper.bounds.iter().map(|b| b.period).collect()
    }

    /// Whether each worm's links follow a gait (kinematic drive) rather
    /// than forces (dynamic drives).
    #[getter]
    fn kinematic(&self) -> Vec<bool> {
        (0..self.stepper.points.len())
            .map(|w| self.stepper.is_kinematic(w))
            .collect()
    }

    /// The report so far: report.json's content as a dict.
    fn report<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        report_dict(py, &self.stepper.session.report(self.stepper.wall_seconds))
    }
}
