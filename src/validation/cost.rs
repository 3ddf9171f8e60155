//! The cases the cost of a step is measured on (`biofish bench`, the criterion
//! benches): a foil trailing a wake of a given size, and the rigid
//! plunging foil (NACA 0012, 40 panels, k = 0.5, h = 0.1 c, 100 steps a cycle),
//! the case the NumPy Basu–Hancock code is compared on.

use nalgebra::Vector2;

use super::airfoil::{AirfoilCase, AirfoilMotion};
use super::rigid_foil::RigidFoil;
use crate::geometry::{NacaSection, RigidShape};
use crate::hydro::{Amalgamation, DistanceFrom, Flow, FlowParams, PointVortex, WakeSummation};

/// A reverse Kármán street of `n_wake` vortices trailing a foil whose trailing
/// edge is at x = 1: spacing U·Δt (U = 1 m/s), alternating rows ±0.05 c every
/// 200 vortices, as a plunging foil leaves behind; total circulation zero;
/// the wake summed by `wake`.
pub fn street_wake(n_wake: usize, dt: f64, wake: WakeSummation) -> Flow {
    let vortices = (0..n_wake)
        .map(|i| {
            let row = if (i / 200) % 2 == 0 { 1.0 } else { -1.0 };
            PointVortex {
                position: Vector2::new(1.0 + (n_wake - i) as f64 * dt, 0.05 * row),
                gamma: 0.002 * row,
            }
        })
        .collect();
    let params = FlowParams {
        wake_summation: wake,
        ..FlowParams::default()
    };
    Flow::with_wake(params, vortices).expect("a finite wake")
}

/// The foil of [`street_wake`]: a NACA 0012 of unit chord, `panels` panels,
/// pivot at the quarter chord.
pub fn bench_foil(panels: usize) -> RigidShape {
    RigidShape::naca(NacaSection::naca0012(), 1.0, panels, 0.25).expect("a valid NACA 0012")
}

/// The foil's coordinates and rates at time t of a plunge 0.1 sin 2t, flying
/// at 1 m/s towards −x.
pub fn bench_motion(t: f64) -> ([f64; 3], [f64; 3]) {
    let w = 2.0;
    (
        [-t, 0.1 * (w * t).sin(), 0.0],
        [-1.0, 0.1 * w * (w * t).cos(), 0.0],
    )
}

/// The rigid-foil comparison case: a 40-panel NACA 0012 of unit chord at
/// 1 m/s plunging with amplitude 0.1 c at k = 0.5, 100 steps a cycle, for
/// `steps` steps, the full wake kept (as the NumPy code keeps it).
pub fn plunging_foil(steps: usize) -> AirfoilCase {
    plunging_foil_with(steps, None)
}

/// [`plunging_foil`] with the far wake amalgamated as the vehicle does by
/// default ([`Amalgamation::default`]: nothing merges within 0.1 m = 0.1 chord
/// of the foil's bounding box, a merging pair is closer than 5 % of its
/// distance from it).
pub fn plunging_foil_amalgamated(steps: usize) -> AirfoilCase {
    plunging_foil_with(steps, Some(Amalgamation::default()))
}

/// The coarser far wake of the bench's third rigid-foil row: the vehicle's
/// 0.1 m (0.1 chord) but pairs merging up to 10 % of their distance apart
/// (docs/performance.md measures it).
pub const COARSE_FOIL_AMALGAMATION: Amalgamation = Amalgamation {
    min_distance: 0.1,
    ratio: 0.1,
    negligible: Amalgamation::NEGLIGIBLE,
    from: DistanceFrom::Box,
};

/// [`plunging_foil`] with the far-wake amalgamation `amalgamation`.
pub fn plunging_foil_with(steps: usize, amalgamation: Option<Amalgamation>) -> AirfoilCase {
    let k: f64 = 0.5;
    let period = std::f64::consts::PI / k; // 2π/ω with ω = 2kU/c
    let dt = period / 100.0;
    AirfoilCase {
        motion: AirfoilMotion::Plunge,
        foil: RigidFoil {
            panels: 40,
            dt,
            duration: steps as f64 * dt,
            reduced_frequency: k,
            flow: FlowParams {
                amalgamation,
                ..FlowParams::default()
            },
            ..RigidFoil::default()
        },
        alpha: 0.0,
        plunge_amplitude: 0.1,
        ..AirfoilCase::default()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plunging_foil_takes_the_asked_steps_at_100_a_cycle() {
        let case = plunging_foil(1600);
        case.validate().unwrap();
        assert_eq!(case.foil.steps(), 1600);
        let cycle = 2.0 * std::f64::consts::PI / case.omega();
        assert!((cycle / case.foil.dt - 100.0).abs() < 1e-9);
    }

    #[test]
    fn street_wake_has_no_net_circulation() {
        let flow = street_wake(800, 0.0025, WakeSummation::Direct);
        assert_eq!(flow.n_wake(), 800);
        assert!(flow.wake_circulation().abs() < 1e-12);
    }
}
