//! Structure-aware mutations of case files (TOML) and tables (CSV), as text.
//!
//! The operators know what the inputs are made of — numbers, `key = value` lines, arrays in
//! brackets, comma-separated fields, comment lines — and break exactly one of those things at a
//! time, so that most mutants get past the syntax and reach the checks behind it. A few
//! operators (byte flips, truncation) are blind, to reach the syntax error paths too.

use crate::Rng;

/// Numbers that break arithmetic: signed zeros, the extremes of `f64`, subnormals, overflow
/// on parse, integers beyond `i64`, and the spellings of NaN and infinity.
pub const EXTREME_NUMBERS: &[&str] = &[
    "0",
    "-0",
    "0.0",
    "-0.0",
    "1",
    "-1",
    "1e300",
    "-1e300",
    "1e-300",
    "5e-324",
    "-5e-324",
    "2.2250738585072014e-308",
    "1.7976931348623157e308",
    "-1.7976931348623157e308",
    "1e309",
    "-1e309",
    "nan",
    "NaN",
    "-nan",
    "inf",
    "-inf",
    "+inf",
    "infinity",
    "9223372036854775807",
    "-9223372036854775808",
    "9223372036854775808",
    "18446744073709551616",
    "340282366920938463463374607431768211457",
    "1e22",
    "4294967296",
    "0.1e-5",
    "1_000",
    "0x10",
    "1.",
    ".5",
    "1e",
    "--1",
];

/// Values of another type, for TOML values and CSV fields.
const OTHER_TYPES: &[&str] = &[
    "\"text\"",
    "\"\"",
    "true",
    "false",
    "[]",
    "[1.0]",
    "[[1.0, 2.0], [3.0]]",
    "{}",
    "{ a = 1 }",
    "1979-05-27T07:32:00Z",
    "'literal'",
    "\"\"\"multi\nline\"\"\"",
];

/// Lines that carry no data, or look as if they might.
const FILLER_LINES: &[&str] = &[
    "",
    "   ",
    "\t",
    "#",
    "# a comment",
    "# water_depth_m = 1e300",
    "# gravity_m_s2 = -1",
    "# = ",
    "[case]",
    "[hydrodynamics.mesh]",
    "[time_domain]",
    "x = 1",
];

/// Largest text an operator makes: beyond it the mutant tests the size, not the parser, and the
/// fuzzer's own copies of it would be what runs out of memory.
pub const LARGEST_MUTANT_BYTES: usize = 4 << 20;

/// A UTF-8 byte-order mark.
const BYTE_ORDER_MARK: &str = "\u{feff}";

/// A mutation operator: a mutant of the text (given the rest of the corpus), or `None` where
/// the text has nothing the operator works on.
pub type Operator = fn(&mut Rng, &str, &[String]) -> Option<String>;

/// The mutation operators, by name (docs/FUZZING.md lists them).
pub const OPERATORS: &[(&str, Operator)] = &[
    ("replace_number", replace_number),
    ("replace_number_everywhere", replace_number_everywhere),
    ("scale_number", scale_number),
    ("replace_value_type", replace_value_type),
    ("lengthen_array", lengthen_array),
    ("shorten_array", shorten_array),
    ("drop_line", drop_line),
    ("duplicate_line", duplicate_line),
    ("repeat_line", repeat_line),
    ("swap_lines", swap_lines),
    ("drop_field", drop_field),
    ("duplicate_field", duplicate_field),
    ("insert_filler_line", insert_filler_line),
    ("insert_byte_order_mark", insert_byte_order_mark),
    ("crlf_line_ends", crlf_line_ends),
    ("splice_line", splice_line),
    ("flip_byte", flip_byte),
    ("truncate", truncate),
    ("huge_literal", huge_literal),
];

/// One mutant of `input`: 1 to 4 operators stacked; `others` are the rest of the corpus (for
/// splicing). Inputs stay `String`s: byte flips that break UTF-8 are repaired lossily, as a file
/// read would reject them before any parser runs.
pub fn mutate(rng: &mut Rng, input: &str, others: &[String]) -> (String, Vec<&'static str>) {
    let mut text = input.to_string();
    let mut applied = Vec::new();
    let count = 1 + rng.below(4);
    let mut attempts = 0;
    while applied.len() < count && attempts < 16 {
        attempts += 1;
        let (name, operator) = *rng.pick(OPERATORS);
        if let Some(mutant) = operator(rng, &text, others).filter(|m| m.len() <= LARGEST_MUTANT_BYTES) {
            text = mutant;
            applied.push(name);
        }
    }
    (text, applied)
}

