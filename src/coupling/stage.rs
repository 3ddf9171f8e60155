//! One integrator stage of the coupled problem: the fluid's generalised loads
//! and added mass put on the vehicle's hybrid dynamics
//! ([`crate::body::vehicle_stage`]).

use nalgebra::{DMatrix, DVector, Vector2};

use super::drag::friction_load;
use super::drive::{Prescribed, SpineDrive};
use super::stepper::{dynamics_error, Buffers, Current};
use super::{CouplingError, CouplingScheme, DragModel, SimConfig};
use crate::body::{stage_with_extra, Vehicle};
use crate::buffer::{sized_matrix, zeroed};
use crate::dynamics::{momentum, Stage};
use crate::geometry::{N_ACTUATED, N_BASE};

/// The fixed parts of the problem a stage needs.
pub(super) struct Context<'a> {
    pub config: &'a SimConfig,
    pub vehicle: &'a Vehicle,
    pub drive: &'a SpineDrive,
    pub qdd_last: &'a DVector<f64>,
}

/// The friction load and force (per unit span) of one stage, if a drag model is on.
pub(super) type StageFriction = Option<(DVector<f64>, Vector2<f64>)>;

/// The fluid a stage feels.
#[derive(Clone, Copy)]
pub(super) enum StageFluid<'a> {
    /// The flow solved about the stage's own body (none in vacuum).
    Solved(&'a Current),
    /// The generalised load and added mass per unit span extrapolated from
    /// committed solves (friction included: [`super::extrapolation`]).
    Extrapolated {
        load: &'a DVector<f64>,
        added_mass: &'a DMatrix<f64>,
    },
}

/// The hybrid dynamics at one stage: the prescribed spine, the tail springs and
/// dampers, the fluid (added mass implicit or lagged) and friction. The
/// solution goes into `buffers.hybrid`; returns the friction force (per unit
/// span) if a drag model is on and the flow was solved about the stage.
pub(super) fn accelerations(
    ctx: &Context,
    buffers: &mut Buffers,
    stage: &Stage,
    fluid: StageFluid,
) -> Result<StageFriction, CouplingError> {
    let n = stage.q.len();
    let config = ctx.config;
    let a = N_BASE..N_BASE + N_ACTUATED;
    let spine_qdd = match ctx.drive.eval(
        stage.t,
        &stage.q.as_slice()[a.clone()],
        &stage.qd.as_slice()[a],
        config.servo_frequency,
    ) {
        Prescribed::Accelerations(qdd) | Prescribed::Kinematics((_, _, qdd)) => qdd,
    };
    // The stage's extra mass: the fluid's added mass (implicit coupling) or
    // zero, in the workspace's kept matrix, written once.
    let mut extra = std::mem::take(&mut buffers.ws.extra_mass);
    sized_matrix(&mut extra, n, n);
    let mut f_ext = std::mem::take(&mut buffers.f_ext);
    zeroed(&mut f_ext, n);
    let mut friction = None;
    let span = config.span;
    let loads = match fluid {
        StageFluid::Solved(body) => body.sol.as_ref().map(|s| (&s.load_rest, &s.added_mass)),
        StageFluid::Extrapolated { load, added_mass } => Some((load, added_mass)),
    };
    let mut extra_written = false;
    if let Some((load, added_mass)) = loads {
        // Entry by entry, the sums of `f_ext += span * load` (a wrong length
        // goes on to the dynamics' dimension error).
        if load.len() == n {
            f_ext.zip_apply(load, |f, l| *f += span * l);
        } else {
            f_ext = span * load;
        }
        match config.coupling {
            CouplingScheme::AddedMassImplicit => {
                // Entry by entry, the same products as `span * added_mass`
                // (a wrong shape goes on to the dynamics' dimension error),
                // on the slices: the matrices' iterators cost more.
                if added_mass.shape() == extra.shape() {
                    let entries = extra.as_mut_slice().iter_mut().zip(added_mass.as_slice());
                    entries.for_each(|(e, a)| *e = span * a);
                } else {
                    extra = span * added_mass;
                }
                extra_written = true;
            }
            CouplingScheme::Explicit => f_ext -= span * (added_mass * ctx.qdd_last),
        }
    }
    if !extra_written {
        extra.fill(0.0);
    }
    if let StageFluid::Solved(body) = fluid {
        friction = friction_at(ctx, buffers, stage, body)?;
        if let Some((load, _)) = &friction {
            f_ext += span * load;
        }
    }
    let hybrid = stage_with_extra(
        ctx.vehicle,
        &buffers.model,
        &mut buffers.ws,
        stage,
        &spine_qdd,
        &f_ext,
        &mut extra,
        &mut buffers.hybrid,
    );
    buffers.ws.extra_mass = extra;
    buffers.f_ext = f_ext;
    hybrid.map_err(|e| dynamics_error(stage.t, e))?;
    Ok(friction)
}

/// The skin friction's load and force (per unit span) on `body` moving with
/// `stage`, if a drag model is on and `body` has a flow.
pub(super) fn friction_at(
    ctx: &Context,
    buffers: &mut Buffers,
    stage: &Stage,
    body: &Current,
) -> Result<StageFriction, CouplingError> {
    let (Some(sol), false) = (&body.sol, matches!(ctx.config.drag, DragModel::Paper)) else {
        return Ok(None);
    };
    let config = ctx.config;
    // Friction acts on the motion through the water.
    let com = com_velocity(ctx.vehicle, buffers, stage.q, stage.qd, stage.t)?;
    let speed = (com - sol.current).norm();
    let relative = &mut buffers.relative;
    relative.clear();
    relative.extend(sol.surface_velocity.iter().map(|v| v - sol.current));
    Ok(friction_load(
        &config.drag,
        config.fluid_density,
        config.chord,
        speed,
        &body.geom,
        &sol.fluid_velocity,
        relative,
    ))
}

/// Velocity of the centre of mass, the linear momentum over the mass, on the
/// loop's own model and workspace (the same value as
/// [`Vehicle::com_velocity`] to round-off).
pub(super) fn com_velocity(
    vehicle: &Vehicle,
    buffers: &mut Buffers,
    q: &DVector<f64>,
    qd: &DVector<f64>,
    t: f64,
) -> Result<Vector2<f64>, CouplingError> {
    let (p, _) = momentum(
        &buffers.model,
        &mut buffers.ws,
        q.as_slice(),
        qd.as_slice(),
        &Vector2::zeros(),
    )
    .map_err(|e| dynamics_error(t, e))?;
    Ok(p / vehicle.total_mass())
}
