//! Tables: interpolation values, the clamping policy, validation on construction and on
//! deserialization (RON and JSON), and bilinear exactness (proptest).

mod common;

use edl_core::table::{Table1D, Table2D, TableError};
use proptest::prelude::*;

fn mach_cd() -> Table1D {
    Table1D::new(vec![0.0, 0.8, 1.2, 3.0], vec![0.5, 0.6, 1.0, 0.8]).unwrap()
}

#[test]
fn table_1d_values_and_clamping() {
    let t = mach_cd();
    // Breakpoints exactly.
    for (x, y) in t.x().iter().zip(t.y()) {
        assert_eq!(t.eval(*x), *y);
    }
    // Midpoints and a quarter point: hand-computed linear interpolation.
    assert!((t.eval(0.4) - 0.55).abs() < 1e-15);
    assert!((t.eval(1.0) - 0.8).abs() < 1e-15);
    assert!((t.eval(1.65) - 0.95).abs() < 1e-15); // 1.0 + (0.8 − 1.0) · 0.45/1.8
    // Clamped outside: end values held, also at ±∞.
    assert_eq!(t.eval(-1.0), 0.5);
    assert_eq!(t.eval(10.0), 0.8);
    assert_eq!(t.eval(f64::NEG_INFINITY), 0.5);
    assert_eq!(t.eval(f64::INFINITY), 0.8);
    // NaN is not mapped to a value.
    assert!(t.eval(f64::NAN).is_nan());
    assert_eq!(t.value_range(), (0.5, 1.0));
}

#[test]
fn table_1d_single_point_is_constant() {
    let t = Table1D::new(vec![2.0], vec![1.3]).unwrap();
    for x in [-1e9, 0.0, 2.0, 5.0, f64::INFINITY] {
        assert_eq!(t.eval(x), 1.3);
    }
    let c = Table1D::constant(0.47);
    assert_eq!((c.eval(-3.0), c.eval(0.0), c.eval(7.0)), (0.47, 0.47, 0.47));
}

#[test]
fn table_1d_rejects_bad_input_naming_the_value() {
    assert_eq!(
        Table1D::new(vec![], vec![]),
        Err(TableError::Empty { axis: "x" })
    );
    assert_eq!(
        Table1D::new(vec![0.0, 1.0], vec![1.0]),
        Err(TableError::LengthMismatch {
            axis: "y",
            expected: 2,
            found: 1
        })
    );
    assert_eq!(
        Table1D::new(vec![0.0, 1.0, 1.0], vec![1.0, 2.0, 3.0]),
        Err(TableError::NotIncreasing {
            axis: "x",
            index: 2,
            previous: 1.0,
            value: 1.0
        })
    );
    assert_eq!(
        Table1D::new(vec![0.0, 2.0, 1.0], vec![1.0, 2.0, 3.0]),
        Err(TableError::NotIncreasing {
            axis: "x",
            index: 2,
            previous: 2.0,
            value: 1.0
        })
    );
    assert!(matches!(
        Table1D::new(vec![0.0, f64::NAN], vec![1.0, 2.0]),
        Err(TableError::NonFinite { axis: "x", index: 1, value }) if value.is_nan()
    ));
    assert_eq!(
        Table1D::new(vec![0.0, 1.0], vec![1.0, f64::INFINITY]),
        Err(TableError::NonFinite {
            axis: "y",
            index: 1,
            value: f64::INFINITY
        })
    );
    let msg = Table1D::new(vec![0.0, 2.0, 1.0], vec![1.0, 2.0, 3.0])
        .unwrap_err()
        .to_string();
    assert!(
        msg.contains("x[2] = 1") && msg.contains("x[1] = 2"),
        "{msg}"
    );
}

#[test]
fn table_1d_serde_is_validated() {
    let t: Table1D = ron::from_str("(x: [0.0, 0.8, 1.2, 3.0], y: [0.5, 0.6, 1.0, 0.8])").unwrap();
    assert_eq!(t, mach_cd());
    let named: Table1D = ron::from_str("Table1D(x: [0.0, 1.0], y: [1.0, 2.0])").unwrap();
    assert_eq!(named.eval(0.5), 1.5);
    let err = ron::from_str::<Table1D>("(x: [0.0, 1.0, 0.5], y: [1.0, 2.0, 3.0])").unwrap_err();
    assert!(err.to_string().contains("not strictly increasing"), "{err}");
    assert!(ron::from_str::<Table1D>("(x: [0.0], y: [1.0, 2.0])").is_err());
    assert!(ron::from_str::<Table1D>("(x: [0.0], y: [1.0], z: [1.0])").is_err());
    // Round trips through RON and through serde_json::Value.
    let text = ron::to_string(&t).unwrap();
    assert_eq!(ron::from_str::<Table1D>(&text).unwrap(), t);
    let json = serde_json::to_value(&t).unwrap();
    assert_eq!(
        json,
        serde_json::json!({"x": [0.0, 0.8, 1.2, 3.0], "y": [0.5, 0.6, 1.0, 0.8]})
    );
    assert_eq!(serde_json::from_value::<Table1D>(json).unwrap(), t);
    assert!(serde_json::from_value::<Table1D>(serde_json::json!({"x": [], "y": []})).is_err());
}

fn grid() -> Table2D {
    // z(M, α) = 1 + M + 2 α + M α on M ∈ {0, 1, 3}, α ∈ {0, 0.5, 1.5, 3}: bilinear, so exact.
    let x = vec![0.0, 1.0, 3.0];
    let y = vec![0.0, 0.5, 1.5, 3.0];
    let mut z = Vec::new();
    for &m in &x {
        for &a in &y {
            z.push(f(m, a));
        }
    }
    Table2D::new(x, y, z).unwrap()
}

