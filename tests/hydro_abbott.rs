//! Against Abbott & von Doenhoff's wind-tunnel NACA 0012 (Re ≈ 6 × 10⁶): the
//! lift-curve slope of the linear range, |α| < 10°; and a section read from a
//! Selig file flies as the same section built from the NACA formula.

mod reference_data;

use biofish::geometry::{CoordinateSection, NacaSection};
use biofish::validation::{AirfoilCase, AirfoilMotion, RigidFoil};
use nalgebra::Vector2;
use reference_data::*;
use std::f64::consts::PI;

fn steady_cl(coordinates: Option<CoordinateSection>, alpha: f64) -> f64 {
    AirfoilCase {
        motion: AirfoilMotion::Steady,
        foil: RigidFoil {
            coordinates,
            panels: 160,
            ..RigidFoil::default()
        },
        alpha,
        ..AirfoilCase::default()
    }
    .run(|_, _| {})
    .unwrap()[0]
        .cl
}

/// Least-squares slope and intercept of (x, y) points.
fn line(points: &[(f64, f64)]) -> (f64, f64) {
    let n = points.len() as f64;
    let (sx, sy) = points
        .iter()
        .fold((0.0, 0.0), |(a, b), p| (a + p.0, b + p.1));
    let (mx, my) = (sx / n, sy / n);
    let sxy: f64 = points.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let sxx: f64 = points.iter().map(|p| (p.0 - mx).powi(2)).sum();
    (sxy / sxx, my - sxy / sxx * mx)
}

/// A NACA 0012 Selig file of 2 × 60 cosine-spaced points from the formula.
fn naca0012_file() -> CoordinateSection {
    let s = NacaSection::naca0012();
    let x = |i: usize| 0.5 * (1.0 - (PI * i as f64 / 60.0).cos());
    let mut text = String::from("NACA 0012 (closed trailing edge)\n");
    for i in (0..=60).rev() {
        text += &format!("{:.7} {:.7}\n", x(i), s.half_thickness(x(i)));
    }
    for i in 1..=60 {
        text += &format!("{:.7} {:.7}\n", x(i), -s.half_thickness(x(i)));
    }
    CoordinateSection::parse(&text, "naca0012.dat").unwrap()
}

#[test]
fn naca0012_lift_slope_against_abbott_and_von_doenhoff() {
    let data: Vec<_> = read("abbott-naca0012", "avd_naca_0012_CL.txt")
        .into_iter()
        .filter(|(a, _)| a.abs() < 10.0)
        .map(|(a, cl)| (a.to_radians(), cl))
        .collect();
    let (slope_avd, offset_avd) = line(&data);
    let ours: Vec<_> = (-4..=4)
        .map(|i| {
            let a = (2.0 * i as f64).to_radians();
            (a, steady_cl(None, a))
        })
        .collect();
    let (slope, offset) = line(&ours);
    println!(
        "lift slope per rad: ours {slope:.3} (C_L(0) {offset:.1e}), Abbott & von Doenhoff {slope_avd:.3} \
         (C_L(0) {offset_avd:.3}, {} points), ratio {:.3}",
        data.len(),
        slope / slope_avd
    );
    // Ours: the inviscid thick-aerofoil slope 2π·1.101 (converged steady
    // Cl ≈ 2π·1.101 sin α, docs/validation.md); measured −0.9 % at 160 panels
    // (first-order panel error, tests/hydro_steady.rs, and sin α over ±8°).
    assert!((slope / (2.0 * PI * 1.101) - 1.0).abs() < 0.015);
    assert!(offset.abs() < 1e-9);
    // The tunnel's boundary layer thickens towards the trailing edge and
    // de-cambers the section, so the viscous slope is lower: the digitised
    // curve gives 5.85/rad (0.1021/deg, 0.93 × 2π) and the inviscid one is
    // 17 % steeper (measured ratio 1.172). That is more than the "few per
    // cent" one might expect; the digitised curve is also offset (C_L = 0.127
    // at α = 0 for a symmetric section, a misregistered axis, which leaves the
    // slope alone). Asserted: ours steeper by 10–25 %, the measured gap ± 2×
    // a few per cent of digitisation noise in the slope.
    let ratio = slope / slope_avd;
    assert!((1.10..1.25).contains(&ratio), "{ratio}");
}

#[test]
fn selig_file_flies_as_the_formula_section() {
    // The same NACA 0012, by the formula and through a Selig file (spline
    // through 121 points, re-panelled): the lift at 5° agrees to the panel
    // placement (cosine in x against cosine in arc length; measured 0.01 %).
    let a = 5f64.to_radians();
    let (formula, file) = (steady_cl(None, a), steady_cl(Some(naca0012_file()), a));
    println!("C_L at 5°: formula {formula:.5}, file {file:.5}");
    assert!((file / formula - 1.0).abs() < 0.003, "{file} vs {formula}");
    let nodes = naca0012_file().nodes(1.0, 160).unwrap();
    assert_eq!(nodes[80], Vector2::zeros());
}
