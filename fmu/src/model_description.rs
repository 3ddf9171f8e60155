//! modelDescription.xml, generated with quick-xml from the variable table.
//!
//! The committed copy `modelDescription/modelDescription.xml` must equal
//! [`xml`]; a test fails when it does not (regenerate it with
//! `cargo xtask model-description`). The GUID is a hash of the description
//! itself, so any change of the table gives a new GUID, and an importer holding
//! a stale modelDescription.xml is refused at `fmi2Instantiate`.

use std::io;

use quick_xml::events::{BytesDecl, Event};
use quick_xml::Writer;

use crate::logger::Category;
use crate::parameters::Parameters;
use crate::variables::{format_real, Access, Variable, ENUM_TYPES, VARIABLES};

/// The `modelIdentifier`: the binary is `binaries/linux64/BioFish.so`.
pub const MODEL_IDENTIFIER: &str = "BioFish";

/// Default experiment: start, stop, communication step, s.
pub const DEFAULT_EXPERIMENT: (f64, f64, f64) = (0.0, 20.0, 0.05);

/// SI units of the table as exponents of the base units (kg, m, s, rad).
const UNITS: &[(&str, [i32; 4])] = &[
    ("m", [0, 1, 0, 0]),
    ("rad", [0, 0, 0, 1]),
    ("s", [0, 0, 1, 0]),
    ("kg", [1, 0, 0, 0]),
    ("m/s", [0, 1, -1, 0]),
    ("rad/s", [0, 0, -1, 1]),
    ("N", [1, 1, -2, 0]),
    ("N.m", [1, 2, -2, 0]),
    ("J", [1, 2, -2, 0]),
    ("W", [1, 2, -3, 0]),
    ("kg.m2", [1, 2, 0, 0]),
    ("kg/m3", [1, -3, 0, 0]),
    ("m2/s", [0, 2, -1, 0]),
    ("N.m/rad", [1, 2, -2, -1]),
    ("N.m.s/rad", [1, 2, -1, -1]),
];
const BASE_UNITS: [&str; 4] = ["kg", "m", "s", "rad"];

/// The GUID of this build's model description.
pub fn guid() -> String {
    fnv_guid(&render("").unwrap_or_default())
}

/// A GUID-shaped hash of a model description rendered without its GUID.
pub(crate) fn fnv_guid(body: &str) -> String {
    let a = fnv1a64(body.as_bytes(), 0xcbf2_9ce4_8422_2325);
    let b = fnv1a64(body.as_bytes(), 0x6c62_272e_07bb_0142);
    format!(
        "{{{:08x}-{:04x}-{:04x}-{:04x}-{:012x}}}",
        a >> 32,
        (a >> 16) & 0xffff,
        a & 0xffff,
        b >> 48,
        b & 0xffff_ffff_ffff
    )
}

/// The complete modelDescription.xml.
pub fn xml() -> String {
    render(&guid()).unwrap_or_default()
}

fn fnv1a64(bytes: &[u8], offset: u64) -> u64 {
    bytes.iter().fold(offset, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
    })
}

/// The units used by the table, in declaration order; unknown units are an error.
fn used_units() -> io::Result<Vec<(&'static str, [i32; 4])>> {
    for v in VARIABLES.iter() {
        if !v.unit.is_empty() && !UNITS.iter().any(|(u, _)| *u == v.unit) {
            return Err(io::Error::other(format!(
                "unit `{}` of `{}` is not in UNITS",
                v.unit, v.name
            )));
        }
    }
    Ok(UNITS
        .iter()
        .copied()
        .filter(|(u, _)| VARIABLES.iter().any(|v| v.unit == *u))
        .collect())
}

