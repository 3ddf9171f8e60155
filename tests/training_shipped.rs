//! The shipped networks (`lua/ann/`): each reproduces the errors its training
//! record states on the committed samples (docs/reproduction/data/), retraining
//! with the recorded settings (`shipped_settings`, what `biofish reproduce`
//! uses) gives them back bit for bit, and the navigation law steers a path it
//! was not tuned on to its last waypoint.

use std::path::{Path, PathBuf};

use biofish::control::Mlp;
use biofish::mission::{run_mission, RunOptions};
use biofish::scripting::{MissionSource, ModuleRoot, Pilot};
use biofish::training::{
    dataset, navigation_dataset, set_error, shipped_settings, train, train_navigation_networks,
    Dataset, Law, NavigationSettings, Split, TrainingRecord,
};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn load(file: &str) -> (Mlp, TrainingRecord) {
    let dir = root().join("lua/ann");
    let net = Mlp::load(&dir.join(format!("{file}.json"))).unwrap();
    let text = std::fs::read_to_string(dir.join(format!("{file}.training.json"))).unwrap();
    (net, serde_json::from_str(&text).unwrap())
}

fn shipped(law: Law) -> (Mlp, TrainingRecord) {
    load(law.kind())
}

/// The shipped navigation networks, one per sampling interval of the grid.
fn shipped_navigation() -> Vec<(Mlp, TrainingRecord)> {
    NavigationSettings::default()
        .sample_intervals
        .iter()
        .map(|dt| load(&format!("navigation_dt{dt}")))
        .collect()
}

fn data_dir(law: Law) -> PathBuf {
    root().join("docs/reproduction/data").join(law.kind())
}

fn assert_reproduces(what: &str, net: &Mlp, record: &TrainingRecord, data: &Dataset) {
    assert_eq!(record.report.split.len(), data.inputs.len(), "{what}");
    for (set, stored) in [
        (Split::Train, record.report.train),
        (Split::Validation, record.report.validation),
        (Split::Test, record.report.test),
    ] {
        let e = set_error(net, data, &record.report.split, set);
        assert_eq!(e.samples, stored.samples, "{what} {set:?}");
        assert!(
            (e.rms - stored.rms).abs() <= 1e-12 * stored.rms.max(1e-3),
            "{what} {set:?}: {e:?} vs {stored:?}"
        );
        assert!(
            (e.max_abs - stored.max_abs).abs() <= 1e-12,
            "{what} {set:?}"
        );
    }
    // The data are those the record names (same grid settings).
    let law = record.law;
    let manifest = biofish::training::read_manifest(&data_dir(law)).unwrap();
    assert_eq!(manifest, record.data, "{what}");
}

#[test]
fn shipped_networks_reproduce_their_stored_errors() {
    let (net, record) = shipped(Law::Acceleration);
    let data = dataset(Law::Acceleration, &data_dir(Law::Acceleration)).unwrap();
    assert_reproduces("acceleration", &net, &record, &data);
    let navigation = shipped_navigation();
    assert_eq!(navigation.len(), 5);
    for (net, record) in &navigation {
        let network = record.navigation.expect("a ΔT and axes");
        let what = format!("navigation {network:?}");
        let data = navigation_dataset(&data_dir(Law::Navigation), network).unwrap();
        assert_reproduces(&what, net, record, &data);
        // The network's third input names its axes, as guidance.ann_navigation reads it.
        assert_eq!(net.inputs[2], network.axes.dy_column().1, "{what}");
        // The axes that ship are those with the lower validation error.
        let best = record
            .axes_trials
            .iter()
            .min_by(|a, b| a.validation.rms.total_cmp(&b.validation.rms))
            .expect("two trials");
        assert_eq!(record.axes_trials.len(), 2, "{what}");
        assert_eq!(best.axes, network.axes, "{what}");
        assert_eq!(best.validation, record.report.validation, "{what}");
    }
}

