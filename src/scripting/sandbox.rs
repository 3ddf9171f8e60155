//! The sandboxed Lua state: which standard libraries a script sees, and how
//! its errors are turned into `file:line: message`.

use mlua::{Lua, LuaOptions, StdLib, Value};

/// Base functions removed from every state: no code loading from strings or
/// files, no access to the collector.
const REMOVED_GLOBALS: [&str; 5] = ["load", "loadfile", "dofile", "collectgarbage", "require"];

/// The seed of `math.random` in every state, so that runs repeat bit for bit.
pub const RANDOM_SEED: i64 = 0;

/// A fresh state with `table`, `string`, `math` and `utf8` only (no `io`,
/// `os`, `debug`, `package` or `coroutine`), `math.random` seeded with
/// [`RANDOM_SEED`], and the removed base functions gone.
pub(crate) fn new_state(memory_limit: usize) -> mlua::Result<Lua> {
    let libs = StdLib::TABLE | StdLib::STRING | StdLib::MATH | StdLib::UTF8;
    let lua = Lua::new_with(libs, LuaOptions::new())?;
    let globals = lua.globals();
    for name in REMOVED_GLOBALS {
        globals.raw_set(name, Value::Nil)?;
    }
    lua.load(format!("math.randomseed({RANDOM_SEED})"))
        .set_name("=sandbox")
        .exec()?;
    lua.set_memory_limit(memory_limit)?;
    Ok(lua)
}

/// The message of a Lua error without mlua's wrapping or the stack traceback.
pub(crate) fn describe(e: &mlua::Error) -> String {
    let text = match e {
        mlua::Error::SyntaxError { message, .. } => message.clone(),
        mlua::Error::RuntimeError(m) => m.clone(),
        mlua::Error::MemoryError(_) => MEMORY_MESSAGE.to_string(),
        mlua::Error::CallbackError { cause, .. } => describe(cause),
        mlua::Error::WithContext { context, cause } => format!("{context}: {}", describe(cause)),
        mlua::Error::BadArgument { to, pos, cause, .. } => format!(
            "bad argument #{pos}{}: {}",
            to.as_ref()
                .map(|t| format!(" to '{t}'"))
                .unwrap_or_default(),
            describe(cause)
        ),
        other => other.to_string(),
    };
    match text.find("\nstack traceback:") {
        Some(i) => text[..i].to_string(),
        None => text,
    }
}

/// What Lua says when an allocation fails.
pub(crate) const MEMORY_MESSAGE: &str = "not enough memory";

/// `file:line` of the innermost Lua function on the stack, if any.
pub(crate) fn lua_position(lua: &Lua) -> Option<String> {
    (0..64).find_map(|level| {
        let debug = lua.inspect_stack(level)?;
        let line = debug.curr_line();
        let source = debug.source();
        (matches!(source.what, "Lua" | "main") && line > 0)
            .then(|| format!("{}:{line}", source.short_src.unwrap_or_default()))
    })
}

/// True if `message` already starts with a `source:line:` position.
pub(crate) fn has_position(message: &str) -> bool {
    message.split_once(": ").is_some_and(|(head, _)| {
        head.rsplit_once(':')
            .is_some_and(|(src, line)| !src.is_empty() && line.parse::<u32>().is_ok())
    })
}

/// A runtime error located at the Lua code that called the current Rust function.
pub(crate) fn located(lua: &Lua, message: impl std::fmt::Display) -> mlua::Error {
    match lua_position(lua) {
        Some(at) => mlua::Error::runtime(format!("{at}: {message}")),
        None => mlua::Error::runtime(message.to_string()),
    }
}
