//! Shape kinematics of the actuated spine: link angles from θ_LE and θ_TE by
//! the fifth-order ramp of the seed's Eq. 1,
//!
//! ```text
//! θ(s, t) = θ_LE(t) + [θ_TE(t) − θ_LE(t)] · P((s − s1)/(s2 − s1)),   P(u) = (10 − 15u + 6u²)u³
//! ```
//!
//! evaluated at the mid-length arc position `s_i` of each actuated link i. The
//! link angles θ_i are against the body frame, so the joint angles are
//! `q_1 = θ_1`, `q_i = θ_i − θ_(i−1)`. The weights `P(u_i)` do not depend on time,
//! so `θ̇_i = θ̇_LE + (θ̇_TE − θ̇_LE) P(u_i)` and likewise θ̈: the derivatives are exact.
//! With `s2` at or before the midpoint of link 6, `θ_6 = θ_TE`: the tail-root
//! deflection θ_TEroot is θ_TE itself. The defaults put `s1` and `s2` at the
//! midpoints of links 1 and 6, so the head link carries θ_LE and the weights
//! are P(0, 0.2, 0.4, 0.6, 0.8, 1) on the default chain.
//!
//! ## Reference
//! Galls & Rediniotis, AIAA J. 45(5) 2007, Eq. 1 and Fig. 2.

use serde::{Deserialize, Serialize};

use super::ramp::fifth_order_ramp;
use crate::body::BodyError;
use crate::check::{self, InvalidParameter};
use crate::geometry::{LinkChain, N_ACTUATED};

/// Where along the camber line the spine bends (Eq. 1's s1, s2) and where each
/// actuated link's angle is sampled.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpineShape {
    /// Start and end of the bend, arc length from the nose, m.
    pub s1: f64,
    /// End of the bend, arc length from the nose, m.
    pub s2: f64,
    /// Mid-length arc position of each actuated link, m.
    pub link_s: [f64; N_ACTUATED],
}

/// Joint angles, rates and accelerations of the six actuated joints.
pub type SpineState = ([f64; N_ACTUATED], [f64; N_ACTUATED], [f64; N_ACTUATED]);

impl SpineShape {
    /// `s1`, `s2` at the midpoints of links 1 and 6 of `chain`.
    pub fn for_chain(chain: &LinkChain) -> Result<Self, BodyError> {
        let link_s = Self::midpoints(chain)?;
        Self::new(chain, link_s[0], link_s[N_ACTUATED - 1])
    }

    /// Explicit `s1 < s2`; `s2` may not lie behind link 6's midpoint, so that
    /// θ_6 = θ_TE, and `s1` not before the nose.
    pub fn new(chain: &LinkChain, s1: f64, s2: f64) -> Result<Self, BodyError> {
        let link_s = Self::midpoints(chain)?;
        let last = link_s[N_ACTUATED - 1];
        check::non_negative("s1", s1)?;
        if !(s2.is_finite() && s2 > s1 && s2 <= last + 1e-12) {
            return Err(InvalidParameter::new(
                "s2",
                s2,
                &format!("must lie in (s1 = {s1}, {last}] (the midpoint of link 6)"),
            )
            .into());
        }
        Ok(Self { s1, s2, link_s })
    }

    fn midpoints(chain: &LinkChain) -> Result<[f64; N_ACTUATED], BodyError> {
        if chain.n_links() < N_ACTUATED {
            return Err(InvalidParameter::new(
                "chain",
                format_args!("{} links", chain.n_links()),
                format!("needs at least {N_ACTUATED}"),
            )
            .into());
        }
        let s = chain.joint_arc_lengths();
        Ok(std::array::from_fn(|i| 0.5 * (s[i] + s[i + 1])))
    }

    /// Eq. 1's weight `P(u_i)` of each actuated link.
    pub fn weights(&self) -> [f64; N_ACTUATED] {
        std::array::from_fn(|i| {
            fifth_order_ramp((self.link_s[i] - self.s1) / (self.s2 - self.s1)).0
        })
    }

    /// Joint angles and their exact time derivatives from
    /// `(θ_LE, θ̇_LE, θ̈_LE)` and `(θ_TE, θ̇_TE, θ̈_TE)`.
    pub fn joints(&self, leading: (f64, f64, f64), trailing: (f64, f64, f64)) -> SpineState {
        let w = self.weights();
        let blend = |le: f64, te: f64| -> [f64; N_ACTUATED] {
            let theta: [f64; N_ACTUATED] = std::array::from_fn(|i| le + (te - le) * w[i]);
            std::array::from_fn(|i| {
                if i == 0 {
                    theta[0]
                } else {
                    theta[i] - theta[i - 1]
                }
            })
        };
        (
            blend(leading.0, trailing.0),
            blend(leading.1, trailing.1),
            blend(leading.2, trailing.2),
        )
    }
}
