//! The result files of a run: their names, and how a file is written so that a failure leaves
//! nothing half-written. Shared by `owc run`, `owc plot` and `owc hydro`.

use std::fs;
use std::path::Path;

use owc_core::{Column, Model};

use crate::CliError;

/// File name of the frequency-domain results.
pub const FREQUENCY_DOMAIN_FILE: &str = "frequency_domain.csv";
/// File name of the time-domain summary.
pub const TIME_DOMAIN_FILE: &str = "time_domain.csv";
/// File name of the side-by-side comparison.
pub const COMPARISON_FILE: &str = "comparison.csv";
/// File name of the `[sea_state]` results.
pub const SEA_STATES_FILE: &str = "sea_states.csv";
/// File name of the power matrix.
pub const POWER_MATRIX_FILE: &str = "power_matrix.csv";
/// File name of the annual energy.
pub const ANNUAL_ENERGY_FILE: &str = "annual_energy.csv";

/// File name of the irregular time-domain runs.
pub const IRREGULAR_TIME_DOMAIN_FILE: &str = "irregular_time_domain.csv";

/// Name of the time-series file of one model, sea state (its index in
/// irregular_time_domain.csv) and seed.
pub fn irregular_time_series_file(model: Model, sea_state_index: usize, seed: u64) -> String {
    format!(
        "time_series_{}_sea_state_{sea_state_index}_seed_{seed}.csv",
        model.name()
    )
}

/// Name of the time-series file of one model and frequency.
pub fn time_series_file(model: Model, omega_rad_s: f64) -> String {
    format!("time_series_{}_omega_{omega_rad_s:.4}.csv", model.name())
}

/// Writes a CSV file: the header row of `columns`, then one row per element of `rows`.
pub(crate) fn write_csv<R>(path: &Path, columns: &[Column<R>], rows: &[R]) -> std::io::Result<()> {
    let mut writer = csv::Writer::from_path(path)?;
    writer.write_record(columns.iter().map(|c| c.name))?;
    for row in rows {
        writer.write_record(columns.iter().map(|c| (c.value)(row).render()))?;
    }
    writer.flush()
}

/// Writes a CSV file atomically (see [`write_atomically`]).
pub fn write_csv_atomically<R>(path: &Path, columns: &[Column<R>], rows: &[R]) -> Result<(), CliError> {
    write_atomically(path, |temporary| write_csv(temporary, columns, rows))
}

/// Writes a text file atomically (see [`write_atomically`]).
pub fn write_text_atomically(path: &Path, text: &str) -> Result<(), CliError> {
    write_atomically(path, |temporary| fs::write(temporary, text))
}

/// Writes through a temporary sibling and a rename, so that a failure leaves no half-written
/// result behind.
fn write_atomically(path: &Path, write: impl FnOnce(&Path) -> std::io::Result<()>) -> Result<(), CliError> {
    let write_error = |source| CliError::Write {
        path: path.to_path_buf(),
        source,
    };
    if let Some(parent) = path.parent() {
        fs::create_dir_all(parent).map_err(write_error)?;
    }
    let mut name = path.file_name().unwrap_or_default().to_os_string();
    name.push(".partial");
    let temporary = path.with_file_name(name);
    match write(&temporary).and_then(|()| fs::rename(&temporary, path)) {
        Ok(()) => Ok(()),
        Err(source) => {
            let _ = fs::remove_file(&temporary);
            Err(write_error(source))
        }
    }
}
