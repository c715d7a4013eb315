//! `deny_unknown_fields` everywhere (issue 11, class 7): an unknown field inserted at every
//! struct and struct-variant level of every example and validation case file is rejected by the
//! loader `edl check` uses ([`edl_study::check_case`], [`edl_study::load_study`]) with a parse
//! error at the inserted field's line and column, naming it.
//!
//! The insertion points are found by a small scanner over the RON text: every `(` whose first
//! item is a `key:` pair opens a struct or a struct variant. The field is inserted right after
//! that `(`, so the expected line and column are known exactly.

use std::path::{Path, PathBuf};

const UNKNOWN: &str = "zz_unknown_field";

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// One insertion point: the byte offset just after a `(` and its 1-based line and column.
#[derive(Debug, Clone, Copy)]
struct Point {
    offset: usize,
    line: usize,
    column: usize,
}

/// Skips whitespace and comments from byte `i`; returns the next significant byte offset.
fn skip_blank(b: &[u8], mut i: usize) -> usize {
    loop {
        while i < b.len() && b[i].is_ascii_whitespace() {
            i += 1;
        }
        if let Some(end) = edl_core::source_location::comment_end(b, i) {
            i = end;
        } else {
            return i;
        }
    }
}

/// Whether a `key:` pair (an identifier, then `:` but not `::`) starts at byte `i`.
fn key_starts_at(b: &[u8], i: usize) -> bool {
    let mut j = i;
    if j >= b.len() || !(b[j].is_ascii_alphabetic() || b[j] == b'_') {
        return false;
    }
    while j < b.len() && (b[j].is_ascii_alphanumeric() || b[j] == b'_') {
        j += 1;
    }
    let j = skip_blank(b, j);
    j < b.len() && b[j] == b':' && b.get(j + 1) != Some(&b':')
}

/// Every `(` of `text` (outside comments and strings) that opens named fields.
fn insertion_points(text: &str) -> Vec<Point> {
    let b = text.as_bytes();
    let mut points = Vec::new();
    let (mut i, mut line, mut column) = (0usize, 1usize, 1usize);
    let step = |i: &mut usize, line: &mut usize, column: &mut usize| {
        if b[*i] == b'\n' {
            *line += 1;
            *column = 1;
        } else if (b[*i] & 0xC0) != 0x80 {
            // Columns count characters: continuation bytes of UTF-8 do not advance them.
            *column += 1;
        }
        *i += 1;
    };
    while i < b.len() {
        if b[i..].starts_with(b"//") {
            while i < b.len() && b[i] != b'\n' {
                step(&mut i, &mut line, &mut column);
            }
            continue;
        }
        if b[i..].starts_with(b"/*") {
            let mut depth = 0usize;
            while i < b.len() {
                if b[i..].starts_with(b"/*") {
                    depth += 1;
                    step(&mut i, &mut line, &mut column);
                    step(&mut i, &mut line, &mut column);
                } else if b[i..].starts_with(b"*/") {
                    depth -= 1;
                    step(&mut i, &mut line, &mut column);
                    step(&mut i, &mut line, &mut column);
                    if depth == 0 {
                        break;
                    }
                } else {
                    step(&mut i, &mut line, &mut column);
                }
            }
            continue;
        }
        match b[i] {
            b'"' => {
                step(&mut i, &mut line, &mut column);
                while i < b.len() && b[i] != b'"' {
                    if b[i] == b'\\' {
                        step(&mut i, &mut line, &mut column);
                    }
                    step(&mut i, &mut line, &mut column);
                }
                if i < b.len() {
                    step(&mut i, &mut line, &mut column);
                }
            }
            b'(' => {
                step(&mut i, &mut line, &mut column);
                if key_starts_at(b, skip_blank(b, i)) {
                    points.push(Point {
                        offset: i,
                        line,
                        column,
                    });
                }
            }
            _ => step(&mut i, &mut line, &mut column),
        }
    }
    points
}

