//! Against an independent unsteady panel code (U2DIIF, Teng 1987): the lift,
//! moment and drag of a NACA 0015 plunging at k = 2.15, y = −0.018 c sin ωt.

use biofish::geometry::NacaSection;
use biofish::validation::theory::plunge_lift;
use biofish::validation::{AirfoilCase, AirfoilMotion, RigidFoil};
use nalgebra::{Complex, Matrix3, Vector3};
use std::f64::consts::PI;

const DATA: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/tests/data/reference-data/u2diif-plunge-naca0015"
);

/// (t/T, value) columns of a digitised file.
fn read(name: &str) -> Vec<(f64, f64)> {
    let path = format!("{DATA}/{name}");
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    text.lines()
        .filter_map(|l| {
            let mut it = l.split_whitespace().map(|v| v.parse::<f64>());
            Some((it.next()?.ok()?, it.next()?.ok()?))
        })
        .collect()
}

/// Least-squares fit v ≈ m + a cos 2πτ + b sin 2πτ; returns (m, a − ib).
fn harmonic(points: &[(f64, f64)]) -> (f64, Complex<f64>) {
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

#[test]
fn plunging_naca0015_matches_u2diif() {
    let cl_ref = read("u2diif_CL.txt");
    let cm_ref = read("u2diif_CM.txt");
    let cd_ref = read("u2diif_50CD.txt");
    let k = 2.15;
    let period = PI / k;
    let case = AirfoilCase {
        motion: AirfoilMotion::Plunge,
        plunge_amplitude: -0.018,
        foil: RigidFoil {
            section: NacaSection::new(0.15).unwrap(),
            panels: 120,
            dt: period / 64.0,
            duration: 3.0 * period,
            reduced_frequency: k,
            ..RigidFoil::default()
        },
        ..AirfoilCase::default()
    };
    let run = case.run(|_, _| {}).unwrap();
    let third: Vec<_> = run.iter().filter(|r| r.t > 2.0 * period + 1e-9).collect();
    let ours = |f: &dyn Fn(&biofish::validation::AirfoilSample) -> f64| {
        harmonic(
            &third
                .iter()
                .map(|r| (r.t / period, f(r)))
                .collect::<Vec<_>>(),
        )
    };
    let (_, cl) = ours(&|r| r.cl);
    // Moment about the leading edge: the chord is along x, so M_LE = M_c/4 − c/4 · L.
    let (_, cm) = ours(&|r| r.cm - 0.25 * r.cl);
    let (cd_mean, _) = ours(&|r| -r.ct);
    let (_, cl_u) = harmonic(&cl_ref);
    let (_, cm_u) = harmonic(&cm_ref);
    let (cd_u, _) = harmonic(
        &cd_ref
            .iter()
            .map(|(t, v)| (*t, v / 50.0))
            .collect::<Vec<_>>(),
    );
    let dphase = |a: Complex<f64>, b: Complex<f64>| (a / b).arg().to_degrees();
    println!(
        "C_L amplitude {:.4} (U2DIIF {:.4}), phase difference {:.1}°",
        cl.norm(),
        cl_u.norm(),
        dphase(cl, cl_u)
    );
    println!(
        "C_M,LE amplitude {:.4} (U2DIIF {:.4}), phase difference {:.1}°",
        cm.norm(),
        cm_u.norm(),
        dphase(cm, cm_u)
    );
    println!("mean C_D {cd_mean:.5} (U2DIIF {cd_u:.5})");
    // Digitised by hand (noise of a few per cent). Measured, converged in panels
    // (60 → 200) and step (T/64 → T/128): C_L amplitude 3–4 % above U2DIIF and 4 %
    // below Theodorsen's thin plate (h*|2πikC − πk²| = 0.555), phase 8–9° ahead of
    // the digitised curve (the same shift in C_M suggests part of it is the time
    // origin of the digitised cycle); C_M,LE amplitude 12 % above; mean thrust
    // 28 % above. Asserted: the lift within 6 % of U2DIIF and 8 % of Theodorsen,
    // phases within 10°; the moment within 15 %; the mean drag a thrust
    // (negative) within 35 %.
    let theodorsen = 0.036 * plunge_lift(k).norm();
    println!("Theodorsen C_L amplitude {theodorsen:.4}");
    assert!((cl.norm() / cl_u.norm() - 1.0).abs() < 0.06);
    assert!((cl.norm() / theodorsen - 1.0).abs() < 0.08);
    assert!(dphase(cl, cl_u).abs() < 10.0);
    assert!((cm.norm() / cm_u.norm() - 1.0).abs() < 0.15);
    assert!(dphase(cm, cm_u).abs() < 10.0);
    assert!(cd_mean < 0.0 && (cd_mean / cd_u - 1.0).abs() < 0.35);
}
