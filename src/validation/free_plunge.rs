//! The seed's Fig. 4 validation case: a rigid NACA section flying at constant
//! speed, pitched harmonically about its quarter chord and free in plunge,
//! against Theodorsen's linear theory.
//!
//! # Model
//!
//! Rigid coordinates `Q = [x_pivot, y_pivot, α_geo]` of
//! [`crate::geometry::RigidShape`] with the pivot at the quarter chord, in the
//! frame of [`RigidFoil`] (as the airfoil driver, [`super::AirfoilCase`]): the
//! foil flies towards −x through still fluid, starting impulsively from rest at
//! t = 0, and
//!
//! ```text
//! x_pivot = −U t,   α = α₀ sin ωt (nose-up),  α_geo = −α,   ω = 2kU/c   (prescribed)
//! (m + M_a,yy) ÿ = F_rest,y − M_a,yx ẍ − M_a,yα α̈                        (free, y up)
//! ```
//!
//! per unit span, with m the foil's mass per unit span, M_a the panel method's
//! added-mass matrix and F_rest the generalised load of the pressure without
//! its Σ_j Q̈_j φ_j part ([`FlowSolution::added_mass`],
//! [`FlowSolution::load_rest`]). Nothing holds the foil in plunge but the fluid.
//!
//! # Time integration
//!
//! The seed integrates the whole vehicle with explicit Euler (its Eqs. 2–5:
//! V_{k+1} = V_k + F_k Δt/m, R_{k+1} = R_k + V_k Δt) and the loads of the
//! previous step, i.e. the added-mass force lags one step. That multiplies an
//! acceleration error by −M_a,yy/m every step and diverges at any Δt once
//! the added mass exceeds the foil's mass (DESIGN.md, "Fluid–structure
//! coupling"). [`CouplingScheme::AddedMassImplicit`] (the default) instead
//! solves the added-mass force together with the foil's inertia, keeping only
//! the velocity-dependent and wake parts of the pressure explicit. Step
//! n → n+1 (Δt = h):
//!
//! ```text
//! y_{n+1} = y_n + h ẏ_n + ½ h² ÿ_n                        (position, 2nd order)
//! v⁽⁰⁾    = ẏ_n + h ÿ_n                                   (velocity predictor)
//! repeat `corrector_solves` times:
//!     solve the flow at Q_{n+1} with Q̇ = [ẋ, v, α̇]_{n+1}
//!     ÿ_{n+1} = (F_rest,y − M_a,yx ẍ − M_a,yα α̈) / (m + M_a,yy)
//!     v = ẏ_n + ½ h (ÿ_n + ÿ_{n+1})                       (trapezoidal corrector)
//! ẏ_{n+1} = v; commit the last solution's shed vortex to the wake.
//! ```
//!
//! [`CouplingScheme::Explicit`] runs the same steps with the seed's lagged
//! added mass, m ÿ_{n+1} = F_rest,y − M_a,yy ÿ_n − M_a,yx ẍ − M_a,yα α̈, to
//! show its divergence for a light foil.
//!
//! ## Reference
//! - Galls, S. F. & Rediniotis, O. K., AIAA J. 45(5) (2007), "Whole Vehicle
//!   State", Eqs. 2–5 and Fig. 4.
//! - Theodorsen, T., NACA Report 496 (1935); Bisplinghoff, Ashley & Halfman,
//!   *Aeroelasticity* (1955), §5-6.
//! - Causin, P., Gerbeau, J.-F. & Nobile, F., Comput. Methods Appl. Mech.
//!   Engrg. 194 (2005) 4506–4527 (the added-mass instability).

use nalgebra::{Complex, Vector2};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

use super::rigid_foil::{FoilRun, RigidFoil};
use super::theory::theodorsen;
use crate::check;
use crate::coupling::{CouplingError, CouplingScheme, SolverError};
use crate::hydro::FlowSolution;

