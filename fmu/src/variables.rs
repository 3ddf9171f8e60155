//! The variable table: the single source of the FMU's variables.
//!
//! Value references are the positions in [`VARIABLES`]: the six joint-angle
//! inputs, then the outputs of the library's output schema
//! (`biofish::outputs::OUTPUTS`, those whose `sinks.fmu` is set, in schema
//! order), then the parameters. modelDescription.xml, the docs' variable table
//! and every `fmi2Get*`/`fmi2Set*` call are derived from it. Adding a
//! parameter is one line here, an output one line in the schema (append either,
//! so that existing value references stay put).

use std::borrow::Cow;
use std::sync::LazyLock;

use biofish::outputs::{self, Group, Kind, OutputSpec, Sample};

use crate::parameters::Parameters;

/// Largest joint-angle setpoint accepted, rad: the ±60° navigation limit
/// [`biofish::control::NAVIGATION_LIMIT`].
pub const JOINT_ANGLE_LIMIT: f64 = biofish::control::NAVIGATION_LIMIT;

/// Largest ambient current accepted (its speed), m/s: [`biofish::coupling::MAX_SPEED`].
pub const CURRENT_LIMIT: f64 = biofish::coupling::MAX_SPEED;

/// An FMI enumeration type: items numbered from 1.
pub struct EnumType {
    pub name: &'static str,
    pub description: &'static str,
    pub items: &'static [(&'static str, &'static str)],
}

pub static DRAG_MODEL: EnumType = EnumType {
    name: "DragModel",
    description: "Skin-friction model added to the inviscid loads",
    items: &[
        ("paper", "No friction: the seed paper's inviscid model"),
        ("ittc57", "ITTC-57 friction line times a form factor"),
    ],
};

pub static COUPLING_SCHEME: EnumType = EnumType {
    name: "CouplingScheme",
    description: "Fluid-structure coupling scheme",
    items: &[
        (
            "added_mass_implicit",
            "Added mass solved with the structure (stable for any mass ratio)",
        ),
        ("explicit", "Explicit staggered scheme: loads lag one step"),
    ],
};

/// Items in the order of `parameters::INTEGRATORS`.
pub static INTEGRATOR: EnumType = EnumType {
    name: "Integrator",
    description: "Time integrator of the structure",
    items: &[
        ("explicit_euler", "Explicit Euler"),
        ("semi_implicit_euler", "Semi-implicit (symplectic) Euler"),
        ("heun", "Heun's second-order method"),
        ("rk4", "Classical fourth-order Runge-Kutta"),
        (
            "linearly_implicit_midpoint",
            "Linearly implicit midpoint rule: stiff tail springs implicit",
        ),
        (
            "linearly_implicit_euler",
            "Linearly implicit Euler: stiff tail springs implicit, one flow solve a step (first order)",
        ),
        (
            "linearly_implicit_midpoint_start",
            "Implicit midpoint on the tail springs, loads at the step's start: one flow solve a step (first order)",
        ),
        (
            "predicted_midpoint",
            "Linearly implicit midpoint with one stage placed by the last step's acceleration: two flow solves a step (second order)",
        ),
        (
            "extrapolated_midpoint",
            "The predicted midpoint with its stage's fluid loads extrapolated from the last two flow solves: one flow solve a step",
        ),
    ],
};

/// The enumeration types the table uses.
pub static ENUM_TYPES: [&EnumType; 3] = [&DRAG_MODEL, &COUPLING_SCHEME, &INTEGRATOR];

type RealGet = fn(&Parameters) -> f64;
type RealSet = fn(&mut Parameters, f64);
type IntGet = fn(&Parameters) -> i32;
type IntSet = fn(&mut Parameters, i32);
type StrGet = fn(&Parameters) -> &str;
type StrSet = fn(&mut Parameters, &str);

/// How a variable is read and written; this fixes its type and causality.
#[derive(Clone, Copy)]
pub enum Access {
    /// Real input: setpoint of joint angle `q_(i+1)`.
    JointAngle(usize),
    /// Real input: the ambient current, inertial x (0) or y (1).
    Current(usize),
    /// Element `.1` (0-based) of an output of the schema.
    Output(&'static OutputSpec, usize),
    RealParameter(RealGet, RealSet),
    IntegerParameter(IntGet, IntSet),
    EnumParameter(&'static EnumType, IntGet, IntSet),
    StringParameter(StrGet, StrSet),
}

/// The FMI base type of a variable.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Type {
    Real,
    Integer,
    Enumeration,
    String,
}

impl Type {
    pub fn name(self) -> &'static str {
        match self {
            Type::Real => "Real",
            Type::Integer => "Integer",
            Type::Enumeration => "Enumeration",
            Type::String => "String",
        }
    }
}

