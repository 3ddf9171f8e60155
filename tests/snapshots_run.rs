//! Snapshots record the run as it was: floor(T/every) + 1 frames, the wake's
//! circulation exactly as the simulation holds it and, with the body's,
//! summing to zero (Kelvin) from the file alone; a run without `--snapshots`
//! writes no file; `biofish render` makes a GIF with one frame per snapshot,
//! the SVG plots and the results page.

use std::path::PathBuf;
use std::process::Command;

use biofish::coupling::{SimConfig, Simulation, SpineCommand};
use biofish::io::read_snapshots;
use biofish::mission::SnapshotRecorder;

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("biofish-snaprun-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn biofish() -> Command {
    Command::new(env!("CARGO_BIN_EXE_biofish"))
}

#[test]
fn the_file_holds_floor_t_over_every_plus_one_frames_and_kelvin_holds_from_it() {
    let dir = scratch("kelvin");
    let path = dir.join("swim.snapshots.jsonl");
    let mut sim = Simulation::new(SimConfig {
        dt: 0.01,
        initial_speed: 0.5,
        ..SimConfig::default()
    })
    .unwrap();
    sim.command(SpineCommand::Undulate {
        amplitude: 0.5,
        frequency: 1.5,
    })
    .unwrap();
    let every = 0.07; // not a multiple of dt: the first step at or after each multiple
    let mut rec = SnapshotRecorder::create(&path, every, &sim, "maneuver", "swim", &[]).unwrap();
    let mut expected = Vec::new();
    let steps = 100;
    for step in 0..=steps {
        if step > 0 {
            sim.step().unwrap();
        }
        if rec.record_if_due(&sim, None).unwrap() {
            let flow = sim.flow().unwrap();
            expected.push((
                sim.time(),
                flow.wake_circulation(),
                flow.n_wake(),
                sim.outputs().gamma_total,
                flow.max_shed_circulation(),
            ));
        }
    }
    let t_end = steps as f64 * 0.01;
    let file = read_snapshots(&path).unwrap();
    assert_eq!(file.frames.len(), (t_end / every).floor() as usize + 1);
    assert_eq!(file.frames.len(), expected.len());
    assert_eq!(file.header.core_radius, 0.02);
    assert_eq!(file.header.panels, 40);
    // Frame k is the first step at or after k·every.
    for (k, f) in file.frames.iter().enumerate() {
        assert!(
            f.t >= k as f64 * every - 1e-9 && f.t < k as f64 * every + 0.01,
            "{}",
            f.t
        );
        assert_eq!(f.body.len(), 2 * 41, "41 panel nodes");
    }
    for (f, (t, wake, n, total, scale)) in file.frames.iter().zip(&expected) {
        assert_eq!(f.t, *t);
        assert_eq!(f.wake.len(), 3 * n);
        // The circulations are written to the bits and summed in the same
        // order: the file's wake total is the simulation's exactly.
        assert_eq!(f.wake_circulation(), *wake);
        // Kelvin from the file alone: body + wake = 0 to round-off, and the
        // same total the outputs report.
        let kelvin = f.wake_circulation() + f.gamma_body;
        assert!(
            (kelvin - total).abs() <= 1e-15 * scale.max(1e-3),
            "{kelvin} {total}"
        );
        assert!(kelvin.abs() <= 1e-12 * scale.max(1e-3), "t = {t}: {kelvin}");
    }
    let last = file.frames.last().unwrap();
    assert!(last.wake.len() > 30, "the run shed a wake");
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn a_run_without_snapshots_writes_no_snapshot_file() {
    let dir = scratch("none");
    let csv = dir.join("cruise.csv");
    let out = biofish()
        .args([
            "maneuver",
            "cruise",
            "--duration",
            "0.05",
            "--dt",
            "0.01",
            "--csv",
        ])
        .arg(&csv)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names, vec!["cruise.csv".to_string()]);
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn render_makes_a_gif_of_every_snapshot_the_plots_and_the_page() {
    let dir = scratch("render");
    let csv = dir.join("swim.csv");
    let out = biofish()
        .args([
            "maneuver",
            "swim",
            "--duration",
            "0.6",
            "--dt",
            "0.01",
            "--snapshots",
            "0.1",
            "--plot",
        ])
        .arg(&dir)
        .arg("--csv")
        .arg(&csv)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let out = biofish()
        .args(["render", "--size", "320x200", "--fps", "5"])
        .arg(&dir)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );

    // The GIF: its header, its size and one frame per snapshot (0, 0.1, ..., 0.6).
    let bytes = std::fs::read(dir.join("wake.gif")).unwrap();
    assert_eq!(&bytes[..6], b"GIF89a");
    let mut options = gif::DecodeOptions::new();
    options.set_color_output(gif::ColorOutput::Indexed);
    let mut decoder = options.read_info(bytes.as_slice()).unwrap();
    assert_eq!((decoder.width(), decoder.height()), (320, 200));
    let mut frames = 0;
    let mut body_pixels = Vec::new();
    while let Some(frame) = decoder.read_next_frame().unwrap() {
        frames += 1;
        assert_eq!(frame.delay, 20, "5 frames per second");
        // Palette index 1 is the body's fill: the body is drawn in every frame.
        body_pixels.push(frame.buffer.iter().filter(|&&p| p == 1).count());
    }
    assert_eq!(frames, 7);
    // The follow camera shows four chords across the 200 px side (50 px/m):
    // a NACA 0012 of 0.0822 c² covers 205 px², less the outline drawn over it.
    let area = 0.0822 * 50.0f64.powi(2);
    assert!(
        body_pixels
            .iter()
            .all(|&n| n as f64 > 0.5 * area && (n as f64) < 1.1 * area),
        "{body_pixels:?} against {area:.0}"
    );

    for svg in ["profile.svg", "vehicle_path.svg"] {
        let text = std::fs::read_to_string(dir.join(svg)).unwrap();
        assert!(
            text.contains("<svg") && text.contains("x (m)") && text.contains("y (m)"),
            "{svg}"
        );
    }
    let page = std::fs::read_to_string(dir.join("index.html")).unwrap();
    assert!(
        page.contains("data:image/gif;base64,R0lGODlh"),
        "the GIF inline"
    );
    assert!(page.contains("<canvas") && page.contains("id=\"snapshot-data\""));
    assert!(page.contains("tail_root.svg") && page.matches("<svg").count() >= 6);
    assert!(
        !page.contains("src=\"http") && !page.contains("<link"),
        "self-contained"
    );

    // A folder without snapshots is refused with what to do.
    let empty = scratch("render-empty");
    let out = biofish().arg("render").arg(&empty).output().unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("no snapshot file") && err.contains("--snapshots"),
        "{err}"
    );
    std::fs::remove_dir_all(dir).unwrap();
    std::fs::remove_dir_all(empty).unwrap();
}
