//! A rigid section (symmetric NACA, or read from a coordinate file) in
//! canonical motions: the validation cases of the panel method (steady
//! incidence, Wagner's impulsive start, Theodorsen's and Garrick's harmonic
//! plunge, harmonic pitch, a pitch ramp) and the `biofish airfoil` command
//! share this driver.
//!
//! The foil and its frame are those of [`RigidFoil`]; the motion is
//!
//! ```text
//! x_pivot = −U t,   y_pivot = H sin ωt (plunge, positive up),
//! α = α₀ + P sin ωt (nose-up incidence, pitch), α_geo = −α,   ω = 2kU/c,
//! α = α₀ + P (3τ² − 2τ³), τ = min(t/T_r, 1) (ramp).
//! ```
//!
//! The ramp is the smooth cubic ubem2d uses to reproduce Teng's U2DIIF ramp
//! (`validation/u2diif_ramp/ramp.py` of mjfairch/ubem2d_python; the thesis's
//! own ramp shape is not known here): incidence and pitch rate are
//! continuous, the pitch acceleration jumps at both ends.
//!
//! Coefficients are on ½ρU²c: `cl` = F_y, `ct` = −F_x (thrust, along the
//! motion), `cm` about the quarter chord, nose-up positive (on ½ρU²c²), and
//! `cpow` the power put into the fluid (on ½ρU³c).

use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

use super::rigid_foil::{FoilRun, RigidFoil};
use crate::check;
use crate::geometry::BodyGeometry;
use crate::hydro::{integrate_loads, Flow, HydroError};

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
    /// A smooth ramp in pitch about the pivot, from α₀ to α₀ + P over the
    /// ramp time T_r.
    Ramp,
}

/// One case of a rigid foil in a canonical motion. SI units, angles in radians.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct AirfoilCase {
    /// The prescribed motion.
    pub motion: AirfoilMotion,
    /// The foil, the flow and the time step; its pitch amplitude is the
    /// motion's P (used by [`AirfoilMotion::Pitch`], the rise of
    /// [`AirfoilMotion::Ramp`]).
    pub foil: RigidFoil,
    /// Mean nose-up incidence α₀, rad.
    pub alpha: f64,
    /// Plunge amplitude H of the pivot, m (positive up).
    pub plunge_amplitude: f64,
    /// Duration T_r of the ramp, s.
    #[serde(default = "default_ramp_time")]
    pub ramp_time: f64,
}

fn default_ramp_time() -> f64 {
    1.5
}

/// One output row.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct AirfoilSample {
    /// Time, s.
    pub t: f64,
    /// Lift coefficient.
    pub cl: f64,
    /// Thrust coefficient (−drag).
    pub ct: f64,
    /// Moment coefficient about the quarter chord, nose-up positive.
    pub cm: f64,
    /// Power coefficient of the prescribed motion.
    pub cpow: f64,
    /// Bound circulation, m²/s.
    pub gamma_bound: f64,
    /// Wake circulation, m²/s.
    pub gamma_wake: f64,
    /// Number of wake vortices.
    pub n_wake: usize,
    /// Pivot height, m.
    pub h: f64,
    /// Nose-up incidence, rad.
    pub alpha: f64,
}

impl Default for AirfoilCase {
    /// An impulsive start at zero incidence of the default [`RigidFoil`].
    fn default() -> Self {
        Self {
            motion: AirfoilMotion::Impulsive,
            foil: RigidFoil::default(),
            alpha: 0.0,
            plunge_amplitude: 0.0,
            ramp_time: default_ramp_time(),
        }
    }
}

impl AirfoilCase {
    /// Angular frequency ω = 2kU/c.
    pub fn omega(&self) -> f64 {
        self.foil.omega()
    }

    /// Checks every field; the error names the field and its limit.
    pub fn validate(&self) -> Result<(), HydroError> {
        let foil = &self.foil;
        foil.flow.validate()?;
        let oscillating = matches!(self.motion, AirfoilMotion::Plunge | AirfoilMotion::Pitch);
        foil.check(
            &[],
            &[
                ("alpha", self.alpha),
                ("plunge_amplitude", self.plunge_amplitude),
            ],
        )?;
        if oscillating {
            check::ensure(
                foil.reduced_frequency.is_finite() && foil.reduced_frequency > 0.0,
                "reduced_frequency",
                foil.reduced_frequency,
                "must be finite and > 0 for plunge and pitch",
            )?;
        }
        if self.motion == AirfoilMotion::Ramp {
            check::ensure(
                self.ramp_time.is_finite() && self.ramp_time > 0.0,
                "ramp_time",
                self.ramp_time,
                "must be finite and > 0 for a ramp",
            )?;
        }
        foil.check_steps()?;
        Ok(())
    }

