//! Coefficient tables: 1-D y(x) and 2-D z(x, y) with linear (bilinear) interpolation.
//!
//! # Interpolation
//! Between breakpoints x_i ≤ x ≤ x_{i+1}:
//! `y(x) = y_i + (y_{i+1} − y_i) (x − x_i) / (x_{i+1} − x_i)`; in 2-D the same along y in
//! both bracketing rows, then along x (bilinear on the cell). At a breakpoint the tabulated
//! value is returned exactly. The segment search and the formula are
//! [`crate::interpolation`]'s.
//!
//! # Policy outside the breakpoints: clamped
//! Outside [x_0, x_{n−1}] the end value is held ([`Extrapolation::Clamp`]: no extrapolation),
//! on each axis of a 2-D table separately; ±∞ arguments clamp the same way. A table of one
//! point is a constant (along that axis). A NaN argument gives NaN (it is never silently
//! mapped to a value).
//!
//! # Validation
//! Tables are checked when built ([`Table1D::new`], [`Table2D::new`]) and when deserialized
//! (serde `try_from`): at least one breakpoint per axis, strictly increasing finite
//! breakpoints, finite values, and matching sizes (`y.len() == x.len()` in 1-D,
//! `z.len() == x.len() · y.len()` in 2-D). A table that exists is therefore valid, and a
//! lookup cannot fail. The allowed ranges of breakpoints and values depend on what the table
//! holds (Mach, a drag coefficient) and are checked by the simulator that reads it; messages
//! print numbers with [`format_number`] (at most 6 significant digits).
//!
//! # Cost
//! A lookup is a binary search (`partition_point`) per axis and a few flops: no allocation.
//!
//! # File format
//! RON `(x: [0.0, 1.0], y: [0.5, 0.7])` and `(x: [..], y: [..], z: [..])`, z row-major:
//! `z[i * y.len() + j] = z(x_i, y_j)`.

use serde::{Deserialize, Serialize};

use crate::interpolation::{Extrapolation, Segment, lerp, segment};
use crate::limits::format_number;

/// Why a table was rejected. Axis names are `"x"`, `"y"`, `"z"` as in the file format.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum TableError {
    /// An axis without any breakpoint.
    #[error("table axis `{axis}` has no breakpoints (at least one is needed)")]
    Empty {
        /// The empty axis.
        axis: &'static str,
    },
    /// The values do not match the breakpoints in number.
    #[error("table `{axis}` has {found} values but the breakpoints need {expected}")]
    LengthMismatch {
        /// The array of the wrong length.
        axis: &'static str,
        /// The length required by the breakpoints.
        expected: usize,
        /// The length given.
        found: usize,
    },
    /// A breakpoint not strictly greater than the previous one.
    #[error(
        "table axis `{axis}` is not strictly increasing: {axis}[{index}] = {} follows \
         {axis}[{}] = {}", format_number(*value), index - 1, format_number(*previous)
    )]
    NotIncreasing {
        /// The axis.
        axis: &'static str,
        /// Index of the offending breakpoint.
        index: usize,
        /// The breakpoint before it.
        previous: f64,
        /// The offending breakpoint.
        value: f64,
    },
    /// A NaN or infinite breakpoint or value.
    #[error("table `{axis}[{index}]` = {} is not finite", format_number(*value))]
    NonFinite {
        /// The array holding it.
        axis: &'static str,
        /// Its index.
        index: usize,
        /// The value.
        value: f64,
    },
}

/// Checks one axis: non-empty, finite, strictly increasing.
fn check_axis(axis: &'static str, x: &[f64]) -> Result<(), TableError> {
    if x.is_empty() {
        return Err(TableError::Empty { axis });
    }
    check_finite(axis, x)?;
    for (index, pair) in x.windows(2).enumerate() {
        // Both are finite here, so `<=` is the exact negation of `>`.
        if pair[1] <= pair[0] {
            return Err(TableError::NotIncreasing {
                axis,
                index: index + 1,
                previous: pair[0],
                value: pair[1],
            });
        }
    }
    Ok(())
}

fn check_finite(axis: &'static str, v: &[f64]) -> Result<(), TableError> {
    match v.iter().position(|value| !value.is_finite()) {
        Some(index) => Err(TableError::NonFinite {
            axis,
            index,
            value: v[index],
        }),
        None => Ok(()),
    }
}

fn check_len(axis: &'static str, expected: usize, found: usize) -> Result<(), TableError> {
    if expected == found {
        Ok(())
    } else {
        Err(TableError::LengthMismatch {
            axis,
            expected,
            found,
        })
    }
}

