//! A rigid symmetric NACA section in canonical motions: the validation cases of
//! the panel method (steady incidence, Wagner's impulsive start, Theodorsen's
//! and Garrick's harmonic plunge, harmonic pitch) and the `biofish airfoil`
//! command share this driver.
//!
//! The foil flies at speed U towards −x through still fluid, its leading edge
//! on the left, so in its own frame the stream runs along +x. It starts
//! impulsively from rest to U at t = 0. Rigid coordinates are
//! `Q = [x_pivot, y_pivot, α_geo]` (see [`RigidShape`]), with
//!
//! ```text
//! x_pivot = −U t,   y_pivot = H sin ωt (plunge, positive up),
//! α = α₀ + P sin ωt (nose-up incidence, pitch), α_geo = −α,   ω = 2kU/c.
//! ```
//!
//! Coefficients are on ½ρU²c: `cl` = F_y, `ct` = −F_x (thrust, along the
//! motion), `cm` about the quarter chord, nose-up positive (on ½ρU²c²), and
//! `cpow` the power put into the fluid (on ½ρU³c).

use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

use super::{integrate_loads, Flow, FlowParams, FlowSolver, HydroError};
use crate::check::{self, InvalidParameter};
use crate::geometry::{BodyGeometry, NacaSection, RigidShape};

/// The prescribed motion.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum AirfoilMotion {
    /// The steady solution at incidence α₀ (straight wake to infinity).
    Steady,
    /// Impulsive start at incidence α₀ (Wagner's problem).
    Impulsive,
    /// Harmonic plunge of amplitude H at reduced frequency k.
    Plunge,
    /// Harmonic pitch of amplitude P about the pivot at reduced frequency k.
    Pitch,
}

/// One case of a rigid foil in a canonical motion. SI units, angles in radians.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct AirfoilCase {
    /// The canonical motion.
    pub motion: AirfoilMotion,
    /// The thickness section.
    pub section: NacaSection,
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
    /// Mean nose-up incidence α₀, rad.
    pub alpha: f64,
    /// Plunge amplitude H of the pivot, m (positive up).
    pub plunge_amplitude: f64,
    /// Pitch amplitude P, rad (nose-up).
    pub pitch_amplitude: f64,
    /// Pivot as a fraction of chord from the leading edge.
    pub pivot: f64,
    /// Reduced frequency k = ωc / 2U.
    pub reduced_frequency: f64,
    /// Fluid density, vortex core and shedding.
    pub flow: FlowParams,
}

/// One output row.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct AirfoilSample {
    /// Time, s.
    pub t: f64,
    /// Lift coefficient, F_y on ½ρU²c.
    pub cl: f64,
    /// Thrust coefficient, −F_x on ½ρU²c.
    pub ct: f64,
    /// Moment coefficient about the quarter chord, nose-up positive, on ½ρU²c².
    pub cm: f64,
    /// Power put into the fluid, on ½ρU³c.
    pub cpow: f64,
    /// Circulation bound to the foil, m²/s.
    pub gamma_bound: f64,
    /// Total circulation of the wake, m²/s.
    pub gamma_wake: f64,
    /// Number of wake vortices.
    pub n_wake: usize,
    /// Pivot height, m.
    pub h: f64,
    /// Nose-up incidence, rad.
    pub alpha: f64,
}

impl Default for AirfoilCase {
    fn default() -> Self {
        Self {
            motion: AirfoilMotion::Impulsive,
            section: NacaSection::naca0012(),
            chord: 1.0,
            speed: 1.0,
            panels: 80,
            dt: 0.02,
            duration: 10.0,
            alpha: 0.0,
            plunge_amplitude: 0.0,
            pitch_amplitude: 0.0,
            pivot: 0.25,
            reduced_frequency: 0.5,
            flow: FlowParams::default(),
        }
    }
}

impl AirfoilCase {
    /// Angular frequency ω = 2kU/c.
    pub fn omega(&self) -> f64 {
        2.0 * self.reduced_frequency * self.speed / self.chord
    }

