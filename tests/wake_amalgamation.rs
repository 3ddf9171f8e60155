//! Far-wake amalgamation conserves the wake's circulation and its first moment
//! to round-off, merges only far, same-sign neighbours, and keeps Kelvin's
//! theorem in a coupled run.

use biofish::coupling::{Maneuver, SimConfig};
use biofish::hydro::treecode::samples::karman_street;
use biofish::hydro::{Amalgamation, PointVortex};
use nalgebra::Vector2;

/// A Kármán street from 2 m to 26 m behind a body centred at the origin.
fn far_wake() -> (Vec<PointVortex>, Vec<Vector2<f64>>) {
    let w = karman_street(8_000);
    let v = (0..w.len())
        .map(|i| PointVortex {
            position: Vector2::new(-2.0 - w.x[i], w.y[i]),
            gamma: w.gamma[i],
        })
        .collect();
    let u = (0..w.len())
        .map(|i| Vector2::new(0.1, 0.01 * (i as f64).sin()))
        .collect();
    (v, u)
}

fn moments(v: &[PointVortex]) -> (f64, Vector2<f64>, f64) {
    let g: f64 = v.iter().map(|p| p.gamma).sum();
    let m: Vector2<f64> = v.iter().map(|p| p.gamma * p.position).sum();
    let scale: f64 = v.iter().map(|p| p.gamma.abs() * p.position.norm()).sum();
    (g, m, scale)
}

#[test]
fn merging_conserves_circulation_and_its_first_moment() {
    let (mut v, mut u) = far_wake();
    let abs: f64 = v.iter().map(|p| p.gamma.abs()).sum();
    let (g0, m0, scale) = moments(&v);
    let a = Amalgamation::default();
    let mut passes = 0;
    let centre = Vector2::zeros();
    while a.apply(&centre, &mut v, &mut u) > 0 {
        passes += 1;
    }
    let (g1, m1, _) = moments(&v);
    println!("8000 → {} vortices in {passes} passes", v.len());
    assert!(v.len() < 2_000, "{}", v.len());
    // Round-off of ~1e4 additions: well under 1e-12 of the sums of magnitudes.
    assert!((g1 - g0).abs() < 1e-12 * abs, "{g0} → {g1}");
    assert!((m1 - m0).norm() < 1e-12 * scale, "{m0} → {m1}");
    assert_eq!(v.len(), u.len());
}

#[test]
fn only_far_same_sign_neighbours_merge() {
    let a = Amalgamation::default();
    let centre = Vector2::zeros();
    // Alternating signs far away: nothing merges.
    let mut v: Vec<PointVortex> = (0..100)
        .map(|i| PointVortex {
            position: Vector2::new(5.0 + 1e-3 * i as f64, 0.0),
            gamma: if i % 2 == 0 { 1e-3 } else { -1e-3 },
        })
        .collect();
    let mut u = vec![Vector2::zeros(); v.len()];
    assert_eq!(a.apply(&centre, &mut v, &mut u), 0);
    // Same sign but within min_distance of the body: nothing merges.
    let mut v: Vec<PointVortex> = (0..100)
        .map(|i| PointVortex {
            position: Vector2::new(0.5 + 1e-3 * i as f64, 0.0),
            gamma: 1e-3,
        })
        .collect();
    let mut u = vec![Vector2::zeros(); v.len()];
    assert_eq!(a.apply(&centre, &mut v, &mut u), 0);
    // Same sign and far: pairs merge once a pass, the newest never.
    let mut v: Vec<PointVortex> = (0..101)
        .map(|i| PointVortex {
            position: Vector2::new(5.0 + 1e-3 * i as f64, 0.0),
            gamma: 1e-3,
        })
        .collect();
    let newest = *v.last().unwrap();
    let mut u = vec![Vector2::zeros(); v.len()];
    assert_eq!(a.apply(&centre, &mut v, &mut u), 50);
    assert_eq!(v.len(), 51);
    assert_eq!(*v.last().unwrap(), newest);
}

/// Kelvin: bound + wake circulation stays at round-off of the largest shed
/// vortex while the far wake merges (a fast start, 4 s: the wake reaches past
/// the 2 m radius).
#[test]
fn kelvin_holds_with_amalgamation_in_a_fast_start() {
    let base = SimConfig {
        dt: 0.01,
        amalgamation: Some(Amalgamation {
            min_distance: 0.5,
            ratio: 0.05,
        }),
        ..SimConfig::default()
    };
    let h = Maneuver::FastStart.run(base, 4.0).unwrap();
    let last = h.last().unwrap();
    let shed = (h.len() - 1) as usize;
    println!("{} vortices after {shed} steps", last.n_wake);
    assert!(last.n_wake < shed, "nothing merged");
    let worst = h.iter().map(|o| o.gamma_total.abs()).fold(0.0, f64::max);
    assert!(worst < 1e-12, "{worst}");
}
