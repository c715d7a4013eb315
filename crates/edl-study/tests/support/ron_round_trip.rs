//! Shared by the RON round-trip tests of ParSim, TumSim and study files (each crate's
//! tests/ron_round_trip.rs includes this file by `#[path]`): finding the files of one type in
//! examples/ and validation/, parsing and writing RON the way the crates do, and replacing the
//! floating-point literals of a RON text by given values (the mutations of the property tests).

use std::path::{Path, PathBuf};

use serde::Serialize;
use serde::de::DeserializeOwned;

/// Every `.ron` file below examples/ and validation/ of the workspace whose top-level item is
/// `name(…)` (after comments and `#![…]` attributes), sorted, with its text.
pub fn files_of_type(name: &str) -> Vec<(PathBuf, String)> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let mut found = Vec::new();
    for dir in ["examples", "validation"] {
        collect(&root.join(dir), name, &mut found);
    }
    found.sort();
    found
}

fn collect(dir: &Path, name: &str, found: &mut Vec<(PathBuf, String)>) {
    let entries = std::fs::read_dir(dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display()));
    for entry in entries {
        let path = entry.expect("directory entry").path();
        if path.is_dir() {
            collect(&path, name, found);
        } else if path.extension().is_some_and(|e| e == "ron") {
            let text = std::fs::read_to_string(&path).expect("readable case file");
            if top_level_item(&text) == name {
                found.push((path, text));
            }
        }
    }
}

/// The identifier of the first item of a RON text.
fn top_level_item(text: &str) -> String {
    text.lines()
        .map(str::trim_start)
        .find(|l| !(l.is_empty() || l.starts_with("//") || l.starts_with("#![")))
        .map(|l| {
            l.chars()
                .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
                .collect()
        })
        .unwrap_or_default()
}

/// Parses as the crates' loaders do (bare values for `Option` fields allowed), without their
/// validation: the round trip is about the format, not the physics.
pub fn parse<T: DeserializeOwned>(text: &str) -> Result<T, ron::error::SpannedError> {
    ron::Options::default()
        .with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME)
        .from_str(text)
}

/// `ron::ser::to_string_pretty` with the default configuration.
pub fn write<T: Serialize>(value: &T) -> String {
    ron::ser::to_string_pretty(value, ron::ser::PrettyConfig::default()).expect("serialisable")
}

/// The text with its `k`-th floating-point literal `x` (digits with a `.` or an exponent,
/// outside strings and comments, not part of an identifier) replaced by `new(k, x)`, written by
/// `{:?}` (the shortest text that parses back to the same `f64`), and the number of literals.
pub fn map_floats(text: &str, mut new: impl FnMut(usize, f64) -> f64) -> (String, usize) {
    let b = text.as_bytes();
    let mut out = String::with_capacity(text.len());
    let (mut i, mut k) = (0, 0);
    while i < b.len() {
        let c = b[i];
        if c == b'"' {
            let end = i + 1 + text[i + 1..].find('"').expect("closed string");
            out.push_str(&text[i..=end]);
            i = end + 1;
        } else if c == b'/' && b.get(i + 1) == Some(&b'/') {
            let end = text[i..].find('\n').map_or(b.len(), |n| i + n);
            out.push_str(&text[i..end]);
            i = end;
        } else if c.is_ascii_alphabetic() || c == b'_' {
            let end = i + text[i..]
                .find(|ch: char| !(ch.is_ascii_alphanumeric() || ch == '_'))
                .unwrap_or(b.len() - i);
            out.push_str(&text[i..end]);
            i = end;
        } else if c.is_ascii_digit() || (c == b'-' && b.get(i + 1).is_some_and(u8::is_ascii_digit))
        {
            let mut end = i + 1;
            while end < b.len()
                && (b[end].is_ascii_digit()
                    || matches!(b[end], b'.' | b'e' | b'E' | b'_')
                    || (matches!(b[end], b'+' | b'-') && matches!(b[end - 1], b'e' | b'E')))
            {
                end += 1;
            }
            let literal = &text[i..end];
            if literal.contains(['.', 'e', 'E']) {
                let x: f64 = literal.replace('_', "").parse().expect("a float literal");
                out.push_str(&format!("{:?}", new(k, x)));
                k += 1;
            } else {
                out.push_str(literal);
            }
            i = end;
        } else {
            let ch = text[i..].chars().next().expect("a character");
            out.push(ch);
            i += ch.len_utf8();
        }
    }
    (out, k)
}

