//! The deforming skin: NACA thickness laid over the link chain, re-fitted with
//! arc-length splines and panelled, with the nodes' sensitivity to `Q`.
//!
//! # Method
//!
//! 1. **Camber line.** A clamped cubic spline `c(s)` through the joint points
//!    (nose, joints, trailing edge) against their arc length along the chain,
//!    with the end slopes set to the directions of the head and last links. It
//!    passes through every joint point, is C² across the joints (so the
//!    thickness normal turns smoothly there instead of jumping by the joint
//!    angle), and is exactly the straight chain when all joints are straight.
//!    Fitting a spline first was preferred to blending link directions near each
//!    joint: a blended normal still leaves the offset skin with a kink where the
//!    polyline's tangent jumps.
//! 2. **Stations.** `M` cosine-spaced chord fractions `ξ_i` per side (ξ = 0 at
//!    the nose, 1 at the TE, dense at both ends). Each is placed on the camber
//!    line by arc length, `s = ξ L` (`L` = chain length = chord), and offset by
//!    `± L y_t(ξ)` along the unit normal `n = ẑ × c′/|c′|` (upper side `+`).
//!    The trailing-edge station has zero thickness: closed TE.
//! 3. **Skin splines.** Each side's stations, LE → TE, get a cubic spline of
//!    `x(σ), y(σ)` against the cumulative chord length σ of the stations
//!    (clamped at the LE to the surface tangent `∓n`, natural at the TE). The two
//!    sides meet at the LE with a common tangent, so the loop
//!    TE → lower → LE → upper → TE described in the seed is C¹ at the nose and
//!    open only at the TE corner. Fitting each side from the LE (rather than one
//!    spline round the loop) makes the construction commute exactly with a
//!    mirror reflection.
//! 4. **Nodes.** `N/2 + 1` nodes per side at the fixed fractions
//!    `f_j = (1 − cos(π j / (N/2))) / 2` of that side's σ-length (cosine
//!    clustering at LE and TE; the LE and TE are nodes). Node `k` is therefore
//!    the same material-like point of the skin at every step, and every stage is
//!    a smooth function of `Q`: no search, no branch switch.
//!
//! The Jacobian `∂node_k/∂Q_j` is analytic: for the base coordinates (unit
//! vectors for `x0, y0`; `ẑ × (p − nose)` for `θ`: the construction is
//! rigid-motion equivariant), for joint 1 (which enters only through
//! `θ + q1`, so its column is θ's) and, by forward-mode differentiation of
//! steps 1–4 (the spline fits and evaluations included, with the side
//! splines' moving knots), for joints 2…n. One build costs one shape
//! evaluation and one tangent sweep over the stations for all joints at once,
//! instead of two shape evaluations per joint for a central difference. The
//! sweep is arranged for few operations, not for the shape's order of
//! operations: the thickness normal's tangent from the camber slope's part
//! along its tangent alone (`∂n = −t̂ (t̂·U′) / |c′|` with `∂c′ = ẑ × U′`), each side
//! solve's right-hand side as two parts of its intervals, each node's value
//! tangent in seven coefficients; the nodes are those of the shape bit for
//! bit, the Jacobian agrees with the step-by-step derivative to a few ε.
//!
//! Validity: the skin must not fold (at every station `y_t |κ| < 1`, κ the camber
//! curvature; beyond it the thickness normals cross on the inside of the bend)
//! and no two non-adjacent panels may meet.
//!
//! ## Reference
//! Galls & Rediniotis, AIAA J. 45(5), 2007, section "Structure" (skin fitted by
//! splines of the coordinates against surface distance TE → LE → TE);
//! Abbott & von Doenhoff, *Theory of Wing Sections*, §6.4 (thickness laid off
//! normal to the camber line).

use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

use super::intersect::first_crossing_in;
use super::spline::{End, EndTangent, Lanes, Located, Spline};
use super::{BodyGeometry, GeometryError, LinkChain, NacaSection, N_BASE};
use crate::check::{self, InvalidParameter};

/// Fewest panels on the vehicle's skin: 8 per side still resolves the nose and
/// the trailing edge of the 16-link body with cosine clustering; fewer makes the
/// panel method's quadrature meaningless. [`SimConfig`](crate::coupling::SimConfig),
/// the FMU's `panels` parameter and the CLI use this bound. It is stricter than
/// [`hydro::MIN_PANELS`](crate::hydro::MIN_PANELS), the flow solver's own
/// algebraic minimum for any closed body (rigid test foils included).
pub const MIN_SKIN_PANELS: usize = 16;
/// Most panels accepted: bounds the O(N²) self-intersection test and the
/// solver's dense N × N system.
pub const MAX_PANELS: usize = 2000;
/// Fewest skin stations per side (LE and TE included); the count is
/// `max(MIN_STATIONS, N) + 1` so stations stay denser than panel nodes.
const MIN_STATIONS: usize = 96;

