//! How far the navigation and acceleration samples at a coarse time step are
//! from those at the seed's 2.5 ms, case by case (docs/training.md quotes it):
//!
//! ```sh
//! cargo run --release --example training_dt_check -- 0.01
//! ```

use biofish::training::{
    AccelerationGrid, AccelerationSettings, Experiment, NavigationGrid, NavigationSettings,
};

fn main() {
    let coarse: f64 = std::env::args()
        .nth(1)
        .map_or(0.01, |s| s.parse().expect("a time step in s"));
    let nav = |dt| {
        NavigationGrid::new(NavigationSettings {
            dt,
            ..NavigationSettings::default()
        })
        .expect("valid settings")
    };
    let (fine, rough) = (nav(0.0025), nav(coarse));
    println!("navigation, dt = {coarse} s against 0.0025 s (angles deg; per sample interval):");
    println!("case  angles            dT    dy_bar fine  coarse   dtheta fine  coarse (deg)");
    // Straight, a gentle and a hard turn, a reversal, and the two extremes.
    for case in [171, 173, 180, 150, 0, 342] {
        let (a, b) = (fine.run_case(case), rough.run_case(case));
        for (s, r) in a.samples.iter().zip(&b.samples) {
            let deg: Vec<i32> = a
                .angles
                .iter()
                .map(|x| x.to_degrees().round() as i32)
                .collect();
            println!(
                "{case:4}  {deg:?}  {:.2}  {:+.4}  {:+.4}   {:+8.3}  {:+8.3}",
                s.interval,
                s.dy_bar_course,
                r.dy_bar_course,
                s.dtheta.to_degrees(),
                r.dtheta.to_degrees()
            );
        }
    }
    let acc = |dt| {
        AccelerationGrid::new(AccelerationSettings {
            dt,
            ..AccelerationSettings::default()
        })
        .expect("valid settings")
    };
    let (fine, rough) = (acc(0.0025), acc(coarse));
    println!("acceleration, dt = {coarse} s against 0.0025 s:");
    println!("case  theta_max  V      dV fine  coarse  V(dTa) fine  coarse");
    for case in [0, 31, 48, 63] {
        let (a, b) = (fine.run_case(case), rough.run_case(case));
        println!(
            "{case:4}  {:5.1}  {:.3}  {:.4}  {:.4}  {:.4}  {:.4}",
            a.theta_max.to_degrees(),
            a.speed,
            a.delta_v,
            b.delta_v,
            a.speed_end,
            b.speed_end
        );
    }
}
