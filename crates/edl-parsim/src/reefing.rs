//! Reefing: a canopy held at a fraction of its drag area after line stretch, and opened in
//! steps as its reefing lines are cut (disreefed).
//!
//! A stage's `reefing: [..]` lists its steps k = 0 … n − 1 (at most [`MAX_REEFING_STEPS`]),
//! each with a reefed drag-area fraction f_k of the stage's full drag area CdS0 (0 < f_0 < f_1
//! < … < 1), a disreef trigger and an inflation model ([`crate::opening::Inflation`]). With
//! f_n = 1 (the full drag area), the canopy's drag-area fraction a(t) = CdS(t)/CdS0 makes
//! n + 1 transitions, each by the opening law of its model from the fraction reached to the
//! next target ([`crate::opening`], "One transition"):
//!
//! | transition | starts at | from | to | model |
//! |---|---|---|---|---|
//! | opening | line stretch | 0 | f_0 | the stage's `inflation` |
//! | disreef k + 1 (k = 0 … n − 1) | step k's disreef trigger | a(t) at the trigger (f_k once reached) | f_{k+1} | step k's `inflation` |
//!
//! so the stage's own `inflation` always governs the opening from line stretch, and each
//! step's `inflation` the transition its disreef starts (to the next step's area, to the full
//! one after the last step). Without reefing the only transition is the opening, from 0 to 1.
//! a(t) is continuous at every disreef (the new transition starts from the value the previous
//! law has there), but for an `Instant` step, which jumps by definition.
//!
//! Disreef triggers (the step's trigger is armed when its transition into f_k starts: at line
//! stretch for step 0, at disreef k for step k; it fires at once if it is already met then):
//! - `TimeAfterLineStretch(time_s:)`: at line stretch + `time_s`, as pyrotechnic reefing-line
//!   cutters fired by the line stretch do; consecutive time triggers must increase.
//! - `AltitudeBelow(altitude_m:)`: the altitude falling through the value (an event located
//!   on the dense output, as the deployment triggers), above `ground_altitude_m`;
//!   consecutive altitude triggers must decrease. One whose crossing coincides with another
//!   event (another stage's trigger at the same altitude) fires at that event's state.
//!
//! A disreef while a transition is still in progress (before the reefed area is reached, or
//! during an over-inflation's decay) starts the next transition from the drag area reached;
//! the previous transition's law and load multiplier end there.
//!
//! Loads. The reported load of each transition is its model's (`Paper`'s triangle C_k on the
//! drag, τ since the transition's start; the drag for the others). The summary reports, for a
//! reefed stage, one peak per transition reached (`stages[i].peaks`: `opening`, `disreef_1`,
//! …, each the maximum of the stage's load from its start to the next transition's start, or
//! to the release or the landing, found on the dense output as every maximum), each checked
//! against the stage's `envelope.max_force_N`; the stage's `peak_force` is the largest of
//! them. Events: `line_stretch`, `reefed_open` (the end of a transition to a reefed area),
//! `disreef` (a trigger), `full_open` (the end of the last transition), `overinflation_end`.
//! Phase labels: `<stage>_inflating` (the opening), `<stage>_reefed`, `<stage>_disreefing`,
//! `<stage>_overinflated`, `<stage>_open`.

use serde::{Deserialize, Serialize};

use crate::case::Stage;
use crate::error::CaseError;
use crate::opening::Inflation;
use crate::validate::{ALTITUDE, within};

/// The most reefing steps of one stage.
pub const MAX_REEFING_STEPS: usize = 8;

/// `TimeAfterLineStretch(time_s:)` \[s\].
pub(crate) const DISREEF_TIME: edl_core::limits::Bounds =
    edl_core::limits::Bounds::above(0.0, 1e4, "s");

/// One reefing step of a stage (module documentation).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReefingStep {
    /// Reefed drag area over the stage's full drag area C_D·S0 \[-\], in (0, 1), strictly
    /// increasing over the steps.
    pub drag_area_fraction: f64,
    /// When this step's reefing line is cut.
    pub disreef: Disreef,
    /// The inflation from this step's drag area to the next step's (to the full drag area
    /// after the last step), started at the disreef.
    pub inflation: Inflation,
}

/// When a reefing step ends (its reefing line is cut).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[non_exhaustive]
pub enum Disreef {
    /// A time after the stage's line stretch \[s\] (pyrotechnic line cutters).
    TimeAfterLineStretch {
        /// Time after line stretch \[s\], in (0, 1e4].
        time_s: f64,
    },
    /// The altitude falling through a value \[m\].
    AltitudeBelow {
        /// Altitude \[m\].
        altitude_m: f64,
    },
}

/// The model of a stage's transition `j` (0: the opening at line stretch; j ≥ 1: the one
/// started by step j − 1's disreef).
pub(crate) fn transition_model(stage: &Stage, j: usize) -> &Inflation {
    match j.checked_sub(1).and_then(|k| stage.reefing.get(k)) {
        Some(step) => &step.inflation,
        None => &stage.inflation,
    }
}

