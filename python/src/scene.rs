//! `vermis.Scene`: a validated scene and the text it came from, so that a
//! field set from Python is validated, and located in errors, exactly as
//! in a file.

use std::path::{Path, PathBuf};

use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use vermis::scene::overrides::{set_number, set_word};
use vermis::scene::{Scene as SceneFile, ValidScene};

use crate::errors::{Located, from_scene_error, scene_error};

/// The book's seven-point worm (Example 2.21's gait, a = 4, ideal spikes):
/// the Gymnasium environment's default scene.
pub const BOOK_WORM: &str = include_str!("../../scenes/gait_n7_a4.ron");

/// HILLY 1 with gear shifts on the stretched hill of Example 2.36 (strong
/// spikes): the hill-climb environment's scene, its controller's run the
/// baseline.
pub const HILL_CLIMB: &str = include_str!("../../scenes/hilly_gear_shift_strong_spikes.ron");

/// A scene: validated, with the text it was read from.
///
/// Scene.load(path) reads a scene file; Scene.from_str(text) parses text.
/// Both raise SceneError on an invalid scene, located as the command line
/// locates it.
#[pyclass(module = "vermis", from_py_object)]
#[derive(Clone)]
pub struct Scene {
    text: String,
    file: PathBuf,
    pub valid: ValidScene,
}

impl Scene {
    fn parse(py: Python<'_>, text: String, file: PathBuf) -> PyResult<Self> {
        let valid = SceneFile::parse(&text, &file).map_err(|e| from_scene_error(py, &e))?;
        Ok(Self { text, file, valid })
    }
}

#[pymethods]
impl Scene {
    /// Reads, parses and validates the scene file at `path`.
    #[staticmethod]
    fn load(py: Python<'_>, path: PathBuf) -> PyResult<Self> {
        let valid = SceneFile::load(&path).map_err(|e| from_scene_error(py, &e))?;
        let text = std::fs::read_to_string(&path).map_err(|e| {
            let reason = format!("cannot read the scene file: {e}");
            let file = path.display().to_string();
            let message = format!("{file}: {reason}");
            let at = Located {
                file,
                line: None,
                column: None,
                field: "",
                reason: &reason,
            };
            scene_error(py, message, at)
        })?;
        Ok(Self {
            text,
            file: path,
            valid,
        })
    }

    /// Parses and validates scene `text`; `file` names it in errors (and
    /// is where a terrain's profile file is looked for, beside it).
    #[staticmethod]
    #[pyo3(name = "from_str", signature = (text, file = PathBuf::from("<string>")))]
    fn from_text(py: Python<'_>, text: String, file: PathBuf) -> PyResult<Self> {
        Self::parse(py, text, file)
    }

    /// Sets the field at `path` (the sweep's syntax, e.g.
    /// `worms[0].gait.amplitude`) to a number, or a variant name such as
    /// `"TailToHead"`, and validates the scene again. The field must be
    /// written out in the scene's text. On an error (SceneError) the scene
    /// is unchanged.
    fn set(&mut self, py: Python<'_>, path: &str, value: &Bound<'_, PyAny>) -> PyResult<()> {
        let edited = if let Ok(word) = value.extract::<String>() {
            set_word(&self.text, path, &word)
        } else if let Ok(number) = value.extract::<f64>() {
            set_number(&self.text, path, number)
        } else {
            return Err(PyTypeError::new_err(format!(
                "{path}: a scene field takes a number or a variant name, not {}",
                value.get_type().name()?
            )));
        };
        let text = edited.map_err(|reason| {
            let file = self.file.display().to_string();
            let message = format!("{file}: {path}: {reason}");
            let at = Located {
                file,
                line: None,
                column: None,
                field: path,
                reason: &reason,
            };
            scene_error(py, message, at)
        })?;
        *self = Self::parse(py, text, self.file.clone())?;
        Ok(())
    }

    /// An independent copy (setting a field of one leaves the other).
    fn copy(&self) -> Self {
        self.clone()
    }

    /// The scene's text, with every field set so far.
    #[getter]
    fn text(&self) -> &str {
        &self.text
    }

    /// The file it was read from (or the name given to `from_str`).
    #[getter]
    fn file(&self) -> &Path {
        &self.file
    }

    /// The scene's name.
    #[getter]
    fn name(&self) -> &str {
        &self.valid.name
    }

    /// Simulated time, s.
    #[getter]
    fn duration(&self) -> f64 {
        self.valid.duration
    }

    /// The time step, s.
    #[getter]
    fn dt(&self) -> f64 {
        self.valid.physics.dt
    }

    /// The worms' names, in scene order.
    #[getter]
    fn worms(&self) -> Vec<String> {
        self.valid.worms.iter().map(|w| w.name.clone()).collect()
    }

    /// Each worm's number of points N.
    #[getter]
    fn points(&self) -> Vec<usize> {
        self.valid.worms.iter().map(|w| w.points).collect()
    }

    fn __repr__(&self) -> String {
        format!(
            "Scene({:?}, {} worm(s), {} s at dt = {})",
            self.valid.name,
            self.valid.worms.len(),
            self.valid.duration,
            self.valid.physics.dt
        )
    }
}
