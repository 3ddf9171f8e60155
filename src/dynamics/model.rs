//! The planar multibody model (immutable data) and its workspace (scratch).
//!
//! One serial chain of joints, each carrying one rigid body. A fixed-base chain
//! (a pendulum, RBDL's planar chains) is a list of revolute joints; the
//! floating vehicle is `PrismaticX, PrismaticY, Revolute` (the base pose
//! `x0, y0, θ`, the first two bodies massless, the third the vehicle's base body)
//! followed by one revolute joint per link. Coordinate `k` of `Q` belongs to
//! joint `k`, so the model covers `Q = [x0, y0, θ, q1..q16]` of
//! `geometry::chain` exactly.

use nalgebra::{DMatrix, DVector, Matrix3, Vector2};
use serde::{Deserialize, Serialize};

use super::spatial::{self, Force, Motion};
use super::DynamicsError;
use crate::check::InvalidParameter;

/// Kind of a one-degree-of-freedom joint.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum JointKind {
    /// Translation along the parent frame's x axis.
    PrismaticX,
    /// Translation along the parent frame's y axis.
    PrismaticY,
    /// Rotation about the joint point.
    Revolute,
}

/// Mass properties of one rigid body, in its own frame.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct RigidBody {
    /// kg (0 for the massless frames of a floating base).
    pub mass: f64,
    /// Centre of mass in the body frame, m.
    pub com: Vector2<f64>,
    /// Rotational inertia about the centre of mass, kg·m².
    pub inertia: f64,
}

impl RigidBody {
    /// A body without mass or inertia (a joint that only carries its child).
    pub const MASSLESS: RigidBody = RigidBody {
        mass: 0.0,
        com: Vector2::new(0.0, 0.0),
        inertia: 0.0,
    };
}

/// A joint and the body it carries.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Joint {
    /// Revolute, or prismatic along the parent frame's x or y axis.
    pub kind: JointKind,
    /// Joint point in the parent body's frame, m.
    pub offset: Vector2<f64>,
    /// The body the joint carries.
    pub body: RigidBody,
}

/// A planar serial chain. `Q[k]` is the coordinate of `joints[k]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PlanarModel {
    /// The joints, root first; joint k's parent is joint k − 1.
    pub joints: Vec<Joint>,
    /// Position and orientation of the root frame (the parent of joint 0).
    pub root_origin: Vector2<f64>,
    /// Orientation of the root frame, rad.
    pub root_angle: f64,
    /// Gravitational acceleration, m/s² (zero for a neutrally buoyant vehicle).
    pub gravity: Vector2<f64>,
}

impl PlanarModel {
    /// A fixed-base chain of revolute joints: `bodies[i]` hangs from joint i,
    /// which sits `offsets[i]` along the x axis of body i−1 (of the root frame for i = 0).
    pub fn fixed_chain(
        root_angle: f64,
        offsets: &[f64],
        bodies: &[RigidBody],
        gravity: Vector2<f64>,
    ) -> Result<Self, DynamicsError> {
        if offsets.len() != bodies.len() {
            return Err(DynamicsError::Dimension {
                what: "offsets",
                expected: bodies.len(),
                got: offsets.len(),
            });
        }
        let joints = offsets
            .iter()
            .zip(bodies)
            .map(|(&o, &body)| Joint {
                kind: JointKind::Revolute,
                offset: Vector2::new(o, 0.0),
                body,
            })
            .collect();
        let model = Self {
            joints,
            root_origin: Vector2::zeros(),
            root_angle,
            gravity,
        };
        model.validate()?;
        Ok(model)
    }

    /// Number of generalised coordinates (= joints).
    pub fn n_coords(&self) -> usize {
        self.joints.len()
    }

    /// Checks masses, inertias and offsets: finite, non-negative, and every
    /// joint must move some mass (otherwise the mass matrix is singular).
    pub fn validate(&self) -> Result<(), DynamicsError> {
        if self.joints.is_empty() {
            return Err(InvalidParameter::new("joints", "[]", "at least one joint").into());
        }
        for (k, j) in self.joints.iter().enumerate() {
            let b = &j.body;
            let finite = [b.mass, b.com.x, b.com.y, b.inertia, j.offset.x, j.offset.y]
                .iter()
                .all(|v| v.is_finite());
            if !finite || b.mass < 0.0 || b.inertia < 0.0 {
                return Err(InvalidParameter::new(
                    "joints.body",
                    format_args!("joint {k}: {b:?}"),
                    "mass and inertia must be finite and >= 0",
                )
                .into());
            }
        }
        let last = self.joints.last().expect("non-empty").body;
        if !(last.mass > 0.0 && last.inertia > 0.0) {
            return Err(InvalidParameter::new(
                "joints.body",
                format_args!("last body {last:?}"),
                "the outermost body needs mass > 0 and inertia > 0",
            )
            .into());
        }
        if !(self.gravity.x.is_finite() && self.gravity.y.is_finite()) {
            return Err(InvalidParameter::new(
                "gravity",
                format_args!("{:?}", self.gravity),
                "must be finite",
            )
            .into());
        }
        Ok(())
    }