/// The target fraction of CdS0 of a stage's transition `j`: step j's reefed fraction, 1 after
/// the last step.
pub(crate) fn target_level(stage: &Stage, j: usize) -> f64 {
    stage.reefing.get(j).map_or(1.0, |s| s.drag_area_fraction)
}

/// The name of a stage's transition `j` in the summary's `peaks`: `opening`, `disreef_<j>`.
pub(crate) fn transition_name(j: usize) -> String {
    if j == 0 {
        "opening".to_string()
    } else {
        format!("disreef_{j}")
    }
}

/// Where a stage's canopy is in its opening sequence: the suffix of the phase label.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(crate) enum Progress {
    /// Triggered, before line stretch.
    #[default]
    Deploying,
    /// The opening from line stretch.
    Inflating,
    /// Held at a reefed drag area.
    Reefed,
    /// A transition started by a disreef.
    Disreefing,
    /// An over-inflation returning to its target.
    Overinflated,
    /// At the full drag area.
    Open,
    /// Released by the next stage.
    Released,
}

impl Progress {
    /// The phase label's suffix.
    pub(crate) fn label(self) -> &'static str {
        match self {
            Progress::Deploying => "deploying",
            Progress::Inflating => "inflating",
            Progress::Reefed => "reefed",
            Progress::Disreefing => "disreefing",
            Progress::Overinflated => "overinflated",
            Progress::Open => "open",
            Progress::Released => "released",
        }
    }
}

/// Validates a stage's reefing steps; `p` is the stage's path (`stages[1]`), an altitude
/// trigger must lie above `ground_altitude_m`.
pub(crate) fn validate(
    p: &str,
    steps: &[ReefingStep],
    ground_altitude_m: f64,
) -> Result<(), CaseError> {
    if steps.len() > MAX_REEFING_STEPS {
        return Err(CaseError::invalid(
            format!("{p}.reefing"),
            steps.len().to_string(),
            &format!("at most {MAX_REEFING_STEPS} reefing steps"),
        ));
    }
    for (k, step) in steps.iter().enumerate() {
        let q = format!("{p}.reefing[{k}]");
        let f = step.drag_area_fraction;
        if !(f > 0.0 && f < 1.0) {
            return Err(CaseError::invalid(
                format!("{q}.drag_area_fraction"),
                f,
                "must lie in (0, 1): a fraction of the stage's full drag area",
            ));
        }
        let previous = k.checked_sub(1).map(|j| &steps[j]);
        if let Some(prev) = previous {
            if f <= prev.drag_area_fraction {
                return Err(CaseError::invalid(
                    format!("{q}.drag_area_fraction"),
                    f,
                    &format!(
                        "must exceed reefing[{}].drag_area_fraction ({}): a disreef opens the \
                         canopy further",
                        k - 1,
                        edl_core::limits::format_number(prev.drag_area_fraction)
                    ),
                ));
            }
        }
        disreef(
            &q,
            &step.disreef,
            previous.map(|s| &s.disreef),
            k,
            ground_altitude_m,
        )?;
        step.inflation.validate(&format!("{q}.inflation"))?;
    }
    Ok(())
}

/// A disreef trigger in its range, and after the previous step's trigger of the same kind.
fn disreef(
    q: &str,
    d: &Disreef,
    previous: Option<&Disreef>,
    k: usize,
    ground_altitude_m: f64,
) -> Result<(), CaseError> {
    match (d, previous) {
        (Disreef::TimeAfterLineStretch { time_s }, previous) => {
            let field = format!("{q}.disreef.time_s");
            within(&field, *time_s, DISREEF_TIME)?;
            if let Some(Disreef::TimeAfterLineStretch { time_s: before }) = previous {
                if time_s <= before {
                    return Err(CaseError::invalid(
                        field,
                        *time_s,
                        &format!(
                            "must exceed reefing[{}]'s disreef time ({} s): the cutters fire in \
                             the order of the steps",
                            k - 1,
                            edl_core::limits::format_number(*before)
                        ),
                    ));
                }
            }
        }
        (Disreef::AltitudeBelow { altitude_m }, previous) => {
            let field = format!("{q}.disreef.altitude_m");
            within(&field, *altitude_m, ALTITUDE)?;
            if *altitude_m <= ground_altitude_m {
                return Err(CaseError::invalid(
                    field,
                    *altitude_m,
                    &format!(
                        "can never fire: the run ends on the ground first (ground_altitude_m = {})",
                        edl_core::limits::format_number(ground_altitude_m)
                    ),
                ));
            }
            if let Some(Disreef::AltitudeBelow { altitude_m: above }) = previous {
                if altitude_m >= above {
                    return Err(CaseError::invalid(
                        field,
                        *altitude_m,
                        &format!(
                            "must lie below reefing[{}]'s disreef altitude ({} m): the steps are \
                             cut in order on the way down",
                            k - 1,
                            edl_core::limits::format_number(*above)
                        ),
                    ));
                }
            }
        }
    }
    Ok(())
}
