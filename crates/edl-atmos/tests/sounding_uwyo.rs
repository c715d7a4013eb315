//! The University of Wyoming TEXT:LIST reader: values converted to SI against rows converted by
//! hand, missing values, the station block, and errors with their line numbers.

use edl_atmos::sounding::uwyo::geopotential_to_geometric_m;
use edl_atmos::{AtmosError, Sounding, SoundingFormat};

/// One table row in the fixed-width layout: each value right-aligned in 7 characters, `None`
/// a blank column.
fn row(values: [Option<&str>; 11]) -> String {
    values
        .iter()
        .map(|v| format!("{:>7}", v.unwrap_or("")))
        .collect()
}

const DASHES: &str =
    "-----------------------------------------------------------------------------";
const HEADER: &str =
    "   PRES   HGHT   TEMP   DWPT   RELH   MIXR   DRCT   SKNT   THTA   THTE   THTV";
const UNITS: &str = "    hPa     m      C      C      %    g/kg    deg   knot     K      K      K ";

/// A listing with the HTML framing of the web page (lines 1-6), the table (rows from line 7)
/// and the station block.
fn listing(rows: &[String]) -> String {
    let mut lines = vec![
        "<HTML>".to_string(),
        "<H2>99999 TST Test Station Observations at 00Z 01 Jan 2000</H2>".to_string(),
        "<PRE>".to_string(),
        DASHES.to_string(),
        HEADER.to_string(),
        UNITS.to_string(),
        DASHES.to_string(),
    ];
    lines.extend(rows.iter().cloned());
    lines.push("</PRE><H3>Station information and sounding indices</H3><PRE>".to_string());
    for (k, v) in [
        ("Station identifier", "TST"),
        ("Station number", "99999"),
        ("Observation time", "000101/0000"),
        ("Station latitude", "37.10"),
        ("Station longitude", "-6.73"),
        ("Station elevation", "20.0"),
        ("Showalter index", "3.72"),
    ] {
        lines.push(format!("{k:>43}: {v}"));
    }
    lines.push("</PRE>".to_string());
    lines.join("\n") + "\n"
}

fn s(v: &str) -> Option<&str> {
    Some(v)
}

/// The test sounding; its rows are lines 8 to 13 of the file.
fn test_rows() -> Vec<String> {
    vec![
        // line 8: a mandatory level below the station: pressure and height only
        row([
            s("1000.0"),
            s("20"),
            None,
            None,
            None,
            None,
            None,
            None,
            None,
            None,
            None,
        ]),
        // line 9: every column
        row([
            s("990.0"),
            s("105"),
            s("15.0"),
            s("10.0"),
            s("72"),
            s("7.70"),
            s("270"),
            s("25"),
            s("287.1"),
            s("309.0"),
            s("288.5"),
        ]),
        // line 10: the wind from 360 (north)
        row([
            s("925.0"),
            s("779"),
            s("11.0"),
            s("5.0"),
            s("66"),
            s("5.89"),
            s("360"),
            s("10"),
            s("291.0"),
            s("308.6"),
            s("292.1"),
        ]),
        // line 11: no humidity (blank DWPT, RELH, MIXR, THTE, THTV)
        row([
            s("850.0"),
            s("1500"),
            s("6.0"),
            None,
            None,
            None,
            s("45"),
            s("40"),
            s("294.5"),
            None,
            None,
        ]),
        // line 12: wind, no temperature
        row([
            s("800.0"),
            s("2000"),
            None,
            None,
            None,
            None,
            s("180"),
            s("50"),
            None,
            None,
            None,
        ]),
        // line 13: temperature, no wind
        row([
            s("700.0"),
            s("3000"),
            s("-5.0"),
            None,
            None,
            None,
            None,
            None,
            s("298.0"),
            None,
            None,
        ]),
    ]
}

fn parse(text: &str) -> Result<Sounding, AtmosError> {
    Sounding::from_str_as(text, "test.txt", SoundingFormat::Auto)
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol
}