/// One scalar variable.
#[derive(Clone)]
pub struct Variable {
    pub name: Cow<'static, str>,
    /// SI unit as declared in UnitDefinitions; "" for none.
    pub unit: &'static str,
    pub description: Cow<'static, str>,
    pub access: Access,
}

impl Variable {
    pub fn ty(&self) -> Type {
        match self.access {
            Access::JointAngle(_) | Access::Current(_) | Access::RealParameter(..) => Type::Real,
            Access::Output(spec, _) if spec.kind == Kind::Real => Type::Real,
            Access::Output(..) | Access::IntegerParameter(..) => Type::Integer,
            Access::EnumParameter(..) => Type::Enumeration,
            Access::StringParameter(..) => Type::String,
        }
    }

    /// `fmi2Get/SetInteger` serve Integer and Enumeration variables.
    pub fn is_integer_like(&self) -> bool {
        matches!(self.ty(), Type::Integer | Type::Enumeration)
    }

    pub fn causality(&self) -> &'static str {
        match self.access {
            Access::JointAngle(_) | Access::Current(_) => "input",
            Access::Output(..) => "output",
            _ => "parameter",
        }
    }

    pub fn is_output(&self) -> bool {
        self.causality() == "output"
    }

    pub fn is_parameter(&self) -> bool {
        self.causality() == "parameter"
    }

    pub fn variability(&self) -> &'static str {
        match self.access {
            Access::JointAngle(_) | Access::Current(_) => "continuous",
            Access::Output(..) if self.ty() == Type::Real => "continuous",
            Access::Output(..) => "discrete",
            _ => "fixed",
        }
    }

    /// Declared range (inputs only).
    pub fn range(&self) -> Option<(f64, f64)> {
        match self.access {
            Access::JointAngle(_) => Some((-JOINT_ANGLE_LIMIT, JOINT_ANGLE_LIMIT)),
            Access::Current(_) => Some((-CURRENT_LIMIT, CURRENT_LIMIT)),
            _ => None,
        }
    }

    /// The start value as written in modelDescription.xml (inputs and parameters).
    pub fn start(&self, defaults: &Parameters) -> Option<String> {
        match self.access {
            Access::JointAngle(_) | Access::Current(_) => Some(format_real(0.0)),
            Access::RealParameter(get, _) => Some(format_real(get(defaults))),
            Access::IntegerParameter(get, _) | Access::EnumParameter(_, get, _) => {
                Some(get(defaults).to_string())
            }
            Access::StringParameter(get, _) => Some(get(defaults).to_owned()),
            Access::Output(..) => None,
        }
    }

    /// The value of an output (`None` for other variables).
    pub fn read(&self, sample: &Sample) -> Option<f64> {
        match self.access {
            Access::Output(spec, i) => Some((spec.get)(sample, i)),
            _ => None,
        }
    }
}

/// A real in the shortest form that parses back to the same bits.
pub fn format_real(x: f64) -> String {
    let s = format!("{x:?}");
    s.strip_suffix(".0").map(str::to_owned).unwrap_or(s)
}

const fn var(
    name: &'static str,
    unit: &'static str,
    description: &'static str,
    access: Access,
) -> Variable {
    Variable {
        name: Cow::Borrowed(name),
        unit,
        description: Cow::Borrowed(description),
        access,
    }
}

fn count(n: usize) -> i32 {
    i32::try_from(n).unwrap_or(i32::MAX)
}

/// An Integer output's value: the schema's getters return exact integers as `f64`.
pub fn to_integer(x: f64) -> i32 {
    // `as` saturates (and maps NaN to 0); counts stay far below i32::MAX.
    x as i32
}

use Access::{EnumParameter, IntegerParameter, JointAngle, RealParameter, StringParameter};

/// Every variable; its position is its value reference.
pub static VARIABLES: LazyLock<Vec<Variable>> = LazyLock::new(|| {
    let outputs = outputs::fmu_outputs().map(|(spec, i)| Variable {
        name: Cow::Owned(spec.element_name(i)),
        unit: spec.unit,
        description: Cow::Owned(output_description(spec, i)),
        access: Access::Output(spec, i),
    });
    INPUTS
        .iter()
        .cloned()
        .chain(outputs)
        .chain(PARAMETERS.iter().cloned())
        .chain(CURRENT_INPUTS.iter().cloned())
        .chain(SNAPSHOT_PARAMETERS.iter().cloned())
        .collect()
});

