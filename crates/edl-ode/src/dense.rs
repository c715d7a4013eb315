//! One accepted step and its continuous extension ("dense output").

use nalgebra::SVector;

/// The continuous extension of one step, by method. Private: the observer only sees
/// [`DenseStep::interpolate`]. All variants borrow the integrator's work arrays (no copy, no
/// allocation) and are dispatched by `match` (no `dyn`).
#[derive(Clone, Copy, Debug)]
pub(crate) enum Interpolant<'a, const N: usize> {
    /// Cubic Hermite through (y0, f0) and (y1, f1) (Rk4), 3rd order.
    Hermite {
        h: f64,
        y0: &'a SVector<f64, N>,
        y1: &'a SVector<f64, N>,
        f0: &'a SVector<f64, N>,
        f1: &'a SVector<f64, N>,
    },
    /// Hairer's CONTD5 for DOPRI5, 4th order: with s = (t − t_old)/h, s1 = 1 − s,
    /// y = r1 + s (r2 + s1 (r3 + s (r4 + s1 r5))).
    Dopri5(&'a crate::dopri5::Dopri5Dense<'a, N>),
    /// Hairer's CONTD8 for DOP853, 7th order: with s and s1 as above,
    /// y = r1 + s (r2 + s1 (r3 + s (r4 + s1 (r5 + s (r6 + s1 (r7 + s r8)))))).
    Dop853(&'a crate::dop853::Dop853Dense<'a, N>),
    /// Newton form through the backward differences of the BDF/NDF method (order k, step h,
    /// ending at t_new): y(t) = D0 + Σ_{j=1..k} D_j Π_{i=0..j-1} (t − t_new + i h)/((i + 1) h).
    Bdf {
        t_new: f64,
        h: f64,
        order: usize,
        d: &'a [SVector<f64, N>],
    },
}

impl<const N: usize> Interpolant<'_, N> {
    /// The right-hand-side evaluations this interpolant made on demand (DOP853's three extra
    /// stages, once built; none for the others), to be added to the work counters.
    #[inline(always)]
    pub(crate) fn evaluations(&self) -> u64 {
        match self {
            Interpolant::Dop853(lazy) => lazy.evaluations.get(),
            _ => 0,
        }
    }
}

/// One accepted step handed to the observer, with its continuous extension.
///
/// The interpolant is the method's own: 4th order for Dopri5, 7th order for Dop853, the
/// backward-difference polynomial of the current order for Bdf, and a cubic Hermite
/// (3rd order, using the derivatives at both ends) for Rk4.
#[derive(Clone, Copy, Debug)]
pub struct DenseStep<'a, const N: usize> {
    pub(crate) t_start: f64,
    pub(crate) t_end: f64,
    pub(crate) y_start: SVector<f64, N>,
    pub(crate) y_end: SVector<f64, N>,
    pub(crate) interp: Interpolant<'a, N>,
}

impl<const N: usize> DenseStep<'_, N> {
    /// Start of the step \[s\].
    pub fn t_start(&self) -> f64 {
        self.t_start
    }

    /// End of the step \[s\]: the event time if a Stop event cut the step.
    pub fn t_end(&self) -> f64 {
        self.t_end
    }

    /// State at [`Self::t_start`].
    pub fn y_start(&self) -> &SVector<f64, N> {
        &self.y_start
    }

    /// State at [`Self::t_end`].
    pub fn y_end(&self) -> &SVector<f64, N> {
        &self.y_end
    }

    /// The continuous extension at `t`, for `t` in `[t_start, t_end]` (outside that interval it
    /// extrapolates the step's polynomial, which is seldom what you want).
    pub fn interpolate(&self, t: f64) -> SVector<f64, N> {
        match self.interp {
            Interpolant::Hermite { h, y0, y1, f0, f1 } => {
                hermite(t, self.t_start, h, [y0, y1, f0, f1])
            }
            Interpolant::Dopri5(lazy) => contd5(lazy.coefficients(), (t - self.t_start) / lazy.h),
            Interpolant::Dop853(lazy) => contd8(lazy.coefficients(), (t - self.t_start) / lazy.h),
            Interpolant::Bdf { t_new, h, order, d } => newton(t, t_new, h, &d[..=order]),
        }
    }

    /// The step kept past the observer's call: the same interpolant, owned (for an observer
    /// that looks back one step, as a search for a maximum between two steps' ends does).
    /// DOP853's interpolant is built first (its three extra evaluations counted as usual).
    pub fn store(&self) -> StoredStep<N> {
        let interp = match self.interp {
            Interpolant::Hermite { h, y0, y1, f0, f1 } => StoredInterpolant::Hermite {
                h,
                ends: [*y0, *y1, *f0, *f1],
            },
            Interpolant::Dopri5(lazy) => StoredInterpolant::Dopri5(lazy.to_owned()),
            Interpolant::Dop853(lazy) => StoredInterpolant::Dop853 {
                h: lazy.h,
                r: *lazy.coefficients(),
            },
            Interpolant::Bdf { t_new, h, order, d } => {
                let mut kept = [SVector::zeros(); BDF_TERMS];
                let n = d.len().min(order + 1).min(BDF_TERMS);
                kept[..n].copy_from_slice(&d[..n]);
                StoredInterpolant::Bdf {
                    t_new,
                    h,
                    terms: n,
                    d: kept,
                }
            }
        };
        StoredStep {
            t_start: self.t_start,
            t_end: self.t_end,
            interp,
        }
    }

    /// [`DenseStep::store`] into `slot`, in place of the step it holds: a Dopri5 step over a
    /// Dopri5 step copies only the stages (an observer that keeps every step pays for one copy).
    pub fn store_into(&self, slot: &mut Option<StoredStep<N>>) {
        if let (
            Some(StoredStep {
                t_start,
                t_end,
                interp: StoredInterpolant::Dopri5(kept),
            }),
            Interpolant::Dopri5(dense),
        ) = (slot.as_mut(), self.interp)
        {
            *t_start = self.t_start;
            *t_end = self.t_end;
            kept.assign(dense);
        } else {
            *slot = Some(self.store());
        }
    }

    /// The same step, ending at `t` (a Stop event) with state `y`.
    pub(crate) fn cut(&self, t: f64, y: SVector<f64, N>) -> Self {
        let mut s = *self;
        s.t_end = t;
        s.y_end = y;
        s
    }
}

