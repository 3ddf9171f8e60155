//! Errors of training-data generation and network training.

use std::path::PathBuf;

use thiserror::Error;

/// What can go wrong generating data or training a network.
#[derive(Debug, Error)]
pub enum TrainingError {
    /// A results folder holds cases made with other settings.
    #[error("{dir}: holds {kind} cases made with other settings ({differences}); use another folder or the same settings")]
    SettingsChanged {
        /// The data folder.
        dir: PathBuf,
        /// Which experiment.
        kind: String,
        /// The fields that differ, `name: old → new`.
        differences: String,
    },
    /// A data folder or file is not what it should be.
    #[error("{path}: {message}")]
    Data {
        /// The file or folder.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// A file could not be read, written or renamed.
    #[error("{path}: {source}")]
    File {
        /// The file.
        path: PathBuf,
        /// The operating system's error.
        source: std::io::Error,
    },
    /// Training settings or a data set that cannot be trained on.
    #[error("training: {0}")]
    Train(String),
    /// A parameter out of its range.
    #[error(transparent)]
    Invalid(#[from] crate::check::InvalidParameter),
    /// Writing a results file.
    #[error(transparent)]
    Io(#[from] crate::io::IoError),
}

pub(crate) fn file_error(path: &std::path::Path, source: std::io::Error) -> TrainingError {
    TrainingError::File {
        path: path.to_path_buf(),
        source,
    }
}
