//! Which acceleration grid and network the seed's "less than 0.1 %" needs
//! (docs/training.md quotes the table): trains θmax = h(ΔV, V) on sub-grids of
//! a data folder (every k-th θmax level, every k-th starting speed) with
//! several hidden sizes, each with the shipped training settings otherwise,
//! and prints the errors in % of the 60° θmax range.
//!
//! ```sh
//! cargo run --release --example acceleration_grid_study -- DATA_DIR [HIDDEN ...]
//! ```
//!
//! HIDDEN: sizes such as `5,5` (default: 3,3 5,5 8,8 10,10). The choice among
//! them is by the validation error; the test error is reported, never used.

use std::path::PathBuf;

use biofish::training::{dataset, shipped_settings, train, Dataset, Law, TrainSettings};

/// The sorted distinct values of `v`.
fn levels(mut v: Vec<f64>) -> Vec<f64> {
    v.sort_by(f64::total_cmp);
    v.dedup();
    v
}

/// The samples of `data` on every `kt`-th θmax level and every `kv`-th speed
/// (both ends kept: `None` when a step does not divide the grid).
fn subgrid(data: &Dataset, kt: usize, kv: usize) -> Option<Dataset> {
    let thetas = levels(data.targets.iter().map(|t| t[0]).collect());
    let speeds = levels(data.inputs.iter().map(|x| x[1]).collect());
    if (thetas.len() - 1) % kt != 0 || (speeds.len() - 1) % kv != 0 {
        return None;
    }
    let on = |grid: &[f64], value: f64, k: usize| {
        grid.iter()
            .position(|&a| a == value)
            .is_some_and(|i| i % k == 0)
    };
    let ks: Vec<usize> = (0..data.inputs.len())
        .filter(|&k| on(&thetas, data.targets[k][0], kt) && on(&speeds, data.inputs[k][1], kv))
        .collect();
    Some(Dataset {
        inputs: ks.iter().map(|&k| data.inputs[k].clone()).collect(),
        targets: ks.iter().map(|&k| data.targets[k].clone()).collect(),
        groups: ks.iter().map(|&k| data.groups[k]).collect(),
        input_names: data.input_names.clone(),
        output_names: data.output_names.clone(),
    })
}

fn main() {
    let mut args = std::env::args().skip(1);
    let dir = PathBuf::from(args.next().expect("a data folder"));
    let mut hidden: Vec<Vec<usize>> = args
        .map(|a| a.split(',').map(|n| n.parse().expect("a size")).collect())
        .collect();
    if hidden.is_empty() {
        hidden = vec![vec![3, 3], vec![5, 5], vec![8, 8], vec![10, 10]];
    }
    let data = dataset(Law::Acceleration, &dir).expect("acceleration data");
    let pct = |rad: f64| 100.0 * rad.to_degrees() / 60.0;
    println!("| θmax levels | speeds | cases | hidden | train rms % | validation rms % | test rms % | test max % | epochs |");
    println!("|---|---|---|---|---|---|---|---|---|");
    for (kt, kv) in [(2, 5), (2, 3), (2, 1), (1, 5), (1, 3), (1, 1)] {
        let Some(sub) = subgrid(&data, kt, kv) else {
            continue;
        };
        let n_theta = levels(sub.targets.iter().map(|t| t[0]).collect()).len();
        for h in &hidden {
            let s = TrainSettings {
                hidden: h.clone(),
                ..shipped_settings(Law::Acceleration)
            };
            let (_, r) = train(&sub, &s).expect("training");
            println!(
                "| {n_theta} | {} | {} | {:?} | {:.3} | {:.3} | {:.3} | {:.3} | {} |",
                sub.inputs.len() / n_theta,
                sub.inputs.len(),
                h,
                pct(r.train.rms),
                pct(r.validation.rms),
                pct(r.test.rms),
                pct(r.test.max_abs),
                r.epochs
            );
        }
    }
}
