//! Fast summation of the free wake: a deterministic 2-D treecode.
//!
//! Two sums dominate a step with a long wake: the velocity every wake vortex
//! induces on every other (Krasny blobs, [`BlobTreecode`]: a Cartesian Taylor
//! treecode of the regularised kernel itself) and the potential of the wake's
//! doublet chain at the body's control points ([`ChainTreecode`]: complex
//! multipoles of doublet segments; below the treecode's size, [`ChainLocal`]:
//! the far chain as one local expansion about the body). Both treecodes sort their sources into the same kind
//! of bisection tree ([`tree`]) and evaluate every target by its own
//! sequential traversal, so targets run in parallel with rayon and the result
//! is the same, bit for bit, whatever the thread count. The direct sums stay as
//! [`WakeSummation::Direct`] and as the tests' oracle.
//!
//! ## Reference
//! Lindsay, K. & Krasny, R., J. Comput. Phys. 172 (2001) 879–907; Greengard, L. &
//! Rokhlin, V., J. Comput. Phys. 73 (1987) 325–348.

mod blob;
mod chain;
pub mod kernels;
mod local;
pub mod samples;
mod sources;
mod tree;

use crate::check;
use serde::{Deserialize, Serialize};

pub use blob::{direct_velocities, BlobTreecode, MAX_ORDER};
pub use chain::{ChainTreecode, DoubletSegment};
pub use local::{ChainLocal, LOCAL_MAX_ORDER, LOCAL_THETA, LOCAL_TOLERANCE, NEAR_BLOCK};
pub use sources::{
    multipole_sum4, BodyAtWake, SourceExpansion, SourceGroups, BUILD_LANES, CHAINS, SOURCE_GROUP,
};

use super::HydroError;

/// Parameters of the treecode.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TreecodeParams {
    /// Order p of the expansions (1 ..= [`MAX_ORDER`], default 12). The error
    /// of one cluster's expansion falls as θ^(p+1); p = 12 with θ = 0.4 gives
    /// ~1e-7 relative RMS on rolled-up wakes (docs/performance.md).
    pub order: usize,
    /// Multipole acceptance parameter θ: a cluster of radius r is expanded at
    /// a target farther than r/θ from its centre (0 < θ < 1, default 0.4).
    pub theta: f64,
    /// Most sources in a leaf cluster (default 32).
    pub leaf: usize,
    /// Sums over fewer sources than this are direct, where the treecode's
    /// build and expansions cost more than they save against the lane
    /// kernels and the pair-by-pair sum of the wake on itself (default 6000,
    /// below the measured crossover of a panel step near 8 000,
    /// docs/performance.md).
    pub direct_below: usize,
}

impl Default for TreecodeParams {
    fn default() -> Self {
        Self {
            order: 12,
            theta: 0.4,
            leaf: 32,
            direct_below: 6000,
        }
    }
}

impl TreecodeParams {
    /// Checks every field; the error names the field and its limit.
    pub fn validate(&self) -> Result<(), HydroError> {
        check::ensure(
            (1..=MAX_ORDER).contains(&self.order),
            "treecode.order",
            self.order,
            format_args!("must lie in 1..={MAX_ORDER}"),
        )?;
        check::ensure(
            self.theta > 0.0 && self.theta < 1.0,
            "treecode.theta",
            self.theta,
            "must lie in (0, 1)",
        )?;
        check::ensure(self.leaf != 0, "treecode.leaf", self.leaf, "must be >= 1")?;
        Ok(())
    }
}

/// How the wake's velocities and its potential at the body are summed.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", tag = "method")]
pub enum WakeSummation {
    /// Every pair directly, O(N_w²) a step: the reference.
    Direct,
    /// The treecode, O(N_w log N_w) a step (direct below
    /// [`TreecodeParams::direct_below`] sources).
    Treecode(TreecodeParams),
}

impl Default for WakeSummation {
    fn default() -> Self {
        Self::Treecode(TreecodeParams::default())
    }
}

impl WakeSummation {
    /// Checks the treecode's parameters; the error names the field.
    pub fn validate(&self) -> Result<(), HydroError> {
        match self {
            Self::Direct => Ok(()),
            Self::Treecode(p) => p.validate(),
        }
    }
}
