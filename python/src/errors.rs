//! The package's exceptions, carrying what the command line prints.

use pyo3::create_exception;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;

create_exception!(
    vermis,
    SceneError,
    PyValueError,
    "A scene refused: `file`, `line`, `column` (1-based, None where the text has no place for it), `field` (its path, e.g. `worms[0].gait.resting`) and `reason`; str() is the command line's message."
);

create_exception!(
    vermis,
    SimulationError,
    PyRuntimeError,
    "A simulation that blew up (a worm left the ground, a link broke, a value went non-finite): the run stops there and says when and why."
);

/// Where and why a scene was refused.
pub struct Located<'a> {
    pub file: String,
    pub line: Option<usize>,
    pub column: Option<usize>,
    pub field: &'a str,
    pub reason: &'a str,
}

/// A `SceneError` with its message and its attributes.
pub fn scene_error(py: Python<'_>, message: String, at: Located<'_>) -> PyErr {
    let error = SceneError::new_err(message);
    let value = error.value(py);
    let set = |name: &str, v: Bound<'_, PyAny>| value.setattr(name, v);
    let attributes = (|| -> PyResult<()> {
        set("file", at.file.into_pyobject(py)?.into_any())?;
        set("line", at.line.into_pyobject(py)?.into_any())?;
        set("column", at.column.into_pyobject(py)?.into_any())?;
        set("field", at.field.into_pyobject(py)?.into_any())?;
        set("reason", at.reason.into_pyobject(py)?.into_any())
    })();
    match attributes {
        Ok(()) => error,
        Err(failed) => failed,
    }
}

/// The Python error of a Vermis scene error.
pub fn from_scene_error(py: Python<'_>, error: &vermis::scene::SceneError) -> PyErr {
    use vermis::scene::SceneError as E;
    let message = error.to_string();
    match error {
        E::Io { file, source } => {
            let reason = format!("cannot read the scene file: {source}");
            let at = Located {
                file: file.display().to_string(),
                line: None,
                column: None,
                field: "",
                reason: &reason,
            };
            scene_error(py, message, at)
        }
        E::Invalid {
            file,
            line,
            column,
            field,
            reason,
        } => {
            let at = Located {
                file: file.display().to_string(),
                line: Some(*line),
                column: Some(*column),
                field,
                reason,
            };
            scene_error(py, message, at)
        }
    }
}

/// The Python error of a blow-up.
pub fn simulation_error(error: &vermis::physics::PhysicsError) -> PyErr {
    SimulationError::new_err(error.to_string())
}
