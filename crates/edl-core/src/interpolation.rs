//! Piecewise-linear interpolation over a strictly increasing axis: the one implementation that
//! the tables ([`crate::table`]), the tabulated atmospheres and winds of edl-atmos and ParSim's
//! drag lookups call.
//!
//! # Formula
//! On the segment x_i ≤ q ≤ x_{i+1} of the breakpoints x, with t = (q − x_i) / (x_{i+1} − x_i),
//!
//! `v(q) = v_i + (v_{i+1} − v_i) · t`,
//!
//! and `v_i` exactly where t = 0 (at a breakpoint the tabulated value is returned bit for bit,
//! also at the last one). A [`Segment`] is the pair (i, t): one search serves every column
//! tabulated over the same axis (temperature, pressure and molar mass of a sounding; the
//! north and east components of a wind).
//!
//! # Outside the breakpoints: an explicit [`Extrapolation`] policy
//! - [`Extrapolation::Clamp`]: the end value is held (t = 0 at the first or last breakpoint);
//!   ±∞ clamps the same way.
//! - [`Extrapolation::Linear`]: the end segment's line is continued (t < 0 before the first
//!   segment, t > 1 after the last); an infinite argument has no finite value on a line and
//!   gives `None`.
//! - [`Extrapolation::Reject`]: `None` outside [x_0, x_{n−1}] (the ends themselves are inside).
//!
//! One breakpoint is a constant under `Clamp` and `Linear` (and defined only at x_0 under
//! `Reject`). A NaN argument, an empty axis, or values of another length than the axis give
//! `None`: never a value picked silently.
//!
//! # Segment search
//! [`segment`] is a binary search (`partition_point`, O(log n)). [`segment_near`] starts from
//! a hint, the segment of the previous call (a `Cell` the caller keeps, one per trajectory):
//! along a trajectory the next argument lies in the same segment or a neighbour, so the usual
//! call needs no search ([`cell_near`]). The segment containing q is unique, so both give the
//! same (i, t) whatever the hint. Neither allocates.
//!
//! The axis must be strictly increasing (checked where tables are built, e.g.
//! [`crate::table::Table1D::new`]); on an axis that is not, the result is unspecified but no
//! index goes out of bounds.

use std::cell::Cell;

/// What an interpolation returns outside the breakpoints (module documentation).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum Extrapolation {
    /// Hold the end value.
    Clamp,
    /// Continue the end segment's straight line.
    Linear,
    /// No value (`None`).
    Reject,
}

/// Where an argument falls: `value = v[index] + (v[index + 1] − v[index]) · t`, read as
/// `v[index]` when t = 0 (then `index` may be the last breakpoint).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Segment {
    /// Index of the segment's first breakpoint.
    pub index: usize,
    /// Position in the segment: 0 at `x[index]`, 1 at `x[index + 1]` (outside [0, 1] only
    /// under [`Extrapolation::Linear`]).
    pub t: f64,
}

impl Segment {
    /// The segment at breakpoint `index` itself (t = 0).
    const fn at(index: usize) -> Self {
        Segment { index, t: 0.0 }
    }

    /// The value of the column `v` (tabulated over the axis the segment was found on) here.
    /// `v` must be as long as the axis.
    #[inline]
    pub fn value(&self, v: &[f64]) -> f64 {
        if self.t == 0.0 {
            v[self.index]
        } else {
            lerp(v[self.index], v[self.index + 1], self.t)
        }
    }
}

/// `v0 + (v1 − v0) · t`, and `v0` exactly for t = 0.
#[inline]
pub fn lerp(v0: f64, v1: f64, t: f64) -> f64 {
    if t == 0.0 { v0 } else { v0 + (v1 - v0) * t }
}

/// The segment of `q` on the axis `x` under `policy`, by binary search; `None` for a NaN or
/// rejected argument or an empty axis (module documentation).
#[inline]
pub fn segment(x: &[f64], q: f64, policy: Extrapolation) -> Option<Segment> {
    segment_with(x, q, policy, |x| x.partition_point(|&xi| xi <= q) - 1)
}

