//! `biofish bench --quick` runs and prints its three tables (`--mission-only`
//! the first alone; no timing is asserted: speed is measured by the command,
//! not tested), and bad options are refused with an error naming them.

mod cli_support;

use cli_support::biofish;

#[test]
fn quick_bench_prints_the_three_tables() {
    let out = biofish(&["bench", "--quick"]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{text}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for heading in [
        "## Default mission (40 panels)",
        "## One step against the wake size (40 panels)",
        "## Rigid foil (NACA 0012, 40 panels",
    ] {
        assert!(text.contains(heading), "no {heading:?} in\n{text}");
    }
    // The default mission ran its 0.1 s at the seed's step, 40 steps, and
    // both wake sizes of the quick table have a row.
    assert!(text.contains("| 0.0025 | 0.10 | 40 |"), "{text}");
    assert!(
        text.contains("\n| 100 | ") && text.contains("\n| 1000 | "),
        "{text}"
    );
    assert!(text.contains("\n| full | 60 | "), "{text}");
    assert!(text.contains("\n| amalgamated | 60 | "), "{text}");
    assert!(
        text.contains("\n| amalgamated, ratio 0.1 | 60 | "),
        "{text}"
    );
}

/// `--compare-direct` adds the default mission with the direct sums and the
/// full wake, and the ratio of the two wall times.
#[test]
fn compare_direct_adds_the_reference_mission() {
    let out = biofish(&["bench", "--quick", "--compare-direct"]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{text}");
    assert!(
        text.contains("\n| default | 0.0025 | 0.10 | 40 |"),
        "{text}"
    );
    assert!(
        text.contains("\n| direct, no amalgamation | 0.0025 | 0.10 | 40 |"),
        "{text}"
    );
    assert!(text.contains("the direct run took"), "{text}");
}

#[test]
fn bad_options_are_named() {
    for (args, name) in [
        (&["bench", "--quick", "--threads", "0"][..], "--threads"),
        (&["bench", "--quick", "--dt", "-1"][..], "--dt"),
        (&["bench", "--quick", "--duration", "nan"][..], "--duration"),
    ] {
        let out = biofish(args);
        assert!(!out.status.success(), "{args:?} was accepted");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(name), "{args:?}: {err}");
    }
}

#[test]
fn mission_only_prints_the_mission_table_alone() {
    let out = biofish(&["bench", "--quick", "--mission-only"]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{text}");
    assert!(text.contains("| 0.0025 | 0.10 | 40 |"), "{text}");
    assert!(!text.contains("## One step against"), "{text}");
    assert!(!text.contains("## Rigid foil"), "{text}");
    let both = biofish(&["bench", "--quick", "--mission-only", "--no-mission"]);
    assert!(!both.status.success());
    assert!(String::from_utf8_lossy(&both.stderr).contains("--no-mission"));
}

/// `--integrator` runs the default mission with another structural
/// integrator and names it; an unknown name is refused with the list.
#[test]
fn integrator_option_chooses_the_missions_integrator() {
    let out = biofish(&[
        "bench",
        "--quick",
        "--mission-only",
        "--integrator",
        "linearly-implicit-euler",
    ]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{text}");
    assert!(
        text.contains("integrator: linearly-implicit-euler"),
        "{text}"
    );
    assert!(text.contains("| 0.0025 | 0.10 | 40 |"), "{text}");
    let out = biofish(&["bench", "--quick", "--integrator", "backward"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success());
    assert!(
        err.contains("unknown integrator `backward`") && err.contains("linearly-implicit-euler"),
        "{err}"
    );
}
