//! Levenberg–Marquardt training of a tanh, …, tanh, linear network in MATLAB's
//! conventions, with `trainlm`'s schedule:
//!
//! ```text
//! per epoch: J = ∂r/∂w by backpropagation (r = network output − target, both
//!            mapped to [−1, 1] by mapminmax), g = Jᵀr
//!   repeat:  solve (JᵀJ + μ I) Δw = −g (Cholesky); if mse(w + Δw) < mse(w):
//!            accept, μ ← μ·μ_dec, next epoch; else μ ← μ·μ_inc; give up past μ_max
//!   stop:    `max_fail` validation increases in a row (the best validation
//!            weights are returned), μ > μ_max, ‖g‖ < min_grad, or max_epochs
//! ```
//!
//! with μ = 1e-3, μ_dec = 0.1, μ_inc = 10, μ_max = 1e10, max_fail = 6, as
//! `trainlm`'s defaults. Weights start from the Nguyen–Widrow rule (`initnw`)
//! drawn from a seeded generator, and the samples are split into train,
//! validation and test sets by the same generator (by group when the data has
//! groups, so correlated samples of one simulated case stay in one set): the
//! same data and settings give the same network, bit for bit.
//!
//! ## Reference
//! M. T. Hagan, M. B. Menhaj, "Training feedforward networks with the Marquardt
//! algorithm", IEEE Trans. Neural Networks 5(6), 1994; MathWorks, Deep Learning
//! Toolbox: `trainlm`, `initnw`, `dividerand`, `mapminmax`.

use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

use super::TrainingError;
use crate::check;
use crate::control::{Activation, Layer, Mlp};

/// Samples to fit: `inputs[k]` → `targets[k]`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Dataset {
    /// Input vectors, one per sample.
    pub inputs: Vec<Vec<f64>>,
    /// Target vectors, one per sample.
    pub targets: Vec<Vec<f64>>,
    /// Samples with the same group go to the same split (empty: one group each).
    pub groups: Vec<usize>,
    /// Names of the inputs.
    pub input_names: Vec<String>,
    /// Names of the outputs.
    pub output_names: Vec<String>,
}

/// Training settings (written beside a trained network).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TrainSettings {
    /// Neurons of each tanh layer.
    pub hidden: Vec<usize>,
    /// Seed of the split and of the initial weights.
    pub seed: u64,
    /// Independent starts (seeds `seed`, `seed + 1`, …); the best validation error wins.
    pub restarts: usize,
    /// Fraction of the groups for training.
    pub train_fraction: f64,
    /// Fraction of the groups for validation (the rest is the test set).
    pub validation_fraction: f64,
    /// Epoch limit.
    pub max_epochs: usize,
    /// Initial μ.
    pub mu: f64,
    /// μ factor after a successful step.
    pub mu_dec: f64,
    /// μ factor after a failed step.
    pub mu_inc: f64,
    /// Stop once μ exceeds this.
    pub mu_max: f64,
    /// Stop after this many validation increases in a row.
    pub max_fail: usize,
    /// Stop once ‖Jᵀr‖ falls below this.
    pub min_grad: f64,
}

impl Default for TrainSettings {
    fn default() -> Self {
        Self {
            hidden: vec![10, 10],
            seed: 1,
            restarts: 5,
            train_fraction: 0.70,
            validation_fraction: 0.15,
            max_epochs: 1000,
            mu: 1e-3,
            mu_dec: 0.1,
            mu_inc: 10.0,
            mu_max: 1e10,
            max_fail: 6,
            min_grad: 1e-7,
        }
    }
}

/// Which set a sample belongs to.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Split {
    /// Fitted.
    Train,
    /// Watched for the early stop.
    Validation,
    /// Held out.
    Test,
}

/// Errors of a network on one set, in the targets' units.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct SetError {
    /// Samples in the set.
    pub samples: usize,
    /// Root-mean-square error over every output of every sample.
    pub rms: f64,
    /// Largest absolute error.
    pub max_abs: f64,
}

/// What a training did.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TrainReport {
    /// Epochs of the chosen start.
    pub epochs: usize,
    /// Why the chosen start stopped.
    pub stop: String,
    /// The start chosen (0-based).
    pub start: usize,
    /// Errors on the training set.
    pub train: SetError,
    /// Errors on the validation set.
    pub validation: SetError,
    /// Errors on the test set.
    pub test: SetError,
    /// The set of each sample.
    pub split: Vec<Split>,
    /// Training and validation mse (mapped units) and μ per epoch of the chosen start.
    pub history: Vec<[f64; 3]>,
}

