//! One FMU instance: the safe Rust behind every `fmi2*` call.
//!
//! The FFI layer turns C arguments into Rust values and calls one method here;
//! each method checks the call sequence ([`Function::allowed`]), does the work,
//! logs what the importer should know and returns the [`Status`]. The life
//! cycle and FMU states are here, values in `values`, the step in `step`.

use std::ffi::CString;
use std::path::PathBuf;

use biofish::check;
use biofish::coupling::Simulation;
use biofish::mission::SnapshotRecorder;
use biofish::scripting::{Pilot, PilotState};

use crate::logger::Logger;
use crate::model::Model;
use crate::pilot::{Guide, Kind};
use crate::state::{Function, State};
use crate::{mission, model_description, uri, FmuError, Status};

/// An FMU state handed out by `fmi2GetFMUstate`: a full copy of the [`Model`]
/// and, with a mission, the pilot's state (its Lua state is rebuilt by replay
/// on restore, see docs/fmu.md).
pub struct Snapshot(pub Model, pub Option<PilotState>);

/// A Co-Simulation slave.
pub struct Instance {
    name: String,
    /// The model this instance runs, chosen by the GUID at instantiation.
    kind: Kind,
    logger: Logger,
    resources: Option<PathBuf>,
    model: Model,
    /// The Lua mission driving the spine, when `mission_script` is set. FMU
    /// states keep its [`PilotState`]; restoring one reloads the mission and
    /// replays it.
    pilot: Option<Pilot>,
    /// The snapshot file being written, when `snapshot_interval` and
    /// `snapshot_file` are set (docs/fmu.md, "Snapshots"). Not part of FMU
    /// states: after a restore it records on from the restored time.
    recorder: Option<SnapshotRecorder>,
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
        let refuse = |logger: &mut Logger, e: FmuError| {
            logger.status(e.status(), &format!("fmi2Instantiate: {e}"));
        };
        let name = match args.name {
            Some(n) if !n.trim().is_empty() => n.to_owned(),
            _ => {
                refuse(&mut logger, FmuError::InstanceName);
                return None;
            }
        };
        if args.fmu_type != 1 {
            refuse(
                &mut logger,
                FmuError::FmuType {
                    fmu_type: args.fmu_type,
                },
            );
            return None;
        }
        let (fish, pilot) = (model_description::guid(), crate::pilot::guid());
        let kind = match args.guid {
            Some(g) if g == fish => Kind::Fish,
            Some(g) if g == pilot => Kind::Pilot,
            other => {
                let got = other.unwrap_or("(null)").to_owned();
                let expected = format!("{fish} (BioFish) or {pilot} (BioFishPilot)");
                refuse(&mut logger, FmuError::Guid { got, expected });
                return None;
            }
        };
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
                    refuse(&mut logger, e);
                    return None;
                }
            },
        };
        logger.event(&format!("fmi2Instantiate: instance \"{name}\" created"));
        Some(Instance {
            name,
            kind,
            logger,
            resources,
            model: Self::fresh_model(kind),
            pilot: None,
            recorder: None,
            strings: Vec::new(),
        })
    }

    /// A model at its start values.
    fn fresh_model(kind: Kind) -> Model {
        Model {
            guide: (kind == Kind::Pilot).then(Guide::new),
            ..Model::default()
        }
    }

    /// The internal step the mission's sample time is checked against (the
    /// pilot has none).
    fn mission_dt(&self, params: &crate::parameters::Parameters) -> f64 {
        match self.kind {
            Kind::Fish => params.config.dt,
            Kind::Pilot => 0.0,
        }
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
            Err(self.fail_with(
                f.c_name(),
                FmuError::IllegalCall {
                    state: state.name(),
                },
            ))
        }
    }

    /// Logs `message` with `status` and returns `status`.
    pub fn fail(&mut self, status: Status, message: impl AsRef<str>) -> Status {
        self.logger.status(status, message.as_ref());
        status
    }

    /// Logs `"{function}: {error}"` with the error's status and returns that status.
    pub fn fail_with(&mut self, function: &str, error: FmuError) -> Status {
        let status = error.status();
        self.fail(status, format!("{function}: {error}"))
    }

    /// After a panic was caught at the boundary: the instance is in error.
    pub fn on_panic(&mut self, f: &str) -> Status {
        self.model.state = State::Error;
        self.fail(Status::Error, format!("{f}: internal error (panic caught); the instance is in the error state, call fmi2Reset or fmi2FreeInstance"))
    }

    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Status {
        match self.logger.set_debug_logging(on, categories) {
            Ok(()) => Status::Ok,
            Err(e) => self.fail_with("fmi2SetDebugLogging", e),
        }
    }

    pub fn setup_experiment(&mut self, start: f64, stop: Option<f64>) -> Status {
        let checked = check::finite("startTime", start).and_then(|start| match stop {
            Some(stop) => check::at_least("stopTime", stop, start).map(|_| ()),
            None => Ok(()),
        });
        if let Err(e) = checked {
            return self.fail_with("fmi2SetupExperiment", e.into());
        }
        self.model.start_time = start;
        self.model.stop_time = stop;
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
        if self.kind == Kind::Pilot {
            return self.pilot_exit_initialization_mode();
        }
        if let Err(s) = self.ensure_sim("fmi2ExitInitializationMode") {
            return s;
        }
        let mut waypoints = Vec::new();
        if !self.model.params.mission_script.is_empty() {
            let script = self.model.params.mission_script.clone();
            match mission::load_mission(
                &script,
                self.resources.as_deref(),
                self.model.params.config.dt,
            ) {
                Ok((m, pilot)) => {
                    self.logger.event(&format!(
                        "fmi2ExitInitializationMode: mission_script = \"{script}\" drives the spine; the joint_angle inputs are ignored"
                    ));
                    waypoints = m.waypoints().to_vec();
                    self.pilot = Some(pilot);
                }
                Err(e) => return self.fail_with("fmi2ExitInitializationMode", e),
            }
        }
        if let Err(e) = self.start_snapshots(&waypoints) {
            return self.fail_with("fmi2ExitInitializationMode", e);
        }
        self.model.state = State::StepComplete;
        self.logger.event(&format!(
            "fmi2ExitInitializationMode: t = {}",
            self.model.time
        ));
        // The mission's first guidance sample is at t = 0.
        let faulted = self.fly();
        if faulted | self.record_snapshot() {
            Status::Warning
        } else {
            Status::Ok
        }
    }

    /// Creates the snapshot file when both snapshot parameters are set.
    fn start_snapshots(&mut self, waypoints: &[[f64; 2]]) -> Result<(), FmuError> {
        self.recorder = None;
        let (every, file) = (
            self.model.params.snapshot_interval,
            self.model.params.snapshot_file.clone(),
        );
        let Some(sim) = self.model.sim.as_ref() else {
            return Err(FmuError::NotInitialized);
        };
        if every == 0.0 || file.is_empty() {
            return Ok(());
        }
        let recorder = SnapshotRecorder::create(
            std::path::Path::new(&file),
            every,
            sim,
            "fmu",
            &self.name,
            waypoints,
        )
        .map_err(|e| FmuError::Snapshots {
            file: file.clone(),
            message: e.to_string(),
        })?;
        self.logger.event(&format!(
            "fmi2ExitInitializationMode: snapshots every {every} s to {file}"
        ));
        self.recorder = Some(recorder);
        Ok(())
    }

    /// Writes a snapshot if one is due. A write error stops the snapshots and
    /// is logged as a warning (the simulation goes on); returns true then.
    pub(crate) fn record_snapshot(&mut self) -> bool {
        let (Some(recorder), Some(sim)) = (self.recorder.as_mut(), self.model.sim.as_ref()) else {
            return false;
        };
        let waypoint = self.pilot.as_ref().map(Pilot::waypoint_index);
        match recorder.record_if_due(sim, waypoint) {
            Ok(_) => false,
            Err(e) => {
                self.recorder = None;
                self.logger.status(
                    Status::Warning,
                    &format!("snapshots stopped: {e}; the simulation continues"),
                );
                true
            }
        }
    }

    pub fn terminate(&mut self) -> Status {
        self.model.state = State::Terminated;
        self.logger
            .event(&format!("fmi2Terminate at t = {}", self.model.time));
        Status::Ok
    }

    /// `fmi2Reset`: back to the state right after instantiation, every value at its start.
    pub fn reset(&mut self) -> Status {
        self.model = Self::fresh_model(self.kind);
        self.pilot = None;
        self.recorder = None;
        self.logger.event("fmi2Reset");
        Status::Ok
    }

    /// Builds the simulation from the parameters if it does not exist yet.
    fn ensure_sim(&mut self, f: &str) -> Result<&Simulation, Status> {
        if self.model.sim.is_none() {
            let sim = self.model.params.to_config().and_then(|mut c| {
                [c.current_u, c.current_v] = self.model.current;
                Simulation::new(c).map_err(FmuError::from)
            });
            match sim {
                Ok(sim) => self.model.sim = Some(sim),
                Err(e) => return Err(self.fail_with(f, e)),
            }
        }
        self.model.sim.as_ref().ok_or(Status::Error)
    }

    pub fn last_successful_time(&self) -> f64 {
        self.model.last_successful_time
    }

    pub fn terminate_requested(&self) -> bool {
        self.model.terminate_requested
    }

    /// `fmi2GetFMUstate`: the model and the mission's state.
    pub fn snapshot(&mut self) -> Result<Snapshot, Status> {
        Ok(Snapshot(
            self.model.clone(),
            self.pilot.as_ref().map(Pilot::save),
        ))
    }

    /// `fmi2SetFMUstate`. With a mission, the mission file is loaded afresh
    /// and the saved guidance calls are replayed into it.
    pub fn restore(&mut self, snapshot: &Snapshot) -> Status {
        const F: &str = "fmi2SetFMUstate";
        let pilot = match &snapshot.1 {
            None => None,
            Some(saved) => {
                let params = &snapshot.0.params;
                let rebuilt = mission::load(
                    &params.mission_script,
                    self.resources.as_deref(),
                    self.mission_dt(params),
                )
                .and_then(|mut pilot| {
                    pilot.restore(saved).map_err(|e| FmuError::Mission {
                        script: params.mission_script.clone(),
                        message: e.to_string(),
                    })?;
                    Ok(pilot)
                });
                match rebuilt {
                    Ok(pilot) => Some(pilot),
                    Err(e) => return self.fail_with(F, e),
                }
            }
        };
        self.model = snapshot.0.clone();
        self.pilot = pilot;
        if let (Some(r), Some(sim)) = (self.recorder.as_mut(), self.model.sim.as_ref()) {
            r.restart_at(sim.time());
        }
        self.logger.event(&format!("{F}: t = {}", self.model.time));
        Status::Ok
    }

    pub fn serialize(&mut self, snapshot: &Snapshot) -> Result<Vec<u8>, Status> {
        snapshot
            .0
            .serialize(snapshot.1.as_ref())
            .map_err(|e| self.fail_with("fmi2SerializeFMUstate", e))
    }

    pub fn deserialize(&mut self, bytes: &[u8]) -> Result<Snapshot, Status> {
        Model::deserialize(bytes)
            .map(|(model, pilot)| Snapshot(model, pilot))
            .map_err(|e| self.fail_with("fmi2DeSerializeFMUstate", e))
    }
}

mod guide;
mod step;
mod values;
