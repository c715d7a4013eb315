//! The manifest's schema: cases, their rows (a value, what it is compared against, the gate,
//! the category), conditions and plots, as `validation/cases/manifest.ron` writes them.

use std::path::Path;

use anyhow::{Context, Result, bail};
use serde::Deserialize;

use crate::model::Category;
use crate::reference::{Kind, References};

/// Which simulator runs the case.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
pub enum Engine {
    /// edl-parsim (3DOF).
    ParSim,
    /// edl-tumsim (6DOF).
    TumSim,
}

/// A number taken from a run (or computed from the case's inputs).
#[derive(Clone, Debug, Deserialize)]
pub enum ValueSource {
    /// A key of summary.json, e.g. `stages[0].deploy.time_s`.
    Summary(String),
    /// A field of the element of a summary array whose fields equal the given JSON values,
    /// e.g. the `dominant_frequency_hz` of the `oscillations` entry with `column` "q_deg_s".
    SummaryFind {
        /// The array's key in summary.json (a top-level key, e.g. `oscillations`).
        array: String,
        /// (field, JSON text of the value it must equal).
        matches: Vec<(String, String)>,
        /// The field to read.
        field: String,
    },
    /// A field of the case (its JSON form), e.g. `body.mass_kg`.
    Input(String),
    /// A constant.
    Const(f64),
    /// The largest value of a trajectory column.
    SeriesMax(String),
    /// The smallest value of a trajectory column.
    SeriesMin(String),
    /// The last value of a trajectory column.
    SeriesLast(String),
    /// A trajectory column interpolated at a time.
    SeriesAt {
        /// Column name.
        column: String,
        /// The time.
        time: Box<ValueSource>,
    },
    /// The last sample of a column strictly before a time (e.g. just before a deployment).
    SeriesBefore {
        /// Column name.
        column: String,
        /// The time.
        time: Box<ValueSource>,
    },
    /// The largest |column(t) − f(t)| over the samples, f a closed form.
    SeriesMaxDeviation {
        /// Column name.
        column: String,
        /// The closed form.
        model: Box<ClosedForm>,
    },
    /// Dominant frequency \[Hz\] of a column's oscillation in [from_s, to_s], from the mean
    /// period between successive upward crossings of its mean.
    DominantFrequency {
        /// Column name.
        column: String,
        /// Window start \[s\].
        from_s: f64,
        /// Window end \[s\].
        to_s: f64,
    },
    /// Logarithmic decrement of a column's oscillation in [from, to]: its local extrema
    /// (parabolic interpolation), the peak-to-trough amplitudes between successive extrema, and
    /// the least-squares slope of their logarithm per full cycle ([`super::decrement`]).
    LogDecrement {
        /// Column name.
        column: String,
        /// Window start \[s\].
        from: Box<ValueSource>,
        /// Window end \[s\].
        to: Box<ValueSource>,
    },
    /// The largest change of the mechanical energy of two masses on an elastic line over the
    /// samples from `from` on, against its value at `from` \[J\] ([`super::energy`]).
    TwoMassEnergyDeviation {
        /// The two masses and the line.
        line: Box<TwoMass>,
        /// Gravity \[m/s²\] (uniform, for the potential energy).
        g_m_s2: Box<ValueSource>,
        /// Start of the window \[s\] (the reference value's time).
        from: Box<ValueSource>,
    },
    /// a / b.
    Ratio(Box<ValueSource>, Box<ValueSource>),
    /// a + b.
    Sum(Box<ValueSource>, Box<ValueSource>),
    /// a − b.
    Difference(Box<ValueSource>, Box<ValueSource>),
    /// a · b.
    Product(Box<ValueSource>, Box<ValueSource>),
    /// A closed-form value.
    Closed(Box<ClosedForm>),
}

