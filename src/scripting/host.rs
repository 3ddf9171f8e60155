//! A sandboxed Lua state for a host program's own scripts (the co-simulation
//! master's system files and step callbacks, `cosim/`): the mission sandbox
//! (`docs/lua.md`) without the mission API or `require`.

use std::sync::Arc;

use mlua::{Function, Lua, Value};

use super::hardening;
use super::limits::{self, Budget, Limits};
use super::pilot::{check_limits, error_handler, protected_call};
use super::sandbox;
use super::ScriptError;

/// A hardened Lua 5.4 state: `table`, `string`, `math`, `utf8` only, the
/// memory limit, and the instruction budget and watchdog of [`Limits`] for
/// every chunk and call run through it. Errors read `file:line: message`.
pub struct Sandbox {
    lua: Lua,
    budget: Arc<Budget>,
    limits: Limits,
    xpcall: Function,
    handler: Function,
}

impl Sandbox {
    /// A fresh state under `limits`.
    pub fn new(limits: Limits) -> Result<Self, ScriptError> {
        check_limits(&limits)?;
        let lua = sandbox::new_state(limits.memory)?;
        let budget = limits::install(&lua);
        hardening::install(&lua, &budget, limits.memory)?;
        let xpcall: Function = lua.globals().raw_get("xpcall")?;
        let handler = error_handler(&lua, limits.memory)?;
        Ok(Self {
            lua,
            budget,
            limits,
            xpcall,
            handler,
        })
    }

    /// The state, to build tables and functions the scripts are given.
    pub fn lua(&self) -> &Lua {
        &self.lua
    }

    /// Runs the chunk `text` (named `name` in messages) under the load budget
    /// and returns its value.
    pub fn load(&self, name: &str, text: &str) -> Result<Value, String> {
        let chunk = self
            .lua
            .load(text)
            .set_name(format!("@{name}"))
            .into_function()
            .map_err(|e| sandbox::describe(&e))?;
        self.budget
            .start(self.limits.instructions_load, self.limits.wall_clock_load);
        self.protected(&chunk, Value::Nil, Value::Nil, &format!("{name}:1"))
    }

    /// Calls `f(a, b)` under the per-call budget; an error Lua reports
    /// without a position is located where `f` is defined.
    pub fn call(&self, f: &Function, a: Value, b: Value) -> Result<Value, String> {
        let info = f.info();
        let defined_at = format!(
            "{}:{}",
            info.short_src.unwrap_or_default(),
            info.line_defined.unwrap_or(0)
        );
        self.budget.start(
            self.limits.instructions_per_call,
            self.limits.wall_clock_per_call,
        );
        self.protected(f, a, b, &defined_at)
    }

    fn protected(&self, f: &Function, a: Value, b: Value, at: &str) -> Result<Value, String> {
        protected_call(
            &self.lua,
            &self.budget,
            &self.limits,
            &self.xpcall,
            &self.handler,
            f,
            a,
            b,
            at,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_host_script_has_no_io_and_runs_out_of_budget_with_its_position() {
        let sandbox = Sandbox::new(Limits::default()).unwrap();
        let v = sandbox.load(
            "sys.lua",
            "return io == nil and os == nil and require == nil",
        );
        assert_eq!(v.unwrap().as_boolean(), Some(true));
        let e = sandbox.load("spin.lua", "\nwhile true do end").unwrap_err();
        assert!(e.starts_with("spin.lua:2:"), "{e}");
        assert!(e.contains("instruction budget"), "{e}");
        let f: Function = sandbox
            .load("f.lua", "return function(a, b) return a + b end")
            .unwrap()
            .as_function()
            .unwrap()
            .clone();
        let sum = sandbox.call(&f, Value::Integer(2), Value::Integer(3));
        assert_eq!(sum.unwrap().as_i64(), Some(5));
        let e = sandbox.call(&f, Value::Nil, Value::Nil).unwrap_err();
        assert!(e.starts_with("f.lua:1:"), "{e}");
    }
}
