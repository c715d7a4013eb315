//! Bad wind input through the `edl` binary (issue 13, "Bad input"): a wind table not
//! increasing in altitude, a negative speed, a direction outside [0, 360), a sounding without
//! wind columns, a sounding without levels, a missing sounding file. Each must make `edl check`
//! and `edl run` exit 2, naming the file and line (the case file with line and column for a
//! field of the case, the sounding file with its line for the sounding's content) and the
//! field; and nothing may be written by the refused run. ParSim and TumSim read the same
//! `edl_atmos::WindProfile`, so every bad wind is tried in a case of each.

use std::path::{Path, PathBuf};
use std::process::Output;

#[allow(dead_code)]
mod common;
use common::{code, edl};

/// A ParSim case with the wind `{WIND}`: a 4 kg ballistic body dropped from 2 km.
const PARSIM: &str = "ParSimCase(
    name: \"wind input\",
    earth: (model: Spherical),
    atmosphere: Us76,
    initial: (altitude_m: 2000.0, speed_m_s: 20.0, flight_path_angle_deg: -90.0),
    body: (mass_kg: 4.0, diameter_m: 0.2, nose_radius_m: 0.05, drag: Constant(cd: 0.5)),
    ballistic: true,
    wind: {WIND},
)
";

/// A TumSim case with the wind `{WIND}`: the same body as a drag-only sphere.
const TUMSIM: &str = "TumSimCase(
    name: \"wind input\",
    body: (mass_kg: 4.0, inertia_kg_m2: (ixx: 0.01, iyy: 0.01, izz: 0.01)),
    aero: Drag(reference_area_m2: 0.0314, cd: Constant(0.5)),
    initial: (latitude_deg: 37.1, longitude_deg: -6.73, altitude_m: 2000.0),
    stop: (end_time_s: 600.0),
    wind: {WIND},
)
";

/// A University of Wyoming TEXT:LIST sounding, as weather.uwyo.edu serves it (HTML title,
/// dashed rules, column names, units, levels, station information).
const UWYO: &str = "<HTML>
<BODY BGCOLOR=\"white\">
<H2>08383 LPMT Montijo Observations at 12Z 15 Jun 2020</H2>
<PRE>
-----------------------------------------------------------------------------
   PRES   HGHT   TEMP   DWPT   RELH   MIXR   DRCT   SKNT   THTA   THTE   THTV
    hPa      m      C      C      %   g/kg    deg   knot      K      K      K
-----------------------------------------------------------------------------
 1014.0     46   23.4   15.4     61  10.94    300     10  295.4  326.6  297.4
 1000.0    166   22.2   14.2     61  10.27    305     12  295.3  324.7  297.2
  925.0    844   17.6   11.6     68   9.27    320     16  297.4  324.3  299.0
  850.0   1563   13.0    5.0     58   6.59    330     18  299.8  319.4  301.0
  700.0   3155    2.6   -9.4     41   2.77    300     24  305.3  314.1  305.8
</PRE><H3>Station information and sounding indices</H3><PRE>
                         Station identifier: LPMT
                             Station number: 08383
                           Observation time: 200615/1200
                           Station latitude: 38.70
                          Station longitude: -9.03
                          Station elevation: 46.0
</PRE>
</BODY></HTML>
";

/// stderr with miette's line wrapping undone (it wraps at spaces, continuing with `  │ `).
fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).replace("\n  │ ", " ")
}

/// The line numbers with which `text` names `file` (`file:LINE`, a column may follow).
fn lines_named(text: &str, file: &str) -> Vec<usize> {
    text.match_indices(&format!("{file}:"))
        .filter_map(|(i, m)| {
            let digits: String = text[i + m.len()..]
                .chars()
                .take_while(char::is_ascii_digit)
                .collect();
            digits.parse().ok()
        })
        .collect()
}

/// The 1-based lines of `text` from the one holding `from` to the one holding `to` after it.
fn line_span(text: &str, from: &str, to: &str) -> (usize, usize) {
    let a = text.find(from).unwrap_or_else(|| panic!("no `{from}`"));
    let b = a + text[a..].find(to).unwrap_or_else(|| panic!("no `{to}`"));
    let line = |at: usize| text[..at].matches('\n').count() + 1;
    (line(a), line(b))
}

/// A fresh folder for one test.
fn folder(name: &str) -> PathBuf {
    let dir = common::temp("edl-wind-input", name);
    std::fs::create_dir_all(&dir).unwrap_or_else(|e| panic!("{e}"));
    dir
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap_or_default()
}

/// A place a refusal may name: a file and the range of its lines.
type Place = (String, usize, usize);

/// Writes `template` with `wind` as `<engine>.ron` in `dir` and checks that `edl check` and
/// `edl run` both exit 2 naming one of the `places` (from the case text: `FILE:LINE` with the
/// line in the place's range) and every word of `words`, and that the refused run wrote no
/// output folder; returns what is wrong.
fn refused(
    dir: &Path,
    (engine, template): (&str, &str),
    wind: &str,
    places: impl Fn(&str) -> Vec<Place>,
    words: &[&str],
) -> Vec<String> {
    let text = template.replace("{WIND}", wind);
    let case = dir.join(format!("{engine}.ron"));
    std::fs::write(&case, &text).unwrap_or_else(|e| panic!("{e}"));
    let places = places(&text);
    let out = dir.join(format!("out-{engine}"));
    let mut wrong = Vec::new();
    for args in [
        vec!["check", s(&case)],
        vec!["run", s(&case), "--out", s(&out)],
    ] {
        let o = edl(&args);
        let err = stderr(&o);
        let what = format!(
            "edl {} ({engine}, wind {}): {}",
            args[0],
            wind.split_whitespace().collect::<Vec<_>>().join(" "),
            err.trim()
        );
        if code(&o) != 2 {
            wrong.push(format!("{what}\n    exit {} instead of 2", code(&o)));
            continue;
        }
        let located = places.iter().any(|(file, first, last)| {
            lines_named(&err, file)
                .iter()
                .any(|l| (*first..=*last).contains(l))
        });
        if !located {
            let wanted: Vec<String> = places
                .iter()
                .map(|(f, a, b)| format!("`{f}:LINE` with LINE in {a}..={b}"))
                .collect();
            wrong.push(format!("{what}\n    names none of {}", wanted.join(", ")));
        }
        for w in words.iter().filter(|w| !err.contains(*w)) {
            wrong.push(format!("{what}\n    `{w}` not named"));
        }
    }
    if out.exists() {
        wrong.push(format!("a refused run wrote {}", out.display()));
    }
    wrong
}

