//! The rigid foil every flow validation case flies ([`RigidFoil`]) and the
//! time loop they share ([`FoilRun`]).
//!
//! The foil flies at speed U towards −x through still fluid, its leading edge
//! on the left, so in its own frame the stream runs along +x. It starts
//! impulsively from rest to U at t = 0. Rigid coordinates are
//! `Q = [x_pivot, y_pivot, α_geo]` (see [`RigidShape`]), α_geo = −α for the
//! nose-up incidence α, and the pitch, if any, is harmonic:
//!
//! ```text
//! x_pivot = −U t,   α_pitch = P sin ωt,   ω = 2kU/c.
//! ```
//!
//! Step n of the loop ends at tₙ = n Δt: the case places the foil at tₙ, the
//! flow is solved about it (as often as the case needs, uncommitted), and one
//! solution is committed (its vortex shed, the wake convected).

use serde::{Deserialize, Serialize};

use crate::check::{self, InvalidParameter};
use crate::geometry::{BodyGeometry, CoordinateSection, GeometryError, NacaSection, RigidShape};
use crate::hydro::{Flow, FlowParams, FlowSolution, FlowSolver, HydroError};

/// Most steps a case may take.
const MAX_STEPS: f64 = 1e6;

/// A rigid section (NACA, or from a coordinate file) in a flow, and how long
/// and how finely it is simulated. SI units, angles in radians.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RigidFoil {
    /// The NACA 00TT section (unless `coordinates` is set).
    pub section: NacaSection,
    /// A section from a coordinate file; when set it replaces `section`.
    #[serde(default)]
    pub coordinates: Option<CoordinateSection>,
    /// Chord c, m.
    pub chord: f64,
    /// Flight speed U, m/s.
    pub speed: f64,
    /// Number of panels (even).
    pub panels: usize,
    /// Time step, s.
    pub dt: f64,
    /// Simulated time, s.
    pub duration: f64,
    /// Pitch amplitude P about the pivot, rad (nose-up).
    pub pitch_amplitude: f64,
    /// Reduced frequency k = ωc / 2U of the harmonic motion.
    pub reduced_frequency: f64,
    /// Pivot as a fraction of chord from the leading edge.
    pub pivot: f64,
    /// Density and wake core radius.
    pub flow: FlowParams,
}

impl Default for RigidFoil {
    /// A NACA 0012 of unit chord at 1 m/s in water, 80 panels, Δt = 0.02 s for
    /// 10 s, pivot at the quarter chord, no pitch (k = 0.5 if pitched).
    fn default() -> Self {
        Self {
            section: NacaSection::naca0012(),
            coordinates: None,
            chord: 1.0,
            speed: 1.0,
            panels: 80,
            dt: 0.02,
            duration: 10.0,
            pitch_amplitude: 0.0,
            reduced_frequency: 0.5,
            pivot: 0.25,
            flow: FlowParams::default(),
        }
    }
}

impl RigidFoil {
    /// Angular frequency ω = 2kU/c.
    pub fn omega(&self) -> f64 {
        2.0 * self.reduced_frequency * self.speed / self.chord
    }

    /// The panelled section: `coordinates` if given, else the NACA `section`.
    pub fn shape(&self) -> Result<RigidShape, GeometryError> {
        match &self.coordinates {
            Some(c) => RigidShape::section(c, self.chord, self.panels, self.pivot),
            None => RigidShape::naca(self.section, self.chord, self.panels, self.pivot),
        }
    }

    /// Dynamic pressure times chord, ½ρU²c: the scale of the coefficients.
    pub fn dynamic_load(&self) -> f64 {
        0.5 * self.flow.density * self.speed * self.speed * self.chord
    }

    /// Number of steps of `dt` in `duration` (at least one).
    pub fn steps(&self) -> usize {
        (self.duration / self.dt).round().max(1.0) as usize
    }

