//! The sandbox's closed escape hatches: what the count hook alone cannot stop.
//!
//! - **No finalizers.** Lua 5.4 turns hooks off while a `__gc` finalizer runs,
//!   and runs every pending finalizer when the state is closed: a looping
//!   finalizer hangs the host beyond every budget. `setmetatable` refuses a
//!   metatable with a `__gc` field (a field added later does not arm a
//!   finalizer, Lua 5.4 manual §2.5.3); userdata metatables are mlua's and
//!   protected by `__metatable`.
//! - **No catching the budget.** `pcall` and `xpcall` re-raise once the
//!   instruction budget or the watchdog is exhausted, so a loop around a
//!   `pcall` cannot outlast its budget.
//! - **Library work is charged.** Functions whose C loops grow with their
//!   arguments charge that work to the budget before they run: `string.rep`
//!   (an empty string repeated 10¹⁵ times loops 10¹⁵ times in C),
//!   `table.move` (a range of 10¹⁸ indices), `table.concat`, `table.unpack`,
//!   `table.sort` (n·log₂n), `table.insert`/`table.remove`. String patterns are
//!   in [`super::pattern`].

use std::sync::Arc;

use mlua::{Function, Lua, MultiValue, Table, Value};

use super::limits::{Budget, HOST_CALL};
use super::pattern;
use super::sandbox::located;

/// Registry key prefix of the original library functions.
const RAW: &str = "biofish.raw.";

/// Installs every guard on a fresh state whose budget is `budget`.
pub(crate) fn install(lua: &Lua, budget: &Arc<Budget>, memory: usize) -> mlua::Result<()> {
    let globals = lua.globals();
    guard_setmetatable(lua, &globals)?;
    guard_pcall(lua, &globals, Arc::clone(budget))?;
    guard_xpcall(lua, &globals, Arc::clone(budget))?;
    let string: Table = globals.raw_get("string")?;
    guard_rep(lua, &string, Arc::clone(budget), memory)?;
    let table: Table = globals.raw_get("table")?;
    for (name, cost) in [
        ("table.move", move_cost as CostFn),
        ("table.concat", concat_cost),
        ("table.unpack", unpack_cost),
        ("table.sort", sort_cost),
        ("table.insert", length_cost),
        ("table.remove", length_cost),
    ] {
        charge(lua, &table, name, Arc::clone(budget), cost)?;
    }
    pattern::register(lua, Arc::clone(budget), memory)
}

/// Moves `library[name]` into the registry and returns its key.
fn keep_raw(lua: &Lua, library: &Table, qualified: &str) -> mlua::Result<String> {
    let field = qualified.rsplit('.').next().unwrap_or(qualified);
    let raw: Function = library.raw_get(field)?;
    let key = format!("{RAW}{qualified}");
    lua.set_named_registry_value(&key, raw)?;
    Ok(key)
}

fn guard_setmetatable(lua: &Lua, globals: &Table) -> mlua::Result<()> {
    let key = keep_raw(lua, globals, "setmetatable")?;
    let guarded = lua.create_function(move |lua, (t, mt): (Value, Value)| {
        if let Value::Table(mt) = &mt {
            if !mt.raw_get::<Value>("__gc")?.is_nil() {
                return Err(located(
                    lua,
                    "setmetatable: __gc finalizers are not allowed in the sandbox \
                     (they run outside every budget)",
                ));
            }
        }
        let raw: Function = lua.named_registry_value(&key)?;
        raw.call::<Value>((t, mt))
    })?;
    globals.raw_set("setmetatable", guarded)
}

/// Calls the original protected-call function under `key` and re-raises when
/// the budget ran out inside it.
fn protected(lua: &Lua, key: &str, budget: &Budget, args: MultiValue) -> mlua::Result<MultiValue> {
    let raw: Function = lua.named_registry_value(key)?;
    let out = raw.call::<MultiValue>(args)?;
    if budget.exhausted() {
        return Err(located(lua, budget.message()));
    }
    Ok(out)
}

fn guard_pcall(lua: &Lua, globals: &Table, budget: Arc<Budget>) -> mlua::Result<()> {
    let key = keep_raw(lua, globals, "pcall")?;
    let guarded =
        lua.create_function(move |lua, args: MultiValue| protected(lua, &key, &budget, args))?;
    globals.raw_set("pcall", guarded)
}

/// `xpcall(f, handler, ...)`. Lua runs a message handler before it unwinds,
/// and an error raised by the count hook leaves hooks off until then: a script
/// handler would run unbudgeted. So the script's handler runs only for errors
/// of the script's own; once the budget is exhausted the message goes through
/// unhandled, and the call re-raises as `pcall` does.
fn guard_xpcall(lua: &Lua, globals: &Table, budget: Arc<Budget>) -> mlua::Result<()> {
    let key = keep_raw(lua, globals, "xpcall")?;
    let guarded = lua.create_function(move |lua, mut args: MultiValue| {
        if let Some(Value::Function(handler)) = args.get(1).cloned() {
            let b = Arc::clone(&budget);
            let wrapped = lua.create_function(move |_, message: MultiValue| {
                if b.exhausted() {
                    return Ok(message);
                }
                handler.call::<MultiValue>(message)
            })?;
            if let Some(slot) = args.get_mut(1) {
                *slot = Value::Function(wrapped);
            }
        }
        protected(lua, &key, &budget, args)
    })?;
    globals.raw_set("xpcall", guarded)
}