/// The case and study files of the repository that `edl check` accepts.
fn input_files() -> Vec<PathBuf> {
    let mut files = Vec::new();
    for dir in ["examples", "validation/cases"] {
        let mut paths: Vec<PathBuf> = std::fs::read_dir(root().join(dir))
            .unwrap_or_else(|e| panic!("{dir}: {e}"))
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|x| x == "ron"))
            .collect();
        paths.sort();
        for path in paths {
            let text = std::fs::read_to_string(&path).unwrap();
            let kind = edl_study::load::first_item_name(&text);
            if ["ParSimCase", "TumSimCase", "Study"].contains(&kind.as_str()) {
                files.push(path);
            }
        }
    }
    files
}

/// Copies the files of `from` into `to`, sub-folders included (examples/soundings).
fn copy_tree(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for entry in std::fs::read_dir(from).unwrap().filter_map(Result::ok) {
        let path = entry.path();
        if path.is_dir() {
            copy_tree(&path, &to.join(entry.file_name()));
        } else if path.is_file() {
            std::fs::copy(&path, to.join(entry.file_name())).unwrap();
        }
    }
}

/// `edl check`'s loading of one file.
fn check(path: &Path, is_study: bool) -> Result<(), edl_study::StudyError> {
    if is_study {
        edl_study::load_study(path).map(|_| ())
    } else {
        edl_study::check_case(path, &edl_study::Overrides::default()).map(|_| ())
    }
}

#[test]
fn an_unknown_field_at_every_level_of_every_input_file_is_a_located_parse_error() {
    // A scratch copy of each input directory, so that study files find their base cases.
    let scratch = Path::new(env!("CARGO_TARGET_TMPDIR")).join("unknown_fields");
    let mut insertions = 0;
    let mut files = 0;
    for original in input_files() {
        let dir = original.parent().unwrap();
        let name = original.file_name().unwrap();
        let copy_dir = scratch.join(dir.file_name().unwrap());
        copy_tree(dir, &copy_dir);
        let target = copy_dir.join(name);
        let text = std::fs::read_to_string(&original).unwrap();
        let is_study = edl_study::load::first_item_name(&text) == "Study";
        check(&target, is_study)
            .unwrap_or_else(|e| panic!("{} must be valid as given: {e}", original.display()));
        let points = insertion_points(&text);
        assert!(!points.is_empty(), "{}", original.display());
        for p in &points {
            let mutated = format!("{}{UNKNOWN}: 1, {}", &text[..p.offset], &text[p.offset..]);
            std::fs::write(&target, &mutated).unwrap();
            let err = match check(&target, is_study) {
                Ok(()) => panic!(
                    "{}:{}:{}: an unknown field was accepted",
                    original.display(),
                    p.line,
                    p.column
                ),
                Err(e) => e,
            };
            let message = err.to_string();
            let expected = format!("{}:{}:{}: ", target.display(), p.line, p.column);
            assert!(
                message.starts_with(&expected),
                "expected a parse error at {expected} naming {UNKNOWN}, got: {message}"
            );
            assert!(message.contains(UNKNOWN), "{message}");
            match (&err, is_study) {
                (edl_study::StudyError::Parse { .. }, true)
                | (edl_study::StudyError::Case(_), false) => {}
                _ => panic!("not a parse error: {err:?}"),
            }
            insertions += 1;
        }
        std::fs::write(&target, &text).unwrap();
        files += 1;
    }
    println!("unknown field inserted at {insertions} struct levels of {files} files: all rejected");
    assert!(files >= 18, "{files}");
    assert!(insertions >= 150, "{insertions}");
}

#[test]
fn the_scanner_finds_struct_levels_only() {
    let text = "Study(\n  // (not: this)\n  base: File(\"a(b: c)\"),\n  m: Grid(axes: [(p: 1)]),\n  o: Some(Minimize(\"x\")),\n)";
    let found: Vec<(usize, usize)> = insertion_points(text)
        .iter()
        .map(|p| (p.line, p.column))
        .collect();
    assert_eq!(found, [(1, 7), (4, 11), (4, 19)]);
}
