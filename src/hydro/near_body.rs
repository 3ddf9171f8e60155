//! The near-body rule: what the wake's convection does with a vortex it puts
//! inside the body, and with a panel of the wake's doublet chain that passes
//! through the body.
//!
//! Heun's step ([`super::FlowSolver::advance`]) moves every wake vortex with
//! the fluid velocity at discrete times; near a surface that sweeps through
//! the wake (a tail beating back through its own wake, a body running into
//! the wake of an earlier burst) two things happen that the continuous flow
//! never allows:
//!
//! 1. **A vortex lands inside the body polygon.** [`NearBody::Reflect`] (the
//!    default) moves it back out: across the nearest panel along its outward
//!    normal, to its mirror image or, if that is closer, [`CLEARANCE`] core
//!    radii from the surface; its circulation is kept. This acts on the
//!    positions the stage solves see (the predictor x + Δt u, so no solve
//!    sees a vortex inside the body) and on the corrected, committed ones.
//! 2. **A chain panel crosses the body.** The free wake's potential is that of
//!    a chain of constant doublet panels through the vortices (the vortices
//!    with their branch cuts along the wake). A chain panel between two
//!    vortices outside the body can still pass through a thin tail; the
//!    chain's potential at the control points then jumps by the panel's μ
//!    where it crosses the surface. No smooth surface potential represents
//!    that, and as the crossing moves from step to step dφ/dt turns it into a
//!    pressure impulse of ρμ/Δt: in `seed_acceleration_2` a panel of
//!    0.32 m²/s of the amalgamated far wake made the force jump from 55 N to
//!    1.8 kN in one step at t = 9.93 s; the divergence that followed put the
//!    first vortex inside the body 0.6 s later. [`NearBody::Reflect`] removes
//!    the jump (`unwrap_crossings`): the same point vortices with the cut
//!    taken around the body, a field harmonic inside it as the interior
//!    Dirichlet condition needs. Which way round the body the cut goes (the
//!    longest stretch of surface is left unchanged) only adds a uniform
//!    potential to the surface; its pressure does no work on the rigid-body
//!    coordinates and on the others only through the area change ∂A/∂Q.
//!
//! [`NearBody::Error`], the strict mode, does neither and stops the run with
//! [`super::HydroError::VortexInsideBody`] on a corrected vortex inside the
//! body, as the solver did before the rule. Both actions only ever change a
//! position inside the body or a potential across a crossing, so a run in
//! which neither occurs is bit for bit the run of the strict mode. Every
//! action of a committed step is logged in the flow
//! ([`super::Flow::near_body_events`]).
//!
//! # Why reflection, and what it costs
//! - **Kelvin's theorem** stays exact: no circulation is created, lost or
//!   moved between vortices; only one position changes. Removing a crossing's
//!   jump changes no circulation either (the bound circulation is the jump
//!   at the trailing edge, which both sides of a removed jump share).
//! - **Smallest change**: a vortex that went a depth h into the surface comes
//!   out at h (or the clearance), the image a slip wall gives a vortex that
//!   reaches it (Chorin's reflection of vortex blobs at a wall). The
//!   alternatives change more: absorbing the vortex into the body hands its
//!   circulation on to the next shed vortex at the trailing edge (a spurious
//!   jump of the bound circulation) or to a neighbour in the wake (moving Γ by
//!   the wake's spacing), and deleting it breaks Kelvin's theorem.
//! - **Cost**: displacing a vortex Γ by d changes the fluid impulse by about
//!   ρ Γ d per unit span, which the body sees as a force impulse in the steps
//!   that follow; d is about 2 h + clearance, 5 mm for the test's vortex of
//!   0.05 m²/s (ρΓd/Δt = 26 N/m over its step, less than the roughness of the
//!   force in the steps before, while the vortex came within a millimetre of
//!   the surface: a vortex within the core radius of a 5 cm panel is not
//!   resolved by the panels either way). tests/hydro_near_body.rs gives the
//!   numbers.
//!
//! ## Reference
//! Chorin, A. J., "Numerical study of slightly viscous flow", J. Fluid Mech.
//! 57 (1973) 785–796 (blobs that cross a wall are reflected back into the
//! fluid); Katz & Plotkin, *Low-Speed Aerodynamics*, 2nd ed. (2001), §13.8
//! (the free wake of an unsteady panel method).

use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

use super::wake::wake_potential;
use super::BodyBox;
use crate::geometry::BodyGeometry;