/// Fails with every problem found, one per line.
fn assert_none(problems: &[String]) {
    assert!(
        problems.is_empty(),
        "{} problems:\n{}",
        problems.len(),
        problems.join("\n")
    );
}

const ENGINES: [(&str, &str); 2] = [("parsim", PARSIM), ("tumsim", TUMSIM)];

/// Every bad case-file wind, in a ParSim and in a TumSim case: the case file, a line from the
/// offending field's to the end of the wind's value (a checker may point at the value or at
/// the wind), and the field with its value.
#[test]
fn bad_wind_fields_are_refused_with_file_line_and_field() {
    let dir = folder("fields");
    // (wind, the offending field, the words the message must hold)
    let bad: [(&str, &str, &[&str]); 5] = [
        (
            "Table(\n        altitude_m: [0.0, 1000.0, 500.0],\n        north_m_s: [0.0, 1.0, 2.0],\n        east_m_s: [5.0, 6.0, 7.0],\n    )",
            "altitude_m",
            &["altitude_m"],
        ),
        (
            "ConstantFrom(\n        speed_m_s: -5.0,\n        from_deg: 270.0,\n    )",
            "speed_m_s",
            &["speed_m_s", "-5"],
        ),
        (
            "TableFrom(\n        altitude_m: [0.0, 1000.0],\n        speed_m_s: [3.0, -1.0],\n        from_deg: [270.0, 280.0],\n    )",
            "speed_m_s",
            &["speed_m_s", "-1"],
        ),
        (
            "ConstantFrom(\n        speed_m_s: 5.0,\n        from_deg: 360.0,\n    )",
            "from_deg",
            &["from_deg", "360"],
        ),
        (
            "TableFrom(\n        altitude_m: [0.0, 1000.0],\n        speed_m_s: [3.0, 4.0],\n        from_deg: [270.0, -10.0],\n    )",
            "from_deg",
            &["from_deg", "-10"],
        ),
    ];
    let mut problems = Vec::new();
    for engine in ENGINES {
        let file = format!("{}.ron", engine.0);
        for (wind, field, words) in bad {
            let span = |text: &str| {
                let (from, _) = line_span(text, "wind:", field);
                let (_, to) = line_span(text, "wind:", ")\n");
                vec![(file.clone(), from, to)]
            };
            problems.extend(refused(&dir, engine, wind, span, words));
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
    assert_none(&problems);
}

/// A sounding without wind columns and one without levels: the sounding file and one of its
/// lines, or (the problem being the whole file's) the case file's line of its `path`; a
/// missing sounding file: the case file's line of its `path` and the missing name.
#[test]
fn bad_soundings_are_refused_with_file_and_line() {
    let dir = folder("soundings");
    // Without DRCT and SKNT (characters 42..56 of every row of the fixed-width table).
    let no_wind: String = UWYO
        .lines()
        .map(|l| {
            let table_row = l.len() >= 56 && l.starts_with(' ') && !l.contains(':');
            if table_row {
                format!("{}{}", &l[..42], &l[56..])
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n");
    assert!(
        !no_wind.contains("DRCT") && no_wind.contains("THTA"),
        "{no_wind}"
    );
    // Without levels: the title, rules, column names, units and station information only.
    let no_levels: String = UWYO
        .lines()
        .filter(|l| {
            !l.starts_with(' ') || l.contains("PRES") || l.contains("hPa") || l.contains(':')
        })
        .collect::<Vec<_>>()
        .join("\n");
    assert!(
        !no_levels.contains("1014.0") && no_levels.contains("SKNT"),
        "{no_levels}"
    );
    for (name, text) in [("no_wind.txt", &no_wind), ("no_levels.txt", &no_levels)] {
        std::fs::write(dir.join(name), text).unwrap_or_else(|e| panic!("{e}"));
    }
    let mut problems = Vec::new();
    for engine in ENGINES {
        let file = format!("{}.ron", engine.0);
        for (name, text) in [("no_wind.txt", &no_wind), ("no_levels.txt", &no_levels)] {
            let n = text.lines().count();
            let wind = format!("Sounding(path: \"{name}\")");
            let places = |case_text: &str| {
                let (line, _) = line_span(case_text, "wind:", "path:");
                vec![(name.to_string(), 1, n), (file.clone(), line, line)]
            };
            problems.extend(refused(&dir, engine, &wind, places, &[name]));
        }
        // the error names `wind.path`: located at the `path:` line of the wind
        let path_line = |text: &str| {
            let (_, line) = line_span(text, "wind:", "path:");
            vec![(file.clone(), line, line)]
        };
        problems.extend(refused(
            &dir,
            engine,
            "Sounding(\n        path: \"missing_sounding.txt\",\n    )",
            path_line,
            &["missing_sounding.txt", "path"],
        ));
    }
    let _ = std::fs::remove_dir_all(&dir);
    assert_none(&problems);
}