#[test]
fn values_converted_to_si_match_the_hand_conversion() {
    let sounding = parse(&listing(&test_rows())).unwrap_or_else(|e| panic!("{e}"));
    // Geopotential H → geometric z = R_E·H/(R_E − H), R_E = 6 356 766 m:
    //   105 m → 105 + 105²/6 356 661 = 105.001734 m; 779 m → 779.095475 m;
    //   1500 m → 1500.354037 m; 2000 m → 2000.629449 m; 3000 m → 3001.416483 m.
    // Knots: 1 kn = 1852/3600 m/s = 0.514444 m/s.
    //   line 9:  25 kn from 270° → speed 12.861111 m/s, (n, e) = −12.861·(cos 270°, sin 270°)
    //            = (0, +12.861111) m/s (a westerly blows towards the east);
    //   line 10: 10 kn from 360° (= north) → (−5.144444, 0) m/s;
    //   line 11: 40 kn from 45° → 20.577778 m/s, (n, e) = −20.5778·(√½, √½) = (−14.550686, −14.550686);
    //   line 12: 50 kn from 180° → 25.722222 m/s towards the north: (+25.722222, 0).
    let w = sounding.wind_levels();
    let expected_wind = [
        (105.001_734_401_126_6, 0.0, 12.861_111_111_111_11, 9),
        (779.095_475_494_207_2, -5.144_444_444_444_445, 0.0, 10),
        (
            1_500.354_037_108_753_6,
            -14.550_686_208_416_51,
            -14.550_686_208_416_51,
            11,
        ),
        (2_000.629_448_826_282_4, 25.722_222_222_222_22, 0.0, 12),
    ];
    assert_eq!(w.len(), expected_wind.len(), "{w:?}");
    for (level, (z, n, e, line)) in w.iter().zip(expected_wind) {
        assert!(close(level.altitude_m, z, 1e-9), "{level:?}");
        assert!(close(level.north_m_s, n, 1e-12), "{level:?}");
        assert!(close(level.east_m_s, e, 1e-12), "{level:?}");
        assert_eq!(level.line, line);
    }
    // Thermodynamics: °C + 273.15 → K, hPa × 100 → Pa, g/kg × 1e-3 → kg/kg.
    //   line 9: 15.0 °C → 288.15 K, 990.0 hPa → 99 000 Pa, 7.70 g/kg → 0.00770;
    //   line 10: 11.0 °C → 284.15 K, 92 500 Pa, 0.00589; line 11: 279.15 K, 85 000 Pa, none;
    //   line 13: −5.0 °C → 268.15 K, 70 000 Pa.
    let t = sounding.thermo_levels();
    let expected_thermo = [
        (105.001_734_401_126_6, 288.15, 99_000.0, Some(0.0077), 9),
        (779.095_475_494_207_2, 284.15, 92_500.0, Some(0.00589), 10),
        (1_500.354_037_108_753_6, 279.15, 85_000.0, None, 11),
        (3_001.416_482_759_988_4, 268.15, 70_000.0, None, 13),
    ];
    assert_eq!(t.len(), expected_thermo.len(), "{t:?}");
    for (level, (z, temp, p, r, line)) in t.iter().zip(expected_thermo) {
        assert!(close(level.altitude_m, z, 1e-9), "{level:?}");
        assert!(close(level.temperature_k, temp, 1e-9), "{level:?}");
        assert!(close(level.pressure_pa, p, 1e-9), "{level:?}");
        match (level.mixing_ratio_kg_kg, r) {
            (Some(a), Some(b)) => assert!(close(a, b, 1e-12), "{level:?}"),
            (None, None) => {}
            other => panic!("mixing ratio {other:?}"),
        }
        assert_eq!(level.line, line);
    }
    // The station block and the title.
    let st = sounding.station();
    assert_eq!(
        st.title.as_deref(),
        Some("99999 TST Test Station Observations at 00Z 01 Jan 2000")
    );
    assert_eq!(st.identifier.as_deref(), Some("TST"));
    assert_eq!(st.number.as_deref(), Some("99999"));
    assert_eq!(st.observation_time.as_deref(), Some("000101/0000"));
    assert_eq!(st.latitude_deg, Some(37.10));
    assert_eq!(st.longitude_deg, Some(-6.73));
    assert_eq!(st.elevation_m, Some(20.0));
}

