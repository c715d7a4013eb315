//! Where things sit in a case file: a [`SourceLocation`] (file, line, column) for messages, and
//! the mapping between field paths and positions in RON text.
//!
//! Both simulators read RON case files and report a bad value with the file, 1-based line and
//! column and the field's path. Paths are written `stages[1].trigger.altitude_m`: struct fields
//! joined by dots, list elements by `[index]`; enum variant names and `Some(..)` do not appear.
//!
//! [`field_path_at`] gives the path at a (line, column) (where the RON parser stopped) and
//! [`locate_field`] the (line, column) of a path's key (for a validation error). Both use a light
//! scanner (comments, strings, brackets, `key:` pairs), not a parser, so this crate needs no RON
//! dependency: it only has to be right on text that the RON parser has already accepted up to the
//! point of interest. Columns count characters, as the RON parser's do.

use std::fmt;

/// A place in a case file (1-based line and column), when known.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SourceLocation {
    /// The file name given to the parser (or a placeholder such as `<case>` for a case built in
    /// code).
    pub file: String,
    /// 1-based line, if known.
    pub line: Option<usize>,
    /// 1-based column, if known.
    pub column: Option<usize>,
}

impl fmt::Display for SourceLocation {
    /// `file`, `file:line` or `file:line:column`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file)?;
        if let Some(line) = self.line {
            write!(f, ":{line}")?;
            if let Some(column) = self.column {
                write!(f, ":{column}")?;
            }
        }
        Ok(())
    }
}

/// One open bracket.
struct Frame {
    /// `(` or `[`.
    kind: char,
    /// The latest `key:` seen directly inside a `(` frame.
    key: Option<String>,
    /// Element index inside a `[` frame.
    index: usize,
}

fn path_of(stack: &[Frame]) -> String {
    let mut out = String::new();
    for f in stack {
        match f.kind {
            '[' => out.push_str(&format!("[{}]", f.index)),
            _ => {
                if let Some(k) = &f.key {
                    if !out.is_empty() {
                        out.push('.');
                    }
                    out.push_str(k);
                }
            }
        }
    }
    out
}

/// Moves (line, column) past one character.
fn advance(c: char, line: &mut usize, col: &mut usize) {
    if c == '\n' {
        *line += 1;
        *col = 1;
    } else {
        *col += 1;
    }
}

/// If a RON comment (`// ...` to the end of the line, or a nested `/* ... */`) starts at index
/// `i` of `text` (bytes or characters), the index just after it (the end of the text for an
/// unclosed block comment); `None` when no comment starts there. The one comment rule of every
/// scanner of case and study text in edl.
pub fn comment_end<T: Copy + PartialEq + From<u8>>(text: &[T], i: usize) -> Option<usize> {
    let at = |k: usize, a: u8, b: u8| {
        text.get(k) == Some(&T::from(a)) && text.get(k + 1) == Some(&T::from(b))
    };
    if at(i, b'/', b'/') {
        let newline = T::from(b'\n');
        let len = text[i..].iter().position(|&c| c == newline);
        return Some(len.map_or(text.len(), |n| i + n));
    }
    if !at(i, b'/', b'*') {
        return None;
    }
    let (mut k, mut depth) = (i, 0usize);
    while k < text.len() {
        if at(k, b'/', b'*') {
            depth += 1;
            k += 2;
        } else if at(k, b'*', b'/') {
            depth -= 1;
            k += 2;
            if depth == 0 {
                return Some(k);
            }
        } else {
            k += 1;
        }
    }
    Some(text.len())
}

/// If a comment starts at `i`, moves (i, line, column) past it and returns true.
fn skip_comment(chars: &[char], i: &mut usize, line: &mut usize, col: &mut usize) -> bool {
    let Some(end) = comment_end(chars, *i) else {
        return false;
    };
    for &c in &chars[*i..end] {
        advance(c, line, col);
    }
    *i = end;
    true
}