/// Complex free-plunge amplitude per pitch amplitude, Y = y / (b α₀), of a
/// thin aerofoil pitched harmonically at amplitude α₀ about the point `a`
/// half-chords aft of mid-chord (a = −½ at the quarter chord), free in plunge
/// with mass ratio μ = m / (ρπb²); y positive up, so y(t) = Im[Y b α₀ e^{iωt}]
/// for α = α₀ sin ωt, and arg Y is the phase lead of the plunge over the pitch.
///
/// Derivation. Theodorsen's lift (positive up, plunge h positive down,
/// α nose-up, k = ωb/U) is
///
/// ```text
/// L = πρb²(ḧ + Uα̇ − b a α̈) + 2πρUb C(k) [ḣ + Uα + b(½ − a) α̇],
/// ```
///
/// and the only force on the foil in plunge is the lift: m ḧ = −L. With
/// h = h̄ e^{iωt}, α = α₀ e^{iωt} and U = ωb/k, dividing by πρb²ω²b:
///
/// ```text
/// −μ η = −[−η + i/k + a + (2C/k)(iη + 1/k + i(½ − a))],   η = h̄ / (b α₀),
/// η = [a + i/k + (2C/k)(1/k + i(½ − a))] / [1 + μ − 2iC/k],
/// ```
///
/// and Y = −η (y = −h). For a heavy foil (μ → ∞) Y → −2C/(μk²): the foil
/// sinks while its nose is up, the quasi-steady lift being in phase with α
/// and the response of a free mass to it in antiphase.
pub fn theodorsen_free_plunge(k: f64, a: f64, mass_ratio: f64) -> Complex<f64> {
    let i = Complex::<f64>::i();
    let c = theodorsen(k);
    let forcing = Complex::new(a, 0.0) + i / k + c * (2.0 / k) * (1.0 / k + i * (0.5 - a));
    let inertia = Complex::new(1.0 + mass_ratio, 0.0) - i * c * (2.0 / k);
    -forcing / inertia
}

/// A rigid foil free in plunge, pitched about its pivot. SI units, per unit
/// span, angles in radians.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FreePlungeCase {
    /// The foil, the flow and the time step; the pitch is α₀ sin ωt with α₀
    /// its pitch amplitude and k its reduced frequency (the seed's pivot: 0.25).
    pub foil: RigidFoil,
    /// Mass of the foil per unit span, kg/m.
    pub mass: f64,
    /// Plunge velocity at t = 0 (positive up), m/s.
    pub initial_velocity: f64,
    /// Fluid–structure coupling scheme.
    pub scheme: CouplingScheme,
    /// Flow solves per step (1: predictor only; 2: one trapezoidal correction).
    pub corrector_solves: usize,
}

impl Default for FreePlungeCase {
    fn default() -> Self {
        Self {
            foil: RigidFoil {
                dt: 0.05,
                duration: 20.0,
                pitch_amplitude: 2f64.to_radians(),
                reduced_frequency: 0.3,
                ..RigidFoil::default()
            },
            // Mass ratio m/(ρπb²) = 4 for the unit chord in water.
            mass: 4.0 * 1000.0 * PI * 0.25,
            initial_velocity: 0.0,
            scheme: CouplingScheme::AddedMassImplicit,
            corrector_solves: 2,
        }
    }
}

/// One output row.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct FreePlungeSample {
    /// Time, s.
    pub t: f64,
    /// Pivot height, m (positive up).
    pub y: f64,
    /// Plunge velocity and acceleration, m/s, m/s².
    pub vy: f64,
    /// Plunge acceleration, m/s².
    pub ay: f64,
    /// Nose-up incidence, rad.
    pub alpha: f64,
    /// Lift coefficient F_y / (½ρU²c) of the full pressure.
    pub cl: f64,
    /// Added mass M_a,yy per unit span, kg/m.
    pub added_mass: f64,
    /// Bound circulation, m²/s.
    pub gamma_bound: f64,
}

impl FreePlungeCase {
    /// Angular frequency ω = 2kU/c.
    pub fn omega(&self) -> f64 {
        self.foil.omega()
    }

    /// Mass ratio μ = m / (ρπb²), b = c/2.
    pub fn mass_ratio(&self) -> f64 {
        let c = self.foil.chord;
        self.mass / (self.foil.flow.density * PI * 0.25 * c * c)
    }

    /// Theodorsen's pivot position a = 2·pivot − 1 (half-chords aft of mid-chord).
    pub fn theodorsen_a(&self) -> f64 {
        2.0 * self.foil.pivot - 1.0
    }

    /// The linear-theory plunge, y(t) = Im[Y b α₀ e^{iωt}], as a complex
    /// amplitude in metres ([`theodorsen_free_plunge`]).
    pub fn linear_amplitude(&self) -> Complex<f64> {
        theodorsen_free_plunge(
            self.foil.reduced_frequency,
            self.theodorsen_a(),
            self.mass_ratio(),
        ) * (0.5 * self.foil.chord * self.foil.pitch_amplitude)
    }

    /// The linear-theory plunge velocity at t = 0, ẏ(0) = ω Re[Y] b α₀: the
    /// initial velocity that leaves no drift in linear theory.
    pub fn linear_initial_velocity(&self) -> f64 {
        self.omega() * self.linear_amplitude().re
    }

