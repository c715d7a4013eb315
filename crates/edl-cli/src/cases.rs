//! `edl run`, `edl check`, `edl study` and `edl study merge`.
//!
//! Everything printed on stdout goes through [`say`]: a closed pipe (`edl run … | head`) ends
//! the program quietly with exit code 0 instead of a panic. Errors go to stderr with the file
//! name, and exit code 2 for bad input (arguments, files), 1 for a run that failed after it
//! started or an output that could not be written.

use std::io::{ErrorKind, IsTerminal, Write};
use std::path::PathBuf;
use std::process::ExitCode;

use edl_core::limits::format_number;
use edl_study::{Overrides, RunOptions, StudyError};

/// Budget overrides shared by `edl run` and `edl study`.
#[derive(Debug, clap::Args)]
pub struct BudgetArgs {
    /// Step budget of each run: overrides the case's `budget.max_steps` (1 ... 1e9).
    #[arg(long, value_name = "N")]
    pub max_steps: Option<u64>,
    /// Wall-clock budget of each run (s): overrides `budget.max_wall_time_s` (0.001 ... 86400).
    #[arg(long, value_name = "S", allow_negative_numbers = true)]
    pub max_wall_time_s: Option<f64>,
}

impl BudgetArgs {
    fn overrides(&self) -> Overrides {
        Overrides {
            max_steps: self.max_steps,
            max_wall_time_s: self.max_wall_time_s,
        }
    }
}

/// Arguments of `edl run`.
#[derive(Debug, clap::Args)]
pub struct RunArgs {
    /// The case file (ParSim, TumSim or flight, recognised from its first item).
    pub case: PathBuf,
    /// Output directory (created if needed).
    #[arg(long)]
    pub out: PathBuf,
    /// Do not write report.html.
    #[arg(long)]
    pub no_report: bool,
    #[command(flatten)]
    pub budget: BudgetArgs,
}

/// Arguments of `edl check`.
#[derive(Debug, clap::Args)]
pub struct CheckArgs {
    /// The case or study file(s) to validate.
    #[arg(required = true)]
    pub files: Vec<PathBuf>,
}

/// Arguments of `edl study`.
#[derive(Debug, clap::Args)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
pub struct StudyArgs {
    /// `merge`: join shard directories.
    #[command(subcommand)]
    pub command: Option<StudyCommand>,
    /// The study file.
    #[arg(required = true)]
    pub study: Option<PathBuf>,
    /// Output directory (created if needed).
    #[arg(long, required = true)]
    pub out: Option<PathBuf>,
    /// Worker threads (default: one per core; at most 1024).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Compute only runs A..B (B exclusive) and write a shard for `edl study merge`.
    #[arg(long, value_name = "A..B")]
    pub runs: Option<String>,
    /// Leave report.html out of the outputs (the others are the same; a shard has none).
    #[arg(long)]
    pub no_report: bool,
    #[command(flatten)]
    pub budget: BudgetArgs,
}

/// Subcommands of `edl study`.
#[derive(Debug, clap::Subcommand)]
pub enum StudyCommand {
    /// Merge shard directories (from `--runs A..B`) into the full outputs of the study.
    Merge {
        /// The shard directories, in any order.
        #[arg(required = true)]
        shards: Vec<PathBuf>,
        /// Output directory.
        #[arg(long)]
        out: PathBuf,
    },
}

/// Prints a line on stdout; a closed pipe ends the program quietly (exit 0: the reader has
/// what it wanted), another write error with exit code 1.
pub fn say(line: &str) {
    let mut out = std::io::stdout().lock();
    if let Err(e) = writeln!(out, "{line}").and_then(|()| out.flush()) {
        if e.kind() == ErrorKind::BrokenPipe {
            std::process::exit(0);
        }
        let _ = writeln!(std::io::stderr(), "error: cannot write to stdout: {e}");
        std::process::exit(1);
    }
}

/// Prints a line on stderr, ignoring a closed stderr.
pub fn warn(line: &str) {
    let _ = writeln!(std::io::stderr(), "{line}");
}

fn fail(error: &StudyError) -> ExitCode {
    let report = miette::miette!("{error}");
    warn(&format!("{report:?}"));
    // The place in the file, after the one-line message that stays first.
    if let Some(snippet) = edl_study::in_memory::CaseProblem::from_study_error(error)
        .as_ref()
        .and_then(crate::diagnostic::snippet)
    {
        warn(&format!("{snippet:?}"));
    }
    ExitCode::from(if error.is_input_error() { 2 } else { 1 })
}

fn usage(message: &str) -> ExitCode {
    let report = miette::miette!("{message}");
    warn(&format!("{report:?}"));
    ExitCode::from(2)
}

fn print_warnings(file: &std::path::Path, warnings: &[edl_core::warning::Warning]) {
    for w in warnings {
        warn(&format!("{}: {w}", file.display()));
    }
}

/// `edl run`.
pub fn run(args: &RunArgs) -> ExitCode {
    match edl_study::single::run_case_with(
        &args.case,
        &args.out,
        &args.budget.overrides(),
        !args.no_report,
    ) {
        Ok(run) => {
            say(&run.report);
            let maps = if args.out.join("trajectory.geojson").is_file() {
                ", trajectory.geojson, trajectory.kml"
            } else {
                ""
            };
            let report = if args.no_report { "" } else { ", report.html" };
            say(&format!(
                "wrote trajectory.csv, events.csv, summary.json{maps}{report} and plots to {}",
                args.out.display()
            ));
            print_warnings(&args.case, &run.warnings);
            ExitCode::SUCCESS
        }
        Err(e) => fail(&e),
    }
}

