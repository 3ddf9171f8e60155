//! One FMU instance: the safe Rust behind every `fmi2*` call.
//!
//! The FFI layer turns C arguments into Rust values and calls one method here;
//! each method checks the call sequence ([`Function::allowed`]), does the work,
//! logs what the importer should know and returns the [`Status`].

use std::ffi::CString;
use std::path::PathBuf;

use biofish::coupling::{CouplingError, Simulation, SpineCommand};

use crate::logger::Logger;
use crate::model::Model;
use crate::parameters::Parameters;
use crate::state::{Function, State};
use crate::stepping::{next_substep, ABSORB};
use crate::variables::{self, Access, Variable, JOINT_ANGLE_LIMIT};
use crate::{model_description, uri, Status};

/// An FMU state handed out by `fmi2GetFMUstate`: a full copy of the [`Model`].
pub struct Snapshot(pub Model);

/// A Co-Simulation slave.
pub struct Instance {
    name: String,
    logger: Logger,
    resources: Option<PathBuf>,
    model: Model,
    /// Storage behind the pointers returned by the last `fmi2GetString`.
    strings: Vec<CString>,
}

/// What `fmi2Instantiate` was given, in Rust types.
pub struct InstantiateArgs<'a> {
    pub name: Option<&'a str>,
    /// `fmi2Type`: 0 Model Exchange, 1 Co-Simulation.
    pub fmu_type: i32,
    pub guid: Option<&'a str>,
    pub resource_location: Option<&'a str>,
}

impl Instance {
    /// `fmi2Instantiate`. On error the reason has been logged.
    pub fn instantiate(args: InstantiateArgs, mut logger: Logger) -> Option<Instance> {
        let name = match args.name {
            Some(n) if !n.trim().is_empty() => n.to_owned(),
            _ => {
                logger.status(
                    Status::Error,
                    "fmi2Instantiate: instanceName must be a non-empty string",
                );
                return None;
            }
        };
        if args.fmu_type != 1 {
            logger.status(
                Status::Error,
                &format!("fmi2Instantiate: fmuType {} is not supported: BioFish is a Co-Simulation FMU (fmi2CoSimulation = 1)", args.fmu_type),
            );
            return None;
        }
        let guid = model_description::guid();
        if args.guid != Some(guid.as_str()) {
            logger.status(
                Status::Error,
                &format!(
                    "fmi2Instantiate: wrong GUID {:?}: this binary is {guid}; the modelDescription.xml does not belong to it",
                    args.guid.unwrap_or("(null)")
                ),
            );
            return None;
        }
        let resources = match args.resource_location {
            None | Some("") => None,
            Some(location) => match uri::resource_dir(location) {
                Ok(dir) => {
                    if !dir.is_dir() {
                        logger.status(
                            Status::Warning,
                            &format!(
                                "fmi2Instantiate: resource directory {} does not exist",
                                dir.display()
                            ),
                        );
                    }
                    Some(dir)
                }
                Err(e) => {
                    logger.status(Status::Error, &format!("fmi2Instantiate: {e}"));
                    return None;
                }
            },
        };
        logger.event(&format!("fmi2Instantiate: instance \"{name}\" created"));
        Some(Instance {
            name,
            logger,
            resources,
            model: Model::default(),
            strings: Vec::new(),
        })
    }

    pub fn name(&self) -> &str {
        &self.name
    }

    pub fn state(&self) -> State {
        self.model.state
    }

    /// The resources directory, when the importer gave one.
    pub fn resources(&self) -> Option<&std::path::Path> {
        self.resources.as_deref()
    }

    /// Refuses a call outside its allowed states with "Illegal call sequence".
    pub fn check(&mut self, f: Function) -> Result<(), Status> {
        let state = self.model.state;
        if f.allowed().contains(state) {
            Ok(())
        } else {
            Err(self.fail(
                Status::Error,
                format!(
                    "{}: Illegal call sequence: not allowed in state {}",
                    f.c_name(),
                    state.name()
                ),
            ))
        }
    }

    /// Logs `message` with `status` and returns `status`.
    pub fn fail(&mut self, status: Status, message: impl AsRef<str>) -> Status {
        self.logger.status(status, message.as_ref());
        status
    }

    /// After a panic was caught at the boundary: the instance is in error.
    pub fn on_panic(&mut self, f: &str) -> Status {
        self.model.state = State::Error;
        self.fail(Status::Error, format!("{f}: internal error (panic caught); the instance is in the error state, call fmi2Reset or fmi2FreeInstance"))
    }

    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Status {
        match self.logger.set_debug_logging(on, categories) {
            Ok(()) => Status::Ok,
            Err(e) => self.fail(Status::Error, format!("fmi2SetDebugLogging: {e}")),
        }
    }