/// Scans `text`, calling `on_key(path, line, column)` at every `key:` and stopping when
/// `stop(line, column)` returns true before a character (or `on_key` returns true). Returns the
/// path at the stop.
fn scan(
    text: &str,
    mut stop: impl FnMut(usize, usize) -> bool,
    mut on_key: impl FnMut(&str, usize, usize) -> bool,
) -> String {
    let chars: Vec<char> = text.chars().collect();
    let mut stack: Vec<Frame> = Vec::new();
    let (mut line, mut col) = (1usize, 1usize);
    let mut i = 0usize;
    let mut last_ident: Option<(String, usize, usize)> = None;
    while i < chars.len() {
        if stop(line, col) {
            break;
        }
        let c = chars[i];
        if skip_comment(&chars, &mut i, &mut line, &mut col) {
            continue;
        }
        if c == '"' {
            advance(c, &mut line, &mut col);
            i += 1;
            while i < chars.len() && chars[i] != '"' {
                if chars[i] == '\\' && i + 1 < chars.len() {
                    advance(chars[i], &mut line, &mut col);
                    i += 1;
                }
                advance(chars[i], &mut line, &mut col);
                i += 1;
            }
            if i < chars.len() {
                advance(chars[i], &mut line, &mut col);
                i += 1;
            }
            last_ident = None;
            continue;
        }
        if c.is_alphabetic() || c == '_' {
            let (l0, c0) = (line, col);
            let mut ident = String::new();
            while i < chars.len() && (chars[i].is_alphanumeric() || chars[i] == '_') {
                ident.push(chars[i]);
                advance(chars[i], &mut line, &mut col);
                i += 1;
            }
            last_ident = Some((ident, l0, c0));
            continue;
        }
        match c {
            ':' => {
                if let Some((ident, l0, c0)) = last_ident.take() {
                    if let Some(top) = stack.last_mut() {
                        if top.kind == '(' {
                            top.key = Some(ident);
                            let p = path_of(&stack);
                            if on_key(&p, l0, c0) {
                                return p;
                            }
                        }
                    }
                }
            }
            '(' | '[' | '{' => {
                stack.push(Frame {
                    kind: if c == '[' { '[' } else { '(' },
                    key: None,
                    index: 0,
                });
                last_ident = None;
            }
            ')' | ']' | '}' => {
                stack.pop();
                last_ident = None;
            }
            ',' => {
                if let Some(top) = stack.last_mut() {
                    if top.kind == '[' {
                        top.index += 1;
                    } else {
                        top.key = None;
                    }
                }
                last_ident = None;
            }
            c if c.is_whitespace() => {}
            _ => last_ident = None,
        }
        advance(c, &mut line, &mut col);
        i += 1;
    }
    path_of(&stack)
}

/// The field path at a 1-based (line, column) of `text` (empty at the top level).
pub fn field_path_at(text: &str, line: usize, column: usize) -> String {
    scan(
        text,
        |l, c| l > line || (l == line && c >= column),
        |_, _, _| false,
    )
}

/// The 1-based (line, column) of the key of `path` in `text`; for a path that is not written
/// in the text (a defaulted field, a list element), the nearest written parent; for a missing
/// top-level field, the start of the top-level value (`ParSimCase(`). `None` only for a text
/// that holds nothing but blanks and comments.
pub fn locate_field(text: &str, path: &str) -> Option<(usize, usize)> {
    locate_written(text, path).or_else(|| first_token(text))
}

/// The 1-based (line, column) of the first character that is neither white space nor part of
/// a comment (`// ...`, `/* ... */`).
fn first_token(text: &str) -> Option<(usize, usize)> {
    let chars: Vec<char> = text.chars().collect();
    let (mut line, mut col, mut i) = (1, 1, 0);
    while i < chars.len() {
        if skip_comment(&chars, &mut i, &mut line, &mut col) {
            continue;
        }
        if !chars[i].is_whitespace() {
            return Some((line, col));
        }
        advance(chars[i], &mut line, &mut col);
        i += 1;
    }
    None
}

/// [`locate_field`] without the top-level fallback.
fn locate_written(text: &str, path: &str) -> Option<(usize, usize)> {
    let mut candidate = path.to_string();
    loop {
        let mut found = None;
        scan(
            text,
            |_, _| false,
            |p, l, c| {
                if p == candidate {
                    found = Some((l, c));
                    true
                } else {
                    false
                }
            },
        );
        if found.is_some() {
            return found;
        }
        // strip the last component
        let cut = candidate.rfind(['.', '[']);
        match cut {
            Some(k) if k > 0 => candidate.truncate(k),
            _ => return None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const TEXT: &str = "ParSimCase(\n  body: (mass_kg: 1.0),\n  stages: [\n    (name: \"a\", trigger: AltitudeBelow(altitude_m: 5)),\n    (name: \"b\", area_m2: Some(3.0)),\n  ],\n)\n";

    #[test]
    fn path_at_positions() {
        assert_eq!(field_path_at(TEXT, 2, 18), "body.mass_kg");
        assert_eq!(field_path_at(TEXT, 4, 52), "stages[0].trigger.altitude_m");
        assert_eq!(field_path_at(TEXT, 5, 32), "stages[1].area_m2");
    }

    #[test]
    fn locate_paths() {
        assert_eq!(locate_field(TEXT, "body.mass_kg"), Some((2, 10)));
        assert_eq!(locate_field(TEXT, "stages[1].area_m2"), Some((5, 17)));
        assert_eq!(locate_field(TEXT, "stages[1].cd0"), Some((3, 3)));
        // a missing top-level field: the start of the case, after comments
        assert_eq!(locate_field(TEXT, "initial"), Some((1, 1)));
        let commented = "// a case\n/* with\n notes */  ParSimCase(\n)";
        assert_eq!(locate_field(commented, "stages"), Some((3, 12)));
        assert_eq!(locate_field("  // only a comment\n", "stages"), None);
    }

    #[test]
    fn location_display() {
        let mut l = SourceLocation {
            file: "a.ron".into(),
            line: None,
            column: None,
        };
        assert_eq!(l.to_string(), "a.ron");
        l.line = Some(3);
        assert_eq!(l.to_string(), "a.ron:3");
        l.column = Some(7);
        assert_eq!(l.to_string(), "a.ron:3:7");
    }
}
