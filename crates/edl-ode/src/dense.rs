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
                let th = (t - self.t_start) / h;
                let th1 = th - 1.0;
                let dy = y1 - y0;
                // Hairer, Nørsett & Wanner, Solving ODEs I, eq. (II.6.7).
                y0 + dy * th + (dy * (1.0 - 2.0 * th) + f0 * (th1 * h) + f1 * (th * h)) * (th * th1)
            }
            Interpolant::Dopri5(lazy) => {
                let r = lazy.coefficients();
                let s = (t - self.t_start) / lazy.h;
                let s1 = 1.0 - s;
                let mut y = r[4] * s1 + r[3];
                y = y * s + r[2];
                y = y * s1 + r[1];
                y * s + r[0]
            }
            Interpolant::Dop853(lazy) => {
                let r = lazy.coefficients();
                let s = (t - self.t_start) / lazy.h;
                let s1 = 1.0 - s;
                let mut y = r[7] * s + r[6];
                y = y * s1 + r[5];
                y = y * s + r[4];
                y = y * s1 + r[3];
                y = y * s + r[2];
                y = y * s1 + r[1];
                y * s + r[0]
            }
            Interpolant::Bdf { t_new, h, order, d } => {
                let mut y = d[0];
                let mut p = 1.0;
                for (j, dj) in d.iter().enumerate().take(order + 1).skip(1) {
                    let i = (j - 1) as f64;
                    p *= (t - (t_new - i * h)) / ((i + 1.0) * h);
                    y += dj * p;
                }
                y
            }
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
