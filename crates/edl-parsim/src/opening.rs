//! Opening models, in one place: the case-file type [`Inflation`] and its validation, how a
//! canopy's drag area grows over one transition (from line stretch, or from a reefed area at a
//! disreef: [`crate::reefing`]), and which force is reported as its load. A new model is a
//! variant of [`Inflation`] with its parameters' ranges in `Inflation::validate` and its
//! transition in `Inflation::transition` and `Inflation::after`; the stage state machine
//! (`src/stages.rs`) and the reefing sequence only call these.
//!
//! Notation: τ = t − t_ls, the time since line stretch; CdS0 = C_D(M)·S0 the steady drag area
//! (C_D(M) = `cd0`·`cd_mach_factor`(M)); q = ½ρV²; the drag that acts on the body in the
//! equations of motion is F(t) = q(t)·CdS(t), along −V.
//!
//! ## `Instant`
//! CdS(τ) = CdS0 for τ ≥ 0. Reported load = F. (Not a physical opening; for analytic checks.)
//!
//! ## `Paper` (section II of the source paper)
//! The paper: "Linear Parachute inflation model (linear increase of parachute area over time)",
//! "Constant C_D with parachute inflation", and "The shock load coefficient (C_k) is taken into
//! account by multiplying the forces during inflation with a symmetric triangular function. The
//! peak of the triangle equals the shock load coefficient in height and inflation time
//! respectively"; the forces are recomputed after the integration.
//!
//! edl reads this as follows (τ_i = `inflation_time_s`, C_k = `shock_load_factor`):
//!
//! - equations of motion: CdS(τ) = CdS0·τ/τ_i for 0 ≤ τ ≤ τ_i, CdS0 after — the linear
//!   area growth; C_k does **not** act on the trajectory;
//! - reported load: L(τ) = F(τ)·m(τ) with the symmetric triangle
//!   m(τ) = 1 + (C_k − 1)·(1 − |τ − τ_i|/τ_i) for 0 ≤ τ ≤ 2τ_i, 1 otherwise:
//!   its apex, of height C_k, sits at τ = τ_i (full open) — "the peak equals C_k in height and
//!   \[the\] inflation time [in time], respectively" — so that the peak load is
//!   C_k·q(τ_i)·CdS0, the classical definition of the opening-load factor applied to the
//!   steady drag of the just-opened canopy (Knacke, *Parachute Recovery Systems Design
//!   Manual*, NWC TP 6575, 1992, ch. 5: F_o = C_k·q·C_D S_0).
//!
//! Why this reading. The text admits several readings; each was computed for the paper's own
//! two published opening loads, with the paper's inputs: ASPIRE SR01 (Table 4: 146.59 kN) and
//! the Stratos III main (section V.i: 3.3 kN). "ODE" is the drag area in the equations of
//! motion, "load" the reported force (values with ≈ from a side computation with a constant
//! density over the opening; the others are edl's):
//!
//! | ODE drag area | reported load | ASPIRE | Stratos III main |
//! |---|---|---|---|
//! | linear | ODE drag × (1 → C_k → 1, apex at τ_i/2, over τ_i) — the literal reading | 118.4 kN (−19 %) | ≈ 2.2 kN (−33 %) |
//! | linear | steady C_D S0 drag × (1 → C_k → 1, apex at τ_i/2) | 161.6 kN (+10 %) | ≈ 4.3 kN (+31 %) |
//! | **linear** | **ODE drag × (1 → C_k at τ_i → 1 at 2τ_i)** (edl) | **154.0 kN (+5.0 %)** | **3.15 kN (−4.5 %)** |
//! | linear | steady C_D S0 drag × (1 → C_k at τ_i → 1 at 2τ_i) | 154.0 kN (+5.0 %) | ≈ 3.29 kN (−0.3 %) |
//! | full from line stretch | drag × (1 → C_k → 1, apex at τ_i/2) | 151.0 kN (+3.0 %) | ≈ 3.10 kN (−6 %) |
//! | full × (1 → C_k → 1) inside the ODE | = ODE drag | 149.0 kN (+1.7 %) | ≈ 2.72 kN (−18 %) |
//!
//! edl ships the third: the paper's linear area in the trajectory, and a reported load that is
//! the drag actually acting times the triangle, with the apex where the paper's sentence puts
//! it. The fourth matches the Stratos III main better but reports the full-canopy drag at line
//! stretch, when the canopy has no area yet; the last two abandon the stated linear inflation.
//!
//! The literal reading has a flaw worth stating: the product (τ/τ_i)·m(τ) peaks at
//! τ = τ_i(1 + 2c)/(4c), c = C_k − 1, which lies beyond the inflation for C_k ≤ 1.5; the
//! multiplier then never raises the load above the linear-area drag at full open, i.e. C_k has
//! no effect at all for the usual values 1.05 … 1.5 (unit test
//! `literal_reading_has_no_effect_below_1_5`). edl therefore does not ship it.
//!
//! ## `FillTime` (Knacke; CPAS)
//! Fill time t_f given, or from the fill constant n and the nominal diameter D0 at the speed at
//! line stretch: t_f = n·D0/V_ls (Knacke 1992, ch. 5, "filling distance" n·D0 constant for a
//! canopy type). Drag area (the CPAS power-law inflation; E. S. Ray, "Reconstruction of Orion
//! Engineering Development Unit (EDU) Parachute Inflation Loads", AIAA 2013-1260):
//!
//! CdS(τ) = C_x·CdS0·(τ/t_f)^j for 0 ≤ τ ≤ t_f,
//!
//! j = 1 for ribbon and slotted canopies, j = 2 for solid cloth (Knacke's inflation curves); an
//! optional over-inflation C_x ≥ 1 (default 1) after which the drag area returns linearly to
//! CdS0 over `decay_time_s`. The reported load is the drag F(t) = q·CdS(t) that decelerates the
//! body (the finite-mass effect, the speed lost while inflating, is in the trajectory).
//!
//! ## One transition, from any drag area to another
//! Every model above is written for the opening from nothing to CdS0. A reefed canopy
//! ([`crate::reefing`]) makes further transitions, from the reefed fraction a0 of CdS0 to the
//! next one a1, at each disreef. With law(τ) the model's normalised shape (0 at τ = 0, 1 at
//! the end of its inflation or fill time: τ/τ_i for `Paper`, C_x·(τ/t_f)^j for `FillTime`, a
//! step for `Instant`), τ the time since the transition's start:
//!
//! CdS(τ)/CdS0 = a0 + (a1 − a0)·law(τ),
//!
//! and after a `FillTime` over-inflation (C_x > 1) the fraction returns linearly from
//! a0 + C_x·(a1 − a0) to a1 over `decay_time_s`. The opening at line stretch is the case
//! a0 = 0, a1 = 1 (or the first reefed fraction), computed with the same arithmetic, so an
//! unreefed stage gives the figures, bit for bit, of the formulas above. The drag area is
//! continuous at a transition's start for every model but `Instant`, which jumps by definition.
//! The reported load of a transition is as for the opening: `Paper`'s triangle m(τ), with τ
//! since the transition's start, multiplies the whole drag F = q·CdS (not only its increase);
//! `FillTime`'s and `Instant`'s load is the drag. A fill constant's time t_f = n·D0/V takes
//! the stage's nominal diameter D0 and the airspeed at the transition's start. A transition
//! that begins while another is in progress replaces it: the new one starts from the drag
//! area reached, and the previous one's load multiplier ends.

