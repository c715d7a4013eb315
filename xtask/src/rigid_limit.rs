//! The rigid limit of the elastic lines (issue 14): Stratos III (`examples/stratos3_elastic.ron`)
//! with both canopies on taut lines at line stretch (`ejection: None`), the paper's linear area
//! growth with C_k = 1 (`Paper(inflation_time_s: 0.2, shock_load_factor: 1.0)`: the
//! instantaneous model's stage load is then the canopy's drag D), and the line stiffness raised
//! from 1e3 to 1e7 N/m, against the same case without the deployments (the instantaneous model).
//!
//! What the rigid limit should be. Joined by an inextensible line, the canopy end (m_c, drag D)
//! and the body end (m_b = m − m_c, drag B: the body's own when `drag_under_canopy`, and the
//! other canopies' attached to it) share one acceleration: (D − T)/m_c = (B + T)/m_b, so the
//! line carries T* = (D·m_b − B·m_c)/m, not D: the canopy's own mass is decelerated by its drag
//! without passing through the lines. And the canopy flies L behind the body, at the altitude
//! h − L·sin γ (γ the flight-path angle, negative descending), where the air is denser by
//! ρ(h − L sin γ)/ρ(h) (US76): its drag is D·ρ_c/ρ_b. The limit evaluated at the instantaneous
//! model's peak (its D, B, h and γ there) is T* = (D·(ρ_c/ρ_b)·m_b − B·m_c)/m. What remains
//! at a finite k: the axial mode, ω = √(k/μ), is excited by the kink of the load at line
//! stretch and at full open (the area's growth starts and stops), by about Ḋ/(ω·k)·k = Ḋ/ω
//! (Ḋ = D/t_inflation), so the tension's peak differs from T* by O(Ḋ/ω), damped by ζ = 0.1;
//! the trajectories differ by the canopy's denser air during the elastic phase (the 2 s
//! `rigid_after_s` after full open). Every run is integrated at rtol = atol = 1e-10, so that the
//! integration's own error (a few 1e-4 of the loads on elastic lines at the paper's rtol 5e-5)
//! stays far below what is compared.
//!
//! The rows at the stiffest line (1e7 N/m) are consistency rows (edl's two line models against
//! each other, the expectation computed from the instantaneous run); the table of every k is
//! the section's note.

use std::fmt::Write as _;
use std::path::Path;

use anyhow::{Context, Result};
use edl_atmos::{Atmosphere, Us76};
use edl_core::interpolation::{Extrapolation, interpolate};

use crate::manifest::{Engine, Run, run_file};
use crate::model::{CaseResult, Category, Check, Section, Tolerance, num, percent};

/// The case file.
const PATH: &str = "examples/stratos3_elastic.ron";

/// The stiffnesses of the table \[N/m\].
const STIFFNESSES: [f64; 5] = [1e3, 1e4, 1e5, 1e6, 1e7];

/// The tolerances of every run (rtol and atol): the integration's own error, at the paper's
/// rtol 5e-5 a few 1e-4 of the loads on elastic lines, far below what is compared.
const RTOL: f64 = 1e-10;

/// Gate on the peak tension at the stiffest line against T*, relative.
const PEAK_REL: f64 = 1e-3;
/// Gate on the time of the peak at the stiffest line against the instantaneous model's \[s\].
const PEAK_TIME_S: f64 = 1e-3;
/// Gate on the landing time at the stiffest line against the instantaneous model's \[s\].
const LANDING_TIME_S: f64 = 5e-3;
/// Gate on the landing range at the stiffest line against the instantaneous model's \[m\].
const LANDING_RANGE_M: f64 = 0.05;

