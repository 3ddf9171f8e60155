//! Vehicle geometry: the camber-line link chain, NACA thickness, the spline
//! skin and its panelling.

mod chain;
mod error;
mod naca;
mod panels;
mod rigid;

pub use chain::{LinkChain, N_ACTUATED, N_BASE};
pub use error::GeometryError;
pub use naca::NacaSection;
pub use panels::BodyGeometry;
pub use rigid::{RigidShape, MIN_RIGID_PANELS};
