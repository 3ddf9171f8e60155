//! Against an independent unsteady panel code (U2DIIF, Teng 1987; data in
//! docs/references.md, "External data"): the lift, moment and drag of a NACA 0015
//! plunging at k = 2.15, y = −0.018 c sin ωt, converged in panels and time step.

mod reference_data;

use biofish::geometry::NacaSection;
use biofish::validation::theory::plunge_lift;
use biofish::validation::{AirfoilCase, AirfoilMotion, RigidFoil};
use nalgebra::Complex;
use reference_data::*;
use std::f64::consts::PI;

const SET: &str = "u2diif-plunge-naca0015";

const K: f64 = 2.15;

/// The complex C_L and C_M,LE amplitudes and the mean C_D over the third cycle
/// with `panels` panels and `steps` steps a cycle.
fn third_cycle(panels: usize, steps: f64) -> (Complex<f64>, Complex<f64>, f64) {
    let period = PI / K;
    let case = AirfoilCase {
        motion: AirfoilMotion::Plunge,
        plunge_amplitude: -0.018,
        foil: RigidFoil {
            section: NacaSection::new(0.15).unwrap(),
            panels,
            dt: period / steps,
            duration: 3.0 * period,
            reduced_frequency: K,
            ..RigidFoil::default()
        },
        ..AirfoilCase::default()
    };
    let run = case.run(|_, _| {}).unwrap();
    let (_, cl) = fit_cycle(&run, period, 2.0, |r| r.cl);
    let (_, cm) = fit_cycle(&run, period, 2.0, cm_leading_edge);
    let (cd_mean, _) = fit_cycle(&run, period, 2.0, |r| -r.ct);
    (cl, cm, cd_mean)
}

#[test]
fn plunging_naca0015_matches_u2diif() {
    let cl_ref = read(SET, "u2diif_CL.txt");
    let cm_ref = read(SET, "u2diif_CM.txt");
    let cd_ref = read(SET, "u2diif_50CD.txt");
    let k = K;
    let (cl, cm, cd_mean) = third_cycle(120, 64.0);
    let (_, cl_u) = harmonic(&cl_ref);
    let (_, cm_u) = harmonic(&cm_ref);
    let (cd_u, _) = harmonic(
        &cd_ref
            .iter()
            .map(|(t, v)| (*t, v / 50.0))
            .collect::<Vec<_>>(),
    );
    println!(
        "C_L amplitude {:.4} (U2DIIF {:.4}), phase difference {:.1}°",
        cl.norm(),
        cl_u.norm(),
        phase_deg(cl, cl_u)
    );
    println!(
        "C_M,LE amplitude {:.4} (U2DIIF {:.4}), phase difference {:.1}°",
        cm.norm(),
        cm_u.norm(),
        phase_deg(cm, cm_u)
    );
    println!("mean C_D {cd_mean:.5} (U2DIIF {cd_u:.5})");
    // Digitised by hand (noise of a few per cent). Measured at 120 panels and
    // T/64 (its convergence is asserted in the next test): C_L amplitude 4 % above U2DIIF and 4 %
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
    assert!(phase_deg(cl, cl_u).abs() < 10.0);
    assert!((cm.norm() / cm_u.norm() - 1.0).abs() < 0.15);
    assert!(phase_deg(cm, cm_u).abs() < 10.0);
    assert!(cd_mean < 0.0 && (cd_mean / cd_u - 1.0).abs() < 0.35);
}

#[test]
fn the_u2diif_comparison_is_converged_in_panels_and_time_step() {
    // The comparison above rests on 120 panels and T/64 being converged well
    // inside its tolerances. Measured: 60 → 120 panels moves the C_L amplitude by
    // 2.6 %, the C_M,LE amplitude by 3.6 % and the mean drag by 4.6 %; T/128 moves
    // them by 0.11 %, 0.01 % and 0.48 %. Asserted within about twice that.
    let (cl, cm, cd) = third_cycle(120, 64.0);
    for (what, (cl2, cm2, cd2), amplitude_tol, drag_tol) in [
        ("60 panels", third_cycle(60, 64.0), 0.072, 0.092),
        ("T/128", third_cycle(120, 128.0), 0.0022, 0.0096),
    ] {
        let d = [
            (cl2.norm() / cl.norm() - 1.0).abs(),
            (cm2.norm() / cm.norm() - 1.0).abs(),
            (cd2 / cd - 1.0).abs(),
        ];
        println!(
            "{what}: C_L amplitude {:+.3} %, C_M,LE {:+.3} %, mean C_D {:+.3} %, C_L phase {:+.2}°",
            100.0 * (cl2.norm() / cl.norm() - 1.0),
            100.0 * (cm2.norm() / cm.norm() - 1.0),
            100.0 * (cd2 / cd - 1.0),
            (cl2 / cl).arg().to_degrees()
        );
        assert!(
            d[0] < amplitude_tol && d[1] < amplitude_tol,
            "{what}: {d:?}"
        );
        assert!(d[2] < drag_tol, "{what}: {d:?}");
    }
}
