//! One acceleration evaluation of the vehicle, as an integrator stage needs it.

use nalgebra::{DMatrix, DVector};

use super::Vehicle;
use crate::dynamics::{
    hybrid_dynamics_into, DynamicsError, HybridSolution, PlanarModel, Stage, Workspace,
};
use crate::geometry::N_ACTUATED;

/// Hybrid dynamics of `vehicle` at an integrator `stage`: the spine's q̈ prescribed
/// (`spine_qdd`, e.g. from [`crate::control::SpineSchedule::eval`] at `stage.t`),
/// the tail's springs and dampers applied, the base and tail free, under the
/// generalised force `f_ext` and the added mass `added_mass` (both in `Q`
/// coordinates, e.g. the fluid's). For an implicit stage the tail's `W` is added
/// to the mass matrix and `W a_ref` to the applied force
/// ([`crate::dynamics::Implicit`]). `model` must be `vehicle.model()`.
///
/// ```
/// use biofish::body::{vehicle_stage, Vehicle};
/// use biofish::control::SpineSchedule;
/// use biofish::dynamics::{Integrator, Workspace};
/// use nalgebra::DVector;
///
/// let vehicle = Vehicle::default();
/// let model = vehicle.model();
/// let mut ws = Workspace::new(&model);
/// let mut schedule = SpineSchedule::straight(&vehicle.chain).unwrap();
/// schedule.command_tail_root(0.0, 0.5, 0.5).unwrap();
/// let n = vehicle.n_coords();
/// let (mut q, mut qd) = (DVector::zeros(n), DVector::zeros(n));
/// let f_ext = DVector::zeros(n); // the flow's loads go here
/// let dt = 0.0025;
/// let mut torques = vec![];
/// for k in 0..40 {
///     let t = k as f64 * dt;
///     (q, qd) = Integrator::default()
///         .step(t, dt, &q, &qd, |stage| {
///             let (_, _, spine_qdd) = schedule.eval(stage.t);
///             vehicle_stage(&vehicle, &model, &mut ws, stage, &spine_qdd, &f_ext, None)
///                 .map(|sol| { torques = sol.torques; sol.qdd })
///         })
///         .unwrap();
/// }
/// assert_eq!(torques.len(), 6); // Q1…Q6 of the last stage
/// ```
pub fn vehicle_stage(
    vehicle: &Vehicle,
    model: &PlanarModel,
    ws: &mut Workspace,
    stage: &Stage,
    spine_qdd: &[f64; N_ACTUATED],
    f_ext: &DVector<f64>,
    added_mass: Option<&DMatrix<f64>>,
) -> Result<HybridSolution, DynamicsError> {
    let n = vehicle.n_coords();
    let mut extra = std::mem::take(&mut ws.extra_mass);
    match added_mass {
        Some(m) if m.shape() == extra.shape() => extra.copy_from(m),
        Some(m) => extra = m.clone(),
        None if extra.shape() == (n, n) => extra.fill(0.0),
        None => extra = DMatrix::zeros(n, n),
    }
    let mut out = HybridSolution::default();
    let result = stage_with_extra(
        vehicle, model, ws, stage, spine_qdd, f_ext, &mut extra, &mut out,
    );
    ws.extra_mass = extra;
    result.map(|()| out)
}

/// [`vehicle_stage`] with the added mass already in `extra` (n × n; the
/// implicit tail terms are added to it), so a time loop keeps the matrix
/// in its workspace instead of copying it each stage, and the solution in
/// `out` (reused: with the workspace sized, a stage allocates nothing).
#[allow(clippy::too_many_arguments)]
pub(crate) fn stage_with_extra(
    vehicle: &Vehicle,
    model: &PlanarModel,
    ws: &mut Workspace,
    stage: &Stage,
    spine_qdd: &[f64; N_ACTUATED],
    f_ext: &DVector<f64>,
    extra: &mut DMatrix<f64>,
    out: &mut HybridSolution,
) -> Result<(), DynamicsError> {
    let prescribed: [(usize, f64); N_ACTUATED] =
        std::array::from_fn(|i| (vehicle.actuated_coords().start + i, spine_qdd[i]));
    // The stage's buffers, out of the workspace while it is lent below.
    let mut scratch = std::mem::take(&mut ws.stage);
    let applied = &mut scratch.applied;
    vehicle.passive_torques_into(stage.q.as_slice(), stage.qd.as_slice(), applied);
    if let Some(imp) = &stage.implicit {
        vehicle.stiffness_diagonal_into(&mut scratch.stiffness);
        vehicle.damping_diagonal_into(&mut scratch.damping);
        imp.apply(&scratch.stiffness, &scratch.damping, extra, applied);
    }
    let result = hybrid_dynamics_into(
        model,
        ws,
        stage.q.as_slice(),
        stage.qd.as_slice(),
        &prescribed,
        &scratch.applied,
        f_ext,
        Some(extra),
        out,
    );
    ws.stage = scratch;
    result
}