/// What the wake's convection does with a vortex it puts inside the body.
/// In a file or a mission table: `near_body = "reflect"` or `"error"`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum NearBody {
    /// Move it back out across the nearest panel (mirrored, at least
    /// [`CLEARANCE`] core radii outside), keeping its circulation; the event
    /// is logged. The default.
    #[default]
    Reflect,
    /// Stop with [`super::HydroError::VortexInsideBody`] (the strict mode).
    Error,
}

/// The least distance from the surface of a vortex moved out of the body, as
/// a fraction of the core radius δ (5 mm for the 1 m vehicle's δ = 2 cm, about
/// the distance a vortex moves in one step of the seed's Δt at 2 m/s), so a
/// vortex that only just went in is not left on the surface to go in again.
pub const CLEARANCE: f64 = 0.25;

/// What the near-body rule acted on.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum NearBodyStage {
    /// A vortex's predicted position x + Δt u (where the body solution and
    /// the corrector's velocity are evaluated), moved out of the body.
    Predicted,
    /// A vortex's corrected, committed position, moved out of the body.
    Corrected,
    /// A panel of the wake's doublet chain that crosses the body: its
    /// potential's jump at the control points was removed (its branch cut
    /// taken around the body).
    Crossing,
}

/// An action of the near-body rule.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct NearBodyEvent {
    /// The flow's step it happened in (1 for the first committed step).
    pub step: u64,
    /// The vortex's index in the wake at that step (oldest first); for a
    /// crossing, the older end of the chain panel.
    pub index: usize,
    /// What the rule acted on.
    pub stage: NearBodyStage,
    /// Where the convection put the vortex, inside the body (for a crossing:
    /// the chain panel's newer end), m.
    pub from: Vector2<f64>,
    /// Where the rule put it (for a crossing: the older end, the vortex), m.
    pub to: Vector2<f64>,
    /// How deep inside the body the vortex was (its distance from the
    /// surface); for a crossing, the chain panel's doublet strength, m²/s.
    pub depth: f64,
}

/// The body polygon for inside tests: its nodes and bounding box.
pub(crate) struct Outline<'a> {
    geom: &'a BodyGeometry,
    lo: Vector2<f64>,
    hi: Vector2<f64>,
}

impl<'a> Outline<'a> {
    pub(crate) fn new(geom: &'a BodyGeometry) -> Self {
        let (mut lo, mut hi) = (geom.nodes[0], geom.nodes[0]);
        for p in &geom.nodes {
            lo = lo.inf(p);
            hi = hi.sup(p);
        }
        Self { geom, lo, hi }
    }

    /// The body's bounding box.
    pub(crate) fn bounds(&self) -> BodyBox {
        BodyBox {
            lo: self.lo,
            hi: self.hi,
        }
    }

    /// Whether `p` lies inside the body polygon (even–odd rule).
    pub(crate) fn contains(&self, p: &Vector2<f64>) -> bool {
        if p.x < self.lo.x || p.x > self.hi.x || p.y < self.lo.y || p.y > self.hi.y {
            return false;
        }
        let mut inside = false;
        for w in self.geom.nodes.windows(2) {
            let (a, b) = (w[0], w[1]);
            if (a.y > p.y) != (b.y > p.y) {
                let x = a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y);
                if p.x < x {
                    inside = !inside;
                }
            }
        }
        inside
    }

    /// Index of the first point inside the body, if any.
    pub(crate) fn first_inside(&self, points: &[Vector2<f64>]) -> Option<usize> {
        points.iter().position(|p| self.contains(p))
    }

    /// Where [`NearBody::Reflect`] puts `p`, a point inside the body, and its
    /// depth (distance from the surface): across the nearest panel along that
    /// panel's outward normal, at max(depth, `clearance`) from its foot. If
    /// that lands inside the body again (a narrow concave corner), the foot's
    /// node normal or twice the distance are tried; `None` if all fail.
    pub(crate) fn move_out(&self, p: &Vector2<f64>, clearance: f64) -> Option<(Vector2<f64>, f64)> {
        let g = self.geom;
        let n = g.n_panels();
        let (mut best, mut depth, mut foot, mut at_node) = (0, f64::INFINITY, *p, None);
        for k in 0..n {
            let (a, b) = (g.nodes[k], g.nodes[k + 1]);
            let ab = b - a;
            let s = ((p - a).dot(&ab) / ab.norm_squared()).clamp(0.0, 1.0);
            let f = a + s * ab;
            let d = (p - f).norm();
            if d < depth {
                (best, depth, foot) = (k, d, f);
                at_node = match s {
                    s if s == 0.0 => Some(k),
                    s if s == 1.0 => Some(k + 1),
                    _ => None,
                };
            }
        }
        let distance = depth.max(clearance);
        let mut normals = vec![g.normals[best]];
        if let Some(j) = at_node {
            // The node's normal: the mean of its two panels' (node 0 = node N).
            let (before, after) = ((j + n - 1) % n, j % n);
            let m = g.normals[before] + g.normals[after];
            if m.norm() > 0.0 {
                normals.push(m.normalize());
            }
        }
        [distance, 2.0 * distance, 4.0 * distance]
            .iter()
            .flat_map(|d| normals.iter().map(move |nrm| foot + *d * nrm))
            .find(|q| !self.contains(q))
            .map(|q| (q, depth))
    }
}