/// The overrides of both stages: taut lines, C_k = 1, and the stiffness `k` (`None`: no
/// deployment, the instantaneous model).
fn overrides(k: Option<f64>) -> Vec<(String, String)> {
    let mut o = vec![
        ("integration.rtol".to_string(), format!("{RTOL:?}")),
        ("integration.atol".to_string(), format!("{RTOL:?}")),
    ];
    for s in 0..2 {
        o.push((
            format!("stages[{s}].inflation"),
            r#"{"Paper": {"inflation_time_s": 0.2, "shock_load_factor": 1.0}}"#.to_string(),
        ));
        match k {
            Some(k) => {
                o.push((format!("stages[{s}].deployment.ejection"), "null".into()));
                o.push((
                    format!("stages[{s}].deployment.lines.stiffness"),
                    format!(r#"{{"Axial": {{"ea_over_l_N_m": {k:?}}}}}"#),
                ));
            }
            None => o.push((format!("stages[{s}].deployment"), "null".into())),
        }
    }
    o
}

/// A number of a run's summary.
fn summary(r: &Run, path: &str) -> Result<f64> {
    r.summary_number(path)
        .with_context(|| format!("summary has no number `{path}`"))
}

/// A number of the case.
fn input(r: &Run, path: &str) -> Result<f64> {
    crate::util::number_at(&r.input, path).with_context(|| format!("case has no number `{path}`"))
}

/// A trajectory column at a time.
fn at(r: &Run, column: &str, t: f64) -> Result<f64> {
    interpolate(r.time()?, r.column(column)?, t, Extrapolation::Clamp).context("interpolation")
}

/// The rigid-limit expectation of stage `s` from the instantaneous run: (D, T*, ρ_c/ρ_b, B).
fn expectation(inst: &Run, elastic: &Run, s: usize) -> Result<(f64, f64, f64, f64)> {
    let t = summary(inst, &format!("stages[{s}].peak_force.time_s"))?;
    let d = summary(inst, &format!("stages[{s}].peak_force.force_N"))?;
    let h = summary(inst, &format!("stages[{s}].peak_force.altitude_m"))?;
    let b = at(inst, "total_force_N", t)? - d;
    let gamma = at(inst, "flight_path_angle_deg", t)?.to_radians();
    let l = input(elastic, &format!("stages[{s}].line_length_m"))?;
    let atm = Us76::new();
    let rho = |h: f64| atm.state(h).map(|s| s.density_kg_m3);
    let ratio = rho(h - l * gamma.sin())? / rho(h)?;
    let m = input(elastic, "body.mass_kg")?;
    let m_c = input(elastic, &format!("stages[{s}].deployment.canopy_mass_kg"))?
        + 0.5 * input(elastic, &format!("stages[{s}].deployment.line_mass_kg"))?;
    Ok((d, (d * ratio * (m - m_c) - b * m_c) / m, ratio, b))
}

/// The section.
pub fn run(root: &Path) -> CaseResult {
    let mut section = Section {
        id: "rigid_limit".into(),
        title: "Elastic lines: the rigid limit (ParSim)".into(),
        short: "rigid_limit".into(),
        case_files: vec![PATH.into()],
        source: "The instantaneous model of the same case (the deployments removed) and the \
                 closed form of two masses on an inextensible line, T* = (D·(ρ_c/ρ_b)·m_b − \
                 B·m_c)/m (xtask/src/rigid_limit.rs)."
            .into(),
        description: format!(
            "Issue 14: `{PATH}` with both canopies on taut lines at line stretch \
             (`ejection: None`), `Paper(inflation_time_s: 0.2, shock_load_factor: 1.0)` (the \
             instantaneous model's stage load is then the canopy drag D), and the lines' \
             stiffness raised from 1e3 to 1e7 N/m (damping ratio 0.1 as in the file), against \
             the same case without the deployments. On an inextensible line the canopy's own \
             mass is decelerated by its drag without loading the lines, and the canopy flies L \
             behind the body in denser air: the lines carry T* = (D·(ρ_c/ρ_b)·m_b − B·m_c)/m \
             (B the body's drag and the other canopies' at the instantaneous peak), not D. \
             Gates at k = 1e7 N/m (consistency: edl's two line models): the peak within {} of \
             T*, its time within {} s, the landing time within {} s and its range within {} m \
             of the instantaneous model.",
            percent(PEAK_REL).trim_start_matches('+'),
            num(PEAK_TIME_S),
            num(LANDING_TIME_S),
            num(LANDING_RANGE_M)
        ),
        ..Section::default()
    };
    match table(root, &mut section) {
        Ok(()) => {}
        Err(e) => section
            .checks
            .push(Check::failed_run("rigid limit", &format!("{e:#}"))),
    }
    CaseResult {
        sections: vec![section],
        plots: Vec::new(),
    }
}

/// Runs the variants, writes the table into the section's notes and the gated rows.
fn table(root: &Path, section: &mut Section) -> Result<()> {
    let path = root.join(PATH);
    let inst = run_file(Engine::ParSim, &path, &overrides(None))?;
    let runs: Vec<(f64, Run)> = STIFFNESSES
        .iter()
        .map(|k| Ok((*k, run_file(Engine::ParSim, &path, &overrides(Some(*k)))?)))
        .collect::<Result<_>>()?;
    let stiffest = &runs.last().context("no stiffness")?.1;
    let names = ["drogue", "main"];
    let mut md = String::new();
    let mut expected = Vec::new();
    for (s, name) in names.iter().enumerate() {
        let (d, t_star, ratio, b) = expectation(&inst, stiffest, s)?;
        let _ = writeln!(
            md,
            "- {}: instantaneous peak D = {} N at t = {} s; B = {} N; ρ_c/ρ_b = {}; m_c = {} kg \
             of m = {} kg; T* = {} N ({} of D).",
            name,
            num(d),
            num(summary(&inst, &format!("stages[{s}].peak_force.time_s"))?),
            num(b),
            num(ratio),
            num(
                input(stiffest, &format!("stages[{s}].deployment.canopy_mass_kg"))?
                    + 0.5 * input(stiffest, &format!("stages[{s}].deployment.line_mass_kg"))?
            ),
            num(input(stiffest, "body.mass_kg")?),
            num(t_star),
            percent(t_star / d - 1.0)
        );
        expected.push((d, t_star));
    }
    let _ = writeln!(
        md,
        "\n| k [N/m] | drogue: ω [rad/s] | peak [N] | − D | − T* | t_peak − t_inst [ms] | \
         main: ω [rad/s] | peak [N] | − D | − T* | t_peak − t_inst [ms] | landing time − inst \
         [s] | landing range − inst [m] |"
    );
    let _ = writeln!(md, "|---|---|---|---|---|---|---|---|---|---|---|---|---|");
    let t_land = summary(&inst, "landing.time_s")?;
    let r_land = summary(&inst, "landing.range_m")?;
    for (k, r) in &runs {
        let mut line = format!("| {} ", num(*k));
        for (s, (d, t_star)) in expected.iter().enumerate() {
            let peak = summary(r, &format!("stages[{s}].peak_force.force_N"))?;
            let dt = summary(r, &format!("stages[{s}].peak_force.time_s"))?
                - summary(&inst, &format!("stages[{s}].peak_force.time_s"))?;
            let m = input(r, "body.mass_kg")?;
            let m_c = input(r, &format!("stages[{s}].deployment.canopy_mass_kg"))?
                + 0.5 * input(r, &format!("stages[{s}].deployment.line_mass_kg"))?;
            let mu = m_c * (m - m_c) / m;
            let _ = write!(
                line,
                "| {} | {} | {} | {} | {} ",
                num((k / mu).sqrt()),
                num(peak),
                percent(peak / d - 1.0),
                percent(peak / t_star - 1.0),
                num(dt * 1e3)
            );
        }
        let _ = writeln!(
            line,
            "| {} | {} |",
            num(summary(r, "landing.time_s")? - t_land),
            num(summary(r, "landing.range_m")? - r_land)
        );
        md.push_str(&line);
    }
    section.notes.push(format!(
        "**The rigid limit.** Each row is one run of the case at the stiffness k (both \
         stages); D is the instantaneous model's peak (the canopy drag at full open), T* the \
         rigid-line expectation above, t_inst the instantaneous model's peak time.\n\n{md}\n\
         The peak converges to T*, not to D, as 1/ω (the tension's lag and overshoot of the \
         linearly growing drag, of order Ḋ/ω with Ḋ = D/0.2 s: 0.2 N for the drogue at \
         k = 1e7 N/m, 5e-4 of T*), its time as 1/ω. What is left at the stiffest line is \
         the model's, not the integration's (rtol 1e-10): the landing time within 1.2 ms and \
         the range within 3.5 mm of the instantaneous model at every k from 1e4 N/m (the \
         canopy's denser air over the elastic phases, and the join keeping the body's \
         position, m_c·L/m behind the centre of mass); the \
         difference T* − D itself (−1.05 % drogue, −3.6 % main) is physics, not a floor: \
         the instantaneous model reports the canopy's whole drag as the stage load, the \
         lines carry it less the deceleration of the canopy's own mass."
    ));
    for (s, (_, t_star)) in expected.iter().enumerate() {
        let name = names[s];
        let mut rows = vec![
            Check::value(
                &format!("{name} peak tension at k = 1e7 N/m against the rigid limit T*"),
                "N",
                Some(summary(
                    stiffest,
                    &format!("stages[{s}].peak_force.force_N"),
                )?),
                *t_star,
                "T* from the instantaneous run",
                None,
                Tolerance::Rel(PEAK_REL),
            ),
            Check::value(
                &format!("{name} time of the peak at k = 1e7 N/m"),
                "s",
                Some(summary(
                    stiffest,
                    &format!("stages[{s}].peak_force.time_s"),
                )?),
                summary(&inst, &format!("stages[{s}].peak_force.time_s"))?,
                "instantaneous model",
                None,
                Tolerance::Abs(PEAK_TIME_S),
            ),
        ];
        section.checks.append(&mut rows);
    }
    section.checks.push(Check::value(
        "landing time at k = 1e7 N/m",
        "s",
        Some(summary(stiffest, "landing.time_s")?),
        t_land,
        "instantaneous model",
        None,
        Tolerance::Abs(LANDING_TIME_S),
    ));
    section.checks.push(Check::value(
        "landing range at k = 1e7 N/m",
        "m",
        Some(summary(stiffest, "landing.range_m")?),
        r_land,
        "instantaneous model",
        None,
        Tolerance::Abs(LANDING_RANGE_M),
    ));
    for c in &mut section.checks {
        c.category = Category::Consistency;
        c.group = Some("elastic lines in the rigid limit".into());
    }
    Ok(())
}
