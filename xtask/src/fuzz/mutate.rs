//! The deterministic mutator: mutant `i` of seed `s` depends only on `(s, i)` and the source
//! texts, so any finding can be reproduced alone, and a longer run (`--minutes`) extends a
//! shorter one with the same seed instead of replacing it.
//!
//! A mutant is one source text with one edit: a number replaced by a hostile value, a field
//! dropped, renamed (a typo), duplicated, an unknown field inserted, the text truncated, or an
//! enum variant renamed (a typo, or another variant name of the same file). A data file a case
//! reads (a sounding, [`super::data`]) has its own sites: numbers (by column), cells blanked,
//! lines dropped, duplicated or swapped, columns dropped; a kind without a site in a source
//! falls to the next kind.

use super::data::{self, DataScan};
use super::scan::{Scan, line_col, scan};

/// The hostile values a number is replaced by.
pub const NUMBER_VALUES: [&str; 9] = [
    "0",
    "-1",
    "1e-300",
    "1e308",
    "NaN",
    "inf",
    "-inf",
    "18446744073709551615",
    "10000000000",
];

/// The key of the unknown field that [`Kind::UnknownField`] inserts.
pub const UNKNOWN_KEY: &str = "fuzz_unknown_field";

/// A kind of mutation.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Kind {
    /// A number replaced by `NUMBER_VALUES[i]`.
    Number(usize),
    /// A `key: value,` removed.
    DropField,
    /// A key changed by one character.
    RenameField,
    /// A `key: value,` repeated.
    DuplicateField,
    /// `fuzz_unknown_field: 1.0,` inserted before a field.
    UnknownField,
    /// The text cut at a random character.
    Truncate,
    /// An enum variant name changed.
    ChangeVariant,
    /// A data file's cell blanked (a missing value).
    BlankCell,
    /// A data file's line removed.
    DropLine,
    /// A data file's line repeated.
    DuplicateLine,
    /// A data file's line swapped with the next one.
    SwapLines,
    /// A data file's column removed from the header and every row of its table.
    DropColumn,
}

impl Kind {
    /// Every kind, in a fixed order.
    pub fn all() -> Vec<Kind> {
        let mut kinds: Vec<Kind> = (0..NUMBER_VALUES.len()).map(Kind::Number).collect();
        kinds.extend([
            Kind::DropField,
            Kind::RenameField,
            Kind::DuplicateField,
            Kind::UnknownField,
            Kind::Truncate,
            Kind::ChangeVariant,
            Kind::BlankCell,
            Kind::DropLine,
            Kind::DuplicateLine,
            Kind::SwapLines,
            Kind::DropColumn,
        ]);
        kinds
    }

    /// The kinds that have sites in a RON file, or in a data file (`data`), in a fixed order:
    /// the mutant's kind is drawn from these, so that a source's kinds keep equal weights.
    pub fn of_source(data: bool) -> Vec<Kind> {
        Kind::all()
            .into_iter()
            .filter(|k| match k {
                Kind::Number(_) | Kind::Truncate => true,
                Kind::BlankCell
                | Kind::DropLine
                | Kind::DuplicateLine
                | Kind::SwapLines
                | Kind::DropColumn => data,
                _ => !data,
            })
            .collect()
    }

    /// A short name for tables (`number=1e-300`, `drop-field`).
    pub fn name(self) -> String {
        match self {
            Kind::Number(i) => format!("number={}", NUMBER_VALUES.get(i).unwrap_or(&"?")),
            Kind::DropField => "drop-field".into(),
            Kind::RenameField => "rename-field".into(),
            Kind::DuplicateField => "duplicate-field".into(),
            Kind::UnknownField => "unknown-field".into(),
            Kind::Truncate => "truncate".into(),
            Kind::ChangeVariant => "change-variant".into(),
            Kind::BlankCell => "blank-cell".into(),
            Kind::DropLine => "drop-line".into(),
            Kind::DuplicateLine => "duplicate-line".into(),
            Kind::SwapLines => "swap-lines".into(),
            Kind::DropColumn => "drop-column".into(),
        }
    }
}

/// SplitMix64: a small, fast, well-mixed generator; enough for choosing mutation sites.
#[derive(Clone, Debug)]
pub struct Rng(u64);

