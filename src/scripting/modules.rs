//! Where `require` and data files (network weights) are read from: the
//! pilot's module roots only, a folder (the repository's `lua/`, an FMU's
//! `resources/`) or the copy of `lua/` built into the library.

use std::path::{Path, PathBuf};

use mlua::{Function, Lua, Table, Value};

use super::sandbox::located;
use super::shipped;

/// One place modules and data files are looked up, in order.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum ModuleRoot {
    /// A folder: `require("guidance.los")` reads `DIR/guidance/los.lua`.
    Dir(PathBuf),
    /// The shipped `lua/` folder built into the library.
    Shipped,
}

/// A file found under a root: its text and the name used in messages.
pub(crate) struct Found {
    pub name: String,
    pub text: String,
}

/// The roots of one state, kept as Lua app data.
pub(crate) struct Roots(pub Vec<ModuleRoot>);

impl Roots {
    /// Finds the file at the root-relative `rel` (already checked by [`check_relative`]).
    pub(crate) fn find(&self, rel: &str) -> Result<Option<Found>, String> {
        for root in &self.0 {
            match root {
                ModuleRoot::Dir(dir) => {
                    let path = dir.join(rel);
                    if path.is_file() {
                        let text = std::fs::read_to_string(&path)
                            .map_err(|e| format!("{}: {e}", path.display()))?;
                        return Ok(Some(Found {
                            name: display(&path),
                            text,
                        }));
                    }
                }
                ModuleRoot::Shipped => {
                    if let Some(text) = shipped::file(rel) {
                        return Ok(Some(Found {
                            name: format!("lua/{rel}"),
                            text: text.to_string(),
                        }));
                    }
                }
            }
        }
        Ok(None)
    }

    fn describe(&self) -> String {
        let names: Vec<String> = self
            .0
            .iter()
            .map(|r| match r {
                ModuleRoot::Dir(d) => display(d),
                ModuleRoot::Shipped => "the shipped lua/".into(),
            })
            .collect();
        names.join(", ")
    }
}

pub(crate) fn display(path: &Path) -> String {
    path.display().to_string()
}

/// A module name: dot-separated identifiers.
fn module_path(name: &str) -> Option<String> {
    let ok = !name.is_empty()
        && name.split('.').all(|part| {
            !part.is_empty()
                && !part.starts_with(|c: char| c.is_ascii_digit())
                && part.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
        });
    ok.then(|| format!("{}.lua", name.replace('.', "/")))
}

/// A data path relative to a root: `/`-separated parts of `[A-Za-z0-9_.-]`,
/// none of them `.` or `..`, ending in `extension`.
pub(crate) fn check_relative(rel: &str, extension: &str) -> Result<(), String> {
    let parts_ok = rel.split('/').all(|p| {
        !p.is_empty()
            && p != "."
            && p != ".."
            && p.chars()
                .all(|c| c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '.'))
    });
    if !parts_ok || !rel.ends_with(extension) {
        return Err(format!(
            "`{rel}` must be a relative path inside the script folder (letters, digits, `_-.`, \
             no `..`) ending in `{extension}`"
        ));
    }
    Ok(())
}

/// Reads a data file for a Rust function called from Lua.
pub(crate) fn read_data(lua: &Lua, rel: &str, extension: &str) -> mlua::Result<Found> {
    check_relative(rel, extension).map_err(|m| located(lua, m))?;
    let roots = lua
        .app_data_ref::<Roots>()
        .ok_or_else(|| mlua::Error::runtime("no module roots"))?;
    match roots.find(rel).map_err(|m| located(lua, m))? {
        Some(found) => Ok(found),
        None => Err(located(
            lua,
            format!("`{rel}` not found in {}", roots.describe()),
        )),
    }
}

const LOADED: &str = "biofish.loaded";

/// Installs `require(name)`: dotted module names, looked up under the roots
/// only, each run once and its result cached.
pub(crate) fn register(lua: &Lua) -> mlua::Result<()> {
    lua.set_named_registry_value(LOADED, lua.create_table()?)?;
    let require = lua.create_function(|lua, name: String| {
        let loaded: Table = lua.named_registry_value(LOADED)?;
        match loaded.raw_get::<Value>(name.as_str())? {
            Value::Nil => {}
            Value::Boolean(false) => {
                return Err(located(lua, format!("module '{name}' requires itself")))
            }
            value => return Ok(value),
        }
        let rel = module_path(&name)
            .ok_or_else(|| located(lua, format!("'{name}' is not a module name")))?;
        let found = {
            let roots = lua
                .app_data_ref::<Roots>()
                .ok_or_else(|| mlua::Error::runtime("no module roots"))?;
            match roots.find(&rel).map_err(|m| located(lua, m))? {
                Some(found) => found,
                None => {
                    return Err(located(
                        lua,
                        format!("module '{name}' not found in {}", roots.describe()),
                    ))
                }
            }
        };
        let chunk: Function = lua
            .load(found.text)
            .set_name(format!("@{}", found.name))
            .into_function()?;
        loaded.raw_set(name.as_str(), false)?;
        let value = match chunk.call::<Value>(name.as_str()) {
            Ok(Value::Nil) => Value::Boolean(true),
            Ok(value) => value,
            Err(e) => {
                loaded.raw_set(name.as_str(), Value::Nil)?;
                return Err(e);
            }
        };
        loaded.raw_set(name.as_str(), value.clone())?;
        Ok(value)
    })?;
    lua.globals().raw_set("require", require)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn module_names_map_to_files_under_the_root_only() {
        assert_eq!(
            module_path("guidance.los").as_deref(),
            Some("guidance/los.lua")
        );
        for bad in ["", "..x", "a..b", "a/b", "1a", "a.b-c", "/etc/passwd"] {
            assert!(module_path(bad).is_none(), "{bad}");
        }
        assert!(check_relative("data/net.json", ".json").is_ok());
        for bad in ["../x.json", "/x.json", "a//b.json", "a/./b.json", "a.lua"] {
            assert!(check_relative(bad, ".json").is_err(), "{bad}");
        }
    }
}