/// Section and panel count of the skin.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct SkinParams {
    /// Thickness distribution laid over the camber line (default NACA 0012).
    pub section: NacaSection,
    /// Number of panels N: even, in `MIN_SKIN_PANELS..=MAX_PANELS` (default 40).
    pub panels: usize,
}

impl Default for SkinParams {
    fn default() -> Self {
        Self {
            section: NacaSection::naca0012(),
            panels: 40,
        }
    }
}

impl SkinParams {
    /// Checks the panel count (even, within limits) and the section.
    pub fn validate(&self) -> Result<(), GeometryError> {
        let n = self.panels;
        if !(MIN_SKIN_PANELS..=MAX_PANELS).contains(&n) || n % 2 != 0 {
            return Err(InvalidParameter::new(
                "panels",
                n,
                format!(
                    "must be even and in {MIN_SKIN_PANELS}..={MAX_PANELS} \
                     (even so the LE and TE are nodes)"
                ),
            )
            .into());
        }
        NacaSection::new(self.section.thickness)?;
        Ok(())
    }

    fn stations_per_side(&self) -> usize {
        MIN_STATIONS.max(self.panels) + 1
    }
}

/// Cosine spacing on [0, 1] with `count + 1` points, exact at both ends.
fn cosine_fractions(count: usize) -> Vec<f64> {
    (0..=count)
        .map(|j| match j {
            0 => 0.0,
            j if j == count => 1.0,
            j => 0.5 * (1.0 - (std::f64::consts::PI * j as f64 / count as f64).cos()),
        })
        .collect()
}

/// Builds the panelled skin for `Q = [x0, y0, θ, q1..qn]`.
///
/// A convenience over [`SkinBuilder`]; a time loop should keep one builder.
pub fn build_skin(
    chain: &LinkChain,
    q: &[f64],
    params: &SkinParams,
) -> Result<BodyGeometry, GeometryError> {
    SkinBuilder::new(chain, params)?.build(q)
}

/// Builds skins for one chain and one set of parameters, reusing its buffers.
#[derive(Clone, Debug)]
pub struct SkinBuilder {
    chain: LinkChain,
    params: SkinParams,
    /// Camber spline; its knots are the joints' arc lengths (fixed).
    camber: Spline,
    /// Station chord fractions and half-thicknesses (fraction of chord).
    xi: Vec<f64>,
    half: Vec<f64>,
    /// Skin splines of the lower and upper side, LE → TE.
    sides: [Spline; 2],
    /// Node fractions of a side's σ-length, LE → TE.
    node_frac: Vec<f64>,
    /// Nodes of the last shape evaluation, TE → lower → LE → upper → TE.
    nodes: Vec<Vector2<f64>>,
    /// Largest `y_t |κ|` over the stations of the last shape evaluation.
    max_fold: (f64, f64),
    /// Each station located on the camber spline (fixed: the camber's knots
    /// are the joints' arc lengths and the stations sit at fixed arc lengths).
    station_at: Vec<Located>,
    /// The camber's unit tangent and speed |c′| at each station, from the
    /// last shape evaluation.
    station_t: Vec<Vector2<f64>>,
    station_speed: Vec<f64>,
    /// The last link's direction, the camber's end slope, of the last shape.
    end_dir: Vector2<f64>,
    /// The camber spline's fixed linear weights at the stations.
    weights: CamberWeights,
    /// Forward-mode buffers of the joint columns of the Jacobian.
    tan: SkinTangents,
    /// The crossing test's edge boxes and the nodes' chord fractions, kept
    /// so that a build allocates nothing.
    boxes: Vec<f64>,
    node_xi: Vec<f64>,
}

/// The camber spline has fixed knots, so its value and slope at a fixed
/// station are fixed linear combinations of the joint points and of the two
/// end slopes: `c(s_i) = Σ_k W_ik p_k + E_i d_start + F_i d_end`, likewise
/// `c′(s_i)`. Built once per chain from the spline's cardinal functions; the
/// joint columns of the Jacobian use them in closed form.
#[derive(Clone, Debug, Default)]
struct CamberWeights {
    /// Joint points, by pairs of stations (stations 2P and 2P + 1 in the
    /// two lanes, a last odd station beside zero weights):
    /// `value[P * points + k]` = (W_{2P,k}, W_{2P+1,k}), and the same for the
    /// slope c′.
    value: Vec<[f64; 2]>,
    slope: Vec<[f64; 2]>,
    /// Weights of the end slope d_end at each pair of stations.
    end_value: Vec<[f64; 2]>,
    end_slope: Vec<[f64; 2]>,
    /// Suffix sums `Σ_{k > j + 1} W_ik` of every station and joint direction
    /// `j` (joint `j + 2`, turning the points beyond `p_{j+1}`), station-major
    /// with the stride [`lanes`] (the padding zero).
    suffix_value: Vec<f64>,
    suffix_slope: Vec<f64>,
}

/// The joint directions' count padded to an even number: the forward-mode
/// loops run over the directions in pairs of `f64` lanes with no scalar
/// remainder. The padding direction carries finite values nobody reads.
fn lanes(dirs: usize) -> usize {
    dirs + dirs % 2
}