    /// Rigid coordinates, velocities and accelerations at time t ≥ 0 (after the
    /// impulsive start).
    pub fn kinematics(&self, t: f64) -> ([f64; 3], [f64; 3], [f64; 3]) {
        let w = self.omega();
        let (mut y, mut vy, mut ay) = (0.0, 0.0, 0.0);
        let (mut a, mut va, mut aa) = (self.alpha, 0.0, 0.0);
        match self.motion {
            AirfoilMotion::Plunge => {
                let (s, c) = (w * t).sin_cos();
                let h = self.plunge_amplitude;
                (y, vy, ay) = (h * s, h * w * c, -h * w * w * s);
            }
            AirfoilMotion::Pitch => {
                let (p, vp, ap) = self.foil.pitch(t);
                (a, va, aa) = (self.alpha + p, vp, ap);
            }
            AirfoilMotion::Ramp => {
                let (p, tr) = (self.foil.pitch_amplitude, self.ramp_time);
                if t < tr {
                    let tau = t / tr;
                    a += p * tau * tau * (3.0 - 2.0 * tau);
                    va = p * 6.0 * tau * (1.0 - tau) / tr;
                    aa = p * 6.0 * (1.0 - 2.0 * tau) / (tr * tr);
                } else {
                    a += p;
                }
            }
            AirfoilMotion::Steady | AirfoilMotion::Impulsive => {}
        }
        let u = self.foil.speed;
        ([-u * t, y, -a], [-u, vy, -va], [0.0, ay, -aa])
    }

    /// Runs the case; `progress(step, steps)` is called after each step.
    pub fn run(
        &self,
        progress: impl FnMut(usize, usize),
    ) -> Result<Vec<AirfoilSample>, crate::Error> {
        self.run_observed(progress, None)
    }

    /// [`run`](Self::run), with `observe(sample, q, body, flow)` called after
    /// each committed step (and once for the steady case, without a wake): the
    /// foil's coordinates `q` (x, y of the pivot, m; its rotation, rad), its
    /// panels and the flow with the vortex just shed.
    pub fn run_observed(
        &self,
        mut progress: impl FnMut(usize, usize),
        mut observe: Option<&mut dyn FnMut(&AirfoilSample, &[f64; 3], &BodyGeometry, &Flow)>,
    ) -> Result<Vec<AirfoilSample>, crate::Error> {
        self.validate()?;
        let foil = &self.foil;
        let mut run = FoilRun::new(foil)?;
        let q_inf = foil.dynamic_load();
        let sample = |t: f64,
                      q: &[f64; 3],
                      qd: &[f64; 3],
                      p: &[f64],
                      geom: &BodyGeometry,
                      flow: (f64, f64, usize),
                      run: &FoilRun| {
            let quarter = run.shape().place(q, Vector2::new(0.25 * foil.chord, 0.0));
            let loads = integrate_loads(geom, p, qd, &[], quarter)?;
            Ok::<_, crate::Error>(AirfoilSample {
                t,
                cl: loads.force.y / q_inf,
                ct: -loads.force.x / q_inf,
                cm: -loads.moment / (q_inf * foil.chord),
                cpow: loads.power / (q_inf * foil.speed),
                gamma_bound: flow.0,
                gamma_wake: flow.1,
                n_wake: flow.2,
                h: q[1],
                alpha: -q[2],
            })
        };
        if self.motion == AirfoilMotion::Steady {
            let (q, qd, _) = self.kinematics(0.0);
            let geom = run.geometry(&q)?;
            let sol = run.solve_steady(&geom, &qd)?;
            let g = sol.gamma_bound;
            progress(1, 1);
            let s = sample(0.0, &q, &qd, &sol.pressure_rest, &geom, (g, -g, 0), &run)?;
            if let Some(f) = observe.as_mut() {
                f(&s, &q, &geom, run.flow());
            }
            return Ok(vec![s]);
        }
        let steps = foil.steps();
        let mut out = Vec::with_capacity(steps);
        for step in 1..=steps {
            let t = run.next_time();
            let (q, qd, mut qdd) = self.kinematics(t);
            if run.starting() {
                // The impulsive start: from rest to the motion within the first step.
                qdd = qd.map(|v| v / foil.dt);
            }
            let geom = run.geometry(&q)?;
            let sol = run.solve(&geom, &qd)?;
            let p = sol.pressure(&qdd);
            let g = sol.gamma_bound;
            run.commit(&geom, &sol)?;
            let flow = run.flow();
            let wake = (g, flow.wake_circulation(), flow.n_wake());
            let s = sample(t, &q, &qd, &p, &geom, wake, &run)?;
            if let Some(f) = observe.as_mut() {
                f(&s, &q, &geom, run.flow());
            }
            out.push(s);
            progress(step, steps);
        }
        Ok(out)
    }
}
