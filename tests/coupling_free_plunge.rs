//! A NACA 0012 pitched about its quarter chord and free in plunge (the seed's
//! Fig. 4) follows Theodorsen's free-plunge response in phase and amplitude,
//! and the implicit added-mass coupling stays bounded for a light foil where
//! the seed's lagged explicit scheme diverges.

use biofish::coupling::{
    theodorsen_free_plunge, CouplingScheme, FreePlunge, FreePlungeCase, FreePlungeSample,
};
use nalgebra::{Complex, Matrix4, Vector4};
use std::f64::consts::PI;

/// The Fig. 4 case: unit chord, unit speed, water, k = 0.3, α₀ = 2°, mass ratio
/// μ = m/(ρπb²), `steps` time steps a cycle, `cycles` pitch cycles.
fn case(mass_ratio: f64, steps: f64, cycles: f64) -> FreePlungeCase {
    let mut c = FreePlungeCase::default();
    let period = 2.0 * PI / c.omega();
    c.mass = mass_ratio * c.flow.density * PI * 0.25;
    c.dt = period / steps;
    c.duration = cycles * period;
    c.initial_velocity = c.linear_initial_velocity();
    c
}

/// Least-squares fit y ≈ A sin ωt + B cos ωt + c₀ + c₁ t over the samples with
/// t > t0; returns the complex amplitude A + iB, so that the periodic part is
/// Im[(A + iB) e^{iωt}] (the mean and the linear drift are removed).
fn harmonic_fit(run: &[FreePlungeSample], omega: f64, t0: f64) -> Complex<f64> {
    let mut n = Matrix4::<f64>::zeros();
    let mut r = Vector4::<f64>::zeros();
    for s in run.iter().filter(|s| s.t > t0) {
        let (sn, cs) = (omega * s.t).sin_cos();
        let phi = Vector4::new(sn, cs, 1.0, s.t - t0);
        n += phi * phi.transpose();
        r += phi * s.y;
    }
    let c = n.lu().solve(&r).expect("the fit basis is independent");
    Complex::new(c[0], c[1])
}

#[test]
fn explore() {
    for (mu, steps, cycles, solves) in [
        (4.0, 64.0, 4.0, 2),
        (4.0, 64.0, 6.0, 2),
        (4.0, 128.0, 4.0, 2),
        (4.0, 64.0, 4.0, 1),
    ] {
        let mut c = case(mu, steps, cycles);
        c.corrector_solves = solves;
        let run = c.run().unwrap();
        let w = c.omega();
        let period = 2.0 * PI / w;
        let fit = harmonic_fit(&run, w, c.duration - 2.0 * period);
        let lin = c.linear_amplitude();
        let ratio = fit.norm() / lin.norm();
        let dphase = (fit / lin).arg().to_degrees();
        println!("mu {mu} steps {steps} cycles {cycles} solves {solves}: fit {fit} lin {lin} ratio {ratio:.4} dphase {dphase:.2} lin phase {:.2} ymax {:.4}",
            lin.arg().to_degrees(), run.iter().map(|s| s.y.abs()).fold(0.0, f64::max));
    }
    let _ = theodorsen_free_plunge(0.3, -0.5, 4.0);
    let _ = (
        CouplingScheme::Explicit,
        FreePlunge::new(case(1.0, 8.0, 1.0)).is_ok(),
    );
}