impl CamberWeights {
    /// The weights of `camber` (its knots set) at the arc lengths `stations`.
    fn new(camber: &Spline, stations: &[f64]) -> Self {
        let points = camber.t.len();
        let dirs = points.saturating_sub(2);
        let mut basis = Spline::new(camber.t.clone(), vec![Vector2::zeros(); points]);
        let mut w = Self::default();
        let columns = |basis: &mut Spline, value: &mut Vec<Vec<f64>>, slope: &mut Vec<Vec<f64>>| {
            value.push(Vec::with_capacity(stations.len()));
            slope.push(Vec::with_capacity(stations.len()));
            for &s in stations {
                let (v, d1, _) = basis.eval(s);
                value.last_mut().expect("pushed").push(v.x);
                slope.last_mut().expect("pushed").push(d1.x);
            }
        };
        let (mut value, mut slope) = (Vec::new(), Vec::new());
        let zero = End::Clamped(Vector2::zeros());
        for k in 0..points {
            basis.p.fill(Vector2::zeros());
            basis.p[k] = Vector2::x();
            basis.fit(zero, zero);
            columns(&mut basis, &mut value, &mut slope);
        }
        basis.p.fill(Vector2::zeros());
        basis.fit(zero, End::Clamped(Vector2::x()));
        columns(&mut basis, &mut value, &mut slope);
        // Station i's weight of column `of`, zero beyond the last station.
        let at = |of: &Vec<f64>, i: usize| of.get(i).copied().unwrap_or(0.0);
        for pair in 0..stations.len().div_ceil(2) {
            let both = |of: &Vec<f64>| [at(of, 2 * pair), at(of, 2 * pair + 1)];
            w.value.extend(value[..points].iter().map(both));
            w.slope.extend(slope[..points].iter().map(both));
            w.end_value.push(both(&value[points]));
            w.end_slope.push(both(&slope[points]));
        }
        for i in 0..stations.len() {
            for j in 0..lanes(dirs) {
                let sum = |of: &[Vec<f64>]| (j + 2..points).map(|k| of[k][i]).sum::<f64>();
                let (v, s) = if j < dirs {
                    (sum(&value), sum(&slope))
                } else {
                    (0.0, 0.0)
                };
                w.suffix_value.push(v);
                w.suffix_slope.push(s);
            }
        }
        w
    }
}

impl SkinBuilder {
    /// A builder for `chain` with `params` (validated); allocates its buffers once.
    pub fn new(chain: &LinkChain, params: &SkinParams) -> Result<Self, GeometryError> {
        params.validate()?;
        let m = params.stations_per_side();
        let xi = cosine_fractions(m - 1);
        let mut half: Vec<f64> = xi
            .iter()
            .map(|&x| params.section.half_thickness(x))
            .collect();
        half[m - 1] = 0.0; // closed trailing edge, exactly
        let camber = Spline::new(chain.joint_arc_lengths(), Vec::new());
        let length = camber.t_end();
        let station_s: Vec<f64> = xi
            .iter()
            .enumerate()
            .map(|(i, &x)| if i + 1 == m { length } else { x * length })
            .collect();
        let weights = CamberWeights::new(&camber, &station_s);
        let station_at = station_s.iter().map(|&s| camber.locate_at(s)).collect();
        let side = Spline::new(vec![0.0; m], vec![Vector2::zeros(); m]);
        Ok(Self {
            chain: chain.clone(),
            params: *params,
            camber,
            xi,
            half,
            sides: [side.clone(), side],
            node_frac: cosine_fractions(params.panels / 2),
            nodes: vec![Vector2::zeros(); params.panels + 1],
            max_fold: (0.0, 0.0),
            station_at,
            station_t: vec![Vector2::zeros(); m],
            station_speed: vec![0.0; m],
            end_dir: Vector2::zeros(),
            weights,
            tan: SkinTangents::default(),
            boxes: Vec::new(),
            node_xi: Vec::new(),
        })
    }

    /// The section and panel count.
    pub fn params(&self) -> &SkinParams {
        &self.params
    }

    /// The skin for `Q`, with its Jacobian and the link carrying each panel.
    pub fn build(&mut self, q: &[f64]) -> Result<BodyGeometry, GeometryError> {
        let mut geom = BodyGeometry::default();
        self.build_into(q, &mut geom)?;
        Ok(geom)
    }

    /// [`SkinBuilder::build`] into `geom`, reusing its vectors: once `geom`
    /// holds a body of this builder, a build allocates nothing (a time loop
    /// keeps one body per stage and refills it). The bits are those of
    /// `build`. On an error `geom` is left partly written.
    pub fn build_into(&mut self, q: &[f64], geom: &mut BodyGeometry) -> Result<(), GeometryError> {
        let nc = self.chain.n_coords();
        if q.len() != nc {
            return Err(InvalidParameter::new(
                "q",
                format_args!("{} coordinates", q.len()),
                format!(
                    "Q = [x0, y0, θ, q1..q{}] must have {nc} entries",
                    self.chain.n_links()
                ),
            )
            .into());
        }
        check::finite_slice("Q", q)?;
        self.shape(q);
        self.check_valid()?;
        geom.nodes.clear();
        geom.nodes.extend_from_slice(&self.nodes);
        self.link_of_panel(&mut geom.link_of_panel);
        self.jacobian(q, &mut geom.node_jacobian);
        geom.update_panels()?;
        // `check_valid` ran the crossing test on exactly these nodes.
        geom.mark_simple();
        Ok(())
    }