use edl_core::limits::Bounds;
use serde::{Deserialize, Serialize};

use crate::case::Stage;
use crate::error::{CaseError, SimError};
use crate::validate::{one_of, within};

/// Inflation, fill and over-inflation decay times.
pub(crate) const OPENING_TIME: Bounds = Bounds::closed(1e-3, 1e3, "s");
/// `Paper(shock_load_factor:)`.
pub(crate) const SHOCK_LOAD_FACTOR: Bounds = Bounds::closed(1.0, 10.0, "");
/// `FillTime(fill_constant:)`.
pub(crate) const FILL_CONSTANT: Bounds = Bounds::closed(0.1, 1e3, "");
/// `FillTime(exponent:)`.
pub(crate) const FILL_EXPONENT: Bounds = Bounds::closed(0.1, 10.0, "");
/// `overinflation.factor`.
pub(crate) const OVERINFLATION_FACTOR: Bounds = Bounds::closed(1.0, 10.0, "");

/// Opening (inflation) models; equations in the module documentation.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[non_exhaustive]
pub enum Inflation {
    /// The full drag area at line stretch (no inflation; for tests and very small canopies).
    Instant,
    /// The paper's model: drag area linear over `inflation_time_s`; the reported load is the
    /// drag times a triangle rising from 1 at line stretch to `shock_load_factor` at full open
    /// and back to 1 one inflation time later.
    Paper {
        /// Inflation time \[s\] (the paper's "deployment time" t_d).
        inflation_time_s: f64,
        /// Shock-load factor C_k \[-\].
        shock_load_factor: f64,
    },
    /// Knacke / CPAS: CdS(t) = C_x·CdS0·(t/t_f)^j over the fill time, then back to CdS0; the
    /// reported load is the drag that decelerates the body.
    FillTime {
        /// Fill time t_f \[s\]; give this or `fill_constant`.
        #[serde(default)]
        fill_time_s: Option<f64>,
        /// Fill constant n: t_f = n·D0/V at line stretch; give this or `fill_time_s`.
        #[serde(default)]
        fill_constant: Option<f64>,
        /// Exponent j: 1 for ribbon and slotted canopies, 2 for solid cloth (default 1).
        #[serde(default = "default_exponent")]
        exponent: f64,
        /// Over-inflation (default none).
        #[serde(default)]
        overinflation: Option<Overinflation>,
    },
}

