//! numpy arrays of the (worm, point) and (worm, link) shapes.

use numpy::{PyArray1, PyArrayDyn, PyArrayMethods, PyReadonlyArrayDyn, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

/// A flat row-major vector as a numpy array of `shape`.
pub fn shaped<'py, T: numpy::Element>(
    py: Python<'py>,
    values: Vec<T>,
    shape: &[usize],
) -> PyResult<Bound<'py, PyArrayDyn<T>>> {
    PyArray1::from_vec(py, values).reshape(shape)
}

/// The values of `array`, which must have `shape`, row-major; `what`
/// names it in the error.
pub fn flat(
    array: &PyReadonlyArrayDyn<'_, f64>,
    shape: &[usize],
    what: &str,
) -> PyResult<Vec<f64>> {
    if array.shape() != shape {
        return Err(PyValueError::new_err(format!(
            "{what}: expected an array of shape {shape:?}, got {:?}",
            array.shape()
        )));
    }
    let values: Vec<f64> = array.as_array().iter().copied().collect();
    if let Some(bad) = values.iter().position(|v| !v.is_finite()) {
        return Err(PyValueError::new_err(format!(
            "{what}: element {bad} is {}, not a finite number",
            values[bad]
        )));
    }
    Ok(values)
}

/// The stepper's session now as an RGB image, shape (height, width, 3),
/// uint8: the frame `vermis run --animate` would draw of it.
pub fn frame<'py>(
    py: Python<'py>,
    stepper: &mut crate::stepper::Stepper,
    (width, height): (u32, u32),
) -> PyResult<Bound<'py, PyArrayDyn<u8>>> {
    let rgb = py.detach(|| stepper.frame((width, height))).map_err(|_| {
        PyValueError::new_err(format!(
            "render: a frame of {width}x{height} pixels; width and height must be from 16 to 4096"
        ))
    })?;
    shaped(py, rgb, &[height as usize, width as usize, 3])
}
