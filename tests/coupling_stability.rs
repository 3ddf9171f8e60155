//! The added-mass instability: the seed's explicit staggered coupling diverges
//! with the vehicle's light body and tail, at every Δt; the implicit added-mass
//! coupling stays bounded and converges as Δt → 0.

use biofish::coupling::{CouplingError, CouplingScheme, SimConfig, Simulation, SpineCommand};
use biofish::dynamics::{mass_matrix, Workspace};
use biofish::geometry::{SkinBuilder, SkinParams};
use biofish::hydro::{Flow, FlowParams, FlowSolver};
use nalgebra::DMatrix;

/// How a run failed.
#[derive(Debug)]
enum Failure {
    /// The state grew without bound: the speed passed 100 m/s (from 1.14) or the
    /// yaw rate 1000 rad/s.
    Grew { t: f64, speed: f64, omega: f64 },
    /// The simulation stopped with an error; `omega` holds |ω| after each step
    /// before it.
    Stopped {
        error: CouplingError,
        omega: Vec<f64>,
    },
}

impl Failure {
    /// A divergence: the state grew without bound, or its yaw rate grew past ten
    /// times that of the stable run `bounded` (|ω| after each step) over the
    /// same steps, and then stopped the run as a non-finite state or a body
    /// folded through itself or swallowing its wake.
    fn is_divergence(&self, bounded: &[f64]) -> bool {
        match self {
            Failure::Grew { t, speed, omega } => {
                println!("grew without bound at t = {t}: speed {speed}, ω {omega}");
                true
            }
            Failure::Stopped { error, omega } => {
                let peak = |w: &[f64]| w.iter().fold(0.0f64, |m, x| m.max(*x));
                let n = omega.len().min(bounded.len());
                peak(&omega[..n]) > 10.0 * peak(&bounded[..n])
                    && matches!(
                        error,
                        CouplingError::NonFinite { .. }
                            | CouplingError::SelfIntersection { .. }
                            | CouplingError::VortexInsideBody { .. }
                    )
            }
        }
    }
}

/// A turn started from cruise, run for `duration`: returns the final pose and
/// |ω| after each step, or how it failed.
fn turn(config: SimConfig, duration: f64) -> Result<([f64; 3], Vec<f64>), Failure> {
    let mut sim = Simulation::new(config).unwrap();
    sim.command(SpineCommand::TailRoot {
        angle: 0.5,
        ramp_time: 0.5,
    })
    .unwrap();
    let steps = (duration / sim.dt()).round() as usize;
    let mut omega = Vec::new();
    for _ in 0..steps {
        if let Err(error) = sim.step() {
            return Err(Failure::Stopped { error, omega });
        }
        let o = sim.outputs();
        omega.push(o.omega.abs());
        if o.speed > 100.0 || o.omega.abs() > 1e3 {
            return Err(Failure::Grew {
                t: o.t,
                speed: o.speed,
                omega: o.omega,
            });
        }
    }
    let o = sim.outputs();
    Ok(([o.x, o.y, o.theta], omega))
}

#[test]
fn added_mass_exceeds_structural_mass_in_the_free_modes() {
    // λ_max(M_s⁻¹ M_a) over the free coordinates (base + tail) decides the explicit
    // scheme's fate: its error is multiplied by −M_s⁻¹M_a each step.
    let config = SimConfig::default();
    let sim = Simulation::new(config.clone()).unwrap();
    let vehicle = sim.vehicle();
    let (q, qd) = sim.coordinates();
    let model = vehicle.model();
    let mut ws = Workspace::new(&model);
    let ms = mass_matrix(&model, &mut ws, q.as_slice()).unwrap();
    let mut skin = SkinBuilder::new(&vehicle.chain, &SkinParams::default()).unwrap();
    let geom = skin.build(q.as_slice()).unwrap();
    let flow = Flow::new(FlowParams::default()).unwrap();
    let sol = FlowSolver::new()
        .solve(&flow, &geom, qd.as_slice(), config.dt)
        .unwrap();
    let free: Vec<usize> = (0..3).chain(vehicle.tail_coords()).collect();
    let pick =
        |m: &DMatrix<f64>| DMatrix::from_fn(free.len(), free.len(), |i, j| m[(free[i], free[j])]);
    let ms = pick(&ms);
    let ma = pick(&sol.added_mass) * config.span;
    let l = ms.clone().cholesky().expect("M_s is positive definite").l();
    let linv = l.clone().try_inverse().unwrap();
    let reduced = &linv * &ma * linv.transpose();
    let lambda = reduced.symmetric_eigen().eigenvalues.max();
    // The sway added mass of the section alone is ≈ ρπ(c/2)²·span ≈ 9.5 × 10 kg; the
    // tail links are far lighter than the water they move.
    assert!(lambda > 5.0, "λ_max = {lambda}");
}

#[test]
fn explicit_coupling_diverges_at_every_time_step_and_the_implicit_one_does_not() {
    for dt in [0.01, 0.005, 0.0025] {
        let explicit = SimConfig {
            dt,
            coupling: CouplingScheme::Explicit,
            ..SimConfig::default()
        };
        let implicit = SimConfig {
            dt,
            ..SimConfig::default()
        };
        // Measured: the explicit run folds the body after 3, 4, 5 steps (dt =
        // 0.01, 0.005, 0.0025 s) with |ω| at 230×, 480×, 87× the implicit run's
        // over the same steps; a divergence needs 10×.
        let (_, bounded) =
            turn(implicit, 0.6).unwrap_or_else(|f| panic!("implicit coupling at dt = {dt}: {f:?}"));
        let e = turn(explicit, 0.6);
        if let Err(Failure::Stopped { error, omega }) = &e {
            let n = omega.len();
            println!(
                "dt = {dt}: explicit stopped after {n} steps ({error}), |ω| {omega:.3?}; implicit |ω| {:.4?}",
                &bounded[..n.min(bounded.len())]
            );
        } else {
            println!("dt = {dt}: explicit {e:?}");
        }
        assert!(
            matches!(&e, Err(f) if f.is_divergence(&bounded)),
            "explicit coupling at dt = {dt} did not diverge: {e:?}"
        );
    }
}

#[test]
fn implicit_coupling_converges_as_the_time_step_falls() {
    let duration = 0.8;
    let poses: Vec<[f64; 3]> = [0.01, 0.005, 0.0025, 0.00125]
        .iter()
        .map(|&dt| {
            turn(
                SimConfig {
                    dt,
                    ..SimConfig::default()
                },
                duration,
            )
            .unwrap()
            .0
        })
        .collect();
    let diff = |a: &[f64; 3], b: &[f64; 3]| {
        a.iter()
            .zip(b)
            .map(|(x, y)| (x - y).powi(2))
            .sum::<f64>()
            .sqrt()
    };
    let d: Vec<f64> = poses.windows(2).map(|w| diff(&w[0], &w[1])).collect();
    let orders: Vec<f64> = d.windows(2).map(|w| (w[0] / w[1]).log2()).collect();
    eprintln!("successive pose differences {d:?}, observed orders {orders:?}");
    // Differences shrink on every halving (convergence), at an order of at least
    // about one: the shedding of one vortex a step and the backward-difference
    // ∂φ/∂t are first order, the structural integrator second.
    assert!(d[1] < d[0] && d[2] < d[1], "{d:?}");
    assert!(orders.iter().all(|&p| p > 0.8), "{orders:?}");
}
