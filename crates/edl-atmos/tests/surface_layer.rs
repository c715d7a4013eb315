//! The surface layer below a profile's lowest level, referred to the ground of `with_ground`,
//! against hand values.

use edl_atmos::wind::{SurfaceLayer, WindPerturbation, WindProfile};
use edl_atmos::{LoadedWind, SoundingFormat};

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol
}

/// 10 m/s from 270° (towards the east) at 110 m and 20 m/s at 1000 m, with `layer`.
fn wind(layer: SurfaceLayer) -> LoadedWind {
    WindProfile::TableFrom {
        altitude_m: vec![110.0, 1000.0],
        speed_m_s: vec![10.0, 20.0],
        from_deg: vec![270.0, 270.0],
        surface_layer: layer,
    }
    .load(None, &WindPerturbation::default())
    .unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn power_law_against_hand_values() {
    // ground 10 m: z_ref = 110 − 10 = 100 m. α = 1/7:
    //   at 20 m altitude, z = 10 m: u = 10·(10/100)^(1/7) = 7.196857 m/s (towards the east);
    //   at 60 m, z = 50 m: u = 10·0.5^(1/7) = 9.057237 m/s.
    let w = wind(SurfaceLayer::PowerLaw {
        exponent: 1.0 / 7.0,
    })
    .with_ground(10.0);
    let v = w.wind_ned(20.0);
    assert!(
        close(v.y, 7.196_856_730_011_52, 1e-12) && close(v.x, 0.0, 1e-12),
        "{v}"
    );
    assert!(close(w.wind_ned(60.0).y, 9.057_236_642_639_067, 1e-12));
    // continuous at the lowest level, zero at and below the ground
    assert!(close(w.wind_ned(110.0 - 1e-9).y, 10.0, 1e-9));
    assert_eq!(w.wind_ned(110.0).y, 10.0);
    assert_eq!(w.wind_ned(10.0).y, 0.0);
    assert_eq!(w.wind_ned(-5.0).y, 0.0);
    // above the lowest level unchanged: halfway to 1000 m, 15 m/s
    assert!(close(w.wind_ned(555.0).y, 15.0, 1e-12));
}

#[test]
fn log_law_against_hand_values() {
    // ground 10 m, z_ref = 100 m, z0 = 0.03 m:
    //   at 20 m, z = 10 m: u = 10·ln(10/0.03)/ln(100/0.03) = 10·5.809143/8.111728 = 7.161412 m/s;
    //   at 11 m, z = 1 m: u = 10·ln(1/0.03)/ln(100/0.03) = 4.322825 m/s;
    //   at or below z0 above the ground (10.03 m): 0.
    let w = wind(SurfaceLayer::LogLaw {
        roughness_length_m: 0.03,
    })
    .with_ground(10.0);
    assert!(close(w.wind_ned(20.0).y, 7.161_412_378_045_321, 1e-12));
    assert!(close(w.wind_ned(11.0).y, 4.322_824_756_090_64, 1e-12));
    assert_eq!(w.wind_ned(10.02).y, 0.0);
    assert_eq!(w.wind_ned(0.0).y, 0.0);
    assert!(close(w.wind_ned(110.0 - 1e-9).y, 10.0, 1e-9));
}

#[test]
fn the_direction_of_the_lowest_level_is_kept() {
    // 8 m/s from 45° at 100 m, ground 0: at 50 m the power law with α = 0.2 gives
    // 8·0.5^0.2 = 6.964405 m/s, still from 45°: (n, e) = −6.964405·(√½, √½) = −4.924577 each.
    let w = WindProfile::TableFrom {
        altitude_m: vec![100.0],
        speed_m_s: vec![8.0],
        from_deg: vec![45.0],
        surface_layer: SurfaceLayer::PowerLaw { exponent: 0.2 },
    }
    .load(None, &WindPerturbation::default())
    .unwrap_or_else(|e| panic!("{e}"))
    .with_ground(0.0);
    let v = w.wind_ned(50.0);
    assert!(close(v.x, -4.924_577_653_379_665, 1e-12), "{v}");
    assert!(close(v.y, -4.924_577_653_379_665, 1e-12), "{v}");
}

#[test]
fn the_layer_does_nothing_when_the_lowest_level_is_at_or_below_the_ground() {
    for ground in [110.0, 200.0] {
        let w = wind(SurfaceLayer::PowerLaw { exponent: 0.14 }).with_ground(ground);
        // the lowest level held below it, as without a layer
        assert_eq!(w.wind_ned(50.0).y, 10.0, "{ground}");
        assert_eq!(w.wind_ned(-1000.0).y, 10.0, "{ground}");
    }
    // the log law with z_ref ≤ z0: lowest level 0.5 m above the ground, z0 = 1 m
    let w = wind(SurfaceLayer::LogLaw {
        roughness_length_m: 1.0,
    })
    .with_ground(109.5);
    assert_eq!(w.wind_ned(109.6).y, 10.0);
    // without a layer `with_ground` changes nothing
    let plain = wind(SurfaceLayer::None);
    assert_eq!(plain.clone().with_ground(50.0), plain);
    // the ground defaults to altitude 0 before `with_ground`: z_ref = 110 m
    let w = wind(SurfaceLayer::PowerLaw { exponent: 0.5 });
    assert!(close(w.wind_ned(27.5).y, 10.0 * 0.25f64.sqrt(), 1e-12));
}

#[test]
fn a_sounding_gets_its_surface_layer_too() {
    // A CSV sounding whose lowest level is 10 m above a ground at 0: the power law with
    // α = 0.14 at 5 m gives 6·0.5^0.14 = 5.445115 m/s from 180° (towards the north).
    let dir = std::env::temp_dir().join(format!("edl-atmos-surface-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap_or_else(|e| panic!("{e}"));
    std::fs::write(
        dir.join("s.csv"),
        "altitude_m,speed_m_s,from_deg\n10,6,180\n500,12,200\n",
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let w = WindProfile::Sounding {
        path: "s.csv".into(),
        format: SoundingFormat::Auto,
        surface_layer: SurfaceLayer::PowerLaw { exponent: 0.14 },
    }
    .load(Some(&dir), &WindPerturbation::default())
    .unwrap_or_else(|e| panic!("{e}"))
    .with_ground(0.0);
    let v = w.wind_ned(5.0);
    assert!(
        close(v.x, 6.0 * 0.5f64.powf(0.14), 1e-12) && close(v.y, 0.0, 1e-12),
        "{v}"
    );
    assert!(close(v.x, 5.445_114_931_902_966, 1e-9), "{v}");
    std::fs::remove_dir_all(&dir).unwrap_or_else(|e| panic!("{e}"));
}
