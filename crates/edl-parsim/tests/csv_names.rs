//! A stage name with a comma and quotes names a trajectory column and fills the `stage` column
//! of the events: both CSV files quote it (RFC 4180, the csv crate) and read back with the csv
//! crate to the same name and the same numbers.
//!
//! The case: 4 kg on a flat Earth (g = 9.80665 m/s²) in uniform air (ρ = 1.225 kg/m³), a canopy
//! of C_D·S = 0.8 × 1.5 m² open from release, body drag 0.5 on the 0.15 m disc. After the start
//! transient the descent is steady: drag = m g, shared by the canopy and the body in proportion
//! to their C_D·S, so the canopy's force column ends at m g · 1.2 / (1.2 + 0.5 π 0.075²).

use edl_parsim::{ParSimCase, run};

const STAGE: &str = "drogue, \"fast\"";

const CASE: &str = r#"ParSimCase(
    earth: (model: Flat, flat_g_m_s2: 9.80665),
    atmosphere: Constant(density_kg_m3: 1.225, speed_of_sound_m_s: 340.294),
    initial: (altitude_m: 1500.0, speed_m_s: 0.0, flight_path_angle_deg: -90.0),
    body: (mass_kg: 4.0, diameter_m: 0.15, nose_radius_m: 0.05, drag: Constant(cd: 0.5)),
    stages: [(name: "drogue, \"fast\"", area_m2: 1.5, cd0: 0.8,
              trigger: TimeAfterRelease(time_s: 0.0), inflation: Instant)],
    integration: (rtol: 1e-12, atol: 1e-10, output_step_s: 0.5),
)"#;

#[test]
fn a_stage_name_with_a_comma_and_quotes_reads_back_with_the_csv_crate() {
    let case = ParSimCase::from_ron_str(CASE, "csv_names.ron").unwrap_or_else(|e| panic!("{e}"));
    let out = run(&case).unwrap_or_else(|e| panic!("{e}"));
    let column = format!("force_{STAGE}_N");

    let mut buf = Vec::new();
    out.write_trajectory_csv(&mut buf).unwrap();
    let mut reader = csv::Reader::from_reader(buf.as_slice());
    let header: Vec<String> = reader
        .headers()
        .unwrap()
        .iter()
        .map(str::to_string)
        .collect();
    assert_eq!(header, out.trajectory_columns());
    let k = header.iter().position(|c| *c == column).unwrap();
    assert_eq!(k, 11, "the stage's force follows body_drag_N");
    let rows: Vec<csv::StringRecord> = reader.records().map(Result::unwrap).collect();
    assert_eq!(rows.len(), out.len());
    let from_csv: Vec<f64> = rows.iter().map(|r| r[k].parse().unwrap()).collect();
    // Display notation reads back to the same f64, bit for bit.
    assert_eq!(from_csv, out.series(&column).unwrap());

    let weight_n = 4.0 * 9.80665;
    let canopy_cds = 0.8 * 1.5;
    let body_cds = 0.5 * std::f64::consts::PI * 0.075 * 0.075;
    let steady = weight_n * canopy_cds / (canopy_cds + body_cds);
    let last = *from_csv.last().unwrap();
    assert!(
        (last - steady).abs() < 1e-6 * steady,
        "canopy force at landing {last} N, steady descent {steady} N"
    );

    let mut buf = Vec::new();
    out.write_events_csv(&mut buf).unwrap();
    let mut reader = csv::Reader::from_reader(buf.as_slice());
    assert_eq!(&reader.headers().unwrap()[1], "stage");
    let events: Vec<csv::StringRecord> = reader.records().map(Result::unwrap).collect();
    assert_eq!(events.len(), out.events().len());
    for (record, event) in events.iter().zip(out.events()) {
        assert_eq!(&record[0], event.kind);
        assert_eq!(&record[1], event.stage);
        assert_eq!(record[2].parse::<f64>().unwrap(), event.time_s);
    }
    assert!(
        events.iter().any(|r| &r[1] == STAGE),
        "no event names the stage"
    );
}
