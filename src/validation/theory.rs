//! Classical thin-aerofoil results the solver is validated against, with the
//! formula of each. Lengths on the half chord b = c/2; k = ωb/U; s = Ut/b.
//!
//! ## Reference
//! Theodorsen, T., NACA Report 496 (1935); Garrick, I. E., NACA Report 567
//! (1936); Jones, R. T., NACA Report 681 (1940); Bisplinghoff, Ashley &
//! Halfman, *Aeroelasticity* (1955), ch. 5.

use nalgebra::Complex;
use std::f64::consts::PI;

const EULER_GAMMA: f64 = 0.577_215_664_901_532_9;

/// Bessel functions J0, J1, Y0, Y1 by their power series (accurate to ~1e-13
/// for 0 < x ≤ 8, which covers the reduced frequencies used here).
pub fn bessel_j0_j1_y0_y1(x: f64) -> (f64, f64, f64, f64) {
    let q = 0.25 * x * x;
    let (mut j0, mut j1, mut y0s, mut y1s) = (0.0, 0.0, 0.0, 0.0);
    // term_m = (−q)^m / (m!)², and (x/2)(−q)^m / (m!(m+1)!) for J1.
    let mut t0 = 1.0;
    let mut t1 = 0.5 * x;
    let mut harmonic = 0.0; // H_m
    for m in 0..60 {
        let mf = m as f64;
        if m > 0 {
            t0 *= -q / (mf * mf);
            t1 *= -q / (mf * (mf + 1.0));
            harmonic += 1.0 / mf;
        }
        j0 += t0;
        j1 += t1;
        // Y0 series: −Σ (−q)^m H_m / (m!)²  (m ≥ 1).
        y0s -= t0 * harmonic;
        // Y1 series: Σ (ψ(m+1) + ψ(m+2)) (x/2)^(2m+1) (−1)^m / (m!(m+1)!),
        // ψ(m+1) = H_m − γ.
        let psi_sum = 2.0 * harmonic + 1.0 / (mf + 1.0) - 2.0 * EULER_GAMMA;
        y1s += t1 * psi_sum;
        if t0.abs() < 1e-18 && t1.abs() < 1e-18 {
            break;
        }
    }
    let l = (0.5 * x).ln();
    let y0 = 2.0 / PI * ((l + EULER_GAMMA) * j0 + y0s);
    let y1 = -2.0 / (PI * x) + 2.0 / PI * l * j1 - y1s / PI;
    (j0, j1, y0, y1)
}

/// Theodorsen's function C(k) = H1⁽²⁾(k) / (H1⁽²⁾(k) + i H0⁽²⁾(k)), k > 0.
pub fn theodorsen(k: f64) -> Complex<f64> {
    let (j0, j1, y0, y1) = bessel_j0_j1_y0_y1(k);
    let h0 = Complex::new(j0, -y0);
    let h1 = Complex::new(j1, -y1);
    let i = Complex::<f64>::i();
    h1 / (h1 + i * h0)
}

/// Lift of harmonic plunge h = h₀ e^{iωt} (positive down) per h* = h₀/b:
/// C_L / h* = 2πik C(k) − πk².
pub fn plunge_lift(k: f64) -> Complex<f64> {
    2.0 * PI * Complex::<f64>::i() * k * theodorsen(k) - Complex::new(PI * k * k, 0.0)
}

/// Lift of harmonic pitch α = α₀ e^{iωt} (nose-up) about the point a half
/// chords behind mid-chord (a = 2 x_pivot/c − 1), per α₀:
/// C_L / α₀ = π(ik + a k²) + 2π C(k) (1 + ik(½ − a)).
pub fn pitch_lift(k: f64, a: f64) -> Complex<f64> {
    let i = Complex::<f64>::i();
    PI * (i * k + a * k * k) + 2.0 * PI * theodorsen(k) * (1.0 + i * k * (0.5 - a))
}

/// Garrick's mean thrust coefficient of pure plunge, C_T = π k² h*² (F² + G²).
pub fn garrick_plunge_thrust(k: f64, h_star: f64) -> f64 {
    PI * k * k * h_star * h_star * theodorsen(k).norm_sqr()
}

/// R. T. Jones's approximation of Wagner's function,
/// φ(s) = 1 − 0.165 e^{−0.0455 s} − 0.335 e^{−0.3 s}.
pub fn wagner_jones(s: f64) -> f64 {
    1.0 - 0.165 * (-0.0455 * s).exp() - 0.335 * (-0.3 * s).exp()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bessel_values_match_tables() {
        // Abramowitz & Stegun, Table 9.1, x = 1.
        let (j0, j1, y0, y1) = bessel_j0_j1_y0_y1(1.0);
        assert!((j0 - 0.765_197_686_557_966_6).abs() < 1e-13);
        assert!((j1 - 0.440_050_585_744_933_5).abs() < 1e-13);
        assert!((y0 - 0.088_256_964_215_676_96).abs() < 1e-13);
        assert!((y1 + 0.781_212_821_300_288_7).abs() < 1e-13);
    }

    #[test]
    fn theodorsen_matches_the_reference_table() {
        for (k, f, g) in [
            (0.1, 0.8319, -0.1723),
            (0.5, 0.5979, -0.1507),
            (1.0, 0.5394, -0.1003),
        ] {
            let c = theodorsen(k);
            assert!(
                (c.re - f).abs() < 1e-4 && (c.im - g).abs() < 1e-4,
                "{k}: {c}"
            );
        }
        let l = plunge_lift(0.5);
        assert!((l.norm() - 1.904).abs() < 1e-3);
        assert!((l.arg().to_degrees() - 99.4).abs() < 0.1);
        assert!((garrick_plunge_thrust(1.0, 0.2) - 0.0378).abs() < 1e-4);
    }
}
