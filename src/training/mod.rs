//! Training the seed's networks: the navigation law θ_TEroot,i+1 = f(θ_TEroot,i,
//! K_root, Δȳ) (Galls & Rediniotis 2007, Eq. 40) and the acceleration law
//! θmax = h(ΔV, V) (Eq. 42), from grids of simulated cases.
//!
//! - [`NavigationGrid`], [`AccelerationGrid`]: the seed's training schedules
//!   (its Figs. 10 and 12), each case one coupled simulation;
//! - [`generate`]: runs a grid in parallel into a resumable folder (one file per
//!   finished case, a manifest of the settings, `samples.csv`);
//! - [`train`]: Levenberg–Marquardt with MATLAB `trainlm`'s μ schedule and early
//!   stop, on a seeded train/validation/test split, giving a
//!   [`crate::control::Mlp`] that `controllers.ann` reads.
//!
//! docs/training.md describes the choices (the grid, the sampling, the inverse
//! use of the networks) and how the shipped networks were made.

mod acceleration;
mod dataset;
mod error;
mod history;
mod lm;
mod navigation;
mod reproduce;
mod store;

use crate::dynamics::Integrator;
use crate::hydro::{Amalgamation, DistanceFrom};

/// The time integrator of the training grids and the seed's reproduced cases:
/// the one the committed grids (`docs/reproduction/data/`), the shipped networks
/// and `docs/reproduction/report.md` were made with, so that regenerating them
/// gives the committed files again. The library's default integrator since then,
/// [`Integrator::ExtrapolatedMidpoint`], moves a case's samples by about 1e-3 of
/// their size (docs/performance.md, "The extrapolated midpoint as the default").
pub const GRID_INTEGRATOR: Integrator = Integrator::LinearlyImplicitMidpoint;

/// The far-wake amalgamation of the seed's reproduced cases (the grids keep
/// every vortex): the library's default when `docs/reproduction/report.md` was
/// made, distances from the body's centre and nothing merging within 1 m of
/// it, so that `biofish reproduce` gives that report again. The navigation
/// case 2 and the acceleration case 2 are closed loops that amplify any
/// change of the wake: under this rule a `ratio` of 0.049 instead of 0.05 moves
/// the acceleration case 2's final position by 3 m (docs/performance.md, "The
/// far rule from the body's box").
pub const CASE_AMALGAMATION: Amalgamation = Amalgamation {
    min_distance: 1.0,
    ratio: 0.05,
    negligible: Amalgamation::NEGLIGIBLE,
    from: DistanceFrom::Centre,
};

pub use acceleration::{
    AccelerationGrid, AccelerationRecord, AccelerationSettings, ACCELERATION_COLUMNS,
};
pub use dataset::{
    dataset, navigation_dataset, select_samples, train_law, train_navigation, Law, TrainingRecord,
};
pub use error::TrainingError;
pub use history::{wrap, History};
pub use lm::{set_error, split, train, Dataset, SetError, Split, TrainReport, TrainSettings};
pub use navigation::{
    train_navigation_networks, train_navigation_networks_in, write_navigation_networks, Axes,
    AxesTrial, NavigationGrid, NavigationNetwork, NavigationRecord, NavigationSample,
    NavigationSettings, NAVIGATION_COLUMNS,
};
pub use reproduce::{reproduce, shipped_settings, ReproduceOptions, SEED_MISSIONS};
pub use store::{
    case_path, generate, read_case, read_manifest, read_samples, write_atomic, write_samples,
    Experiment, Generated, Manifest, MANIFEST_FORMAT,
};
