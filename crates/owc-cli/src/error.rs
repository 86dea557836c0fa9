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
    /// An output path cannot be used: it is (or resolves to) a file the command reads, names a
    /// folder or no file, or its folder cannot be created or written. Found before any work is
    /// done; nothing is written.
    #[error("{option} {}: {reason}", path.display())]
    Output {
        /// The option that gave the path (`--output`, `--radiation`).
        option: &'static str,
        /// The path as given.
        path: PathBuf,
        /// Why, with the input or the operating-system error where there is one.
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
    /// A run folder, or one of its result files, cannot be plotted (`owc plot`): missing, or
    /// malformed at the line and column named.
    #[error("{}{}: {reason}", path.display(), location(*.line, .column.as_deref()))]
    RunFolder {
        /// The folder or file at fault.
        path: PathBuf,
        /// The 1-based line of the file (1 = the header), where one is at fault.
        line: Option<u64>,
        /// The column at fault, by its header name.
        column: Option<String>,
        /// What is wrong.
        reason: String,
    },
    /// The plotting library failed to draw a figure.
    #[error("{figure}: cannot draw the figure: {reason}")]
    Draw {
        /// The figure's file name.
        figure: String,
        /// The library's error.
        reason: String,
    },
    /// Writing to the terminal failed.
    #[error("cannot write to the terminal: {0}")]
    Terminal(#[from] std::io::Error),
}

impl CliError {
    /// 2 for bad input (including an unusable `--output` or `--radiation` path), 1 for anything
    /// else.
    pub fn exit_code(&self) -> u8 {
        match self {
            CliError::Engine(e) if e.is_input_error() => 2,
            CliError::OutputFolder { .. } | CliError::Output { .. } | CliError::RunFolder { .. } => 2,
            _ => 1,
        }
    }
}

/// `, line L, column C` for an error located in a file, as far as it is known.
fn location(line: Option<u64>, column: Option<&str>) -> String {
    match (line, column) {
        (Some(line), Some(column)) => format!(", line {line}, column {column}"),
        (Some(line), None) => format!(", line {line}"),
        (None, Some(column)) => format!(", column {column}"),
        (None, None) => String::new(),
    }
}
