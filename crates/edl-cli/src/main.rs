//! `edl`: the command-line front end of the edl toolkit.
//!
//! Thin layer over the library crates: argument parsing (clap), error reporting and exit
//! codes. Exit code 0 on success, 2 on bad arguments or bad input files, 1 on a run that
//! failed after it started (or an output that could not be written).
//!
//! - `edl run CASE.ron --out DIR [--max-steps N] [--max-wall-time-s S] [--no-report]`: one
//!   ParSim, TumSim or flight case → trajectory.csv, events.csv, summary.json, SVG plots, report.html
//!   (not with `--no-report`), a short report on stdout (its last line names the files
//!   written) and the run's warnings on stderr. `--max-steps`/`--max-wall-time-s` override the case's
//!   `budget` (also for every run of `edl study`).
//! - `edl check FILE.ron...`: validate case or study files without running them.
//! - `edl study STUDY.ron --out DIR [--threads N] [--runs A..B] [--no-report]`: a grid or
//!   Monte Carlo study; with `--runs`, one shard of it; `--no-report` writes every output but
//!   report.html, and the last line names the reports (report.html and summary.md, or
//!   summary.md alone). The summary line gives the runs, failures and warnings,
//!   a grid's optimum, and for runs that report a landing point (3-D ParSim) its spread
//!   (`edl_study::output::landing_spread`: mean ± standard deviation of north and east, the
//!   distance from the launch site at p50/p95/p99 and its maximum).
//! - `edl study merge SHARD_DIR... --out DIR`: join shards into the study's full outputs.
//!
//! A rejected case or study file is reported on one line `file:line:column: message`, then
//! with its source snippet and a label under the offending value ([`diagnostic`]).
//!
//! Outputs are staged beside `--out` and moved into place when complete; Ctrl-C removes the
//! staging directory and leaves `--out` as it was (edl_study::staging).

mod atmosphere;
mod cases;
mod diagnostic;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// Entry, descent and landing simulation for sounding-rocket payloads and capsules.
#[derive(Debug, Parser)]
#[command(name = "edl", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Print the US Standard Atmosphere 1976 as CSV over an altitude range.
    Atmosphere(atmosphere::AtmosphereArgs),
    /// Run one case file (ParSim, TumSim or flight) and write its outputs.
    Run(cases::RunArgs),
    /// Validate case or study files without running them.
    Check(cases::CheckArgs),
    /// Run a grid or Monte Carlo study (or one shard of it), or merge shards.
    Study(cases::StudyArgs),
}

fn main() -> ExitCode {
    // Ctrl-C: remove the staging directories of unfinished outputs, leave `--out` as it was.
    let _ = ctrlc::set_handler(|| {
        edl_study::staging::remove_temporaries();
        cases::warn("interrupted: no outputs written");
        std::process::exit(130);
    });
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(error) if error.use_stderr() => {
            // Bad arguments: one line on stderr (clap's first line names the problem; its
            // usage and tip lines follow with `--help`), exit code 2.
            let rendered = error.render().to_string();
            let first_line = rendered
                .lines()
                .next()
                .unwrap_or("error: invalid arguments");
            cases::warn(&format!("{first_line} (see `edl --help`)"));
            return ExitCode::from(2);
        }
        Err(help_or_version) => {
            let _ = help_or_version.print();
            return ExitCode::SUCCESS;
        }
    };
    match cli.command {
        Command::Atmosphere(args) => atmosphere::run(&args),
        Command::Run(args) => cases::run(&args),
        Command::Check(args) => cases::check(&args),
        Command::Study(args) => cases::study(&args),
    }
}
