//! Why the navigation network of Eq. 40 misses the seed's "less than 3 deg",
//! and which variant does best (docs/training.md quotes the output):
//!
//! ```sh
//! cargo run --release --example navigation_study -- docs/reproduction/data/navigation
//! ```
//!
//! 1. Is Δȳ monotonic in θ_TEroot,i+1 at fixed θ_i−1, θ_i and ΔT? (If not, the
//!    inverse of the simulated map, Eq. 40, is not a function.)
//! 2. The irreducible error of one network for every ΔT: samples of the same
//!    (θ_i−1, θ_i) seen at different ΔT have the same θ_i and K_root, and the
//!    same Δȳ can come from different θ_i+1. Inverting each ΔT's curve
//!    Δȳ(θ_i+1) by linear interpolation gives, at every sample's inputs, the
//!    θ_i+1 each other ΔT needs; the best single answer is their mean, and the
//!    rms distance of the targets from it is a floor no function of the three
//!    inputs can go under.
//! 3. Networks: one for every ΔT against one per ΔT, velocity-axis against
//!    body-axis Δȳ, hidden sizes, restarts; train / validation / test rms and
//!    max, split by case (the same cases in every variant).

use std::path::PathBuf;

use biofish::training::{read_samples, select_samples, train, Dataset, TrainSettings};

const DEG: f64 = 180.0 / std::f64::consts::PI;

struct Samples {
    header: Vec<String>,
    rows: Vec<Vec<f64>>,
}

impl Samples {
    fn col(&self, name: &str) -> usize {
        self.header
            .iter()
            .position(|h| h == name)
            .unwrap_or_else(|| panic!("no column {name}"))
    }
    fn intervals(&self) -> Vec<f64> {
        let i = self.col("interval");
        let mut v: Vec<f64> = self.rows.iter().map(|r| r[i]).collect();
        v.sort_by(f64::total_cmp);
        v.dedup();
        v
    }
    /// The data set with `inputs` → theta_root_next over the samples at `interval`.
    fn dataset(&self, inputs: &[&str], interval: Option<f64>) -> Dataset {
        let dt = self.col("interval");
        select_samples(&self.header, &self.rows, inputs, "theta_root_next", |r| {
            interval.is_none_or(|s| (r[dt] - s).abs() < 1e-9)
        })
        .unwrap_or_else(|name| panic!("no column {name}"))
    }
    /// Samples keyed by (θ_i−1, θ_i) group and ΔT: (Δȳ, θ_i+1) sorted by θ_i+1.
    fn curves(&self, dy: &str) -> Vec<(usize, f64, Vec<(f64, f64)>)> {
        let (p, c, n, dt, y) = (
            self.col("theta_root_prev"),
            self.col("theta_root"),
            self.col("theta_root_next"),
            self.col("interval"),
            self.col(dy),
        );
        let mut keys: Vec<(i64, i64)> = self
            .rows
            .iter()
            .map(|r| ((r[p] * DEG).round() as i64, (r[c] * DEG).round() as i64))
            .collect();
        keys.sort_unstable();
        keys.dedup();
        let mut out = Vec::new();
        for (g, key) in keys.iter().enumerate() {
            for &s in &self.intervals() {
                let mut pts: Vec<(f64, f64)> = self
                    .rows
                    .iter()
                    .filter(|r| {
                        ((r[p] * DEG).round() as i64, (r[c] * DEG).round() as i64) == *key
                            && (r[dt] - s).abs() < 1e-9
                    })
                    .map(|r| (r[y], r[n]))
                    .collect();
                pts.sort_by(|a, b| a.1.total_cmp(&b.1));
                out.push((g, s, pts));
            }
        }
        out
    }
}