fn render(guid: &str) -> io::Result<String> {
    let defaults = Parameters::default();
    let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
    w.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))?;
    let (start, stop, step) = DEFAULT_EXPERIMENT;
    write_description(
        &mut w,
        ("BioFish", MODEL_IDENTIFIER, guid),
        "Biomimetic fish-like underwater vehicle: six actuated spine joints and a ten-link passive tail in a 2-D unsteady panel-method flow with a free vortex wake (Galls & Rediniotis, AIAA J. 45(5), 2007)",
        |w| {
            write_units(w)?;
            write_types(w)?;
            w.create_element("LogCategories").write_inner_content(|w| {
                for c in Category::ALL {
                    w.create_element("Category")
                        .with_attributes([("name", c.name()), ("description", c.description())])
                        .write_empty()?;
                }
                Ok(())
            })?;
            w.create_element("DefaultExperiment")
                .with_attributes([
                    ("startTime", format_real(start).as_str()),
                    ("stopTime", format_real(stop).as_str()),
                    ("stepSize", format_real(step).as_str()),
                ])
                .write_empty()?;
            w.create_element("ModelVariables").write_inner_content(|w| {
                for (vr, v) in VARIABLES.iter().enumerate() {
                    write_variable(w, vr, v, &defaults)?;
                }
                Ok(())
            })?;
            write_structure(w)
        },
    )?;
    let mut text = String::from_utf8(w.into_inner()).map_err(io::Error::other)?;
    text.push('\n');
    Ok(text)
}

/// The `fmiModelDescription` element and its `CoSimulation` capabilities, as
/// both FMUs of the library declare them; `body` writes the elements after
/// `CoSimulation`. `names` is (modelName, modelIdentifier, guid).
pub(crate) fn write_description(
    w: &mut Writer<Vec<u8>>,
    (model_name, identifier, guid): (&str, &str, &str),
    description: &str,
    body: impl FnOnce(&mut Writer<Vec<u8>>) -> io::Result<()>,
) -> io::Result<()> {
    let tool = format!("biofish-fmu {}", env!("CARGO_PKG_VERSION"));
    w.create_element("fmiModelDescription")
        .with_attributes([
            ("fmiVersion", "2.0"),
            ("modelName", model_name),
            ("guid", guid),
            ("description", description),
            ("author", "biofish"),
            ("version", env!("CARGO_PKG_VERSION")),
            ("license", "MIT OR Apache-2.0"),
            ("generationTool", tool.as_str()),
            ("variableNamingConvention", "structured"),
            ("numberOfEventIndicators", "0"),
        ])
        .write_inner_content(|w| {
            w.create_element("CoSimulation")
                .with_attributes([
                    ("modelIdentifier", identifier),
                    ("needsExecutionTool", "false"),
                    ("canHandleVariableCommunicationStepSize", "true"),
                    ("canInterpolateInputs", "false"),
                    ("maxOutputDerivativeOrder", "0"),
                    ("canRunAsynchronuously", "false"),
                    ("canBeInstantiatedOnlyOncePerProcess", "false"),
                    ("canNotUseMemoryManagementFunctions", "true"),
                    ("canGetAndSetFMUstate", "true"),
                    ("canSerializeFMUstate", "true"),
                    ("providesDirectionalDerivative", "false"),
                ])
                .write_empty()?;
            body(w)
        })?;
    Ok(())
}

fn write_units(w: &mut Writer<Vec<u8>>) -> io::Result<()> {
    write_unit_definitions(w, used_units()?)
}

/// The UnitDefinitions of the units `used` (a table's names, undefined ones skipped).
pub(crate) fn write_units_named(w: &mut Writer<Vec<u8>>, used: &[&str]) -> io::Result<()> {
    let units = UNITS
        .iter()
        .copied()
        .filter(|(u, _)| used.contains(u))
        .collect();
    write_unit_definitions(w, units)
}