/// A seeded generator (SplitMix64).
struct Rng(u64);

impl Rng {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [−1, 1).
    fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next_u64() % n as u64) as usize
    }
}

/// The split of `n` samples with `groups` (empty: one group each).
pub fn split(n: usize, groups: &[usize], s: &TrainSettings) -> Vec<Split> {
    let group = |k: usize| if groups.is_empty() { k } else { groups[k] };
    let mut ids: Vec<usize> = (0..n).map(group).collect();
    ids.sort_unstable();
    ids.dedup();
    let mut rng = Rng(s.seed ^ 0x5EED_5917);
    for i in (1..ids.len()).rev() {
        ids.swap(i, rng.below(i + 1));
    }
    let g = ids.len();
    let n_train = ((s.train_fraction * g as f64).round() as usize).clamp(1, g);
    let n_val = ((s.validation_fraction * g as f64).round() as usize).min(g - n_train);
    let set_of = |id: usize| {
        let pos = ids.iter().position(|&x| x == id).unwrap_or(0);
        if pos < n_train {
            Split::Train
        } else if pos < n_train + n_val {
            Split::Validation
        } else {
            Split::Test
        }
    };
    (0..n).map(|k| set_of(group(k))).collect()
}

/// Layer sizes and the flat weight vector: each layer's W (row-major), then b.
struct Net {
    sizes: Vec<usize>,
}

impl Net {
    fn n_params(&self) -> usize {
        self.sizes.windows(2).map(|w| w[1] * (w[0] + 1)).sum()
    }

    /// Activations of every layer for input `x` (mapped), `acts[0] = x`.
    fn forward(&self, w: &[f64], x: &[f64], acts: &mut Vec<Vec<f64>>) {
        acts.clear();
        acts.push(x.to_vec());
        let mut off = 0;
        let last = self.sizes.len() - 2;
        for (l, pair) in self.sizes.windows(2).enumerate() {
            let (n_in, n_out) = (pair[0], pair[1]);
            let a = &acts[l];
            let out: Vec<f64> = (0..n_out)
                .map(|i| {
                    let row = &w[off + i * n_in..off + (i + 1) * n_in];
                    let z = row.iter().zip(a).map(|(w, a)| w * a).sum::<f64>()
                        + w[off + n_out * n_in + i];
                    if l == last {
                        z
                    } else {
                        z.tanh()
                    }
                })
                .collect();
            off += n_out * (n_in + 1);
            acts.push(out);
        }
    }

    /// Adds sample (x, t)'s contribution to JᵀJ, Jᵀr and Σr².
    fn accumulate(
        &self,
        w: &[f64],
        x: &[f64],
        t: &[f64],
        jtj: &mut DMatrix<f64>,
        jtr: &mut DVector<f64>,
        acts: &mut Vec<Vec<f64>>,
        row: &mut DVector<f64>,
    ) -> f64 {
        self.forward(w, x, acts);
        let layers = self.sizes.len() - 1;
        let y = &acts[layers];
        let mut sse = 0.0;
        for k in 0..y.len() {
            let r = y[k] - t[k];
            sse += r * r;
            // Backpropagate the unit output k.
            let mut delta: Vec<f64> = (0..y.len()).map(|i| f64::from(u8::from(i == k))).collect();
            let mut off = self.n_params();
            for l in (0..layers).rev() {
                let (n_in, n_out) = (self.sizes[l], self.sizes[l + 1]);
                off -= n_out * (n_in + 1);
                let a = &acts[l];
                for i in 0..n_out {
                    for j in 0..n_in {
                        row[off + i * n_in + j] = delta[i] * a[j];
                    }
                    row[off + n_out * n_in + i] = delta[i];
                }
                if l > 0 {
                    delta = (0..n_in)
                        .map(|j| {
                            let s: f64 = (0..n_out).map(|i| w[off + i * n_in + j] * delta[i]).sum();
                            s * (1.0 - a[j] * a[j])
                        })
                        .collect();
                }
            }
            jtj.syger(1.0, row, row, 1.0);
            jtr.axpy(r, row, 1.0);
        }
        sse
    }