    /// Fold and crossing checks on the last shape.
    fn check_valid(&mut self) -> Result<(), GeometryError> {
        let (fold, at) = self.max_fold;
        if fold.is_nan() || fold >= 1.0 {
            return Err(GeometryError::SelfIntersection {
                detail: format!(
                    "the skin folds on the inside of the bend at chord fraction {at:.3}: \
                     half-thickness × camber curvature = {fold:.3}, limit < 1"
                ),
            });
        }
        if let Some((i, j)) = first_crossing_in(&self.nodes, &mut self.boxes) {
            return Err(GeometryError::SelfIntersection {
                detail: format!("panels {i} and {j} meet"),
            });
        }
        Ok(())
    }

    /// Evaluates the node positions for `q` into `self.nodes` (no checks).
    fn shape(&mut self, q: &[f64]) {
        // Joint points and end-link directions.
        let mut angle = q[2];
        let mut p = Vector2::new(q[0], q[1]);
        self.camber.p.clear();
        self.camber.p.push(p);
        let mut first_dir = Vector2::zeros();
        let mut dir = Vector2::zeros();
        for (i, (l, qi)) in self.chain.lengths.iter().zip(&q[N_BASE..]).enumerate() {
            angle += qi;
            dir = Vector2::new(angle.cos(), angle.sin());
            if i == 0 {
                first_dir = dir;
            }
            p += dir * *l;
            self.camber.p.push(p);
        }
        self.camber.fit(End::Clamped(first_dir), End::Clamped(dir));
        self.end_dir = dir;

        // Stations on both sides.
        let length = self.camber.t_end();
        let mut fold = (0.0, 0.0);
        let mut nose_normal = Vector2::zeros();
        let [lower, upper] = &mut self.sides;
        for (i, (&xi, &half)) in self.xi.iter().zip(&self.half).enumerate() {
            let (c, dc, ddc) = self.camber.eval_at(self.station_at[i]);
            let speed = dc.norm();
            let t = dc / speed;
            self.station_t[i] = t;
            self.station_speed[i] = speed;
            let n = Vector2::new(-t.y, t.x);
            if i == 0 {
                nose_normal = n;
            }
            let yt = half * length;
            let kappa = dc.perp(&ddc) / (speed * speed * speed);
            let f = yt * kappa.abs();
            if f.is_nan() || f > fold.0 {
                fold = (f, xi);
            }
            lower.p[i] = c - n * yt;
            upper.p[i] = c + n * yt;
        }
        self.max_fold = fold;

        // Arc-length splines of each side, LE → TE.
        for (side, le_tangent) in [(lower, -nose_normal), (upper, nose_normal)] {
            side.t[0] = 0.0;
            for i in 1..side.p.len() {
                side.t[i] = side.t[i - 1] + (side.p[i] - side.p[i - 1]).norm();
            }
            side.fit(End::Clamped(le_tangent), End::Natural);
        }

        // Nodes at fixed fractions of each side's length.
        let half_n = self.params.panels / 2;
        let [lower, upper] = &self.sides;
        let (s_lower, s_upper) = (lower.t_end(), upper.t_end());
        for (j, &f) in self.node_frac.iter().enumerate() {
            let (pl, pu) = if j == half_n {
                (lower.p[lower.p.len() - 1], upper.p[upper.p.len() - 1])
            } else {
                (lower.eval(f * s_lower).0, upper.eval(f * s_upper).0)
            };
            self.nodes[half_n - j] = pl;
            self.nodes[half_n + j] = pu;
        }
    }

    /// Link carrying each panel's control point, from the chord fraction of
    /// its two nodes (interpolated linearly in σ between stations).
    fn link_of_panel(&mut self, links: &mut Vec<usize>) {
        let half_n = self.params.panels / 2;
        let xi = &self.xi;
        let xi_of = |side: &Spline, f: f64| -> f64 {
            let sigma = f * side.t_end();
            let i = side.t[1..side.t.len() - 1].partition_point(|&t| t <= sigma);
            let w = ((sigma - side.t[i]) / (side.t[i + 1] - side.t[i])).clamp(0.0, 1.0);
            xi[i] + w * (xi[i + 1] - xi[i])
        };
        let node_xi = &mut self.node_xi;
        node_xi.clear();
        node_xi.extend((0..=self.params.panels).map(|k| {
            if k <= half_n {
                xi_of(&self.sides[0], self.node_frac[half_n - k])
            } else {
                xi_of(&self.sides[1], self.node_frac[k - half_n])
            }
        }));
        let joints = &self.camber.t;
        let length = self.camber.t_end();
        let n_links = self.chain.n_links();
        links.clear();
        links.extend(node_xi.windows(2).map(|w| {
            let s = 0.5 * (w[0] + w[1]) * length;
            joints[1..n_links].partition_point(|&sj| sj <= s)
        }));
    }