/// The mutations of the property tests, as `(scale, index, value)`: every float literal `x`
/// becomes `scale · x` (`scale ∈ [1e-3, 1e3]` and positive, so that sorted tables stay sorted),
/// and the one numbered `index` (modulo their count) becomes `value`, any finite `f64` (every
/// magnitude and sign, zero and subnormals included).
pub fn mutations() -> impl proptest::strategy::Strategy<Value = (f64, usize, f64)> {
    use proptest::num::f64::{NEGATIVE, NORMAL, POSITIVE, SUBNORMAL, ZERO};
    (
        1e-3..1e3_f64,
        proptest::prelude::any::<usize>(),
        POSITIVE | NEGATIVE | NORMAL | SUBNORMAL | ZERO,
    )
}

/// `text` with `(scale, index, value)` of [`mutations`] applied: the scaled text, and the scaled
/// text with the one value replaced.
pub fn mutate(text: &str, (scale, index, value): (f64, usize, f64)) -> (String, String) {
    let count = map_floats(text, |_, x| x).1;
    assert!(count > 0, "no number to mutate in\n{text}");
    let scaled = map_floats(text, |_, x| scale * x).0;
    let replaced = map_floats(&scaled, |k, x| if k == index % count { value } else { x }).0;
    (scaled, replaced)
}

/// Parses `text` as a `T` and writes it, then parses and writes that: the two texts, equal for a
/// faithful round trip (the comparison for types without `PartialEq`; every `f64` is compared to
/// the bit, since RON writes the shortest exact text).
pub fn text_round_trip<T: Serialize + DeserializeOwned>(text: &str) -> (String, String) {
    let written = write(&parse::<T>(text).expect("the file parses"));
    let again = parse::<T>(&written).unwrap_or_else(|e| panic!("{e}\n{written}"));
    (written, write(&again))
}

/// The texts to round-trip for one file and one mutation `m` of [`mutations`]: the file as
/// written by [`write`], scaled, with the one value replaced, or only scaled where that value
/// breaks an invariant checked while parsing `T` (a table axis no longer increasing).
pub fn mutated<T: Serialize + DeserializeOwned>(text: &str, m: (f64, usize, f64)) -> String {
    let (scaled, replaced) = mutate(&text_round_trip::<T>(text).0, m);
    if parse::<T>(&replaced).is_ok() {
        replaced
    } else {
        scaled
    }
}

/// Every file of type `name` (at least `min` of them) round-trips as text
/// ([`text_round_trip`]).
pub fn assert_files_round_trip_as_text<T: Serialize + DeserializeOwned>(name: &str, min: usize) {
    let files = files_of_type(name);
    assert!(files.len() >= min, "{} {name} files found", files.len());
    for (path, text) in &files {
        let (written, again) = text_round_trip::<T>(text);
        assert_eq!(written, again, "{}", path.display());
    }
}

/// Every file of type `name`, mutated by `m` ([`mutated`]), round-trips as text.
pub fn mutated_files_round_trip_as_text<T: Serialize + DeserializeOwned>(
    name: &str,
    m: (f64, usize, f64),
) -> Result<(), proptest::test_runner::TestCaseError> {
    for (path, text) in files_of_type(name) {
        let (written, again) = text_round_trip::<T>(&mutated::<T>(&text, m));
        proptest::prop_assert_eq!(written, again, "{}", path.display());
    }
    Ok(())
}

#[test]
fn map_floats_skips_identifiers_strings_comments_and_integers() {
    let text = "A(area_m2: 0.2, n: 3, f: \"x1.5.csv\", // 2.5\n v: -1e-3, w: [1.0, 2.])";
    let (out, k) = map_floats(text, |k, x| if k == 1 { 7.25 } else { -x });
    assert_eq!(k, 4);
    assert_eq!(
        out,
        "A(area_m2: -0.2, n: 3, f: \"x1.5.csv\", // 2.5\n v: 7.25, w: [-1.0, -2.0])"
    );
}