    /// Nguyen–Widrow initial weights (MATLAB `initnw`) for the tanh layers,
    /// uniform in [−1, 1] for the linear one.
    fn initial(&self, rng: &mut Rng) -> Vec<f64> {
        let mut w = Vec::with_capacity(self.n_params());
        let last = self.sizes.len() - 2;
        for (l, pair) in self.sizes.windows(2).enumerate() {
            let (n_in, n_out) = (pair[0], pair[1]);
            if l == last {
                w.extend((0..n_out * (n_in + 1)).map(|_| rng.uniform()));
                continue;
            }
            let beta = 0.7 * (n_out as f64).powf(1.0 / n_in as f64);
            let mut rows = Vec::new();
            for _ in 0..n_out {
                let r: Vec<f64> = (0..n_in).map(|_| rng.uniform()).collect();
                let norm = r.iter().map(|v| v * v).sum::<f64>().sqrt().max(1e-12);
                rows.extend(r.iter().map(|v| beta * v / norm));
            }
            w.extend(rows);
            w.extend((0..n_out).map(|i| {
                let spread = if n_out > 1 {
                    2.0 * i as f64 / (n_out - 1) as f64 - 1.0
                } else {
                    0.0
                };
                beta * spread * rng.uniform().signum()
            }));
        }
        w
    }
}

/// mapminmax ranges of the columns of `rows` (a constant column gets ±1 about its value).
fn ranges(rows: &[Vec<f64>]) -> (Vec<f64>, Vec<f64>) {
    let n = rows[0].len();
    let mut lo = vec![f64::INFINITY; n];
    let mut hi = vec![f64::NEG_INFINITY; n];
    for r in rows {
        for j in 0..n {
            lo[j] = lo[j].min(r[j]);
            hi[j] = hi[j].max(r[j]);
        }
    }
    for j in 0..n {
        if hi[j] <= lo[j] {
            (lo[j], hi[j]) = (lo[j] - 1.0, hi[j] + 1.0);
        }
    }
    (lo, hi)
}

fn map(x: &[f64], lo: &[f64], hi: &[f64]) -> Vec<f64> {
    x.iter()
        .zip(lo.iter().zip(hi))
        .map(|(x, (lo, hi))| 2.0 * (x - lo) / (hi - lo) - 1.0)
        .collect()
}

/// The errors of `net` on the samples of `set`.
pub fn set_error(net: &Mlp, data: &Dataset, splits: &[Split], set: Split) -> SetError {
    let (mut n, mut sse, mut max, mut count) = (0, 0.0, 0.0f64, 0);
    for (k, x) in data.inputs.iter().enumerate() {
        if splits[k] != set {
            continue;
        }
        n += 1;
        let Ok(y) = net.eval(x) else { continue };
        for (y, t) in y.iter().zip(&data.targets[k]) {
            sse += (y - t) * (y - t);
            max = max.max((y - t).abs());
            count += 1;
        }
    }
    SetError {
        samples: n,
        rms: if count > 0 {
            (sse / count as f64).sqrt()
        } else {
            0.0
        },
        max_abs: max,
    }
}

fn check_settings(data: &Dataset, s: &TrainSettings) -> Result<(), TrainingError> {
    let n = data.inputs.len();
    check::ensure(n >= 3, "samples", n, "at least 3")?;
    check::ensure(
        data.targets.len() == n,
        "targets",
        data.targets.len(),
        format!("one per input ({n})"),
    )?;
    check::ensure(
        data.groups.is_empty() || data.groups.len() == n,
        "groups",
        data.groups.len(),
        format!("none or one per input ({n})"),
    )?;
    let (ni, no) = (data.inputs[0].len(), data.targets[0].len());
    check::ensure(
        ni > 0 && no > 0,
        "inputs",
        ni,
        "at least one input and one output",
    )?;
    for (k, (x, t)) in data.inputs.iter().zip(&data.targets).enumerate() {
        check::ensure(
            x.len() == ni && t.len() == no,
            format!("sample {}", k + 1),
            x.len(),
            format!("{ni} inputs and {no} outputs"),
        )?;
        check::all_finite(format!("sample {}", k + 1), x.iter().chain(t))?;
    }
    check::ensure(
        s.hidden.iter().all(|&h| h > 0),
        "hidden",
        format!("{:?}", s.hidden),
        "every layer > 0 neurons",
    )?;
    check::between("train_fraction", s.train_fraction, 0.0, 1.0)?;
    check::in_range(
        "validation_fraction",
        s.validation_fraction,
        0.0,
        1.0 - s.train_fraction,
    )?;
    check::positive("mu", s.mu)?;
    check::ensure(
        s.mu_dec > 0.0 && s.mu_dec < 1.0,
        "mu_dec",
        s.mu_dec,
        "must lie in (0, 1)",
    )?;
    check::ensure(s.mu_inc > 1.0, "mu_inc", s.mu_inc, "must be > 1")?;
    check::ensure(s.restarts > 0, "restarts", s.restarts, "at least 1")?;
    Ok(())
}