    /// Checks the length and finiteness of a coordinate-sized vector.
    pub(crate) fn check(&self, what: &'static str, v: &[f64]) -> Result<(), DynamicsError> {
        if v.len() != self.n_coords() {
            return Err(DynamicsError::Dimension {
                what,
                expected: self.n_coords(),
                got: v.len(),
            });
        }
        if let Some(i) = v.iter().position(|x| !x.is_finite()) {
            return Err(DynamicsError::NonFinite {
                what,
                index: i,
                value: v[i],
            });
        }
        Ok(())
    }
}

/// Scratch space of the recursions; holds nothing between calls that matters.
///
/// Positions are stored relative to a reference point fixed in the world at the
/// current instant (the first revolute joint: the nose of a floating vehicle, the
/// pivot of a fixed chain). Spatial vectors are then taken about that point, which
/// keeps the planar inertias free of the `m|c|²` cancellation a vehicle far from
/// the world origin would otherwise suffer. The recursions are valid about any
/// point fixed in the inertial frame.
#[derive(Clone, Debug)]
pub struct Workspace {
    /// World position of the reference point.
    pub(crate) reference: Vector2<f64>,
    /// Position (relative to `reference`) and orientation of each body frame.
    pub(crate) origin: Vec<Vector2<f64>>,
    pub(crate) angle: Vec<f64>,
    /// Joint axis (world Plücker coordinates).
    pub(crate) axis: Vec<Motion>,
    /// Body inertia at the world origin.
    pub(crate) inertia: Vec<Matrix3<f64>>,
    /// Body velocity, velocity-product acceleration `v ×ₘ S q̇`, acceleration, force.
    pub(crate) vel: Vec<Motion>,
    pub(crate) cor: Vec<Motion>,
    pub(crate) acc: Vec<Motion>,
    pub(crate) force: Vec<Force>,
    /// Composite or articulated inertia.
    pub(crate) comp: Vec<Matrix3<f64>>,
    /// The hybrid dynamics' matrices and index lists, kept between calls.
    pub(crate) hybrid: HybridScratch,
    /// A stage's extra mass (the fluid's added mass and the implicit tail
    /// terms, [`crate::body::vehicle_stage`]), kept between calls.
    pub(crate) extra_mass: DMatrix<f64>,
    /// A vehicle stage's and the rate impulse's buffers.
    pub(crate) stage: StageScratch,
    /// The model and the `q` of the last position pass, bit for bit: a pass
    /// for the same model and `q` (a stage's momentum, mass matrix and bias
    /// forces; the impulse and the outputs at the state reached) finds its
    /// frames already there.
    positions_of: PositionsKey,
    /// The structure's mass matrix on the frames of the last position pass
    /// (`None` until [`super::crba::crba_into`] computes it; a new pass
    /// clears it): the impulse at the end of a step and the outputs at the
    /// state it reaches need the same M(q).
    pub(crate) mass: Option<DMatrix<f64>>,
    /// The storage of a cleared `mass`, kept for the next one.
    pub(crate) spare_mass: DMatrix<f64>,
}

/// What a position pass depends on: the model's joints and root and `q`.
#[derive(Clone, Debug, Default)]
struct PositionsKey {
    valid: bool,
    joints: Vec<Joint>,
    root: (Vector2<f64>, f64),
    q: Vec<f64>,
}

impl PositionsKey {
    /// Whether the last pass was for `model` and `q`, every number compared
    /// by its bits (so −0.0 and 0.0 differ and a NaN matches only itself).
    fn matches(&self, model: &PlanarModel, q: &[f64]) -> bool {
        let same = |a: f64, b: f64| a.to_bits() == b.to_bits();
        let same2 = |a: &Vector2<f64>, b: &Vector2<f64>| same(a.x, b.x) && same(a.y, b.y);
        self.valid
            && self.q.len() == q.len()
            && self.q.iter().zip(q).all(|(a, b)| same(*a, *b))
            && same2(&self.root.0, &model.root_origin)
            && same(self.root.1, model.root_angle)
            && self.joints.len() == model.joints.len()
            && self.joints.iter().zip(&model.joints).all(|(a, b)| {
                a.kind == b.kind
                    && same2(&a.offset, &b.offset)
                    && same(a.body.mass, b.body.mass)
                    && same2(&a.body.com, &b.body.com)
                    && same(a.body.inertia, b.body.inertia)
            })
    }

