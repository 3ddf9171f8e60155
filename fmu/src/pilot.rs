//! BioFishPilot.fmu: a Lua mission's guidance as its own Co-Simulation FMU.
//!
//! The same shared library serves both FMUs; `fmi2Instantiate` picks the model
//! by GUID ([`Kind`]). The pilot's inputs are BioFish.fmu's outputs of the same
//! names, its `joint_angle` outputs are BioFish.fmu's inputs: a master connects
//! the two by name. This module holds its variable table and its
//! modelDescription.xml; the instance methods are in `instance/guide.rs`.

use std::borrow::Cow;
use std::io;
use std::sync::LazyLock;

use biofish::coupling::SpineSetpoints;
use quick_xml::events::{BytesDecl, Event};
use quick_xml::Writer;
use serde::{Deserialize, Serialize};

use crate::model_description::{
    fnv_guid, write_description, write_model_structure, write_units_named,
};
use crate::variables::{format_real, vr_of};

/// The `modelIdentifier`: the binary is `binaries/linux64/BioFishPilot.so`.
pub const MODEL_IDENTIFIER: &str = "BioFishPilot";

/// Which model an instance runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// BioFish.fmu: the vehicle.
    Fish,
    /// BioFishPilot.fmu: the guidance only.
    Pilot,
}

/// The vehicle outputs guidance reads, in the order of the pilot's inputs.
pub const INPUT_NAMES: [&str; 8] = [
    "x",
    "y",
    "theta",
    "u",
    "v",
    "omega",
    "speed",
    "tail_root_angle",
];

/// How a pilot variable is read and written.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PilotAccess {
    /// Real input: [`INPUT_NAMES`]`[i]`.
    Input(usize),
    /// Real output: setpoint of joint angle `q_(i+1)`.
    JointAngle(usize),
    /// Real output: the mission's cross-track error.
    CrossTrackError,
    /// Integer output: the mission's waypoint index (0-based).
    WaypointIndex,
    /// String parameter: the mission file.
    MissionScript,
}

/// One scalar variable of BioFishPilot.fmu.
pub struct PilotVariable {
    pub name: Cow<'static, str>,
    pub unit: &'static str,
    pub description: Cow<'static, str>,
    pub access: PilotAccess,
}

impl PilotVariable {
    pub fn type_name(&self) -> &'static str {
        match self.access {
            PilotAccess::WaypointIndex => "Integer",
            PilotAccess::MissionScript => "String",
            _ => "Real",
        }
    }

    pub fn causality(&self) -> &'static str {
        match self.access {
            PilotAccess::Input(_) => "input",
            PilotAccess::MissionScript => "parameter",
            _ => "output",
        }
    }

    fn variability(&self) -> &'static str {
        match self.access {
            PilotAccess::Input(_) => "continuous",
            PilotAccess::MissionScript => "fixed",
            // Held between communication points.
            _ => "discrete",
        }
    }
}

/// The same-named BioFish.fmu variable (the pilot's names are its names).
fn fish(name: &str) -> (&'static str, Cow<'static, str>) {
    match vr_of(name).and_then(crate::variables::by_vr) {
        Some(v) => (v.unit, v.description.clone()),
        None => ("", Cow::Borrowed("")),
    }
}

/// Every pilot variable; its position is its value reference.
pub static PILOT_VARIABLES: LazyLock<Vec<PilotVariable>> = LazyLock::new(|| {
    let inputs = INPUT_NAMES.iter().enumerate().map(|(i, &name)| {
        let (unit, description) = fish(name);
        PilotVariable {
            name: Cow::Borrowed(name),
            unit,
            description: Cow::Owned(format!("BioFish.fmu's output: {description}")),
            access: PilotAccess::Input(i),
        }
    });
    let setpoints = (0..6).map(|i| PilotVariable {
        name: Cow::Owned(format!("joint_angle[{}]", i + 1)),
        unit: "rad",
        description: Cow::Owned(format!(
            "Setpoint of relative joint angle q{} for the coming interval (BioFish.fmu's input)",
            i + 1
        )),
        access: PilotAccess::JointAngle(i),
    });
    let (unit, description) = fish("cross_track_error");
    let mission = [
        PilotVariable {
            name: Cow::Borrowed("cross_track_error"),
            unit,
            description,
            access: PilotAccess::CrossTrackError,
        },
        PilotVariable {
            name: Cow::Borrowed("waypoint_index"),
            unit: "",
            description: Cow::Borrowed("Index of the waypoint being steered to (0-based)"),
            access: PilotAccess::WaypointIndex,
        },
        PilotVariable {
            name: Cow::Borrowed("mission_script"),
            unit: "",
            description: Cow::Borrowed(
                "Lua mission script under resources/ or absolute (required)",
            ),
            access: PilotAccess::MissionScript,
        },
    ];
    inputs.chain(setpoints).chain(mission).collect()
});

