//! Measured points to set beside owc's results: the `[validation]` table of a case
//! (docs/CASE_FORMAT.md). A CSV of `period_s,capture_width_ratio` (and optionally a `source`
//! per point) is read and checked with the case; `owc run` copies the points into the run folder
//! as `validation.csv` ([`VALIDATION_COLUMNS`]), and `owc plot` overlays them on Figure 13.

use std::path::{Path, PathBuf};

use crate::error::{Error, Number, Result};

/// File name of the measured points in a run folder.
pub const VALIDATION_FILE: &str = "validation.csv";

/// Legend text when the case gives no `label`.
pub const DEFAULT_LABEL: &str = "measured";

/// The columns of `validation.csv` in a run folder: (name, unit, meaning).
pub const VALIDATION_COLUMNS: [(&str, &str, &str); 4] = [
    ("period_s", "s", "wave period T of the measured point"),
    (
        "capture_width_ratio",
        "-",
        "measured capture width ratio P̄/P_reg, a fraction (1 = 100 %)",
    ),
    ("label", "text", "legend text of the data set (`validation.label`)"),
    (
        "source",
        "text",
        "where the point comes from: the file's `source` column, else `validation.source`",
    ),
];

/// One measured point.
#[derive(Debug, Clone, PartialEq)]
pub struct MeasuredPoint {
    /// Wave period T, s.
    pub period_s: f64,
    /// Capture width ratio, a fraction.
    pub capture_width_ratio: f64,
    /// Where this point comes from.
    pub source: String,
}

/// The measured points of a case.
#[derive(Debug, Clone, PartialEq)]
pub struct Validation {
    /// The CSV file they were read from.
    pub file: PathBuf,
    /// Legend text.
    pub label: String,
    /// Where the points come from.
    pub source: String,
    /// The points, in file order.
    pub points: Vec<MeasuredPoint>,
}

impl Validation {
    /// The points as `validation.csv` text (header [`VALIDATION_COLUMNS`], quoted where needed).
    pub fn to_csv(&self) -> Result<String> {
        let mut writer = csv::Writer::from_writer(Vec::new());
        let failed = |e: csv::Error| Error::invalid(&self.file, "validation", format!("cannot write the points: {e}"));
        writer
            .write_record(VALIDATION_COLUMNS.iter().map(|c| c.0))
            .map_err(failed)?;
        for point in &self.points {
            writer
                .write_record([
                    format!("{:?}", point.period_s),
                    format!("{:?}", point.capture_width_ratio),
                    self.label.clone(),
                    point.source.clone(),
                ])
                .map_err(failed)?;
        }
        let bytes = writer
            .into_inner()
            .map_err(|e| Error::invalid(&self.file, "validation", format!("cannot write the points: {e}")))?;
        String::from_utf8(bytes).map_err(|e| Error::invalid(&self.file, "validation", e.to_string()))
    }
}

/// The `[validation]` table as the case file gives it (the case module fills it in from its
/// file mirror, so this module needs nothing of the case layer).
pub(crate) struct ValidationSpec<'a> {
    /// CSV path, relative to the case file.
    pub file: &'a str,
    /// Where the points come from.
    pub source: &'a str,
    /// Legend text (default "measured").
    pub label: Option<&'a str>,
}

