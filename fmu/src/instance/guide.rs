//! The instance methods of BioFishPilot.fmu ([`crate::pilot`]): the mission's
//! guidance on the inputs as set, its commands turned into joint-angle setpoints.
//!
//! Step semantics: `fmi2DoStep(t, h)` samples the inputs as set at `t` (held
//! over the step), runs guidance when a sample is due (the mission's
//! `sample_time`, as `biofish run` does), and outputs the setpoints that the
//! commands so far prescribe at `t + h`, for the coming interval.

use std::ffi::CString;

use biofish::check;
use biofish::coupling::{Outputs, SimConfig, SpineSetpoints};
use biofish::geometry::LinkChain;

use super::Instance;
use crate::pilot::{self, Guide, PilotAccess, PilotVariable};
use crate::state::{Function, State};
use crate::{mission, FmuError, Status};

impl Guide {
    /// A straight spine and zero inputs.
    pub fn new() -> Self {
        Guide {
            inputs: [0.0; 8],
            setpoints: [0.0; 6],
            spine: SpineSetpoints::new(
                LinkChain::default_vehicle(),
                SimConfig::default().servo_frequency,
            ),
        }
    }

    /// The vehicle outputs guidance sees at simulation time `t`.
    fn outputs(&self, t: f64) -> Outputs {
        let [x, y, theta, u, v, omega, speed, tail_root] = self.inputs;
        Outputs {
            t,
            x,
            y,
            theta,
            u,
            v,
            omega,
            speed,
            tail_root,
            ..Outputs::default()
        }
    }
}

impl Default for Guide {
    fn default() -> Self {
        Self::new()
    }
}

