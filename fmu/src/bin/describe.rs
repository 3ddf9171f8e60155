//! Prints what BioFish.fmu declares, generated from its variable table:
//! `biofish-fmu-describe model-description | markdown | html`.

#![forbid(unsafe_code)]

use std::process::ExitCode;

use biofish_fmu::{documentation, model_description};

fn main() -> ExitCode {
    let what = std::env::args().nth(1).unwrap_or_default();
    let text = match what.as_str() {
        "model-description" => model_description::xml(),
        "markdown" => documentation::markdown_table(),
        "html" => documentation::index_html(),
        "guid" => model_description::guid() + "\n",
        _ => {
            eprintln!("usage: biofish-fmu-describe model-description | markdown | html | guid");
            return ExitCode::FAILURE;
        }
    };
    print!("{text}");
    ExitCode::SUCCESS
}
