//! Far-wake amalgamation conserves the wake's circulation and its first moment
//! to round-off, merges only far, same-sign neighbours of physical size,
//! collapses a wake of round-off circulations within its bound, and keeps
//! Kelvin's theorem in a coupled run.

use biofish::coupling::{Maneuver, SimConfig};
use biofish::hydro::treecode::samples::karman_street;
use biofish::hydro::{Amalgamation, BodyBox, DistanceFrom, PointVortex};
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

/// The bounding box of a straight 1 m NACA 0012 body centred at the origin.
fn body() -> BodyBox {
    BodyBox {
        lo: Vector2::new(-0.5, -0.06),
        hi: Vector2::new(0.5, 0.06),
    }
}

/// A swimming 1 m body's largest surface potential, m²/s (the default
/// mission's is ~0.1–0.5).
const BODY_POTENTIAL: f64 = 0.1;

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
    let body = body();
    while a.apply(&body, BODY_POTENTIAL, &mut v, &mut u) > 0 {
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
fn only_far_same_sign_neighbours_of_physical_size_merge() {
    let a = Amalgamation::default();
    let body = body();
    // Alternating signs far away: nothing merges.
    let mut v: Vec<PointVortex> = (0..100)
        .map(|i| PointVortex {
            position: Vector2::new(5.0 + 1e-3 * i as f64, 0.0),
            gamma: if i % 2 == 0 { 1e-3 } else { -1e-3 },
        })
        .collect();
    let mut u = vec![Vector2::zeros(); v.len()];
    assert_eq!(a.apply(&body, BODY_POTENTIAL, &mut v, &mut u), 0);
    // Same sign but within min_distance of the body: nothing merges.
    let mut v: Vec<PointVortex> = (0..100)
        .map(|i| PointVortex {
            position: Vector2::new(0.5 + 1e-3 * i as f64, 0.0),
            gamma: 1e-3,
        })
        .collect();
    let mut u = vec![Vector2::zeros(); v.len()];
    assert_eq!(a.apply(&body, BODY_POTENTIAL, &mut v, &mut u), 0);
    // Same sign and far: pairs merge once a pass, the newest never.
    let mut v: Vec<PointVortex> = (0..101)
        .map(|i| PointVortex {
            position: Vector2::new(5.0 + 1e-3 * i as f64, 0.0),
            gamma: 1e-3,
        })
        .collect();
    let newest = *v.last().unwrap();
    let mut u = vec![Vector2::zeros(); v.len()];
    assert_eq!(a.apply(&body, BODY_POTENTIAL, &mut v, &mut u), 50);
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
            ..Amalgamation::default()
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

/// The velocity of Krasny blobs (δ = 0.02 m) at `p`.
fn blob_velocity(v: &[PointVortex], p: Vector2<f64>) -> Vector2<f64> {
    let d2 = 0.02f64 * 0.02;
    v.iter()
        .map(|w| {
            let d = p - w.position;
            w.gamma * Vector2::new(-d.y, d.x)
                / (2.0 * std::f64::consts::PI * (d.norm_squared() + d2))
        })
        .sum()
}

/// A wake of round-off circulations, as a straight, mirror-symmetric glide
/// sheds (|Γ| ~ 1e-16 m²/s, alternating sign, 2.85 mm apart from the tail),
/// collapses to a few vortices, near the body too, conserving Σ Γ; the
/// velocity it induces moves by less than the rule's bound.
#[test]
fn a_round_off_wake_merges_down() {
    let a = Amalgamation::default();
    let body = body();
    let round_off = |i: usize| {
        let g = 1e-16 * (1.0 + 0.5 * (0.7 * i as f64).sin());
        if i % 2 == 0 {
            g
        } else {
            -g
        }
    };
    let mut v: Vec<PointVortex> = (0..1600)
        .map(|i| PointVortex {
            position: Vector2::new(-5.06 + 2.85e-3 * i as f64, 1e-3 * (0.01 * i as f64).sin()),
            gamma: round_off(i),
        })
        .collect();
    let mut u = vec![Vector2::new(0.0, 0.0); v.len()];
    let g0: f64 = v.iter().map(|p| p.gamma).sum();
    let abs0: f64 = v.iter().map(|p| p.gamma.abs()).sum();
    let probes: Vec<Vector2<f64>> = (0..11)
        .map(|k| Vector2::new(0.1 * k as f64 - 0.5, 0.05))
        .collect();
    let before: Vec<_> = probes.iter().map(|&p| blob_velocity(&v, p)).collect();
    // Each pass's threshold is ε (max|μ| + Σ|Γ|) ≤ ε (0.1 + abs0).
    let mut merges = 0;
    loop {
        let m = a.apply(&body, BODY_POTENTIAL, &mut v, &mut u);
        if m == 0 {
            break;
        }
        merges += m;
    }
    let g1: f64 = v.iter().map(|p| p.gamma).sum();
    println!("1600 → {} vortices, {merges} merges", v.len());
    assert!(v.len() <= 3, "{}", v.len());
    assert_eq!(v.len(), u.len());
    assert!((g1 - g0).abs() <= 1e-12 * abs0, "{g0} → {g1}");
    // Each merge moves the velocity by < ε Γ_ref / (2πδ) anywhere.
    let bound = merges as f64 * Amalgamation::NEGLIGIBLE * (BODY_POTENTIAL + abs0)
        / (2.0 * std::f64::consts::PI * 0.02);
    for (p, b) in probes.iter().zip(&before) {
        let change = (blob_velocity(&v, *p) - b).norm();
        assert!(change < bound, "{change} ≥ {bound}");
    }
    // Shed one round-off vortex a step at the tail: the wake stays a handful.
    let mut v = Vec::new();
    let mut u = Vec::new();
    for i in 0..2000 {
        for p in v.iter_mut() {
            let p: &mut PointVortex = p;
            p.position.x -= 2.85e-3;
        }
        v.push(PointVortex {
            position: Vector2::new(-0.51, 0.0),
            gamma: round_off(i),
        });
        u.push(Vector2::zeros());
        a.apply(&body, BODY_POTENTIAL, &mut v, &mut u);
        assert!(v.len() <= 3, "step {i}: {}", v.len());
    }
    // Without a scale to be negligible against (no body potential, a wake
    // all of round-off), nothing merges near the body.
    let mut v: Vec<PointVortex> = (0..100)
        .map(|i| PointVortex {
            position: Vector2::new(0.6 + 2.85e-3 * i as f64, 0.0),
            gamma: round_off(i),
        })
        .collect();
    let mut u = vec![Vector2::zeros(); v.len()];
    assert_eq!(a.apply(&body, 0.0, &mut v, &mut u), 0);
}

/// Mixed-sign neighbours of physical size never merge, near or far, even
/// when one is a million times weaker than the other; a negligible one merges
/// at the stronger one's position with its velocity, Kelvin exact.
#[test]
fn a_mixed_sign_pair_merges_only_when_negligible() {
    let a = Amalgamation::default();
    let body = body();
    for x0 in [0.6, 5.0] {
        for weak in [-1e-3, -1e-6, -1e-9] {
            let mut v: Vec<PointVortex> = (0..101)
                .map(|i| PointVortex {
                    position: Vector2::new(x0 + 1e-3 * i as f64, 0.0),
                    gamma: if i % 2 == 0 { 1e-3 } else { weak },
                })
                .collect();
            let mut u = vec![Vector2::zeros(); v.len()];
            assert_eq!(
                a.apply(&body, BODY_POTENTIAL, &mut v, &mut u),
                0,
                "{x0} {weak}"
            );
        }
    }
    // A negligible one beside a physical one, near the body.
    let v0 = vec![
        PointVortex {
            position: Vector2::new(0.6, 0.0),
            gamma: -3e-15,
        },
        PointVortex {
            position: Vector2::new(0.603, 0.001),
            gamma: 2e-3,
        },
        PointVortex {
            position: Vector2::new(0.606, 0.0),
            gamma: 1e-3,
        },
    ];
    let mut v = v0.clone();
    let mut u = vec![
        Vector2::new(1.0, 0.0),
        Vector2::new(0.5, 0.25),
        Vector2::zeros(),
    ];
    assert_eq!(a.apply(&body, BODY_POTENTIAL, &mut v, &mut u), 1);
    assert_eq!(v.len(), 2);
    assert_eq!(v[0].position, v0[1].position);
    assert_eq!(v[0].gamma, v0[0].gamma + v0[1].gamma);
    assert_eq!(u[0], Vector2::new(0.5, 0.25));
    assert_eq!(v[1], v0[2]);
    // With the rule off it stays.
    let off = Amalgamation {
        negligible: 0.0,
        ..Amalgamation::default()
    };
    let mut v = v0.clone();
    let mut u = vec![Vector2::zeros(); 3];
    assert_eq!(off.apply(&body, BODY_POTENTIAL, &mut v, &mut u), 0);
}

/// Kelvin and the first moment through many merges of a street laced with
/// negligible vortices of both signs: Σ Γ to round-off, Σ Γ x within the
/// rule's bound Σ |Γ_weak| d.
#[test]
fn kelvin_through_negligible_merges() {
    let (mut v, mut u) = far_wake();
    for (i, p) in v.iter_mut().enumerate() {
        if i % 3 == 1 {
            p.gamma = 1e-17 * (i as f64).cos();
        }
    }
    let abs: f64 = v.iter().map(|p| p.gamma.abs()).sum();
    let (g0, m0, scale) = moments(&v);
    let a = Amalgamation::default();
    let body = body();
    let mut passes = 0;
    while a.apply(&body, BODY_POTENTIAL, &mut v, &mut u) > 0 {
        passes += 1;
    }
    let (g1, m1, _) = moments(&v);
    println!("8000 → {} vortices in {passes} passes", v.len());
    assert!((g1 - g0).abs() < 1e-12 * abs, "{g0} → {g1}");
    // 2 667 weak vortices of ≤ 1e-17 moved by at most the street's 24 m.
    let moment_bound = 1e-12 * scale + 2667.0 * 1e-17 * 24.0;
    assert!((m1 - m0).norm() < moment_bound, "{m0} → {m1}");
    // Every weak vortex went but the newest, which never merges.
    let n = v.len();
    assert!(v[..n - 1]
        .iter()
        .all(|p| p.gamma.abs() > 1e-12 * (BODY_POTENTIAL + abs)));
}

/// A straight glide (the cruise: spine straight, mirror-symmetric) sheds
/// round-off circulations; with the negligible rule its wake stays a few
/// vortices instead of one a step, and the run is the same to round-off.
#[test]
fn a_straight_glide_keeps_a_small_wake() {
    let run = |negligible: f64| {
        let base = SimConfig {
            dt: 0.0025,
            amalgamation: Some(Amalgamation {
                negligible,
                ..Amalgamation::default()
            }),
            ..SimConfig::default()
        };
        Maneuver::Cruise.run(base, 0.5).unwrap()
    };
    let (new, old) = (run(Amalgamation::NEGLIGIBLE), run(0.0));
    let (a, b) = (new.last().unwrap(), old.last().unwrap());
    println!("{} vortices against {}", a.n_wake, b.n_wake);
    // 200 shed; without the rule only the far rule merges, and only the
    // round-off's same-sign neighbours beyond 0.1 m of the body (143 stay).
    assert!(b.n_wake > 100, "{}", b.n_wake);
    assert!(new.iter().all(|o| o.n_wake <= 5), "{}", a.n_wake);
    let fx = old.iter().map(|o| o.force_x.abs()).fold(0.0, f64::max);
    for (p, q) in new.iter().zip(&old) {
        assert!(
            (p.force_x - q.force_x).abs() < 1e-10 * fx,
            "{} {}",
            p.force_x,
            q.force_x
        );
        assert!(
            (p.force_y - q.force_y).abs() < 1e-10 * fx,
            "{} {}",
            p.force_y,
            q.force_y
        );
        assert!(p.gamma_total.abs() < 1e-12, "{}", p.gamma_total);
    }
    assert!(
        (a.x - b.x).abs() < 1e-12 && (a.y - b.y).abs() < 1e-12,
        "{} {}",
        a.x - b.x,
        a.y - b.y
    );
    assert!((a.theta - b.theta).abs() < 1e-12);
}

/// The far rule measures from the body's box by default, and from its centre
/// on request: same-sign neighbours 10 mm apart, 0.3 m behind the 1 m body's
/// box (0.8 m from its centre), merge by the default (0.1 m, 0.05: up to
/// 15 mm apart there), not by the former default (1 m from the centre), and
/// do from the centre beyond 0.5 m.
#[test]
fn the_far_rule_measures_from_the_box_or_the_centre() {
    let street = || -> (Vec<PointVortex>, Vec<Vector2<f64>>) {
        let v: Vec<PointVortex> = (0..11)
            .map(|i| PointVortex {
                position: Vector2::new(0.8 + 0.01 * i as f64, 0.0),
                gamma: 1e-3,
            })
            .collect();
        let u = vec![Vector2::zeros(); v.len()];
        (v, u)
    };
    let merges = |a: Amalgamation| {
        let (mut v, mut u) = street();
        a.apply(&body(), BODY_POTENTIAL, &mut v, &mut u)
    };
    assert_eq!(merges(Amalgamation::default()), 5);
    let centre = |min_distance| Amalgamation {
        min_distance,
        from: DistanceFrom::Centre,
        ..Amalgamation::default()
    };
    assert_eq!(merges(centre(1.0)), 0);
    assert_eq!(merges(centre(0.5)), 5);
    // A box rule keeping 0.41 m clear merges nothing there either.
    assert_eq!(
        merges(Amalgamation {
            min_distance: 0.41,
            ..Amalgamation::default()
        }),
        0
    );
}
