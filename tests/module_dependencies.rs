//! The library's modules import only the modules below them (docs/design.md,
//! "Module dependencies"): no module reaches up the stack, so the physics
//! builds and tests without the scripting layer and errors form no cycle.

use std::fs;
use std::path::Path;

/// Each module and the modules its code may name as `crate::<module>`.
/// `error` (the top-level `Error` and `Result`) may be returned by any
/// driver function but wraps the subsystems' errors, so no subsystem error
/// type may hold it: that is checked by the compiler, not here.
const ALLOWED: &[(&str, &[&str])] = &[
    ("check", &[]),
    ("geometry", &["check"]),
    ("hydro", &["check", "geometry"]),
    ("dynamics", &["check"]),
    ("body", &["check", "geometry", "dynamics"]),
    ("control", &["check", "geometry", "body"]),
    (
        "coupling",
        &[
            "check", "geometry", "hydro", "dynamics", "body", "control", "Error",
        ],
    ),
    ("outputs", &["check", "coupling"]),
    ("io", &["check"]),
    ("render", &["check", "io"]),
    (
        "scripting",
        &[
            "check", "geometry", "control", "coupling", "outputs", "Result", "Error",
        ],
    ),
    (
        "mission",
        &[
            "check",
            "control",
            "coupling",
            "io",
            "outputs",
            "scripting",
            "Result",
            "Error",
        ],
    ),
    (
        "training",
        &[
            "check",
            "control",
            "coupling",
            "dynamics",
            "hydro",
            "io",
            "mission",
            "render",
            "scripting",
            "Result",
            "Error",
        ],
    ),
    (
        "validation",
        &[
            "check", "geometry", "hydro", "dynamics", "coupling", "Error",
        ],
    ),
];

const MODULES: &[&str] = &[
    "check",
    "geometry",
    "hydro",
    "dynamics",
    "body",
    "control",
    "coupling",
    "outputs",
    "io",
    "render",
    "scripting",
    "mission",
    "training",
    "validation",
    "error",
    "Error",
    "Result",
];

fn sources(path: &Path, out: &mut Vec<std::path::PathBuf>) {
    if path.is_dir() {
        for entry in fs::read_dir(path).unwrap() {
            sources(&entry.unwrap().path(), out);
        }
    } else if path.extension().is_some_and(|e| e == "rs") {
        out.push(path.to_path_buf());
    }
}

/// The modules named as `crate::<name>` in the code (comments skipped) of `file`.
fn imports(file: &Path) -> Vec<(usize, String)> {
    let text = fs::read_to_string(file).unwrap();
    let mut found = Vec::new();
    for (n, line) in text.lines().enumerate() {
        let code = line.split("//").next().unwrap_or("");
        let mut rest = code;
        while let Some(i) = rest.find("crate::") {
            rest = &rest[i + "crate::".len()..];
            let name: String = rest
                .chars()
                .take_while(|c| c.is_alphanumeric() || *c == '_')
                .collect();
            if MODULES.contains(&name.as_str()) {
                found.push((n + 1, name));
            }
        }
    }
    found
}

#[test]
fn no_module_imports_a_module_above_it() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut violations = Vec::new();
    for (module, allowed) in ALLOWED {
        let dir = src.join(module);
        let mut files = Vec::new();
        if dir.is_dir() {
            sources(&dir, &mut files);
        } else {
            files.push(src.join(format!("{module}.rs")));
        }
        assert!(
            !files.is_empty() && files[0].exists(),
            "no sources for {module}"
        );
        for file in &files {
            for (line, name) in imports(file) {
                if name != *module && !allowed.contains(&name.as_str()) {
                    violations.push(format!(
                        "{}:{line}: `{module}` uses crate::{name}",
                        file.display()
                    ));
                }
            }
        }
    }
    assert!(violations.is_empty(), "{}", violations.join("\n"));
}

#[test]
fn the_scan_sees_imports_and_skips_comments() {
    // The checker itself: a test that cannot fail is a defect.
    let dir = std::env::temp_dir().join(format!("biofish-deps-{}", std::process::id()));
    fs::create_dir_all(&dir).unwrap();
    let file = dir.join("probe.rs");
    fs::write(
        &file,
        "use crate::coupling::SimConfig;\n/// see [`crate::scripting`]\nlet x = crate::io::csv; // crate::body\n",
    )
    .unwrap();
    let found = imports(&file);
    fs::remove_dir_all(&dir).unwrap();
    assert_eq!(found, vec![(1, "coupling".into()), (3, "io".into())]);
}
