//! The added-mass instability: the seed's explicit staggered coupling diverges
//! with the vehicle's light body and tail, at every Δt; the implicit added-mass
//! coupling stays bounded and converges as Δt → 0.

use biofish::coupling::{CouplingScheme, SimConfig, Simulation, SpineCommand};
use biofish::dynamics::{mass_matrix, Workspace};
use biofish::geometry::{SkinBuilder, SkinParams};
use biofish::hydro::{Flow, FlowParams, FlowSolver};
use nalgebra::DMatrix;

/// A turn started from cruise, run for `duration`: returns the final pose or the error.
fn turn(config: SimConfig, duration: f64) -> Result<[f64; 3], String> {
    let mut sim = Simulation::new(config).map_err(|e| e.to_string())?;
    sim.command(SpineCommand::TailRoot {
        angle: 0.5,
        ramp_time: 0.5,
    })
    .map_err(|e| e.to_string())?;
    let steps = (duration / sim.dt()).round() as usize;
    for _ in 0..steps {
        sim.step().map_err(|e| e.to_string())?;
        let o = sim.outputs();
        if o.speed > 100.0 || o.omega.abs() > 1e3 {
            return Err(format!(
                "diverged at t = {}: speed {}, ω {}",
                o.t, o.speed, o.omega
            ));
        }
    }
    let o = sim.outputs();
    Ok([o.x, o.y, o.theta])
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
        let e = turn(explicit, 0.6);
        assert!(
            e.is_err(),
            "explicit coupling at dt = {dt} stayed bounded: {e:?}"
        );
        let i = turn(implicit, 0.6);
        assert!(i.is_ok(), "implicit coupling at dt = {dt}: {i:?}");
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