#[test]
fn retraining_with_the_shipped_settings_gives_the_shipped_navigation_networks() {
    let again = train_navigation_networks(
        &data_dir(Law::Navigation),
        &shipped_settings(Law::Navigation),
    )
    .unwrap();
    let shipped = shipped_navigation();
    assert_eq!(again.len(), shipped.len());
    for ((net, record), (a, r)) in shipped.iter().zip(&again) {
        assert_eq!(a, net, "{:?}", record.navigation);
        assert_eq!(r, record, "{:?}", record.navigation);
    }
}

#[test]
fn the_shipped_acceleration_network_meets_the_seeds_error_on_every_set() {
    // The seed: θmax = h(ΔV, V) predicted "with an error of less than 0.1 %",
    // here of the 60° θmax range, on the training set and on the held-out
    // validation and test cases alike (docs/training.md).
    let (net, record) = shipped(Law::Acceleration);
    let data = dataset(Law::Acceleration, &data_dir(Law::Acceleration)).unwrap();
    let range = 60f64.to_radians();
    for set in [Split::Train, Split::Validation, Split::Test] {
        let e = set_error(&net, &data, &record.report.split, set);
        assert!(e.samples >= 9, "{set:?}: {e:?}");
        assert!(
            e.rms < 1e-3 * range,
            "{set:?}: rms {:.4}°",
            e.rms.to_degrees()
        );
    }
}

#[test]
fn retraining_with_the_recorded_settings_gives_the_shipped_acceleration_network() {
    let (net, record) = shipped(Law::Acceleration);
    let data = dataset(Law::Acceleration, &data_dir(Law::Acceleration)).unwrap();
    // The record's settings are those `biofish reproduce` trains with.
    assert_eq!(record.settings, shipped_settings(Law::Acceleration));
    let (mut again, report) = train(&data, &record.settings).unwrap();
    again.description = net.description.clone();
    assert_eq!(again, net);
    assert_eq!(report, record.report);
}

fn fly(mission: &str, out: &Path) -> biofish::mission::MissionSummary {
    let source = MissionSource::Text {
        name: "test_mission.lua".into(),
        text: mission.into(),
    };
    let roots = vec![ModuleRoot::Dir(root().join("lua"))];
    let (mission, mut pilot) = Pilot::load_with(source, roots, Default::default()).unwrap();
    let options = RunOptions {
        out_dir: out.to_path_buf(),
        plots: false,
        snapshots: None,
    };
    run_mission(&mission, &mut pilot, &options, &mut ())
        .unwrap()
        .summary
}

#[test]
fn the_shipped_navigation_network_steers_an_untuned_path_to_its_end() {
    // A lane change to the right (the shipped case 1 changes lane to the left),
    // with the network for ΔT = 0.5 s, at four times the training step to keep
    // the test short (docs/training.md: Δȳ changes by 0.3 % from 2.5 to 10 ms).
    let mission = r#"
      return {
        name = "untuned", dt = 0.01, duration = 13.0, sample_time = 0.5, initial_speed = 1.14,
        waypoints = { { 0, 0 }, { 4, 0 }, { 7, -3 }, { 12, -3 } },
        switching = require("path.switching").along_track({ margin = 0.5 }),
        guidance = require("guidance.ann_navigation").new({ horizon = 2.0 }),
      }"#;
    let out = std::env::temp_dir().join(format!("biofish-untuned-{}", std::process::id()));
    let s = fly(mission, &out);
    assert!(
        s.simulation_error.is_none() && s.script_fault.is_none(),
        "{s:?}"
    );
    assert!(s.reached_final_waypoint, "{s:?}");
    // Within a chord of the path all the way (the corner cut of a 45° turn
    // with a 1 to 2 m look-ahead is well inside that).
    assert!(s.max_cross_track_error < 1.0, "{s:?}");
    std::fs::remove_dir_all(out).unwrap();
}