    /// Checks every field; the error names the field and its limit.
    pub fn validate(&self) -> Result<(), HydroError> {
        self.flow.validate()?;
        for (name, v) in [
            ("chord", self.chord),
            ("speed", self.speed),
            ("dt", self.dt),
            ("duration", self.duration),
        ] {
            check::positive(name, v)?;
        }
        for (name, v) in [
            ("alpha", self.alpha),
            ("plunge_amplitude", self.plunge_amplitude),
            ("pitch_amplitude", self.pitch_amplitude),
            ("pivot", self.pivot),
        ] {
            check::finite(name, v)?;
        }
        if matches!(self.motion, AirfoilMotion::Plunge | AirfoilMotion::Pitch)
            && !(self.reduced_frequency.is_finite() && self.reduced_frequency > 0.0)
        {
            return Err(InvalidParameter::new(
                "reduced_frequency",
                self.reduced_frequency,
                "must be finite and > 0 for plunge and pitch",
            )
            .into());
        }
        if self.duration / self.dt > 1e6 {
            return Err(InvalidParameter::new(
                "duration",
                self.duration,
                format!("at most 1e6 steps of dt = {}", self.dt),
            )
            .into());
        }
        Ok(())
    }

    /// Rigid coordinates, velocities and accelerations at time t ≥ 0 (after the
    /// impulsive start).
    pub fn kinematics(&self, t: f64) -> ([f64; 3], [f64; 3], [f64; 3]) {
        let w = self.omega();
        let (s, c) = (w * t).sin_cos();
        let (mut y, mut vy, mut ay) = (0.0, 0.0, 0.0);
        let (mut a, mut va, mut aa) = (self.alpha, 0.0, 0.0);
        match self.motion {
            AirfoilMotion::Plunge => {
                let h = self.plunge_amplitude;
                (y, vy, ay) = (h * s, h * w * c, -h * w * w * s);
            }
            AirfoilMotion::Pitch => {
                let p = self.pitch_amplitude;
                (a, va, aa) = (self.alpha + p * s, p * w * c, -p * w * w * s);
            }
            AirfoilMotion::Steady | AirfoilMotion::Impulsive => {}
        }
        (
            [-self.speed * t, y, -a],
            [-self.speed, vy, -va],
            [0.0, ay, -aa],
        )
    }

    /// Runs the case; `progress(step, steps)` is called after each step.
    pub fn run(
        &self,
        mut progress: impl FnMut(usize, usize),
    ) -> Result<Vec<AirfoilSample>, crate::Error> {
        self.validate()?;
        let shape = RigidShape::naca(self.section, self.chord, self.panels, self.pivot)?;
        let mut solver = FlowSolver::new();
        let q_inf = 0.5 * self.flow.density * self.speed * self.speed * self.chord;
        let sample = |t: f64,
                      q: &[f64; 3],
                      qd: &[f64; 3],
                      p: &[f64],
                      geom: &BodyGeometry,
                      flow: (f64, f64, usize)| {
            let quarter = shape.place(q, Vector2::new(0.25 * self.chord, 0.0));
            let loads = integrate_loads(geom, p, qd, &[], quarter)?;
            Ok::<_, crate::Error>(AirfoilSample {
                t,
                cl: loads.force.y / q_inf,
                ct: -loads.force.x / q_inf,
                cm: -loads.moment / (q_inf * self.chord),
                cpow: loads.power / (q_inf * self.speed),
                gamma_bound: flow.0,
                gamma_wake: flow.1,
                n_wake: flow.2,
                h: q[1],
                alpha: -q[2],
            })
        };
        if self.motion == AirfoilMotion::Steady {
            let (q, qd, _) = self.kinematics(0.0);
            let geom = shape.geometry(&q)?;
            let sol = solver.solve_steady(&self.flow, &geom, &qd)?;
            let g = sol.gamma_bound;
            progress(1, 1);
            return Ok(vec![sample(
                0.0,
                &q,
                &qd,
                &sol.pressure_rest,
                &geom,
                (g, -g, 0),
            )?]);
        }
        let steps = (self.duration / self.dt).round().max(1.0) as usize;
        let mut flow = Flow::new(self.flow.clone())?;
        let mut out = Vec::with_capacity(steps);
        for step in 1..=steps {
            let t = step as f64 * self.dt;
            let (q, qd, mut qdd) = self.kinematics(t);
            if step == 1 {
                // The impulsive start: from rest to the motion within the first step.
                qdd = qd.map(|v| v / self.dt);
            }
            let geom = shape.geometry(&q)?;
            let sol = solver.solve(&flow, &geom, &qd, self.dt)?;
            let p = sol.pressure(&qdd);
            let g = sol.gamma_bound;
            solver.advance(&mut flow, &geom, &sol, self.dt)?;
            out.push(sample(
                t,
                &q,
                &qd,
                &p,
                &geom,
                (g, flow.wake_circulation(), flow.n_wake()),
            )?);
            progress(step, steps);
        }
        Ok(out)
    }
}