fn f(m: f64, a: f64) -> f64 {
    1.0 + m + 2.0 * a + m * a
}

#[test]
fn table_2d_values_row_major_and_clamping() {
    let t = grid();
    assert_eq!(t.z()[2 * 4 + 1], f(3.0, 0.5)); // z[i * ny + j] = z(x_i, y_j)
    assert_eq!(t.eval(3.0, 0.5), f(3.0, 0.5));
    assert!((t.eval(0.5, 1.0) - f(0.5, 1.0)).abs() < 1e-15);
    assert!((t.eval(2.2, 2.9) - f(2.2, 2.9)).abs() < 1e-13);
    // Clamped per axis.
    assert_eq!(t.eval(-1.0, -1.0), f(0.0, 0.0));
    assert_eq!(t.eval(10.0, 10.0), f(3.0, 3.0));
    assert!((t.eval(10.0, 1.0) - f(3.0, 1.0)).abs() < 1e-15);
    assert!((t.eval(0.5, f64::INFINITY) - f(0.5, 3.0)).abs() < 1e-15);
    assert!(t.eval(f64::NAN, 1.0).is_nan() && t.eval(1.0, f64::NAN).is_nan());
    assert_eq!(t.value_range(), (f(0.0, 0.0), f(3.0, 3.0)));
    // A single row or column is a 1-D table along the other axis.
    let row = Table2D::new(vec![1.0], vec![0.0, 2.0], vec![3.0, 5.0]).unwrap();
    assert_eq!((row.eval(-5.0, 1.0), row.eval(5.0, 1.0)), (4.0, 4.0));
}

#[test]
fn table_2d_rejects_bad_input() {
    assert_eq!(
        Table2D::new(vec![0.0], vec![], vec![]),
        Err(TableError::Empty { axis: "y" })
    );
    assert_eq!(
        Table2D::new(vec![0.0, 1.0], vec![0.0, 1.0], vec![1.0, 2.0, 3.0]),
        Err(TableError::LengthMismatch {
            axis: "z",
            expected: 4,
            found: 3
        })
    );
    assert_eq!(
        Table2D::new(vec![0.0, 1.0], vec![1.0, 0.0], vec![1.0; 4]),
        Err(TableError::NotIncreasing {
            axis: "y",
            index: 1,
            previous: 1.0,
            value: 0.0
        })
    );
    assert!(matches!(
        Table2D::new(
            vec![0.0, 1.0],
            vec![0.0, 1.0],
            vec![1.0, 2.0, f64::NAN, 4.0]
        ),
        Err(TableError::NonFinite {
            axis: "z",
            index: 2,
            ..
        })
    ));
}

#[test]
fn table_2d_serde_is_validated() {
    let t = grid();
    let text = ron::to_string(&t).unwrap();
    assert_eq!(ron::from_str::<Table2D>(&text).unwrap(), t);
    let json = serde_json::to_value(&t).unwrap();
    assert_eq!(serde_json::from_value::<Table2D>(json).unwrap(), t);
    let t: Table2D =
        ron::from_str("(x: [0.0, 1.0], y: [0.0, 1.0], z: [0.0, 1.0, 2.0, 3.0])").unwrap();
    assert_eq!(t.eval(0.5, 0.5), 1.5);
    let err =
        ron::from_str::<Table2D>("(x: [0.0, 1.0], y: [0.0, 1.0], z: [0.0, 1.0, 2.0])").unwrap_err();
    assert!(
        err.to_string().contains("needs") || err.to_string().contains("need"),
        "{err}"
    );
}

proptest! {
    #![proptest_config(common::proptest_config())]

    #[test]
    fn bilinear_is_exact_for_bilinear_functions(m in -1.0..4.0f64, a in -1.0..4.0f64) {
        let t = grid();
        let (mc, ac) = (m.clamp(0.0, 3.0), a.clamp(0.0, 3.0));
        prop_assert!((t.eval(m, a) - f(mc, ac)).abs() < 1e-13);
    }

    #[test]
    fn linear_1d_stays_within_neighbours(x in -1.0..4.0f64) {
        let t = mach_cd();
        let y = t.eval(x);
        let (lo, hi) = t.value_range();
        prop_assert!(y >= lo && y <= hi);
        // Linear data is reproduced exactly.
        let lin = Table1D::new(vec![-0.5, 0.0, 1.0, 2.5, 3.5], vec![-1.0, 0.0, 2.0, 5.0, 7.0]).unwrap();
        prop_assert!((lin.eval(x) - 2.0 * x.clamp(-0.5, 3.5)).abs() < 1e-14);
    }
}

/// `cell_near` gives the cell of the binary search whatever the hint: on an uneven axis, for
/// arguments in every cell and at the breakpoints, from every starting hint.
#[test]
fn cell_near_is_the_binary_search_from_any_hint() {
    let x = [0.0, 1.0, 1.5, 4.0, 4.25, 10.0];
    let mut arguments = vec![0.5, 1.0, 1.2, 1.5, 3.9, 4.0, 4.1, 4.25, 9.99];
    arguments.extend((1..200).map(|k| k as f64 * 0.05));
    for q in arguments {
        let expected = x.partition_point(|&xi| xi <= q) - 1;
        for start in 0..x.len() + 2 {
            let hint = std::cell::Cell::new(start);
            let cell = edl_core::interpolation::cell_near(&x, q, &hint);
            assert_eq!(cell, expected, "q = {q}, hint {start}");
            assert!(x[cell] <= q && q < x[cell + 1]);
            assert_eq!(hint.get(), cell);
        }
    }
}