/// Byte ranges of the number-like tokens of `text` (a digit, optionally signed, and what follows
/// of digits, `.`, `e`, `E`, `_`, signs after an exponent).
fn number_spans(text: &str) -> Vec<(usize, usize)> {
    let bytes = text.as_bytes();
    let mut spans = Vec::new();
    let mut i = 0;
    while i < bytes.len() {
        let starts = bytes[i].is_ascii_digit()
            || ((bytes[i] == b'-' || bytes[i] == b'+' || bytes[i] == b'.')
                && bytes.get(i + 1).is_some_and(u8::is_ascii_digit));
        let after_word = i > 0 && (bytes[i - 1].is_ascii_alphabetic() || bytes[i - 1] == b'_');
        if starts && !after_word {
            let start = i;
            i += 1;
            while i < bytes.len() {
                let b = bytes[i];
                let exponent_sign = (b == b'-' || b == b'+') && matches!(bytes[i - 1], b'e' | b'E');
                if b.is_ascii_digit() || b == b'.' || b == b'e' || b == b'E' || b == b'_' || exponent_sign {
                    i += 1;
                } else {
                    break;
                }
            }
            spans.push((start, i));
        } else {
            i += 1;
        }
    }
    spans
}

fn replace_span(text: &str, (start, end): (usize, usize), with: &str) -> String {
    format!("{}{with}{}", &text[..start], &text[end..])
}

fn replace_number(rng: &mut Rng, text: &str, _: &[String]) -> Option<String> {
    let spans = number_spans(text);
    if spans.is_empty() {
        return None;
    }
    let span = *rng.pick(&spans);
    let number = *rng.pick(EXTREME_NUMBERS);
    Some(replace_span(text, span, number))
}

/// Every occurrence of one number becomes the same extreme: a table frequency on all its rows,
/// so that the checks behind the parser see it.
fn replace_number_everywhere(rng: &mut Rng, text: &str, _: &[String]) -> Option<String> {
    let spans = number_spans(text);
    if spans.is_empty() {
        return None;
    }
    let (start, end) = *rng.pick(&spans);
    let token = &text[start..end];
    let number = *rng.pick(EXTREME_NUMBERS);
    let mut out = String::with_capacity(text.len());
    let mut last = 0;
    for &(s, e) in spans.iter().filter(|&&(s, e)| &text[s..e] == token) {
        out.push_str(&text[last..s]);
        out.push_str(number);
        last = e;
    }
    out.push_str(&text[last..]);
    Some(out)
}

fn scale_number(rng: &mut Rng, text: &str, _: &[String]) -> Option<String> {
    let spans = number_spans(text);
    if spans.is_empty() {
        return None;
    }
    let span = *rng.pick(&spans);
    let value: f64 = text[span.0..span.1].replace('_', "").parse().ok()?;
    let factor = *rng.pick(&[-1.0, 1e-9, 1e-3, 0.5, 0.999_999, 1.000_001, 2.0, 1e3, 1e9, 1e200]);
    Some(replace_span(text, span, &format!("{:?}", value * factor)))
}

/// Byte range of the value of a `key = value` line, or of one CSV field.
fn value_spans(text: &str) -> Vec<(usize, usize)> {
    let mut spans = Vec::new();
    let mut offset = 0;
    for line in text.split_inclusive('\n') {
        let body = line.trim_end_matches(['\n', '\r']);
        if let Some(eq) = body.find(" = ").or_else(|| body.find('=')) {
            let start = offset + body[..eq].len() + body[eq..].find(|c: char| c != '=' && c != ' ').unwrap_or(1);
            spans.push((start.min(offset + body.len()), offset + body.len()));
        } else if body.contains(',') {
            let mut field_start = offset;
            for field in body.split(',') {
                spans.push((field_start, field_start + field.len()));
                field_start += field.len() + 1;
            }
        }
        offset += line.len();
    }
    spans
}

fn replace_value_type(rng: &mut Rng, text: &str, _: &[String]) -> Option<String> {
    let spans = value_spans(text);
    if spans.is_empty() {
        return None;
    }
    let span = *rng.pick(&spans);
    let value = *rng.pick(OTHER_TYPES);
    Some(replace_span(text, span, value))
}