/// Reads and checks the `[validation]` table and its CSV (`case_path` anchors the relative
/// path). `#` comment lines and blank lines are skipped; errors name the file and the line.
pub(crate) fn read(section: &ValidationSpec<'_>, case_path: &Path) -> Result<Validation> {
    let source = section.source.trim();
    if source.is_empty() {
        return Err(Error::invalid(
            case_path,
            "validation.source",
            "must say where the points come from (paper, figure or table), got an empty text",
        ));
    }
    let label = section.label.unwrap_or(DEFAULT_LABEL).trim();
    if label.is_empty() {
        return Err(Error::invalid(
            case_path,
            "validation.label",
            "is empty: leave it out for `measured`",
        ));
    }
    let file = case_path.parent().unwrap_or(Path::new("")).join(section.file);
    let text = std::fs::read_to_string(&file).map_err(|e| {
        Error::invalid(
            case_path,
            "validation.file",
            format!("cannot read {}: {e}", file.display()),
        )
    })?;
    let text = text.strip_prefix('\u{feff}').unwrap_or(&text);
    // The csv reader ends an unterminated quoted field at the end of the file without an error,
    // swallowing every line after the quote: refuse that first.
    if let Some(line) = unterminated_quote_line(text) {
        return Err(Error::invalid(
            &file,
            format!("line {line}"),
            "a quoted field opened here is never closed (the quote runs to the end of the file): close it with `\"` (a quote inside a quoted field is written `\"\"`)",
        ));
    }
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(false)
        .flexible(true)
        .comment(Some(b'#'))
        .trim(csv::Trim::All)
        .from_reader(text.as_bytes());
    let mut records = reader
        .records()
        .filter(|r| !matches!(r, Ok(rec) if rec.iter().all(str::is_empty)));
    let line_of = |r: &csv::StringRecord| r.position().map_or(0, |p| p.line());
    let header = match records.next() {
        None => return Err(Error::invalid(&file, "header", "the file holds no header and no data")),
        Some(r) => r.map_err(|e| Error::invalid(&file, "header", format!("cannot read: {e}")))?,
    };
    let names: Vec<&str> = header.iter().collect();
    let has_source = match names.as_slice() {
        ["period_s", "capture_width_ratio"] => false,
        ["period_s", "capture_width_ratio", "source"] => true,
        other => {
            return Err(Error::invalid(
                &file,
                format!("line {}", line_of(&header)),
                format!(
                "the header must be `period_s,capture_width_ratio` or `period_s,capture_width_ratio,source`, got `{}`",
                other.join(",")
            ),
            ))
        }
    };
    let mut points = Vec::new();
    for record in records {
        let record = record.map_err(|e| {
            let line = e.position().map_or(0, |p| p.line());
            Error::invalid(&file, format!("line {line}"), format!("cannot read: {e}"))
        })?;
        let line = line_of(&record);
        if record.len() != names.len() {
            return Err(Error::invalid(
                &file,
                format!("line {line}"),
                format!("needs {} fields, got {}", names.len(), record.len()),
            ));
        }
        let at = |column: &str| format!("line {line}, column `{column}`");
        let parse = |k: usize, column: &str| -> Result<f64> {
            let text = &record[k];
            let value: f64 = text
                .parse()
                .map_err(|_| Error::invalid(&file, at(column), format!("`{text}` is not a number")))?;
            if value.is_finite() {
                Ok(value)
            } else {
                Err(Error::invalid(
                    &file,
                    at(column),
                    format!("must be finite, got {}", Number(value)),
                ))
            }
        };
        let period_s = parse(0, "period_s")?;
        if period_s <= 0.0 {
            return Err(Error::invalid(
                &file,
                at("period_s"),
                format!("must be > 0 s, got {}", Number(period_s)),
            ));
        }
        let capture_width_ratio = parse(1, "capture_width_ratio")?;
        if capture_width_ratio < 0.0 {
            return Err(Error::invalid(
                &file,
                at("capture_width_ratio"),
                format!(
                    "must be ≥ 0 (a fraction: 1.468 for 146.8 %), got {}",
                    Number(capture_width_ratio)
                ),
            ));
        }
        let point_source = if has_source && !record[2].is_empty() {
            record[2].to_string()
        } else {
            source.to_string()
        };
        points.push(MeasuredPoint {
            period_s,
            capture_width_ratio,
            source: point_source,
        });
    }
    if points.is_empty() {
        return Err(Error::invalid(&file, "rows", "the file holds no measured point"));
    }
    Ok(Validation {
        file,
        label: label.to_string(),
        source: source.to_string(),
        points,
    })
}

