//! Wake settings load from config files and saved states: those written before
//! the settings existed take the defaults, and bad values are named.

use biofish::coupling::{SimConfig, Simulation};
use biofish::hydro::{Amalgamation, DistanceFrom, FlowParams, TreecodeParams, WakeSummation};

#[test]
fn flow_params_without_wake_settings_take_the_defaults() {
    let p: FlowParams =
        serde_json::from_str(r#"{"density": 1000.0, "core_radius": 0.02, "shed_fraction": 1.0}"#)
            .unwrap();
    assert_eq!(p, FlowParams::default());
    assert_eq!(
        p.wake_summation,
        WakeSummation::Treecode(TreecodeParams::default())
    );
    let back: FlowParams = serde_json::from_str(&serde_json::to_string(&p).unwrap()).unwrap();
    assert_eq!(back, p);
}

#[test]
fn config_files_choose_the_wake_summation_and_amalgamation() {
    let c: SimConfig = toml::from_str("[wake]\nmethod = \"direct\"\n").unwrap();
    assert_eq!(c.wake, WakeSummation::Direct);
    assert_eq!(c.amalgamation, Some(Amalgamation::default()));
    let c: SimConfig = toml::from_str("amalgamation = false\n").unwrap();
    assert_eq!(c.amalgamation, None);
    let c: SimConfig = toml::from_str("amalgamation = true\n").unwrap();
    assert_eq!(c.amalgamation, Some(Amalgamation::default()));
    for off in [
        SimConfig {
            amalgamation: None,
            ..SimConfig::default()
        },
        SimConfig::default(),
    ] {
        let back: SimConfig = toml::from_str(&toml::to_string(&off).unwrap()).unwrap();
        assert_eq!(back, off);
        let back: SimConfig = serde_json::from_str(&serde_json::to_string(&off).unwrap()).unwrap();
        assert_eq!(back, off);
    }
    let e = toml::from_str::<SimConfig>("[amalgamation]\nradius = 3\n").unwrap_err();
    assert!(e.to_string().contains("radius"), "{e}");
    let c: SimConfig =
        toml::from_str("[wake]\nmethod = \"treecode\"\norder = 8\n[amalgamation]\nratio = 0.05\n")
            .unwrap();
    assert_eq!(
        c.wake,
        WakeSummation::Treecode(TreecodeParams {
            order: 8,
            ..TreecodeParams::default()
        })
    );
    assert_eq!(
        c.amalgamation,
        Some(Amalgamation {
            ratio: 0.05,
            ..Amalgamation::default()
        })
    );
    let c: SimConfig =
        toml::from_str("[amalgamation]\nfrom = \"centre\"\nmin_distance = 1.0\n").unwrap();
    assert_eq!(
        c.amalgamation,
        Some(Amalgamation {
            min_distance: 1.0,
            from: DistanceFrom::Centre,
            ..Amalgamation::default()
        })
    );
    let e = toml::from_str::<SimConfig>("[amalgamation]\nfrom = \"tail\"\n").unwrap_err();
    assert!(
        e.to_string().contains("box") && e.to_string().contains("centre"),
        "{e}"
    );
    let e = toml::from_str::<SimConfig>("[wake]\nmethod = \"treecode\"\nsize = 3\n").unwrap_err();
    assert!(e.to_string().contains("size"), "{e}");
}

#[test]
fn bad_wake_settings_name_the_field() {
    let c = SimConfig {
        wake: WakeSummation::Treecode(TreecodeParams {
            order: 40,
            ..TreecodeParams::default()
        }),
        ..SimConfig::default()
    };
    let e = Simulation::new(c).err().unwrap().to_string();
    assert!(e.contains("treecode.order"), "{e}");
    let c = SimConfig {
        amalgamation: Some(Amalgamation {
            ratio: 2.0,
            ..Amalgamation::default()
        }),
        ..SimConfig::default()
    };
    let e = Simulation::new(c).err().unwrap().to_string();
    assert!(e.contains("amalgamation.ratio"), "{e}");
}
