//! The `on_step(t, sys)` callback: runs in the system file's sandbox at every
//! accepted communication point (and once after initialization), after the
//! connections were transferred and before the row is written. `sys` offers
//!
//! - `sys:get("inst.var")`: the variable's current value;
//! - `sys:set("inst.var", value)`: sets an input or a tunable parameter for
//!   the next step (it overrides the value a connection transferred);
//! - `sys:record("name", number)`: fills the derived column `name` of this row;
//! - `sys:stop("reason")`: ends the run after this point (status "stopped").
//!
//! The callback runs under the sandbox's per-call instruction budget and
//! watchdog; its failure ends the run with `file:line: message`.

use std::cell::RefCell;

use mlua::{Function, Value as LuaValue};

use biofish::scripting::Sandbox;

use crate::error::CosimError;
use crate::master::{find, Resolved};
use crate::system::Endpoint;
use crate::value::Value;

/// What the run does after a callback.
#[derive(Clone, Debug, PartialEq)]
pub enum Control {
    /// Keep stepping.
    Continue,
    /// Stop, for this reason.
    Stop(String),
}

struct Ctx<'a> {
    sys: &'a mut Resolved,
    derived: &'a mut [f64],
    time: f64,
    stop: Option<String>,
}

fn endpoint(text: &str) -> mlua::Result<Endpoint> {
    Endpoint::parse(text)
        .ok_or_else(|| mlua::Error::runtime(format!("\"{text}\" is not \"instance.variable\"")))
}

/// Calls `f(t, sys)`; fills `derived` from `sys:record`.
pub fn call(
    sandbox: &Sandbox,
    f: &Function,
    sys: &mut Resolved,
    t: f64,
    derived: &mut [f64],
) -> Result<Control, CosimError> {
    let names = sys.system.derived.clone();
    let ctx = RefCell::new(Ctx {
        sys,
        derived,
        time: t,
        stop: None,
    });
    let lua = sandbox.lua();
    let result: mlua::Result<Result<LuaValue, String>> = lua.scope(|scope| {
        let get = scope.create_function(|lua, (_, name): (LuaValue, String)| {
            let mut c = ctx.borrow_mut();
            let time = c.time;
            let (i, var) = find(&c.sys.slaves, &endpoint(&name)?).map_err(mlua::Error::runtime)?;
            let v = c.sys.slaves[i]
                .get(&var, time)
                .map_err(|e| mlua::Error::runtime(e.to_string()))?;
            v.to_lua(lua)
        })?;
        let set = scope.create_function(|_, (_, name, value): (LuaValue, String, LuaValue)| {
            let mut c = ctx.borrow_mut();
            let time = c.time;
            let (i, var) = find(&c.sys.slaves, &endpoint(&name)?).map_err(mlua::Error::runtime)?;
            if !var.settable_while_stepping() {
                return Err(mlua::Error::runtime(format!(
                    "{name} is a {} {} of {}: only inputs and tunable parameters change while stepping",
                    format!("{:?}", var.variability).to_lowercase(),
                    var.causality_name(),
                    c.sys.slaves[i].label()
                )));
            }
            let typed = Value::from_lua(&value)
                .ok()
                .and_then(|v| v.coerce(var.kind))
                .ok_or_else(|| {
                    mlua::Error::runtime(format!(
                        "{name} is {}, not a {}",
                        var.kind.name(),
                        value.type_name()
                    ))
                })?;
            c.sys.slaves[i]
                .set(&var, &typed, time)
                .map_err(|e| mlua::Error::runtime(e.to_string()))
        })?;
        let record = scope.create_function(|_, (_, name, value): (LuaValue, String, f64)| {
            let mut c = ctx.borrow_mut();
            let Some(k) = names.iter().position(|n| *n == name) else {
                return Err(mlua::Error::runtime(format!(
                    "\"{name}\" is not in `derived` ({})",
                    names.join(", ")
                )));
            };
            c.derived[k] = value;
            Ok(())
        })?;
        let stop = scope.create_function(|_, (_, reason): (LuaValue, Option<String>)| {
            ctx.borrow_mut().stop = Some(reason.unwrap_or_else(|| "sys:stop()".into()));
            Ok(())
        })?;
        let table = lua.create_table()?;
        table.raw_set("get", get)?;
        table.raw_set("set", set)?;
        table.raw_set("record", record)?;
        table.raw_set("stop", stop)?;
        table.raw_set("time", t)?;
        Ok(sandbox.call(f, LuaValue::Number(t), LuaValue::Table(table)))
    });
    let message = match result {
        Ok(Ok(_)) => None,
        Ok(Err(m)) => Some(m),
        Err(e) => Some(e.to_string()),
    };
    if let Some(message) = message {
        return Err(CosimError::Callback { time: t, message });
    }
    Ok(match ctx.into_inner().stop {
        Some(reason) => Control::Stop(reason),
        None => Control::Continue,
    })
}