/// The instructions a call with these arguments is charged.
type CostFn = fn(&Lua, &MultiValue) -> mlua::Result<i64>;

/// Replaces `library[field]` by a function that charges `cost` to the budget, then calls it.
fn charge(
    lua: &Lua,
    library: &Table,
    qualified: &str,
    budget: Arc<Budget>,
    cost: CostFn,
) -> mlua::Result<()> {
    let key = keep_raw(lua, library, qualified)?;
    let field = qualified
        .rsplit('.')
        .next()
        .unwrap_or(qualified)
        .to_string();
    let charged = lua.create_function(move |lua, args: MultiValue| {
        let work = cost(lua, &args)?;
        budget
            .charge(work.saturating_add(HOST_CALL))
            .map_err(|m| located(lua, m))?;
        let raw: Function = lua.named_registry_value(&key)?;
        raw.call::<MultiValue>(args)
    })?;
    library.raw_set(field, charged)
}

fn integer(v: Option<&Value>) -> Option<i64> {
    match v? {
        Value::Integer(i) => Some(*i),
        Value::Number(x) if x.fract() == 0.0 && x.abs() < 9.2e18 => Some(*x as i64),
        _ => None,
    }
}

/// `#t` of the first argument (0 when it is not a table; the call then fails on its own).
fn length(args: &MultiValue) -> mlua::Result<i64> {
    match args.front() {
        Some(Value::Table(t)) => Ok(t.len()?),
        _ => Ok(0),
    }
}

/// Bytes copied per instruction charged.
const BYTES_PER_STEP: i128 = 256;

/// `string.rep(s, n, sep)`: one instruction per 256 repetitions and per 256
/// bytes of result. An empty result (n ≤ 0, or empty `s` and `sep`) is
/// returned without the C loop, which would otherwise run n times; a result
/// beyond the memory limit goes to Lua's allocator, which refuses it at once.
fn guard_rep(lua: &Lua, string: &Table, budget: Arc<Budget>, memory: usize) -> mlua::Result<()> {
    let key = keep_raw(lua, string, "string.rep")?;
    let guarded = lua.create_function(move |lua, args: MultiValue| {
        let len = |i: usize| -> mlua::Result<i128> {
            Ok(match args.get(i) {
                Some(v @ (Value::String(_) | Value::Integer(_) | Value::Number(_))) => lua
                    .coerce_string(v.clone())?
                    .map_or(0, |s| s.as_bytes().len() as i128),
                _ => 0,
            })
        };
        budget.charge(HOST_CALL).map_err(|m| located(lua, m))?;
        let n = integer(args.get(1)).unwrap_or(0) as i128;
        let bytes = n.max(0) * len(0)? + (n - 1).max(0) * len(2)?;
        if n > 0 && bytes == 0 {
            return Ok(MultiValue::from_vec(vec![Value::String(
                lua.create_string("")?,
            )]));
        }
        if bytes <= memory as i128 {
            let cost = (n + bytes) / BYTES_PER_STEP;
            budget.charge(cost as i64).map_err(|m| located(lua, m))?;
        }
        let raw: Function = lua.named_registry_value(&key)?;
        raw.call::<MultiValue>(args)
    })?;
    string.raw_set("rep", guarded)
}

/// `table.move(a1, f, e, t)`: one instruction per element moved.
fn move_cost(_: &Lua, args: &MultiValue) -> mlua::Result<i64> {
    match (integer(args.get(1)), integer(args.get(2))) {
        (Some(f), Some(e)) if e >= f => {
            Ok((e as i128 - f as i128 + 1).min(i64::MAX as i128) as i64)
        }
        _ => Ok(0),
    }
}

/// One instruction per element of `i..=j`, the arguments at `i_at` and
/// `i_at + 1` (default `1` and `#t`).
fn range(args: &MultiValue, i_at: usize) -> mlua::Result<i64> {
    let i = integer(args.get(i_at)).unwrap_or(1);
    let j = match integer(args.get(i_at + 1)) {
        Some(j) => j,
        None => length(args)?,
    };
    Ok(if j >= i {
        (j as i128 - i as i128 + 1).min(i64::MAX as i128) as i64
    } else {
        0
    })
}

/// `table.concat(t, sep, i, j)`: one per element.
fn concat_cost(_: &Lua, args: &MultiValue) -> mlua::Result<i64> {
    range(args, 2)
}

/// `table.unpack(t, i, j)`: one per element.
fn unpack_cost(_: &Lua, args: &MultiValue) -> mlua::Result<i64> {
    range(args, 1)
}

/// `table.sort(t)`: n·⌈log₂(n + 1)⌉ comparisons.
fn sort_cost(_: &Lua, args: &MultiValue) -> mlua::Result<i64> {
    let n = length(args)?.max(0);
    let log = 64 - (n as u64).leading_zeros() as i64;
    Ok(n.saturating_mul(log))
}

/// `table.insert`, `table.remove`: up to `#t` elements shifted.
fn length_cost(_: &Lua, args: &MultiValue) -> mlua::Result<i64> {
    length(args)
}
