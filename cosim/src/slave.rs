//! One FMU instance of a system, through the `fmi` crate: its variables by
//! name, typed get/set, steps and FMU states, every failure turned into a
//! [`CosimError`] carrying the instance name and the FMU's log messages.

use std::collections::HashMap;
use std::ffi::CString;

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, FmuState, InstanceCS};
use fmi::fmi2::schema::{Causality, ScalarVariableElement, Variability};
use fmi::fmi2::{Fmi2Error, Fmi2Res};
use fmi::traits::{FmiImport, FmiStatus};

use crate::error::CosimError;
use crate::logsink;
use crate::system::FmuSpec;
use crate::value::{Kind, Value};

/// A variable of an FMU as the master needs it.
#[derive(Clone, Debug)]
pub struct Var {
    /// Its name.
    pub name: String,
    /// Value reference.
    pub vr: u32,
    /// Base type.
    pub kind: Kind,
    /// Causality.
    pub causality: Causality,
    /// Variability (FMI 2.0 default: continuous).
    pub variability: Variability,
}

impl Var {
    /// `input`, `output`, `parameter`, ... as in modelDescription.xml.
    pub fn causality_name(&self) -> &'static str {
        match self.causality {
            Causality::Parameter => "parameter",
            Causality::CalculatedParameter => "calculatedParameter",
            Causality::Input => "input",
            Causality::Output => "output",
            Causality::Local => "local",
            Causality::Independent => "independent",
        }
    }

    /// The causality with its article: `an input`, `a parameter`.
    pub fn causality_phrase(&self) -> String {
        let name = self.causality_name();
        let article = if name.starts_with(['a', 'e', 'i', 'o', 'u']) {
            "an"
        } else {
            "a"
        };
        format!("{article} {name}")
    }

    /// True for a variable a master may change while stepping: an input or a
    /// tunable parameter.
    pub fn settable_while_stepping(&self) -> bool {
        self.causality == Causality::Input
            || (self.causality == Causality::Parameter && self.variability == Variability::Tunable)
    }
}

/// A loaded, instantiated FMU. The instance is declared before the import so
/// that it is freed before the unpacked FMU (and its resources) is removed.
pub struct Slave {
    /// Instance name.
    pub name: String,
    /// The FMU file name (for messages).
    pub file: String,
    instance: InstanceCS,
    import: Fmi2Import,
    vars: HashMap<String, Var>,
    /// Declared `canGetAndSetFMUstate`.
    pub can_get_set_state: bool,
    state: Option<FmuState>,
    /// Warnings and other non-error messages of the FMU, in order.
    pub log: Vec<String>,
}

/// The status name of an `fmi` crate error.
pub fn status_name(e: &Fmi2Error) -> String {
    match e {
        Fmi2Error::Discard => "fmi2Discard".into(),
        Fmi2Error::Error => "fmi2Error".into(),
        Fmi2Error::Fatal => "fmi2Fatal".into(),
        other => other.to_string(),
    }
}

/// Messages logged before an instance exists (loading, instantiation).
fn drain_text() -> Vec<String> {
    logsink::take().into_iter().map(|m| m.text).collect()
}

impl Slave {
    /// Unpacks and instantiates the FMU of `spec` (Co-Simulation).
    pub fn load(spec: &FmuSpec) -> Result<Slave, CosimError> {
        logsink::install();
        let file = spec
            .path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_else(|| spec.path.display().to_string());
        let fail = |message: String| CosimError::Load {
            instance: spec.name.clone(),
            path: spec.path.display().to_string(),
            message,
        };
        if !spec.path.is_file() {
            return Err(fail("no such file".into()));
        }
        let import: Fmi2Import =
            fmi::import::from_path(&spec.path).map_err(|e| fail(e.to_string()))?;
        let md = import.model_description();
        let Some(cs) = md.co_simulation.as_ref() else {
            return Err(fail(
                "not a Co-Simulation FMU (no <CoSimulation> element)".into(),
            ));
        };
        let can_get_set_state = cs.can_get_and_set_fmu_state.unwrap_or(false);
        let mut vars = HashMap::new();
        for v in md.get_model_variables() {
            let kind = match v.elem {
                ScalarVariableElement::Real(_) => Kind::Real,
                ScalarVariableElement::Integer(_) => Kind::Integer,
                ScalarVariableElement::Boolean(_) => Kind::Boolean,
                ScalarVariableElement::String => Kind::String,
                ScalarVariableElement::Enumeration => Kind::Enumeration,
            };
            vars.insert(
                v.name.clone(),
                Var {
                    name: v.name.clone(),
                    vr: v.value_reference,
                    kind,
                    causality: v.causality.clone(),
                    variability: v.variability.clone().unwrap_or(Variability::Continuous),
                },
            );
        }
        let instance = import
            .instantiate_cs(&spec.name, false, false)
            .map_err(|e| {
                let log = drain_text();
                fail(if log.is_empty() {
                    e.to_string()
                } else {
                    format!("{e}: {}", log.join("; "))
                })
            })?;
        Ok(Slave {
            name: spec.name.clone(),
            file,
            instance,
            import,
            vars,
            can_get_set_state,
            state: None,
            log: Vec::new(),
        })
    }

    /// The variable called `name`.
    pub fn var(&self, name: &str) -> Option<&Var> {
        self.vars.get(name)
    }

    /// Every output, sorted by value reference.
    pub fn outputs(&self) -> Vec<Var> {
        let mut out: Vec<Var> = self
            .vars
            .values()
            .filter(|v| v.causality == Causality::Output)
            .cloned()
            .collect();
        out.sort_by_key(|v| v.vr);
        out
    }

