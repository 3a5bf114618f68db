//! `vermis._vermis.Batch`: many one-worm simulations stepped in parallel
//! in Rust, for vectorised environments.

use numpy::{PyArrayDyn, PyReadonlyArrayDyn};
use pyo3::exceptions::{PyIndexError, PyValueError};
use pyo3::prelude::*;
use rayon::prelude::*;

use crate::arrays::{flat, shaped};
use crate::scene::Scene;
use crate::stepper::Stepper;

/// What an action sets.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Action {
    /// Link rates l̇_j (kinematic drive).
    Rates,
    /// Link input forces u_j (dynamic drives).
    Inputs,
}

/// n simulations of one-worm scenes with the same number of points,
/// stepped together on every core; they keep no samples (as under
/// `record: Summary`), so that memory stays flat however long they run. Arrays have shape (n, points) or
/// (n, points − 1), row e being simulation e; the frames are
/// `Simulation`'s.
#[pyclass(module = "vermis")]
pub struct Batch {
    steppers: Vec<Stepper>,
    points: usize,
    /// The blow-up of each simulation, if it blew up.
    errors: Vec<Option<String>>,
}

impl Batch {
    /// Refuses a scene of several worms, or of another number of points.
    fn check(scene: &Scene, points: Option<usize>) -> PyResult<()> {
        let worms = &scene.valid.worms;
        if worms.len() != 1 {
            return Err(PyValueError::new_err(format!(
                "a batch takes one-worm scenes; {:?} has {}",
                scene.valid.name,
                worms.len()
            )));
        }
        if points.is_some_and(|n| n != worms[0].points) {
            return Err(PyValueError::new_err(format!(
                "a batch's worms all have {} points; {:?}'s has {}",
                points.unwrap_or_default(),
                scene.valid.name,
                worms[0].points
            )));
        }
        Ok(())
    }

    fn per_point<'py, T: numpy::Element>(
        &self,
        py: Python<'py>,
        value: impl Fn(&Stepper, usize) -> T,
    ) -> PyResult<Bound<'py, PyArrayDyn<T>>> {
        let values = (self.steppers.iter())
            .flat_map(|s| (0..self.points).map(move |i| (s, i)))
            .map(|(s, i)| value(s, i))
            .collect();
        shaped(py, values, &[self.steppers.len(), self.points])
    }
}

#[pymethods]
impl Batch {
    /// One simulation per scene, each at t = 0.
    #[new]
    fn new(py: Python<'_>, scenes: Vec<PyRef<'_, Scene>>) -> PyResult<Self> {
        let points = scenes
            .first()
            .map(|s| s.valid.worms.first().map_or(0, |w| w.points));
        for scene in &scenes {
            Self::check(scene, points)?;
        }
        let valid: Vec<Scene> = scenes.iter().map(|s| (**s).clone()).collect();
        drop(scenes);
        let steppers = py.detach(|| {
            (valid.par_iter())
                .map(|s| Stepper::new(s.valid.clone()).without_samples())
                .collect::<Vec<_>>()
        });
        Ok(Self {
            errors: vec![None; steppers.len()],
            steppers,
            points: points.unwrap_or(0),
        })
    }

    /// Simulation `e` starts again from t = 0 on `scene`.
    fn reset(&mut self, py: Python<'_>, e: usize, scene: PyRef<'_, Scene>) -> PyResult<()> {
        if e >= self.steppers.len() {
            return Err(PyIndexError::new_err(format!(
                "no simulation {e} in a batch of {}",
                self.steppers.len()
            )));
        }
        Self::check(&scene, Some(self.points))?;
        let valid = scene.valid.clone();
        drop(scene);
        self.steppers[e] = py.detach(|| Stepper::new(valid).without_samples());
        self.errors[e] = None;
        Ok(())
    }