/// The most backward differences a BDF interpolant uses (order 5 and D0).
const BDF_TERMS: usize = 6;

/// Cubic Hermite through (y0, f0) at `t0` and (y1, f1) at `t0 + h`: Hairer, Nørsett & Wanner,
/// *Solving ODEs I*, eq. (II.6.7).
#[inline]
fn hermite<const N: usize>(
    t: f64,
    t0: f64,
    h: f64,
    [y0, y1, f0, f1]: [&SVector<f64, N>; 4],
) -> SVector<f64, N> {
    let th = (t - t0) / h;
    let th1 = th - 1.0;
    let dy = y1 - y0;
    y0 + dy * th + (dy * (1.0 - 2.0 * th) + f0 * (th1 * h) + f1 * (th * h)) * (th * th1)
}

/// CONTD5 at s = (t − t_old)/h: y = r1 + s (r2 + s1 (r3 + s (r4 + s1 r5))), s1 = 1 − s.
#[inline]
fn contd5<const N: usize>(r: &[SVector<f64, N>; 5], s: f64) -> SVector<f64, N> {
    let s1 = 1.0 - s;
    let mut y = r[4] * s1 + r[3];
    y = y * s + r[2];
    y = y * s1 + r[1];
    y * s + r[0]
}

/// CONTD8 at s: y = r1 + s (r2 + s1 (r3 + s (r4 + s1 (r5 + s (r6 + s1 (r7 + s r8)))))).
#[inline]
fn contd8<const N: usize>(r: &[SVector<f64, N>; 8], s: f64) -> SVector<f64, N> {
    let s1 = 1.0 - s;
    let mut y = r[7] * s + r[6];
    y = y * s1 + r[5];
    y = y * s + r[4];
    y = y * s1 + r[3];
    y = y * s + r[2];
    y = y * s1 + r[1];
    y * s + r[0]
}

/// The Newton form through the backward differences `d` of a BDF step ending at `t_new`:
/// y(t) = D0 + Σ_{j≥1} D_j Π_{i<j} (t − t_new + i h)/((i + 1) h).
#[inline]
fn newton<const N: usize>(t: f64, t_new: f64, h: f64, d: &[SVector<f64, N>]) -> SVector<f64, N> {
    let mut y = d[0];
    let mut p = 1.0;
    for (j, dj) in d.iter().enumerate().skip(1) {
        let i = (j - 1) as f64;
        p *= (t - (t_new - i * h)) / ((i + 1.0) * h);
        y += dj * p;
    }
    y
}

/// The owned interpolant of a [`StoredStep`].
#[derive(Clone, Debug)]
enum StoredInterpolant<const N: usize> {
    /// y0, y1, f0, f1.
    Hermite {
        h: f64,
        ends: [SVector<f64, N>; 4],
    },
    Dopri5(crate::dopri5::Dopri5Stages<N>),
    Dop853 {
        h: f64,
        r: [SVector<f64, N>; 8],
    },
    Bdf {
        t_new: f64,
        h: f64,
        /// The number of differences used (order + 1).
        terms: usize,
        d: [SVector<f64, N>; BDF_TERMS],
    },
}

/// An accepted step kept after the observer has returned ([`DenseStep::store`]): its span and
/// its continuous extension, the same values as the [`DenseStep`]'s.
#[derive(Clone, Debug)]
pub struct StoredStep<const N: usize> {
    t_start: f64,
    t_end: f64,
    interp: StoredInterpolant<N>,
}

impl<const N: usize> StoredStep<N> {
    /// Start of the step \[s\].
    pub fn t_start(&self) -> f64 {
        self.t_start
    }

    /// End of the step \[s\] (the event time if a Stop event cut it).
    pub fn t_end(&self) -> f64 {
        self.t_end
    }

    /// The continuous extension at `t` ([`DenseStep::interpolate`]).
    pub fn interpolate(&self, t: f64) -> SVector<f64, N> {
        match &self.interp {
            StoredInterpolant::Hermite {
                h,
                ends: [y0, y1, f0, f1],
            } => hermite(t, self.t_start, *h, [y0, y1, f0, f1]),
            StoredInterpolant::Dopri5(stages) => {
                contd5(stages.coefficients(), (t - self.t_start) / stages.h)
            }
            StoredInterpolant::Dop853 { h, r } => contd8(r, (t - self.t_start) / h),
            StoredInterpolant::Bdf { t_new, h, terms, d } => newton(t, *t_new, *h, &d[..*terms]),
        }
    }
}