fn default_exponent() -> f64 {
    1.0
}

/// Over-inflation of the fill-time model.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Overinflation {
    /// C_x: peak drag area over CdS0 at the end of the fill time \[-\], ≥ 1.
    pub factor: f64,
    /// Time for the drag area to return linearly from C_x·CdS0 to CdS0 \[s\].
    pub decay_time_s: f64,
}

/// The drag-area fraction a(t) = CdS(t)/CdS0 of one canopy in one phase.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum AreaLaw {
    /// Stowed, deploying, or released: no drag.
    Off,
    /// a = from + (to − from)·x^exponent, x = clamp((t − t0)/duration, 0, 1).
    Transition {
        t0: f64,
        duration: f64,
        exponent: f64,
        from: f64,
        to: f64,
    },
    /// a = the level (1: fully open; below 1: reefed).
    Steady(f64),
}

impl AreaLaw {
    /// The fraction of CdS0 at time `t`.
    #[inline]
    pub(crate) fn factor(&self, t: f64) -> f64 {
        match *self {
            AreaLaw::Off => 0.0,
            AreaLaw::Transition {
                t0,
                duration,
                exponent,
                from,
                to,
            } => {
                let x = ((t - t0) / duration).clamp(0.0, 1.0);
                let shape = if exponent == 1.0 {
                    x
                } else if exponent == 2.0 {
                    x * x
                } else {
                    x.powf(exponent)
                };
                from + (to - from) * shape
            }
            AreaLaw::Steady(level) => level,
        }
    }

    /// The rate da/dt at time `t` \[1/s\] (0 outside a transition; a `Transition` of exponent
    /// below 1 starts with an infinite slope: its rate is taken one part in 10⁹ of its
    /// duration in).
    #[inline]
    pub(crate) fn rate(&self, t: f64) -> f64 {
        match *self {
            AreaLaw::Transition {
                t0,
                duration,
                exponent,
                from,
                to,
            } => {
                let x = (t - t0) / duration;
                if !(0.0..1.0).contains(&x) {
                    return 0.0;
                }
                let slope = if exponent == 1.0 {
                    1.0
                } else {
                    exponent * x.max(1e-9).powf(exponent - 1.0)
                };
                (to - from) * slope / duration
            }
            AreaLaw::Off | AreaLaw::Steady(_) => 0.0,
        }
    }

    /// The duration of the transient, for the step-size limit (`None` when steady).
    pub(crate) fn transient_duration(&self) -> Option<f64> {
        match *self {
            AreaLaw::Transition { duration, .. } => Some(duration),
            AreaLaw::Off | AreaLaw::Steady(_) => None,
        }
    }
}

/// The `Paper` model's reported-load triangle of one transition, started at `t0`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Shock {
    pub t0: f64,
    pub inflation_time: f64,
    pub factor: f64,
}

impl Shock {
    /// The multiplier on the drag at `t` ([`paper_load_multiplier`]).
    #[inline]
    pub(crate) fn multiplier(&self, t: f64) -> f64 {
        paper_load_multiplier(t - self.t0, self.inflation_time, self.factor)
    }
}

/// The start of one transition of a canopy's drag-area fraction.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Transition {
    /// The law from the start on.
    pub law: AreaLaw,
    /// The reported-load multiplier (`Paper` only).
    pub shock: Option<Shock>,
    /// The inflation or fill time used \[s\] (0 for `Instant`: the transition ends at once).
    pub duration_s: f64,
    /// The fraction reached at the end of the inflation or fill time: the target, or above it
    /// after an over-inflation.
    pub peak_level: f64,
}

/// What follows a transition's end: an over-inflation's decay, or the steady target.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct AfterTransition {
    pub law: AreaLaw,
    /// The decay time \[s\] when the law is an over-inflation's decay.
    pub decay_s: Option<f64>,
}

