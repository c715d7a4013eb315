//! The data files a case reads (soundings: University of Wyoming TEXT:LIST or CSV), as mutation
//! sites: their lines, their columns and the numbers in them.
//!
//! A data file is not RON, so the RON scanner's fields and variants mean nothing in it. Its
//! sites are found here instead, with the name of the column (or of the `name: value` line)
//! each number belongs to, which is the "field path" the reports group by:
//!
//! - **UWyo TEXT:LIST**: the header is the first line holding both `PRES` and `HGHT`; column k
//!   spans the characters after the end of name k−1 up to the end of name k (the listing is
//!   fixed-width and right-aligned, as edl-atmos reads it). The table runs from the header to
//!   the first empty line, line starting with `<`, or dashed line after the one under the
//!   units. A number in a table line belongs to the column whose span holds its last
//!   character; a number after `name:` (the station information) to `name`.
//! - **CSV** (a first line with a comma, or a `.csv` name): the header is the first line that
//!   is not a `#` comment; every later line is a row, its cells split at commas.
//!
//! Mutations: a number replaced by a hostile value (as in RON files), a cell blanked (a
//! missing value: spaces of the same width in UWyo, an empty cell in CSV), a line dropped,
//! duplicated, or swapped with the next one, and a column dropped from the header and every
//! row of the table (e.g. a sounding without `DRCT`: no wind).

/// The layout of a data file.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Layout {
    /// University of Wyoming TEXT:LIST (fixed-width columns under a header line).
    Uwyo,
    /// Comma-separated values with a header line.
    Csv,
}

/// A number of a data file: its byte span and the column it is in (or "").
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Number {
    /// First byte.
    pub start: usize,
    /// One past the last byte.
    pub end: usize,
    /// Its column's name, or the name of its `name: value` line, or "".
    pub column: String,
}

/// A column of the table: its name and, per table line, the byte span it occupies.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Column {
    /// The name in the header.
    pub name: String,
    /// Byte spans, one per table line that reaches into the column (header included).
    pub spans: Vec<(usize, usize)>,
}

/// The mutation sites of a data file.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct DataScan {
    /// Its layout.
    pub layout: Layout,
    /// Byte spans of its lines, newline included.
    pub lines: Vec<(usize, usize)>,
    /// Its numbers.
    pub numbers: Vec<Number>,
    /// The table's columns.
    pub columns: Vec<Column>,
}

/// The layout of `text` named `name`: CSV for a `.csv` name or a first line with a comma.
pub fn layout(name: &str, text: &str) -> Layout {
    let first = text.lines().find(|l| !l.trim().is_empty()).unwrap_or("");
    if name.to_ascii_lowercase().ends_with(".csv") || (first.contains(',') && !first.contains('<'))
    {
        Layout::Csv
    } else {
        Layout::Uwyo
    }
}

fn line_spans(text: &str) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut start = 0;
    for (i, b) in text.bytes().enumerate() {
        if b == b'\n' {
            out.push((start, i + 1));
            start = i + 1;
        }
    }
    if start < text.len() {
        out.push((start, text.len()));
    }
    out
}

/// Numeric tokens of `line` (starting at byte `at` of the text): runs of digits with an
/// optional sign, point and exponent, delimited by whitespace, commas or the line's ends.
fn numbers_in(line: &str, at: usize) -> Vec<(usize, usize)> {
    let b = line.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        let boundary = i == 0 || b[i - 1].is_ascii_whitespace() || b[i - 1] == b',';
        if boundary && (b[i].is_ascii_digit() || b[i] == b'-' || b[i] == b'+' || b[i] == b'.') {
            let mut j = i;
            while j < b.len() && (b[j].is_ascii_alphanumeric() || b"+-.".contains(&b[j])) {
                j += 1;
            }
            let word = &line[i..j];
            let ends = j == b.len() || b[j].is_ascii_whitespace() || b[j] == b',';
            if ends && word.parse::<f64>().is_ok_and(f64::is_finite) {
                out.push((at + i, at + j));
            }
            i = j.max(i + 1);
        } else {
            i += 1;
        }
    }
    out
}

