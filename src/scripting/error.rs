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
        /// The mission file.
        file: String,
        /// The field of the mission table.
        field: String,
        /// What is wrong with it.
        message: String,
    },
    /// A file the mission names could not be read.
    #[error("{path}: {message}")]
    File {
        /// The file as the mission names it.
        path: String,
        /// What went wrong.
        message: String,
    },
    /// An error of the Lua runtime outside a script's own code.
    #[error("Lua: {0}")]
    Lua(String),
}

impl From<mlua::Error> for ScriptError {
    fn from(e: mlua::Error) -> Self {
        ScriptError::Lua(super::sandbox::describe(&e))
    }
}
