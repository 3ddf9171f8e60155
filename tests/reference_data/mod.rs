//! The shipped reference data (`tests/data/reference-data/`, see its README):
//! reading the digitised columns, and the harmonic fit that compares one
//! cycle of ours with one of theirs.
#![allow(dead_code)]

use biofish::geometry::CoordinateSection;
use biofish::validation::AirfoilSample;
use nalgebra::{Complex, Matrix3, Vector3};
use std::f64::consts::PI;
use std::path::PathBuf;

/// A file of one reference set, e.g. `("u2diif-ramp-vonmises", "u2diif_CL.txt")`.
pub fn path(set: &str, file: &str) -> PathBuf {
    [
        env!("CARGO_MANIFEST_DIR"),
        "tests/data/reference-data",
        set,
        file,
    ]
    .iter()
    .collect()
}

/// The two columns of a digitised file.
pub fn read(set: &str, file: &str) -> Vec<(f64, f64)> {
    let path = path(set, file);
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    text.lines()
        .filter_map(|l| {
            let mut it = l.split_whitespace().map(|v| v.parse::<f64>());
            Some((it.next()?.ok()?, it.next()?.ok()?))
        })
        .collect()
}

/// The 8.4 %-thick von Mises section of the U2DIIF pitch and ramp cases.
pub fn von_mises() -> CoordinateSection {
    CoordinateSection::from_file(&path("u2diif-pitch-vonmises", "von_mises.txt")).unwrap()
}

/// Least-squares fit v ≈ m + a cos 2πτ + b sin 2πτ; returns (m, a − ib), the
/// mean and the complex amplitude of e^{2πiτ}.
pub fn harmonic(points: &[(f64, f64)]) -> (f64, Complex<f64>) {
    let mut ata = Matrix3::zeros();
    let mut atb = Vector3::zeros();
    for (tau, v) in points {
        let row = Vector3::new(1.0, (2.0 * PI * tau).cos(), (2.0 * PI * tau).sin());
        ata += row * row.transpose();
        atb += row * *v;
    }
    let x = ata.lu().solve(&atb).unwrap();
    (x[0], Complex::new(x[1], -x[2]))
}

/// The harmonic fit of `f` over the samples after `from` periods, in t/T.
pub fn fit_cycle(
    run: &[AirfoilSample],
    period: f64,
    from: f64,
    f: impl Fn(&AirfoilSample) -> f64,
) -> (f64, Complex<f64>) {
    let points: Vec<_> = run
        .iter()
        .filter(|r| r.t > from * period + 1e-9)
        .map(|r| (r.t / period, f(r)))
        .collect();
    harmonic(&points)
}

/// Phase of `a` ahead of `b`, degrees.
pub fn phase_deg(a: Complex<f64>, b: Complex<f64>) -> f64 {
    (a / b).arg().to_degrees()
}

/// Moment coefficient about the leading edge, nose-up positive, from the
/// quarter-chord one: M_LE = M_c/4 + (x_c/4 − x_LE) × F, with the chord from
/// the leading edge at the nose-up incidence α (the foil flies towards −x).
pub fn cm_leading_edge(r: &AirfoilSample) -> f64 {
    r.cm - 0.25 * (r.alpha.cos() * r.cl - r.alpha.sin() * r.ct)
}
