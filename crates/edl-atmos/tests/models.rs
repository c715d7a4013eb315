//! Exponential and tabulated atmospheres, wind profiles, and the case-file model enum.

use std::path::Path;

use edl_atmos::{
    AtmosError, Atmosphere, AtmosphereModel, Exponential, OutOfRange, Tabulated, Us76, WindProfile,
};

fn rel(a: f64, b: f64) -> f64 {
    (a / b - 1.0).abs()
}

#[test]
fn exponential_atmosphere() {
    let e = Exponential::new(1.225, 7_200.0, 288.15);
    let s = e.state(7_200.0).expect("valid");
    assert!(rel(s.density_kg_m3, 1.225 / std::f64::consts::E) < 1e-14);
    // Ideal gas with M0: at ρ = 1.225 the pressure is US76's sea-level 101 325 Pa (to 1e-6).
    let s0 = e.state(0.0).expect("valid");
    assert!(rel(s0.pressure_pa, 101_325.0) < 1e-6, "{s0:?}");
    assert!((s0.speed_of_sound_m_s - 340.294).abs() < 1e-3);
    // The isothermal atmosphere is hydrostatic: H = R*T/(M0 g0) = 8434.5 m at 288.15 K.
    let iso = Exponential::isothermal(288.15);
    assert!(
        (iso.scale_height_m - 8_434.5).abs() < 0.1,
        "{}",
        iso.scale_height_m
    );
    assert!(matches!(
        e.state(f64::NAN),
        Err(AtmosError::NotFinite { .. })
    ));
    assert!(matches!(e.state(-1e7), Err(AtmosError::OutOfRange { .. })));
    let bad = Exponential::new(1.225, -1.0, 288.15);
    assert!(matches!(
        bad.validate(),
        Err(AtmosError::InvalidParameter {
            name: "scale_height_m",
            ..
        })
    ));
    assert!(bad.state(0.0).is_err());
}

const SOUNDING: &str = "\
# test sounding: US76 values at 0, 1, 2 km (refdata/us76/reference_table.csv)
altitude_km,temperature_K,pressure_Pa,comment
0,288.15,101325,ground
1,281.651022,89876.2852,
2,275.154089,79501.4246,top
";

#[test]
fn tabulated_from_pressure() {
    let t = Tabulated::from_csv_str(SOUNDING, "test.csv").expect("valid");
    assert_eq!(t.len(), 3);
    assert_eq!(t.altitude_range_m(), (0.0, 2_000.0));
    let s = t.state(1_000.0).expect("inside");
    assert_eq!(s.temperature_k, 281.651022);
    assert!(rel(s.pressure_pa, 89_876.285_2) < 1e-12);
    // ρ from the ideal-gas law with M0 reproduces US76 at the levels.
    let us = Us76::new().state(1_000.0).expect("in range");
    assert!(rel(s.density_kg_m3, us.density_kg_m3) < 1e-8);
    // Between levels: linear T, hydrostatic P — close to US76 (to 1e-5 at 1.5 km).
    let mid = t.state(1_500.0).expect("inside");
    let us_mid = Us76::new().state(1_500.0).expect("in range");
    assert!(
        rel(mid.pressure_pa, us_mid.pressure_pa) < 1e-5,
        "{mid:?} vs {us_mid:?}"
    );
    assert!(
        matches!(t.state(2_500.0), Err(AtmosError::OutsideTable { max_m, .. }) if max_m == 2_000.0)
    );
    let clamped = t.clone().with_policy(OutOfRange::Clamp);
    assert_eq!(clamped.state(2_500.0).ok(), clamped.state(2_000.0).ok());
    assert!(matches!(
        t.state(f64::NAN),
        Err(AtmosError::NotFinite { .. })
    ));
}

#[test]
fn tabulated_from_density_and_both() {
    let d = "altitude_m,temperature_K,density_kg_m3\n0,288.15,1.225\n1000,281.651022,1.11165899\n";
    let t = Tabulated::from_csv_str(d, "d.csv").expect("valid");
    assert!(rel(t.state(0.0).expect("inside").pressure_pa, 101_325.0) < 1e-6);
    let both = "altitude_m,temperature_K,pressure_Pa,density_kg_m3\n0,288.15,101325,1.225\n1000,281.651022,89876.2852,1.11165899\n";
    let t = Tabulated::from_csv_str(both, "both.csv").expect("valid");
    let s = t.state(0.0).expect("inside");
    assert!(rel(s.density_kg_m3, 1.225) < 1e-12);
    assert!(rel(s.molar_mass_kg_mol, 0.028_964_4) < 1e-5);
}

