//! Developer tasks for edl.
//!
//! `cargo xtask validate` reruns every validation case (in parallel), compares each named
//! quantity with its reference and tolerance, prints a table, and writes
//! `validation/report/README.md` with SVG plots. It exits with status 1 on any FAIL. A case
//! whose data set is missing (`EDL_US76_DIR`, `EDL_NESC_DIR` unset) is SKIPPED, never PASS,
//! and FAIL when the `CI` variable is set. The headline counts reference comparisons only;
//! consistency checks (edl against its own inputs or a second run) are counted apart.
//!
//! `cargo xtask validate --check` does the same but writes nothing; it also fails when the
//! committed report differs from the regenerated one (a stale report).
//!
//! The report is deterministic: no timestamps, no machine paths, fixed ordering; rerunning on
//! the same commit reproduces the same bytes.
//!
//! `cargo xtask fuzz` is the mutation suite of issue 11 (see the `fuzz` module).

mod crosscheck;
mod fuzz;
mod manifest;
mod model;
mod nesc;
mod plot;
mod reference;
mod report;
mod rigid_limit;
mod us76;
mod util;

use std::path::Path;
use std::process::ExitCode;

use anyhow::{Context, Result, bail};
use edl_validation::data_set;
use rayon::prelude::*;

use crate::model::{CaseResult, Plot, Section};

const USAGE: &str = "usage: cargo xtask validate [--check] [--only ID]\n\
       cargo xtask fuzz [--mutants N] [--minutes M] ... (cargo xtask fuzz --help)\n\
\n\
  validate        run every validation case, print the table, write validation/report/\n\
  --check         write nothing; fail if the committed report is stale\n\
  --only ID       run only the sections whose id starts with ID (report not written)\n\
\n\
Data sets: EDL_US76_DIR (US76 tables), EDL_NESC_DIR (NASA NESC check-case CSVs).";

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = match args.first().map(String::as_str) {
        Some("fuzz") => fuzz::main(&args[1..]),
        _ => run(&args),
    };
    match result {
        Ok(code) => code,
        Err(e) => {
            eprintln!("xtask: {e:#}");
            ExitCode::from(2)
        }
    }
}

#[derive(Debug, Default)]
struct Args {
    check: bool,
    only: Option<String>,
}

fn parse(args: &[String]) -> Result<Option<Args>> {
    let mut it = args.iter();
    match it.next().map(String::as_str) {
        Some("validate") => {}
        Some("-h" | "--help" | "help") | None => {
            println!("{USAGE}");
            return Ok(None);
        }
        Some(other) => bail!("unknown task `{other}`\n{USAGE}"),
    }
    let mut out = Args::default();
    while let Some(a) = it.next() {
        match a.as_str() {
            "--check" => out.check = true,
            "--only" => {
                out.only = Some(it.next().context("--only needs an id")?.clone());
            }
            "-h" | "--help" => {
                println!("{USAGE}");
                return Ok(None);
            }
            other => bail!("unknown option `{other}`\n{USAGE}"),
        }
    }
    Ok(Some(out))
}

/// One unit of work; run in parallel, collected in this order.
#[derive(Clone, Debug)]
enum Task {
    Us76,
    Nesc(usize),
    Case(usize),
    ParSimAgainstTumSim,
    RigidLimit,
}

fn run(args: &[String]) -> Result<ExitCode> {
    let Some(args) = parse(args)? else {
        return Ok(ExitCode::SUCCESS);
    };
    let root = util::workspace_root();
    let us76_dir = data_set::locate(data_set::US76_VAR).ok();
    let nesc_dir = data_set::locate(data_set::NESC_VAR).ok();
    let references = reference::References::load(&root.join("validation/reference"))?;
    let manifest = manifest::Manifest::load(&root.join("validation/cases/manifest.ron"))?;

    let mut tasks = vec![Task::Us76];
    tasks.extend((0..edl_validation::nesc::CASES.len()).map(Task::Nesc));
    tasks.extend((0..manifest.cases.len()).map(Task::Case));
    tasks.push(Task::ParSimAgainstTumSim);
    tasks.push(Task::RigidLimit);

    let results: Vec<CaseResult> = tasks
        .par_iter()
        .map(|task| match task {
            Task::Us76 => us76::run(us76_dir.as_deref()),
            Task::Nesc(n) => nesc::run(*n, &root, nesc_dir.as_deref()),
            Task::Case(i) => manifest::run_case(&manifest, *i, &root, &references),
            Task::ParSimAgainstTumSim => crosscheck::run(&root),
            Task::RigidLimit => rigid_limit::run(&root),
        })
        .collect();
    let mut sections: Vec<Section> = Vec::new();
    let mut plots: Vec<Plot> = Vec::new();
    for r in results {
        sections.extend(r.sections);
        plots.extend(r.plots);
    }
    if let Some(only) = &args.only {
        sections.retain(|s| s.id.starts_with(only.as_str()));
    }

    print!("{}", report::console(&sections));
    let failed = sections.iter().any(Section::failed);

    if args.only.is_some() {
        println!("(--only: report not written)");
    } else {
        let data_sets = vec![
            ("EDL_US76_DIR".to_string(), us76_dir.is_some()),
            ("EDL_NESC_DIR".to_string(), nesc_dir.is_some()),
        ];
        let md = report::markdown(&sections, &data_sets, data_set::ci());
        let dir = root.join("validation/report");
        if args.check {
            let stale = stale_files(&dir, &md, &plots)?;
            if !stale.is_empty() {
                eprintln!(
                    "validation/report is stale (rerun `cargo xtask validate` and commit): {}",
                    stale.join(", ")
                );
                return Ok(ExitCode::FAILURE);
            }
            println!("validation/report is up to date");
        } else {
            write_report(&dir, &md, &plots)?;
            println!(
                "wrote validation/report/README.md and {} plots",
                plots.len()
            );
        }
    }
    Ok(if failed {
        ExitCode::FAILURE
    } else {
        ExitCode::SUCCESS
    })
}

fn write_report(dir: &Path, md: &str, plots: &[Plot]) -> Result<()> {
    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    // Remove plots of earlier runs that are no longer produced.
    for entry in std::fs::read_dir(dir)? {
        let path = entry?.path();
        if path.extension().is_some_and(|e| e == "svg") {
            let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("");
            if !plots.iter().any(|p| p.file == name) {
                std::fs::remove_file(&path)
                    .with_context(|| format!("removing {}", path.display()))?;
            }
        }
    }
    std::fs::write(dir.join("README.md"), md).context("writing the report")?;
    for p in plots {
        std::fs::write(dir.join(&p.file), &p.svg).with_context(|| format!("writing {}", p.file))?;
    }
    Ok(())
}

fn stale_files(dir: &Path, md: &str, plots: &[Plot]) -> Result<Vec<String>> {
    let mut stale = Vec::new();
    let same = |name: &str, text: &str| {
        std::fs::read_to_string(dir.join(name)).is_ok_and(|old| old == text)
    };
    if !same("README.md", md) {
        stale.push("README.md".to_string());
    }
    for p in plots {
        if !same(&p.file, &p.svg) {
            stale.push(p.file.clone());
        }
    }
    Ok(stale)
}