/// 1-D table y(x), linear interpolation, CLAMPED (end values held) outside the breakpoints.
/// Validated on construction: ≥ 1 point (1 point = constant), strictly increasing x, finite,
/// same lengths. serde: `(x: [..], y: [..])`, validated on deserialize (serde try_from).
///
/// ```
/// use edl_core::table::{Table1D, TableError};
///
/// // A drag coefficient over Mach: straight lines between the breakpoints, the end values
/// // held outside them.
/// let cd = Table1D::new(vec![0.0, 1.0, 2.0], vec![0.5, 0.9, 0.7])?;
/// assert!((cd.eval(0.5) - 0.7).abs() < 1e-12);
/// assert!((cd.eval(1.5) - 0.8).abs() < 1e-12);
/// assert_eq!((cd.eval(-1.0), cd.eval(5.0)), (0.5, 0.7));
/// assert_eq!(cd.value_range(), (0.5, 0.9));
/// // x must increase strictly: the error names the axis and the breakpoint at fault
/// let bad = Table1D::new(vec![0.0, 2.0, 1.0], vec![0.5, 0.9, 0.7]);
/// assert!(matches!(bad, Err(TableError::NotIncreasing { index: 2, .. })), "{bad:?}");
/// # Ok::<(), TableError>(())
/// ```
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "Table1DData")]
pub struct Table1D {
    x: Vec<f64>,
    y: Vec<f64>,
}

/// Unvalidated serde form of [`Table1D`].
#[derive(Deserialize)]
#[serde(rename = "Table1D", deny_unknown_fields)]
struct Table1DData {
    x: Vec<f64>,
    y: Vec<f64>,
}

impl TryFrom<Table1DData> for Table1D {
    type Error = TableError;
    fn try_from(d: Table1DData) -> Result<Self, TableError> {
        Table1D::new(d.x, d.y)
    }
}

impl Table1D {
    /// A validated table from breakpoints `x` and values `y` (module documentation).
    pub fn new(x: Vec<f64>, y: Vec<f64>) -> Result<Self, TableError> {
        check_axis("x", &x)?;
        check_len("y", x.len(), y.len())?;
        check_finite("y", &y)?;
        Ok(Self { x, y })
    }

    /// A constant table (one breakpoint at 0). `y` should be finite: a non-finite constant is
    /// stored as given (and would be rejected when read back from a file).
    pub fn constant(y: f64) -> Self {
        Self {
            x: vec![0.0],
            y: vec![y],
        }
    }

    /// y(x) by linear interpolation, end values held outside the breakpoints; NaN for NaN.
    #[inline]
    pub fn eval(&self, x: f64) -> f64 {
        segment(&self.x, x, Extrapolation::Clamp).map_or(f64::NAN, |s| s.value(&self.y))
    }

    /// The breakpoints.
    pub fn x(&self) -> &[f64] {
        &self.x
    }

    /// The values.
    pub fn y(&self) -> &[f64] {
        &self.y
    }

    /// Smallest and largest value of the table (the range of `eval`).
    pub fn value_range(&self) -> (f64, f64) {
        self.y
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
                (lo.min(v), hi.max(v))
            })
    }
}

/// 2-D table z(x, y) on a grid, bilinear, clamped; z row-major: z[i * y.len() + j] = z(x_i, y_j).
/// serde: `(x: [..], y: [..], z: [..])`, validated on deserialize.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "Table2DData")]
pub struct Table2D {
    x: Vec<f64>,
    y: Vec<f64>,
    z: Vec<f64>,
}

/// Unvalidated serde form of [`Table2D`].
#[derive(Deserialize)]
#[serde(rename = "Table2D", deny_unknown_fields)]
struct Table2DData {
    x: Vec<f64>,
    y: Vec<f64>,
    z: Vec<f64>,
}

impl TryFrom<Table2DData> for Table2D {
    type Error = TableError;
    fn try_from(d: Table2DData) -> Result<Self, TableError> {
        Table2D::new(d.x, d.y, d.z)
    }
}

impl Table2D {
    /// A validated table from breakpoints `x`, `y` and row-major values `z`
    /// (`z[i * y.len() + j] = z(x_i, y_j)`).
    pub fn new(x: Vec<f64>, y: Vec<f64>, z: Vec<f64>) -> Result<Self, TableError> {
        check_axis("x", &x)?;
        check_axis("y", &y)?;
        check_len("z", x.len() * y.len(), z.len())?;
        check_finite("z", &z)?;
        Ok(Self { x, y, z })
    }

    /// z(x, y) by bilinear interpolation, clamped on each axis; NaN if either argument is NaN.
    #[inline]
    pub fn eval(&self, x: f64, y: f64) -> f64 {
        let (Some(Segment { index: i, t: tx }), Some(Segment { index: j, t: ty })) = (
            segment(&self.x, x, Extrapolation::Clamp),
            segment(&self.y, y, Extrapolation::Clamp),
        ) else {
            return f64::NAN;
        };
        let ny = self.y.len();
        let row = |i: usize| {
            let base = i * ny + j;
            if ty == 0.0 {
                self.z[base]
            } else {
                lerp(self.z[base], self.z[base + 1], ty)
            }
        };
        if tx == 0.0 {
            row(i)
        } else {
            lerp(row(i), row(i + 1), tx)
        }
    }

    /// The x breakpoints (first axis, e.g. Mach).
    pub fn x(&self) -> &[f64] {
        &self.x
    }

    /// The y breakpoints (second axis, e.g. total angle of attack).
    pub fn y(&self) -> &[f64] {
        &self.y
    }

    /// The values, row-major: `z[i * y.len() + j] = z(x_i, y_j)`.
    pub fn z(&self) -> &[f64] {
        &self.z
    }

    /// Smallest and largest value of the table (the range of `eval`).
    pub fn value_range(&self) -> (f64, f64) {
        self.z
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
                (lo.min(v), hi.max(v))
            })
    }
}