    /// `∂node_k/∂Q_j`, analytic. The base columns follow from the
    /// construction's rigid-motion equivariance and joint 1's from θ's; the
    /// columns of joints 2…n are the forward-mode derivative of
    /// [`SkinBuilder::shape`] (see [`Self::joint_tangents`]). Call after
    /// `shape(q)`.
    fn jacobian(&mut self, q: &[f64], jac: &mut Vec<Vec<Vector2<f64>>>) {
        let nc = q.len();
        let nose = Vector2::new(q[0], q[1]);
        // The rows are kept and overwritten: no allocation once sized.
        jac.resize_with(self.nodes.len(), Vec::new);
        for (p, row) in self.nodes.iter().zip(jac.iter_mut()) {
            row.clear();
            row.resize(nc, Vector2::zeros());
            row[0] = Vector2::x();
            row[1] = Vector2::y();
            let r = p - nose;
            row[2] = Vector2::new(-r.y, r.x);
            // θ and q1 enter the shape only through their sum θ + q1 (the
            // head link's inertial angle), so the q1 column is θ's, exactly.
            row[N_BASE] = row[2];
        }
        if nc > N_BASE + 1 {
            self.joint_tangents(jac);
        }
    }

    /// The node tangents along joints 2…n (direction `j` is joint `j + 2`,
    /// `Q[N_BASE + 1 + j]`) into the rows of `jac` (columns `N_BASE + 1..`),
    /// by differentiating each step of [`SkinBuilder::shape`] at its last `q`:
    ///
    /// - joint point `p_k` turns about joint `i` when `q_i` changes:
    ///   `∂p_k = ẑ × (p_k − p_i)` for `k > i`, 0 otherwise; the head link's
    ///   direction (the camber's start slope) is fixed and the last link's
    ///   turns, `∂d_end = ẑ × d_end`;
    /// - the camber spline's knots are fixed, so its value and slope at the
    ///   fixed stations `s = ξ L` are fixed linear combinations of the joint
    ///   points and end slopes ([`CamberWeights`]), and so are their tangents:
    ///   suffix sums over the joints beyond each pivot;
    /// - station `c ± y_t n` moves by `∂c ± y_t ∂n`, with `n = ẑ × t̂` and,
    ///   in the plane, `∂n = −t̂ (t̂·U′) / |c′|` where `∂c′ = ẑ × U′`: only
    ///   the slope sum's part along the tangent is needed, a scalar sum over
    ///   the joints of `t̂·p_k`;
    /// - each side's knots (cumulative chord lengths) move by `û · ∂(p_i − p_{i−1})`,
    ///   its spline by the fit's derivative ([`Spline::fit_tangent_chord`],
    ///   each row's right-hand side as two interval parts), and node
    ///   `f σ_end` by the evaluation's derivative with the moving knots and
    ///   abscissa, in seven coefficients a node.
    ///
    /// Every step is linear in the tangents with coefficients from the shape
    /// that transform with the shape, and every coordinate's sum is formed
    /// the same way for a shape and its mirror image, so the mirror symmetry
    /// of the construction carries over exactly. The sums over the joints
    /// (a scan along the directions) run on two stations in the two `f64`
    /// lanes; everything else holds the tangents as x and y lanes
    /// ([`Lanes`]) over the directions, padded to an even count
    /// ([`lanes`]), so the loops over the directions vectorise.
    fn joint_tangents(&mut self, jac: &mut [Vec<Vector2<f64>>]) {
        let n_links = self.chain.n_links();
        let dirs = n_links - 1;
        let k = lanes(dirs);
        let points = n_links + 1;
        let tan = &mut self.tan;
        let joints = &self.camber.p;
        let w = &self.weights;
        // The camber at station i along direction j: the points beyond
        // p_{j+1} turn about it, ∂p_k = ẑ × (p_k − p_{j+1}) for k > j + 1, the
        // start slope stays and the end slope turns, ∂d_end = ẑ × d_end, so
        // ∂c_i = ẑ × U_ij with U_ij = F_i d_end + Σ_{k>j+1} W_ik p_k
        // − (Σ_{k>j+1} W_ik) p_{j+1} (the sums accumulated from the tail), and
        // ∂c′_i = ẑ × U′_ij likewise. The normal needs only U′'s part along
        // the tangent: in the plane ∂t̂ ⊥ t̂, so ∂t̂ = n (n·∂c′) / |c′| and
        // ∂n = ẑ × ∂t̂ = −t̂ (t̂·U′) / |c′| (n·(ẑ × U′) = t̂·U′), and
        // t̂·U′_ij = F′_i (t̂·d_end) + Σ_{k>j+1} W′_ik (t̂·p_k) − (Σ W′_ik) (t̂·p_{j+1})
        // is a scalar sum: the slope costs one lane where the vector form
        // took two and the tangent's projection.
        let m = self.xi.len();
        let length = self.camber.t_end();
        // A last odd station's partner in the pair writes a row past the
        // last station, which nobody reads.
        for side in &mut tan.stations {
            side.resize((m + m % 2) * k);
        }
        // The joint points with each coordinate in both lanes.
        tan.joints_x.clear();
        tan.joints_x.extend(joints.iter().map(|p| [p.x, p.x]));
        tan.joints_y.clear();
        tan.joints_y.extend(joints.iter().map(|p| [p.y, p.y]));
        let d_end = self.end_dir;
        tan.le_normal.resize(k);
        tan.le_tangent.resize(k);
        tan.pivot.resize(k);
        for (j, p) in joints[1..=dirs].iter().enumerate() {
            (tan.pivot.x[j], tan.pivot.y[j]) = (p.x, p.y);
        }
        // Two stations' sums a pass, station-major rows (the padding zero).
        tan.sums.resize(2 * k);
        tan.sum_along.resize(2 * k, 0.0);
        tan.pivot_along.resize(2 * k, 0.0);
        let [lower, upper] = &mut tan.stations;
        let pairs = w
            .value
            .chunks_exact(points)
            .zip(w.slope.chunks_exact(points))
            .zip(w.end_value.iter().zip(&w.end_slope));
        let outputs = lower
            .x
            .chunks_exact_mut(2 * k)
            .zip(lower.y.chunks_exact_mut(2 * k))
            .zip(
                upper
                    .x
                    .chunks_exact_mut(2 * k)
                    .zip(upper.y.chunks_exact_mut(2 * k)),
            );
        let suffixes = w
            .suffix_value
            .chunks(2 * k)
            .zip(w.suffix_slope.chunks(2 * k));
        for (pair, (((wv, ws), (end_v, end_s)), (((lx, ly), (ux, uy)), (sv, ss)))) in
            pairs.zip(outputs.zip(suffixes)).enumerate()
        {
            let (i0, i1) = (2 * pair, 2 * pair + 1);
            // Beside a last odd station: a finite dummy nobody reads.
            let t_of = |i: usize| self.station_t.get(i).copied().unwrap_or(Vector2::x());
            let (t0, t1) = (t_of(i0), t_of(i1));
            // The sums over the joints run along the directions (a scan),
            // so they take the two stations in the two lanes.
            let two = StationPair {
                t: ([t0.x, t1.x], [t0.y, t1.y]),
                value: wv,
                slope: ws,
                end: (*end_v, *end_s),
                joints: (&tan.joints_x, &tan.joints_y),
                d_end,
            };
            let (sx, sy) = (&mut tan.sums.x, &mut tan.sums.y);
            two.sums(
                dirs,
                sx.split_at_mut(k),
                sy.split_at_mut(k),
                tan.sum_along.split_at_mut(k),
                tan.pivot_along.split_at_mut(k),
            );
            // Then station by station, the directions in the lanes.
            for (e, i) in [i0, i1].into_iter().enumerate() {
                if i >= m {
                    break;
                }
                let r = e * k..(e + 1) * k;
                let t = if e == 0 { t0 } else { t1 };
                let inv_speed = 1.0 / self.station_speed[i];
                let station = StationDirs {
                    value: (&tan.sums.x[r.clone()], &tan.sums.y[r.clone()]),
                    along: &tan.sum_along[r.clone()],
                    pivot: (&tan.pivot.x[..k], &tan.pivot.y[..k]),
                    pivot_along: &tan.pivot_along[r.clone()],
                    suffix: (&sv[r.clone()], &ss[r.clone()]),
                    t,
                };
                let r = e * k..(e + 1) * k;
                let scale = self.half[i] * length * inv_speed;
                let (lx, ly) = (&mut lx[r.clone()], &mut ly[r.clone()]);
                station.sides(scale, lx, ly, &mut ux[r.clone()], &mut uy[r]);
                if i == 0 {
                    // The normal's tangent at the nose, ∂n = −t̂ (t̂·U′) / |c′|:
                    // the sides' clamped ends.
                    for j in 0..k {
                        let g = station.along(j) * inv_speed;
                        let dn = (-(t.x * g), -(t.y * g));
                        (tan.le_normal.x[j], tan.le_normal.y[j]) = dn;
                        (tan.le_tangent.x[j], tan.le_tangent.y[j]) = (-dn.0, -dn.1);
                    }
                }
            }
        }

        // Side knots, side splines and the nodes on them.
        let half_n = self.params.panels / 2;
        for (which, side) in self.sides.iter_mut().enumerate() {
            let dp = &tan.stations[which];
            let le = if which == 0 {
                &tan.le_tangent
            } else {
                &tan.le_normal
            };
            // The knots are the stations' cumulative chord lengths.
            side.fit_tangent_chord(
                k,
                dp,
                EndTangent::Clamped(&le.x, &le.y),
                EndTangent::Natural,
                &mut tan.knots,
                &mut tan.side_m,
            );
            for (j, &f) in self.node_frac.iter().enumerate() {
                let node = if which == 0 { half_n - j } else { half_n + j };
                let out = &mut jac[node][N_BASE + 1..];
                if j == half_n {
                    let (x, y) = dp.rows((m - 1) * k, dirs);
                    for (o, (&x, &y)) in out.iter_mut().zip(x.iter().zip(y)) {
                        *o = Vector2::new(x, y);
                    }
                    continue;
                }
                // Node `f σ_end` moves with the knots and its abscissa (every
                // lane, the padding's too, so the loop has no remainder).
                tan.node.resize(k);
                let node = (&mut tan.node.x[..], &mut tan.node.y[..]);
                side.value_tangent_at_fraction(f, k, &tan.knots, dp, &tan.side_m, node);
                for (o, (&x, &y)) in out.iter_mut().zip(tan.node.x.iter().zip(&tan.node.y)) {
                    *o = Vector2::new(x, y);
                }
            }
        }
    }
}