fn is_study(path: &std::path::Path) -> bool {
    std::fs::read_to_string(path).is_ok_and(|t| edl_study::load::first_item_name(&t) == "Study")
}

/// `edl check`: everything `edl run` / `edl study` would reject for input reasons, without
/// running (a study's nominal case is run once, to check its metric names).
pub fn check(args: &CheckArgs) -> ExitCode {
    for file in &args.files {
        let result = if is_study(file) {
            edl_study::check_study(file, &Overrides::default()).map(|(s, nominal)| {
                let mut what = format!("study of {} runs ({})", s.len(), s.simulator_name());
                if let edl_study::study::Outcome::Failed(f) = &nominal.outcome {
                    what.push_str(&format!(
                        "; the nominal run {}: {}",
                        f.status(),
                        f.message()
                    ));
                }
                (what, Vec::new())
            })
        } else {
            edl_study::check_case(file, &Overrides::default())
                .map(|c| (format!("{:?} case", c.kind), c.warnings))
        };
        match result {
            Ok((what, warnings)) => {
                say(&format!("{}: ok ({what})", file.display()));
                print_warnings(file, &warnings);
            }
            Err(e) => return fail(&e),
        }
    }
    ExitCode::SUCCESS
}

/// The report files of a study's outputs in `out`: report.html (when written) and summary.md.
fn reports(out: &std::path::Path, html_report: bool) -> String {
    let summary = out.join("summary.md").display().to_string();
    if html_report {
        format!("{} and {summary}", out.join("report.html").display())
    } else {
        summary
    }
}

/// `edl study` and `edl study merge`.
pub fn study(args: &StudyArgs) -> ExitCode {
    if let Some(StudyCommand::Merge { shards, out }) = &args.command {
        return match edl_study::merge(shards, out) {
            Ok(a) => {
                say(&format!(
                    "merged {} shards: {} runs, {} failed, {} with warnings; wrote {}",
                    shards.len(),
                    a.failures.1,
                    a.failures.0,
                    a.warnings.0,
                    reports(out, true)
                ));
                ExitCode::SUCCESS
            }
            Err(e) => fail(&e),
        };
    }
    let (Some(path), Some(out)) = (&args.study, &args.out) else {
        return usage("`edl study` needs a study file and --out DIR");
    };
    let runs = match args.runs.as_deref().map(edl_study::parse_range).transpose() {
        Ok(r) => r,
        Err(m) => return usage(&format!("--runs: {m}")),
    };
    let study = match edl_study::load_study_with(path, &args.budget.overrides()) {
        Ok(s) => s,
        Err(e) => return fail(&e),
    };
    let options = RunOptions {
        threads: args.threads,
        runs,
        html_report: !args.no_report,
    };
    if let Err(e) = options.check(&study) {
        return fail(&e);
    }
    let count = options.runs.as_ref().map_or(study.len(), |r| r.len()) as u64;
    let bar = std::io::stderr().is_terminal().then(|| {
        let bar = indicatif::ProgressBar::new(count);
        if let Ok(style) = indicatif::ProgressStyle::with_template(
            "{bar:40} {pos}/{len} runs, {elapsed} elapsed, ETA {eta}",
        ) {
            bar.set_style(style);
        }
        bar
    });
    let tick = || {
        if let Some(b) = &bar {
            b.inc(1);
        }
    };
    let result = edl_study::run_study(&study, out, &options, Some(&tick));
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    match result {
        Ok(outcome) => {
            let table = &outcome.table;
            let failed = table.rows().filter(|r| !r.is_ok()).count();
            let warned = table.rows().filter(|r| r.warnings > 0).count();
            let what = if options.runs.is_some() {
                "shard"
            } else {
                "study"
            };
            say(&format!(
                "{what}: {} runs, {failed} failed, {warned} with warnings; outputs in {}",
                table.len(),
                out.display()
            ));
            if let Some(a) = &outcome.analysis {
                if study.is_grid() {
                    say(&format!(
                        "feasible: {} of {} grid points",
                        a.feasible.len(),
                        table.len()
                    ));
                    if let Some(i) = a.optimum {
                        let row = table.row(i);
                        let inputs: Vec<String> = outcome
                            .table
                            .parameters
                            .iter()
                            .zip(row.inputs)
                            .enumerate()
                            .map(|(j, (p, x))| match outcome.table.label(j, *x) {
                                Some(text) => format!("{p} = \"{text}\""),
                                None => format!("{p} = {}", format_number(*x)),
                            })
                            .collect();
                        say(&format!(
                            "optimum: run {}: {}",
                            row.index,
                            inputs.join(", ")
                        ));
                    }
                }
                if let Some(lines) = edl_study::output::landing_spread(&outcome.table, a) {
                    say(&lines);
                    if a.landing.is_some() {
                        say(&format!(
                            "landing map: {}; GIS: landing.geojson, landing.kml; statistics: dispersion.json",
                            out.join("landing_map.svg").display()
                        ));
                    }
                }
                say(&format!("report: {}", reports(out, options.html_report)));
            }
            ExitCode::SUCCESS
        }
        Err(e) => fail(&e),
    }
}