/// θ_i+1 at `dy` on a monotonic curve (linear interpolation), None outside it.
fn invert(curve: &[(f64, f64)], dy: f64) -> Option<f64> {
    curve.windows(2).find_map(|w| {
        let ((y0, t0), (y1, t1)) = (w[0], w[1]);
        let (lo, hi) = (y0.min(y1), y0.max(y1));
        (dy >= lo && dy <= hi && hi > lo).then(|| t0 + (t1 - t0) * (dy - y0) / (y1 - y0))
    })
}

fn monotonic(curve: &[(f64, f64)]) -> bool {
    let d: Vec<f64> = curve.windows(2).map(|w| w[1].0 - w[0].0).collect();
    d.iter().all(|x| *x > 0.0) || d.iter().all(|x| *x < 0.0)
}

/// The largest reversal of Δȳ along a curve: how far Δȳ runs back, and the
/// θ_i+1 span over which the same Δȳ recurs (deg).
fn fold(curve: &[(f64, f64)]) -> (f64, f64) {
    let sign = (curve[curve.len() - 1].0 - curve[0].0).signum();
    let (mut back, mut span) = (0.0f64, 0.0f64);
    for i in 0..curve.len() {
        for j in i + 1..curve.len() {
            let run = sign * (curve[i].0 - curve[j].0);
            if run > 0.0 {
                back = back.max(run);
                span = span.max((curve[j].1 - curve[i].1).abs() * DEG);
            }
        }
    }
    (back, span)
}

fn report_monotonicity(s: &Samples) {
    println!("## 1. Is Δȳ monotonic in θ_i+1 at fixed θ_i−1, θ_i, ΔT?\n");
    println!("| ΔT (s) | axes | non-monotonic (θ_i−1, θ_i) groups | largest reversal of Δȳ | θ_i+1 span of the fold (deg) |");
    println!("|---|---|---|---|---|");
    for (axes, dy) in [("velocity", "dy_bar_course"), ("body", "dy_bar")] {
        let curves = s.curves(dy);
        for &t in &s.intervals() {
            let at: Vec<&(usize, f64, Vec<(f64, f64)>)> =
                curves.iter().filter(|c| c.1 == t).collect();
            let bad: Vec<&&(usize, f64, Vec<(f64, f64)>)> =
                at.iter().filter(|c| !monotonic(&c.2)).collect();
            let (back, span) = bad
                .iter()
                .map(|c| fold(&c.2))
                .fold((0.0f64, 0.0f64), |a, b| (a.0.max(b.0), a.1.max(b.1)));
            println!(
                "| {t} | {axes} | {} / {} | {back:.3} | {span:.0} |",
                bad.len(),
                at.len()
            );
        }
    }
    println!();
}

fn report_floor(s: &Samples) {
    println!("## 2. The floor of one network for every ΔT\n");
    println!("| axes | samples with another ΔT at the same inputs | rms distance from the mean θ_i+1 over ΔT (deg) | max (deg) |");
    println!("|---|---|---|---|");
    for (axes, dy) in [("velocity", "dy_bar_course"), ("body", "dy_bar")] {
        let curves = s.curves(dy);
        let (mut sse, mut n, mut max, mut total) = (0.0, 0usize, 0.0f64, 0usize);
        for (g, t, curve) in &curves {
            for &(y, target) in curve {
                total += 1;
                let others: Vec<f64> = curves
                    .iter()
                    .filter(|c| c.0 == *g && c.1 != *t && monotonic(&c.2))
                    .filter_map(|c| invert(&c.2, y))
                    .collect();
                if others.is_empty() {
                    continue;
                }
                let mean = (others.iter().sum::<f64>() + target) / (others.len() + 1) as f64;
                let e = (target - mean) * DEG;
                sse += e * e;
                max = max.max(e.abs());
                n += 1;
            }
        }
        println!(
            "| {axes} | {n} / {total} | {:.2} | {max:.1} |",
            (sse / n.max(1) as f64).sqrt()
        );
    }
    println!();
}

struct Variant {
    name: String,
    inputs: Vec<&'static str>,
    per_interval: bool,
    settings: TrainSettings,
}