/// Two stations' data for their sums over the joints
/// ([`SkinBuilder::joint_tangents`]), one station in each `f64` lane.
struct StationPair<'a> {
    /// The camber's unit tangent at the stations, x and y.
    t: ([f64; 2], [f64; 2]),
    /// W and W′ of every joint point, and F and F′ of the end slope.
    value: &'a [[f64; 2]],
    slope: &'a [[f64; 2]],
    end: ([f64; 2], [f64; 2]),
    /// The joint points, each coordinate in both lanes.
    joints: (&'a [[f64; 2]], &'a [[f64; 2]]),
    d_end: Vector2<f64>,
}

/// Lane by lane: `a + b`, `a b`.
#[inline(always)]
fn add2(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    [a[0] + b[0], a[1] + b[1]]
}
#[inline(always)]
fn mul2(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    [a[0] * b[0], a[1] * b[1]]
}

/// The rows of the first and of the second station of a pair.
type TwoRows<'r> = (&'r mut [f64], &'r mut [f64]);

impl StationPair<'_> {
    /// For every direction `j < dirs`, from the tail: the sums
    /// `F d_end + Σ_{k>j+1} W_k p_k` (x and y), `F′ (t̂·d_end) +
    /// Σ_{k>j+1} W′_k (t̂·p_k)` and the pivot's `t̂·p_{j+1}`, each station's
    /// into its row.
    #[inline(always)]
    fn sums(&self, dirs: usize, x: TwoRows, y: TwoRows, along: TwoRows, pivot: TwoRows) {
        let points = dirs + 2;
        let (x0, x1) = (&mut x.0[..dirs], &mut x.1[..dirs]);
        let (y0, y1) = (&mut y.0[..dirs], &mut y.1[..dirs]);
        let (s0, s1) = (&mut along.0[..dirs], &mut along.1[..dirs]);
        let (q0, q1) = (&mut pivot.0[..dirs], &mut pivot.1[..dirs]);
        let (wv, ws) = (&self.value[..points], &self.slope[..points]);
        let (px, py) = (&self.joints.0[..points], &self.joints.1[..points]);
        let (tx, ty) = self.t;
        let d = self.d_end;
        let tau = |x: [f64; 2], y: [f64; 2]| add2(mul2(tx, x), mul2(ty, y));
        let mut acc_x = mul2([d.x, d.x], self.end.0);
        let mut acc_y = mul2([d.y, d.y], self.end.0);
        let mut acc_s = mul2(tau([d.x, d.x], [d.y, d.y]), self.end.1);
        // t̂·p_k of the point entering the sums, the last pivot's.
        let mut tau_k = tau(px[points - 1], py[points - 1]);
        for j in (0..dirs).rev() {
            let kk = j + 2;
            acc_x = add2(acc_x, mul2(px[kk], wv[kk]));
            acc_y = add2(acc_y, mul2(py[kk], wv[kk]));
            acc_s = add2(acc_s, mul2(tau_k, ws[kk]));
            tau_k = tau(px[j + 1], py[j + 1]);
            (x0[j], x1[j], y0[j], y1[j]) = (acc_x[0], acc_x[1], acc_y[0], acc_y[1]);
            (s0[j], s1[j], q0[j], q1[j]) = (acc_s[0], acc_s[1], tau_k[0], tau_k[1]);
        }
    }
}