/// [`segment`], the same result, searched from `hint` (the segment of the previous call,
/// updated when q is strictly inside the axis).
#[inline]
pub fn segment_near(
    x: &[f64],
    q: f64,
    policy: Extrapolation,
    hint: &Cell<usize>,
) -> Option<Segment> {
    segment_with(x, q, policy, |x| cell_near(x, q, hint))
}

/// y(q) over the breakpoints `x` under `policy` (binary search); `None` as [`segment`], or
/// when `y` is not as long as `x`.
///
/// ```
/// use edl_core::interpolation::{Extrapolation, interpolate};
///
/// let (x, y) = ([0.0, 10.0, 20.0], [1.0, 3.0, 4.0]);
/// assert_eq!(interpolate(&x, &y, 5.0, Extrapolation::Clamp), Some(2.0));
/// // outside the breakpoints, each policy says what it does:
/// assert_eq!(interpolate(&x, &y, 40.0, Extrapolation::Clamp), Some(4.0)); // end value held
/// assert_eq!(interpolate(&x, &y, 40.0, Extrapolation::Linear), Some(6.0)); // end segment continued
/// assert_eq!(interpolate(&x, &y, 40.0, Extrapolation::Reject), None);
/// assert_eq!(interpolate(&x, &y[..2], 5.0, Extrapolation::Clamp), None); // lengths differ
/// ```
#[inline]
pub fn interpolate(x: &[f64], y: &[f64], q: f64, policy: Extrapolation) -> Option<f64> {
    if x.len() != y.len() {
        return None;
    }
    segment(x, q, policy).map(|s| s.value(y))
}

/// [`interpolate`], the same value, with the segment found from `hint` ([`segment_near`]).
#[inline]
pub fn interpolate_near(
    x: &[f64],
    y: &[f64],
    q: f64,
    policy: Extrapolation,
    hint: &Cell<usize>,
) -> Option<f64> {
    if x.len() != y.len() {
        return None;
    }
    segment_near(x, q, policy, hint).map(|s| s.value(y))
}

/// The segment of `q` under `policy`, `inner` giving the i with x\[i\] ≤ q < x\[i + 1\] for q
/// strictly inside the axis (which then has at least two breakpoints).
#[inline(always)]
fn segment_with(
    x: &[f64],
    q: f64,
    policy: Extrapolation,
    inner: impl FnOnce(&[f64]) -> usize,
) -> Option<Segment> {
    let n = x.len();
    if n < 2 {
        return match x.first() {
            Some(&x0) if !q.is_nan() && (policy != Extrapolation::Reject || q == x0) => {
                Some(Segment::at(0))
            }
            _ => None,
        };
    }
    let last = n - 1;
    // The usual case first: strictly inside (false for NaN).
    if q > x[0] && q < x[last] {
        let i = inner(x);
        return Some(Segment {
            index: i,
            t: (q - x[i]) / (x[i + 1] - x[i]),
        });
    }
    if q.is_nan() {
        None
    } else if q <= x[0] {
        outside(x, q, policy, 0, 0, q < x[0])
    } else {
        outside(x, q, policy, last, last - 1, q > x[last])
    }
}

/// The segment of `q` at or beyond the end breakpoint `end` of an axis of at least two
/// breakpoints, whose end segment starts at `first` (`beyond`: q ≠ x\[end\]).
#[inline]
fn outside(
    x: &[f64],
    q: f64,
    policy: Extrapolation,
    end: usize,
    first: usize,
    beyond: bool,
) -> Option<Segment> {
    if !beyond {
        return Some(Segment::at(end));
    }
    match policy {
        Extrapolation::Clamp => Some(Segment::at(end)),
        Extrapolation::Reject => None,
        Extrapolation::Linear => q.is_finite().then(|| Segment {
            index: first,
            t: (q - x[first]) / (x[first + 1] - x[first]),
        }),
    }
}

