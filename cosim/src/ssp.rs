//! The system as an SSP 1.0 package (a zip of `SystemStructure.ssd` and
//! `resources/*.fmu`) in the subset libcosim reads (`src/cosim/ssp/ssp_parser.cpp`):
//! components with their connectors, one inline `ssv:ParameterSet` per
//! component (libcosim applies the first set of a component) carrying the
//! parameters and the inputs' start values, connections with
//! `ssc:LinearTransformation`, and the step as the OSP annotation
//! `osp:FixedStepAlgorithm baseStepSize` of `ssd:DefaultExperiment`.
//!
//! libcosim's fixed-step algorithm is Jacobi; a Gauss–Seidel system, the
//! `on_step` callback, derived columns and rollback have no SSP form and are
//! left out with a warning.

use std::collections::BTreeSet;
use std::io::Write;
use std::path::Path;

use quick_xml::escape::escape;
use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, DateTime, ZipWriter};

use crate::error::CosimError;
use crate::master::{resolve, Resolved};
use crate::slave::Var;
use crate::system::{Algorithm, Loaded};
use crate::value::{Kind, Value};

/// Writes the package to `path`; returns the warnings (what was left out).
pub fn export(loaded: Loaded, path: &Path) -> Result<Vec<String>, CosimError> {
    let mut warnings = Vec::new();
    if loaded.on_step.is_some() {
        warnings.push("on_step has no SSP form: the package runs without the callback".into());
    }
    let sys = resolve(loaded.system)?;
    if sys.system.algorithm == Algorithm::GaussSeidel {
        warnings.push("gauss_seidel has no SSP form: libcosim runs the package by its fixed-step (Jacobi) algorithm".into());
    }
    if sys.system.rollback.is_some() {
        warnings.push("rollback has no SSP form: it is left out".into());
    }
    let sources = source_names(&sys);
    let ssd = ssd(&sys, &sources);
    let fail = |e: &dyn std::fmt::Display| CosimError::output(path, e);
    let file = std::fs::File::create(path).map_err(|e| fail(&e))?;
    let mut zip = ZipWriter::new(file);
    let options = SimpleFileOptions::default()
        .compression_method(CompressionMethod::Deflated)
        .last_modified_time(DateTime::default());
    zip.start_file("SystemStructure.ssd", options)
        .map_err(|e| fail(&e))?;
    zip.write_all(ssd.as_bytes()).map_err(|e| fail(&e))?;
    let mut written = BTreeSet::new();
    for (spec, name) in sys.system.fmus.iter().zip(&sources) {
        if !written.insert(name.clone()) {
            continue;
        }
        let bytes = std::fs::read(&spec.path).map_err(|e| CosimError::output(&spec.path, e))?;
        zip.start_file(format!("resources/{name}"), options)
            .map_err(|e| fail(&e))?;
        zip.write_all(&bytes).map_err(|e| fail(&e))?;
    }
    zip.finish().map_err(|e| fail(&e))?;
    Ok(warnings)
}

/// One file name under `resources/` per distinct FMU file (a second file
/// of the same name gets a numbered prefix).
fn source_names(sys: &Resolved) -> Vec<String> {
    let mut taken: Vec<(std::path::PathBuf, String)> = Vec::new();
    sys.system
        .fmus
        .iter()
        .map(|spec| {
            if let Some((_, n)) = taken.iter().find(|(p, _)| p == &spec.path) {
                return n.clone();
            }
            let base = spec
                .path
                .file_name()
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_else(|| "model.fmu".into());
            let mut name = base.clone();
            let mut k = 1;
            while taken.iter().any(|(_, n)| n == &name) {
                k += 1;
                name = format!("{k}_{base}");
            }
            taken.push((spec.path.clone(), name.clone()));
            name
        })
        .collect()
}

fn type_element(kind: Kind) -> &'static str {
    match kind.wire() {
        Kind::Real => "Real",
        Kind::Integer | Kind::Enumeration => "Integer",
        Kind::Boolean => "Boolean",
        Kind::String => "String",
    }
}

fn value_text(v: &Value) -> String {
    match v {
        Value::Real(x) => format!("{x:?}"),
        Value::Integer(i) => i.to_string(),
        Value::Boolean(b) => b.to_string(),
        Value::String(s) => escape(s.as_str()).into_owned(),
    }
}

