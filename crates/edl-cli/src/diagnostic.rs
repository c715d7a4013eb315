//! The source snippet of a rejected case or study file: a miette diagnostic printed after the
//! one-line `file:line:column: message` (which stays first, unchanged: scripts and the fuzz
//! suite read it).
//!
//! The place comes from the error ([`edl_study::in_memory::CaseProblem`]: file, 1-based line
//! and column, counted in characters as the RON parser counts them). The label sits under the
//! offending value: where the place is a field's key (`mass_kg: -2.0`), the value after the
//! colon, up to the `,` or closing bracket that ends it; elsewhere the token at the place. The
//! label text is the message without its location. Nothing is printed when the file cannot be
//! read again or the place is not in it (a problem in a file named by the case, or no line).

use edl_study::in_memory::CaseProblem;
use miette::{LabeledSpan, MietteDiagnostic, NamedSource, Report};

/// The diagnostic of `problem`, or `None` when it has no place in a readable file.
pub fn snippet(problem: &CaseProblem) -> Option<Report> {
    let (line, column) = (problem.line?, problem.column?);
    let text = std::fs::read_to_string(&problem.file).ok()?;
    let start = byte_offset(&text, line, column)?;
    let span = value_span(&text, start);
    let diagnostic = MietteDiagnostic::new(format!("{} is rejected", what(problem)))
        .with_label(LabeledSpan::at(span, problem.message.clone()));
    Some(Report::new(diagnostic).with_source_code(NamedSource::new(&problem.file, text)))
}

/// `field `path`` where the field is known, else `this input`.
fn what(problem: &CaseProblem) -> String {
    match &problem.field {
        Some(f) => format!("field `{f}`"),
        None => "this input".to_string(),
    }
}

/// The byte offset of the 1-based (line, column in characters) in `text`; `None` outside it.
fn byte_offset(text: &str, line: usize, column: usize) -> Option<usize> {
    let mut offset = 0;
    for (k, l) in text.split_inclusive('\n').enumerate() {
        if k + 1 == line {
            let within = l
                .char_indices()
                .nth(column.checked_sub(1)?)
                .map(|(b, _)| b)?;
            return Some(offset + within);
        }
        offset += l.len();
    }
    None
}

/// The byte range to underline from `start`: past a `key:` to its value, then the value up to
/// the `,`, `)`, `]` or line end that closes it (brackets inside it balanced); at least one
/// character.
fn value_span(text: &str, start: usize) -> std::ops::Range<usize> {
    let rest = &text[start..];
    let key_len = rest
        .find(|c: char| !(c.is_alphanumeric() || c == '_'))
        .unwrap_or(rest.len());
    let after_key = rest[key_len..].trim_start_matches([' ', '\t']);
    let value_start = if key_len > 0 && after_key.starts_with(':') {
        let value = after_key[1..].trim_start_matches([' ', '\t']);
        text.len() - value.len()
    } else {
        start
    };
    let mut depth = 0usize;
    let mut end = text.len();
    for (b, c) in text[value_start..].char_indices() {
        match c {
            '(' | '[' | '{' => depth += 1,
            ')' | ']' | '}' if depth > 0 => depth -= 1,
            ',' | ')' | ']' | '}' | '\n' if depth == 0 => {
                end = value_start + b;
                break;
            }
            _ => {}
        }
    }
    let end = value_start + text[value_start..end].trim_end().len();
    if end > value_start {
        value_start..end
    } else {
        let one = text[value_start..].chars().next().map_or(0, char::len_utf8);
        value_start..value_start + one
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn offsets_count_characters() {
        let text = "ab\n  µx: 1\n";
        assert_eq!(byte_offset(text, 1, 1), Some(0));
        assert_eq!(byte_offset(text, 2, 4), Some(7)); // µ is two bytes
        assert_eq!(byte_offset(text, 3, 1), None);
        assert_eq!(byte_offset(text, 1, 0), None);
    }

    #[test]
    fn the_span_is_the_value_after_a_key() {
        let text = "(mass_kg: -2.0, t: Table(x: [0, 1], y: [2, 3]) )\n";
        let span = value_span(text, 1);
        assert_eq!(&text[span], "-2.0");
        let span = value_span(text, text.find("t:").unwrap());
        assert_eq!(&text[span], "Table(x: [0, 1], y: [2, 3])");
        let span = value_span(text, text.find("[0").unwrap());
        assert_eq!(&text[span], "[0, 1]");
        let span = value_span(text, text.len() - 2);
        assert_eq!(&text[span], ")");
    }
}
