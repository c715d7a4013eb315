//! The CSV sounding format: both wind spellings, optional thermodynamics, missing cells,
//! comments, and errors with line numbers.

use edl_atmos::{AtmosError, Sounding, SoundingFormat};

fn parse(text: &str) -> Result<Sounding, AtmosError> {
    Sounding::from_str_as(text, "s.csv", SoundingFormat::Auto)
}

fn error(text: &str) -> (usize, String) {
    match parse(text) {
        Err(AtmosError::InvalidSounding { line, reason, .. }) => (line, reason),
        other => panic!("expected InvalidSounding, got {other:?}"),
    }
}

#[test]
fn speed_and_direction_rows_with_missing_cells() {
    let text = "# comment\n\
                Altitude_m, speed_m_s, from_deg, temperature_K, pressure_Pa\n\
                0, 10, 270, 288.15, 101325\n\
                # a level without wind\n\
                500, , , 284.9, 95461\n\
                1000, 4, 90, ,\n";
    let s = parse(text).unwrap_or_else(|e| panic!("{e}"));
    // line 3: 10 m/s from 270° → (0, +10); line 6: 4 m/s from 90° → (0, −4)
    let w = s.wind_levels();
    assert_eq!(w.len(), 2);
    assert_eq!((w[0].altitude_m, w[0].line), (0.0, 3));
    assert!(w[0].north_m_s.abs() < 1e-12 && (w[0].east_m_s - 10.0).abs() < 1e-12);
    assert_eq!((w[1].altitude_m, w[1].line), (1000.0, 6));
    assert!(w[1].north_m_s.abs() < 1e-12 && (w[1].east_m_s + 4.0).abs() < 1e-12);
    // thermodynamics on lines 3 and 5; altitudes are geometric, no conversion
    let t = s.thermo_levels();
    assert_eq!(t.len(), 2);
    assert_eq!(
        (
            t[1].altitude_m,
            t[1].temperature_k,
            t[1].pressure_pa,
            t[1].line
        ),
        (500.0, 284.9, 95461.0, 5)
    );
}

#[test]
fn component_columns() {
    let s = parse("altitude_m,north_m_s,east_m_s\n0,-1.5,2\n300,0,-3\n")
        .unwrap_or_else(|e| panic!("{e}"));
    let w = s.wind_levels();
    assert_eq!((w[0].north_m_s, w[0].east_m_s), (-1.5, 2.0));
    assert_eq!((w[1].north_m_s, w[1].east_m_s), (0.0, -3.0));
    assert!(s.thermo_levels().is_empty());
}

#[test]
fn errors_name_the_line() {
    let (line, reason) = error("altitude_m,speed_m_s,from_deg\n0,1,0\n100,x,0\n");
    assert_eq!(line, 3);
    assert!(
        reason.contains("speed_m_s") && reason.contains("\"x\""),
        "{reason}"
    );
    let (line, reason) = error("altitude_m,speed_m_s,from_deg\n0,1,360\n");
    assert_eq!(line, 2);
    assert!(
        reason.contains("from_deg") && reason.contains("[0, 360) deg"),
        "{reason}"
    );
    let (line, reason) = error("altitude_m,speed_m_s,from_deg\n0,-1,0\n");
    assert_eq!(line, 2);
    assert!(
        reason.contains("speed_m_s") && reason.contains("[0, 1000] m/s"),
        "{reason}"
    );
    let (line, reason) = error("altitude_m,north_m_s,east_m_s\n0,1,0\n\n# c\n0,2,0\n");
    assert_eq!(line, 5);
    assert!(reason.contains("increase strictly"), "{reason}");
    let (line, reason) = error("altitude_m,north_m_s,east_m_s\n,1,0\n");
    assert_eq!(line, 2);
    assert!(reason.contains("altitude_m is missing"), "{reason}");
    // header problems are reported on the header's line
    let (line, reason) = error("# c\nheight,speed_m_s,from_deg\n0,1,0\n");
    assert_eq!(line, 2);
    assert!(reason.contains("altitude_m"), "{reason}");
    let (line, reason) = error("altitude_m,speed_m_s\n0,1\n");
    assert_eq!(line, 1);
    assert!(reason.contains("from_deg"), "{reason}");
    let (line, reason) = error("altitude_m,speed_m_s,from_deg,north_m_s,east_m_s\n0,1,0,1,0\n");
    assert_eq!(line, 1);
    assert!(reason.contains("not both"), "{reason}");
    let (line, reason) = error("altitude_m,humidity\n0,50\n");
    assert_eq!(line, 1);
    assert!(reason.contains("neither wind columns"), "{reason}");
    // no levels, no header
    let (line, reason) = error("altitude_m,speed_m_s,from_deg\n");
    assert_eq!(line, 0);
    assert!(reason.contains("no levels"), "{reason}");
    let (line, _) = error("# only comments\n");
    assert_eq!(line, 0);
}

#[test]
fn the_format_is_chosen_by_name_then_content() {
    let uwyo = "   PRES   HGHT   TEMP\n    hPa     m      C\n---------------------\n 1000.0    100   15.0\n  900.0    990    9.0\n";
    // a .txt with the UWyo header is UWyo
    assert!(Sounding::from_str_as(uwyo, "x.txt", SoundingFormat::Auto).is_ok());
    // the same text named .csv is read as CSV (and fails: no altitude_m column)
    assert!(Sounding::from_str_as(uwyo, "x.CSV", SoundingFormat::Auto).is_err());
    // a forced format wins over the name
    assert!(Sounding::from_str_as(uwyo, "x.csv", SoundingFormat::Uwyo).is_ok());
}