impl Instance {
    fn pilot_variable(&mut self, f: Function, vr: u32) -> Result<&'static PilotVariable, Status> {
        pilot::by_vr(vr)
            .ok_or_else(|| self.fail_with(f.c_name(), FmuError::UnknownValueReference { vr }))
    }

    fn pilot_wrong_type(&mut self, f: Function, v: &PilotVariable) -> Status {
        let name = v.name.clone();
        self.fail_with(
            f.c_name(),
            FmuError::WrongType {
                name,
                ty: v.type_name(),
            },
        )
    }

    fn guide(&mut self) -> &mut Guide {
        self.model.guide.get_or_insert_with(Guide::new)
    }

    /// `fmi2ExitInitializationMode`: loads the mission (required) and runs
    /// its first guidance sample at t = 0.
    pub(super) fn pilot_exit_initialization_mode(&mut self) -> Status {
        const F: &str = "fmi2ExitInitializationMode";
        let script = self.model.params.mission_script.clone();
        if script.is_empty() {
            return self.fail_with(
                F,
                FmuError::Mission {
                    script,
                    message: "BioFishPilot.fmu needs a mission: set mission_script".into(),
                },
            );
        }
        match mission::load(&script, self.resources.as_deref(), 0.0) {
            Ok(p) => self.pilot = Some(p),
            Err(e) => return self.fail_with(F, e),
        }
        self.logger
            .event(&format!("{F}: mission_script = \"{script}\""));
        self.model.state = State::StepComplete;
        let faulted = self.guide_at(self.model.time);
        let t0 = self.model.time - self.model.start_time;
        let guide = self.guide();
        guide.setpoints = guide.spine.at(t0);
        if faulted {
            Status::Warning
        } else {
            Status::Ok
        }
    }

    /// Runs guidance on the inputs at FMU time `t` if a sample is due, and
    /// applies its command. True when the script failed in this call.
    fn guide_at(&mut self, t: f64) -> bool {
        let t = t - self.model.start_time;
        let outputs = self.guide().outputs(t);
        let Some(p) = self.pilot.as_mut() else {
            return false;
        };
        let was_running = p.fault().is_none();
        let guide = self.model.guide.get_or_insert_with(Guide::new);
        if let Some(cmd) = p.update(&outputs) {
            if let Err(e) = guide.spine.command(&cmd, t) {
                p.reject(t, &e);
                if let Some(fallback) = p.update(&outputs) {
                    // The straight fallback is within every limit.
                    let _ = guide.spine.command(&fallback, t);
                }
            }
        }
        let log = p.take_log();
        let disabled = p.fault().filter(|_| was_running).map(str::to_owned);
        for entry in log {
            self.logger
                .event(&format!("mission (t = {} s): {}", entry.t, entry.message));
        }
        match disabled {
            Some(message) => {
                self.logger.status(
                    Status::Warning,
                    &format!("mission script disabled: {message}; the setpoints go straight"),
                );
                true
            }
            None => false,
        }
    }

    pub(super) fn pilot_do_step(&mut self, t: f64, h: f64) -> Status {
        const F: &str = "fmi2DoStep";
        if let Err(e) = check::positive("communicationStepSize", h) {
            return self.fail_with(F, e.into());
        }
        let now = self.model.time;
        if !t.is_finite() || (t - now).abs() > 1e-12 * now.abs().max(1.0) {
            return self.fail_with(F, FmuError::CommunicationPoint { t, now });
        }
        if let Some(stop) = self.model.stop_time {
            if t + h > stop + 1e-12 * stop.abs().max(1.0) {
                return self.fail_with(F, FmuError::BeyondStopTime { end: t + h, stop });
            }
        }
        let faulted = self.guide_at(t);
        let end = t + h - self.model.start_time;
        let guide = self.guide();
        guide.setpoints = guide.spine.at(end);
        self.model.time = t + h;
        self.model.last_successful_time = t + h;
        if faulted {
            Status::Warning
        } else {
            Status::Ok
        }
    }

    pub(super) fn pilot_get_real(&mut self, vrs: &[u32], values: &mut [f64]) -> Status {
        let f = Function::GetReal;
        for (&vr, slot) in vrs.iter().zip(values.iter_mut()) {
            let v = match self.pilot_variable(f, vr) {
                Ok(v) => v,
                Err(s) => return s,
            };
            *slot = match v.access {
                PilotAccess::Input(i) => self.guide().inputs[i],
                PilotAccess::JointAngle(i) => self.guide().setpoints[i],
                PilotAccess::CrossTrackError => {
                    mission::progress(self.pilot.as_ref()).map_or(0.0, |p| p.cross_track_error)
                }
                _ => return self.pilot_wrong_type(f, v),
            };
        }
        Status::Ok
    }

    pub(super) fn pilot_get_integer(&mut self, vrs: &[u32], values: &mut [i32]) -> Status {
        let f = Function::GetInteger;
        for (&vr, slot) in vrs.iter().zip(values.iter_mut()) {
            let v = match self.pilot_variable(f, vr) {
                Ok(v) => v,
                Err(s) => return s,
            };
            *slot = match v.access {
                PilotAccess::WaypointIndex => self
                    .pilot
                    .as_ref()
                    .map_or(0, |p| i32::try_from(p.waypoint_index()).unwrap_or(i32::MAX)),
                _ => return self.pilot_wrong_type(f, v),
            };
        }
        Status::Ok
    }

    /// Any other typed call names the variable and its type (or the unknown reference).
    pub(super) fn pilot_refuse(&mut self, f: Function, vrs: &[u32]) -> Status {
        match vrs.first() {
            None => Status::Ok,
            Some(&vr) => match self.pilot_variable(f, vr) {
                Ok(v) if v.causality() == "output" => {
                    let name = v.name.clone();
                    self.fail_with(f.c_name(), FmuError::Output { name })
                }
                Ok(v) => self.pilot_wrong_type(f, v),
                Err(s) => s,
            },
        }
    }

    pub(super) fn pilot_set_real(&mut self, vrs: &[u32], values: &[f64]) -> Status {
        let f = Function::SetReal;
        let mut inputs = self.guide().inputs;
        for (&vr, &x) in vrs.iter().zip(values) {
            let v = match self.pilot_variable(f, vr) {
                Ok(v) => v,
                Err(s) => return s,
            };
            match v.access {
                PilotAccess::Input(i) => {
                    if let Err(e) = check::finite(v.name.as_ref(), x) {
                        return self.fail_with(f.c_name(), FmuError::kept(e.into()));
                    }
                    inputs[i] = x;
                }
                _ => return self.pilot_refuse(f, &[vr]),
            }
        }
        self.guide().inputs = inputs;
        Status::Ok
    }

    pub(super) fn pilot_get_string(&mut self, vrs: &[u32]) -> Result<&[CString], Status> {
        let f = Function::GetString;
        let mut strings = Vec::with_capacity(vrs.len());
        for &vr in vrs {
            let v = self.pilot_variable(f, vr)?;
            if v.access != PilotAccess::MissionScript {
                return Err(self.pilot_wrong_type(f, v));
            }
            let s = self.model.params.mission_script.replace('\0', "");
            strings.push(CString::new(s).unwrap_or_default());
        }
        self.strings = strings;
        Ok(&self.strings)
    }

    pub(super) fn pilot_set_string(&mut self, vrs: &[u32], values: &[&str]) -> Status {
        let f = Function::SetString;
        for (&vr, x) in vrs.iter().zip(values) {
            let v = match self.pilot_variable(f, vr) {
                Ok(v) => v,
                Err(s) => return s,
            };
            if v.access != PilotAccess::MissionScript {
                return self.pilot_wrong_type(f, v);
            }
            let state = self.model.state;
            if !matches!(state, State::Instantiated | State::InitializationMode) {
                let name = v.name.clone();
                return self.fail_with(
                    f.c_name(),
                    FmuError::ParameterFixed {
                        name,
                        state: state.name(),
                    },
                );
            }
            self.model.params.mission_script = (*x).to_owned();
        }
        Status::Ok
    }
}