impl Inflation {
    /// Rejects a parameter outside its range; `p` is the field path (`stages[1].inflation`).
    pub(crate) fn validate(&self, p: &str) -> Result<(), CaseError> {
        match self {
            Inflation::Instant => Ok(()),
            Inflation::Paper {
                inflation_time_s,
                shock_load_factor,
            } => {
                within(
                    &format!("{p}.inflation_time_s"),
                    *inflation_time_s,
                    OPENING_TIME,
                )?;
                within(
                    &format!("{p}.shock_load_factor"),
                    *shock_load_factor,
                    SHOCK_LOAD_FACTOR,
                )
            }
            Inflation::FillTime {
                fill_time_s,
                fill_constant,
                exponent,
                overinflation,
            } => {
                let (name, v) = one_of(
                    p,
                    ("fill_time_s", *fill_time_s),
                    ("fill_constant", *fill_constant),
                )?;
                let bounds = if name == "fill_time_s" {
                    OPENING_TIME
                } else {
                    FILL_CONSTANT
                };
                within(&format!("{p}.{name}"), v, bounds)?;
                within(&format!("{p}.exponent"), *exponent, FILL_EXPONENT)?;
                if let Some(o) = overinflation {
                    within(
                        &format!("{p}.overinflation.factor"),
                        o.factor,
                        OVERINFLATION_FACTOR,
                    )?;
                    within(
                        &format!("{p}.overinflation.decay_time_s"),
                        o.decay_time_s,
                        OPENING_TIME,
                    )?;
                }
                Ok(())
            }
        }
    }

    /// The fill constant, when the model's time is n·D0/V (undefined at V = 0).
    pub(crate) fn fill_constant(&self) -> Option<f64> {
        match self {
            Inflation::FillTime {
                fill_time_s: None,
                fill_constant: Some(n),
                ..
            } => Some(*n),
            _ => None,
        }
    }

    /// The transition of `stage`'s canopy by this model from the fraction `from` to `to` of
    /// CdS0, starting at `t0` with the airspeed `airspeed_m_s` (module documentation).
    pub(crate) fn transition(
        &self,
        stage: &Stage,
        t0: f64,
        from: f64,
        to: f64,
        airspeed_m_s: f64,
    ) -> Result<Transition, SimError> {
        Ok(match self {
            Inflation::Instant => Transition {
                law: AreaLaw::Steady(to),
                shock: None,
                duration_s: 0.0,
                peak_level: to,
            },
            Inflation::Paper {
                inflation_time_s,
                shock_load_factor,
            } => Transition {
                law: AreaLaw::Transition {
                    t0,
                    duration: *inflation_time_s,
                    exponent: 1.0,
                    from,
                    to,
                },
                shock: Some(Shock {
                    t0,
                    inflation_time: *inflation_time_s,
                    factor: *shock_load_factor,
                }),
                duration_s: *inflation_time_s,
                peak_level: to,
            },
            Inflation::FillTime {
                fill_time_s,
                fill_constant,
                exponent,
                overinflation,
            } => {
                let fill_time = match (fill_time_s, fill_constant) {
                    (Some(t), _) => *t,
                    (None, Some(n)) => {
                        if airspeed_m_s <= 1e-9 {
                            return Err(SimError::FillTimeUndefined {
                                stage: stage.name.clone(),
                                speed_m_s: airspeed_m_s,
                            });
                        }
                        fill_time_from_constant(*n, stage.nominal_diameter(), airspeed_m_s)
                    }
                    // rejected by validation (one of the two is required)
                    (None, None) => 0.0,
                };
                let cx = overinflation.as_ref().map_or(1.0, |o| o.factor);
                let peak_level = from + cx * (to - from);
                Transition {
                    law: AreaLaw::Transition {
                        t0,
                        duration: fill_time,
                        exponent: *exponent,
                        from,
                        to: peak_level,
                    },
                    shock: None,
                    duration_s: fill_time,
                    peak_level,
                }
            }
        })
    }

    /// The law from the end `t` of a transition to `to` that reached `peak_level`: a
    /// `FillTime` over-inflation's linear decay back to `to`, else `to` held.
    pub(crate) fn after(&self, t: f64, peak_level: f64, to: f64) -> AfterTransition {
        match self {
            Inflation::FillTime {
                overinflation: Some(o),
                ..
            } if o.factor > 1.0 => AfterTransition {
                law: AreaLaw::Transition {
                    t0: t,
                    duration: o.decay_time_s,
                    exponent: 1.0,
                    from: peak_level,
                    to,
                },
                decay_s: Some(o.decay_time_s),
            },
            _ => AfterTransition {
                law: AreaLaw::Steady(to),
                decay_s: None,
            },
        }
    }
}

