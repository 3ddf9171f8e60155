//! The default vehicle's mass distribution reproduces the seed's totals exactly
//! (10 kg, 0.5 kg·m² about the centre of mass at 12 % chord), and bad vehicle
//! descriptions are rejected with the offending field named; the centre of
//! mass moves with the velocity `com_velocity` gives.

use biofish::body::{Vehicle, VehicleSpec};
use biofish::dynamics::{momentum, Workspace};
use biofish::geometry::LinkChain;
use nalgebra::Vector2;

#[test]
fn com_velocity_is_the_momentum_over_the_mass_and_the_rate_of_the_centre_of_mass() {
    let v = Vehicle::from_totals(12.0, 0.7, 0.15, 1.3, 80.0, 2.6).unwrap();
    let n = v.n_coords();
    let q: Vec<f64> = (0..n).map(|i| 0.3 * (1.7 * i as f64).sin() + 0.1).collect();
    let qd: Vec<f64> = (0..n).map(|i| 0.8 * (0.9 * i as f64).cos() - 0.2).collect();
    let direct = v.com_velocity(&q, &qd);
    // The multibody model's linear momentum: the same sum by spatial algebra,
    // so the two agree to round-off.
    let model = v.model();
    let (p, _) = momentum(
        &model,
        &mut Workspace::new(&model),
        &q,
        &qd,
        &Vector2::zeros(),
    )
    .unwrap();
    let from_momentum = p / v.total_mass();
    assert!(
        (direct - from_momentum).norm() < 1e-13,
        "{direct} vs {from_momentum}"
    );
    // The central difference of the centre of mass along Q̇ has an O(h²)
    // error, ~1e-10 at h = 1e-5 for these O(1) rates.
    let h = 1e-5;
    let at = |s: f64| {
        let qs: Vec<f64> = q.iter().zip(&qd).map(|(a, b)| a + s * b).collect();
        v.centre_of_mass(&qs)
    };
    let fd = (at(h) - at(-h)) / (2.0 * h);
    assert!((direct - fd).norm() < 1e-8, "{direct} vs {fd}");
    assert!(direct.norm() > 0.1, "a test that cannot fail: {direct}");
}

#[test]
fn default_vehicle_has_the_seed_totals() {
    let v = Vehicle::default();
    let q = vec![0.0; v.n_coords()];
    assert_eq!(v.n_coords(), 19);
    assert_eq!(v.chain, LinkChain::default_vehicle());
    // The base body absorbs the residual moments, so the totals hold to round-off.
    assert!((v.total_mass() - 10.0).abs() < 1e-12);
    let c = v.centre_of_mass(&q);
    assert!((c.x - 0.12).abs() < 1e-13 && c.y.abs() < 1e-15, "{c}");
    assert!((v.inertia_about_com(&q) - 0.5).abs() < 1e-12);
    // Shares as documented: 20 % in the links, 8 kg base at 45.5 mm.
    let links: f64 = v.links.iter().map(|l| l.mass).sum();
    assert!((links - 2.0).abs() < 1e-12);
    assert!((v.base.com.x - 0.0455).abs() < 5e-5, "{}", v.base.com.x);
    assert!((v.base.inertia - 0.169).abs() < 1e-3, "{}", v.base.inertia);
}

#[test]
fn from_totals_scales_the_distribution() {
    let v = Vehicle::from_totals(25.0, 3.0, 0.2, 2.0, 1.0, 0.01).unwrap();
    let q = vec![0.0; v.n_coords()];
    assert!((v.total_mass() - 25.0).abs() < 1e-12);
    assert!((v.centre_of_mass(&q).x - 0.4).abs() < 1e-12);
    assert!((v.inertia_about_com(&q) - 3.0).abs() < 1e-11);
    assert!((v.chain.total_length() - 2.0).abs() < 1e-12);
    assert_eq!(v.tail_stiffness, vec![1.0; 10]);
}

#[test]
fn impossible_totals_name_the_parameter() {
    // The links alone sit at ~42 % chord: a centre of mass at 1 % cannot be met.
    let e = Vehicle::from_totals(10.0, 0.5, 0.01, 1.0, 1.0, 0.0).unwrap_err();
    assert!(e.to_string().contains("com_fraction"), "{e}");
    let e = Vehicle::from_totals(10.0, 0.01, 0.12, 1.0, 1.0, 0.0).unwrap_err();
    assert!(e.to_string().contains("inertia"), "{e}");
    for (m, name) in [(-1.0, "mass"), (f64::NAN, "mass")] {
        let e = Vehicle::from_totals(m, 0.5, 0.12, 1.0, 1.0, 0.0).unwrap_err();
        assert!(e.to_string().contains(name), "{e}");
    }
    let e = Vehicle::from_totals(10.0, 0.5, 0.12, 0.0, 1.0, 0.0).unwrap_err();
    assert!(e.to_string().contains("chord"), "{e}");
    let e = Vehicle::from_totals(10.0, 0.5, 0.12, 1.0, -1.0, 0.0).unwrap_err();
    assert!(e.to_string().contains("tail_stiffness[0]"), "{e}");
}

fn spec_json() -> serde_json::Value {
    serde_json::to_value(VehicleSpec::from(Vehicle::default())).unwrap()
}

