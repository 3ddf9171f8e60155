use thiserror::Error;

use crate::check::InvalidParameter;

/// Errors of the Lua layer. Script errors read `file:line: message`.
#[derive(Debug, Error)]
pub enum ScriptError {
    /// A parameter outside its allowed range.
    #[error(transparent)]
    Invalid(#[from] InvalidParameter),
    /// A syntax error or an error while running the mission file or a module it requires.
    #[error("{0}")]
    Load(String),
    /// The mission table is malformed: `file: field `name`: message`.
    #[error("{file}: mission field `{field}`: {message}")]
    Mission {
        file: String,
        field: String,
        message: String,
    },
    /// A file the mission names could not be read.
    #[error("{path}: {message}")]
    File { path: String, message: String },
    #[error("Lua: {0}")]
    Lua(String),
}

impl From<mlua::Error> for ScriptError {
    fn from(e: mlua::Error) -> Self {
        ScriptError::Lua(super::sandbox::describe(&e))
    }
}