/// One station's data for its tangents along every joint direction
/// ([`SkinBuilder::joint_tangents`]), lanes over the directions.
#[derive(Clone, Copy)]
struct StationDirs<'a> {
    /// F d_end + Σ_{k>j+1} W_ik p_k, x and y.
    value: (&'a [f64], &'a [f64]),
    /// F′ (t̂·d_end) + Σ_{k>j+1} W′_ik (t̂·p_k).
    along: &'a [f64],
    /// The pivot p_{j+1} of each direction and t̂·p_{j+1}.
    pivot: (&'a [f64], &'a [f64]),
    pivot_along: &'a [f64],
    /// Σ_{k>j+1} W_ik of the value and the slope.
    suffix: (&'a [f64], &'a [f64]),
    /// The camber's unit tangent at the station.
    t: Vector2<f64>,
}

impl<'a> StationDirs<'a> {
    /// `t̂·U′` along direction `j`: the slope's tangent along the camber's
    /// tangent, `∂n = −t̂ (t̂·U′) / |c′|`.
    #[inline(always)]
    fn along(&self, j: usize) -> f64 {
        self.along[j] - self.pivot_along[j] * self.suffix.1[j]
    }

    /// The tangents of the stations `c ∓ y_t n` of the lower and upper
    /// side along every direction, `ẑ × U ± t̂ (t̂·U′) scale` with
    /// `scale = y_t / |c′|`. The outputs are parameters so that the
    /// compiler knows they overlap nothing and vectorises the loop.
    #[inline(always)]
    fn sides(
        &self,
        scale: f64,
        lower_x: &mut [f64],
        lower_y: &mut [f64],
        upper_x: &mut [f64],
        upper_y: &mut [f64],
    ) {
        let k = lower_x.len();
        let (lower_y, upper_x, upper_y) = (&mut lower_y[..k], &mut upper_x[..k], &mut upper_y[..k]);
        // Every input cut to `k` entries: no bounds checks in the loop.
        let (vx, vy) = (&self.value.0[..k], &self.value.1[..k]);
        let (px, py) = (&self.pivot.0[..k], &self.pivot.1[..k]);
        let (sv, ss) = (&self.suffix.0[..k], &self.suffix.1[..k]);
        let (along, pivot_along) = (&self.along[..k], &self.pivot_along[..k]);
        let t = self.t;
        for j in 0..k {
            // U = value − p_{j+1} Σ W; ∂c = ẑ × U = (−U_y, U_x).
            let (ux, uy) = (vx[j] - px[j] * sv[j], vy[j] - py[j] * sv[j]);
            let g = (along[j] - pivot_along[j] * ss[j]) * scale;
            let (wx, wy) = (t.x * g, t.y * g);
            (lower_x[j], lower_y[j]) = (wx - uy, ux + wy);
            (upper_x[j], upper_y[j]) = (-(uy + wx), ux - wy);
        }
    }
}

