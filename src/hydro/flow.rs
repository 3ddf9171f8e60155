//! The flow state carried from step to step.

use nalgebra::{DMatrix, Vector2};
use serde::{Deserialize, Serialize};

use super::{BodyBox, FlowParams, HydroError, NearBodyEvent};
use crate::check::InvalidParameter;

/// A free wake vortex: position in the inertial frame (m) and circulation
/// (m²/s, counter-clockwise positive).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PointVortex {
    /// Position in the inertial frame, m.
    pub position: Vector2<f64>,
    /// Circulation, m²/s, counter-clockwise positive.
    pub gamma: f64,
}

/// What the last committed step leaves for the time derivative of the surface
/// potential in the next one.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub(crate) struct SurfaceHistory {
    /// Trailing-edge position (node 0).
    pub te: Vector2<f64>,
    /// Unit (Kirchhoff) potentials at the control points, N × nQ.
    pub unit_potentials: DMatrix<f64>,
    /// Circulatory part of the surface potential, φ − Σ_j Q̇_j φ_j.
    pub circulatory: Vec<f64>,
    pub gamma_bound: f64,
    /// The ambient current at that step (zero in states saved without it).
    #[serde(default = "zero_vector")]
    pub current: Vector2<f64>,
    /// The potential of the current's flow about the body at that step,
    /// −U·(φ_X, φ_Y) (empty for zero: states saved without it).
    #[serde(default)]
    pub current_potential: Vec<f64>,
}

fn zero_vector() -> Vector2<f64> {
    Vector2::zeros()
}

/// Everything carried from step to step: the free wake (oldest vortex first),
/// each vortex's velocity at the current time (the predictor of the next
/// convection step), and the surface potentials of the last committed step.
/// Serialises bit-exactly through serde_json.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Flow {
    params: FlowParams,
    steps: u64,
    vortices: Vec<PointVortex>,
    velocities: Vec<Vector2<f64>>,
    previous: Option<SurfaceHistory>,
    max_shed: f64,
    /// Every vortex the near-body rule moved out of the body, in order
    /// (absent from saved states without one).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    near_body: Vec<NearBodyEvent>,
}

impl Flow {
    /// Fluid at rest, no wake, no circulation.
    pub fn new(params: FlowParams) -> Result<Flow, HydroError> {
        params.validate()?;
        Ok(Self {
            params,
            steps: 0,
            vortices: Vec::new(),
            velocities: Vec::new(),
            previous: None,
            max_shed: 0.0,
            near_body: Vec::new(),
        })
    }

    /// Fluid carrying a prescribed free wake (oldest vortex first) and no bound
    /// circulation, e.g. for benchmarks or a vortex meeting a body. The vortices
    /// start with zero velocity, so the first convection step is first order.
    pub fn with_wake(params: FlowParams, vortices: Vec<PointVortex>) -> Result<Flow, HydroError> {
        if let Some(i) = vortices.iter().position(|v| {
            !(v.gamma.is_finite() && v.position.x.is_finite() && v.position.y.is_finite())
        }) {
            return Err(InvalidParameter::new(
                "vortices",
                format!("vortex {i}"),
                "positions and circulations must be finite",
            )
            .into());
        }
        let mut flow = Self::new(params)?;
        flow.velocities = vec![Vector2::zeros(); vortices.len()];
        flow.max_shed = vortices.iter().fold(0.0, |m, v| m.max(v.gamma.abs()));
        flow.vortices = vortices;
        Ok(flow)
    }

    /// Density, vortex core radius and shedding parameters.
    pub fn params(&self) -> &FlowParams {
        &self.params
    }

    /// Number of committed steps.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// Number of free wake vortices.
    pub fn n_wake(&self) -> usize {
        self.vortices.len()
    }

    /// Total circulation in the wake.
    pub fn wake_circulation(&self) -> f64 {
        self.vortices.iter().map(|v| v.gamma).sum()
    }

    /// Bound circulation of the last committed solution (0 before the first).
    pub fn bound_circulation(&self) -> f64 {
        self.previous.as_ref().map_or(0.0, |p| p.gamma_bound)
    }

    /// Largest |Γ| of any vortex shed so far (the scale for Kelvin's theorem).
    pub fn max_shed_circulation(&self) -> f64 {
        self.max_shed
    }

    /// Every wake vortex the near-body rule ([`super::NearBody::Reflect`])
    /// moved out of the body so far, in order.
    pub fn near_body_events(&self) -> &[NearBodyEvent] {
        &self.near_body
    }

    /// The free wake vortices, oldest first.
    pub fn vortices(&self) -> &[PointVortex] {
        &self.vortices
    }

    /// Velocity of each wake vortex at the current time, m/s.
    pub fn vortex_velocities(&self) -> &[Vector2<f64>] {
        &self.velocities
    }

    pub(crate) fn previous(&self) -> Option<&SurfaceHistory> {
        self.previous.as_ref()
    }

    /// Takes the surface history out for reuse by the next commit.
    pub(crate) fn take_history(&mut self) -> Option<SurfaceHistory> {
        self.previous.take()
    }

    /// Predictor positions x + Δt u of the wake after `dt` (first half of Heun's step).
    pub(crate) fn predict(&self, dt: f64, out: &mut Vec<Vector2<f64>>) {
        out.clear();
        out.extend(
            self.vortices
                .iter()
                .zip(&self.velocities)
                .map(|(v, u)| v.position + dt * u),
        );
    }

    /// Commits a step: new wake positions and velocities, the newly shed vortex
    /// (with its velocity) and the surface history.
    pub(crate) fn commit(
        &mut self,
        positions: &[Vector2<f64>],
        velocities: &[Vector2<f64>],
        shed: PointVortex,
        history: SurfaceHistory,
        near_body: &[NearBodyEvent],
    ) {
        debug_assert_eq!(positions.len(), self.vortices.len());
        debug_assert_eq!(velocities.len(), self.vortices.len() + 1);
        for (v, p) in self.vortices.iter_mut().zip(positions) {
            v.position = *p;
        }
        self.vortices.push(shed);
        self.velocities.clear();
        self.velocities.extend_from_slice(velocities);
        self.max_shed = self.max_shed.max(shed.gamma.abs());
        self.previous = Some(history);
        self.steps += 1;
        let step = self.steps;
        self.near_body
            .extend(near_body.iter().map(|e| NearBodyEvent { step, ..*e }));
    }

    /// Merges wake neighbours by the flow's [`super::Amalgamation`], if any,
    /// about a body in the box `body` whose surface potential peaks at
    /// `potential_scale` (largest |μ|). Returns the number of merges.
    pub(crate) fn amalgamate(&mut self, body: &BodyBox, potential_scale: f64) -> usize {
        match self.params.amalgamation {
            Some(a) => a.apply(
                body,
                potential_scale,
                &mut self.vortices,
                &mut self.velocities,
            ),
            None => 0,
        }
    }
}