#[test]
fn geopotential_to_geometric_inverts_us76_equation_18() {
    // US76 eq. 18: H = r0·z/(r0 + z); the inverse applied to it returns z.
    let r0 = 6_356_766.0;
    for z in [0.0, 105.0, 11_019.0, 32_162.0, 86_000.0] {
        let h = r0 * z / (r0 + z);
        assert!(
            close(geopotential_to_geometric_m(h), z, 1e-8 * z.max(1.0)),
            "{z}"
        );
    }
}

#[test]
fn a_file_without_the_html_framing_or_station_block_is_read() {
    let text = [DASHES, HEADER, UNITS, DASHES]
        .iter()
        .map(|s| s.to_string())
        .chain(test_rows())
        .collect::<Vec<_>>()
        .join("\n");
    let sounding = parse(&text).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(sounding.wind_levels().len(), 4);
    assert_eq!(sounding.thermo_levels().len(), 4);
    // the first wind row is now line 6
    assert_eq!(sounding.wind_levels()[0].line, 6);
    assert_eq!(sounding.station().number, None);
}

fn error_line(text: &str) -> (usize, String) {
    match parse(text) {
        Err(AtmosError::InvalidSounding { line, reason, .. }) => (line, reason),
        other => panic!("expected an InvalidSounding error, got {other:?}"),
    }
}

#[test]
fn a_malformed_row_is_reported_with_its_line_number() {
    // line 10 of the file holds a direction "27O" (letter O)
    let mut rows = test_rows();
    rows[2] = rows[2].replacen("    360", "    27O", 1);
    let (line, reason) = error_line(&listing(&rows));
    assert_eq!(line, 10, "{reason}");
    assert!(
        reason.contains("DRCT") && reason.contains("27O"),
        "{reason}"
    );

    // a speed out of range on line 11
    let mut rows = test_rows();
    rows[3] = rows[3].replacen("     40", "    -40", 1);
    let (line, reason) = error_line(&listing(&rows));
    assert_eq!(line, 11, "{reason}");
    assert!(
        reason.contains("SKNT") && reason.contains("[0, 1000]"),
        "{reason}"
    );

    // a direction above 360 on line 9
    let mut rows = test_rows();
    rows[1] = rows[1].replacen("    270", "    370", 1);
    let (line, reason) = error_line(&listing(&rows));
    assert_eq!(line, 9, "{reason}");
    assert!(
        reason.contains("DRCT") && reason.contains("370"),
        "{reason}"
    );

    // a height not above the previous row's on line 12
    let mut rows = test_rows();
    rows[4] = rows[4].replacen("   2000", "   1400", 1);
    let (line, reason) = error_line(&listing(&rows));
    assert_eq!(line, 12, "{reason}");
    assert!(reason.contains("HGHT"), "{reason}");

    // text beyond the last column on line 13
    let mut rows = test_rows();
    rows[5].push_str("  99.9");
    let (line, reason) = error_line(&listing(&rows));
    assert_eq!(line, 13, "{reason}");
    assert!(reason.contains("beyond"), "{reason}");

    // a bad station latitude in the station block: rows on lines 8-13, the </PRE> line 14,
    // identifier 15, number 16, time 17, latitude 18

    let text = listing(&test_rows()).replace("latitude: 37.10", "latitude: north");
    let (line, reason) = error_line(&text);
    assert_eq!(line, 18, "{reason}");
    assert!(reason.contains("Station latitude"), "{reason}");

    // a station number that is not digits (a number written as -inf) on line 16
    let text = listing(&test_rows()).replace("number: 99999", "number: -inf");
    let (line, reason) = error_line(&text);
    assert_eq!(line, 16, "{reason}");
    assert!(
        reason.contains("Station number") && reason.contains("-inf"),
        "{reason}"
    );

    // an observation time that is not yymmdd/hhmm on line 17: a mutated number, a month 13
    for bad in ["inf/0000", "001301/0000", "000101/2400"] {
        let text = listing(&test_rows()).replace("time: 000101/0000", &format!("time: {bad}"));
        let (line, reason) = error_line(&text);
        assert_eq!(line, 17, "{reason}");
        assert!(reason.contains("Observation time"), "{reason}");
    }
}