/// An output's description in the model description: the schema's, with the
/// FMU's conventions for indices and missions.
fn output_description(spec: &OutputSpec, i: usize) -> String {
    let mut text = spec.element_description(i);
    let mut notes = Vec::new();
    if spec.kind == Kind::Index {
        notes.push("0-based");
    }
    if spec.group == Group::Mission {
        notes.push("0 without a mission");
    }
    if !notes.is_empty() {
        text.push_str(&format!(" ({})", notes.join("; ")));
    }
    text
}

/// The joint-angle setpoints, value references 0 to 5.
#[rustfmt::skip]
static INPUTS: &[Variable] = &[
    var("joint_angle[1]", "rad", "Setpoint of relative joint angle q1 (servo-followed, SpineCommand::JointAngles)", JointAngle(0)),
    var("joint_angle[2]", "rad", "Setpoint of relative joint angle q2", JointAngle(1)),
    var("joint_angle[3]", "rad", "Setpoint of relative joint angle q3", JointAngle(2)),
    var("joint_angle[4]", "rad", "Setpoint of relative joint angle q4", JointAngle(3)),
    var("joint_angle[5]", "rad", "Setpoint of relative joint angle q5", JointAngle(4)),
    var("joint_angle[6]", "rad", "Setpoint of relative joint angle q6", JointAngle(5)),
];

/// The ambient current, appended after the parameters: value references 62 and 63.
#[rustfmt::skip]
static CURRENT_INPUTS: &[Variable] = &[
    var("current_u", "m/s", "Ambient current, inertial x: uniform; a new value is reached linearly over the next internal step, then held", Access::Current(0)),
    var("current_v", "m/s", "Ambient current, inertial y (as current_u)", Access::Current(1)),
];

/// The parameters, after the outputs.
#[rustfmt::skip]
static PARAMETERS: &[Variable] = &[
    var("mass", "kg", "Vehicle mass", RealParameter(|p| p.config.mass, |p, v| p.config.mass = v)),
    var("inertia", "kg.m2", "Yaw inertia about the centre of mass", RealParameter(|p| p.config.inertia, |p, v| p.config.inertia = v)),
    var("com_fraction", "", "Centre of mass behind the leading edge, fraction of chord", RealParameter(|p| p.config.com_fraction, |p, v| p.config.com_fraction = v)),
    var("chord", "m", "Body length", RealParameter(|p| p.config.chord, |p, v| p.config.chord = v)),
    var("span", "m", "Span turning 2-D loads per unit span into forces", RealParameter(|p| p.config.span, |p, v| p.config.span = v)),
    var("fluid_density", "kg/m3", "Fluid density", RealParameter(|p| p.config.fluid_density, |p, v| p.config.fluid_density = v)),
    var("panels", "", "Number of surface panels (at least 16)", IntegerParameter(|p| count(p.config.panels), |p, v| p.config.panels = usize::try_from(v).unwrap_or(0))),
    var("dt", "s", "Internal time step", RealParameter(|p| p.config.dt, |p, v| p.config.dt = v)),
    var("tail_stiffness", "N.m/rad", "Torsional stiffness of each tail joint", RealParameter(|p| p.config.tail_stiffness, |p, v| p.config.tail_stiffness = v)),
    var("tail_damping", "N.m.s/rad", "Torsional damping of each tail joint", RealParameter(|p| p.config.tail_damping, |p, v| p.config.tail_damping = v)),
    var("initial_speed", "m/s", "Initial forward speed", RealParameter(|p| p.config.initial_speed, |p, v| p.config.initial_speed = v)),
    var("initial_heading", "rad", "Initial heading (body pitch)", RealParameter(|p| p.config.initial_heading, |p, v| p.config.initial_heading = v)),
    var("initial_x", "m", "Initial leading-edge x", RealParameter(|p| p.config.initial_x, |p, v| p.config.initial_x = v)),
    var("initial_y", "m", "Initial leading-edge y", RealParameter(|p| p.config.initial_y, |p, v| p.config.initial_y = v)),
    var("drag_model", "", "Skin-friction model", EnumParameter(&DRAG_MODEL, |p| p.drag_model, |p, v| p.drag_model = v)),
    var("drag_form_factor", "", "ITTC-57 form factor (drag_model = ittc57)", RealParameter(|p| p.drag_form_factor, |p, v| p.drag_form_factor = v)),
    var("drag_kinematic_viscosity", "m2/s", "Kinematic viscosity (drag_model = ittc57)", RealParameter(|p| p.drag_kinematic_viscosity, |p, v| p.drag_kinematic_viscosity = v)),
    var("coupling", "", "Fluid-structure coupling scheme", EnumParameter(&COUPLING_SCHEME, |p| p.coupling, |p, v| p.coupling = v)),
    var("servo_frequency", "rad/s", "Natural frequency of the critically damped joint servo", RealParameter(|p| p.config.servo_frequency, |p, v| p.config.servo_frequency = v)),
    var("mission_script", "", "Lua mission script under resources/ (\"\" for none)", StringParameter(|p| &p.mission_script, |p, v| p.mission_script = v.to_owned())),
    var("integrator", "", "Time integrator of the structure; only the linearly implicit ones (the midpoint rule, its predicted and extrapolated (the default) one-stage forms and the one-stage linearly implicit Euler and start-evaluated midpoint) are stable with the stiff default tail", EnumParameter(&INTEGRATOR, |p| p.integrator, |p, v| p.integrator = v)),
    // The three enumerations again as Integers, for importers that ignore
    // Enumeration variables (libcosim): the same parameter, the same values.
    var("drag_model_code", "", "drag_model as an Integer (for libcosim): 1 = paper, 2 = ittc57", IntegerParameter(|p| p.drag_model, |p, v| p.drag_model = v)),
    var("coupling_code", "", "coupling as an Integer (for libcosim): 1 = added_mass_implicit, 2 = explicit", IntegerParameter(|p| p.coupling, |p, v| p.coupling = v)),
    var("integrator_code", "", "integrator as an Integer (for libcosim): 1 = explicit_euler, 2 = semi_implicit_euler, 3 = heun, 4 = rk4, 5 = linearly_implicit_midpoint, 6 = linearly_implicit_euler, 7 = linearly_implicit_midpoint_start, 8 = predicted_midpoint, 9 = extrapolated_midpoint", IntegerParameter(|p| p.integrator, |p, v| p.integrator = v)),
];