/// Buffers of the forward-mode skin derivative ([`SkinBuilder::joint_tangents`]),
/// point-major lanes with one entry per joint direction (padded).
#[derive(Clone, Debug, Default)]
struct SkinTangents {
    /// Lower and upper stations.
    stations: [Lanes; 2],
    /// The joint points, each coordinate in both lanes of a pair.
    joints_x: Vec<[f64; 2]>,
    joints_y: Vec<[f64; 2]>,
    /// Each direction's pivot joint.
    pivot: Lanes,
    /// Two stations' rows of the sums over the joints: of the value (x, y),
    /// of the slope along t̂, and t̂·p_{j+1}.
    sums: Lanes,
    sum_along: Vec<f64>,
    pivot_along: Vec<f64>,
    knots: Vec<f64>,
    side_m: Lanes,
    /// One node's tangents.
    node: Lanes,
    le_normal: Lanes,
    le_tangent: Lanes,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_params_are_naca_0012_with_40_panels_and_valid() {
        let p = SkinParams::default();
        assert_eq!(p.section.thickness, 0.12);
        assert_eq!(p.panels, 40);
        p.validate().unwrap();
    }

    #[test]
    fn panel_count_limits_are_enforced() {
        let with = |panels| SkinParams {
            panels,
            ..SkinParams::default()
        };
        assert!(with(MIN_SKIN_PANELS).validate().is_ok());
        assert!(with(MAX_PANELS).validate().is_ok());
        for bad in [MIN_SKIN_PANELS - 2, MIN_SKIN_PANELS + 1, MAX_PANELS + 2] {
            let e = with(bad).validate().unwrap_err().to_string();
            assert!(
                e.contains("`panels`") && e.contains(&bad.to_string()),
                "{e}"
            );
        }
    }

    #[test]
    fn cosine_fractions_are_exact_at_the_ends_and_symmetric() {
        let f = cosine_fractions(20);
        assert_eq!((f[0], f[20]), (0.0, 1.0));
        for j in 0..=20 {
            assert!((f[j] + f[20 - j] - 1.0).abs() < 1e-15);
        }
    }

    /// The builder gives the same skin as the one-shot function, call after
    /// call (its buffers carry no state between builds).
    #[test]
    fn builder_reuse_is_stateless() {
        let chain = LinkChain::default_vehicle();
        let p = SkinParams::default();
        let mut q = vec![0.0; chain.n_coords()];
        q[9] = 0.2;
        let mut b = SkinBuilder::new(&chain, &p).unwrap();
        let first = b.build(&q).unwrap();
        let mut other = q.clone();
        other[4] = -0.3;
        b.build(&other).unwrap();
        let again = b.build(&q).unwrap();
        assert_eq!(first.nodes, again.nodes);
        assert_eq!(first.node_jacobian, again.node_jacobian);
        assert_eq!(first.nodes, build_skin(&chain, &q, &p).unwrap().nodes);
    }
}
