use biofish::hydro::theory::{garrick_plunge_thrust, plunge_lift};
use biofish::hydro::{AirfoilCase, AirfoilMotion};
use std::f64::consts::PI;
fn main() {
    let a: Vec<f64> = std::env::args()
        .skip(1)
        .map(|a| a.parse().unwrap())
        .collect();
    let (k, hstar, th, n, steps_per_cycle, cycles) = (a[0], a[1], a[2], a[3] as usize, a[4], a[5]);
    let c = 1.0;
    let omega = 2.0 * k;
    let period = 2.0 * PI / omega;
    let dt = period / steps_per_cycle;
    let case = AirfoilCase {
        motion: AirfoilMotion::Plunge,
        section: biofish::geometry::NacaSection::new(th).unwrap(),
        panels: n,
        dt,
        duration: cycles * period,
        plunge_amplitude: hstar * c / 2.0,
        reduced_frequency: k,
        ..AirfoilCase::default()
    };
    let t0 = std::time::Instant::now();
    let run = case.run(|_, _| {}).unwrap();
    let el = t0.elapsed().as_secs_f64();
    // last cycle fit: h_down = -H sin(wt) = Re[h0 e^{iwt}] with h0 = i H  -> h* e^{i(wt+pi/2)}
    let t_start = (cycles - 1.0) * period;
    let (mut ac, mut bs, mut cnt, mut ct) = (0.0, 0.0, 0.0, 0.0);
    let mut ct2 = 0.0;
    let mut cnt2 = 0.0;
    for r in &run {
        if r.t > t_start + 1e-9 {
            ac += r.cl * (omega * r.t).cos();
            bs += r.cl * (omega * r.t).sin();
            cnt += 1.0;
            ct += r.ct;
        }
        if r.t > (cycles - 2.0) * period + 1e-9 {
            ct2 += r.ct;
            cnt2 += 1.0;
        }
    }
    let (a_, b_) = (2.0 * ac / cnt, 2.0 * bs / cnt);
    // CL = A cos + B sin = Re[(A - iB) e^{iwt}]
    let resp = nalgebra::Complex::new(a_, -b_);
    // h0 (complex, on b) = i * h*  (h_down = -H sin wt = Re[i H e^{iwt}])
    let h0 = nalgebra::Complex::new(0.0, hstar);
    let ratio = resp / h0;
    let th_ = plunge_lift(k);
    println!("k {k} h* {hstar} t/c {th} N {n} spc {steps_per_cycle}: |CL|/h* {:.4} (theory {:.4}, ratio {:.4}) phase {:.2} (theory {:.2}) mean CT last {:.5} last2 {:.5} garrick {:.5} ratio {:.3}  [{el:.1}s, nw {}]",
        ratio.norm(), th_.norm(), ratio.norm()/th_.norm(), ratio.arg().to_degrees(), th_.arg().to_degrees(), ct/cnt, ct2/cnt2, garrick_plunge_thrust(k, hstar), ct2/cnt2/garrick_plunge_thrust(k,hstar), run.last().unwrap().n_wake);
}
