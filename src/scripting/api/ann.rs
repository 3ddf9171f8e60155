//! `biofish.ann`: feed-forward networks ([`Mlp`]) as userdata, evaluated in Rust.

use mlua::{Lua, UserData, UserDataMethods};

use super::namespace;
use crate::control::Mlp;
use crate::scripting::modules::read_data;
use crate::scripting::sandbox::located;

struct LuaMlp(Mlp);

impl UserData for LuaMlp {
    fn add_methods<M: UserDataMethods<Self>>(methods: &mut M) {
        methods.add_method("eval", |lua, this, inputs: Vec<f64>| {
            this.0.eval(&inputs).map_err(|e| located(lua, e))
        });
        methods.add_method("n_inputs", |_, this, ()| Ok(this.0.n_inputs()));
        methods.add_method("n_outputs", |_, this, ()| Ok(this.0.n_outputs()));
        methods.add_method("input_names", |_, this, ()| Ok(this.0.inputs.clone()));
    }
}

pub(super) fn register(lua: &Lua) -> mlua::Result<()> {
    let module = lua.create_table()?;
    module.raw_set(
        "load",
        lua.create_function(|lua, rel: String| {
            let found = read_data(lua, &rel, ".json")?;
            Mlp::from_json(&found.text)
                .map(LuaMlp)
                .map_err(|e| located(lua, format!("{}: {e}", found.name)))
        })?,
    )?;
    module.raw_set(
        "from_json",
        lua.create_function(|lua, text: String| {
            Mlp::from_json(&text)
                .map(LuaMlp)
                .map_err(|e| located(lua, e))
        })?,
    )?;
    namespace(lua)?.raw_set("ann", module)
}
