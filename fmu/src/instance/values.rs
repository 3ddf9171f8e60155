//! `fmi2Get*` and `fmi2Set*`: values by value reference, through the variable table.

use std::ffi::CString;

use biofish::check;

use super::Instance;
use biofish::outputs::Sample;

use crate::mission;
use crate::parameters::Parameters;
use crate::pilot::Kind;
use crate::state::{Function, State};
use crate::variables::{self, Access, Variable, CURRENT_LIMIT, JOINT_ANGLE_LIMIT};
use crate::{FmuError, Status};

impl Instance {
    fn variable(&mut self, f: Function, vr: u32) -> Result<&'static Variable, Status> {
        variables::by_vr(vr)
            .ok_or_else(|| self.fail_with(f.c_name(), FmuError::UnknownValueReference { vr }))
    }

    fn wrong_type(&mut self, f: Function, v: &Variable) -> Status {
        self.fail_with(
            f.c_name(),
            FmuError::WrongType {
                name: v.name.clone(),
                ty: v.ty().name(),
            },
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

    /// An output's value from the simulation and the mission's progress.
    fn read_output(&self, v: &Variable) -> Option<f64> {
        let sim = self.model.sim.as_ref()?;
        let progress = mission::progress(self.pilot.as_ref());
        v.read(&Sample::new(sim.outputs(), progress.as_ref()))
    }

    fn lookup(&mut self, f: Function, vrs: &[u32]) -> Result<Vec<&'static Variable>, Status> {
        vrs.iter().map(|&vr| self.variable(f, vr)).collect()
    }

    pub fn get_real(&mut self, vrs: &[u32], values: &mut [f64]) -> Status {
        if self.kind == Kind::Pilot {
            return self.pilot_get_real(vrs, values);
        }
        let f = Function::GetReal;
        let vars = match self.readable(f, vrs) {
            Ok(v) => v,
            Err(s) => return s,
        };
        for (v, slot) in vars.iter().zip(values.iter_mut()) {
            *slot = match v.access {
                Access::JointAngle(i) => self.model.inputs[i],
                Access::Current(i) => self.model.current[i],
                Access::Output(..) if v.ty() == variables::Type::Real => {
                    match self.read_output(v) {
                        Some(x) => x,
                        None => return Status::Error,
                    }
                }
                Access::RealParameter(get, _) => get(&self.model.params),
                _ => return self.wrong_type(f, v),
            };
        }
        Status::Ok
    }

    pub fn get_integer(&mut self, vrs: &[u32], values: &mut [i32]) -> Status {
        if self.kind == Kind::Pilot {
            return self.pilot_get_integer(vrs, values);
        }
        let f = Function::GetInteger;
        let vars = match self.readable(f, vrs) {
            Ok(v) => v,
            Err(s) => return s,
        };
        for (v, slot) in vars.iter().zip(values.iter_mut()) {
            *slot = match v.access {
                Access::Output(..) if v.ty() == variables::Type::Integer => {
                    match self.read_output(v) {
                        Some(x) => variables::to_integer(x),
                        None => return Status::Error,
                    }
                }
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
        if self.kind == Kind::Pilot {
            return self.pilot_refuse(Function::GetBoolean, vrs);
        }
        self.no_booleans(Function::GetBoolean, vrs)
    }

    /// `fmi2GetString`: the strings stay valid until the next call.
    pub fn get_string(&mut self, vrs: &[u32]) -> Result<&[CString], Status> {
        if self.kind == Kind::Pilot {
            return self.pilot_get_string(vrs);
        }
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
            return Err(self.fail_with(
                f.c_name(),
                FmuError::ParameterFixed {
                    name: v.name.clone(),
                    state: state.name(),
                },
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
            return self.fail_with(f.c_name(), FmuError::kept(e));
        }
        self.model.params = params;
        self.model.sim = None;
        Status::Ok
    }

    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Status {
        if self.kind == Kind::Pilot {
            return self.pilot_set_real(vrs, values);
        }
        let f = Function::SetReal;
        let vars = match self.lookup(f, vrs) {
            Ok(v) => v,
            Err(s) => return s,
        };
        let mut inputs = self.model.inputs;
        let mut current = self.model.current;
        let mut params = self.model.params.clone();
        for (v, &x) in vars.iter().zip(values) {
            if let Err(s) = self.check_settable(f, v) {
                return s;
            }
            match v.access {
                Access::JointAngle(i) => {
                    if !(x.is_finite() && x.abs() <= JOINT_ANGLE_LIMIT) {
                        let kept = self.model.inputs[i];
                        return self.fail_with(
                            f.c_name(),
                            FmuError::InputRejected {
                                name: v.name.clone(),
                                value: x,
                                kept,
                            },
                        );
                    }
                    inputs[i] = x;
                }
                Access::Current(i) => {
                    let mut next = current;
                    next[i] = x;
                    if !(x.is_finite() && next[0].hypot(next[1]) <= CURRENT_LIMIT) {
                        let kept = self.model.current[i];
                        return self.fail_with(
                            f.c_name(),
                            FmuError::CurrentRejected {
                                name: v.name.clone(),
                                value: x,
                                kept,
                            },
                        );
                    }
                    current = next;
                }
                Access::RealParameter(_, set) => {
                    if let Err(e) = check::finite(v.name.as_ref(), x) {
                        return self.fail_with(f.c_name(), FmuError::kept(e.into()));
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
        if status == Status::Ok && current != self.model.current {
            self.model.current = current;
            // Before initialization ends the current is the initial one: the
            // simulation is rebuilt with it (the vehicle starts at its speed
            // through the water).
            if matches!(
                self.model.state,
                State::Instantiated | State::InitializationMode
            ) {
                self.model.sim = None;
            }
        }
        status
    }

    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Status {
        if self.kind == Kind::Pilot {
            return self.pilot_refuse(Function::SetInteger, vrs);
        }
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
                Access::Output(..) => {
                    return self.fail_with(
                        f.c_name(),
                        FmuError::Output {
                            name: v.name.clone(),
                        },
                    )
                }
                _ => return self.wrong_type(f, v),
            }
        }
        self.commit_params(f, params)
    }

    /// `fmi2SetBoolean`: as [`get_boolean`](Self::get_boolean).
    pub fn set_boolean(&mut self, vrs: &[u32]) -> Status {
        if self.kind == Kind::Pilot {
            return self.pilot_refuse(Function::SetBoolean, vrs);
        }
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
        if self.kind == Kind::Pilot {
            return self.pilot_set_string(vrs, values);
        }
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
}
