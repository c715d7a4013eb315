//! Output grids.

/// Most rounding corrections of the first and last grid index in [`grid_times_in`].
const MAX_CORRECTIONS: u32 = 8;

/// Output grid helper: the times `t0 + i·dt` (computed by multiplication, never accumulated) lying
/// in `(a, b]`, and `t_end` always (when it lies in `(a, b]`).
///
/// Call it from the observer with `a = step.t_start()`, `b = step.t_end()` and interpolate the
/// step at each time: over the steps of an integration from `t0` to `t_end` every grid time is
/// produced exactly once, and `t_end` last. `t0` itself is never produced (it precedes every
/// step): write the initial state yourself.
///
/// The grid runs in the direction of integration (`t_end < t0`: the times `t0 − i·|dt|`, and
/// "`(a, b]`" is understood along that direction). A grid time within `1e-9·|dt|` of `t_end` is
/// merged into `t_end`, so that `t_end` is never produced twice. A `dt` that is zero or not finite
/// gives `t_end` only.
pub fn grid_times_in(t0: f64, dt: f64, t_end: f64, a: f64, b: f64) -> impl Iterator<Item = f64> {
    let dir = if t_end >= t0 { 1.0 } else { -1.0 };
    let step = dt.abs();
    // Work in the forward coordinate s = dir·(t − t0).
    let sa = dir * (a - t0);
    let sb = dir * (b - t0);
    let se = dir * (t_end - t0);
    let (first, last) = if step.is_finite() && step > 0.0 && sb > sa {
        let last_s = sb.min(se - 1e-9 * step);
        // The floor is off by at most an ulp or two: a few corrections suffice (bounded, so
        // that a grid time lost in the rounding of huge indices cannot loop for ever; the
        // final test then gives an empty range).
        let mut first = (sa / step).floor().max(0.0) as u64;
        for _ in 0..MAX_CORRECTIONS {
            if first as f64 * step > sa {
                break;
            }
            first = first.saturating_add(1);
        }
        let mut last = (last_s / step).floor().max(0.0) as u64;
        for _ in 0..MAX_CORRECTIONS {
            if !(last as f64 * step > last_s && last > 0) {
                break;
            }
            last -= 1;
        }
        if first as f64 * step <= sa || last as f64 * step > last_s || last < first {
            (1, 0)
        } else {
            (first, last)
        }
    } else {
        (1, 0)
    };
    let end = if se > sa && se <= sb {
        Some(t_end)
    } else {
        None
    };
    (first..=last)
        .map(move |i| t0 + dir * (i as f64) * step)
        .chain(end)
}
