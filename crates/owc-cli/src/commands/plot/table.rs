//! A result CSV file read by column name, every cell checked before anything is drawn.

use std::collections::HashMap;
use std::io::Read;
use std::path::{Path, PathBuf};

use owc_core::case::limits::Bytes;
use owc_core::Number;

use crate::CliError;

/// The largest magnitude of a value `owc plot` draws: far beyond any physical result, and small
/// enough that every axis range, margin and quotient a figure computes stays finite (the
/// largest f64 is 1.8e308).
pub const LARGEST_PLOTTED_MAGNITUDE: f64 = 1e300;

/// One CSV file of a run folder: its header and its rows, as text.
#[derive(Debug)]
pub struct Table {
    path: PathBuf,
    columns: HashMap<String, usize>,
    rows: Vec<Vec<String>>,
}

/// The error of one cell, one line or the whole file; exit code 2.
fn refuse(path: &Path, line: Option<u64>, column: Option<&str>, reason: impl Into<String>) -> CliError {
    CliError::RunFolder {
        path: path.to_path_buf(),
        line,
        column: column.map(str::to_string),
        reason: reason.into(),
    }
}

impl Table {
    /// Reads a whole file. Refuses a file larger than `maximum_bytes`, an unreadable file, an
    /// empty or duplicated header name, a file with no header, and a row whose number of cells
    /// differs from the header's.
    pub fn read(path: &Path, maximum_bytes: u64) -> Result<Table, CliError> {
        let too_large = |size: String| {
            refuse(
                path,
                None,
                None,
                format!(
                    "the file is {size}, more than the {} a result file may have (--maximum-file-bytes raises the limit)",
                    Bytes(maximum_bytes as f64)
                ),
            )
        };
        let file = std::fs::File::open(path).map_err(|e| refuse(path, None, None, format!("cannot read: {e}")))?;
        let size = file.metadata().map(|m| m.len()).unwrap_or(0);
        if size > maximum_bytes {
            return Err(too_large(Bytes(size as f64).to_string()));
        }
        // The limit holds while reading too, should the file grow or not report its size.
        let mut text = Vec::new();
        file.take(maximum_bytes.saturating_add(1))
            .read_to_end(&mut text)
            .map_err(|e| refuse(path, None, None, format!("cannot read: {e}")))?;
        if text.len() as u64 > maximum_bytes {
            return Err(too_large(format!("more than {}", Bytes(maximum_bytes as f64))));
        }
        let mut reader = csv::ReaderBuilder::new()
            .has_headers(false)
            .flexible(true)
            .from_reader(text.as_slice());
        let mut records = reader.records();
        let header = match records.next() {
            None => return Err(refuse(path, Some(1), None, "the file is empty: no header row")),
            Some(record) => record.map_err(|e| refuse(path, Some(1), None, format!("cannot read the header: {e}")))?,
        };
        let mut columns = HashMap::new();
        for (index, name) in header.iter().enumerate() {
            if name.is_empty() {
                return Err(refuse(
                    path,
                    Some(1),
                    None,
                    format!("header cell {} is empty", index + 1),
                ));
            }
            if columns.insert(name.to_string(), index).is_some() {
                return Err(refuse(
                    path,
                    Some(1),
                    Some(name),
                    "the column name appears twice in the header",
                ));
            }
        }
        let mut rows = Vec::new();
        for record in records {
            let record = record.map_err(|e| {
                let line = e.position().map(|p| p.line());
                refuse(path, line, None, format!("cannot read: {e}"))
            })?;
            let line = record.position().map_or(rows.len() as u64 + 2, |p| p.line());
            if record.len() != header.len() {
                return Err(refuse(
                    path,
                    Some(line),
                    None,
                    format!("{} cells where the header has {}", record.len(), header.len()),
                ));
            }
            rows.push(record.iter().map(str::to_string).collect());
        }
        Ok(Table {
            path: path.to_path_buf(),
            columns,
            rows,
        })
    }

    /// The file this table was read from.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The header's column names, in file order.
    pub fn column_names(&self) -> Vec<&str> {
        let mut names: Vec<(&str, usize)> = self.columns.iter().map(|(n, &i)| (n.as_str(), i)).collect();
        names.sort_by_key(|&(_, i)| i);
        names.into_iter().map(|(n, _)| n).collect()
    }

    /// Whether the header has column `name`.
    pub fn has(&self, name: &str) -> bool {
        self.columns.contains_key(name)
    }

    fn index(&self, name: &str) -> Result<usize, CliError> {
        self.columns
            .get(name)
            .copied()
            .ok_or_else(|| refuse(&self.path, Some(1), Some(name), "the header has no such column"))
    }