/// The snapshot parameters (docs/fmu.md, "Snapshots"), appended after the
/// ambient current: value references 64 and 65.
#[rustfmt::skip]
static SNAPSHOT_PARAMETERS: &[Variable] = &[
    var("snapshot_interval", "s", "Interval of the body-and-wake snapshots written to snapshot_file (0: none)", RealParameter(|p| p.snapshot_interval, |p, v| p.snapshot_interval = v)),
    var("snapshot_file", "", "Snapshot file (JSON lines, docs/outputs.md), relative to the process's working directory (\"\": none)", StringParameter(|p| &p.snapshot_file, |p, v| p.snapshot_file = v.to_owned())),
];

/// The variable of a value reference.
pub fn by_vr(vr: u32) -> Option<&'static Variable> {
    VARIABLES.get(usize::try_from(vr).ok()?)
}

/// The value reference of a variable name.
pub fn vr_of(name: &str) -> Option<u32> {
    VARIABLES
        .iter()
        .position(|v| v.name == name)
        .and_then(|i| u32::try_from(i).ok())
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::HashSet;

    #[test]
    fn names_are_unique() {
        let mut seen = HashSet::new();
        for v in VARIABLES.iter() {
            assert!(seen.insert(v.name.as_ref()), "duplicate {}", v.name);
        }
    }

    #[test]
    fn the_issue_variables_are_declared() {
        let mut names: Vec<String> = [
            "x",
            "y",
            "theta",
            "u",
            "v",
            "omega",
            "speed",
            "force_x",
            "force_y",
            "moment",
            "power",
            "wake_vortices",
            "mass",
            "inertia",
            "com_fraction",
            "chord",
            "span",
            "fluid_density",
            "panels",
            "dt",
            "tail_stiffness",
            "tail_damping",
            "initial_speed",
            "initial_heading",
            "drag_model",
            "coupling",
            "servo_frequency",
            "mission_script",
            "cross_track_error",
            "waypoint_index",
        ]
        .map(String::from)
        .to_vec();
        names.extend((1..=6).map(|i| format!("joint_angle[{i}]")));
        names.extend((1..=6).map(|i| format!("joint_torque[{i}]")));
        names.extend((1..=10).map(|i| format!("tail_angle[{i}]")));
        for n in names {
            assert!(vr_of(&n).is_some(), "{n} missing");
        }
    }

    #[test]
    fn output_value_references_stay_where_importers_know_them() {
        // Regression: the outputs moved to the schema; their VRs did not.
        for (name, vr) in [
            ("x", 6),
            ("omega", 11),
            ("joint_torque[1]", 13),
            ("tail_angle[10]", 28),
            ("power", 32),
            ("wake_vortices", 33),
            ("cross_track_error", 34),
            ("waypoint_index", 35),
            ("tail_root_angle", 36),
            ("energy", 37),
            ("mass", 38),
            ("integrator", 58),
            ("drag_model_code", 59),
            ("coupling_code", 60),
            ("integrator_code", 61),
            ("current_u", 62),
            ("current_v", 63),
        ] {
            assert_eq!(vr_of(name), Some(vr), "{name}");
        }
        assert_eq!(by_vr(33).map(Variable::ty), Some(Type::Integer));
        assert_eq!(by_vr(36).map(Variable::ty), Some(Type::Real));
    }

    #[test]
    fn the_snapshot_parameters_have_their_reserved_value_references() {
        assert_eq!(vr_of("snapshot_interval"), Some(64));
        assert_eq!(vr_of("snapshot_file"), Some(65));
        assert_eq!(by_vr(64).map(Variable::ty), Some(Type::Real));
        assert_eq!(by_vr(65).map(Variable::ty), Some(Type::String));
    }

    #[test]
    fn each_enumeration_has_an_integer_twin_listing_its_items() {
        for (enumeration, code) in [
            ("drag_model", "drag_model_code"),
            ("coupling", "coupling_code"),
            ("integrator", "integrator_code"),
        ] {
            let e = by_vr(vr_of(enumeration).unwrap()).unwrap();
            let c = by_vr(vr_of(code).unwrap()).unwrap();
            let Access::EnumParameter(t, get_e, _) = e.access else {
                panic!("{enumeration} is not an enumeration")
            };
            let Access::IntegerParameter(get_c, set_c) = c.access else {
                panic!("{code} is not an Integer")
            };
            for (i, (item, _)) in t.items.iter().enumerate() {
                assert!(
                    c.description.contains(&format!("{} = {item}", i + 1)),
                    "{code}"
                );
                let mut p = Parameters::default();
                set_c(&mut p, i as i32 + 1);
                assert_eq!((get_e(&p), get_c(&p)), (i as i32 + 1, i as i32 + 1));
            }
        }
    }

    #[test]
    fn every_joint_angle_input_has_its_own_index() {
        let indices: Vec<usize> = VARIABLES
            .iter()
            .filter_map(|v| match v.access {
                Access::JointAngle(i) => Some(i),
                _ => None,
            })
            .collect();
        assert_eq!(indices, vec![0, 1, 2, 3, 4, 5]);
    }

    #[test]
    fn integrator_items_follow_the_parameter_order() {
        assert_eq!(INTEGRATOR.items.len(), crate::parameters::INTEGRATORS.len());
        let p = Parameters {
            integrator: 4,
            ..Parameters::default()
        };
        assert_eq!(
            p.to_config().unwrap().integrator,
            biofish::dynamics::Integrator::Rk4
        );
        assert_eq!(Parameters::default().integrator, 9);
    }

    #[test]
    fn descriptions_quote_the_library_limits() {
        // Descriptions are static text; they must agree with the constants the
        // checks use.
        let panels = VARIABLES.iter().find(|v| v.name == "panels").unwrap();
        let bound = format!("at least {}", biofish::geometry::MIN_SKIN_PANELS);
        assert!(
            panels.description.contains(&bound),
            "{}",
            panels.description
        );
        assert_eq!(
            JOINT_ANGLE_LIMIT.to_degrees().round(),
            biofish::control::NAVIGATION_LIMIT_DEG
        );
    }

    #[test]
    fn reals_format_to_the_same_bits() {
        for x in [0.0, 10.0, 0.0025, 1.14, 0.1217, 1e-6, -JOINT_ANGLE_LIMIT] {
            assert_eq!(
                format_real(x).parse::<f64>().unwrap().to_bits(),
                x.to_bits()
            );
        }
        assert_eq!(format_real(10.0), "10");
    }
}
