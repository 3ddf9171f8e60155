//! The rigid-foil comparison case (`validation::cost::plunging_foil`: NACA 0012,
//! 40 panels, h = 0.1 c, k = 0.5, 100 steps a cycle, 1 600 steps) with the far
//! wake amalgamated at the vehicle's defaults against the full wake: the lift
//! and thrust histories within 1 % RMS (issue 10's bound) and the mean thrust.

use biofish::validation::cost::{
    plunging_foil, plunging_foil_amalgamated, plunging_foil_with, COARSE_FOIL_AMALGAMATION,
};
use biofish::validation::AirfoilSample;

/// RMS of a − b over the RMS of b.
fn relative_rms(a: &[f64], b: &[f64]) -> f64 {
    let d: f64 = a.iter().zip(b).map(|(x, y)| (x - y).powi(2)).sum();
    let r: f64 = b.iter().map(|y| y * y).sum();
    (d / r).sqrt()
}

fn mean(v: &[f64]) -> f64 {
    v.iter().sum::<f64>() / v.len() as f64
}

#[test]
fn amalgamated_wake_keeps_lift_and_thrust_within_one_percent() {
    let steps = 1600;
    let full = plunging_foil(steps).run(|_, _| {}).unwrap();
    let amal = plunging_foil_amalgamated(steps).run(|_, _| {}).unwrap();
    assert_eq!(full.len(), steps);
    assert_eq!(amal.len(), steps);
    let col =
        |s: &[AirfoilSample], f: fn(&AirfoilSample) -> f64| s.iter().map(f).collect::<Vec<f64>>();
    let (cl_f, cl_a) = (col(&full, |s| s.cl), col(&amal, |s| s.cl));
    let (ct_f, ct_a) = (col(&full, |s| s.ct), col(&amal, |s| s.ct));
    // The last 10 cycles: past the start-up, where the mean thrust is periodic.
    let tail = steps - 1000;
    let (mct_f, mct_a) = (mean(&ct_f[tail..]), mean(&ct_a[tail..]));
    let rms_cl = relative_rms(&cl_a, &cl_f);
    let rms_ct = relative_rms(&ct_a, &ct_f);
    let n_full = full.last().unwrap().n_wake;
    let n_amal = amal.last().unwrap().n_wake;
    println!(
        "wake {n_full} → {n_amal} vortices; relative RMS C_L {rms_cl:.2e}, C_T {rms_ct:.2e}; \
         mean C_T over the last 10 cycles {mct_f:.6} (full) {mct_a:.6} (amalgamated)"
    );
    // The full wake keeps one vortex a step; amalgamation keeps about a
    // hundred: the 6.3 cm spacing (U Δt) first exceeds 5 % of the distance
    // from the foil 1.3 m behind it, and ln(100 m / 1.3 m) / 0.05 ≈ 87 lie
    // beyond (91 measured).
    assert_eq!(n_full, steps);
    assert!(n_amal < 300, "{n_amal} vortices");
    // Issue 10's bound on the cost of amalgamation is 1 % RMS; measured
    // 7.5e-5 (C_L) and 9.4e-5 (C_T), so 0.1 % holds with a margin of 10 and
    // still catches a merge rule that starts to matter.
    assert!(rms_cl < 1e-3, "C_L relative RMS {rms_cl}");
    assert!(rms_ct < 1e-3, "C_T relative RMS {rms_ct}");
    // The mean thrust, a small difference of large forces: measured 1e-4
    // relative, asserted within 0.2 %.
    assert!(
        (mct_a - mct_f).abs() < 2e-3 * mct_f.abs(),
        "mean C_T {mct_a} against {mct_f}"
    );
    // The bench's coarser setting (pairs up to 10 % of their distance apart):
    // measured 4.1e-4 (C_L), 3.8e-4 (C_T) and 3e-4 in the mean thrust, under
    // the 1 %; asserted within 0.2 % (a margin of 5 on C_L).
    let coarse = plunging_foil_with(steps, Some(COARSE_FOIL_AMALGAMATION))
        .run(|_, _| {})
        .unwrap();
    let (cl_c, ct_c) = (col(&coarse, |s| s.cl), col(&coarse, |s| s.ct));
    let (rms_cl_c, rms_ct_c) = (relative_rms(&cl_c, &cl_f), relative_rms(&ct_c, &ct_f));
    let mct_c = mean(&ct_c[tail..]);
    println!(
        "coarse: {} vortices; relative RMS C_L {rms_cl_c:.2e}, C_T {rms_ct_c:.2e}; mean C_T {mct_c:.6}",
        coarse.last().unwrap().n_wake
    );
    assert!(rms_cl_c < 2e-3, "C_L relative RMS {rms_cl_c}");
    assert!(rms_ct_c < 2e-3, "C_T relative RMS {rms_ct_c}");
    assert!(
        (mct_c - mct_f).abs() < 2e-3 * mct_f.abs(),
        "mean C_T {mct_c} against {mct_f}"
    );
    assert!(coarse.last().unwrap().n_wake < n_amal);
    // The merges conserve the total circulation: Kelvin's theorem holds in both.
    for s in [full.last(), amal.last(), coarse.last()].map(Option::unwrap) {
        assert!((s.gamma_bound + s.gamma_wake).abs() < 1e-10, "{s:?}");
    }
}
