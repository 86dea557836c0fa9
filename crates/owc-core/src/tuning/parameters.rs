//! Free parameters of a tuning (`owc fit`, `owc optimize`): a number of the case file named by
//! its dotted field path (`pto.area_m2`, `body.centre_of_gravity_m[1]`,
//! `body.catenary[0].line_length_m`) with the box it may move in; reading and setting it in the
//! parsed document, and writing new values into the case text without touching anything else.

use std::path::Path;

use crate::error::{Error, Number, Result};

/// Sections whose fields cannot be freed: what a tuning sets itself (`waves`, `solve`), what the
/// objective or the measurements fix (`sea_state`, `power_matrix`, `scatter`, `validation`), the
/// coefficients' source (read once per tuning) and what is no physical input.
pub const FIXED_SECTIONS: [&str; 11] = [
    "case",
    "waves",
    "hydrodynamics",
    "solve",
    "time_domain",
    "limits",
    "sea_state",
    "power_matrix",
    "scatter",
    "validation",
    "validity",
];

/// `[environment]` fields the coefficients were computed for (they must match the table's).
pub const FIXED_ENVIRONMENT_FIELDS: [&str; 3] = ["water_depth_m", "water_density_kg_m3", "gravity_m_s2"];

/// One step of a field path: a key of a table or an index into an array (0-based).
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum PathStep {
    /// A key of a table.
    Key(String),
    /// An index into an array, 0-based.
    Index(usize),
}

/// A free parameter: a number of the case, its path and its box [lower, upper] (the field's
/// own unit).
#[derive(Debug, Clone, PartialEq)]
pub struct FreeParameter {
    /// The field path as written (`pto.area_m2`, `body.centre_of_gravity_m[1]`).
    pub field: String,
    /// The path, step by step.
    pub path: Vec<PathStep>,
    /// Lower bound, in the field's unit.
    pub lower: f64,
    /// Upper bound, in the field's unit.
    pub upper: f64,
}

impl FreeParameter {
    /// A free parameter of the case `case_path` (named in errors): the field path parsed and
    /// checked against [`FIXED_SECTIONS`], the bounds finite and increasing. Whether the field
    /// exists and is a number is checked against the document ([`FreeParameter::value_in`]), and
    /// whether the case is valid at both bounds by [`super::Evaluator::new`].
    pub fn new(case_path: &Path, field: &str, lower: f64, upper: f64) -> Result<FreeParameter> {
        let field = field.trim();
        let path = parse_path(case_path, field)?;
        let invalid = |rule: String| Error::invalid(case_path, field, rule);
        if let Some(PathStep::Key(section)) = path.first() {
            if FIXED_SECTIONS.contains(&section.as_str()) {
                return Err(invalid(format!(
                    "cannot be freed: `[{section}]` is fixed during a tuning (free fields of [body], [chamber], [pto] and the like; the fixed sections are {})",
                    FIXED_SECTIONS.join(", ")
                )));
            }
            if section == "environment" {
                if let Some(PathStep::Key(name)) = path.get(1) {
                    if FIXED_ENVIRONMENT_FIELDS.contains(&name.as_str()) {
                        return Err(invalid(
                            "cannot be freed: the coefficients were computed for it (it must match the table's)".into(),
                        ));
                    }
                }
            }
        }
        if !lower.is_finite() || !upper.is_finite() {
            return Err(invalid(format!(
                "bounds must be finite, got {}..{}",
                Number(lower),
                Number(upper)
            )));
        }
        if lower >= upper {
            return Err(invalid(format!(
                "the lower bound {} must be below the upper bound {} (reversed or empty bounds; to hold the field, leave it out of the free parameters)",
                Number(lower),
                Number(upper)
            )));
        }
        Ok(FreeParameter {
            field: field.to_owned(),
            path,
            lower,
            upper,
        })
    }

    /// Parses `FIELD=LO..HI` (the `--free` option), e.g. `pto.area_m2=1e-3..3e-3`.
    pub fn parse(case_path: &Path, spec: &str) -> Result<FreeParameter> {
        let syntax = |rule: &str| {
            Error::invalid(
                case_path,
                spec.split('=').next().unwrap_or(spec).trim(),
                format!("free parameter `{spec}`: {rule}; write FIELD=LO..HI, e.g. pto.area_m2=1e-3..3e-3"),
            )
        };
        let (field, range) = spec.split_once('=').ok_or_else(|| syntax("no `=`"))?;
        let (lower, upper) = range
            .split_once("..")
            .ok_or_else(|| syntax("no `..` between the bounds"))?;
        let number = |text: &str, which: &str| -> Result<f64> {
            text.trim()
                .parse::<f64>()
                .map_err(|_| syntax(&format!("the {which} bound `{}` is not a number", text.trim())))
        };
        FreeParameter::new(case_path, field, number(lower, "lower")?, number(upper, "upper")?)
    }