    /// Sets every simulation's action, shape (n, points − 1): link rates
    /// (`kind="rates"`, kinematic drive) or input forces (`"inputs"`,
    /// dynamic drives), then steps each `k` times, in parallel and without
    /// the GIL. A simulation that ended or blew up is left as it is, and so
    /// is simulation e if `skip[e]`.
    #[pyo3(signature = (actions, kind, k = 1, skip = None))]
    fn step(
        &mut self,
        py: Python<'_>,
        actions: PyReadonlyArrayDyn<'_, f64>,
        kind: &str,
        k: u64,
        skip: Option<Vec<bool>>,
    ) -> PyResult<()> {
        let skip = skip.unwrap_or_else(|| vec![false; self.steppers.len()]);
        if skip.len() != self.steppers.len() {
            return Err(PyValueError::new_err(format!(
                "skip: {} flags for a batch of {}",
                skip.len(),
                self.steppers.len()
            )));
        }
        let kind = match kind {
            "rates" => Action::Rates,
            "inputs" => Action::Inputs,
            other => {
                return Err(PyValueError::new_err(format!(
                    "kind: {other:?} is not an action; use \"rates\" or \"inputs\""
                )));
            }
        };
        let links = self.points.saturating_sub(1);
        let actions = flat(&actions, &[self.steppers.len(), links], "actions")?;
        let steppers = &mut self.steppers;
        let errors = &mut self.errors;
        py.detach(|| {
            (steppers.par_iter_mut().zip(errors.par_iter_mut()))
                .zip(actions.par_chunks(links.max(1)).zip(skip.par_iter()))
                .for_each(|((stepper, error), (action, &skip))| {
                    if skip || !stepper.session.is_running() {
                        return;
                    }
                    let set = match kind {
                        Action::Rates => stepper.set_link_rates(0, action),
                        Action::Inputs => {
                            stepper.set_link_inputs(action);
                            Ok(())
                        }
                    };
                    if let Err(e) = set {
                        *error = Some(e.to_string());
                    } else if let Err(e) = stepper.advance(k) {
                        *error = Some(e.to_string());
                    }
                })
        });
        Ok(())
    }

    /// Simulations in the batch.
    fn __len__(&self) -> usize {
        self.steppers.len()
    }

    /// x_i, shape (n, points).
    #[getter]
    fn positions<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        self.per_point(py, |s, i| s.session.latest[0].positions[i])
    }

    /// ẋ_i, shape (n, points).
    #[getter]
    fn velocities<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        self.per_point(py, |s, i| s.session.latest[0].velocities[i])
    }

    /// Modes (0 free, 1 resting, 2 sliding), int8 of shape (n, points).
    #[getter]
    fn modes<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<i8>>> {
        let values = self.steppers.iter().flat_map(Stepper::modes).collect();
        shaped(py, values, &[self.steppers.len(), self.points])
    }

    /// Simulated time of each, s, shape (n,).
    #[getter]
    fn t<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let values = self
            .steppers
            .iter()
            .map(|s| s.session.world.time())
            .collect();
        shaped(py, values, &[self.steppers.len()])
    }

    /// Whether each is still running, shape (n,).
    #[getter]
    fn running<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<bool>>> {
        let values = self
            .steppers
            .iter()
            .map(|s| s.session.is_running())
            .collect();
        shaped(py, values, &[self.steppers.len()])
    }

    /// Each one's blow-up (None if it did not blow up).
    #[getter]
    fn errors(&self) -> Vec<Option<String>> {
        self.errors.clone()
    }

    /// Each one's actuator energy since the last call, J (∫ Σ_j |μ_j l̇_j| dt),
    /// shape (n,).
    fn take_energy<'py>(&mut self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let values = self.steppers.iter_mut().map(|s| s.take_energy(0)).collect();
        shaped(py, values, &[self.steppers.len()])
    }

    /// Simulation `e` now as an RGB image, shape (height, width, 3), uint8
    /// (`Simulation.render`'s frame).
    #[pyo3(signature = (e, width = 640, height = 360))]
    fn render<'py>(
        &mut self,
        py: Python<'py>,
        e: usize,
        width: u32,
        height: u32,
    ) -> PyResult<Bound<'py, PyArrayDyn<u8>>> {
        let n = self.steppers.len();
        let stepper = self
            .steppers
            .get_mut(e)
            .ok_or_else(|| PyIndexError::new_err(format!("no simulation {e} in a batch of {n}")))?;
        crate::arrays::frame(py, stepper, (width, height))
    }

    /// Each one's actuator work since the last call, J (∫ −Σ μ_j l̇_j dt),
    /// shape (n,).
    fn take_work<'py>(&mut self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let values = self.steppers.iter_mut().map(|s| s.take_work(0)).collect();
        shaped(py, values, &[self.steppers.len()])
    }
}