impl Rng {
    /// The generator of mutant `index` under `seed`.
    pub fn for_mutant(seed: u64, index: u64) -> Rng {
        let mut g = Rng(seed);
        let a = g.next_u64();
        Rng(a ^ index.wrapping_mul(0xD1B5_4A32_D192_ED03))
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// A number in `0..n` (0 when `n` is 0).
    pub fn below(&mut self, n: usize) -> usize {
        if n == 0 {
            0
        } else {
            (self.next_u64() % n as u64) as usize
        }
    }
}

/// A text to mutate, with its sites.
#[derive(Clone, Debug)]
pub struct Source {
    /// What the reports call it (`examples/aspire_sr01.ron`).
    pub label: String,
    /// The text.
    pub text: String,
    /// Its sites, for a RON file (empty for a data file).
    pub scan: Scan,
    /// Its sites, for a data file.
    pub data: Option<DataScan>,
}

impl Source {
    /// A RON source from its label and text.
    pub fn new(label: String, text: String) -> Source {
        let scan = scan(&text);
        Source {
            label,
            text,
            scan,
            data: None,
        }
    }

    /// A data source (a sounding) from its label, file name and text.
    pub fn data(label: String, name: &str, text: String) -> Source {
        let d = data::scan(name, &text);
        Source {
            label,
            text,
            scan: Scan::default(),
            data: Some(d),
        }
    }
}

/// One mutant.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Mutant {
    /// Its index under the seed.
    pub index: u64,
    /// Index of its source.
    pub source: usize,
    /// The mutation.
    pub kind: Kind,
    /// The field path it hit (`earth.radius_m`; empty at the top level or for a truncation).
    pub path: String,
    /// Line and column of the edit in the source.
    pub line: usize,
    /// Column, in characters.
    pub col: usize,
    /// What was done (`` `6371000.0` -> `1e-300` ``).
    pub description: String,
    /// The mutated text.
    pub text: String,
}

/// Mutant `index` of `seed` over `sources` (which must not be empty).
pub fn generate(seed: u64, index: u64, sources: &[Source]) -> Option<Mutant> {
    let mut rng = Rng::for_mutant(seed, index);
    let source = rng.below(sources.len());
    let src = sources.get(source)?;
    let kinds = Kind::of_source(src.data.is_some());
    let first = rng.below(kinds.len());
    // A kind without a site in this source (no variant, no field) falls to the next kind.
    (0..kinds.len()).find_map(|k| {
        let kind = kinds[(first + k) % kinds.len()];
        let edit = apply(kind, src, &mut rng)?;
        let (line, col) = line_col(&src.text, edit.at);
        Some(Mutant {
            index,
            source,
            kind,
            path: edit.path,
            line,
            col,
            description: edit.description,
            text: edit.text,
        })
    })
}

struct Edit {
    at: usize,
    path: String,
    description: String,
    text: String,
}

fn splice(text: &str, start: usize, end: usize, with: &str) -> String {
    let mut out = String::with_capacity(text.len() + with.len());
    out.push_str(&text[..start]);
    out.push_str(with);
    out.push_str(&text[end..]);
    out
}

fn short(s: &str) -> String {
    let one_line: String = s.split_whitespace().collect::<Vec<_>>().join(" ");
    if one_line.chars().count() > 48 {
        format!("{}...", one_line.chars().take(45).collect::<String>())
    } else {
        one_line
    }
}

/// Applies one mutation of `kind` to `src` at a site chosen by `rng`; `None` if `src` has no
/// site for it.
fn apply(kind: Kind, src: &Source, rng: &mut Rng) -> Option<Edit> {
    let text = &src.text;
    let s = &src.scan;
    if let Some(d) = &src.data {
        return apply_data(kind, text, d, rng);
    }
    match kind {
        Kind::Number(v) => {
            let site = s.numbers.get(rng.below(s.numbers.len()))?;
            let new = NUMBER_VALUES.get(v)?;
            Some(Edit {
                at: site.start,
                path: site.path.clone(),
                description: format!("`{}` -> `{new}`", &text[site.start..site.end]),
                text: splice(text, site.start, site.end, new),
            })
        }
        Kind::DropField => {
            let f = s.fields.get(rng.below(s.fields.len()))?;
            let end = f.comma_end.unwrap_or(f.value_end);
            Some(Edit {
                at: f.start,
                path: f.path.clone(),
                description: format!("dropped `{}`", short(&text[f.start..end])),
                text: splice(text, f.start, end, ""),
            })
        }
        Kind::RenameField => {
            let f = s.fields.get(rng.below(s.fields.len()))?;
            let new = typo(&f.key, rng);
            Some(Edit {
                at: f.start,
                path: f.path.clone(),
                description: format!("key `{}` -> `{new}`", f.key),
                text: splice(text, f.start, f.start + f.key.len(), &new),
            })
        }
        Kind::DuplicateField => {
            let f = s.fields.get(rng.below(s.fields.len()))?;
            let copy = format!("{}, ", &text[f.start..f.value_end]);
            Some(Edit {
                at: f.start,
                path: f.path.clone(),
                description: format!("duplicated `{}`", short(&text[f.start..f.value_end])),
                text: splice(text, f.start, f.start, &copy),
            })
        }
        Kind::UnknownField => {
            let f = s.fields.get(rng.below(s.fields.len()))?;
            Some(Edit {
                at: f.start,
                path: f.path.clone(),
                description: format!("inserted `{UNKNOWN_KEY}: 1.0` before `{}`", f.key),
                text: splice(text, f.start, f.start, &format!("{UNKNOWN_KEY}: 1.0, ")),
            })
        }
        Kind::Truncate => truncate(text, rng),
        Kind::ChangeVariant => {
            let site = s.variants.get(rng.below(s.variants.len()))?;
            let old = &text[site.start..site.end];
            let others: Vec<&str> = s
                .variants
                .iter()
                .map(|v| &text[v.start..v.end])
                .filter(|v| *v != old)
                .collect();
            let new = if !others.is_empty() && rng.below(2) == 0 {
                others[rng.below(others.len())].to_string()
            } else {
                typo(old, rng)
            };
            Some(Edit {
                at: site.start,
                path: site.path.clone(),
                description: format!("variant `{old}` -> `{new}`"),
                text: splice(text, site.start, site.end, &new),
            })
        }
        Kind::BlankCell
        | Kind::DropLine
        | Kind::DuplicateLine
        | Kind::SwapLines
        | Kind::DropColumn => None,
    }
}