    /// The prescribed pitch (α, α̇, α̈) at time t: P sin ωt, nose-up.
    pub fn pitch(&self, t: f64) -> (f64, f64, f64) {
        let w = self.omega();
        let (s, c) = (w * t).sin_cos();
        let p = self.pitch_amplitude;
        (p * s, p * w * c, -p * w * w * s)
    }

    /// The first field that fails its check, given the extra positive fields
    /// `positive` of the case (checked after chord, speed, dt and duration) and
    /// its extra finite fields `finite` (checked after pitch amplitude and pivot).
    /// The flow parameters are the caller's to check first.
    pub(crate) fn check(
        &self,
        positive: &[(&'static str, f64)],
        finite: &[(&'static str, f64)],
    ) -> Result<(), InvalidParameter> {
        let base = [
            ("chord", self.chord),
            ("speed", self.speed),
            ("dt", self.dt),
            ("duration", self.duration),
        ];
        for &(name, v) in base.iter().chain(positive) {
            check::positive(name, v)?;
        }
        let base = [
            ("pitch_amplitude", self.pitch_amplitude),
            ("pivot", self.pivot),
        ];
        for &(name, v) in base.iter().chain(finite) {
            check::finite(name, v)?;
        }
        Ok(())
    }

    /// The step count's check, last of a case's.
    pub(crate) fn check_steps(&self) -> Result<(), InvalidParameter> {
        check::ensure(
            !(self.duration / self.dt > MAX_STEPS),
            "duration",
            self.duration,
            format!("at most 1e6 steps of dt = {}", self.dt),
        )
    }
}

/// The time loop of a rigid foil: its shape, the flow and the solver's
/// buffers, and the steps committed so far.
pub struct FoilRun {
    shape: RigidShape,
    solver: FlowSolver,
    flow: Flow,
    dt: f64,
    steps: u64,
}

impl FoilRun {
    /// The foil at rest in fluid at rest. `foil` must be checked.
    pub fn new(foil: &RigidFoil) -> Result<Self, crate::Error> {
        let shape = foil.shape()?;
        // The foil is rigid: its influence matrices are kept from its own frame.
        let solver = FlowSolver::for_rigid_body(&shape.geometry(&[0.0; 3])?)?;
        Ok(Self {
            shape,
            solver,
            flow: Flow::new(foil.flow.clone())?,
            dt: foil.dt,
            steps: 0,
        })
    }

    /// The panelled foil.
    pub fn shape(&self) -> &RigidShape {
        &self.shape
    }

    /// The wake and surface history.
    pub fn flow(&self) -> &Flow {
        &self.flow
    }

    /// Steps committed so far.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// Time at the end of the next step, s.
    pub fn next_time(&self) -> f64 {
        (self.steps + 1) as f64 * self.dt
    }

    /// Whether the next step is the first, the impulsive start (a case sets
    /// Q̈ = Q̇/Δt there: from rest to the motion within the step).
    pub fn starting(&self) -> bool {
        self.steps == 0
    }

    /// The body at coordinates `q`.
    pub fn geometry(&self, q: &[f64; 3]) -> Result<BodyGeometry, GeometryError> {
        self.shape.geometry(q)
    }

    /// The flow about `geom` moving with `qd` at the end of the next step
    /// (not committed).
    pub fn solve(
        &mut self,
        geom: &BodyGeometry,
        qd: &[f64; 3],
    ) -> Result<FlowSolution, HydroError> {
        self.solver.solve(&self.flow, geom, qd, self.dt)
    }

    /// The steady flow about `geom` moving with `qd` (straight wake; cannot be
    /// committed).
    pub fn solve_steady(
        &mut self,
        geom: &BodyGeometry,
        qd: &[f64; 3],
    ) -> Result<FlowSolution, HydroError> {
        self.solver.solve_steady(self.flow.params(), geom, qd)
    }

    /// Commits `sol`, the flow about `geom` of this step, and counts the step.
    pub fn commit(&mut self, geom: &BodyGeometry, sol: &FlowSolution) -> Result<(), HydroError> {
        self.solver.advance(&mut self.flow, geom, sol, self.dt)?;
        self.steps += 1;
        Ok(())
    }
}
