//! Sample vortex sets shared by the tests, the benchmarks and the examples.

use std::f64::consts::PI;

use nalgebra::Vector2;

/// Vortices as three parallel arrays: positions (m) and circulations (m²/s).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct VortexSet {
    /// Positions, x, m.
    pub x: Vec<f64>,
    /// Positions, y, m.
    pub y: Vec<f64>,
    /// Circulations, m²/s.
    pub gamma: Vec<f64>,
}

impl VortexSet {
    /// Number of vortices.
    pub fn len(&self) -> usize {
        self.x.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }

    /// The positions as points.
    pub fn points(&self) -> Vec<Vector2<f64>> {
        self.x
            .iter()
            .zip(&self.y)
            .map(|(a, b)| Vector2::new(*a, *b))
            .collect()
    }
}

/// A reverse Kármán street as a swimming body leaves it: `n` vortices 3 mm
/// apart along x (U Δt at 1.2 m/s and the seed's Δt = 2.5 ms), the sheet's
/// strength |cos| of the phase and alternating in sign every half wavelength
/// (λ = 0.4 m, ~67 vortices a half wave), each half wave rolled up about its
/// centre ±4 cm off the axis: a spiral whose winding grows towards the centre
/// (rotation 0.02/(d + 0.01) rad at distance d), so vortices crowd there.
pub fn karman_street(n: usize) -> VortexSet {
    let (ds, lambda) = (0.003, 0.4);
    let mut w = VortexSet::default();
    for i in 0..n {
        let s = i as f64 * ds;
        let phase = 2.0 * PI * s / lambda;
        let half = (s / (0.5 * lambda)).floor();
        let row = if half as i64 % 2 == 0 { 1.0 } else { -1.0 };
        let centre = Vector2::new((half + 0.5) * 0.5 * lambda, 0.04 * row);
        let d = Vector2::new(s, 0.04 * phase.sin()) - centre;
        let angle = 0.02 * row / (d.norm() + 0.01);
        let (sn, c) = angle.sin_cos();
        let p = centre + Vector2::new(c * d.x - sn * d.y, sn * d.x + c * d.y);
        w.x.push(p.x);
        w.y.push(p.y);
        w.gamma.push(0.5 * ds * phase.cos().abs() * row);
    }
    w
}

/// A fixed xorshift sequence of numbers uniform in [0, 1), started at `seed`
/// (0 is taken as 1).
pub fn uniform(seed: u64) -> impl FnMut() -> f64 {
    let mut state = seed.max(1);
    move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// `n` vortices uniform in the unit square with circulations uniform in
/// ±0.01 m²/s, from [`uniform`] started at `seed`.
pub fn random_cloud(n: usize, seed: u64) -> VortexSet {
    let mut next = uniform(seed);
    let mut w = VortexSet::default();
    for _ in 0..n {
        w.x.push(next());
        w.y.push(next());
        w.gamma.push(0.02 * (next() - 0.5));
    }
    w
}

/// sqrt(Σ|u − u_ref|² / Σ|u_ref|²): the error measure of the treecode.
pub fn relative_rms(u: &[Vector2<f64>], reference: &[Vector2<f64>]) -> f64 {
    let e: f64 = u
        .iter()
        .zip(reference)
        .map(|(a, b)| (a - b).norm_squared())
        .sum();
    let r: f64 = reference.iter().map(|b| b.norm_squared()).sum();
    (e / r).sqrt()
}