/// `text` cut at a character boundary chosen by `rng`.
fn truncate(text: &str, rng: &mut Rng) -> Option<Edit> {
    let boundaries: Vec<usize> = text.char_indices().map(|(i, _)| i).collect();
    let at = *boundaries.get(rng.below(boundaries.len()))?;
    Some(Edit {
        at,
        path: String::new(),
        description: format!("truncated to {at} of {} bytes", text.len()),
        text: text[..at].to_string(),
    })
}

/// The mutations of a data file (numbers, cells, lines, columns, truncation); `None` for the
/// RON kinds, which have no site in it.
fn apply_data(kind: Kind, text: &str, d: &DataScan, rng: &mut Rng) -> Option<Edit> {
    let line_of = |at: usize| d.lines.partition_point(|(_, e)| *e <= at) + 1;
    match kind {
        Kind::Number(v) => {
            let n = d.numbers.get(rng.below(d.numbers.len()))?;
            let new = NUMBER_VALUES.get(v)?;
            Some(Edit {
                at: n.start,
                path: n.column.clone(),
                description: format!(
                    "line {}: `{}` -> `{new}`",
                    line_of(n.start),
                    &text[n.start..n.end]
                ),
                text: splice(text, n.start, n.end, new),
            })
        }
        Kind::BlankCell => {
            let n = d.numbers.get(rng.below(d.numbers.len()))?;
            let blank = match d.layout {
                data::Layout::Uwyo => " ".repeat(n.end - n.start),
                data::Layout::Csv => String::new(),
            };
            Some(Edit {
                at: n.start,
                path: n.column.clone(),
                description: format!(
                    "line {}: `{}` blanked",
                    line_of(n.start),
                    &text[n.start..n.end]
                ),
                text: splice(text, n.start, n.end, &blank),
            })
        }
        Kind::DropLine | Kind::DuplicateLine | Kind::SwapLines => {
            let k = rng.below(d.lines.len());
            let (s, e) = *d.lines.get(k)?;
            let line = &text[s..e];
            let with_newline = |l: &str| {
                if l.ends_with('\n') {
                    l.to_string()
                } else {
                    format!("{l}\n")
                }
            };
            let (description, new) = match kind {
                Kind::DropLine => (format!("dropped line {}", k + 1), splice(text, s, e, "")),
                Kind::DuplicateLine => (
                    format!("repeated line {}", k + 1),
                    splice(text, s, s, &with_newline(line)),
                ),
                _ => {
                    let (s2, e2) = *d.lines.get(k + 1)?;
                    let next = &text[s2..e2];
                    (
                        format!("swapped lines {} and {}", k + 1, k + 2),
                        splice(text, s, e2, &format!("{}{}", with_newline(next), line)),
                    )
                }
            };
            Some(Edit {
                at: s,
                path: String::new(),
                description: format!("{description}: `{}`", short(line)),
                text: new,
            })
        }
        Kind::DropColumn => {
            let c = d.columns.get(rng.below(d.columns.len()))?;
            let (first, _) = *c.spans.first()?;
            Some(Edit {
                at: first,
                path: c.name.clone(),
                description: format!("dropped column `{}` ({} lines)", c.name, c.spans.len()),
                text: data::without(text, &c.spans),
            })
        }
        Kind::Truncate => truncate(text, rng),
        Kind::DropField
        | Kind::RenameField
        | Kind::DuplicateField
        | Kind::UnknownField
        | Kind::ChangeVariant => None,
    }
}