/// The cell i with `x[i] <= q < x[i + 1]` of a strictly increasing axis `x` (at least two
/// breakpoints) for `x[0] < q < x[n − 1]`, found from `hint`, the cell of the previous call
/// (updated): along a trajectory the next argument lies in the same cell or a neighbour, so
/// the usual call needs no search; otherwise a binary search. The cell is unique, so the
/// result is the binary search's whatever the hint.
#[inline]
pub fn cell_near(x: &[f64], q: f64, hint: &Cell<usize>) -> usize {
    let last = x.len() - 2;
    let i = hint.get().min(last);
    let j = if q < x[i] {
        if i > 0 && q >= x[i - 1] {
            i - 1
        } else {
            x.partition_point(|&xi| xi <= q) - 1
        }
    } else if q >= x[i + 1] {
        if i < last && q < x[i + 2] {
            i + 1
        } else {
            x.partition_point(|&xi| xi <= q) - 1
        }
    } else {
        i
    };
    hint.set(j);
    j
}

#[cfg(test)]
mod tests {
    use super::*;
    use Extrapolation::{Clamp, Linear, Reject};

    const X: [f64; 3] = [0.0, 1.0, 3.0];
    const Y: [f64; 3] = [2.0, 4.0, 0.0];

    #[test]
    fn inside_is_the_formula_and_breakpoints_are_exact() {
        for policy in [Clamp, Linear, Reject] {
            // 2 + (4 − 2)·0.25 = 2.5; on [1, 3]: 4 + (0 − 4)·(2 − 1)/2 = 2.
            assert_eq!(interpolate(&X, &Y, 0.25, policy), Some(2.5));
            assert_eq!(interpolate(&X, &Y, 2.0, policy), Some(2.0));
            for (x, y) in X.iter().zip(Y) {
                assert_eq!(interpolate(&X, &Y, *x, policy), Some(y));
            }
        }
    }

    #[test]
    fn policies_outside() {
        assert_eq!(interpolate(&X, &Y, -1.0, Clamp), Some(2.0));
        assert_eq!(interpolate(&X, &Y, 5.0, Clamp), Some(0.0));
        assert_eq!(interpolate(&X, &Y, f64::INFINITY, Clamp), Some(0.0));
        assert_eq!(interpolate(&X, &Y, f64::NEG_INFINITY, Clamp), Some(2.0));
        // Slopes 2 before and −2 after: 2 − 2 = 0 at −1; 0 − 2·2 = −4 at 5.
        assert_eq!(interpolate(&X, &Y, -1.0, Linear), Some(0.0));
        assert_eq!(interpolate(&X, &Y, 5.0, Linear), Some(-4.0));
        assert_eq!(interpolate(&X, &Y, f64::INFINITY, Linear), None);
        assert_eq!(interpolate(&X, &Y, -1e-12, Reject), None);
        assert_eq!(interpolate(&X, &Y, 3.0 + 1e-12, Reject), None);
    }

    #[test]
    fn degenerate_inputs_give_none_or_a_constant() {
        for policy in [Clamp, Linear, Reject] {
            assert_eq!(interpolate(&X, &Y, f64::NAN, policy), None);
            assert_eq!(interpolate(&[], &[], 1.0, policy), None);
            assert_eq!(interpolate(&X, &Y[..2], 0.5, policy), None);
            assert_eq!(interpolate(&[1.0], &[7.0], 1.0, policy), Some(7.0));
        }
        assert_eq!(interpolate(&[1.0], &[7.0], -4.0, Clamp), Some(7.0));
        assert_eq!(interpolate(&[1.0], &[7.0], 9.0, Linear), Some(7.0));
        assert_eq!(interpolate(&[1.0], &[7.0], 9.0, Reject), None);
    }

    #[test]
    fn hinted_search_is_the_binary_search() {
        let x: Vec<f64> = (0..40).map(|k| f64::from(k * k) * 0.37).collect();
        let y: Vec<f64> = x.iter().map(|v| v.sin()).collect();
        let hint = Cell::new(17);
        for k in 0..2_000 {
            let q = -10.0 + f64::from(k) * 0.31 * ((k % 7) as f64 - 2.0).abs();
            for policy in [Clamp, Linear, Reject] {
                assert_eq!(
                    segment_near(&x, q, policy, &hint),
                    segment(&x, q, policy),
                    "q = {q}"
                );
                assert_eq!(
                    interpolate_near(&x, &y, q, policy, &hint),
                    interpolate(&x, &y, q, policy)
                );
            }
        }
    }
}
