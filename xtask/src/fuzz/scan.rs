//! A small RON scanner for the mutator: tokens with byte spans, and from them the sites a
//! mutation can hit (numbers, `key: value` fields, enum variant names), each with the field
//! path it sits at (`stages[1].inflation.shock_load_factor`).
//!
//! It does not parse RON (the mutator must also handle files it has just broken, and needs no
//! RON dependency); it only needs the positions of the lexical items and the bracket nesting.
//! Anything it does not recognise becomes a one-character punctuation token, so scanning never
//! fails.

/// What a token is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TokKind {
    /// A numeric literal, sign included (`-0.5`, `1e-8`, `0x1F`).
    Number,
    /// An identifier (`mass_kg`, `ParSimCase`, `true`).
    Ident,
    /// A string or character literal, quotes included.
    Str,
    /// Any other single character (`(`, `:`, `,`, ...).
    Punct(u8),
}

/// A token: its kind and byte range in the text.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Token {
    /// Kind.
    pub kind: TokKind,
    /// First byte.
    pub start: usize,
    /// One past the last byte.
    pub end: usize,
}

/// Splits RON text into tokens, skipping whitespace and `//`, `/* */` comments.
pub fn tokenize(text: &str) -> Vec<Token> {
    let b = text.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        let c = b[i];
        let next = b.get(i + 1).copied();
        if c.is_ascii_whitespace() {
            i += 1;
        } else if c == b'/' && next == Some(b'/') {
            while i < b.len() && b[i] != b'\n' {
                i += 1;
            }
        } else if c == b'/' && next == Some(b'*') {
            i = skip_block_comment(b, i);
        } else if c == b'"' || c == b'\'' {
            let end = skip_quoted(b, i);
            out.push(Token {
                kind: TokKind::Str,
                start: i,
                end,
            });
            i = end;
        } else if c == b'r'
            && (next == Some(b'"') || next == Some(b'#'))
            && raw_string_end(b, i).is_some()
        {
            let end = raw_string_end(b, i).unwrap_or(b.len());
            out.push(Token {
                kind: TokKind::Str,
                start: i,
                end,
            });
            i = end;
        } else if c.is_ascii_digit()
            || ((c == b'-' || c == b'+' || c == b'.')
                && next.is_some_and(|n| n.is_ascii_digit() || (c != b'.' && n == b'.')))
        {
            let end = number_end(b, i);
            out.push(Token {
                kind: TokKind::Number,
                start: i,
                end,
            });
            i = end;
        } else if c.is_ascii_alphabetic() || c == b'_' {
            let mut j = i + 1;
            while j < b.len() && (b[j].is_ascii_alphanumeric() || b[j] == b'_') {
                j += 1;
            }
            out.push(Token {
                kind: TokKind::Ident,
                start: i,
                end: j,
            });
            i = j;
        } else {
            // One character; a multi-byte UTF-8 character outside a string or comment is kept
            // whole so that spans stay on character boundaries.
            let len = text[i..].chars().next().map_or(1, char::len_utf8);
            out.push(Token {
                kind: TokKind::Punct(c),
                start: i,
                end: i + len,
            });
            i += len;
        }
    }
    out
}

fn skip_block_comment(b: &[u8], start: usize) -> usize {
    let mut depth = 0usize;
    let mut i = start;
    while i < b.len() {
        if b[i] == b'/' && b.get(i + 1) == Some(&b'*') {
            depth += 1;
            i += 2;
        } else if b[i] == b'*' && b.get(i + 1) == Some(&b'/') {
            depth -= 1;
            i += 2;
            if depth == 0 {
                return i;
            }
        } else {
            i += 1;
        }
    }
    b.len()
}

fn skip_quoted(b: &[u8], start: usize) -> usize {
    let quote = b[start];
    let mut i = start + 1;
    while i < b.len() {
        match b[i] {
            b'\\' => i += 2,
            c if c == quote => return i + 1,
            _ => i += 1,
        }
    }
    b.len()
}