/// `word` changed by one character (swapped, deleted, doubled or replaced), always different
/// and still an identifier.
pub fn typo(word: &str, rng: &mut Rng) -> String {
    let chars: Vec<char> = word.chars().collect();
    let n = chars.len();
    for _ in 0..16 {
        let i = rng.below(n.max(1));
        let mut c = chars.clone();
        match rng.below(4) {
            0 if n >= 2 && i + 1 < n => c.swap(i, i + 1),
            1 if n >= 2 => {
                c.remove(i);
            }
            2 if n >= 1 => c.insert(i, chars[i]),
            _ if n >= 1 => {
                let letters = b"abcdefghijklmnopqrstuvwxyz";
                let mut l = letters[rng.below(letters.len())] as char;
                if chars[i].is_ascii_uppercase() {
                    l = l.to_ascii_uppercase();
                }
                c[i] = l;
            }
            _ => {}
        }
        let s: String = c.into_iter().collect();
        let ident = s.starts_with(|ch: char| ch.is_ascii_alphabetic() || ch == '_');
        if s != word && ident {
            return s;
        }
    }
    format!("{word}x")
}

#[cfg(test)]
mod tests {
    use super::*;

    const CASE: &str = "Case(\n  earth: (model: Spherical, radius_m: 6371000.0),\n  body: (mass_kg: 16.0, drag: Constant(cd: 0.5)),\n  stages: [(name: \"main\", area_m2: 2.0)],\n)\n";

    const SOUNDING: &str = "<PRE>\n-----\n   PRES   HGHT   DRCT   SKNT\n    hPa      m    deg   knot\n-----\n 1014.0     46    300     10\n 1000.0    166    305     12\n</PRE>\n";

    fn sources() -> Vec<Source> {
        vec![
            Source::new("case.ron".into(), CASE.into()),
            Source::new("other.ron".into(), "Other(x: 1, y: [2, 3], m: Us76)".into()),
            Source::data("s.txt".into(), "s.txt", SOUNDING.into()),
        ]
    }

    #[test]
    fn same_seed_same_mutants_other_seed_other_mutants() {
        let s = sources();
        let a: Vec<_> = (0..200).map(|i| generate(7, i, &s)).collect();
        let b: Vec<_> = (0..200).map(|i| generate(7, i, &s)).collect();
        assert_eq!(a, b);
        let c: Vec<_> = (0..200).map(|i| generate(8, i, &s)).collect();
        let same = a.iter().zip(&c).filter(|(x, y)| x == y).count();
        assert!(same < 100, "{same} of 200 mutants equal across seeds");
        // A mutant does not depend on the ones before it.
        assert_eq!(generate(7, 123, &s), a[123]);
    }

    #[test]
    fn every_kind_is_generated_and_every_mutant_changes_the_text() {
        let s = sources();
        let mut seen = std::collections::BTreeSet::new();
        for i in 0..2000 {
            let m = generate(1, i, &s).expect("sources have sites");
            assert_ne!(m.text, s[m.source].text, "{m:?}");
            seen.insert(m.kind);
        }
        assert_eq!(seen.len(), Kind::all().len());
    }

    #[test]
    fn data_mutants_hit_cells_lines_and_columns_only() {
        let s = sources();
        let data: Vec<Mutant> = (0..3000)
            .filter_map(|i| generate(5, i, &s))
            .filter(|m| m.source == 2)
            .collect();
        let kinds: std::collections::BTreeSet<Kind> = data.iter().map(|m| m.kind).collect();
        for k in [
            Kind::Number(0),
            Kind::BlankCell,
            Kind::DropLine,
            Kind::DuplicateLine,
            Kind::SwapLines,
            Kind::DropColumn,
            Kind::Truncate,
        ] {
            assert!(kinds.contains(&k), "{k:?} not generated for a sounding");
        }
        assert!(!kinds.contains(&Kind::DropField) && !kinds.contains(&Kind::ChangeVariant));
        for m in &data {
            match m.kind {
                Kind::DropColumn => {
                    assert!(!m.text.contains(&format!(" {}", m.path)), "{}", m.text);
                    assert_eq!(m.text.lines().count(), SOUNDING.lines().count());
                }
                Kind::BlankCell => assert_eq!(m.text.len(), SOUNDING.len()),
                Kind::DropLine => assert_eq!(m.text.lines().count() + 1, SOUNDING.lines().count()),
                Kind::DuplicateLine => {
                    assert_eq!(m.text.lines().count(), SOUNDING.lines().count() + 1);
                }
                Kind::Number(_) => {
                    assert!(
                        ["PRES", "HGHT", "DRCT", "SKNT"].contains(&m.path.as_str()),
                        "{}",
                        m.path
                    );
                }
                _ => {}
            }
        }
    }

