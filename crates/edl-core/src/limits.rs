//! Allowed ranges of case-file numbers ([`Bounds`]) and the number format of messages
//! ([`format_number`]).
//!
//! edl's input contract (DESIGN.md §5): every number a user can write has a documented, finite,
//! physically generous range, checked before any simulation by `edl check` and `edl run` alike.
//! A 1e-300 m planet or a 1e308 shock factor is not a case: such values are rejected with the
//! field, the value and the range, never simulated into a hang, an overflow or a NaN.
//!
//! Messages print numbers with at most 6 significant digits ([`format_number`]), so that a
//! rejected `1e-300` reads `1e-300` and not three hundred digits.

use std::fmt;

/// An allowed interval `[min, max]` (each end inclusive or exclusive) with the unit it is
/// written in. Both ends are finite: every accepted value is then finite too.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bounds {
    /// Lower end.
    pub min: f64,
    /// Upper end.
    pub max: f64,
    /// `min` itself is allowed.
    pub min_inclusive: bool,
    /// `max` itself is allowed.
    pub max_inclusive: bool,
    /// Unit shown after the interval (`"kg"`, `"m/s"`, `""` for a pure number).
    pub unit: &'static str,
}

impl Bounds {
    /// `[min, max]`.
    pub const fn closed(min: f64, max: f64, unit: &'static str) -> Self {
        Bounds {
            min,
            max,
            min_inclusive: true,
            max_inclusive: true,
            unit,
        }
    }

    /// `(min, max]`: for quantities that must be strictly above `min` (a mass above 0).
    pub const fn above(min: f64, max: f64, unit: &'static str) -> Self {
        Bounds {
            min,
            max,
            min_inclusive: false,
            max_inclusive: true,
            unit,
        }
    }

    /// `[min, max)`.
    pub const fn below(min: f64, max: f64, unit: &'static str) -> Self {
        Bounds {
            min,
            max,
            min_inclusive: true,
            max_inclusive: false,
            unit,
        }
    }

    /// Whether `v` lies in the interval (NaN never does).
    pub fn contains(&self, v: f64) -> bool {
        let lo = if self.min_inclusive {
            v >= self.min
        } else {
            v > self.min
        };
        let hi = if self.max_inclusive {
            v <= self.max
        } else {
            v < self.max
        };
        lo && hi
    }

    /// `Ok(())` if `v` lies in the interval, else the reason for a message:
    /// `"must lie in (0, 1e+06] kg"`.
    pub fn check(&self, v: f64) -> Result<(), String> {
        if self.contains(v) {
            Ok(())
        } else {
            Err(format!("must lie in {self}"))
        }
    }
}

impl fmt::Display for Bounds {
    /// `[0, 1e+06] kg`, `(0, 360) deg`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let open = if self.min_inclusive { '[' } else { '(' };
        let close = if self.max_inclusive { ']' } else { ')' };
        write!(
            f,
            "{open}{}, {}{close}",
            format_number(self.min),
            format_number(self.max)
        )?;
        if !self.unit.is_empty() {
            write!(f, " {}", self.unit)?;
        }
        Ok(())
    }
}

/// A number for a message: at most 6 significant digits, plain notation for magnitudes in
/// [1e-4, 1e6), exponent notation otherwise; `NaN`, `inf` and `-inf` by name.
///
/// ```
/// use edl_core::limits::format_number;
/// assert_eq!(format_number(0.1), "0.1");
/// assert_eq!(format_number(4000.0), "4000");
/// assert_eq!(format_number(1.0 / 3.0), "0.333333");
/// assert_eq!(format_number(1e-300), "1e-300");
/// assert_eq!(format_number(1.797e308), "1.797e308");
/// assert_eq!(format_number(f64::NEG_INFINITY), "-inf");
/// ```
pub fn format_number(v: f64) -> String {
    if v.is_nan() {
        return "NaN".to_string();
    }
    if v.is_infinite() {
        return if v > 0.0 { "inf" } else { "-inf" }.to_string();
    }
    if v == 0.0 {
        return "0".to_string();
    }
    // Round to 6 significant digits once, in exponent form, then choose the notation from the
    // rounded exponent (so that 999999.7 becomes 1e6, not 1000000).
    let e_form = format!("{v:.5e}");
    let (mantissa, exponent) = e_form.split_once('e').unwrap_or((e_form.as_str(), "0"));
    let exponent: i32 = exponent.parse().unwrap_or(0);
    let mantissa = trim_zeros(mantissa);
    if (-4..6).contains(&exponent) {
        let decimals = (5 - exponent).max(0) as usize;
        let plain = format!("{:.*}", decimals, v);
        trim_zeros(&plain).to_string()
    } else {
        format!("{mantissa}e{exponent}")
    }
}

fn trim_zeros(s: &str) -> &str {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.')
    } else {
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bounds_ends() {
        let b = Bounds::above(0.0, 10.0, "kg");
        assert!(!b.contains(0.0));
        assert!(b.contains(10.0));
        assert!(!b.contains(f64::NAN));
        assert!(!b.contains(f64::INFINITY));
        assert_eq!(b.check(-1.0).unwrap_err(), "must lie in (0, 10] kg");
        assert_eq!(Bounds::below(0.0, 360.0, "deg").to_string(), "[0, 360) deg");
        assert_eq!(Bounds::closed(1e-6, 1e7, "").to_string(), "[1e-6, 1e7]");
    }

    #[test]
    fn numbers_have_at_most_six_significant_digits() {
        assert_eq!(format_number(123456789.0), "1.23457e8");
        assert_eq!(format_number(999999.7), "1e6");
        assert_eq!(format_number(-0.000123456789), "-0.000123457");
        assert_eq!(format_number(0.00001234), "1.234e-5");
        assert_eq!(format_number(105.8), "105.8");
        assert_eq!(format_number(-2.5), "-2.5");
    }
}