/// The end of a raw string `r#"..."#` starting at `start`, if it is one.
fn raw_string_end(b: &[u8], start: usize) -> Option<usize> {
    let mut i = start + 1;
    let mut hashes = 0;
    while b.get(i) == Some(&b'#') {
        hashes += 1;
        i += 1;
    }
    if b.get(i) != Some(&b'"') {
        return None;
    }
    i += 1;
    while i < b.len() {
        if b[i] == b'"'
            && b[i + 1..]
                .iter()
                .take(hashes)
                .filter(|&&h| h == b'#')
                .count()
                == hashes
        {
            return Some(i + 1 + hashes);
        }
        i += 1;
    }
    Some(b.len())
}

fn number_end(b: &[u8], start: usize) -> usize {
    let mut i = start + 1;
    let hex = b.get(start..start + 2) == Some(b"0x");
    while i < b.len() {
        let c = b[i];
        let exponent_sign = (c == b'-' || c == b'+') && !hex && matches!(b[i - 1], b'e' | b'E');
        if c.is_ascii_alphanumeric() || c == b'_' || c == b'.' || exponent_sign {
            i += 1;
        } else {
            break;
        }
    }
    i
}

/// A `key: value` field.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Field {
    /// The key.
    pub key: String,
    /// First byte of the key.
    pub start: usize,
    /// One past the last byte of the value.
    pub value_end: usize,
    /// One past the comma that follows the value, if one does.
    pub comma_end: Option<usize>,
    /// Field path of the field itself (`body.mass_kg`).
    pub path: String,
}

/// A site that is one token: a number or an enum variant name.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Site {
    /// First byte.
    pub start: usize,
    /// One past the last byte.
    pub end: usize,
    /// Field path of the value the token belongs to.
    pub path: String,
}

/// Every mutation site of a text.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Scan {
    /// Numeric literals.
    pub numbers: Vec<Site>,
    /// `key: value` fields.
    pub fields: Vec<Field>,
    /// Enum variant names (identifiers starting with an upper-case letter, not keys).
    pub variants: Vec<Site>,
}

#[derive(Debug)]
struct Frame {
    open: u8,
    base: String,
    key: Option<String>,
    index: usize,
}

fn frame_path(stack: &[Frame]) -> String {
    let mut path = String::new();
    if let Some(top) = stack.last() {
        path.push_str(&top.base);
        if top.open == b'[' {
            path.push_str(&format!("[{}]", top.index));
        } else if let Some(k) = &top.key {
            if !path.is_empty() {
                path.push('.');
            }
            path.push_str(k);
        }
    }
    path
}

/// Finds the sites of `text`.
pub fn scan(text: &str) -> Scan {
    let toks = tokenize(text);
    let mut out = Scan::default();
    let mut stack: Vec<Frame> = vec![Frame {
        open: b'(',
        base: String::new(),
        key: None,
        index: 0,
    }];
    let src = |t: &Token| &text[t.start..t.end];
    for (i, t) in toks.iter().enumerate() {
        let followed_by = |c: u8| toks.get(i + 1).is_some_and(|n| n.kind == TokKind::Punct(c));
        match t.kind {
            TokKind::Punct(c @ (b'(' | b'[' | b'{')) => {
                let base = frame_path(&stack);
                stack.push(Frame {
                    open: c,
                    base,
                    key: None,
                    index: 0,
                });
            }
            // The outermost frame stays: a stray closing bracket in a broken file pops nothing.
            TokKind::Punct(b')' | b']' | b'}') if stack.len() > 1 => {
                stack.pop();
            }
            TokKind::Punct(b',') => {
                if let Some(top) = stack.last_mut() {
                    top.index += 1;
                    top.key = None;
                }
            }
            TokKind::Ident if followed_by(b':') => {
                let key = src(t).to_string();
                if let Some(top) = stack.last_mut() {
                    top.key = Some(key.clone());
                }
                let (value_end, comma_end) = value_extent(&toks, i + 2, t.end);
                out.fields.push(Field {
                    key,
                    start: t.start,
                    value_end,
                    comma_end,
                    path: frame_path(&stack),
                });
            }
            TokKind::Ident => {
                let name = src(t);
                if name.starts_with(|c: char| c.is_ascii_uppercase()) && name != "NaN" {
                    out.variants.push(Site {
                        start: t.start,
                        end: t.end,
                        path: frame_path(&stack),
                    });
                }
            }
            TokKind::Number => out.numbers.push(Site {
                start: t.start,
                end: t.end,
                path: frame_path(&stack),
            }),
            _ => {}
        }
    }
    out
}