fn sounding_error(text: &str) -> (usize, String) {
    match Tabulated::from_csv_str(text, "bad.csv") {
        Err(AtmosError::InvalidSounding { path, line, reason }) => {
            assert_eq!(path, "bad.csv");
            (line, reason)
        }
        other => panic!("expected InvalidSounding, got {other:?}"),
    }
}

#[test]
fn tabulated_rejects_bad_files_with_line_numbers() {
    let (line, reason) =
        sounding_error("altitude_m,temperature_K,pressure_Pa\n0,288,1e5\n0,280,9e4\n");
    assert_eq!(line, 3, "{reason}");
    assert!(reason.contains("increase"), "{reason}");
    let (line, reason) =
        sounding_error("altitude_m,temperature_K,pressure_Pa\n0,288,1e5\n# c\n100,-3,9e4\n");
    assert_eq!(line, 4);
    assert!(reason.contains("temperature_K"), "{reason}");
    let (line, reason) = sounding_error("altitude_m,temperature_K,pressure_Pa\n0,288,abc\n");
    assert_eq!(line, 2);
    assert!(reason.contains("not a number"), "{reason}");
    let (line, _) = sounding_error("altitude_m,temperature_K,pressure_Pa\n0,288,NaN\n1,287,1e5\n");
    assert_eq!(line, 2);
    let (line, reason) = sounding_error("altitude_m,temperature_K\n0,288\n");
    assert_eq!(line, 1);
    assert!(reason.contains("pressure_Pa"), "{reason}");
    let (_, reason) = sounding_error("altitude_m,temperature_K,pressure_Pa\n0,288,1e5\n");
    assert!(reason.contains("at least 2"), "{reason}");
    let (line, _) = sounding_error("altitude_m,temperature_K,pressure_Pa\n0,288,1e5\n10,287\n");
    assert_eq!(line, 3);
    match Tabulated::from_csv_path("/nonexistent/sounding.csv") {
        Err(e @ AtmosError::Io { .. }) => {
            assert!(e.to_string().contains("/nonexistent/sounding.csv"))
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn wind_profiles() {
    let calm = WindProfile::None
        .load(None, &Default::default())
        .expect("valid");
    assert_eq!(calm.wind_ned(1e3), nalgebra::Vector3::zeros());
    let c = WindProfile::Constant {
        north_m_s: 3.0,
        east_m_s: -2.0,
    };
    let c = c.load(None, &Default::default()).expect("valid");
    assert_eq!(c.wind_ned(12_345.0), nalgebra::Vector3::new(3.0, -2.0, 0.0));
    let t = WindProfile::Table {
        altitude_m: vec![0.0, 1_000.0, 3_000.0],
        north_m_s: vec![0.0, 10.0, 20.0],
        east_m_s: vec![5.0, 5.0, -5.0],
        surface_layer: Default::default(),
    };
    let t = t.load(None, &Default::default()).expect("valid");
    assert_eq!(t.wind_ned(500.0), nalgebra::Vector3::new(5.0, 5.0, 0.0));
    assert_eq!(t.wind_ned(2_000.0), nalgebra::Vector3::new(15.0, 0.0, 0.0));
    assert_eq!(t.wind_ned(-100.0), nalgebra::Vector3::new(0.0, 5.0, 0.0));
    assert_eq!(t.wind_ned(1e6), nalgebra::Vector3::new(20.0, -5.0, 0.0));
    assert!(t.wind_ned(f64::NAN).iter().all(|v| v.is_finite()));
    let unsorted = WindProfile::Table {
        altitude_m: vec![0.0, 0.0],
        north_m_s: vec![1.0, 2.0],
        east_m_s: vec![0.0, 0.0],
        surface_layer: Default::default(),
    };
    assert!(matches!(
        unsorted.validate(),
        Err(AtmosError::InvalidWind { .. })
    ));
    let lengths = WindProfile::Table {
        altitude_m: vec![0.0, 1.0],
        north_m_s: vec![1.0],
        east_m_s: vec![0.0, 0.0],
        surface_layer: Default::default(),
    };
    assert!(lengths.validate().is_err());
    assert!(lengths.load(None, &Default::default()).is_err());
    assert!(
        WindProfile::Constant {
            north_m_s: f64::NAN,
            east_m_s: 0.0
        }
        .validate()
        .is_err()
    );
    let empty = WindProfile::Table {
        altitude_m: vec![],
        north_m_s: vec![],
        east_m_s: vec![],
        surface_layer: Default::default(),
    };
    assert!(empty.validate().is_err());
}

#[test]
fn case_file_syntax_ron_and_json() {
    let w: WindProfile = ron::from_str("Constant(north_m_s: 3.0, east_m_s: -2.0)").expect("ron");
    assert_eq!(
        w,
        WindProfile::Constant {
            north_m_s: 3.0,
            east_m_s: -2.0
        }
    );
    let w: WindProfile = ron::from_str(
        "Table(altitude_m: [0.0, 1000.0], north_m_s: [2.0, 8.0], east_m_s: [0.0, 1.5])",
    )
    .expect("ron");
    w.validate().expect("valid");
    assert!(ron::from_str::<WindProfile>("Constant(north_m_s: 3.0, east: 1.0)").is_err());
    let m: AtmosphereModel = ron::from_str("Us76").expect("ron");
    assert_eq!(m, AtmosphereModel::Us76);
    let m: AtmosphereModel = ron::from_str(
        "Exponential((surface_density_kg_m3: 1.225, scale_height_m: 7200.0, temperature_k: 288.15))",
    )
    .expect("ron");
    assert_eq!(
        m,
        AtmosphereModel::Exponential(Exponential::new(1.225, 7_200.0, 288.15))
    );
    let m: AtmosphereModel = ron::from_str(r#"Table(path: "sounding.csv")"#).expect("ron");
    assert_eq!(
        m,
        AtmosphereModel::Table {
            path: "sounding.csv".into()
        }
    );
    for model in [
        AtmosphereModel::Us76,
        AtmosphereModel::Exponential(Exponential::new(1.2, 7_000.0, 250.0)),
        AtmosphereModel::Table {
            path: "a.csv".into(),
        },
    ] {
        let value = serde_json::to_value(&model).expect("json");
        let back: AtmosphereModel = serde_json::from_value(value).expect("json");
        assert_eq!(back, model);
    }
    let wind = WindProfile::Table {
        altitude_m: vec![0.0],
        north_m_s: vec![1.0],
        east_m_s: vec![2.0],
        surface_layer: Default::default(),
    };
    let back: WindProfile =
        serde_json::from_value(serde_json::to_value(&wind).expect("json")).expect("json");
    assert_eq!(back, wind);
}

#[test]
fn atmosphere_model_loads_and_evaluates() {
    let dir = std::env::temp_dir().join(format!("edl-atmos-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    std::fs::write(dir.join("s.csv"), SOUNDING).expect("write");
    let model = AtmosphereModel::Table {
        path: "s.csv".into(),
    };
    model.validate_in(Some(&dir)).expect("valid");
    let loaded = model.load(Some(&dir)).expect("loads");
    let s = loaded.state(1_000.0).expect("inside");
    assert_eq!(s.temperature_k, 281.651022);
    // An absolute path ignores the base folder.
    let absolute = AtmosphereModel::Table {
        path: dir.join("s.csv").display().to_string(),
    };
    let loaded = absolute
        .load(Some(Path::new("/nonexistent")))
        .expect("loads");
    assert_eq!(loaded.state(1_000.0).ok(), Some(s));
    let missing = AtmosphereModel::Table {
        path: "missing.csv".into(),
    };
    assert!(matches!(
        missing.validate_in(Some(&dir)),
        Err(AtmosError::Io { .. })
    ));
    assert_eq!(
        AtmosphereModel::Us76
            .load(None)
            .expect("us76")
            .state(11_000.0)
            .ok(),
        Us76::new().state(11_000.0).ok()
    );
    let bad = AtmosphereModel::Exponential(Exponential::new(0.0, 7_000.0, 250.0));
    assert!(bad.validate().is_err());
    // A uniform atmosphere: the given density and speed of sound; T from a² = γ R T (dry air).
    let uniform = AtmosphereModel::Constant {
        density_kg_m3: 1.2,
        speed_of_sound_m_s: 340.294,
    };
    let u = uniform
        .load(None)
        .expect("valid")
        .state(-3e4)
        .expect("any altitude");
    assert_eq!((u.density_kg_m3, u.speed_of_sound_m_s), (1.2, 340.294));
    // US76 sea level: a = 340.294 m/s at T = 288.15 K (Table I).
    assert!(
        (u.temperature_k - 288.15).abs() < 1e-3,
        "{}",
        u.temperature_k
    );
    let negative = AtmosphereModel::Constant {
        density_kg_m3: -1.0,
        speed_of_sound_m_s: 340.0,
    };
    assert!(matches!(
        negative.validate(),
        Err(AtmosError::InvalidParameter {
            name: "density_kg_m3",
            ..
        })
    ));
    let _ = std::fs::remove_dir_all(&dir);
}
