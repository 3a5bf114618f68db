//! The ground as geometry (the `terrain` layer): a profile y = h(x)
//! parametrised by arc length s, with height, tangent, inclination β(s) and
//! curvature, built once per scene from `Flat`, `Slope`, `Polyline` or
//! `Function` and shared by physics, theory, controllers and the app.
//! Plain f64, no engine types.
//!
//! - [`profile`]: the curve and its queries by arc length.
//! - [`expression`]: the height formulas of `Function` terrains.

pub mod expression;
pub mod profile;

pub use expression::{Formula, FormulaError};
pub use profile::{NO_SEGMENT, Place, Profile, ProfileError};