/// Trains a network on `data` (see the module docs) and returns it with its report.
pub fn train(data: &Dataset, s: &TrainSettings) -> Result<(Mlp, TrainReport), TrainingError> {
    check_settings(data, s)?;
    let splits = split(data.inputs.len(), &data.groups, s);
    let (in_lo, in_hi) = ranges(&data.inputs);
    let (out_lo, out_hi) = ranges(&data.targets);
    let xs: Vec<Vec<f64>> = data.inputs.iter().map(|x| map(x, &in_lo, &in_hi)).collect();
    let ts: Vec<Vec<f64>> = data
        .targets
        .iter()
        .map(|t| map(t, &out_lo, &out_hi))
        .collect();
    let mut sizes = vec![xs[0].len()];
    sizes.extend(&s.hidden);
    sizes.push(ts[0].len());
    let net = Net { sizes };
    let mut best: Option<(f64, Vec<f64>, usize, String, Vec<[f64; 3]>, usize)> = None;
    for start in 0..s.restarts {
        let mut rng = Rng(s.seed.wrapping_add(start as u64));
        let w0 = net.initial(&mut rng);
        let (w, epochs, stop, history, vperf) = fit(&net, w0, &xs, &ts, &splits, s);
        if best.as_ref().is_none_or(|b| vperf < b.0) {
            best = Some((vperf, w, epochs, stop, history, start));
        }
    }
    let (_, w, epochs, stop, history, start) = best.expect("at least one start");
    let mlp = to_mlp(&net, &w, (in_lo, in_hi), (out_lo, out_hi), data);
    let report = TrainReport {
        epochs,
        stop,
        start,
        train: set_error(&mlp, data, &splits, Split::Train),
        validation: set_error(&mlp, data, &splits, Split::Validation),
        test: set_error(&mlp, data, &splits, Split::Test),
        split: splits,
        history,
    };
    Ok((mlp, report))
}

/// Mean squared error over the samples of `set` (mapped units), or over the
/// training set when `set` has none.
fn mse(
    net: &Net,
    w: &[f64],
    xs: &[Vec<f64>],
    ts: &[Vec<f64>],
    splits: &[Split],
    set: Split,
) -> f64 {
    let mut acts = Vec::new();
    let (mut sse, mut n) = (0.0, 0usize);
    for (k, x) in xs.iter().enumerate() {
        if splits[k] != set {
            continue;
        }
        net.forward(w, x, &mut acts);
        let y = acts.last().expect("an output layer");
        sse += y
            .iter()
            .zip(&ts[k])
            .map(|(y, t)| (y - t) * (y - t))
            .sum::<f64>();
        n += y.len();
    }
    if n == 0 {
        f64::NAN
    } else {
        sse / n as f64
    }
}

/// One start of trainlm: (weights, epochs, why it stopped, history, validation mse).
fn fit(
    net: &Net,
    mut w: Vec<f64>,
    xs: &[Vec<f64>],
    ts: &[Vec<f64>],
    splits: &[Split],
    s: &TrainSettings,
) -> (Vec<f64>, usize, String, Vec<[f64; 3]>, f64) {
    let p = net.n_params();
    let has_val = splits.contains(&Split::Validation);
    let val = |w: &[f64]| {
        if has_val {
            mse(net, w, xs, ts, splits, Split::Validation)
        } else {
            mse(net, w, xs, ts, splits, Split::Train)
        }
    };
    let mut mu = s.mu;
    let mut best_w = w.clone();
    let mut best_v = val(&w);
    let mut fails = 0;
    let mut history = Vec::new();
    let mut acts = Vec::new();
    let mut row = DVector::zeros(p);
    let mut stop = format!("max_epochs ({})", s.max_epochs);
    let mut epochs = 0;
    for epoch in 0..s.max_epochs {
        let mut jtj = DMatrix::zeros(p, p);
        let mut jtr = DVector::zeros(p);
        let mut sse = 0.0;
        let mut count = 0;
        for (k, x) in xs.iter().enumerate() {
            if splits[k] == Split::Train {
                sse += net.accumulate(&w, x, &ts[k], &mut jtj, &mut jtr, &mut acts, &mut row);
                count += ts[k].len();
            }
        }
        let perf = sse / count as f64;
        if jtr.norm() < s.min_grad {
            stop = format!("gradient below min_grad ({})", s.min_grad);
            break;
        }
        let mut accepted = false;
        while mu <= s.mu_max {
            let mut a = jtj.clone();
            for i in 0..p {
                a[(i, i)] += mu;
            }
            if let Some(chol) = a.cholesky() {
                let dw = chol.solve(&(-&jtr));
                let trial: Vec<f64> = w.iter().zip(dw.iter()).map(|(w, d)| w + d).collect();
                let perf2 = mse(net, &trial, xs, ts, splits, Split::Train);
                if perf2 < perf {
                    w = trial;
                    mu = (mu * s.mu_dec).max(1e-20);
                    accepted = true;
                    break;
                }
            }
            mu *= s.mu_inc;
        }
        epochs = epoch + 1;
        let v = val(&w);
        history.push([mse(net, &w, xs, ts, splits, Split::Train), v, mu]);
        if !accepted {
            stop = format!("mu above mu_max ({:e})", s.mu_max);
            break;
        }
        if v < best_v {
            best_v = v;
            best_w = w.clone();
            fails = 0;
        } else if v > best_v {
            fails += 1;
            if fails >= s.max_fail {
                stop = format!("{} validation failures", s.max_fail);
                break;
            }
        }
    }
    // Without a validation set the last weights are the best training weights.
    if !has_val {
        best_w = w;
    }
    (best_w, epochs, stop, history, best_v)
}

