//! `vermis.run`: a whole scene to its end, as `vermis run` does it.

use numpy::PyArrayDyn;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use vermis::report::recorder::WormSample;
use vermis::report::{Recorder, Report};
use vermis::run::run_scene;

use crate::arrays::shaped;
use crate::errors::simulation_error;
use crate::scene::Scene;

/// Runs `scene` to its end (a herd's worlds in parallel, without holding
/// the GIL) and returns report.json's content as a dict, with the samples
/// under "trajectory": {"t": (samples,), "worms": {name: {"x", "v",
/// "lambda", "theory_x": (samples, points)}}} (what trajectory.csv holds;
/// empty under `record: Summary`). Raises SimulationError on a blow-up.
#[pyfunction]
pub fn run<'py>(py: Python<'py>, scene: PyRef<'_, Scene>) -> PyResult<Bound<'py, PyAny>> {
    let valid = scene.valid.clone();
    let name = valid.name.clone();
    let points: Vec<usize> = valid.worms.iter().map(|w| w.points).collect();
    drop(scene);
    let mut finished = py
        .detach(|| run_scene(valid))
        .map_err(|e| simulation_error(&e))?;
    let report = report_dict(py, &finished.report(&name))?;
    let trajectory = trajectory_dict(py, &finished.take_recorder(), &points)?;
    report.set_item("trajectory", trajectory)?;
    Ok(report)
}

/// report.json's content as a dict.
pub fn report_dict<'py>(py: Python<'py>, report: &Report) -> PyResult<Bound<'py, PyAny>> {
    let text = serde_json::to_string(report)
        .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(e.to_string()))?;
    py.import("json")?.call_method1("loads", (text,))
}

/// The recorder's samples as numpy arrays.
fn trajectory_dict<'py>(
    py: Python<'py>,
    recorder: &Recorder,
    points: &[usize],
) -> PyResult<Bound<'py, PyDict>> {
    let out = PyDict::new(py);
    out.set_item(
        "t",
        shaped(py, recorder.times().to_vec(), &[recorder.len()])?,
    )?;
    let worms = PyDict::new(py);
    for (w, (name, &n)) in recorder.names.iter().zip(points).enumerate() {
        let columns = PyDict::new(py);
        let worm = (w, n);
        columns.set_item("x", column(py, recorder, worm, |s| s.positions())?)?;
        columns.set_item("v", column(py, recorder, worm, |s| s.velocities())?)?;
        columns.set_item("lambda", column(py, recorder, worm, |s| s.spike_forces())?)?;
        columns.set_item(
            "theory_x",
            column(py, recorder, worm, |s| s.theory_positions())?,
        )?;
        worms.set_item(name, columns)?;
    }
    out.set_item("worms", worms)?;
    Ok(out)
}

/// One per-point quantity of worm `w` (of `n` points) over the samples,
/// (samples, points).
fn column<'py>(
    py: Python<'py>,
    recorder: &Recorder,
    (w, n): (usize, usize),
    part: impl for<'a> Fn(&WormSample<'a>) -> &'a [f64],
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let mut values = Vec::with_capacity(recorder.len() * n);
    for (_, sample) in recorder.worm(w) {
        values.extend_from_slice(part(&sample));
    }
    shaped(py, values, &[recorder.len(), n])
}