/// The `paper` model's load multiplier m(τ) (module docs): 1 + (C_k − 1)·(1 − |τ − τ_i|/τ_i)
/// for 0 ≤ τ ≤ 2τ_i, else 1.
///
/// ```
/// use edl_parsim::opening::paper_load_multiplier;
/// assert_eq!(paper_load_multiplier(0.5, 0.5, 1.3), 1.3);   // apex at full open
/// assert_eq!(paper_load_multiplier(0.0, 0.5, 1.3), 1.0);
/// assert!((paper_load_multiplier(0.75, 0.5, 1.3) - 1.15).abs() < 1e-12);
/// assert_eq!(paper_load_multiplier(1.2, 0.5, 1.3), 1.0);
/// ```
#[inline]
pub fn paper_load_multiplier(tau_s: f64, inflation_time_s: f64, shock_load_factor: f64) -> f64 {
    if !(0.0..=2.0 * inflation_time_s).contains(&tau_s) {
        return 1.0;
    }
    let tri = 1.0 - (tau_s - inflation_time_s).abs() / inflation_time_s;
    1.0 + (shock_load_factor - 1.0) * tri
}

/// Fill time from the fill constant: t_f = n·D0/V \[s\].
///
/// ```
/// assert_eq!(edl_parsim::opening::fill_time_from_constant(8.0, 2.0, 40.0), 0.4);
/// ```
#[inline]
pub fn fill_time_from_constant(fill_constant: f64, nominal_diameter_m: f64, speed_m_s: f64) -> f64 {
    fill_constant * nominal_diameter_m / speed_m_s
}

/// The fill-time model's drag-area fraction CdS(τ)/CdS0 = C_x·(τ/t_f)^j during the fill.
///
/// ```
/// let f = edl_parsim::opening::fill_drag_area_fraction(0.5, 1.0, 2.0, 1.0);
/// assert_eq!(f, 0.25);
/// ```
#[inline]
pub fn fill_drag_area_fraction(
    tau_s: f64,
    fill_time_s: f64,
    exponent: f64,
    overinflation: f64,
) -> f64 {
    AreaLaw::Transition {
        t0: 0.0,
        duration: fill_time_s,
        exponent,
        from: 0.0,
        to: overinflation,
    }
    .factor(tau_s)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The literal reading's flaw, as documented: (τ/τ_i)·(1 → C_k → 1, apex τ_i/2) never
    /// exceeds 1 for C_k ≤ 1.5.
    #[test]
    fn literal_reading_has_no_effect_below_1_5() {
        for &ck in &[1.05, 1.3, 1.5] {
            let mut best: f64 = 0.0;
            for i in 0..=10_000 {
                let x = i as f64 / 10_000.0;
                let m = 1.0 + (ck - 1.0) * (1.0 - (x - 0.5).abs() / 0.5);
                best = best.max(x * m);
            }
            assert!((best - 1.0).abs() < 1e-12, "C_k = {ck}: {best}");
        }
        // and it does act above 1.5
        let ck: f64 = 2.0;
        let c = ck - 1.0;
        let x = (1.0 + 2.0 * c) / (4.0 * c);
        let m = 1.0 + c * (1.0 - (x - 0.5) / 0.5);
        assert!(x * m > 1.1);
    }

    #[test]
    fn area_laws() {
        let r = AreaLaw::Transition {
            t0: 1.0,
            duration: 0.5,
            exponent: 1.0,
            from: 0.0,
            to: 1.0,
        };
        assert_eq!(r.factor(0.5), 0.0);
        assert_eq!(r.factor(1.25), 0.5);
        assert_eq!(r.factor(2.0), 1.0);
        let d = AreaLaw::Transition {
            t0: 0.0,
            duration: 2.0,
            exponent: 1.0,
            from: 1.4,
            to: 1.0,
        };
        assert!((d.factor(1.0) - 1.2).abs() < 1e-15);
        assert_eq!(d.factor(3.0), 1.0);
        assert_eq!(fill_drag_area_fraction(0.5, 1.0, 3.0, 1.2), 1.2 * 0.125);
        // from a reefed fraction: a0 + (a1 − a0)·law, continuous at the start
        let reefed = AreaLaw::Transition {
            t0: 4.0,
            duration: 0.5,
            exponent: 2.0,
            from: 0.25,
            to: 1.0,
        };
        assert_eq!(reefed.factor(4.0), 0.25);
        assert_eq!(reefed.factor(4.25), 0.25 + 0.75 * 0.25);
        assert_eq!(reefed.factor(5.0), 1.0);
        assert_eq!(AreaLaw::Steady(0.25).factor(9.0), 0.25);
    }
}
