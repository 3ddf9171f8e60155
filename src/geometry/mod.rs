//! Vehicle geometry: the camber-line link chain, NACA thickness, the spline
//! skin and its panelling, and sections read from coordinate files.

mod chain;
mod error;
mod intersect;
mod naca;
mod panels;
mod rigid;
mod section_file;
mod skin;
mod spline;

pub use chain::{LinkChain, N_ACTUATED, N_BASE};
pub use error::GeometryError;
pub use naca::NacaSection;
pub use panels::BodyGeometry;
pub use rigid::{RigidShape, MIN_RIGID_PANELS};
pub use section_file::{CoordinateSection, MAX_TE_GAP, MIN_SECTION_POINTS};
pub use skin::{build_skin, SkinBuilder, SkinParams, MAX_PANELS, MIN_SKIN_PANELS};
