//! Vehicle geometry: the camber-line link chain, NACA thickness, the spline
//! skin and its panelling.

mod chain;
mod error;
mod intersect;
mod naca;
mod panels;
mod rigid;
mod skin;
mod spline;

pub use chain::{LinkChain, N_ACTUATED, N_BASE};
pub use error::GeometryError;
pub use naca::NacaSection;
pub use panels::BodyGeometry;
pub use rigid::{RigidShape, MIN_RIGID_PANELS};
pub use skin::{build_skin, SkinBuilder, SkinParams, JOINT_FD_STEP, MAX_PANELS, MIN_SKIN_PANELS};
