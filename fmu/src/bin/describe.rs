//! Prints what BioFish.fmu declares, generated from its variable table, and the
//! files generated from the library's output schema:
//! `biofish-fmu-describe model-description | pilot-model-description | markdown | html | outputs | lua-state`.

#![forbid(unsafe_code)]

use std::process::ExitCode;

use biofish_fmu::{documentation, model_description, pilot};

fn main() -> ExitCode {
    let what = std::env::args().nth(1).unwrap_or_default();
    let text = match what.as_str() {
        "model-description" => model_description::xml(),
        "pilot-model-description" => pilot::xml(),
        "markdown" => documentation::markdown_table(),
        "html" => documentation::index_html(),
        "guid" => model_description::guid() + "\n",
        "outputs" => biofish::outputs::markdown_table(),
        "lua-state" => biofish::scripting::state_stub(),
        _ => {
            eprintln!("usage: biofish-fmu-describe model-description | pilot-model-description | markdown | html | guid | outputs | lua-state");
            return ExitCode::FAILURE;
        }
    };
    print!("{text}");
    ExitCode::SUCCESS
}