    /// The parameter's value in `document`: the field must exist and be a number (a float or an
    /// integer, read as a float).
    pub fn value_in(&self, document: &toml::Table, case_path: &Path) -> Result<f64> {
        let invalid = |rule: String| Error::invalid(case_path, &self.field, rule);
        let value = lookup(document, &self.path).ok_or_else(|| {
            invalid(
                "is not in the case: give the field in the case file (with its value or its default) to free it".into(),
            )
        })?;
        match value {
            toml::Value::Float(x) => Ok(*x),
            toml::Value::Integer(i) => Ok(*i as f64),
            toml::Value::Table(_) => Err(invalid("is a table, not a number: name one of its fields".into())),
            toml::Value::Array(_) => Err(invalid(
                "is an array, not a number: name one of its entries with an index, e.g. `[0]`".into(),
            )),
            other => Err(invalid(format!("is not a number (it holds the {})", other.type_str()))),
        }
    }

    /// Sets the parameter in `document` to `value` (a float). False if the path is missing.
    pub fn set_in(&self, document: &mut toml::Table, value: f64) -> bool {
        match lookup_mut(document, &self.path) {
            Some(slot) => {
                *slot = toml::Value::Float(value);
                true
            }
            None => false,
        }
    }

    /// `value` scaled to the box, 0 at `lower` and 1 at `upper`.
    pub fn to_unit(&self, value: f64) -> f64 {
        (value - self.lower) / (self.upper - self.lower)
    }

    /// The value at `u` of the box (0 at `lower`, 1 at `upper`).
    pub fn from_unit(&self, u: f64) -> f64 {
        self.lower + u * (self.upper - self.lower)
    }
}

/// Parses `a.b[1].c` into steps; errors name the field.
fn parse_path(case_path: &Path, field: &str) -> Result<Vec<PathStep>> {
    let invalid = |rule: &str| {
        Error::invalid(
            case_path,
            field,
            format!("{rule}: a field path is dotted keys with optional 0-based indices, e.g. `pto.area_m2` or `body.centre_of_gravity_m[1]`"),
        )
    };
    if field.is_empty() {
        return Err(invalid("empty field path"));
    }
    let mut steps = Vec::new();
    for segment in field.split('.') {
        let (key, mut rest) = match segment.find('[') {
            Some(k) => (&segment[..k], &segment[k..]),
            None => (segment, ""),
        };
        let key = key.trim();
        if key.is_empty() || !key.chars().all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-') {
            return Err(invalid(&format!("`{segment}` is not a key")));
        }
        steps.push(PathStep::Key(key.to_owned()));
        while !rest.is_empty() {
            let close = rest
                .find(']')
                .ok_or_else(|| invalid(&format!("`{segment}` has an unclosed `[`")))?;
            let index: usize = rest[1..close]
                .trim()
                .parse()
                .map_err(|_| invalid(&format!("`{}` is not an index", &rest[1..close])))?;
            steps.push(PathStep::Index(index));
            rest = &rest[close + 1..];
            if !rest.is_empty() && !rest.starts_with('[') {
                return Err(invalid(&format!("`{segment}`: unexpected `{rest}` after an index")));
            }
        }
    }
    Ok(steps)
}

fn lookup<'a>(document: &'a toml::Table, path: &[PathStep]) -> Option<&'a toml::Value> {
    let (PathStep::Key(first), rest) = path.split_first()? else {
        return None;
    };
    let mut value = document.get(first)?;
    for step in rest {
        value = match (step, value) {
            (PathStep::Key(key), toml::Value::Table(table)) => table.get(key)?,
            (PathStep::Index(k), toml::Value::Array(items)) => items.get(*k)?,
            _ => return None,
        };
    }
    Some(value)
}

fn lookup_mut<'a>(document: &'a mut toml::Table, path: &[PathStep]) -> Option<&'a mut toml::Value> {
    let (PathStep::Key(first), rest) = path.split_first()? else {
        return None;
    };
    let mut value = document.get_mut(first)?;
    for step in rest {
        value = match (step, value) {
            (PathStep::Key(key), toml::Value::Table(table)) => table.get_mut(key)?,
            (PathStep::Index(k), toml::Value::Array(items)) => items.get_mut(*k)?,
            _ => return None,
        };
    }
    Some(value)
}