/// Byte ranges of the innermost bracketed arrays `[...]` whose content has no bracket.
fn array_spans(text: &str) -> Vec<(usize, usize)> {
    let mut spans = Vec::new();
    let mut open = None;
    for (i, c) in text.char_indices() {
        match c {
            '[' => open = Some(i),
            ']' => {
                if let Some(start) = open.take() {
                    spans.push((start + 1, i));
                }
            }
            _ => {}
        }
    }
    spans
}

fn lengthen_array(rng: &mut Rng, text: &str, _: &[String]) -> Option<String> {
    let spans = array_spans(text);
    if spans.is_empty() {
        return None;
    }
    let (start, end) = *rng.pick(&spans);
    let content = &text[start..end];
    let elements: Vec<&str> = content.split(',').collect();
    let extra = rng.pick(&elements).trim().to_string();
    let extra = if extra.is_empty() { "1.0".to_string() } else { extra };
    let copies = (*rng.pick(&[1usize, 1, 2, 10, 1000])).min(LARGEST_MUTANT_BYTES / (extra.len() + 2) / 2);
    let mut new = content.to_string();
    for _ in 0..copies {
        new.push_str(", ");
        new.push_str(&extra);
    }
    Some(replace_span(text, (start, end), &new))
}

fn shorten_array(rng: &mut Rng, text: &str, _: &[String]) -> Option<String> {
    let spans = array_spans(text);
    if spans.is_empty() {
        return None;
    }
    let (start, end) = *rng.pick(&spans);
    let elements: Vec<&str> = text[start..end].split(',').collect();
    let new = if elements.len() <= 1 || rng.one_in(4) {
        String::new()
    } else {
        let drop = rng.below(elements.len());
        elements
            .iter()
            .enumerate()
            .filter(|&(k, _)| k != drop)
            .map(|(_, e)| *e)
            .collect::<Vec<_>>()
            .join(",")
    };
    Some(replace_span(text, (start, end), &new))
}

fn lines(text: &str) -> Vec<&str> {
    text.split('\n').collect()
}

fn drop_line(rng: &mut Rng, text: &str, _: &[String]) -> Option<String> {
    let mut lines = lines(text);
    if lines.len() < 2 {
        return None;
    }
    lines.remove(rng.below(lines.len()));
    Some(lines.join("\n"))
}

fn duplicate_line(rng: &mut Rng, text: &str, _: &[String]) -> Option<String> {
    if text.len() > LARGEST_MUTANT_BYTES / 2 {
        return None;
    }
    let mut lines = lines(text);
    let from = rng.below(lines.len());
    let to = rng.below(lines.len() + 1);
    lines.insert(to, lines[from]);
    Some(lines.join("\n"))
}

fn repeat_line(rng: &mut Rng, text: &str, _: &[String]) -> Option<String> {
    let lines = lines(text);
    let k = rng.below(lines.len());
    let copies = (*rng.pick(&[10usize, 100, 10_000])).min(LARGEST_MUTANT_BYTES / (lines[k].len() + 1) / 2);
    let mut out: Vec<&str> = lines[..=k].to_vec();
    out.extend(std::iter::repeat_n(lines[k], copies));
    out.extend(&lines[k + 1..]);
    Some(out.join("\n"))
}

fn swap_lines(rng: &mut Rng, text: &str, _: &[String]) -> Option<String> {
    let mut lines = lines(text);
    if lines.len() < 2 {
        return None;
    }
    let (a, b) = (rng.below(lines.len()), rng.below(lines.len()));
    lines.swap(a, b);
    Some(lines.join("\n"))
}

fn fields_line(rng: &mut Rng, lines: &[&str]) -> Option<usize> {
    let candidates: Vec<usize> = (0..lines.len()).filter(|&k| lines[k].contains(',')).collect();
    (!candidates.is_empty()).then(|| *rng.pick(&candidates))
}

fn drop_field(rng: &mut Rng, text: &str, _: &[String]) -> Option<String> {
    let mut lines = lines(text);
    let k = fields_line(rng, &lines)?;
    let mut fields: Vec<&str> = lines[k].split(',').collect();
    fields.remove(rng.below(fields.len()));
    let joined = fields.join(",");
    lines[k] = &joined;
    Some(lines.join("\n"))
}