/// Closed-form references.
#[derive(Clone, Debug, Deserialize)]
pub enum ClosedForm {
    /// Drag-free flight from a horizontal start (apoapsis) at radius R + h with speed v over a
    /// point-mass sphere (μ, R): the time, ground range (R·Δθ) and speed at r = R.
    Kepler {
        /// Start altitude \[m\].
        altitude_m: Box<ValueSource>,
        /// Start speed (horizontal) [m/s].
        speed_m_s: Box<ValueSource>,
        /// Sphere radius \[m\].
        radius_m: Box<ValueSource>,
        /// Gravitational parameter [m³/s²].
        mu_m3_s2: Box<ValueSource>,
        /// Which output.
        output: KeplerOutput,
    },
    /// Vertical drop from rest in constant density and gravity: v(t) = v_t tanh(g t / v_t),
    /// v_t = √(2 m g / (ρ C_D A)); fallen distance (v_t²/g) ln cosh(g t / v_t).
    TanhDrop {
        /// Terminal speed [m/s].
        terminal_speed_m_s: Box<ValueSource>,
        /// Gravity [m/s²].
        g_m_s2: Box<ValueSource>,
        /// Drop height \[m\] (for the landing time and speed).
        height_m: Box<ValueSource>,
        /// Which output.
        output: DropOutput,
    },
    /// Terminal speed √(2 m g / (ρ · CdS)).
    TerminalSpeed {
        /// Mass \[kg\].
        mass_kg: Box<ValueSource>,
        /// Gravity [m/s²].
        g_m_s2: Box<ValueSource>,
        /// Density [kg/m³].
        density_kg_m3: Box<ValueSource>,
        /// Drag area C_D·S \[m²\].
        drag_area_m2: Box<ValueSource>,
    },
    /// Two masses meeting line stretch at the relative speed ΔV on an undamped line, no drag,
    /// no gravity ([`super::two_mass`]).
    Snatch {
        /// Relative speed at line stretch ΔV \[m/s\].
        relative_speed_m_s: Box<ValueSource>,
        /// The masses and the line.
        line: Box<TwoMass>,
        /// Which output.
        output: SnatchOutput,
    },
    /// The logarithmic decrement δ = 2πζ/√(1 − ζ²) of a damped oscillator of damping ratio ζ
    /// ([`super::two_mass`]).
    LogDecrement {
        /// Damping ratio ζ.
        damping_ratio: Box<ValueSource>,
    },
}

/// Two masses joined by a linear, tension-only line (the body end and the canopy end of a stage
/// on elastic lines).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TwoMass {
    /// Body-end mass m_b \[kg\].
    pub body_mass_kg: ValueSource,
    /// Canopy-end mass m_c \[kg\].
    pub canopy_mass_kg: ValueSource,
    /// Line stiffness k \[N/m\].
    pub stiffness_n_m: ValueSource,
    /// Unstretched length L \[m\].
    pub length_m: ValueSource,
}

/// Outputs of the snatch closed form ([`super::two_mass`]).
#[derive(Clone, Copy, Debug, Deserialize)]
pub enum SnatchOutput {
    /// Peak tension ΔV·√(k μ) \[N\].
    PeakTension,
    /// Time from line stretch to the peak, (π/2)·√(μ/k) \[s\].
    TimeToPeak,
}

/// Outputs of the Kepler closed form.
#[derive(Clone, Copy, Debug, Deserialize)]
pub enum KeplerOutput {
    /// Time to reach r = R \[s\].
    FlightTime,
    /// Ground range R·Δθ \[m\].
    Range,
    /// Speed at r = R [m/s].
    ImpactSpeed,
}

/// Outputs of the tanh-drop closed form.
#[derive(Clone, Copy, Debug, Deserialize)]
pub enum DropOutput {
    /// Speed as a function of the run's time (for SeriesMaxDeviation).
    SpeedAtTime,
    /// Landing time \[s\].
    LandingTime,
    /// Landing speed [m/s].
    LandingSpeed,
}

