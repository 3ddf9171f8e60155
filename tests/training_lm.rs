//! Levenberg–Marquardt training (`biofish::training::train`): it fits a known
//! function, follows trainlm's μ schedule, stops early on validation and is
//! deterministic.

use biofish::training::{train, Dataset, Split, TrainSettings};

/// y = sin(2 x1) x2 + 0.5 x1 on a 15 × 15 grid of [−1, 1]².
fn known() -> Dataset {
    let mut d = Dataset {
        input_names: vec!["x1".into(), "x2".into()],
        output_names: vec!["y".into()],
        ..Dataset::default()
    };
    for i in 0..15 {
        for j in 0..15 {
            let (x1, x2) = (-1.0 + i as f64 / 7.0, -1.0 + j as f64 / 7.0);
            d.inputs.push(vec![x1, x2]);
            d.targets.push(vec![(2.0 * x1).sin() * x2 + 0.5 * x1]);
        }
    }
    d
}

fn settings() -> TrainSettings {
    TrainSettings {
        hidden: vec![6, 6],
        restarts: 2,
        ..TrainSettings::default()
    }
}

#[test]
fn training_fits_a_known_function_on_held_out_points() {
    let data = known();
    let (net, report) = train(&data, &settings()).unwrap();
    // The target spans about ±1.4; an untrained (or constant) fit errs by its rms 0.6.
    let mean = data.targets.iter().map(|t| t[0]).sum::<f64>() / 225.0;
    let spread = (data
        .targets
        .iter()
        .map(|t| (t[0] - mean).powi(2))
        .sum::<f64>()
        / 225.0)
        .sqrt();
    assert!(spread > 0.5, "{spread}");
    // 6-6 tanh units fit this smooth function to a small fraction of its spread,
    // on the test points it never saw.
    assert!(report.test.rms < 0.02 * spread, "{report:?}");
    assert!(report.test.samples > 20 && report.validation.samples > 20);
    // The training mse fell from the first epoch to the last.
    let (first, last) = (report.history[0][0], report.history.last().unwrap()[0]);
    assert!(last < 1e-2 * first, "{first} → {last}");
    // The network evaluates as the report says (same numbers through Mlp::eval).
    let k = report.split.iter().position(|s| *s == Split::Test).unwrap();
    let y = net.eval(&data.inputs[k]).unwrap()[0];
    assert!((y - data.targets[k][0]).abs() <= report.test.max_abs + 1e-15);
}

#[test]
fn mu_follows_the_trainlm_schedule() {
    let (_, report) = train(&known(), &settings()).unwrap();
    // μ starts at 1e-3 and only ever moves by factors of 10: log10 μ is an integer.
    for h in &report.history {
        let e = h[2].log10();
        assert!((e - e.round()).abs() < 1e-9, "μ = {}", h[2]);
    }
    // It ended for one of trainlm's reasons.
    let s = &report.stop;
    assert!(
        s.contains("validation failures")
            || s.contains("mu above")
            || s.contains("gradient")
            || s.contains("max_epochs"),
        "{s}"
    );
}

#[test]
fn validation_failures_stop_the_training_at_the_best_validation_weights() {
    // Noisy targets and a large network: it overfits, so validation fails.
    let mut data = known();
    for (k, t) in data.targets.iter_mut().enumerate() {
        t[0] += 0.3 * ((k * 7919 % 101) as f64 / 50.0 - 1.0);
    }
    let s = TrainSettings {
        hidden: vec![20, 20],
        restarts: 1,
        ..TrainSettings::default()
    };
    let (_, report) = train(&data, &s).unwrap();
    assert_eq!(report.stop, "6 validation failures", "{report:?}");
    // The returned weights are those of the best validation epoch: six epochs
    // before the end, the validation mse was at its minimum.
    let v: Vec<f64> = report.history.iter().map(|h| h[1]).collect();
    let best = v.iter().cloned().fold(f64::INFINITY, f64::min);
    assert_eq!(v[v.len() - 7], best, "{v:?}");
}

#[test]
fn training_is_deterministic() {
    let (a, ra) = train(&known(), &settings()).unwrap();
    let (b, rb) = train(&known(), &settings()).unwrap();
    assert_eq!(a, b);
    assert_eq!(ra, rb);
    let (c, _) = train(
        &known(),
        &TrainSettings {
            seed: 9,
            ..settings()
        },
    )
    .unwrap();
    assert_ne!(a, c);
}

#[test]
fn bad_settings_are_named() {
    let e = train(
        &known(),
        &TrainSettings {
            hidden: vec![0],
            ..settings()
        },
    )
    .unwrap_err();
    assert!(e.to_string().contains("hidden"), "{e}");
    let mut d = known();
    d.targets[3] = vec![f64::NAN];
    let e = train(&d, &settings()).unwrap_err();
    assert!(e.to_string().contains("sample 4"), "{e}");
}
