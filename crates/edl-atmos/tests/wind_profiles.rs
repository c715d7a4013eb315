//! Wind profiles: the meteorological spellings, interpolation of components, the perturbation,
//! validation errors naming the field, soundings read relative to the case folder, serde.

use edl_atmos::wind::{SurfaceLayer, WindPerturbation, WindProfile};
use edl_atmos::{AtmosError, SoundingFiles, SoundingFormat};

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol
}

fn load(p: &WindProfile) -> edl_atmos::LoadedWind {
    p.load(None, &WindPerturbation::default())
        .unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn constant_from_is_minus_speed_times_the_from_direction() {
    // 10 m/s from 270° (a westerly) blows towards the east: (0, +10).
    let w = load(&WindProfile::ConstantFrom {
        speed_m_s: 10.0,
        from_deg: 270.0,
    })
    .wind_ned(5000.0);
    assert!(
        close(w.x, 0.0, 1e-12) && close(w.y, 10.0, 1e-12) && w.z == 0.0,
        "{w}"
    );
    // 4 m/s from 30°: (n, e) = −4·(cos 30°, sin 30°) = (−3.464102, −2).
    let w = load(&WindProfile::ConstantFrom {
        speed_m_s: 4.0,
        from_deg: 30.0,
    })
    .wind_ned(0.0);
    assert!(close(w.x, -3.464_101_615_137_754, 1e-12), "{w}");
    assert!(close(w.y, -2.0, 1e-12), "{w}");
}

#[test]
fn a_wind_turning_through_north_interpolates_components_the_short_way() {
    // From 350° at 0 m and from 10° at 1000 m, both 10 m/s. Mean of the components at 500 m:
    //   north = −10·(cos 350° + cos 10°)/2 = −10·cos 10° = −9.848078,
    //   east  = −10·(sin 350° + sin 10°)/2 = 0:
    // from 0° (north) at speed cos 10°·10 = 9.848078 m/s (interpolating the angle would have
    // given from 180°).
    let p = WindProfile::TableFrom {
        altitude_m: vec![0.0, 1000.0],
        speed_m_s: vec![10.0, 10.0],
        from_deg: vec![350.0, 10.0],
        surface_layer: SurfaceLayer::None,
    };
    let w = load(&p).wind_ned(500.0);
    assert!(close(w.x, -9.848_077_530_122_08, 1e-12), "{w}");
    assert!(close(w.y, 0.0, 1e-12), "{w}");
    // a quarter of the way: components linear in altitude
    let w = load(&p).wind_ned(250.0);
    let (s350, c350) = 350f64.to_radians().sin_cos();
    let (s10, c10) = 10f64.to_radians().sin_cos();
    assert!(close(w.x, -10.0 * (0.75 * c350 + 0.25 * c10), 1e-12), "{w}");
    assert!(close(w.y, -10.0 * (0.75 * s350 + 0.25 * s10), 1e-12), "{w}");
    // outside the table the end levels are held
    let low = load(&p).wind_ned(-100.0);
    assert!(close(low.x, -10.0 * c350, 1e-12) && close(low.y, -10.0 * s350, 1e-12));
    let high = load(&p).wind_ned(1e5);
    assert!(close(high.x, -10.0 * c10, 1e-12) && close(high.y, -10.0 * s10, 1e-12));
}

#[test]
fn table_from_equals_the_table_of_its_components() {
    let from = WindProfile::TableFrom {
        altitude_m: vec![0.0, 2000.0, 9000.0],
        speed_m_s: vec![3.0, 12.0, 40.0],
        from_deg: vec![200.0, 250.0, 280.0],
        surface_layer: SurfaceLayer::None,
    };
    let comp = |s: f64, f: f64| {
        let (sn, cs) = f64::to_radians(f).sin_cos();
        (-s * cs, -s * sn)
    };
    let levels = [comp(3.0, 200.0), comp(12.0, 250.0), comp(40.0, 280.0)];
    let table = WindProfile::Table {
        altitude_m: vec![0.0, 2000.0, 9000.0],
        north_m_s: levels.iter().map(|l| l.0).collect(),
        east_m_s: levels.iter().map(|l| l.1).collect(),
        surface_layer: SurfaceLayer::None,
    };
    let (a, b) = (load(&from), load(&table));
    for h in [-50.0, 0.0, 700.0, 2000.0, 5555.0, 9000.0, 12_000.0] {
        assert!((a.wind_ned(h) - b.wind_ned(h)).norm() < 1e-12, "{h}");
    }
}

#[test]
fn the_perturbation_scales_and_rotates_every_level() {
    // 10 m/s from 270° (towards the east), rotated by +90° clockwise and scaled by 1.5:
    // from 0°, towards the south: (−15, 0).
    let p = WindProfile::ConstantFrom {
        speed_m_s: 10.0,
        from_deg: 270.0,
    };
    let perturbation = WindPerturbation {
        speed_factor: 1.5,
        rotation_deg: 90.0,
    };
    let w = p
        .load(None, &perturbation)
        .unwrap_or_else(|e| panic!("{e}"))
        .wind_ned(0.0);
    assert!(close(w.x, -15.0, 1e-12) && close(w.y, 0.0, 1e-12), "{w}");
    // on a table: every level rotated by −30° (anticlockwise) and halved; the interpolation
    // commutes with it
    let t = WindProfile::Table {
        altitude_m: vec![0.0, 1000.0],
        north_m_s: vec![4.0, 0.0],
        east_m_s: vec![0.0, 8.0],
        surface_layer: SurfaceLayer::None,
    };
    let perturbation = WindPerturbation {
        speed_factor: 0.5,
        rotation_deg: -30.0,
    };
    let loaded = t
        .load(None, &perturbation)
        .unwrap_or_else(|e| panic!("{e}"));
    // at 500 m the unperturbed wind is (2, 4); rotated by −30°: north' = c·2 − s·4,
    // east' = s·2 + c·4 with c = cos(−30°) = 0.866025, s = −0.5, then halved:
    // (0.5·(1.732051 + 2), 0.5·(−1 + 3.464102)) = (1.866025, 1.232051)
    let w = loaded.wind_ned(500.0);
    assert!(close(w.x, 1.866_025_403_784_438_6, 1e-12), "{w}");
    assert!(close(w.y, 1.232_050_807_568_877_2, 1e-12), "{w}");
    // the speed is halved at every altitude
    let unperturbed = load(&t);
    for h in [0.0, 250.0, 1000.0] {
        assert!(close(
            loaded.wind_ned(h).norm(),
            0.5 * unperturbed.wind_ned(h).norm(),
            1e-12
        ));
    }
}

fn invalid_field(p: &WindProfile) -> (String, String, String) {
    match p.validate() {
        Err(AtmosError::InvalidWind {
            field,
            value,
            reason,
        }) => (field, value, reason),
        other => panic!("expected InvalidWind, got {other:?}"),
    }
}

#[test]
fn validation_names_the_field_the_value_and_the_range() {
    let table = |alt: Vec<f64>, speed: Vec<f64>, from: Vec<f64>| WindProfile::TableFrom {
        altitude_m: alt,
        speed_m_s: speed,
        from_deg: from,
        surface_layer: SurfaceLayer::None,
    };
    // a negative speed
    let (field, value, reason) = invalid_field(&table(
        vec![0.0, 1.0, 2.0],
        vec![1.0, 2.0, -3.0],
        vec![0.0, 0.0, 0.0],
    ));
    assert_eq!((field.as_str(), value.as_str()), ("speed_m_s[2]", "-3"));
    assert!(reason.contains("[0, 1000] m/s"), "{reason}");
    // a direction of 360 (outside [0, 360))
    let (field, value, reason) =
        invalid_field(&table(vec![0.0, 1.0], vec![1.0, 2.0], vec![360.0, 0.0]));
    assert_eq!((field.as_str(), value.as_str()), ("from_deg[0]", "360"));
    assert!(reason.contains("[0, 360) deg"), "{reason}");
    // altitudes not increasing
    let (field, _, reason) =
        invalid_field(&table(vec![0.0, 500.0, 500.0], vec![1.0; 3], vec![0.0; 3]));
    assert_eq!(field, "altitude_m[2]");
    assert!(reason.contains("increase strictly"), "{reason}");
    // unequal lengths
    let (field, value, _) = invalid_field(&table(vec![0.0, 1.0], vec![1.0], vec![0.0, 0.0]));
    assert_eq!((field.as_str(), value.as_str()), ("speed_m_s", "1 values"));
    // no levels
    let (field, _, reason) = invalid_field(&table(vec![], vec![], vec![]));
    assert_eq!(field, "altitude_m");
    assert!(reason.contains("no levels"), "{reason}");
    // constant spellings
    let (field, ..) = invalid_field(&WindProfile::ConstantFrom {
        speed_m_s: 5.0,
        from_deg: -1.0,
    });
    assert_eq!(field, "from_deg");
    let (field, ..) = invalid_field(&WindProfile::ConstantFrom {
        speed_m_s: f64::NAN,
        from_deg: 0.0,
    });
    assert_eq!(field, "speed_m_s");
    // the surface layer's parameter
    let (field, value, reason) = invalid_field(&WindProfile::Table {
        altitude_m: vec![10.0],
        north_m_s: vec![1.0],
        east_m_s: vec![0.0],
        surface_layer: SurfaceLayer::PowerLaw { exponent: 1.5 },
    });
    assert_eq!(
        (field.as_str(), value.as_str()),
        ("surface_layer.exponent", "1.5")
    );
    assert!(reason.contains("[0, 1]"), "{reason}");
    let (field, ..) = invalid_field(&WindProfile::Sounding {
        path: "s.txt".into(),
        format: SoundingFormat::Auto,
        surface_layer: SurfaceLayer::LogLaw {
            roughness_length_m: 0.0,
        },
    });
    assert_eq!(field, "surface_layer.roughness_length_m");
    // an empty sounding path
    let (field, ..) = invalid_field(&WindProfile::Sounding {
        path: " ".into(),
        format: SoundingFormat::Auto,
        surface_layer: SurfaceLayer::None,
    });
    assert_eq!(field, "path");
    // the perturbation
    match (WindPerturbation {
        speed_factor: -1.0,
        rotation_deg: 0.0,
    })
    .validate()
    {
        Err(AtmosError::InvalidWind { field, .. }) => assert_eq!(field, "speed_factor"),
        other => panic!("{other:?}"),
    }
}

fn temp_dir(tag: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("edl-atmos-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap_or_else(|e| panic!("{e}"));
    dir
}

#[test]
fn a_sounding_wind_is_read_relative_to_the_base_dir() {
    let dir = temp_dir("wind-base");
    std::fs::write(
        dir.join("wind.csv"),
        "# two levels\naltitude_m,speed_m_s,from_deg\n0,5,270\n1000,15,270\n",
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let p = WindProfile::Sounding {
        path: "wind.csv".into(),
        format: SoundingFormat::Auto,
        surface_layer: SurfaceLayer::None,
    };
    let w = p
        .load(Some(&dir), &WindPerturbation::default())
        .unwrap_or_else(|e| panic!("{e}"));
    // halfway: 10 m/s towards the east
    let v = w.wind_ned(500.0);
    assert!(close(v.x, 0.0, 1e-12) && close(v.y, 10.0, 1e-12), "{v}");
    assert!(p.validate_in(Some(&dir)).is_ok());
    // relative to the working directory there is no such file: Io with the path
    match p.load(None, &WindPerturbation::default()) {
        Err(AtmosError::Io { path, .. }) => assert_eq!(path, "wind.csv"),
        other => panic!("{other:?}"),
    }
    // a sounding without wind columns is rejected as a wind
    std::fs::write(
        dir.join("thermo.csv"),
        "altitude_m,temperature_k,pressure_pa\n0,288.15,101325\n1000,281.65,89874.6\n",
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let p = WindProfile::Sounding {
        path: "thermo.csv".into(),
        format: SoundingFormat::Auto,
        surface_layer: SurfaceLayer::None,
    };
    match p.validate_in(Some(&dir)) {
        Err(AtmosError::InvalidSounding { reason, .. }) => {
            assert!(reason.contains("no wind"), "{reason}")
        }
        other => panic!("{other:?}"),
    }
    std::fs::remove_dir_all(&dir).unwrap_or_else(|e| panic!("{e}"));
}

#[test]
fn a_file_serving_as_wind_and_atmosphere_is_parsed_once() {
    let dir = temp_dir("shared");
    std::fs::write(
        dir.join("s.csv"),
        "altitude_m,north_m_s,east_m_s,temperature_k,pressure_pa\n0,1,2,288.15,101325\n1000,3,4,281.65,89874.6\n",
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let mut files = SoundingFiles::new();
    let wind = WindProfile::Sounding {
        path: "s.csv".into(),
        format: SoundingFormat::Csv,
        surface_layer: SurfaceLayer::None,
    }
    .load_with(Some(&dir), &WindPerturbation::default(), &mut files)
    .unwrap_or_else(|e| panic!("{e}"));
    let atmosphere = edl_atmos::AtmosphereModel::Sounding {
        path: "s.csv".into(),
        format: SoundingFormat::Csv,
        blending_height_m: 10_000.0,
    }
    .load_with(Some(&dir), &mut files)
    .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(files.len(), 1);
    let v = wind.wind_ned(1000.0);
    assert!(close(v.x, 3.0, 1e-12) && close(v.y, 4.0, 1e-12));
    use edl_atmos::Atmosphere;
    let s = atmosphere.state(0.0).unwrap_or_else(|e| panic!("{e}"));
    assert!(close(s.temperature_k, 288.15, 1e-9));
    std::fs::remove_dir_all(&dir).unwrap_or_else(|e| panic!("{e}"));
}

/// A study's runs share one cache: the file is parsed once for all set-ups (the same parsed
/// sounding), a missing file is reported each time and never remembered, and a file that
/// appears later is then read.
#[test]
fn set_ups_sharing_a_cache_parse_a_file_once() {
    let dir = temp_dir("cache");
    std::fs::write(
        dir.join("s.csv"),
        "altitude_m,north_m_s,east_m_s\n0,1,2\n1000,3,4\n",
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let cache = edl_atmos::SoundingCache::new();
    let read = |name: &str| cache.files().get(Some(&dir), name, SoundingFormat::Csv);
    let first = read("s.csv").unwrap_or_else(|e| panic!("{e}"));
    let second = read("s.csv").unwrap_or_else(|e| panic!("{e}"));
    assert!(std::sync::Arc::ptr_eq(&first, &second));
    assert_eq!(cache.len(), 1);
    assert!(read("later.csv").is_err());
    assert!(read("later.csv").is_err());
    assert_eq!(cache.len(), 1);
    std::fs::copy(dir.join("s.csv"), dir.join("later.csv")).unwrap_or_else(|e| panic!("{e}"));
    let later = read("later.csv").unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(later.wind_levels().len(), 2);
    assert_eq!(cache.len(), 2);
    // a set-up without the cache reads the file itself: another parsed value, equal levels
    let own = SoundingFiles::new()
        .get(Some(&dir), "s.csv", SoundingFormat::Csv)
        .unwrap_or_else(|e| panic!("{e}"));
    assert!(!std::sync::Arc::ptr_eq(&own, &first));
    assert_eq!(*own, *first);
    std::fs::remove_dir_all(&dir).unwrap_or_else(|e| panic!("{e}"));
}

#[test]
fn the_profile_round_trips_through_json_values_and_ron() {
    let profiles = [
        WindProfile::None,
        WindProfile::Constant {
            north_m_s: 1.0,
            east_m_s: -2.0,
        },
        WindProfile::ConstantFrom {
            speed_m_s: 7.5,
            from_deg: 300.0,
        },
        WindProfile::Table {
            altitude_m: vec![0.0, 10.0],
            north_m_s: vec![1.0, 2.0],
            east_m_s: vec![0.5, 0.25],
            surface_layer: SurfaceLayer::LogLaw {
                roughness_length_m: 0.03,
            },
        },
        WindProfile::TableFrom {
            altitude_m: vec![5.0],
            speed_m_s: vec![3.0],
            from_deg: vec![90.0],
            surface_layer: SurfaceLayer::PowerLaw { exponent: 0.14 },
        },
        WindProfile::Sounding {
            path: "soundings/el_arenosillo.txt".into(),
            format: SoundingFormat::Uwyo,
            surface_layer: SurfaceLayer::None,
        },
    ];
    for p in profiles {
        let value = serde_json::to_value(&p).unwrap_or_else(|e| panic!("{e}"));
        let back: WindProfile =
            serde_json::from_value(value.clone()).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(back, p);
        let text = ron::to_string(&p).unwrap_or_else(|e| panic!("{e}"));
        let back: WindProfile = ron::from_str(&text).unwrap_or_else(|e| panic!("{text}: {e}"));
        assert_eq!(back, p);
    }
    // a study overrides `wind.Sounding.path` by its JSON path
    let mut value = serde_json::to_value(WindProfile::Sounding {
        path: "a.txt".into(),
        format: SoundingFormat::Auto,
        surface_layer: SurfaceLayer::None,
    })
    .unwrap_or_else(|e| panic!("{e}"));
    value["Sounding"]["path"] = serde_json::Value::from("b.txt");
    let back: WindProfile = serde_json::from_value(value).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(back.sounding_path(), Some("b.txt"));
    // the case-file spellings of the documentation, optional fields left out
    for text in [
        "ConstantFrom(speed_m_s: 10.0, from_deg: 270.0)",
        "Table(altitude_m: [0.0, 1000.0], north_m_s: [2.0, 8.0], east_m_s: [0.0, 1.5])",
        "TableFrom(altitude_m: [10.0, 5000.0], speed_m_s: [4.0, 20.0], from_deg: [300.0, 270.0], surface_layer: PowerLaw(exponent: 0.14))",
        "Sounding(path: \"s.txt\")",
        "Sounding(path: \"s.txt\", format: Csv, surface_layer: LogLaw(roughness_length_m: 0.03))",
    ] {
        let p: WindProfile = ron::from_str(text).unwrap_or_else(|e| panic!("{text}: {e}"));
        assert!(p.validate().is_ok(), "{text}");
    }
    // an unknown field is refused
    assert!(ron::from_str::<WindProfile>("Sounding(path: \"s.txt\", formt: Csv)").is_err());
}