/// What a quantity is compared with.
#[derive(Clone, Debug, Deserialize)]
pub enum Against {
    /// A figure of validation/reference (its `value`).
    Figure(String),
    /// The paper's ParSim value given beside a figure (its `parsim`).
    PaperParSim(String),
    /// The paper's TumSim value given beside a figure (its `tumsim`).
    PaperTumSim(String),
    /// The same value in a second run of the case with further overrides (for example tight
    /// integration tolerances): the reference is that run's value.
    Variant {
        /// Label of the reference column.
        label: String,
        /// Overrides applied on top of the case's own.
        overrides: Vec<(String, String)>,
        /// Unit of the value (after `scale`).
        #[serde(default)]
        unit: String,
        /// The reference's value in the second run, when it is not the row's own value (e.g. a
        /// stage's snatch load against the peak load of the instantaneous model).
        #[serde(default)]
        value: Option<ValueSource>,
    },
    /// A value computed here (closed form or constant), with a label for the table.
    Computed {
        /// Label of the reference column.
        label: String,
        /// Quantity name.
        quantity: String,
        /// Unit.
        unit: String,
        /// The value.
        value: ValueSource,
    },
}

/// How a check is gated.
#[derive(Clone, Debug, Deserialize)]
pub enum Gate {
    /// Relative tolerance.
    Rel(f64),
    /// Absolute tolerance in the reference's unit.
    Abs(f64),
    /// Shown, not gated.
    NotGated,
    /// A condition (for booleans).
    Condition,
}

/// One compared quantity.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CheckSpec {
    /// Overrides the quantity name of the figure.
    #[serde(default)]
    pub quantity: Option<String>,
    /// What edl's value is.
    pub value: ValueSource,
    /// Multiplies edl's value into the reference's unit (e.g. 0.001 for N → kN).
    #[serde(default = "one")]
    pub scale: f64,
    /// The reference.
    pub against: Against,
    /// The gate.
    pub gate: Gate,
    /// Remark for the table.
    #[serde(default)]
    pub note: Option<String>,
    /// Checks of one group share one row of the headline table.
    #[serde(default)]
    pub group: Option<String>,
    /// `Reference` (the default) or `Consistency`. A row whose value is a case input, whose
    /// reference is a second run of the case (`Variant`) or a paper input must say
    /// `Consistency` ([`CheckSpec::required_category`]): it compares edl with itself or with
    /// its own inputs, not with an independent reference.
    #[serde(default)]
    pub kind: Category,
    /// Why a `NotGated` row is not gated (overrides the case's `ungated_reason`).
    #[serde(default)]
    pub reason: Option<String>,
}

impl CheckSpec {
    /// The category this row must declare, if its construction fixes one: `Consistency` for
    /// a case input, a second run of the case, or a paper input.
    pub fn required_category(&self, refs: &References) -> Option<Category> {
        let input = matches!(self.value, ValueSource::Input(_));
        let variant = matches!(self.against, Against::Variant { .. });
        let paper_input = match &self.against {
            Against::Figure(id) | Against::PaperParSim(id) | Against::PaperTumSim(id) => {
                refs.get(id).is_ok_and(|f| f.kind == Kind::PaperInput)
            }
            _ => false,
        };
        (input || variant || paper_input).then_some(Category::Consistency)
    }
}

fn one() -> f64 {
    1.0
}

/// A boolean condition on the run.
#[derive(Clone, Debug, Deserialize)]
pub enum Condition {
    /// Every stage's `envelope.pass` is true (and there is at least one stage).
    EnvelopesPass,
}

