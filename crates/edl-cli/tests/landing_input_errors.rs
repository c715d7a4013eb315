//! `edl check` rejects bad `landing` options of a study (zones, probabilities, the map's
//! colour metric) with exit code 2, the file, line and column, the field, the value and the
//! allowed range, before any indexed run; `edl study` rejects them the same way.

mod common;

use common::{code, edl, examples, temp};

/// examples/stratos3_dispersion.ron with 4 runs, its base case by absolute path, edited by
/// `(from, to)` replacements, written into `dir`.
fn variant(dir: &std::path::Path, name: &str, edits: &[(&str, &str)]) -> std::path::PathBuf {
    let ex = examples().canonicalize().unwrap();
    let mut text = std::fs::read_to_string(ex.join("stratos3_dispersion.ron"))
        .unwrap()
        .replace("runs: 2000,", "runs: 4,")
        .replace(
            "base: File(\"stratos3_wind.ron\")",
            &format!("base: File(\"{}\")", ex.join("stratos3_wind.ron").display()),
        );
    for (from, to) in edits {
        assert!(text.contains(from), "{from}");
        text = text.replacen(from, to, 1);
    }
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn check_and_study_reject_bad_landing_options_with_their_place() {
    let dir = temp("edl-landing-errors", "check");
    std::fs::create_dir_all(&dir).unwrap();
    let ok = variant(&dir, "ok.ron", &[]);
    let o = edl(&["check", ok.to_str().unwrap()]);
    assert_eq!(code(&o), 0, "{}", String::from_utf8_lossy(&o.stderr));
    let cases: [(&str, &str, &str, &str); 5] = [
        (
            "radius_m: 5000.0",
            "radius_m: NaN",
            "landing.recovery_zone.shape.radius_m",
            "NaN must lie in [1, 2e7] m",
        ),
        (
            "[-6.57, 37.00]",
            "[-6.57, 97.00]",
            "landing.keep_out[0].shape.coordinates[0][5]",
            "latitude 97 must lie in [-89.9, 89.9] deg",
        ),
        (
            "[-7.45, 37.60], [-7.45, 37.17],",
            "[-7.45, 37.60],",
            "landing.keep_out[0].shape.coordinates[0]",
            "the ring is not closed",
        ),
        (
            "probabilities: [0.5, 0.95, 0.99]",
            "probabilities: [0.5, 0.0]",
            "landing.probabilities[1]",
            "0 must lie in [0.01, 0.9999]",
        ),
        (
            "color_by: Some(\"landing.drift_m\")",
            "color_by: Some(\"landing.drift\")",
            "landing.color_by",
            "unknown metric `landing.drift`",
        ),
    ];
    for (k, (from, to, field, message)) in cases.iter().enumerate() {
        let path = variant(&dir, &format!("bad{k}.ron"), &[(from, to)]);
        let text = std::fs::read_to_string(&path).unwrap();
        let line = text
            .lines()
            .position(|l| l.contains(to.split(',').next().unwrap()))
            .unwrap()
            + 1;
        for args in [
            vec!["check", path.to_str().unwrap()],
            vec![
                "study",
                path.to_str().unwrap(),
                "--out",
                dir.join("out").to_str().unwrap(),
            ],
        ] {
            let o = edl(&args);
            let err = String::from_utf8_lossy(&o.stderr).replace(['│', '\n'], " ");
            let err = err.split_whitespace().collect::<Vec<_>>().join(" ");
            assert_eq!(code(&o), 2, "{args:?}: {err}");
            assert!(err.contains(&format!("bad{k}.ron:")), "{err}");
            assert!(err.contains(&format!("`{field}`")), "{field}: {err}");
            assert!(err.contains(message), "{message}: {err}");
            // The error points at the line of the edited field (or, for a ring, at its zone).
            let at: usize = err
                .split(&format!("bad{k}.ron:"))
                .nth(1)
                .unwrap()
                .split(':')
                .next()
                .unwrap()
                .parse()
                .unwrap();
            assert!(
                at <= line && line - at <= 3,
                "line {at}, edit on line {line}: {err}"
            );
        }
        assert!(
            !dir.join("out").exists(),
            "nothing is written for a rejected study"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}