    /// Records `model` and `q` (reusing the vectors' storage).
    fn set(&mut self, model: &PlanarModel, q: &[f64]) {
        self.joints.clear();
        self.joints.extend_from_slice(&model.joints);
        self.root = (model.root_origin, model.root_angle);
        self.q.clear();
        self.q.extend_from_slice(q);
        self.valid = true;
    }
}

/// Buffers of [`super::hybrid_dynamics`], sized on first use, so a time loop
/// allocates them once.
#[derive(Clone, Debug, Default)]
pub(crate) struct HybridScratch {
    /// The mass matrix M_s (+ M_extra).
    pub mass: DMatrix<f64>,
    pub is_prescribed: Vec<bool>,
    pub free: Vec<usize>,
    pub zero: Vec<f64>,
    /// The free block M_FF (factorised in place) and its right-hand side.
    pub mff: DMatrix<f64>,
    pub rhs: DVector<f64>,
    /// The bias forces h.
    pub bias: Vec<f64>,
}

/// Buffers of an integrator stage of a vehicle ([`crate::body::vehicle_stage`])
/// and of [`super::impose_rates`], sized on first use.
#[derive(Clone, Debug, Default)]
pub(crate) struct StageScratch {
    /// The applied generalised force (springs, dampers, implicit terms).
    pub applied: DVector<f64>,
    /// The tail's stiffness and damping diagonals (`Q`-length).
    pub stiffness: DVector<f64>,
    pub damping: DVector<f64>,
    /// The impulse's mass matrix, its free block and right-hand side, the
    /// rate jumps and the index lists.
    pub mass: DMatrix<f64>,
    pub mff: DMatrix<f64>,
    pub rhs: DVector<f64>,
    pub jump: DVector<f64>,
    pub is_prescribed: Vec<bool>,
    pub free: Vec<usize>,
}

impl Workspace {
    /// Buffers sized for `model`.
    pub fn new(model: &PlanarModel) -> Self {
        let n = model.n_coords();
        Self {
            reference: Vector2::zeros(),
            origin: vec![Vector2::zeros(); n],
            angle: vec![0.0; n],
            axis: vec![Motion::zeros(); n],
            inertia: vec![Matrix3::zeros(); n],
            vel: vec![Motion::zeros(); n],
            cor: vec![Motion::zeros(); n],
            acc: vec![Motion::zeros(); n],
            force: vec![Force::zeros(); n],
            comp: vec![Matrix3::zeros(); n],
            hybrid: HybridScratch::default(),
            extra_mass: DMatrix::zeros(0, 0),
            stage: StageScratch::default(),
            positions_of: PositionsKey::default(),
            mass: None,
            spare_mass: DMatrix::zeros(0, 0),
        }
    }

    /// World centre of mass of body `k` after the last kinematics pass.
    pub fn body_com(&self, model: &PlanarModel, k: usize) -> Vector2<f64> {
        rotate(self.angle[k], &model.joints[k].body.com) + self.origin[k] + self.reference
    }

    /// World frame (origin, angle) of body `k` after the last kinematics pass.
    pub fn body_frame(&self, k: usize) -> (Vector2<f64>, f64) {
        (self.origin[k] + self.reference, self.angle[k])
    }
}

pub(crate) fn rotate(angle: f64, v: &Vector2<f64>) -> Vector2<f64> {
    let (s, c) = angle.sin_cos();
    Vector2::new(c * v.x - s * v.y, s * v.x + c * v.y)
}

/// Position pass: frames, joint axes and world inertias from `q`; nothing
/// to do when the last pass was for the same model and `q` (only this pass
/// writes the frames, axes and inertias).
pub(crate) fn positions(model: &PlanarModel, ws: &mut Workspace, q: &[f64]) {
    if ws.positions_of.matches(model, q) {
        return;
    }
    position_pass(model, ws, q);
    ws.positions_of.set(model, q);
    if let Some(m) = ws.mass.take() {
        ws.spare_mass = m;
    }
}

