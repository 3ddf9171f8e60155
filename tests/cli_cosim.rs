//! `biofish cosim` runs the `biofish-cosim` master beside the `biofish`
//! executable, and without it says how to build it instead of failing obscurely.

use std::process::Command;

#[test]
fn without_the_master_beside_it_biofish_cosim_says_how_to_build_it() {
    // A copy of `biofish` alone in a directory of its own.
    let dir = std::env::temp_dir().join(format!("biofish-cli-cosim-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let exe = dir.join("biofish");
    std::fs::copy(env!("CARGO_BIN_EXE_biofish"), &exe).unwrap();
    let out = Command::new(&exe)
        .args(["cosim", "system.lua"])
        .output()
        .unwrap();
    let _ = std::fs::remove_dir_all(&dir);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("is not built: run `cargo build --release -p biofish-cosim`"),
        "{err}"
    );
    assert!(err.contains("libclang"), "{err}");
}