/// Scans a data file.
pub fn scan(name: &str, text: &str) -> DataScan {
    let layout = layout(name, text);
    let lines = line_spans(text);
    let body = |(s, e): (usize, usize)| text[s..e].trim_end_matches(['\n', '\r']);
    let mut numbers = Vec::new();
    let mut columns = Vec::new();
    match layout {
        Layout::Uwyo => {
            let header = lines.iter().position(|l| {
                let t = body(*l);
                t.contains("PRES") && t.contains("HGHT")
            });
            // Column spans relative to the line start, from the header's names.
            let mut spans: Vec<(String, usize, usize)> = Vec::new();
            if let Some(h) = header {
                let t = body(lines[h]);
                let mut prev_end = 0;
                for (i, w) in t.split_whitespace().scan(0, |from, w| {
                    let i = t[*from..].find(w).map_or(*from, |k| *from + k);
                    *from = i + w.len();
                    Some((i, w))
                }) {
                    spans.push((w.to_string(), prev_end, i + w.len()));
                    prev_end = i + w.len();
                }
            }
            // The table: from the header to its end.
            let mut in_table = vec![false; lines.len()];
            if let Some(h) = header {
                let mut rules = 0;
                for (k, l) in lines.iter().enumerate().skip(h) {
                    let t = body(*l);
                    if t.trim_start().starts_with("---") {
                        rules += 1;
                        if rules > 1 {
                            break;
                        }
                        continue;
                    }
                    if k > h && (t.trim().is_empty() || t.starts_with('<')) {
                        break;
                    }
                    in_table[k] = true;
                }
            }
            for (name, _, _) in &spans {
                columns.push(Column {
                    name: name.clone(),
                    spans: Vec::new(),
                });
            }
            for (k, l) in lines.iter().enumerate() {
                let t = body(*l);
                // The title (`... Observations at 12Z 15 Jan 2026`) is text the reader keeps
                // as such: its digits are no input numbers.
                let title = t.contains("Observations at");
                for (s, e) in numbers_in(t, l.0).into_iter().filter(|_| !title) {
                    let column = if in_table[k] {
                        let last = e - 1 - l.0;
                        spans
                            .iter()
                            .find(|(_, a, b)| last >= *a && last < *b)
                            .map_or(String::new(), |(n, _, _)| n.clone())
                    } else {
                        t.split_once(':')
                            .filter(|(key, _)| s - l.0 > key.len())
                            .map_or(String::new(), |(key, _)| key.trim().to_string())
                    };
                    numbers.push(Number {
                        start: s,
                        end: e,
                        column,
                    });
                }
                if in_table[k] {
                    for (c, (_, a, b)) in columns.iter_mut().zip(&spans) {
                        if t.len() > *a {
                            c.spans.push((l.0 + a, l.0 + (*b).min(t.len())));
                        }
                    }
                }
            }
        }
        Layout::Csv => {
            let header = lines
                .iter()
                .position(|l| !body(*l).trim().is_empty() && !body(*l).starts_with('#'));
            let names: Vec<String> = header.map_or(Vec::new(), |h| {
                body(lines[h])
                    .split(',')
                    .map(|c| c.trim().to_string())
                    .collect()
            });
            for n in &names {
                columns.push(Column {
                    name: n.clone(),
                    spans: Vec::new(),
                });
            }
            for (k, l) in lines.iter().enumerate() {
                let t = body(*l);
                if header.is_none_or(|h| k < h) || t.starts_with('#') {
                    continue;
                }
                let mut from = 0;
                for (c, cell) in t.split(',').enumerate() {
                    let (s, e) = (l.0 + from, l.0 + from + cell.len());
                    // A column's span takes the comma before it (after it for the first).
                    if let Some(col) = columns.get_mut(c) {
                        let span = if c == 0 {
                            (s, (e + 1).min(l.0 + t.len()))
                        } else {
                            (s - 1, e)
                        };
                        col.spans.push(span);
                    }
                    if Some(k) != header {
                        for (a, b) in numbers_in(cell, s) {
                            numbers.push(Number {
                                start: a,
                                end: b,
                                column: names.get(c).cloned().unwrap_or_default(),
                            });
                        }
                    }
                    from += cell.len() + 1;
                }
            }
        }
    }
    DataScan {
        layout,
        lines,
        numbers,
        columns,
    }
}

/// `text` with the byte spans `cut` (sorted, disjoint) removed.
pub fn without(text: &str, cut: &[(usize, usize)]) -> String {
    let mut out = String::with_capacity(text.len());
    let mut at = 0;
    for (s, e) in cut {
        out.push_str(&text[at..*s]);
        at = *e;
    }
    out.push_str(&text[at..]);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    const UWYO: &str = "<H2>08495 LXGB Gibraltar Observations at 12Z 01 Jun 2020</H2>\n<PRE>\n-----\n   PRES   HGHT   DRCT   SKNT\n    hPa      m    deg   knot\n-----\n 1014.0     46    300     10\n 1000.0    166           12\n</PRE><H3>Station information</H3><PRE>\n   Station latitude: 38.70\n</PRE>\n";

    #[test]
    /// The table's numbers by column and the station information's; the title's digits
    /// (station number, date) are text.
    fn uwyo_numbers_belong_to_their_columns() {
        let s = scan("s.txt", UWYO);
        assert_eq!(s.layout, Layout::Uwyo);
        let named: Vec<(&str, &str)> = s
            .numbers
            .iter()
            .map(|n| (&UWYO[n.start..n.end], n.column.as_str()))
            .collect();
        assert_eq!(
            named,
            [
                ("1014.0", "PRES"),
                ("46", "HGHT"),
                ("300", "DRCT"),
                ("10", "SKNT"),
                ("1000.0", "PRES"),
                ("166", "HGHT"),
                ("12", "SKNT"),
                ("38.70", "Station latitude"),
            ]
        );
        // Dropping DRCT from the table removes it from the header, units and rows only.
        let drct = &s.columns[2];
        assert_eq!(drct.name, "DRCT");
        let cut = without(UWYO, &drct.spans);
        assert!(!cut.contains("DRCT") && !cut.contains("300") && cut.contains("38.70"));
        assert!(cut.contains("   PRES   HGHT   SKNT\n"), "{cut}");
        assert!(cut.contains(" 1014.0     46     10\n"), "{cut}");
    }

    #[test]
    fn csv_cells_and_columns() {
        let text = "# comment\naltitude_m,speed_m_s,from_deg\n0,5,270\n1000,7.5,280\n";
        let s = scan("s.csv", text);
        assert_eq!(s.layout, Layout::Csv);
        let named: Vec<(&str, &str)> = s
            .numbers
            .iter()
            .map(|n| (&text[n.start..n.end], n.column.as_str()))
            .collect();
        assert_eq!(named[4], ("7.5", "speed_m_s"));
        assert_eq!(named.len(), 6);
        let cut = without(text, &s.columns[1].spans);
        assert_eq!(cut, "# comment\naltitude_m,from_deg\n0,270\n1000,280\n");
        let cut = without(text, &s.columns[0].spans);
        assert_eq!(cut, "# comment\nspeed_m_s,from_deg\n5,270\n7.5,280\n");
        assert_eq!(s.lines.len(), 4);
    }
}