fn ssd(sys: &Resolved, sources: &[String]) -> String {
    let s = &sys.system;
    let name = escape(
        Path::new(&s.file)
            .file_stem()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_else(|| "system".into())
            .as_str(),
    )
    .into_owned();
    let mut x = String::new();
    x.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    x.push_str(&format!(
        "<ssd:SystemStructureDescription name=\"{name}\" version=\"1.0\"\n    \
         xmlns:ssd=\"http://ssp-standard.org/SSP1/SystemStructureDescription\"\n    \
         xmlns:ssc=\"http://ssp-standard.org/SSP1/SystemStructureCommon\"\n    \
         xmlns:ssv=\"http://ssp-standard.org/SSP1/SystemStructureParameterValues\"\n    \
         xmlns:osp=\"http://opensimulationplatform.com/SSP/OSPAnnotations\">\n"
    ));
    x.push_str(&format!(
        "  <ssd:System name=\"{name}\" description=\"exported by biofish cosim from {}\">\n    <ssd:Elements>\n",
        escape(s.file.as_str())
    ));
    for (i, slave) in sys.slaves.iter().enumerate() {
        x.push_str(&format!(
            "      <ssd:Component name=\"{}\" source=\"resources/{}\">\n        <ssd:Connectors>\n",
            escape(slave.name.as_str()),
            escape(sources[i].as_str())
        ));
        let mut connectors: Vec<(&Var, &str)> = Vec::new();
        for l in &sys.links {
            if l.from == i
                && !connectors
                    .iter()
                    .any(|(v, _)| v.vr == l.from_var.vr && v.kind == l.from_var.kind)
            {
                connectors.push((&l.from_var, "output"));
            }
            if l.to == i
                && !connectors
                    .iter()
                    .any(|(v, _)| v.vr == l.to_var.vr && v.kind == l.to_var.kind)
            {
                connectors.push((&l.to_var, "input"));
            }
        }
        for (v, kind) in connectors {
            x.push_str(&format!(
                "          <ssd:Connector name=\"{}\" kind=\"{kind}\"><ssc:{}/></ssd:Connector>\n",
                escape(v.name.as_str()),
                type_element(v.kind)
            ));
        }
        x.push_str("        </ssd:Connectors>\n");
        let values: Vec<_> = sys.parameters[i].iter().chain(&sys.starts[i]).collect();
        if !values.is_empty() {
            x.push_str(&format!(
                "        <ssd:ParameterBindings>\n          <ssd:ParameterBinding>\n            <ssd:ParameterValues>\n              \
                 <ssv:ParameterSet version=\"1.0\" name=\"{}\">\n                <ssv:Parameters>\n",
                escape(slave.name.as_str())
            ));
            for (var, value) in values {
                x.push_str(&format!(
                    "                  <ssv:Parameter name=\"{}\"><ssv:{} value=\"{}\"/></ssv:Parameter>\n",
                    escape(var.name.as_str()),
                    type_element(var.kind),
                    value_text(value)
                ));
            }
            x.push_str(
                "                </ssv:Parameters>\n              </ssv:ParameterSet>\n            </ssd:ParameterValues>\n          \
                 </ssd:ParameterBinding>\n        </ssd:ParameterBindings>\n",
            );
        }
        x.push_str("      </ssd:Component>\n");
    }
    x.push_str("    </ssd:Elements>\n    <ssd:Connections>\n");
    for l in &sys.links {
        let open = format!(
            "      <ssd:Connection startElement=\"{}\" startConnector=\"{}\" endElement=\"{}\" endConnector=\"{}\"",
            escape(sys.slaves[l.from].name.as_str()),
            escape(l.from_var.name.as_str()),
            escape(sys.slaves[l.to].name.as_str()),
            escape(l.to_var.name.as_str())
        );
        if l.factor != 1.0 || l.offset != 0.0 {
            x.push_str(&format!(
                "{open}>\n        <ssc:LinearTransformation factor=\"{:?}\" offset=\"{:?}\"/>\n      </ssd:Connection>\n",
                l.factor, l.offset
            ));
        } else {
            x.push_str(&format!("{open}/>\n"));
        }
    }
    x.push_str("    </ssd:Connections>\n  </ssd:System>\n");
    x.push_str(&format!(
        "  <ssd:DefaultExperiment startTime=\"{:?}\" stopTime=\"{:?}\">\n    <ssd:Annotations>\n      \
         <ssc:Annotation type=\"com.opensimulationplatform\">\n        <osp:Algorithm>\n          \
         <osp:FixedStepAlgorithm baseStepSize=\"{:?}\"/>\n        </osp:Algorithm>\n      </ssc:Annotation>\n    \
         </ssd:Annotations>\n  </ssd:DefaultExperiment>\n",
        s.start, s.stop, s.step
    ));
    x.push_str("</ssd:SystemStructureDescription>\n");
    x
}