    /// Checks every field; the error names the field and its limit.
    pub fn validate(&self) -> Result<(), crate::Error> {
        let foil = &self.foil;
        foil.flow.validate()?;
        let checked = foil
            .check(
                &[
                    ("reduced_frequency", foil.reduced_frequency),
                    ("mass", self.mass),
                ],
                &[("initial_velocity", self.initial_velocity)],
            )
            .and_then(|()| {
                check::ensure(
                    !(foil.pitch_amplitude.abs() > 0.5),
                    "pitch_amplitude",
                    foil.pitch_amplitude,
                    "at most 0.5 rad (an attached-flow model)",
                )
            })
            .and_then(|()| {
                check::ensure(
                    (1..=10).contains(&self.corrector_solves),
                    "corrector_solves",
                    self.corrector_solves,
                    "must lie in 1..=10",
                )
            })
            .and_then(|()| foil.check_steps());
        checked.map_err(|e| CouplingError::from(e).into())
    }

    /// Prescribed x and α_geo (coordinates 0 and 2) with their rates and
    /// accelerations at time t > 0.
    fn prescribed(&self, t: f64) -> ([f64; 2], [f64; 2], [f64; 2]) {
        let (a, va, aa) = self.foil.pitch(t);
        let u = self.foil.speed;
        ([-u * t, -a], [-u, -va], [0.0, -aa])
    }

    /// Runs the case to its duration.
    pub fn run(&self) -> Result<Vec<FreePlungeSample>, crate::Error> {
        let mut sim = FreePlunge::new(self.clone())?;
        (0..self.foil.steps()).map(|_| sim.step()).collect()
    }
}

/// The free-plunge time loop ([`FreePlungeCase`]), step by step.
pub struct FreePlunge {
    case: FreePlungeCase,
    run: FoilRun,
    y: f64,
    vy: f64,
    ay: f64,
}

impl FreePlunge {
    /// A run of `case`, checked, at t = 0.
    pub fn new(case: FreePlungeCase) -> Result<Self, crate::Error> {
        case.validate()?;
        let run = FoilRun::new(&case.foil)?;
        let vy = case.initial_velocity;
        Ok(Self {
            case,
            run,
            y: 0.0,
            vy,
            ay: 0.0,
        })
    }

    /// The case being run.
    pub fn case(&self) -> &FreePlungeCase {
        &self.case
    }

    /// The wake and surface history.
    pub fn flow(&self) -> &crate::hydro::Flow {
        self.run.flow()
    }

    /// Advances one time step (see the module documentation).
    pub fn step(&mut self) -> Result<FreePlungeSample, crate::Error> {
        let case = &self.case;
        let h = case.foil.dt;
        let t = self.run.next_time();
        let ([x, a], [vx, va], [mut ax, mut aa]) = case.prescribed(t);
        if self.run.starting() {
            // The impulsive start: from rest to the prescribed motion within the
            // first step, as in the airfoil driver.
            ax = vx / h;
            aa = va / h;
        }
        let y = self.y + h * self.vy + 0.5 * h * h * self.ay;
        let q = [x, y, a];
        let geom = self
            .run
            .geometry(&q)
            .map_err(|e| solver_error(t, e.into()))?;
        let mut v = self.vy + h * self.ay;
        let mut last: Option<(FlowSolution, f64)> = None;
        for _ in 0..case.corrector_solves {
            let sol = self
                .run
                .solve(&geom, &[vx, v, va])
                .map_err(|e| solver_error(t, e.into()))?;
            let m = &sol.added_mass;
            let known = sol.load_rest[1] - m[(1, 0)] * ax - m[(1, 2)] * aa;
            let acc = match case.scheme {
                CouplingScheme::AddedMassImplicit => known / (case.mass + m[(1, 1)]),
                CouplingScheme::Explicit => (known - m[(1, 1)] * self.ay) / case.mass,
            };
            v = self.vy + 0.5 * h * (self.ay + acc);
            last = Some((sol, acc));
        }
        let (sol, acc) = last.expect("corrector_solves ≥ 1 is validated");
        if !(y.is_finite() && v.is_finite() && acc.is_finite()) {
            return Err(CouplingError::NonFinite {
                t,
                what: format!("plunge state y = {y}, ẏ = {v}, ÿ = {acc}"),
            }
            .into());
        }
        self.run
            .commit(&geom, &sol)
            .map_err(|e| solver_error(t, e.into()))?;
        let m = &sol.added_mass;
        let qdd = [ax, acc, aa];
        let force_y = sol.load_rest[1] - (0..3).map(|k| m[(1, k)] * qdd[k]).sum::<f64>();
        let q_inf = case.foil.dynamic_load();
        (self.y, self.vy, self.ay) = (y, v, acc);
        Ok(FreePlungeSample {
            t,
            y,
            vy: v,
            ay: acc,
            alpha: -a,
            cl: force_y / q_inf,
            added_mass: m[(1, 1)],
            gamma_bound: sol.gamma_bound,
        })
    }