    /// The text cells of column `name`.
    pub fn text(&self, name: &str) -> Result<Vec<&str>, CliError> {
        let index = self.index(name)?;
        Ok(self.rows.iter().map(|row| row[index].as_str()).collect())
    }

    /// The numeric cells of column `name`: `None` for an empty cell (a DOF the model holds
    /// fixed, a quotient with no value); a cell that is not a finite number of magnitude at most
    /// [`LARGEST_PLOTTED_MAGNITUDE`] is refused with its line.
    pub fn numbers(&self, name: &str) -> Result<Vec<Option<f64>>, CliError> {
        let index = self.index(name)?;
        self.rows
            .iter()
            .enumerate()
            .map(|(row, cells)| {
                let cell = cells[index].trim();
                if cell.is_empty() {
                    return Ok(None);
                }
                let at = |reason: String| refuse(&self.path, Some(row as u64 + 2), Some(name), reason);
                match cell.parse::<f64>() {
                    Ok(value) if value.abs() <= LARGEST_PLOTTED_MAGNITUDE => Ok(Some(value)),
                    Ok(value) if value.is_finite() => Err(at(format!(
                        "{} is beyond ±{}, the largest magnitude a figure draws",
                        Number(value),
                        Number(LARGEST_PLOTTED_MAGNITUDE)
                    ))),
                    _ => Err(refuse(
                        &self.path,
                        Some(row as u64 + 2),
                        Some(name),
                        format!("'{cell}' is not a finite number"),
                    )),
                }
            })
            .collect()
    }

    /// Like [`numbers`](Self::numbers), but an empty cell is refused too (an abscissa).
    pub fn required_numbers(&self, name: &str) -> Result<Vec<f64>, CliError> {
        let values = self.numbers(name)?;
        values
            .iter()
            .enumerate()
            .map(|(row, value)| {
                value.ok_or_else(|| refuse(&self.path, Some(row as u64 + 2), Some(name), "the cell is empty"))
            })
            .collect()
    }

    /// The `model` column as models, each `sdof` or `mdof`.
    pub fn models(&self) -> Result<Vec<Model>, CliError> {
        self.text("model")?
            .into_iter()
            .enumerate()
            .map(|(row, cell)| match cell {
                "sdof" => Ok(Model::Sdof),
                "mdof" => Ok(Model::Mdof),
                other => Err(refuse(
                    &self.path,
                    Some(row as u64 + 2),
                    Some("model"),
                    format!("'{other}' is not a model (sdof or mdof)"),
                )),
            })
            .collect()
    }
}

/// The two models of a run (PHYSICS.md §1).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Model {
    /// The water column alone, the body fixed.
    Sdof,
    /// Surge, heave, pitch and the water column.
    Mdof,
}

impl Model {
    /// Both models, in the order the run writes them.
    pub const ALL: [Model; 2] = [Model::Sdof, Model::Mdof];

    /// The label of legends and titles.
    pub fn label(self) -> &'static str {
        match self {
            Model::Sdof => "SDOF",
            Model::Mdof => "MDOF",
        }
    }

    /// The name in CSV cells and file names.
    pub fn name(self) -> &'static str {
        match self {
            Model::Sdof => "sdof",
            Model::Mdof => "mdof",
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table(text: &str) -> (tempfile::TempDir, Result<Table, CliError>) {
        let dir = tempfile::tempdir().expect("tempdir");
        let path = dir.path().join("t.csv");
        std::fs::write(&path, text).expect("write");
        let table = Table::read(&path, 1 << 20);
        (dir, table)
    }

    #[test]
    fn columns_are_found_by_name_and_empty_cells_are_gaps() {
        let (_dir, t) = table("b,a\n1.5,\n,2\n");
        let t = t.expect("reads");
        assert_eq!(t.numbers("a").expect("a"), [None, Some(2.0)]);
        assert_eq!(t.numbers("b").expect("b"), [Some(1.5), None]);
        assert!(t.required_numbers("b").is_err());
    }

    #[test]
    fn bad_cells_and_ragged_rows_name_the_line_and_column() {
        let (_dir, t) = table("a,b\n1,2\n3,x\n");
        let error = t.expect("reads").numbers("b").expect_err("x is no number");
        let text = error.to_string();
        assert!(text.contains("line 3") && text.contains("column b"), "{text}");
        assert_eq!(error.exit_code(), 2);
        let (_dir, t) = table("a,b\n1,2\n3\n");
        let text = t.expect_err("ragged").to_string();
        assert!(text.contains("line 3"), "{text}");
        let (_dir, t) = table("a,b\n1,inf\n");
        assert!(t.expect("reads").numbers("b").is_err());
        let (_dir, t) = table("a,a\n1,2\n");
        assert!(t.is_err());
    }
}