/// Where a chain panel crosses the body's surface: panel `edge`, at the
/// fraction `s` from its first node, and the sign of the potential's jump
/// there, walking along the surface.
struct Cut {
    edge: usize,
    s: f64,
    sign: i64,
}

/// With [`NearBody::Reflect`], takes the branch cut of every chain panel that
/// crosses the body around it: `rhs` holds minus the chain's potential at the
/// control points (panel order); a chain panel a → b of strength μ that
/// passes through the body makes it jump by ±μ where the panel crosses the
/// surface. Walking along the surface from the trailing edge, the jumps are
/// removed so the potential is continuous, with the longest stretch of the
/// surface left as it was (the cut is taken around the part of the body that
/// went through the chain, usually a tail tip, so the potential there does not
/// jump in time either). The result is the field of the same point vortices
/// with a cut outside the body: harmonic inside it, as the interior Dirichlet
/// condition needs. `links` gives each chain panel as (a, b, μ, older index).
/// Every crossing is recorded in `events`. Nothing changes if no panel
/// crosses the body.
pub(crate) fn unwrap_crossings(
    geom: &BodyGeometry,
    links: impl Iterator<Item = (Vector2<f64>, Vector2<f64>, f64, usize)>,
    rhs: &mut [f64],
    events: &mut Vec<NearBodyEvent>,
) {
    let outline = Outline::new(geom);
    let n = geom.n_panels();
    let mut cuts: Vec<Cut> = Vec::new();
    for (a, b, mu, index) in links {
        if mu == 0.0
            || a.x.max(b.x) < outline.lo.x
            || a.x.min(b.x) > outline.hi.x
            || a.y.max(b.y) < outline.lo.y
            || a.y.min(b.y) > outline.hi.y
        {
            continue;
        }
        cuts.clear();
        let d = b - a;
        for e in 0..n {
            let (p, q) = (geom.nodes[e], geom.nodes[e + 1]);
            let (d1, d2) = (d.perp(&(p - a)), d.perp(&(q - a)));
            let t = q - p;
            let (d3, d4) = (t.perp(&(a - p)), t.perp(&(b - p)));
            if d1 * d2 < 0.0 && d3 * d4 < 0.0 {
                // Walking along the panel from p to q crosses a → b: the
                // sign of the jump of `rhs` there, from the chain's own
                // kernel on either side of the crossing.
                let s = d1 / (d1 - d2);
                let x = p + s * t;
                let h = 1e-6 * t;
                let mut r = [0.0; 2];
                wake_potential(a, &[b.x], &[b.y], &[mu], &[x - h, x + h], &mut r);
                cuts.push(Cut {
                    edge: e,
                    s,
                    sign: if (r[1] - r[0]) * mu > 0.0 { 1 } else { -1 },
                });
            }
        }
        if cuts.is_empty() || cuts.len() % 2 == 1 {
            // An odd count means an end inside the body: the vortex check's business.
            continue;
        }
        // The jumps' running count before each control point (the midpoint
        // of its panel), and the count over the longest stretch of surface.
        let mut count = vec![0i64; n];
        for c in &cuts {
            let first = if c.s < 0.5 { c.edge } else { c.edge + 1 };
            for k in &mut count[first.min(n)..] {
                *k += c.sign;
            }
        }
        let mut lengths: Vec<(i64, f64)> = Vec::new();
        for (k, len) in count.iter().zip(&geom.lengths) {
            match lengths.iter_mut().find(|(c, _)| c == k) {
                Some((_, l)) => *l += len,
                None => lengths.push((*k, *len)),
            }
        }
        let reference = lengths
            .iter()
            .fold((0, f64::NEG_INFINITY), |best, &(k, l)| {
                if l > best.1 {
                    (k, l)
                } else {
                    best
                }
            })
            .0;
        for (r, k) in rhs.iter_mut().zip(&count) {
            *r -= (k - reference) as f64 * mu;
        }
        events.push(NearBodyEvent {
            step: 0,
            index,
            stage: NearBodyStage::Crossing,
            from: a,
            to: b,
            depth: mu,
        });
    }
}