fn duplicate_field(rng: &mut Rng, text: &str, _: &[String]) -> Option<String> {
    let mut lines = lines(text);
    let k = fields_line(rng, &lines)?;
    let mut fields: Vec<&str> = lines[k].split(',').collect();
    let from = rng.below(fields.len());
    fields.insert(rng.below(fields.len() + 1), fields[from]);
    let joined = fields.join(",");
    lines[k] = &joined;
    Some(lines.join("\n"))
}

fn insert_filler_line(rng: &mut Rng, text: &str, _: &[String]) -> Option<String> {
    let mut lines = lines(text);
    let at = rng.below(lines.len() + 1);
    lines.insert(at, *rng.pick(FILLER_LINES));
    Some(lines.join("\n"))
}

fn insert_byte_order_mark(rng: &mut Rng, text: &str, _: &[String]) -> Option<String> {
    if rng.one_in(3) {
        let mut lines = lines(text);
        let at = rng.below(lines.len());
        let marked = format!("{BYTE_ORDER_MARK}{}", lines[at]);
        lines[at] = &marked;
        Some(lines.join("\n"))
    } else {
        Some(format!("{BYTE_ORDER_MARK}{text}"))
    }
}

fn crlf_line_ends(_: &mut Rng, text: &str, _: &[String]) -> Option<String> {
    (!text.contains('\r')).then(|| text.replace('\n', "\r\n"))
}

fn splice_line(rng: &mut Rng, text: &str, others: &[String]) -> Option<String> {
    if others.is_empty() {
        return None;
    }
    let donor = lines(rng.pick(others).as_str());
    let line = *rng.pick(&donor);
    let mut lines = lines(text);
    lines.insert(rng.below(lines.len() + 1), line);
    Some(lines.join("\n"))
}

fn flip_byte(rng: &mut Rng, text: &str, _: &[String]) -> Option<String> {
    let mut bytes = text.as_bytes().to_vec();
    if bytes.is_empty() {
        return None;
    }
    let at = rng.below(bytes.len());
    match rng.below(4) {
        0 => bytes[at] ^= 1 << rng.below(8),
        1 => bytes[at] = *rng.pick(b",=[]{}\"'#.\n\r\t -+eE0\\"),
        2 => {
            bytes.remove(at);
        }
        _ => bytes.insert(at, rng.next_u64() as u8),
    }
    Some(String::from_utf8_lossy(&bytes).into_owned())
}

fn truncate(rng: &mut Rng, text: &str, _: &[String]) -> Option<String> {
    if text.is_empty() {
        return None;
    }
    let mut at = rng.below(text.len());
    while !text.is_char_boundary(at) {
        at -= 1;
    }
    Some(text[..at].to_string())
}

fn huge_literal(rng: &mut Rng, text: &str, _: &[String]) -> Option<String> {
    let spans = number_spans(text);
    if spans.is_empty() {
        return None;
    }
    let span = *rng.pick(&spans);
    let digits = *rng.pick(&[40usize, 400, 100_000]);
    let literal = match rng.below(3) {
        0 => format!("1{}", "0".repeat(digits)),
        1 => format!("0.{}1", "0".repeat(digits)),
        _ => format!("-{}.5", "9".repeat(digits)),
    };
    Some(replace_span(text, span, &literal))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_found_and_words_are_not() {
        let text = "a = 1.5e-3\nx2 = [1, -2]\nadded_mass,2.5,surge,,-1e300,0";
        let found: Vec<&str> = number_spans(text).iter().map(|&(s, e)| &text[s..e]).collect();
        assert_eq!(found, ["1.5e-3", "1", "-2", "2.5", "-1e300", "0"]);
    }

    #[test]
    fn the_same_seed_gives_the_same_mutants() {
        let seed = "[waves]\nperiods_s = [1.0, 1.5]\nheight_m = 0.1\n";
        let run = |s| {
            let mut rng = Rng::new(s);
            (0..50).map(|_| mutate(&mut rng, seed, &[]).0).collect::<Vec<_>>()
        };
        assert_eq!(run(7), run(7));
        assert_ne!(run(7), run(8));
    }

    #[test]
    fn every_operator_changes_some_input() {
        let seed = "# owc\nquantity,omega_rad_s\n[waves]\nperiods_s = [1.0, 1.5]\nheight_m = 0.1\n";
        for (name, operator) in OPERATORS {
            let mut rng = Rng::new(3);
            let changed = (0..20).any(|_| operator(&mut rng, seed, &[seed.to_string()]).is_some_and(|m| m != seed));
            assert!(changed, "{name} never changes the input");
        }
    }
}
