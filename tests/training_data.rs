//! Training-data generation (`biofish::training::generate`): resumable, refuses
//! mixed settings, and the reduced samples obey the symmetry and kinematics of
//! the runs.

use std::path::{Path, PathBuf};

use biofish::training::{
    case_path, generate, read_samples, AccelerationGrid, AccelerationSettings, Experiment,
    NavigationGrid, NavigationSettings, TrainingError,
};

fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("biofish-training-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

/// A 2³ grid at a coarse step: eight short cases.
fn small_grid() -> NavigationGrid {
    NavigationGrid::new(NavigationSettings {
        dt: 0.04,
        angles_deg: vec![-20.0, 20.0],
        sample_intervals: vec![0.5, 1.5],
        ..NavigationSettings::default()
    })
    .unwrap()
}

fn files(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut out = vec![];
    for sub in ["", "cases"] {
        let mut names: Vec<_> = std::fs::read_dir(dir.join(sub))
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.is_file())
            .collect();
        names.sort();
        for p in names {
            out.push((
                p.file_name().unwrap().to_string_lossy().into_owned(),
                std::fs::read(&p).unwrap(),
            ));
        }
    }
    out
}

#[test]
fn a_resumed_generation_equals_an_uninterrupted_one() {
    let grid = small_grid();
    let (a, b) = (tmp("whole"), tmp("resumed"));
    let g = generate(&grid, &a, 2, &|_, _| {}).unwrap();
    assert_eq!((g.cases, g.computed), (8, 8));
    // An interrupted run: three cases finished, one left as a stray temporary file.
    generate(&grid, &b, 1, &|_, _| {}).unwrap();
    for i in [0, 4, 5, 6, 7] {
        std::fs::remove_file(case_path(&b, i)).unwrap();
    }
    std::fs::remove_file(b.join("samples.csv")).unwrap();
    std::fs::write(b.join("cases/0004.tmp999"), "{\"case\": 4, \"trunc").unwrap();
    std::fs::remove_file(b.join("cases/0004.tmp999")).unwrap();
    let g = generate(&grid, &b, 1, &|_, _| {}).unwrap();
    assert_eq!((g.cases, g.computed), (8, 5));
    assert_eq!(files(&a), files(&b));
    // Nothing left to do.
    assert_eq!(generate(&grid, &b, 1, &|_, _| {}).unwrap().computed, 0);
    for d in [a, b] {
        std::fs::remove_dir_all(d).unwrap();
    }
}

#[test]
fn a_changed_setting_is_refused_and_named() {
    let dir = tmp("changed");
    let grid = NavigationGrid::new(NavigationSettings {
        dt: 0.05,
        angles_deg: vec![0.0],
        sample_intervals: vec![0.5],
        ..NavigationSettings::default()
    })
    .unwrap();
    generate(&grid, &dir, 1, &|_, _| {}).unwrap();
    let other = NavigationGrid::new(NavigationSettings {
        dt: 0.04,
        ..grid.settings.clone()
    })
    .unwrap();
    let e = generate(&other, &dir, 1, &|_, _| {}).unwrap_err();
    assert!(matches!(e, TrainingError::SettingsChanged { .. }), "{e}");
    let text = e.to_string();
    assert!(text.contains("dt: 0.05 → 0.04"), "{text}");
    // And an acceleration grid is not mixed into a navigation folder.
    let acc = AccelerationGrid::new(AccelerationSettings {
        dt: 0.05,
        ..AccelerationSettings::default()
    })
    .unwrap();
    let e = generate(&acc, &dir, 1, &|_, _| {}).unwrap_err();
    assert!(
        e.to_string().contains("navigation cases, not acceleration"),
        "{e}"
    );
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn navigation_samples_are_mirror_symmetric_and_straight_runs_go_straight() {
    let grid = NavigationGrid::new(NavigationSettings {
        dt: 0.04,
        angles_deg: vec![-40.0, 0.0, 40.0],
        sample_intervals: vec![0.5, 1.5],
        ..NavigationSettings::default()
    })
    .unwrap();
    let dir = tmp("symmetry");
    generate(&grid, &dir, 2, &|_, _| {}).unwrap();
    let (h, rows) = read_samples(&dir.join("samples.csv")).unwrap();
    assert_eq!(rows.len(), 27 * 2);
    let c = |n: &str| h.iter().position(|x| x == n).unwrap();
    // Case k and case 26 − k have every angle mirrored: the same speeds and
    // Δx̄, and Δȳ, Δθ, K_root with the sign flipped (the vehicle and its
    // panelling are symmetric about the body axis).
    for a in &rows {
        let b = rows
            .iter()
            .find(|b| b[c("case")] == 26.0 - a[c("case")] && b[c("interval")] == a[c("interval")])
            .unwrap();
        for n in ["speed", "dx_bar", "dx_bar_course"] {
            assert!(
                (a[c(n)] - b[c(n)]).abs() < 1e-7,
                "{n}: {} vs {}",
                a[c(n)],
                b[c(n)]
            );
        }
        for n in [
            "dy_bar",
            "dy_bar_course",
            "dtheta",
            "k_root",
            "theta_root_next",
        ] {
            assert!(
                (a[c(n)] + b[c(n)]).abs() < 1e-7,
                "{n}: {} vs {}",
                a[c(n)],
                b[c(n)]
            );
        }
    }
    // The straight case (13: 0, 0, 0) glides on: Δȳ = 0, and Δx̄ = 1 to the
    // speed the glide loses (a few per cent over 1.5 s without friction).
    let straight: Vec<_> = rows.iter().filter(|r| r[c("case")] == 13.0).collect();
    for r in straight {
        assert!(r[c("dy_bar")].abs() < 1e-9 && r[c("dtheta")].abs() < 1e-9);
        assert!((r[c("dx_bar")] - 1.0).abs() < 0.05, "{}", r[c("dx_bar")]);
        assert_eq!(r[c("k_root")], 0.0);
    }
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn a_c_start_adds_speed_and_less_so_when_faster() {
    let grid = AccelerationGrid::new(AccelerationSettings {
        dt: 0.04,
        theta_max_deg: vec![60.0],
        initial_speeds: vec![0.3, 1.2],
        coast: 1.0,
        ..AccelerationSettings::default()
    })
    .unwrap();
    assert_eq!(grid.n_cases(), 2);
    let (slow, fast) = (grid.run_case(0), grid.run_case(1));
    assert!(slow.error.is_none() && fast.error.is_none());
    // The seed's Fig. 13: for the same θmax the speed change falls with V.
    assert!(
        slow.delta_v > 0.5 && fast.delta_v > 0.0,
        "{} {}",
        slow.delta_v,
        fast.delta_v
    );
    assert!(fast.delta_v < slow.delta_v);
}