/// The line (1-based) of a quote that opens a field and is never closed, read as the csv reader
/// reads (RFC 4180: a quote opens a field only at its start, `""` inside it is a quote, and
/// `#` starts a comment line); `None` when every quoted field is closed.
fn unterminated_quote_line(text: &str) -> Option<usize> {
    #[derive(Clone, Copy, PartialEq)]
    enum State {
        FieldStart { record_start: bool },
        Unquoted,
        Quoted { opened_on: usize },
        QuoteInQuoted { opened_on: usize },
        Comment,
    }
    let mut state = State::FieldStart { record_start: true };
    let mut line = 1;
    for c in text.chars() {
        state = match (state, c) {
            (State::Comment, '\n') => State::FieldStart { record_start: true },
            (State::Comment, _) => State::Comment,
            (State::FieldStart { record_start: true }, '#') => State::Comment,
            (State::FieldStart { .. }, '"') => State::Quoted { opened_on: line },
            (State::Quoted { opened_on }, '"') => State::QuoteInQuoted { opened_on },
            (State::Quoted { opened_on }, _) => State::Quoted { opened_on },
            (State::QuoteInQuoted { opened_on }, '"') => State::Quoted { opened_on },
            (_, ',') => State::FieldStart { record_start: false },
            (_, '\n') => State::FieldStart { record_start: true },
            _ => State::Unquoted,
        };
        if c == '\n' {
            line += 1;
        }
    }
    match state {
        State::Quoted { opened_on } => Some(opened_on),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn read_text(text: &str) -> Result<Validation> {
        let dir = tempfile_dir();
        let csv = dir.join("points.csv");
        std::fs::write(&csv, text).expect("write");
        let section = ValidationSpec {
            file: "points.csv",
            source: "Wu et al., Fig. 13",
            label: None,
        };
        read(&section, &dir.join("case.toml"))
    }

    fn tempfile_dir() -> PathBuf {
        let dir = std::env::temp_dir().join(format!(
            "owc-validation-{}-{}",
            std::process::id(),
            std::time::SystemTime::now()
                .duration_since(std::time::UNIX_EPOCH)
                .map_or(0, |d| d.as_nanos())
        ));
        std::fs::create_dir_all(&dir).expect("mkdir");
        dir
    }

    #[test]
    fn points_are_read_with_comments_and_per_point_sources() {
        let v = read_text("# measured\nperiod_s,capture_width_ratio,source\n1.25,1.468,\"Wu, run 7\"\n\n1.4,0.9,\n")
            .expect("read");
        assert_eq!(v.points.len(), 2);
        assert_eq!(v.points[0].source, "Wu, run 7");
        assert_eq!(v.points[1].source, "Wu et al., Fig. 13");
        assert_eq!(v.label, "measured");
        let csv = v.to_csv().expect("csv");
        assert!(
            csv.starts_with("period_s,capture_width_ratio,label,source\n1.25,1.468,measured,\"Wu, run 7\"\n"),
            "{csv}"
        );
    }

    #[test]
    fn bad_points_name_the_line() {
        for (text, expected) in [
            (
                "period_s,capture_width_ratio\n1.2,0.5\n-1,0.3\n",
                "line 3, column `period_s`",
            ),
            (
                "period_s,capture_width_ratio\n1.2,-0.5\n",
                "line 2, column `capture_width_ratio`",
            ),
            ("period_s,capture_width_ratio\n1.2,x\n", "`x` is not a number"),
            ("period_s,capture_width_ratio\n1.2,inf\n", "must be finite"),
            ("period_s,capture_width_ratio\n1.2\n", "line 2"),
            ("period,cwr\n1.2,0.3\n", "the header must be"),
            ("period_s,capture_width_ratio\n", "no measured point"),
            (
                "period_s,capture_width_ratio,source\n1.2,0.5,\"Wu, run 7\n1.4,0.9,x\n",
                "field `line 2`: a quoted field opened here is never closed",
            ),
        ] {
            let error = read_text(text).expect_err(text).to_string();
            assert!(
                error.contains(expected) && error.contains("points.csv"),
                "{text}: {error}"
            );
        }
    }
}
