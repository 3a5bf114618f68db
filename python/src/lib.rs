//! The extension module `vermis._vermis`: scenes, whole runs, step-by-step
//! simulations with numpy state, and batches of simulations stepped in
//! parallel (what `vermis.gym.WormVectorEnv` steps). The Python package
//! around it (`vermis/`) re-exports these and adds the Gymnasium
//! environments.

use pyo3::prelude::*;

mod arrays;
mod batch;
mod commands;
mod errors;
mod run;
mod scene;
mod simulation;
mod stepper;

#[pymodule]
fn _vermis(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("SceneError", py.get_type::<errors::SceneError>())?;
    m.add("SimulationError", py.get_type::<errors::SimulationError>())?;
    m.add_class::<scene::Scene>()?;
    m.add_class::<simulation::Simulation>()?;
    m.add_class::<batch::Batch>()?;
    m.add_function(wrap_pyfunction!(run::run, m)?)?;
    m.add_function(wrap_pyfunction!(commands::sweep, m)?)?;
    m.add_function(wrap_pyfunction!(commands::sweep_merge, m)?)?;
    m.add_function(wrap_pyfunction!(commands::optimize, m)?)?;
    m.add_function(wrap_pyfunction!(commands::optimize_merge, m)?)?;
    m.add("BOOK_WORM", scene::BOOK_WORM)?;
    m.add("HILL_CLIMB", scene::HILL_CLIMB)?;
    Ok(())
}