fn to_mlp(
    net: &Net,
    w: &[f64],
    input: (Vec<f64>, Vec<f64>),
    output: (Vec<f64>, Vec<f64>),
    data: &Dataset,
) -> Mlp {
    let mut layers = Vec::new();
    let mut off = 0;
    let last = net.sizes.len() - 2;
    for (l, pair) in net.sizes.windows(2).enumerate() {
        let (n_in, n_out) = (pair[0], pair[1]);
        let weights = (0..n_out)
            .map(|i| w[off + i * n_in..off + (i + 1) * n_in].to_vec())
            .collect();
        let biases = w[off + n_out * n_in..off + n_out * (n_in + 1)].to_vec();
        off += n_out * (n_in + 1);
        layers.push(Layer {
            activation: if l == last {
                Activation::Linear
            } else {
                Activation::Tanh
            },
            weights,
            biases,
        });
    }
    Mlp {
        format: crate::control::MLP_FORMAT.into(),
        description: String::new(),
        inputs: data.input_names.clone(),
        outputs: data.output_names.clone(),
        input_min: input.0,
        input_max: input.1,
        output_min: output.0,
        output_max: output.1,
        layers,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The analytic Jacobian against central differences of the network output.
    #[test]
    fn backpropagation_matches_finite_differences() {
        let net = Net {
            sizes: vec![2, 3, 2, 1],
        };
        let mut rng = Rng(7);
        let w: Vec<f64> = (0..net.n_params()).map(|_| rng.uniform()).collect();
        let (x, t) = (vec![0.3, -0.7], vec![0.2]);
        let p = net.n_params();
        let (mut jtj, mut jtr, mut row) =
            (DMatrix::zeros(p, p), DVector::zeros(p), DVector::zeros(p));
        let mut acts = Vec::new();
        net.accumulate(&w, &x, &t, &mut jtj, &mut jtr, &mut acts, &mut row);
        for i in 0..p {
            let h = 1e-6;
            let mut wp = w.clone();
            let mut wm = w.clone();
            wp[i] += h;
            wm[i] -= h;
            net.forward(&wp, &x, &mut acts);
            let yp = acts.last().unwrap()[0];
            net.forward(&wm, &x, &mut acts);
            let ym = acts.last().unwrap()[0];
            let fd = (yp - ym) / (2.0 * h);
            assert!((row[i] - fd).abs() < 1e-8, "param {i}: {} vs {fd}", row[i]);
        }
    }

    #[test]
    fn split_keeps_groups_together_and_is_seeded() {
        let groups: Vec<usize> = (0..100).map(|k| k / 5).collect();
        let s = TrainSettings::default();
        let a = split(100, &groups, &s);
        assert_eq!(a, split(100, &groups, &s));
        for g in 0..20 {
            assert!(a[g * 5..g * 5 + 5].iter().all(|x| *x == a[g * 5]));
        }
        let n_train = a.iter().filter(|x| **x == Split::Train).count();
        assert_eq!(n_train, 70);
        let other = split(100, &groups, &TrainSettings { seed: 2, ..s });
        assert_ne!(a, other);
    }
}