/// The case text with each parameter's value replaced by `values` (in the same order), every
/// other byte (comments, layout, the other numbers) as it was. Values are written in Rust's
/// shortest round-trip form, so the file reads back to the same f64.
pub fn write_values(text: &str, case_path: &Path, parameters: &[FreeParameter], values: &[f64]) -> Result<String> {
    let document = toml::de::DeTable::parse(text).map_err(|e| Error::Parse {
        file: case_path.to_path_buf(),
        message: crate::error::compact_numbers(&e.to_string()),
    })?;
    let mut replacements = Vec::with_capacity(parameters.len());
    for (parameter, &value) in parameters.iter().zip(values) {
        let span = value_span(document.get_ref(), &parameter.path).ok_or_else(|| {
            Error::invalid(
                case_path,
                &parameter.field,
                "is not in the case text, cannot write its value",
            )
        })?;
        replacements.push((span, format!("{value:?}")));
    }
    replacements.sort_by_key(|(span, _)| std::cmp::Reverse(span.start));
    let mut out = text.to_owned();
    for (span, number) in replacements {
        out.replace_range(span, &number);
    }
    Ok(out)
}

fn find<'i>(table: &toml::de::DeTable<'i>, key: &str) -> Option<toml::Spanned<toml::de::DeValue<'i>>> {
    table
        .iter()
        .find(|(k, _)| k.get_ref().as_ref() == key)
        .map(|(_, v)| v.clone())
}

fn value_span(table: &toml::de::DeTable<'_>, path: &[PathStep]) -> Option<std::ops::Range<usize>> {
    let (PathStep::Key(first), rest) = path.split_first()? else {
        return None;
    };
    let mut value = find(table, first)?;
    for step in rest {
        let next = match (step, value.get_ref()) {
            (PathStep::Key(key), toml::de::DeValue::Table(inner)) => find(inner, key)?,
            (PathStep::Index(k), toml::de::DeValue::Array(items)) => items.get(*k)?.clone(),
            _ => return None,
        };
        value = next;
    }
    match value.get_ref() {
        toml::de::DeValue::Float(_) | toml::de::DeValue::Integer(_) => Some(value.span()),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths_parse_and_bad_ones_name_the_field() {
        let case = Path::new("case.toml");
        let p = FreeParameter::parse(case, "body.centre_of_gravity_m[1]=-0.2..-0.05").expect("test");
        assert_eq!(
            p.path,
            vec![
                PathStep::Key("body".into()),
                PathStep::Key("centre_of_gravity_m".into()),
                PathStep::Index(1)
            ]
        );
        for (spec, needle) in [
            ("pto.area_m2=3..1", "must be below"),
            ("pto.area_m2=1..inf", "finite"),
            ("pto.area_m2=1", "no `..`"),
            ("waves.height_m=0.05..0.1", "fixed during a tuning"),
            ("environment.water_depth_m=0.5..1", "computed for it"),
            ("pto.area m2=1..2", "is not a key"),
        ] {
            let e = FreeParameter::parse(case, spec).expect_err("refused").to_string();
            assert!(e.contains(needle), "{spec}: {e}");
            assert!(e.contains("field `"), "{spec}: {e}");
        }
    }

    #[test]
    fn values_are_written_in_place_and_nothing_else_changes() {
        let text = "[body] # hull\nmass_kg = 30 # kg\ncentre_of_gravity_m = [0.04, -0.10]\n[[body.catenary]]\nline_length_m = 1.23\n";
        let case = Path::new("case.toml");
        let params = [
            FreeParameter::parse(case, "body.mass_kg=10..50").expect("test"),
            FreeParameter::parse(case, "body.centre_of_gravity_m[1]=-0.2..0").expect("test"),
            FreeParameter::parse(case, "body.catenary[0].line_length_m=1..2").expect("test"),
        ];
        let out = write_values(text, case, &params, &[31.5, -0.125, 1.5]).expect("test");
        assert_eq!(
            out,
            "[body] # hull\nmass_kg = 31.5 # kg\ncentre_of_gravity_m = [0.04, -0.125]\n[[body.catenary]]\nline_length_m = 1.5\n"
        );
        let document: toml::Table = toml::from_str(&out).expect("test");
        assert_eq!(params[1].value_in(&document, case).expect("test"), -0.125);
        let missing = FreeParameter::parse(case, "pto.area_m2=1..2").expect("test");
        assert!(missing
            .value_in(&document, case)
            .expect_err("refused")
            .to_string()
            .contains("is not in the case"));
    }
}

/// One free parameter's result: the fitted value (`owc fit`) or the optimum (`owc optimize`).
#[derive(Debug, Clone, PartialEq)]
pub struct TunedParameter {
    /// The field path.
    pub field: String,
    /// The case's value before the tuning.
    pub case_value: f64,
    /// The fitted value or the optimum.
    pub value: f64,
    /// The box.
    pub lower: f64,
    /// The box.
    pub upper: f64,
    /// `lower` or `upper` when the result rests on that bound.
    pub active_bound: Option<&'static str>,
    /// A fit's standard error from the covariance (`None` at a bound, where JᵀJ is singular or
    /// the residual variance undefined, and for an optimum).
    pub standard_error: Option<f64>,
}