    fn first_of(kind: Kind) -> Mutant {
        let s = sources();
        (0..5000)
            .filter_map(|i| generate(3, i, &s))
            .find(|m| m.kind == kind && m.source == 0)
            .expect("kind generated")
    }

    #[test]
    fn number_mutants_replace_one_number_by_the_value() {
        for (v, value) in NUMBER_VALUES.iter().enumerate() {
            let m = first_of(Kind::Number(v));
            let before = scan(CASE).numbers.len();
            let after = scan(&m.text).numbers.len();
            assert!(m.text.contains(value), "{value}: {}", m.text);
            // inf/NaN scan as identifiers, so the count of numbers drops by one for them.
            let expected = if value.parse::<f64>().is_ok_and(f64::is_finite) {
                before
            } else {
                before - 1
            };
            assert_eq!(after, expected, "{value}: {}", m.text);
            assert!(
                [
                    "earth.radius_m",
                    "body.mass_kg",
                    "body.drag.cd",
                    "stages[0].area_m2"
                ]
                .contains(&m.path.as_str()),
                "{}",
                m.path
            );
        }
    }

    #[test]
    fn field_mutants_do_what_they_say() {
        let fields = scan(CASE).fields.len();

        let m = first_of(Kind::DropField);
        assert!(scan(&m.text).fields.len() < fields, "{}", m.text);
        let key = m.path.rsplit('.').next().unwrap_or("");
        let key = key.rsplit(']').next().unwrap_or(key);
        assert_eq!(
            m.text.matches(&format!("{key}:")).count() + 1,
            CASE.matches(&format!("{key}:")).count(),
            "{}",
            m.text
        );

        let m = first_of(Kind::DuplicateField);
        let s = scan(&m.text);
        assert!(s.fields.len() > fields);
        let dup = s.fields.iter().filter(|f| f.path == m.path).count();
        assert_eq!(dup, 2, "{}", m.text);

        let m = first_of(Kind::UnknownField);
        assert_eq!(m.text.replace(&format!("{UNKNOWN_KEY}: 1.0, "), ""), CASE);

        let m = first_of(Kind::RenameField);
        let old_keys: Vec<String> = scan(CASE).fields.into_iter().map(|f| f.key).collect();
        let new_keys: Vec<String> = scan(&m.text).fields.into_iter().map(|f| f.key).collect();
        assert_eq!(old_keys.len(), new_keys.len());
        let changed: Vec<_> = old_keys
            .iter()
            .zip(&new_keys)
            .filter(|(a, b)| a != b)
            .collect();
        assert_eq!(changed.len(), 1, "{}", m.text);
    }

    #[test]
    fn truncation_is_a_prefix_and_variants_change_one_name() {
        let m = first_of(Kind::Truncate);
        assert!(CASE.starts_with(&m.text) && m.text.len() < CASE.len());

        let m = first_of(Kind::ChangeVariant);
        let names = |t: &str| -> Vec<String> {
            let s = scan(t);
            s.variants
                .iter()
                .map(|v| t[v.start..v.end].to_string())
                .collect()
        };
        let (old, new) = (names(CASE), names(&m.text));
        assert_eq!(old.len(), new.len());
        assert_eq!(old.iter().zip(&new).filter(|(a, b)| a != b).count(), 1);
    }

    #[test]
    fn typos_differ_by_one_edit() {
        let mut rng = Rng::for_mutant(0, 0);
        for word in ["a", "ab", "mass_kg", "Spherical", "aa"] {
            for _ in 0..50 {
                let t = typo(word, &mut rng);
                assert_ne!(t, word);
                let diff = t.len().abs_diff(word.len());
                assert!(diff <= 1, "{word} -> {t}");
            }
        }
    }

    #[test]
    fn line_and_column_locate_the_edit() {
        let m = first_of(Kind::UnknownField);
        let line = CASE.lines().nth(m.line - 1).unwrap_or("");
        let rest: String = line.chars().skip(m.col - 1).collect();
        let key = m.description.rsplit('`').nth(1).unwrap_or("");
        assert!(rest.starts_with(key), "{rest} / {key}");
    }
}
