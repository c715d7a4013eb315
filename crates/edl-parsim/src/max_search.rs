//! The maximum of a smooth function on a bracket, without derivatives: Brent's method (R. P.
//! Brent, *Algorithms for Minimization without Derivatives*, Prentice-Hall 1973, ch. 5), here
//! for a maximum.
//!
//! Each iteration fits a parabola through the three best points (x, w, v) and steps to its
//! vertex, u = x − ½·[(x−w)²(f(x)−f(v)) − (x−v)²(f(x)−f(w))] / [(x−w)(f(x)−f(v)) −
//! (x−v)(f(x)−f(w))], when that vertex lies inside the bracket and the step is less than half the
//! step before last; otherwise it takes a golden-section step (the fraction (3 − √5)/2 of the
//! larger part of the bracket). Near a smooth maximum the parabolic steps converge
//! superlinearly (order ≈ 1.32), so the search ends after about 8 evaluations where the golden
//! section alone needs 34 for the same bracket; the golden steps keep the worst case linear.
//!
//! Started from three samples already known around the maximum (two steps' ends and the end
//! between them, the middle one the highest), the first step is their parabola's vertex.
//!
//! It ends when the bracket is below `1e-7·(b − a)` (plus a few ulps of t), as the
//! golden-section search ParSim used before, or after [`MAX_SEARCH_ITERATIONS`]. Written here
//! rather than taken from a crate: the function returns a second value (the altitude) that
//! must come from the same evaluation as the best value, and the search must neither allocate
//! nor fail (a non-finite value only ends the parabolic steps).

/// Most iterations: every golden step shrinks the bracket by 0.618 at least, so 100 reach
/// 1e-21 of it, far below the tolerance; the count only ends a search whose tolerance has
/// underflowed (a step of 1e-300 s) or that rounding keeps from shrinking.
pub(crate) const MAX_SEARCH_ITERATIONS: u32 = 100;

/// (3 − √5)/2: the golden-section fraction.
const GOLDEN: f64 = 0.381_966_011_250_105_1;

/// A point of the search: abscissa, value, and the value's companion (the altitude).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Point {
    pub(crate) t: f64,
    pub(crate) value: f64,
    pub(crate) companion: f64,
}

