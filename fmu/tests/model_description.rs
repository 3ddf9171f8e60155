//! The committed modelDescription.xml and the docs' variable tables are exactly what the variable table generates.

use std::path::Path;

use biofish_fmu::{documentation, model_description};

fn repo_file(rel: &str) -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("..").join(rel);
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

#[test]
fn committed_model_description_matches_the_variable_table() {
    let committed = repo_file("modelDescription/modelDescription.xml");
    assert!(
        committed == model_description::xml(),
        "modelDescription/modelDescription.xml is stale: run `cargo xtask model-description` and commit it"
    );
}

#[test]
fn docs_variable_tables_match_the_variable_table() {
    let table = documentation::markdown_table();
    for file in ["docs/fmu.md", "README.md"] {
        assert!(
            repo_file(file).contains(&table),
            "{file}: the variable table is stale: run `cargo xtask docs` and commit it"
        );
    }
}
