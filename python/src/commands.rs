//! `vermis.sweep`, `vermis.optimize` and their merges: the command line's
//! sweeps and optimisations from Python, with the command line's arguments,
//! checks and files (`vermis::sweep::command`, `vermis::optimize::command`).
//! Each returns the path of the table it wrote (`sweep.csv`,
//! `optimize.csv`); `vermis/__init__.py` reads it back. The GIL is
//! released while they run.

use std::path::PathBuf;

use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;

use vermis::optimize::Manifest;
use vermis::optimize::command::{Optimization, OptimizeError, Written};
use vermis::sweep::Shard;
use vermis::sweep::command::{self as sweep_command, Sweep};

/// `out`, created, or the error that names it.
fn created(out: &PathBuf) -> PyResult<()> {
    std::fs::create_dir_all(out).map_err(|e| {
        PyValueError::new_err(format!(
            "{}: cannot create the output directory: {e}",
            out.display()
        ))
    })
}

/// An optimisation's error: bad input is a ValueError, a failed
/// verification run a RuntimeError.
fn optimize_error(error: OptimizeError) -> PyErr {
    match error {
        OptimizeError::BadInput(e) => PyValueError::new_err(e),
        OptimizeError::Verification(e) => PyRuntimeError::new_err(e),
    }
}

/// `vermis sweep SCENE --param P... --out OUT [--duration T] [--shard I/N]`.
#[pyfunction]
#[pyo3(signature = (scene, param, out, duration = None, shard = None))]
pub fn sweep(
    py: Python<'_>,
    scene: PathBuf,
    param: Vec<String>,
    out: PathBuf,
    duration: Option<f64>,
    shard: Option<String>,
) -> PyResult<PathBuf> {
    let sweep =
        Sweep::new(&scene, &param, duration, shard.as_deref()).map_err(PyValueError::new_err)?;
    created(&out)?;
    let written = py
        .detach(|| sweep.run(&out, &|| {}))
        .map_err(PyValueError::new_err)?;
    Ok(written.files[0].clone())
}

/// `vermis sweep-merge --out OUT SHARD_DIR...`.
#[pyfunction]
pub fn sweep_merge(py: Python<'_>, out: PathBuf, shards: Vec<PathBuf>) -> PyResult<PathBuf> {
    let written = py
        .detach(|| sweep_command::merge(&out, &shards))
        .map_err(PyValueError::new_err)?;
    Ok(written.files[0].clone())
}

/// `vermis optimize SCENE --param P... --objective O --out OUT [...]`, the
/// command line's options by name.
#[pyfunction]
#[pyo3(signature = (
    scene, param, objective, out, minimize = false, require = Vec::new(), budget = 200, seed = 1,
    population = None, model = "sim", verify = false, over = Vec::new(), worst = false,
    restarts = 1, shard = None, duration = None,
))]
#[allow(clippy::too_many_arguments)] // the command line's options, one keyword each
pub fn optimize(
    py: Python<'_>,
    scene: PathBuf,
    param: Vec<String>,
    objective: String,
    out: PathBuf,
    minimize: bool,
    require: Vec<String>,
    budget: usize,
    seed: u64,
    population: Option<usize>,
    model: &str,
    verify: bool,
    over: Vec<String>,
    worst: bool,
    restarts: usize,
    shard: Option<String>,
    duration: Option<f64>,
) -> PyResult<PathBuf> {
    let text = std::fs::read_to_string(&scene)
        .map_err(|e| PyValueError::new_err(format!("{}: {e}", scene.display())))?;
    let manifest = Manifest {
        scene_file: scene,
        scene_text: text,
        params: param,
        objective,
        minimize,
        require,
        model: vermis::optimize::Model::parse(model).map_err(PyValueError::new_err)?,
        over,
        worst,
        duration,
        budget,
        seed,
        population,
        restarts,
        shard: shard
            .as_deref()
            .map_or(Ok(Shard::WHOLE), Shard::parse)
            .map_err(PyValueError::new_err)?,
    };
    let search = Optimization::new(manifest).map_err(optimize_error)?;
    created(&out)?;
    let written = py
        .detach(|| search.run(&out, verify, &|_| {}))
        .map_err(optimize_error)?;
    Ok(table(&written))
}

/// `vermis optimize-merge --out OUT SHARD_DIR...`.
#[pyfunction]
pub fn optimize_merge(py: Python<'_>, out: PathBuf, shards: Vec<PathBuf>) -> PyResult<PathBuf> {
    let written = py
        .detach(|| vermis::optimize::command::merge(&out, &shards))
        .map_err(optimize_error)?;
    Ok(table(&written))
}

/// The table an optimisation wrote (its first file).
fn table(written: &Written) -> PathBuf {
    PathBuf::from(&written.files[0])
}