    /// The model identifier's FMU file, for messages: `fish (BioFish.fmu)`.
    pub fn label(&self) -> String {
        format!("{} ({})", self.name, self.file)
    }

    /// The unpacked FMU's model description.
    pub fn model_description(&self) -> &fmi::fmi2::schema::Fmi2ModelDescription {
        self.import.model_description()
    }

    /// Checks the result of one FMI call: warnings are kept in [`Slave::log`],
    /// a failure becomes [`CosimError::Fmu`] with the call's messages.
    fn check<T>(
        &mut self,
        call: &str,
        time: f64,
        r: Result<T, Fmi2Error>,
    ) -> Result<T, CosimError> {
        let messages = logsink::take();
        match r {
            Ok(v) => {
                for m in messages {
                    self.log.push(format!("{}: {}", m.instance, m.text));
                }
                Ok(v)
            }
            Err(e) => Err(CosimError::Fmu {
                instance: self.name.clone(),
                call: call.to_string(),
                status: status_name(&e),
                time,
                log: messages.into_iter().map(|m| m.text).collect(),
            }),
        }
    }

    /// Sets one variable (its value already of the variable's type).
    pub fn set(&mut self, var: &Var, value: &Value, time: f64) -> Result<(), CosimError> {
        let vr = [var.vr];
        let r = match value {
            Value::Real(x) => self.instance.set_real(&vr, &[*x]).map(drop),
            Value::Integer(i) => self.instance.set_integer(&vr, &[*i]).map(drop),
            Value::Boolean(b) => self.instance.set_boolean(&vr, &[i32::from(*b)]).map(drop),
            Value::String(s) => match CString::new(s.as_str()) {
                Ok(c) => self.instance.set_string(&vr, &[c]),
                Err(_) => Err(Fmi2Error::Error),
            },
        };
        let call = format!("fmi2Set{} of {}", var.kind.wire().name(), var.name);
        self.check(&call, time, r)
    }

    /// Reads one variable.
    pub fn get(&mut self, var: &Var, time: f64) -> Result<Value, CosimError> {
        let vr = [var.vr];
        let r = match var.kind.wire() {
            Kind::Real => {
                let mut v = [0.0];
                self.instance
                    .get_real(&vr, &mut v)
                    .map(|_| Value::Real(v[0]))
            }
            Kind::Integer | Kind::Enumeration => {
                let mut v = [0];
                self.instance
                    .get_integer(&vr, &mut v)
                    .map(|_| Value::Integer(v[0]))
            }
            Kind::Boolean => {
                let mut v = [0];
                self.instance
                    .get_boolean(&vr, &mut v)
                    .map(|_| Value::Boolean(v[0] != 0))
            }
            Kind::String => {
                let mut v = [CString::default()];
                self.instance
                    .get_string(&vr, &mut v)
                    .map(|_| Value::String(v[0].to_string_lossy().into_owned()))
            }
        };
        let call = format!("fmi2Get{} of {}", var.kind.wire().name(), var.name);
        self.check(&call, time, r)
    }

    /// `fmi2SetupExperiment` and `fmi2EnterInitializationMode`.
    pub fn enter_initialization(&mut self, start: f64, stop: f64) -> Result<(), CosimError> {
        let r = self.instance.setup_experiment(None, start, Some(stop));
        self.check("fmi2SetupExperiment", start, r)?;
        let r = self.instance.enter_initialization_mode();
        self.check("fmi2EnterInitializationMode", start, r)
            .map(drop)
    }

    /// `fmi2ExitInitializationMode`.
    pub fn exit_initialization(&mut self, start: f64) -> Result<(), CosimError> {
        let r = self.instance.exit_initialization_mode();
        self.check("fmi2ExitInitializationMode", start, r).map(drop)
    }

    /// `fmi2DoStep(t, h)`: `Ok(true)` when done, `Ok(false)` on fmi2Discard
    /// (the messages in the returned log), an error otherwise.
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<Result<(), Vec<String>>, CosimError> {
        let r = self.instance.do_step(t, h, true);
        if matches!(r, Err(Fmi2Error::Discard)) {
            return Ok(Err(logsink::take().into_iter().map(|m| m.text).collect()));
        }
        let r: Result<Fmi2Res, Fmi2Error> = r;
        self.check("fmi2DoStep", t, r).map(|_| Ok(()))
    }

    /// Saves the FMU state into this slave's one state slot.
    pub fn save_state(&mut self, t: f64) -> Result<(), CosimError> {
        let r = match &self.state {
            Some(s) => self.instance.update_fmu_state(s).ok().map(drop),
            None => self.instance.get_fmu_state().map(|s| {
                self.state = Some(s);
            }),
        };
        self.check("fmi2GetFMUstate", t, r)
    }

    /// Restores the state saved by [`Slave::save_state`].
    pub fn restore_state(&mut self, t: f64) -> Result<(), CosimError> {
        let r = match &self.state {
            Some(s) => self.instance.set_fmu_state(s).ok().map(drop),
            None => Err(Fmi2Error::Error),
        };
        self.check("fmi2SetFMUstate", t, r)
    }

    /// `fmi2Terminate` (errors ignored: the run is over).
    pub fn terminate(&mut self) {
        let _ = self.instance.terminate();
        for m in logsink::take() {
            self.log.push(format!("{}: {}", m.instance, m.text));
        }
    }
}