    /// Position of the pivot now.
    pub fn pivot_position(&self) -> Vector2<f64> {
        let t = self.run.steps() as f64 * self.case.foil.dt;
        Vector2::new(-self.case.foil.speed * t, self.y)
    }
}

fn solver_error(t: f64, source: SolverError) -> crate::Error {
    CouplingError::Solver { t, source }.into()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Theodorsen's lift, positive up, for h = h̄ e^{iωt} (down) and
    /// α = α₀ e^{iωt}, written out dimensionally as in the module text.
    fn lift(rho: f64, b: f64, u: f64, w: f64, a: f64, h: Complex<f64>, al: f64) -> Complex<f64> {
        let i = Complex::<f64>::i();
        let c = theodorsen(w * b / u);
        let (hd, hdd) = (i * w * h, -w * w * h);
        let (ad, add) = (i * w * al, -w * w * al);
        (hdd + u * ad - b * a * add) * (PI * rho * b * b)
            + c * (hd + u * al + b * (0.5 - a) * ad) * (2.0 * PI * rho * u * b)
    }

    #[test]
    fn free_plunge_amplitude_satisfies_the_equation_of_motion() {
        // m ḧ = −L with h = −y: the residual vanishes for dimensional values
        // that are not the unit ones the formula is scaled on.
        let (rho, b, u, a, mu, al) = (998.0, 0.37, 2.3, -0.5, 3.2, 0.05);
        for k in [0.1, 0.3, 0.7, 1.5] {
            let w = k * u / b;
            let m = mu * rho * PI * b * b;
            let h = -theodorsen_free_plunge(k, a, mu) * (b * al);
            let residual = -m * w * w * h + lift(rho, b, u, w, a, h, al);
            let scale = m * w * w * h.norm();
            assert!(residual.norm() < 1e-12 * scale, "k = {k}: {residual}");
        }
    }

    #[test]
    fn heavy_foil_follows_the_quasi_steady_lift_in_antiphase() {
        // μ → ∞: Y μ → −[a + i/k + (2C/k)(1/k + i(½ − a))]; at k → 0 the
        // plunge lags the pitch by 180°.
        let mu = 1e9;
        let y = theodorsen_free_plunge(0.01, -0.5, mu) * mu;
        assert!((y.arg().abs().to_degrees() - 180.0).abs() < 2.0, "{y}");
        let c = theodorsen(0.01);
        assert!((y.re + 2.0 * c.re / 1e-4).abs() < 1e-3 * y.norm(), "{y}");
    }

    #[test]
    fn bad_cases_name_the_parameter() {
        let check = |case: FreePlungeCase, name: &str| {
            let e = FreePlunge::new(case).err().expect("must be rejected");
            assert!(e.to_string().contains(&format!("`{name}`")), "{name}: {e}");
        };
        let ok = FreePlungeCase::default();
        check(
            FreePlungeCase {
                mass: 0.0,
                ..ok.clone()
            },
            "mass",
        );
        check(
            FreePlungeCase {
                foil: RigidFoil {
                    dt: f64::NAN,
                    ..ok.foil.clone()
                },
                ..ok.clone()
            },
            "dt",
        );
        check(
            FreePlungeCase {
                corrector_solves: 0,
                ..ok.clone()
            },
            "corrector_solves",
        );
        check(
            FreePlungeCase {
                foil: RigidFoil {
                    pitch_amplitude: 1.0,
                    ..ok.foil.clone()
                },
                ..ok.clone()
            },
            "pitch_amplitude",
        );
        check(
            FreePlungeCase {
                initial_velocity: f64::INFINITY,
                ..ok.clone()
            },
            "initial_velocity",
        );
        check(
            FreePlungeCase {
                foil: RigidFoil {
                    panels: 41,
                    ..ok.foil.clone()
                },
                ..ok.clone()
            },
            "panels",
        );
        let mut foil = ok.foil.clone();
        foil.flow.density = -1.0;
        check(FreePlungeCase { foil, ..ok }, "density");
    }
}