    pub fn setup_experiment(&mut self, start: f64, stop: Option<f64>) -> Status {
        if !start.is_finite() {
            return self.fail(
                Status::Error,
                format!("fmi2SetupExperiment: startTime = {start} must be finite"),
            );
        }
        if let Some(stop) = stop {
            if !(stop.is_finite() && stop >= start) {
                return self.fail(
                    Status::Error,
                    format!("fmi2SetupExperiment: stopTime = {stop} must be finite and >= startTime = {start}"),
                );
            }
        }
        self.model.start_time = start;
        self.model.time = start;
        self.model.last_successful_time = start;
        Status::Ok
    }

    pub fn enter_initialization_mode(&mut self) -> Status {
        self.model.state = State::InitializationMode;
        self.logger.event("fmi2EnterInitializationMode");
        Status::Ok
    }

    pub fn exit_initialization_mode(&mut self) -> Status {
        if !self.model.params.mission_script.is_empty() {
            let script = self.model.params.mission_script.clone();
            return self.fail(
                Status::Error,
                format!("fmi2ExitInitializationMode: mission_script = \"{script}\": mission scripts are not supported by this build of BioFish.fmu yet; leave mission_script empty"),
            );
        }
        if let Err(s) = self.ensure_sim("fmi2ExitInitializationMode") {
            return s;
        }
        self.model.state = State::StepComplete;
        self.logger.event(&format!(
            "fmi2ExitInitializationMode: t = {}",
            self.model.time
        ));
        Status::Ok
    }

    pub fn terminate(&mut self) -> Status {
        self.model.state = State::Terminated;
        self.logger
            .event(&format!("fmi2Terminate at t = {}", self.model.time));
        Status::Ok
    }

    /// `fmi2Reset`: back to the state right after instantiation, every value at its start.
    pub fn reset(&mut self) -> Status {
        self.model = Model::default();
        self.logger.event("fmi2Reset");
        Status::Ok
    }

    /// Builds the simulation from the parameters if it does not exist yet.
    fn ensure_sim(&mut self, f: &str) -> Result<&Simulation, Status> {
        if self.model.sim.is_none() {
            let sim = self
                .model
                .params
                .to_config()
                .and_then(|c| Simulation::new(c).map_err(|e| e.to_string()));
            match sim {
                Ok(sim) => self.model.sim = Some(sim),
                Err(e) => return Err(self.fail(Status::Error, format!("{f}: {e}"))),
            }
        }
        self.model.sim.as_ref().ok_or(Status::Error)
    }

