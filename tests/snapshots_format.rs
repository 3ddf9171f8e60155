//! The snapshot file reads back what was written, to the bits for times and
//! circulations and to 1 µm for positions, and a foreign, newer, malformed or
//! truncated file is refused with its line and its problem named.

use std::io::Write;
use std::path::{Path, PathBuf};

use biofish::io::{read_snapshots, Frame, SnapshotHeader, SnapshotWriter};

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("biofish-snap-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn frame(t: f64) -> Frame {
    Frame {
        t,
        pose: [0.1 * t, -0.2, 1.0 / 3.0],
        gamma_body: -0.012_345_678_901_234_5,
        waypoint: Some(2),
        body: vec![0.0, 0.0, -0.5, 0.06, -1.0, 0.0, -0.5, -0.06, 0.0, 0.0],
        wake: vec![
            -1.1,
            0.01,
            0.004_567_890_123_456_7,
            -1.3,
            -0.02,
            0.007_777_777_777_777_7,
        ],
    }
}

fn write(path: &Path, frames: &[Frame]) -> SnapshotHeader {
    let mut header = SnapshotHeader::new("maneuver", "test", 0.1, 0.01);
    header.core_radius = 0.02;
    header.panels = 4;
    header.waypoints = vec![[0.0, 0.0], [8.0, 6.0]];
    let mut w = SnapshotWriter::create(path, &header).unwrap();
    for f in frames {
        w.write_frame(f).unwrap();
    }
    assert_eq!(w.frames(), frames.len() as u64);
    header
}

#[test]
fn a_file_reads_back_what_was_written() {
    let dir = scratch("roundtrip");
    let path = dir.join("s.snapshots.jsonl");
    let frames: Vec<Frame> = (0..5).map(|k| frame(0.1 * k as f64)).collect();
    let header = write(&path, &frames);
    let back = read_snapshots(&path).unwrap();
    assert_eq!(back.header, header);
    assert_eq!(back.frames.len(), frames.len());
    for (a, b) in frames.iter().zip(&back.frames) {
        // Times, poses and circulations to the bits.
        assert_eq!(a.t.to_bits(), b.t.to_bits());
        assert_eq!(a.pose, b.pose);
        assert_eq!(a.gamma_body.to_bits(), b.gamma_body.to_bits());
        assert_eq!(a.waypoint, b.waypoint);
        assert_eq!(a.wake_circulation(), b.wake_circulation());
        // Positions to the 1 µm they are written with.
        for (x, y) in a.body.iter().zip(&b.body) {
            assert!((x - y).abs() <= 0.5e-6, "{x} vs {y}");
        }
        for (va, vb) in a.vortices().zip(b.vortices()) {
            assert!((va.0 - vb.0).abs() <= 0.5e-6 && (va.1 - vb.1).abs() <= 0.5e-6);
            assert_eq!(va.2.to_bits(), vb.2.to_bits());
        }
    }
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn a_frame_at_an_earlier_time_replaces_the_frames_after_it() {
    // A rolled-back FMU records the stretch again.
    let dir = scratch("rollback");
    let path = dir.join("s.jsonl");
    let times = [0.0, 0.1, 0.2, 0.3, 0.2, 0.3, 0.4];
    write(&path, &times.map(frame));
    let back = read_snapshots(&path).unwrap();
    let t: Vec<f64> = back.frames.iter().map(|f| f.t).collect();
    assert_eq!(t, vec![0.0, 0.1, 0.2, 0.3, 0.4]);
    std::fs::remove_dir_all(dir).unwrap();
}

fn error_of(name: &str, text: &str) -> String {
    let dir = scratch(name);
    let path = dir.join("bad.jsonl");
    std::fs::File::create(&path)
        .unwrap()
        .write_all(text.as_bytes())
        .unwrap();
    let e = read_snapshots(&path).unwrap_err().to_string();
    std::fs::remove_dir_all(dir).unwrap();
    assert!(e.contains("bad.jsonl"), "the error names the file: {e}");
    e
}

#[test]
fn bad_files_are_refused_with_the_problem_named() {
    let dir = scratch("good");
    let path = dir.join("good.jsonl");
    write(&path, &[frame(0.0), frame(0.1)]);
    let good = std::fs::read_to_string(&path).unwrap();
    std::fs::remove_dir_all(dir).unwrap();
    let header = good.lines().next().unwrap();

    assert!(error_of("empty", "").contains("empty file"));
    let e = error_of("csv", "t,x,y\n0,1,2\n");
    assert!(e.contains("not a biofish snapshot file"), "{e}");
    let e = error_of("foreign", "{\"format\":\"something-else\",\"version\":1}\n");
    assert!(e.contains("format \"something-else\""), "{e}");
    let newer = header.replace("\"version\":1", "\"version\":7");
    let e = error_of("newer", &format!("{newer}\n"));
    assert!(
        e.contains("version 7") && e.contains("reads version 1"),
        "{e}"
    );
    // A frame cut short by a killed run: the line has no newline.
    let cut = &good[..good.len() - 40];
    let e = error_of("truncated", cut);
    assert!(
        e.contains("line 3: truncated") && e.contains("1 complete frames"),
        "{e}"
    );
    // A complete but malformed line.
    let e = error_of(
        "malformed",
        &format!("{header}\n{{\"t\":0.1,\"pose\":[1,2]}}\n"),
    );
    assert!(e.contains("line 2"), "{e}");
    // Odd numbers of coordinates.
    let e = error_of(
        "odd",
        &format!(
            "{header}\n{{\"t\":0,\"pose\":[0,0,0],\"gamma_body\":0,\"body\":[1,2,3],\"wake\":[]}}\n"
        ),
    );
    assert!(e.contains("line 2") && e.contains("pairs"), "{e}");
}