/// [`positions`] without the check.
fn position_pass(model: &PlanarModel, ws: &mut Workspace, q: &[f64]) {
    // The reference point: the first revolute joint's position.
    let mut origin = model.root_origin;
    let angle = model.root_angle;
    let mut reference = origin;
    for (k, j) in model.joints.iter().enumerate() {
        reference = origin + rotate(angle, &j.offset);
        if j.kind == JointKind::Revolute {
            break;
        }
        origin = reference + q[k] * rotate(angle, &prismatic_direction(j.kind));
        reference = origin;
    }
    ws.reference = reference;
    let mut origin = model.root_origin - ws.reference;
    let mut angle = model.root_angle;
    for (k, j) in model.joints.iter().enumerate() {
        let p = origin + rotate(angle, &j.offset);
        match j.kind {
            JointKind::Revolute => {
                ws.axis[k] = spatial::revolute_axis(&p);
                origin = p;
                angle += q[k];
            }
            JointKind::PrismaticX | JointKind::PrismaticY => {
                let e = rotate(angle, &prismatic_direction(j.kind));
                ws.axis[k] = spatial::prismatic_axis(&e);
                origin = p + q[k] * e;
            }
        }
        ws.origin[k] = origin;
        ws.angle[k] = angle;
        let com = origin + rotate(angle, &j.body.com);
        ws.inertia[k] = spatial::inertia_at_origin(j.body.mass, &com, j.body.inertia);
    }
}

fn prismatic_direction(kind: JointKind) -> Vector2<f64> {
    if kind == JointKind::PrismaticX {
        Vector2::new(1.0, 0.0)
    } else {
        Vector2::new(0.0, 1.0)
    }
}

/// Position and velocity pass: also body velocities and `v ×ₘ S q̇`.
pub(crate) fn velocities(model: &PlanarModel, ws: &mut Workspace, q: &[f64], qd: &[f64]) {
    positions(model, ws, q);
    velocity_pass(model, ws, qd);
}

/// The velocity part of [`velocities`], on the frames of the last
/// [`positions`] pass (which the caller ran for the same `q`).
pub(crate) fn velocity_pass(model: &PlanarModel, ws: &mut Workspace, qd: &[f64]) {
    let mut v = Motion::zeros();
    for (k, &qdk) in qd.iter().enumerate().take(model.n_coords()) {
        let s = ws.axis[k] * qdk;
        v += s;
        ws.vel[k] = v;
        ws.cor[k] = spatial::cross_motion(&v, &s);
    }
}

/// The gravity field as a fictitious acceleration of the root.
pub(crate) fn root_acceleration(model: &PlanarModel) -> Motion {
    Motion::new(0.0, -model.gravity.x, -model.gravity.y)
}

pub(crate) fn to_dvector(v: &[f64]) -> DVector<f64> {
    DVector::from_column_slice(v)
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// The frames, axes and inertias of a pass, as bits.
    fn frames(ws: &Workspace) -> Vec<u64> {
        let mut bits = vec![ws.reference.x.to_bits(), ws.reference.y.to_bits()];
        for k in 0..ws.angle.len() {
            bits.push(ws.angle[k].to_bits());
            bits.extend(ws.origin[k].iter().map(|v| v.to_bits()));
            bits.extend(ws.axis[k].iter().map(|v| v.to_bits()));
            bits.extend(ws.inertia[k].iter().map(|v| v.to_bits()));
        }
        bits
    }

    /// A three-link pendulum whose middle joint sits `offset` along the
    /// first link: two offsets are two models of the same shape.
    pub(crate) fn three_link_chain(offset: f64) -> PlanarModel {
        let body = RigidBody {
            mass: 1.5,
            com: Vector2::new(0.2, 0.01),
            inertia: 0.03,
        };
        PlanarModel::fixed_chain(0.1, &[0.0, offset, 0.4], &[body; 3], Vector2::zeros()).unwrap()
    }

    #[test]
    fn a_repeated_position_pass_keeps_the_frames_of_a_fresh_one() {
        let (model, other) = (three_link_chain(0.4), three_link_chain(0.5));
        let (a, b) = ([0.3, -0.2, 0.7], [0.3, -0.2, 0.70001]);
        let fresh = |m: &PlanarModel, q: &[f64]| {
            let mut ws = Workspace::new(m);
            positions(m, &mut ws, q);
            frames(&ws)
        };
        let mut ws = Workspace::new(&model);
        positions(&model, &mut ws, &a);
        assert_eq!(frames(&ws), fresh(&model, &a));
        // Another q, the same q again, another model: each as a fresh pass.
        positions(&model, &mut ws, &b);
        assert_eq!(frames(&ws), fresh(&model, &b));
        assert_ne!(frames(&ws), fresh(&model, &a));
        positions(&model, &mut ws, &b);
        assert_eq!(frames(&ws), fresh(&model, &b));
        positions(&other, &mut ws, &b);
        assert_eq!(frames(&ws), fresh(&other, &b));
        assert_ne!(frames(&ws), fresh(&model, &b));
        // −0.0 is not 0.0 to the key: the pass runs again (same frames here).
        positions(&other, &mut ws, &[-0.0, -0.2, 0.7]);
        assert_eq!(frames(&ws), fresh(&other, &[0.0, -0.2, 0.7]));
    }
}