    fn variable(&mut self, f: Function, vr: u32) -> Result<&'static Variable, Status> {
        variables::by_vr(vr).ok_or_else(|| {
            self.fail(
                Status::Error,
                format!("{}: unknown value reference {vr}", f.c_name()),
            )
        })
    }

    fn wrong_type(&mut self, f: Function, v: &Variable) -> Status {
        self.fail(
            Status::Error,
            format!(
                "{}: variable `{}` is of type {}",
                f.c_name(),
                v.name,
                v.ty().name()
            ),
        )
    }

    /// The variables to read; outputs need the simulation, built on first read.
    fn readable(&mut self, f: Function, vrs: &[u32]) -> Result<Vec<&'static Variable>, Status> {
        let vars = self.lookup(f, vrs)?;
        if vars.iter().any(|v| v.is_output()) {
            self.ensure_sim(f.c_name())?;
        }
        Ok(vars)
    }

    fn lookup(&mut self, f: Function, vrs: &[u32]) -> Result<Vec<&'static Variable>, Status> {
        vrs.iter().map(|&vr| self.variable(f, vr)).collect()
    }

    pub fn get_real(&mut self, vrs: &[u32], values: &mut [f64]) -> Status {
        let f = Function::GetReal;
        let vars = match self.readable(f, vrs) {
            Ok(v) => v,
            Err(s) => return s,
        };
        for (v, slot) in vars.iter().zip(values.iter_mut()) {
            *slot = match v.access {
                Access::JointAngle(i) => self.model.inputs[i],
                Access::RealOutput(get) => match &self.model.sim {
                    Some(sim) => get(sim.outputs()),
                    None => return Status::Error,
                },
                Access::RealParameter(get, _) => get(&self.model.params),
                _ => return self.wrong_type(f, v),
            };
        }
        Status::Ok
    }

    pub fn get_integer(&mut self, vrs: &[u32], values: &mut [i32]) -> Status {
        let f = Function::GetInteger;
        let vars = match self.readable(f, vrs) {
            Ok(v) => v,
            Err(s) => return s,
        };
        for (v, slot) in vars.iter().zip(values.iter_mut()) {
            *slot = match v.access {
                Access::IntegerOutput(get) => match &self.model.sim {
                    Some(sim) => get(sim.outputs()),
                    None => return Status::Error,
                },
                Access::IntegerParameter(get, _) | Access::EnumParameter(_, get, _) => {
                    get(&self.model.params)
                }
                _ => return self.wrong_type(f, v),
            };
        }
        Status::Ok
    }

    /// `fmi2GetBoolean`: the table has no Boolean variable, so any reference is an error.
    pub fn get_boolean(&mut self, vrs: &[u32]) -> Status {
        self.no_booleans(Function::GetBoolean, vrs)
    }

    /// `fmi2GetString`: the strings stay valid until the next call.
    pub fn get_string(&mut self, vrs: &[u32]) -> Result<&[CString], Status> {
        let f = Function::GetString;
        let vars = self.lookup(f, vrs)?;
        let mut strings = Vec::with_capacity(vars.len());
        for v in vars {
            match v.access {
                Access::StringParameter(get, _) => {
                    let s = get(&self.model.params).replace('\0', "");
                    strings.push(CString::new(s).unwrap_or_default());
                }
                _ => return Err(self.wrong_type(f, v)),
            }
        }
        self.strings = strings;
        Ok(&self.strings)
    }

    /// Parameters are fixed once initialization ends.
    fn check_settable(&mut self, f: Function, v: &Variable) -> Result<(), Status> {
        let state = self.model.state;
        if v.is_parameter() && !matches!(state, State::Instantiated | State::InitializationMode) {
            return Err(self.fail(
                Status::Error,
                format!(
                    "{}: parameter `{}` is fixed: it can be set only before fmi2ExitInitializationMode (state is {})",
                    f.c_name(),
                    v.name,
                    state.name()
                ),
            ));
        }
        Ok(())
    }

    /// Applies new parameter values all at once, or none of them.
    fn commit_params(&mut self, f: Function, params: Parameters) -> Status {
        if params == self.model.params {
            return Status::Ok;
        }
        if let Err(e) = params.to_config() {
            return self.fail(
                Status::Error,
                format!("{}: {e}; the previous value is kept", f.c_name()),
            );
        }
        self.model.params = params;
        self.model.sim = None;
        Status::Ok
    }

    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Status {
        let f = Function::SetReal;
        let vars = match self.lookup(f, vrs) {
            Ok(v) => v,
            Err(s) => return s,
        };
        let mut inputs = self.model.inputs;
        let mut params = self.model.params.clone();
        for (v, &x) in vars.iter().zip(values) {
            if let Err(s) = self.check_settable(f, v) {
                return s;
            }
            match v.access {
                Access::JointAngle(i) => {
                    if !(x.is_finite() && x.abs() <= JOINT_ANGLE_LIMIT) {
                        let kept = self.model.inputs[i];
                        return self.fail(
                            Status::Error,
                            format!(
                                "fmi2SetReal: `{}` = {x} rejected: must be finite and within [-{JOINT_ANGLE_LIMIT}, {JOINT_ANGLE_LIMIT}] rad (±60°); the previous input {kept} is kept",
                                v.name
                            ),
                        );
                    }
                    inputs[i] = x;
                }
                Access::RealParameter(_, set) => {
                    if !x.is_finite() {
                        return self.fail(
                            Status::Error,
                            format!("fmi2SetReal: parameter `{}` = {x} must be finite; the previous value is kept", v.name),
                        );
                    }
                    set(&mut params, x);
                }
                _ => return self.wrong_type(f, v),
            }
        }
        let status = self.commit_params(f, params);
        if status == Status::Ok && inputs != self.model.inputs {
            self.model.inputs = inputs;
            self.model.command_pending = true;
        }
        status
    }

    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Status {
        let f = Function::SetInteger;
        let vars = match self.lookup(f, vrs) {
            Ok(v) => v,
            Err(s) => return s,
        };
        let mut params = self.model.params.clone();
        for (v, &x) in vars.iter().zip(values) {
            if let Err(s) = self.check_settable(f, v) {
                return s;
            }
            match v.access {
                Access::IntegerParameter(_, set) | Access::EnumParameter(_, _, set) => {
                    set(&mut params, x)
                }
                Access::IntegerOutput(_) => {
                    return self.fail(
                        Status::Error,
                        format!("fmi2SetInteger: `{}` is an output", v.name),
                    )
                }
                _ => return self.wrong_type(f, v),
            }
        }
        self.commit_params(f, params)
    }

    /// `fmi2SetBoolean`: as [`get_boolean`](Self::get_boolean).
    pub fn set_boolean(&mut self, vrs: &[u32]) -> Status {
        self.no_booleans(Function::SetBoolean, vrs)
    }

    fn no_booleans(&mut self, f: Function, vrs: &[u32]) -> Status {
        match vrs.first() {
            None => Status::Ok,
            Some(&vr) => match self.variable(f, vr) {
                Ok(v) => self.wrong_type(f, v),
                Err(s) => s,
            },
        }
    }

    pub fn set_string(&mut self, vrs: &[u32], values: &[&str]) -> Status {
        let f = Function::SetString;
        let vars = match self.lookup(f, vrs) {
            Ok(v) => v,
            Err(s) => return s,
        };
        let mut params = self.model.params.clone();
        for (v, x) in vars.iter().zip(values) {
            if let Err(s) = self.check_settable(f, v) {
                return s;
            }
            match v.access {
                Access::StringParameter(_, set) => set(&mut params, x),
                _ => return self.wrong_type(f, v),
            }
        }
        self.commit_params(f, params)
    }

    /// `fmi2DoStep`: advances from `t` to `t + h` (see [`crate::stepping`]).
    pub fn do_step(&mut self, t: f64, h: f64) -> Status {
        if !(h.is_finite() && h > 0.0) {
            return self.fail(
                Status::Error,
                format!("fmi2DoStep: communicationStepSize h = {h} must be finite and > 0"),
            );
        }
        let dt = self.model.params.config.dt;
        let now = self.model.time;
        let tolerance = (1e-12 * now.abs().max(1.0)).max(ABSORB * dt);
        if !t.is_finite() || (t - now).abs() > tolerance {
            return self.fail(
                Status::Error,
                format!(
                    "fmi2DoStep: currentCommunicationPoint = {t} but the instance is at t = {now}"
                ),
            );
        }
        let start = self.model.start_time;
        let inputs = self.model.inputs;
        let Some(sim) = self.model.sim.as_mut() else {
            return self.fail(
                Status::Error,
                "fmi2DoStep: the simulation was not initialized",
            );
        };
        if self.model.command_pending {
            if let Err(e) = sim.command(SpineCommand::JointAngles { angles: inputs }) {
                return self.fail(Status::Error, format!("fmi2DoStep: {e}"));
            }
            self.model.command_pending = false;
        }
        let target = t + h - start;
        while let Some(step) = next_substep(target - sim.time(), dt) {
            let reached = sim.time();
            let failure = match sim.step_by(step) {
                Ok(()) => non_finite_output(sim),
                Err(e) => Some(e),
            };
            if let Some(e) = failure {
                let discard = is_divergence(&e);
                self.model.last_successful_time = start + reached;
                if discard {
                    self.model.state = State::StepFailed;
                    self.model.terminate_requested = true;
                    return self.fail(
                        Status::Discard,
                        format!(
                            "fmi2DoStep: the simulation diverged in the step from t = {t} ({e}); last successful time {}",
                            start + reached
                        ),
                    );
                }
                self.model.state = State::Error;
                return self.fail(Status::Error, format!("fmi2DoStep: {e}"));
            }
        }
        self.model.time = t + h;
        self.model.last_successful_time = t + h;
        Status::Ok
    }

    pub fn last_successful_time(&self) -> f64 {
        self.model.last_successful_time
    }

    pub fn terminate_requested(&self) -> bool {
        self.model.terminate_requested
    }

    pub fn snapshot(&self) -> Snapshot {
        Snapshot(self.model.clone())
    }

    pub fn restore(&mut self, snapshot: &Snapshot) -> Status {
        self.model = snapshot.0.clone();
        self.logger
            .event(&format!("fmi2SetFMUstate: t = {}", self.model.time));
        Status::Ok
    }

    pub fn serialize(&mut self, snapshot: &Snapshot) -> Result<Vec<u8>, Status> {
        snapshot
            .0
            .serialize()
            .map_err(|e| self.fail(Status::Error, format!("fmi2SerializeFMUstate: {e}")))
    }

    pub fn deserialize(&mut self, bytes: &[u8]) -> Result<Snapshot, Status> {
        Model::deserialize(bytes)
            .map(Snapshot)
            .map_err(|e| self.fail(Status::Error, format!("fmi2DeSerializeFMUstate: {e}")))
    }
}

/// A step error that means the solution blew up (the step is discarded) rather
/// than a misuse (an error).
fn is_divergence(e: &CouplingError) -> bool {
    matches!(
        e,
        CouplingError::NonFinite { .. }
            | CouplingError::SelfIntersection { .. }
            | CouplingError::VortexInsideBody { .. }
            | CouplingError::Solver { .. }
    )
}

/// The FMU's own guard: every Real output must be finite after a sub-step.
fn non_finite_output(sim: &Simulation) -> Option<CouplingError> {
    let out = sim.outputs();
    variables::VARIABLES.iter().find_map(|v| match v.access {
        Access::RealOutput(get) if !get(out).is_finite() => Some(CouplingError::NonFinite {
            t: sim.time(),
            what: format!("output `{}` = {}", v.name, get(out)),
        }),
        _ => None,
    })
}
