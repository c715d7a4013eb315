//! A rejected case file is reported first on one line `file:line:col: message` (unchanged),
//! then with miette's source snippet and a label under the offending value.

use std::process::Command;

mod common;
use common::{code, edl, examples};

#[test]
fn a_rejected_value_is_shown_in_its_line_with_a_label() {
    let dir = common::temp("edl-snippet", "mass");
    std::fs::create_dir_all(&dir).unwrap();
    let text = std::fs::read_to_string(examples().join("stratos3_alpha0.ron")).unwrap();
    assert!(text.contains("        mass_kg: 16.0,"));
    let case = dir.join("case.ron");
    std::fs::write(&case, &text).unwrap();
    let accepted = edl(&["check", case.to_str().unwrap()]);
    assert_eq!(
        code(&accepted),
        0,
        "{}",
        String::from_utf8_lossy(&accepted.stderr)
    );
    assert!(!String::from_utf8_lossy(&accepted.stderr).contains("╭─["));
    std::fs::write(&case, text.replacen("mass_kg: 16.0,", "mass_kg: -16.0,", 1)).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_edl"))
        .args(["check", case.to_str().unwrap()])
        .env("NO_COLOR", "1")
        .output()
        .unwrap();
    assert_eq!(code(&out), 2);
    let stderr = String::from_utf8_lossy(&out.stderr);
    let first = stderr.lines().next().unwrap_or_default();
    let place = format!("{}:36:9: field", case.display());
    assert!(first.contains(&place), "{stderr}");
    // The snippet: the file and place in the header, the offending line numbered, the label
    // under the value (`-16.0` starts at column 18), with the message.
    let lines: Vec<&str> = stderr.lines().collect();
    let header = format!("[{}:36:18]", case.display());
    assert!(lines.iter().any(|l| l.contains(&header)), "{stderr}");
    let numbered = lines
        .iter()
        .position(|l| l.contains("36 │         mass_kg: -16.0,"))
        .unwrap_or_else(|| panic!("no snippet line:\n{stderr}"));
    let marker = lines[numbered + 1];
    let key = lines[numbered].find("mass_kg").unwrap();
    let value = lines[numbered][..key].chars().count() + "mass_kg: ".len();
    let under: String = marker.chars().skip(value).take(5).collect();
    assert!(under == "──┬──", "{stderr}");
    assert!(
        lines[numbered + 1..]
            .iter()
            .any(|l| l.contains("╰──") && l.contains("field `body.mass_kg`")),
        "{stderr}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