fn write_unit_definitions(
    w: &mut Writer<Vec<u8>>,
    units: Vec<(&'static str, [i32; 4])>,
) -> io::Result<()> {
    w.create_element("UnitDefinitions")
        .write_inner_content(|w| {
            for (name, exps) in units {
                w.create_element("Unit")
                    .with_attribute(("name", name))
                    .write_inner_content(|w| {
                        let exps: Vec<(&str, String)> = BASE_UNITS
                            .iter()
                            .zip(exps)
                            .filter(|(_, e)| *e != 0)
                            .map(|(b, e)| (*b, e.to_string()))
                            .collect();
                        w.create_element("BaseUnit")
                            .with_attributes(exps.iter().map(|(b, e)| (*b, e.as_str())))
                            .write_empty()?;
                        Ok(())
                    })?;
            }
            Ok(())
        })?;
    Ok(())
}

fn write_types(w: &mut Writer<Vec<u8>>) -> io::Result<()> {
    w.create_element("TypeDefinitions")
        .write_inner_content(|w| {
            for t in ENUM_TYPES {
                w.create_element("SimpleType")
                    .with_attributes([("name", t.name), ("description", t.description)])
                    .write_inner_content(|w| {
                        w.create_element("Enumeration").write_inner_content(|w| {
                            for (i, (name, description)) in t.items.iter().enumerate() {
                                let value = (i + 1).to_string();
                                w.create_element("Item")
                                    .with_attributes([
                                        ("name", *name),
                                        ("value", value.as_str()),
                                        ("description", *description),
                                    ])
                                    .write_empty()?;
                            }
                            Ok(())
                        })?;
                        Ok(())
                    })?;
            }
            Ok(())
        })?;
    Ok(())
}

fn write_variable(
    w: &mut Writer<Vec<u8>>,
    vr: usize,
    v: &Variable,
    defaults: &Parameters,
) -> io::Result<()> {
    let vr = vr.to_string();
    let mut attrs = vec![
        ("name", v.name.as_ref()),
        ("valueReference", vr.as_str()),
        ("description", v.description.as_ref()),
        ("causality", v.causality()),
        ("variability", v.variability()),
    ];
    if v.is_parameter() {
        attrs.push(("initial", "exact"));
    }
    let start = v.start(defaults);
    let range = v.range().map(|(lo, hi)| (format_real(lo), format_real(hi)));
    w.create_element("ScalarVariable")
        .with_attributes(attrs)
        .write_inner_content(|w| {
            let mut inner: Vec<(&str, &str)> = Vec::new();
            if let Access::EnumParameter(t, ..) = v.access {
                inner.push(("declaredType", t.name));
            }
            if !v.unit.is_empty() {
                inner.push(("unit", v.unit));
            }
            if let Some((lo, hi)) = &range {
                inner.push(("min", lo));
                inner.push(("max", hi));
            }
            if let Some(s) = &start {
                inner.push(("start", s));
            }
            w.create_element(v.ty().name())
                .with_attributes(inner)
                .write_empty()?;
            Ok(())
        })?;
    Ok(())
}

fn write_structure(w: &mut Writer<Vec<u8>>) -> io::Result<()> {
    // 1-based indices into ModelVariables. Every output is calculated, so the
    // outputs are also the initial unknowns.
    let outputs: Vec<String> = VARIABLES
        .iter()
        .enumerate()
        .filter(|(_, v)| v.is_output())
        .map(|(i, _)| (i + 1).to_string())
        .collect();
    write_model_structure(w, &outputs)
}

/// ModelStructure: `outputs` (1-based indices into ModelVariables) are the
/// outputs and the initial unknowns.
pub(crate) fn write_model_structure(w: &mut Writer<Vec<u8>>, outputs: &[String]) -> io::Result<()> {
    w.create_element("ModelStructure")
        .write_inner_content(|w| {
            for list in ["Outputs", "InitialUnknowns"] {
                w.create_element(list).write_inner_content(|w| {
                    for index in outputs {
                        w.create_element("Unknown")
                            .with_attribute(("index", index.as_str()))
                            .write_empty()?;
                    }
                    Ok(())
                })?;
            }
            Ok(())
        })?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_unit_of_the_table_is_defined() {
        used_units().unwrap();
    }

    #[test]
    fn guid_is_stable_and_shaped_like_a_guid() {
        let g = guid();
        assert_eq!(g, guid());
        assert_eq!(g.len(), 38, "{g}");
        assert!(g.starts_with('{') && g.ends_with('}'));
        assert!(xml().contains(&format!("guid=\"{g}\"")));
    }

    #[test]
    fn declares_the_capabilities_of_the_issue() {
        let x = xml();
        for flag in [
            "canHandleVariableCommunicationStepSize=\"true\"",
            "canGetAndSetFMUstate=\"true\"",
            "canSerializeFMUstate=\"true\"",
            "needsExecutionTool=\"false\"",
            "canBeInstantiatedOnlyOncePerProcess=\"false\"",
            "<DefaultExperiment startTime=\"0\" stopTime=\"20\" stepSize=\"0.05\"/>",
        ] {
            assert!(x.contains(flag), "{flag}");
        }
    }
}