fn load_json(value: &serde_json::Value, name: &str) -> Result<Vehicle, String> {
    let dir = std::env::temp_dir().join(format!("biofish-body-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, serde_json::to_string_pretty(value).unwrap()).unwrap();
    Vehicle::load(&path).map_err(|e| e.to_string())
}

#[test]
fn vehicle_files_round_trip_in_json_and_toml() {
    let v = load_json(&spec_json(), "ok.json").unwrap();
    assert_eq!(v, Vehicle::default());
    let dir = std::env::temp_dir().join(format!("biofish-body-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("ok.toml");
    std::fs::write(
        &path,
        toml::to_string(&VehicleSpec::from(v.clone())).unwrap(),
    )
    .unwrap();
    assert_eq!(Vehicle::load(&path).unwrap(), v);
    // The serde form of Vehicle is the spec, so a coupling state can carry it.
    let back: Vehicle = serde_json::from_str(&serde_json::to_string(&v).unwrap()).unwrap();
    assert_eq!(back, v);
}

#[test]
fn bad_vehicle_files_name_the_field() {
    type Edit = Box<dyn Fn(&mut serde_json::Value)>;
    let cases: Vec<(&str, Edit, &str)> = vec![
        (
            "unknown top-level field",
            Box::new(|v| v["colour"] = "red".into()),
            "colour",
        ),
        (
            "unknown link field",
            Box::new(|v| v["links"][2]["stiffness"] = 1.0.into()),
            "stiffness",
        ),
        (
            "negative link mass",
            Box::new(|v| v["links"][3]["mass"] = (-0.1).into()),
            "links[3].mass",
        ),
        (
            "zero link inertia",
            Box::new(|v| v["links"][0]["inertia"] = 0.0.into()),
            "links[0].inertia",
        ),
        (
            "zero link length",
            Box::new(|v| v["links"][15]["length"] = 0.0.into()),
            "links[15].length",
        ),
        (
            "negative base mass",
            Box::new(|v| v["base"]["mass"] = (-8.0).into()),
            "base.mass",
        ),
        (
            "zero base inertia",
            Box::new(|v| v["base"]["inertia"] = 0.0.into()),
            "base.inertia",
        ),
        (
            "missing damping",
            Box::new(|v| {
                v["tail_damping"].as_array_mut().unwrap().pop();
            }),
            "tail_damping",
        ),
        (
            "too few links",
            Box::new(|v| {
                v["links"].as_array_mut().unwrap().truncate(5);
            }),
            "links",
        ),
    ];
    for (what, edit, field) in cases {
        let mut v = spec_json();
        edit(&mut v);
        let e = load_json(&v, "bad.json").unwrap_err();
        assert!(e.contains(field), "{what}: {e}");
    }
    // NaN cannot be written in JSON; TOML has it.
    let dir = std::env::temp_dir().join(format!("biofish-body-{}", std::process::id()));
    let mut text = toml::to_string(&VehicleSpec::from(Vehicle::default())).unwrap();
    text = text.replacen("mass = 8.0", "mass = nan", 1);
    let path = dir.join("nan.toml");
    std::fs::write(&path, &text).unwrap();
    let e = Vehicle::load(&path).unwrap_err().to_string();
    assert!(e.contains("base.mass"), "{e}\n{text}");
    let e = Vehicle::load(&dir.join("vehicle.yaml"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("vehicle.yaml"), "{e}");
}

#[test]
fn passive_torques_are_spring_and_damper_on_the_tail_only() {
    let v = Vehicle::default();
    let n = v.n_coords();
    let q: Vec<f64> = (0..n).map(|i| 0.01 * i as f64).collect();
    let qd: Vec<f64> = (0..n).map(|i| -0.1 * i as f64).collect();
    let tau = v.passive_torques(&q, &qd);
    for i in 0..n {
        let expected = if v.tail_coords().contains(&i) {
            let k = i - 9;
            -v.tail_stiffness[k] * q[i] - v.tail_damping[k] * qd[i]
        } else {
            0.0
        };
        assert_eq!(tau[i], expected);
    }
}

#[test]
fn default_tail_first_mode_in_water_is_one_hertz_with_ten_percent_damping() {
    // The documented rationale of DEFAULT_TAIL_STIFFNESS / DEFAULT_TAIL_DAMPING:
    // thin-plate added mass, ρ = 1000 kg/m³, span 0.1217 m, body and spine held.
    let v = Vehicle::default();
    let water = biofish::body::tail_modes_in_water(&v, 1000.0, 0.1217).unwrap();
    let f1 = water.frequencies_hz[0];
    let z1 = water.damping_ratios[0];
    assert!((f1 - 0.98).abs() < 0.01, "f1 = {f1} Hz");
    assert!((z1 - 0.10).abs() < 0.005, "ζ1 = {z1}");
    // The water outweighs the tail's structure many times over.
    let ratio = water.added_mass[(0, 0)] / water.structural_mass[(0, 0)];
    assert!(ratio > 30.0, "added/structural = {ratio}");
    let dry = biofish::body::tail_modes_in_water(&v, 0.0, 0.1217).unwrap();
    assert!(
        (dry.frequencies_hz[0] - 7.8).abs() < 0.1,
        "{}",
        dry.frequencies_hz[0]
    );
}