/// The end of the value that starts at token `first` (one past its last byte, `fallback` if it
/// is empty) and the end of the comma after it, if any.
fn value_extent(toks: &[Token], first: usize, fallback: usize) -> (usize, Option<usize>) {
    let mut depth = 0i32;
    let mut end = fallback;
    for t in toks.iter().skip(first) {
        match t.kind {
            TokKind::Punct(b'(' | b'[' | b'{') => depth += 1,
            TokKind::Punct(b')' | b']' | b'}') => {
                if depth == 0 {
                    return (end, None);
                }
                depth -= 1;
            }
            TokKind::Punct(b',') if depth == 0 => return (end, Some(t.end)),
            _ => {}
        }
        end = t.end;
    }
    (end, None)
}

/// The 1-based line and column (in characters) of byte `offset`.
pub fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let col = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, col)
}

#[cfg(test)]
mod tests {
    use super::*;

    const TEXT: &str = "// c: 1\nCase(\n  name: \"a: 2\", /* 3 */\n  body: (mass_kg: -1.5e-3, drag: Constant(cd: 0.5)),\n  stages: [(area: 2), (area: 3,)],\n  model: Us76,\n)";

    #[test]
    fn tokens_skip_comments_and_keep_signs() {
        let toks = tokenize(TEXT);
        let numbers: Vec<&str> = toks
            .iter()
            .filter(|t| t.kind == TokKind::Number)
            .map(|t| &TEXT[t.start..t.end])
            .collect();
        assert_eq!(numbers, ["-1.5e-3", "0.5", "2", "3"]);
        let strings = toks.iter().filter(|t| t.kind == TokKind::Str).count();
        assert_eq!(strings, 1);
    }

    #[test]
    fn sites_have_paths() {
        let s = scan(TEXT);
        let numbers: Vec<&str> = s.numbers.iter().map(|n| n.path.as_str()).collect();
        assert_eq!(
            numbers,
            [
                "body.mass_kg",
                "body.drag.cd",
                "stages[0].area",
                "stages[1].area"
            ]
        );
        let keys: Vec<&str> = s.fields.iter().map(|f| f.path.as_str()).collect();
        assert_eq!(
            keys,
            [
                "name",
                "body",
                "body.mass_kg",
                "body.drag",
                "body.drag.cd",
                "stages",
                "stages[0].area",
                "stages[1].area",
                "model"
            ]
        );
        let variants: Vec<&str> = s.variants.iter().map(|v| &TEXT[v.start..v.end]).collect();
        assert_eq!(variants, ["Case", "Constant", "Us76"]);
    }

    #[test]
    fn field_extent_covers_the_value_and_its_comma() {
        let s = scan(TEXT);
        let body = &s.fields[1];
        assert_eq!(
            &TEXT[body.start..body.value_end],
            "body: (mass_kg: -1.5e-3, drag: Constant(cd: 0.5))"
        );
        assert_eq!(body.comma_end, Some(body.value_end + 1));
        // The last field of a struct without a trailing comma.
        let cd = &s.fields[4];
        assert_eq!(&TEXT[cd.start..cd.value_end], "cd: 0.5");
        assert_eq!(cd.comma_end, None);
    }

    #[test]
    fn line_col_counts_characters() {
        assert_eq!(line_col("ab\ncdé", 0), (1, 1));
        assert_eq!(line_col("ab\ncdé", 3), (2, 1));
        assert_eq!(line_col("ab\nédx", 5), (2, 2));
    }

    #[test]
    fn broken_text_scans_without_failing() {
        for cut in 0..TEXT.len() {
            if TEXT.is_char_boundary(cut) {
                let _ = scan(&TEXT[..cut]);
            }
        }
        let s = scan(")))]]\"unterminated");
        assert!(s.fields.is_empty());
    }
}