/// The maximum of `f` on `[a, b]`; `f(t)` gives (value, companion). Returns (t, value,
/// companion) of the best point evaluated.
///
/// `known`: three points already evaluated, the bracket's ends and one inside above both (two
/// steps' samples around a sampled maximum). The search then starts from them, its first step
/// the vertex of their parabola, instead of from one golden-section point.
pub(crate) fn brent_max(
    mut f: impl FnMut(f64) -> (f64, f64),
    a: f64,
    b: f64,
    known: Option<[Point; 3]>,
) -> (f64, f64, f64) {
    let eval = |f: &mut dyn FnMut(f64) -> (f64, f64), t: f64| {
        let (value, companion) = f(t);
        Point {
            t,
            value,
            companion,
        }
    };
    let (mut lo, mut hi) = (a, b);
    let tol_abs = 0.25e-7 * (b - a);
    // the last step and the one before it
    let (mut d, mut e) = (0.0_f64, 0.0_f64);
    let (mut x, mut w, mut v) = match known {
        Some([left, inner, right])
            if left.t == a
                && right.t == b
                && a < inner.t
                && inner.t < b
                && inner.value >= left.value
                && inner.value >= right.value =>
        {
            // a parabolic first step is allowed: the step "before last" is the bracket
            e = b - a;
            if left.value >= right.value {
                (inner, left, right)
            } else {
                (inner, right, left)
            }
        }
        _ => {
            let x = eval(&mut f, lo + GOLDEN * (hi - lo));
            (x, x, x)
        }
    };
    for _ in 0..MAX_SEARCH_ITERATIONS {
        let m = 0.5 * (lo + hi);
        let tol1 = 2.0 * f64::EPSILON * x.t.abs() + tol_abs;
        let tol2 = 2.0 * tol1;
        if (x.t - m).abs() <= tol2 - 0.5 * (hi - lo) {
            break;
        }
        let mut golden = true;
        if e.abs() > tol1 {
            // the parabola's vertex as x + p/q (written for a maximum: values negated)
            let r = (x.t - w.t) * (v.value - x.value);
            let q = (x.t - v.t) * (w.value - x.value);
            let mut p = (x.t - v.t) * q - (x.t - w.t) * r;
            let mut q = 2.0 * (q - r);
            if q > 0.0 {
                p = -p;
            } else {
                q = -q;
            }
            let before_last = e;
            // NaN in p or q fails every test: a golden step
            if p.abs() < (0.5 * q * before_last).abs() && p > q * (lo - x.t) && p < q * (hi - x.t) {
                e = d;
                d = p / q;
                let u = x.t + d;
                if u - lo < tol2 || hi - u < tol2 {
                    d = tol1.copysign(m - x.t);
                }
                golden = false;
            }
        }
        if golden {
            e = if x.t >= m { lo - x.t } else { hi - x.t };
            d = GOLDEN * e;
        }
        let ut = if d.abs() >= tol1 {
            x.t + d
        } else {
            x.t + tol1.copysign(d)
        };
        let u = eval(&mut f, ut);
        if u.value >= x.value {
            if u.t >= x.t {
                lo = x.t;
            } else {
                hi = x.t;
            }
            v = w;
            w = x;
            x = u;
        } else {
            if u.t < x.t {
                lo = u.t;
            } else {
                hi = u.t;
            }
            if u.value >= w.value || w.t == x.t {
                v = w;
                w = u;
            } else if u.value >= v.value || v.t == x.t || v.t == w.t {
                v = u;
            }
        }
    }
    (x.t, x.value, x.companion)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A bracket whose tolerance cannot be reached (two adjacent doubles) ends; so do a
    /// zero-width and an infinite bracket.
    #[test]
    fn the_search_ends_on_degenerate_brackets() {
        let a = 1.0_f64;
        let b = a.next_up();
        let (t, v, _) = brent_max(|t| (-(t - a).powi(2), 0.0), a, b, None);
        assert!(t == a || t == b);
        assert!(v <= 0.0);
        assert_eq!(brent_max(|_| (1.0, 0.0), 5.0, 5.0, None).1, 1.0);
        let _ = brent_max(|t| (t, 0.0), 0.0, f64::INFINITY, None);
        let _ = brent_max(|_| (f64::NAN, 0.0), 0.0, 1.0, None);
    }

    /// A parabola is found exactly by the parabolic step; the companion comes from the best
    /// point's evaluation.
    #[test]
    fn a_parabola_s_vertex_is_found_to_the_tolerance() {
        let mut calls = 0;
        let (t, v, h) = brent_max(
            |t| {
                calls += 1;
                (1.0 - (t - 0.3).powi(2), 7.0 * t)
            },
            0.0,
            1.0,
            None,
        );
        assert!((t - 0.3).abs() < 1e-7, "t = {t}");
        assert!((v - 1.0).abs() < 1e-14);
        assert_eq!(h, 7.0 * t);
        assert!(calls <= 12, "{calls} evaluations");
    }

    /// A smooth, asymmetric maximum: sin on [0, 3] (maximum at π/2) and t·e^(−t) on [0, 4]
    /// (maximum 1/e at t = 1), each to 1e-7 of the bracket in t and 1e-14 in the value, in at
    /// most 20 evaluations (the golden section alone needs 36).
    #[test]
    fn smooth_maxima_are_found_in_few_evaluations() {
        for (f, a, b, t_max, v_max) in [
            (
                (|t: f64| t.sin()) as fn(f64) -> f64,
                0.0,
                3.0,
                std::f64::consts::FRAC_PI_2,
                1.0,
            ),
            (|t: f64| t * (-t).exp(), 0.0, 4.0, 1.0, (-1.0_f64).exp()),
        ] {
            let mut calls = 0;
            let (t, v, _) = brent_max(
                |t| {
                    calls += 1;
                    (f(t), 0.0)
                },
                a,
                b,
                None,
            );
            assert!((t - t_max).abs() < 1e-7 * (b - a), "t = {t}, {t_max}");
            assert!((v - v_max).abs() < 1e-14, "v = {v}, {v_max}");
            assert!(calls <= 20, "{calls} evaluations");
        }
    }

    /// A maximum at the end of the bracket (a monotonic function) is approached to the
    /// tolerance.
    #[test]
    fn an_end_maximum_is_approached() {
        let (t, v, _) = brent_max(|t| (t, 0.0), 0.0, 1.0, None);
        assert!(1.0 - t < 1e-6 && v == t, "t = {t}");
    }

    /// Started from three known samples around the maximum (the two steps' ends and the
    /// sample between them), the search finds the same maxima to the same tolerance in fewer
    /// evaluations, and a known inner point that stays the best is returned with its companion.
    #[test]
    fn known_samples_start_the_search_closer() {
        let point = |f: fn(f64) -> f64, t: f64| Point {
            t,
            value: f(t),
            companion: -t,
        };
        for (f, a, m, b, t_max) in [
            (
                (|t: f64| t.sin()) as fn(f64) -> f64,
                1.0,
                1.4,
                2.3,
                std::f64::consts::FRAC_PI_2,
            ),
            (|t: f64| t * (-t).exp(), 0.5, 1.1, 1.8, 1.0),
        ] {
            let count = |known| {
                let mut calls = 0;
                let (t, v, h) = brent_max(
                    |t| {
                        calls += 1;
                        (f(t), -t)
                    },
                    a,
                    b,
                    known,
                );
                assert!((t - t_max).abs() < 1e-7 * (b - a), "t = {t}, {t_max}");
                assert!((v - f(t_max)).abs() < 1e-14, "v = {v}");
                assert_eq!(h, -t);
                calls
            };
            let cold = count(None);
            let warm = count(Some([point(f, a), point(f, m), point(f, b)]));
            println!("{cold} evaluations from a golden point, {warm} from the samples");
            assert!(warm < cold, "{warm} vs {cold}");
        }
        // a flat top: the known inner point is the answer, with its own companion
        let (t, v, h) = brent_max(
            |t| (1.0, 10.0 * t),
            0.0,
            1.0,
            Some([
                Point {
                    t: 0.0,
                    value: 1.0,
                    companion: 0.0,
                },
                Point {
                    t: 0.5,
                    value: 1.0,
                    companion: 5.0,
                },
                Point {
                    t: 1.0,
                    value: 1.0,
                    companion: 10.0,
                },
            ]),
        );
        assert_eq!(v, 1.0);
        assert_eq!(h, 10.0 * t);
    }
}
