//! Warnings for legal but suspicious ParSim cases ([`case_warnings`], and those found by a run).
//!
//! A case can be valid and still almost certainly not mean what it says. edl runs it, and lists
//! each such finding in `summary.json` under `warnings` (codes of [`edl_core::warning`]):
//!
//! | code | when | found |
//! |---|---|---|
//! | `trigger_true_when_armed` | stage 0's altitude trigger at or above the release altitude (it fires at release); at run time, any later stage whose altitude trigger is already true when the previous stage fires and arms it | case, run |
//! | `trigger_order` | stages are armed in order: stage k's altitude (time after release) trigger at or above (at or before) stage k − 1's plain altitude (time) trigger fires together with it, e.g. a main at `AltitudeBelow(4000)` under a drogue at `AltitudeBelow(1000)` | case |
//! | `canopy_never_opened` | a stage not fully open at landing (never triggered, e.g. a drogue at 1e-300 m, or still deploying or inflating) | run |
//! | `landing_faster_than_steady_descent` | the landing speed exceeds 1.1 × the largest steady descent speed √(2 m g / (ρ C_D0 S0)) of any stage at ground level (ρ and g at `ground_altitude_m`; the 10 % leave a canopy that is still slowing down towards its steady speed) | run |
//!
//! [`case_warnings`] gives the static ones without running (for `edl check`); a run's summary
//! holds both, the static ones first, each field at most once per code.

use edl_core::limits::format_number;
use edl_core::warning::Warning;

use crate::case::{ParSimCase, Trigger};
use crate::geometry::Geometry;
use crate::model::Air;

/// Margin of the `landing_faster_than_steady_descent` warning over the steady descent speed.
const STEADY_DESCENT_MARGIN: f64 = 1.1;

/// The warnings that follow from the case alone: trigger order, a trigger true at release.
pub fn case_warnings(case: &ParSimCase) -> Vec<Warning> {
    let mut out = Vec::new();
    let release_altitude = case.initial.altitude_m;
    for (k, stage) in case.stages.iter().enumerate() {
        let field = format!("stages[{k}].trigger");
        let highest = highest_altitude(&stage.trigger);
        if k == 0 {
            if let Some(a) = highest.filter(|a| *a >= release_altitude) {
                out.push(Warning::new(
                    "trigger_true_when_armed",
                    field,
                    format!(
                        "stage `{}` triggers below {} m but is released at {} m: it deploys at release",
                        stage.name,
                        format_number(a),
                        format_number(release_altitude)
                    ),
                ));
            }
            continue;
        }
        let prev = &case.stages[k - 1];
        match (&prev.trigger, highest) {
            (Trigger::AltitudeBelow { altitude_m: p }, Some(a)) if a >= *p => {
                out.push(Warning::new(
                    "trigger_order",
                    field,
                    format!(
                        "stage `{}` triggers below {} m but is armed only when `{}` fires at {} m: it fires together with `{}`",
                        stage.name,
                        format_number(a),
                        prev.name,
                        format_number(*p),
                        prev.name
                    ),
                ));
            }
            _ => {
                if let (
                    Trigger::TimeAfterRelease { time_s: p },
                    Trigger::TimeAfterRelease { time_s: t },
                ) = (&prev.trigger, &stage.trigger)
                {
                    if t <= p {
                        out.push(Warning::new(
                            "trigger_order",
                            field,
                            format!(
                                "stage `{}` triggers {} s after release but is armed only when `{}` fires at {} s: it fires together with `{}`",
                                stage.name,
                                format_number(*t),
                                prev.name,
                                format_number(*p),
                                prev.name
                            ),
                        ));
                    }
                }
            }
        }
    }
    out
}

/// Whether a trigger has an altitude condition (itself or inside `FirstOf`).
pub(crate) fn has_altitude_condition(trigger: &Trigger) -> bool {
    highest_altitude(trigger).is_some()
}

/// The highest `AltitudeBelow` altitude of a trigger (itself or inside `FirstOf`): the first
/// altitude at which it is true in a descent.
fn highest_altitude(trigger: &Trigger) -> Option<f64> {
    match trigger {
        Trigger::AltitudeBelow { altitude_m } | Trigger::BarometricBelow { altitude_m, .. } => {
            Some(*altitude_m)
        }
        Trigger::FirstOf { triggers } => triggers
            .iter()
            .filter_map(highest_altitude)
            .reduce(f64::max),
        _ => None,
    }
}

/// What a finished run knows for its warnings.
pub(crate) struct RunFacts<'a> {
    pub case: &'a ParSimCase,
    pub geo: &'a Geometry,
    pub air: &'a Air,
    /// Mass of this run \[kg\].
    pub mass_kg: f64,
    pub landing_speed_m_s: f64,
    /// Per stage: fully open at landing.
    pub opened: Vec<bool>,
    /// Per stage: triggered before landing.
    pub deployed: Vec<bool>,
    /// Stages (k ≥ 1) whose altitude trigger was true when armed.
    pub armed_now: &'a [usize],
}

/// The warnings a run adds: a trigger true when armed, a canopy that never opened, a landing
/// faster than any stage's steady descent.
pub(crate) fn run_warnings(f: &RunFacts<'_>) -> Vec<Warning> {
    let case = f.case;
    let mut out = Vec::new();
    let static_fields: Vec<String> = case_warnings(case).into_iter().map(|w| w.field).collect();
    for &k in f.armed_now {
        let field = format!("stages[{k}].trigger");
        if static_fields.contains(&field) {
            continue;
        }
        out.push(Warning::new(
            "trigger_true_when_armed",
            field,
            format!(
                "stage `{}`'s altitude trigger was already true when `{}` fired and armed it: it fired at once",
                case.stages[k].name,
                case.stages[k - 1].name
            ),
        ));
    }
    for (k, stage) in case.stages.iter().enumerate() {
        if f.opened.get(k).copied().unwrap_or(true) {
            continue;
        }
        let what = if f.deployed.get(k).copied().unwrap_or(false) {
            "was deployed but not fully open"
        } else {
            "was never deployed"
        };
        out.push(Warning::new(
            "canopy_never_opened",
            format!("stages[{k}].trigger"),
            format!(
                "stage `{}` {what} before landing (at {} m/s)",
                stage.name,
                format_number(f.landing_speed_m_s)
            ),
        ));
    }
    if let Some(w) = fast_landing(f) {
        out.push(w);
    }
    out
}

/// `landing_faster_than_steady_descent`, if the landing is faster than 1.1 × the largest steady
/// descent speed at ground level of any stage.
fn fast_landing(f: &RunFacts<'_>) -> Option<Warning> {
    let case = f.case;
    let ground = case.ground_altitude_m;
    let (rho, _) = f.air.eval(ground).ok()?;
    // gravitation at the ground below the launch site
    let mut below_site = f.geo.site;
    below_site.height_m = ground;
    let g = f
        .geo
        .planet
        .gravity(&f.geo.planet.position(&below_site))
        .norm();
    let steady = case
        .stages
        .iter()
        .map(|s| (2.0 * f.mass_kg * g / (rho * s.cd0 * s.nominal_area_m2())).sqrt())
        .filter(|v| v.is_finite())
        .reduce(f64::max)?;
    (f.landing_speed_m_s > STEADY_DESCENT_MARGIN * steady).then(|| {
        Warning::new(
            "landing_faster_than_steady_descent",
            "",
            format!(
                "landing at {} m/s, faster than the steady descent of any stage at ground level (at most {} m/s)",
                format_number(f.landing_speed_m_s),
                format_number(steady)
            ),
        )
    })
}