fn report_networks(s: &Samples, quick: bool) {
    println!("## 3. Networks (rms / max, deg; split by case, seed 1)\n");
    println!("| variant | ΔT (s) | train | validation | test | epochs |");
    println!("|---|---|---|---|---|---|");
    let eq40 = vec!["theta_root", "k_root", "dy_bar_course"];
    let body = vec!["theta_root", "k_root", "dy_bar"];
    let base = TrainSettings::default();
    let with = |hidden: Vec<usize>, restarts: usize| TrainSettings {
        hidden,
        restarts,
        ..base.clone()
    };
    let mut variants = vec![
        Variant {
            name: "one network, velocity axes, 10-10, 5 starts".into(),
            inputs: eq40.clone(),
            per_interval: false,
            settings: base.clone(),
        },
        Variant {
            name: "one network, body axes, 10-10, 5 starts".into(),
            inputs: body.clone(),
            per_interval: false,
            settings: base.clone(),
        },
        Variant {
            name: "per ΔT, velocity axes, 10-10, 5 starts".into(),
            inputs: eq40.clone(),
            per_interval: true,
            settings: base.clone(),
        },
        Variant {
            name: "per ΔT, body axes, 10-10, 5 starts".into(),
            inputs: body.clone(),
            per_interval: true,
            settings: base.clone(),
        },
    ];
    if !quick {
        for (hidden, restarts) in [
            (vec![5, 5], 5),
            (vec![15, 15], 5),
            (vec![20, 20], 5),
            (vec![10, 10], 1),
            (vec![10, 10], 20),
        ] {
            variants.push(Variant {
                name: format!(
                    "per ΔT, velocity axes, {}, {restarts} starts",
                    hidden
                        .iter()
                        .map(|h| h.to_string())
                        .collect::<Vec<_>>()
                        .join("-")
                ),
                inputs: eq40.clone(),
                per_interval: true,
                settings: with(hidden, restarts),
            });
        }
        variants.push(Variant {
            name: "one network, ΔT as a 4th input (not Eq. 40)".into(),
            inputs: vec!["theta_root", "k_root", "dy_bar_course", "interval"],
            per_interval: false,
            settings: base.clone(),
        });
        variants.push(Variant {
            name: "per ΔT, Δθ_prev as a 4th input (Eq. 39's Δθ, not Eq. 40)".into(),
            inputs: vec!["theta_root", "k_root", "dy_bar_course", "dtheta_prev"],
            per_interval: true,
            settings: base.clone(),
        });
    }
    for v in &variants {
        let intervals: Vec<Option<f64>> = if v.per_interval {
            s.intervals().into_iter().map(Some).collect()
        } else {
            vec![None]
        };
        for interval in intervals {
            let data = s.dataset(&v.inputs, interval);
            let (_, r) = train(&data, &v.settings).expect("training runs");
            println!(
                "| {} | {} | {:.2} / {:.1} | {:.2} / {:.1} | {:.2} / {:.1} | {} |",
                v.name,
                interval.map_or("all".into(), |t| t.to_string()),
                r.train.rms * DEG,
                r.train.max_abs * DEG,
                r.validation.rms * DEG,
                r.validation.max_abs * DEG,
                r.test.rms * DEG,
                r.test.max_abs * DEG,
                r.epochs
            );
        }
    }
}

fn main() {
    let mut args = std::env::args().skip(1);
    let dir = PathBuf::from(
        args.next()
            .unwrap_or_else(|| "docs/reproduction/data/navigation".into()),
    );
    let quick = args.next().as_deref() == Some("--quick");
    let (header, rows) = read_samples(&dir.join("samples.csv")).expect("a navigation data folder");
    let s = Samples { header, rows };
    println!("# Navigation error study: {}\n", dir.display());
    report_monotonicity(&s);
    report_floor(&s);
    report_networks(&s, quick);
}
