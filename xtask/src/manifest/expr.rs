//! The small arithmetic language of the manifest's values ([`ValueSource`]): a number read
//! from the run (summary, case input, trajectory columns), a closed form, or sums, differences,
//! products and ratios of these. Every value must be finite.

use anyhow::{Context, Result, bail};
use serde_json::Value;

use super::closed_form::closed_at;
use super::decrement::log_decrement;
use super::energy::energy_deviation;
use super::run::Run;
use super::schema::ValueSource;
use super::signal::dominant_frequency;
use crate::util::number_at;
use edl_core::interpolation::{Extrapolation, interpolate};

/// The value of `src` for the run `run`.
pub fn eval(src: &ValueSource, run: &Run) -> Result<f64> {
    let v = match src {
        ValueSource::Summary(p) => run
            .summary_number(p)
            .with_context(|| format!("summary has no number at `{p}`"))?,
        ValueSource::SummaryFind {
            array,
            matches,
            field,
        } => {
            let items = run
                .summary
                .get(array)
                .and_then(Value::as_array)
                .with_context(|| format!("summary has no array `{array}`"))?;
            let wanted: Vec<(&str, Value)> = matches
                .iter()
                .map(|(k, v)| Ok((k.as_str(), serde_json::from_str(v)?)))
                .collect::<Result<_>>()?;
            let item = items
                .iter()
                .find(|it| wanted.iter().all(|(k, v)| it.get(*k) == Some(v)))
                .with_context(|| format!("no entry of `{array}` matches {matches:?}"))?;
            number_at(item, field).with_context(|| format!("`{array}` entry has no `{field}`"))?
        }
        ValueSource::Input(p) => {
            number_at(&run.input, p).with_context(|| format!("case has no number at `{p}`"))?
        }
        ValueSource::Const(c) => *c,
        ValueSource::SeriesMax(c) => run
            .column(c)?
            .iter()
            .copied()
            .fold(f64::NEG_INFINITY, f64::max),
        ValueSource::SeriesMin(c) => run.column(c)?.iter().copied().fold(f64::INFINITY, f64::min),
        ValueSource::SeriesLast(c) => *run.column(c)?.last().context("empty column")?,
        ValueSource::SeriesAt { column, time } => {
            let t = eval(time, run)?;
            interpolate(run.time()?, run.column(column)?, t, Extrapolation::Clamp)
                .context("interpolation")?
        }
        ValueSource::SeriesBefore { column, time } => {
            let t = eval(time, run)?;
            let ts = run.time()?;
            let ys = run.column(column)?;
            let i = ts.partition_point(|&x| x < t - 1e-9);
            if i == 0 {
                bail!("no sample before t = {t} s");
            }
            ys[i - 1]
        }
        ValueSource::SeriesMaxDeviation { column, model } => {
            let ts = run.time()?;
            let ys = run.column(column)?;
            let mut worst: f64 = 0.0;
            for (t, y) in ts.iter().zip(ys) {
                let f = closed_at(model, run, *t)?;
                worst = worst.max((y - f).abs());
            }
            worst
        }
        ValueSource::DominantFrequency {
            column,
            from_s,
            to_s,
        } => dominant_frequency(run.time()?, run.column(column)?, *from_s, *to_s)
            .context("no oscillation in the window")?,
        ValueSource::LogDecrement { column, from, to } => {
            let (a, b) = (eval(from, run)?, eval(to, run)?);
            log_decrement(run.time()?, run.column(column)?, a, b)
                .with_context(|| format!("no oscillation of `{column}` in [{a}, {b}] s"))?
        }
        ValueSource::TwoMassEnergyDeviation { line, g_m_s2, from } => {
            energy_deviation(line, eval(g_m_s2, run)?, eval(from, run)?, run)?
        }
        ValueSource::Ratio(a, b) => eval(a, run)? / eval(b, run)?,
        ValueSource::Sum(a, b) => eval(a, run)? + eval(b, run)?,
        ValueSource::Difference(a, b) => eval(a, run)? - eval(b, run)?,
        ValueSource::Product(a, b) => eval(a, run)? * eval(b, run)?,
        ValueSource::Closed(c) => closed_at(c, run, f64::NAN)?,
    };
    if !v.is_finite() {
        bail!("value is not finite ({v})");
    }
    Ok(v)
}
