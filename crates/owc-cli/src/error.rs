//! The error type of the command line.

use std::path::PathBuf;

/// What can fail in `owc`: the engine, the output folder, or writing the results.
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    /// The engine refused the input or failed to solve.
    #[error(transparent)]
    Engine(#[from] owc_core::Error),
    /// The output folder cannot be used; found before anything is solved.
    #[error("--output {}: cannot be used as the output folder: {reason}", path.display())]
    OutputFolder {
        /// The folder (or the entry in it) at fault.
        path: PathBuf,
        /// Why, with the operating-system error where there is one.
        reason: String,
    },
    /// A result file could not be written.
    #[error("{}: cannot write: {source}", path.display())]
    Write {
        /// The file or folder.
        path: PathBuf,
        /// The operating-system error.
        #[source]
        source: std::io::Error,
    },
    /// Writing to the terminal failed.
    #[error("cannot write to the terminal: {0}")]
    Terminal(#[from] std::io::Error),
}

impl CliError {
    /// 2 for bad input (including an unusable `--output` folder), 1 for anything else.
    pub fn exit_code(&self) -> u8 {
        match self {
            CliError::Engine(e) if e.is_input_error() => 2,
            CliError::OutputFolder { .. } => 2,
            _ => 1,
        }
    }
}