/// A plot of a case.
#[derive(Clone, Debug, Deserialize)]
pub enum PlotSpec {
    /// Altitude, speed and forces over time (the paper's Figs. 11–16), with the paper's
    /// (time, speed) points as markers.
    Trajectory {
        /// (time figure id, speed figure id) pairs.
        #[serde(default)]
        speed_points: Vec<(String, String)>,
    },
    /// Force over time around a stage's deployment (deployment and inflation load).
    Load {
        /// Stage index.
        stage: usize,
        /// Seconds shown before line stretch.
        before_s: f64,
        /// Seconds shown after.
        after_s: f64,
        /// A figure in kN whose value (and ParSim value) are drawn at edl's peak time.
        peak_figure: Option<String>,
    },
    /// TumSim attitude: Euler angles, body rates and total angle of attack over time (the
    /// paper's Figs. 19 and 20).
    Attitude(),
    /// A stage's line tension around its line stretch (a stage on elastic lines), with the
    /// stage's load in a second case file (the instantaneous model) on the same time axis.
    LineTension {
        /// Stage index.
        stage: usize,
        /// Seconds shown before line stretch.
        before_s: f64,
        /// Seconds shown after.
        after_s: f64,
        /// A case file whose stage load is drawn too (its own line stretch aligned).
        against: Option<String>,
        /// Output interval of the zoomed reruns \[s\] (the case's own output is too coarse for
        /// the line's oscillation): each case is rerun from its state `before_s` before line
        /// stretch, at its own integration tolerances, with output every `fine_output_s`, until
        /// it passes the altitude it had `after_s` after line stretch ([`super::figures`]).
        #[serde(default)]
        fine_output_s: Option<f64>,
    },
    /// Speed and altitude of this (ParSim) case against a TumSim case (Figs. 21 and 22).
    AgainstTumSim {
        /// The TumSim case file.
        path: String,
    },
}

/// One manifest entry.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CaseSpec {
    /// Stable id (anchor, plot prefix).
    pub id: String,
    /// Heading.
    pub title: String,
    /// Simulator.
    pub engine: Engine,
    /// Case file, relative to the workspace root.
    pub path: String,
    /// Overrides: (JSON path in the case, JSON text of the new value).
    #[serde(default)]
    pub overrides: Vec<(String, String)>,
    /// Source of the references (markdown).
    pub source: String,
    /// What is compared (markdown).
    pub description: String,
    /// Extra paragraphs (markdown), e.g. why a quantity is not gated.
    #[serde(default)]
    pub notes: Vec<String>,
    /// The short reason, listed in the headline, why this case's `NotGated` rows are not gated
    /// (a row's own `reason` takes precedence). Every `NotGated` reference row needs one.
    #[serde(default)]
    pub ungated_reason: Option<String>,
    /// The compared quantities.
    pub checks: Vec<CheckSpec>,
    /// Conditions: (condition, gated).
    #[serde(default)]
    pub conditions: Vec<(Condition, bool)>,
    /// Plots.
    #[serde(default)]
    pub plots: Vec<PlotSpec>,
}

/// The manifest.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Manifest {
    /// Cases in report order.
    pub cases: Vec<CaseSpec>,
}

impl Manifest {
    /// Reads the manifest.
    pub fn load(path: &Path) -> Result<Manifest> {
        let text =
            std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
        let m: Manifest =
            ron::from_str(&text).with_context(|| format!("parsing {}", path.display()))?;
        let mut ids = std::collections::BTreeSet::new();
        for c in &m.cases {
            if !ids.insert(c.id.clone()) {
                bail!("{}: duplicate case id {}", path.display(), c.id);
            }
        }
        Ok(m)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::util::workspace_root;

    /// The committed manifest parses, and every figure it names exists.
    #[test]
    fn manifest_and_references_agree() {
        let root = workspace_root();
        let refs = References::load(&root.join("validation/reference"));
        assert!(refs.is_ok(), "{refs:?}");
        let refs = refs.unwrap_or_default();
        let manifest = Manifest::load(&root.join("validation/cases/manifest.ron"));
        assert!(manifest.is_ok(), "{manifest:?}");
        let manifest = manifest.unwrap_or(Manifest { cases: vec![] });
        assert!(manifest.cases.len() >= 10);
        for case in &manifest.cases {
            for check in &case.checks {
                if let Against::Figure(id) | Against::PaperParSim(id) | Against::PaperTumSim(id) =
                    &check.against
                {
                    assert!(refs.get(id).is_ok(), "{}: unknown figure {id}", case.id);
                }
            }
        }
    }
}