/// The variable of a value reference.
pub fn by_vr(vr: u32) -> Option<&'static PilotVariable> {
    PILOT_VARIABLES.get(usize::try_from(vr).ok()?)
}

/// What an FMU state of the pilot holds besides the mission's own state.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Guide {
    /// The inputs as last set.
    pub inputs: [f64; 8],
    /// The setpoints as last output, rad.
    pub setpoints: [f64; 6],
    /// The spine commands turned into setpoints.
    pub spine: SpineSetpoints,
}

/// The GUID of BioFishPilot.fmu's model description.
pub fn guid() -> String {
    fnv_guid(&render("").unwrap_or_default())
}

/// BioFishPilot.fmu's modelDescription.xml.
pub fn xml() -> String {
    render(&guid()).unwrap_or_default()
}

fn render(guid: &str) -> io::Result<String> {
    let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
    w.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))?;
    write_description(
        &mut w,
        ("BioFishPilot", MODEL_IDENTIFIER, guid),
        "The guidance of a biofish Lua mission: vehicle outputs in, joint-angle setpoints for BioFish.fmu out",
        |w| {
            let units: Vec<&str> = PILOT_VARIABLES.iter().map(|v| v.unit).collect();
            write_units_named(w, &units)?;
            w.create_element("DefaultExperiment")
                .with_attributes([
                    ("startTime", "0"),
                    ("stopTime", "20"),
                    ("stepSize", "0.5"),
                ])
                .write_empty()?;
            w.create_element("ModelVariables").write_inner_content(|w| {
                for (vr, v) in PILOT_VARIABLES.iter().enumerate() {
                    let vr = vr.to_string();
                    let mut attrs = vec![
                        ("name", v.name.as_ref()),
                        ("valueReference", vr.as_str()),
                        ("description", v.description.as_ref()),
                        ("causality", v.causality()),
                        ("variability", v.variability()),
                    ];
                    if v.causality() == "parameter" {
                        attrs.push(("initial", "exact"));
                    }
                    let zero = format_real(0.0);
                    let mut inner: Vec<(&str, &str)> = Vec::new();
                    if !v.unit.is_empty() {
                        inner.push(("unit", v.unit));
                    }
                    match v.access {
                        PilotAccess::Input(_) => inner.push(("start", zero.as_str())),
                        PilotAccess::MissionScript => inner.push(("start", "")),
                        _ => {}
                    }
                    w.create_element("ScalarVariable")
                        .with_attributes(attrs)
                        .write_inner_content(|w| {
                            w.create_element(v.type_name())
                                .with_attributes(inner)
                                .write_empty()?;
                            Ok(())
                        })?;
                }
                Ok(())
            })?;
            let outputs: Vec<String> = PILOT_VARIABLES
                .iter()
                .enumerate()
                .filter(|(_, v)| v.causality() == "output")
                .map(|(i, _)| (i + 1).to_string())
                .collect();
            write_model_structure(w, &outputs)
        },
    )?;
    let mut text = String::from_utf8(w.into_inner()).map_err(io::Error::other)?;
    text.push('\n');
    Ok(text)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inputs_and_outputs_are_named_as_biofish_fmu_declares_them() {
        for v in PILOT_VARIABLES.iter() {
            if v.causality() == "parameter" {
                continue;
            }
            let fish = crate::variables::VARIABLES
                .iter()
                .find(|f| f.name == v.name)
                .unwrap_or_else(|| panic!("{} is not a BioFish.fmu variable", v.name));
            // The pilot's inputs are the fish's outputs and the reverse,
            // except the mission outputs, which both declare as outputs.
            let expected = match v.access {
                PilotAccess::Input(_) => "output",
                PilotAccess::JointAngle(_) => "input",
                _ => "output",
            };
            assert_eq!(fish.causality(), expected, "{}", v.name);
            assert_eq!(fish.unit, v.unit, "{}", v.name);
        }
    }

    #[test]
    fn the_two_fmus_have_different_guids() {
        assert_ne!(guid(), crate::model_description::guid());
        assert!(xml().contains(&format!("guid=\"{}\"", guid())));
        assert!(xml().contains("modelIdentifier=\"BioFishPilot\""));
    }
}