#[test]
fn a_sounding_without_wind_columns_gives_no_wind() {
    // only PRES HGHT TEMP: the header's columns are those of the file
    let text = [
        "   PRES   HGHT   TEMP".to_string(),
        "    hPa     m      C".to_string(),
        DASHES.to_string(),
        " 1000.0    100   15.0".to_string(),
        "  900.0    990    9.0".to_string(),
    ]
    .join("\n");
    let sounding = parse(&text).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(sounding.thermo_levels().len(), 2);
    assert!(sounding.wind_levels().is_empty());
    match sounding.require_wind() {
        Err(AtmosError::InvalidSounding {
            line: 0, reason, ..
        }) => {
            assert!(reason.contains("no wind"), "{reason}")
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn a_sounding_without_levels_or_header_is_rejected() {
    // the header and nothing below
    let (line, reason) = error_line(&listing(&[]));
    assert_eq!(line, 0);
    assert!(reason.contains("no levels"), "{reason}");
    // rows with pressure and height only are no levels either
    let rows = vec![row([
        s("1000.0"),
        s("20"),
        None,
        None,
        None,
        None,
        None,
        None,
        None,
        None,
        None,
    ])];
    let (line, reason) = error_line(&listing(&rows));
    assert_eq!(line, 0);
    assert!(reason.contains("no levels"), "{reason}");
    // not a listing at all (forced format: no header)
    match Sounding::from_str_as("hello\nworld\n", "x.txt", SoundingFormat::Uwyo) {
        Err(AtmosError::InvalidSounding {
            line: 0, reason, ..
        }) => {
            assert!(reason.contains("PRES HGHT"), "{reason}")
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn one_sounding_per_file() {
    let one = listing(&test_rows());
    let two = format!("{one}{one}");
    let (line, reason) = error_line(&two);
    // the second file starts after the first's lines; its header is its 5th line
    assert_eq!(line, one.lines().count() + 5, "{reason}");
    assert!(reason.contains("second sounding"), "{reason}");
}

#[test]
fn a_missing_file_is_an_io_error_with_the_path() {
    match Sounding::from_path("/nonexistent/dir/sounding.txt", SoundingFormat::Auto) {
        Err(AtmosError::Io { path, .. }) => assert_eq!(path, "/nonexistent/dir/sounding.txt"),
        other => panic!("{other:?}"),
    }
}

#[test]
fn the_example_soundings_parse() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/soundings");
    for name in [
        "el_arenosillo.txt",
        "el_arenosillo_winter.txt",
        "el_arenosillo_autumn.txt",
    ] {
        let s = Sounding::from_path(dir.join(name), SoundingFormat::Auto)
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(s.station().latitude_deg, Some(37.10), "{name}");
        assert_eq!(s.station().longitude_deg, Some(-6.73), "{name}");
        // 36 levels, 3 of them without wind; all with temperature and pressure
        assert_eq!(s.thermo_levels().len(), 36, "{name}");
        assert_eq!(s.wind_levels().len(), 33, "{name}");
        assert_eq!(s.thermo_levels()[0].altitude_m, 0.0, "{name}");
        // the top: 32 000 geopotential metres = 32 161.9 m geometric
        let top = s.thermo_levels()[35].altitude_m;
        assert!(close(top, 32_161.9, 0.1), "{name}: {top}");
    }
}
