//! `cargo xtask fuzz`: the mutation suite of issue 11.
//!
//! Every example (`examples/**/*.ron`) and every validation case file
//! (`validation/cases/**/*.ron` except the manifest) is mutated deterministically (see
//! [`mutate`]) and each mutant is put through the real `edl` binary as a user would: `edl check
//! FILE`, then, if `check` accepts it, `edl run FILE --out DIR` (cases) or `edl study FILE
//! --out DIR` (studies: in full when they have at most [`FULL_STUDY_MAX_RUNS`] runs, else the
//! shard `--runs 0..2`). Each subprocess runs under a wall-clock timeout and, with `prlimit`,
//! an address-space limit. A mutant runs in a copy of its source's folder, subfolders included
//! (a case's sounding in `soundings/`).
//!
//! The data files the cases read are sources too ([`data_sources`]): every `.txt`/`.csv` file a
//! case or study names by a string relative to its folder, and every sounding under
//! `examples/soundings/` (UWyo TEXT:LIST or CSV). A data mutant ([`data`]: numbers by column,
//! blanked cells, dropped, repeated or swapped lines, dropped columns, truncation) replaces
//! the file in the copy, and the case that reads it is checked and run: the first case naming
//! it, or, for a sounding no case names, the first ParSim example with its `wind` set to
//! `Sounding(path: "soundings/NAME")`. A refusal of a data mutant must name the data file with
//! a line (`NAME:LINE`), or the case file with line and column.
//!
//! The outcome is classified against the contract of DESIGN.md §5 ([`exec::Class`]): a
//! rejection must be exit 2 with `FILE:LINE:COL`; an accepted file must run to exit 0 with
//! every output finite, or fail at run time with exit 1 and a message (counted and listed, not
//! a violation). A panic, a signal, a timeout, a non-finite output, a rejection without a
//! location, or `run` rejecting what `check` accepted is a violation: its mutant, command and
//! error are kept in the findings directory, and the task exits 1.
//!
//! Every case file (mutated or a study's base beside it) gets `budget: (max_wall_time_s: W)`
//! (`--run-budget-s`, default 2 s) unless it has a budget: a run is then bounded by its own
//! budget, so the timeout (default 20 s, well above W times the runs of a study) is a hang
//! detector that does not depend on the machine's speed, and "never a run past its budget" is
//! what it checks.
//!
//! Why a subprocess and not a library call: aborts (allocation failure), the kernel's OOM
//! killer and hangs are exactly the failures to catch, and none of them can be caught in
//! process. Why the unmutated files run first: their outputs tell which JSON keys are numbers,
//! so that a `null` in a mutant's output where a number belongs (serde's rendering of a
//! non-finite float) is caught without flagging the legitimately optional fields.

mod data;
mod exec;
mod mutate;
mod scan;

use std::collections::{BTreeMap, BTreeSet};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::time::{Duration, Instant};

use anyhow::{Context, Result, bail};

use self::exec::{Class, Limits, Outcome, Status};
use self::mutate::{Kind, Mutant, Source};

/// A study with at most this many runs is run in full (statistics, plots, summary.md); a larger
/// one only as the shard `--runs 0..2`.
pub const FULL_STUDY_MAX_RUNS: u64 = 16;

/// The run count a Monte Carlo source is also mutated with, so that full studies (statistics
/// and plots) are exercised too.
const SHRUNK_RUNS: &str = "4";

pub const USAGE: &str = "usage: cargo xtask fuzz [--mutants N] [--minutes M] [--seed S] [--jobs J]\n\
\x20                         [--findings DIR] [--timeout SECONDS] [--memory-mib MIB] [--edl PATH]\n\
\n\
  Mutates every example and validation case file and runs each mutant through `edl check`\n\
  and `edl run`/`edl study`, asserting the input contract (exit 2 with file:line:col, or a\n\
  finished run with finite outputs; never a panic, abort, hang or non-finite output).\n\
  --mutants N        number of mutants (default 2000; with --minutes: at most N, and fewer is a failure)\n\
  --minutes M        run until M minutes are up (without --mutants: as many mutants as fit)\n\
  --seed S           mutation seed (default 11); mutant i of seed S is always the same\n\
  --jobs J           parallel edl processes (default 2)\n\
  --findings DIR     where violations and summary.md go (default target/fuzz-findings)\n\
  --timeout SECONDS  wall clock per edl process before it counts as a hang (default 20)\n\
  --memory-mib MIB   address-space limit per edl process via prlimit (default 2048)\n\
  --run-budget-s W   `budget: (max_wall_time_s: W)` put into every case file without one (default 2)\n\
  --edl PATH         the edl binary (default: build target/release/edl)";

#[derive(Debug)]
struct Options {
    mutants: Option<u64>,
    minutes: Option<f64>,
    seed: u64,
    jobs: usize,
    findings: Option<PathBuf>,
    timeout_s: f64,
    run_budget_s: f64,
    memory_mib: u64,
    edl: Option<PathBuf>,
}

fn parse(args: &[String]) -> Result<Option<Options>> {
    let mut o = Options {
        mutants: None,
        minutes: None,
        seed: 11,
        jobs: 2,
        findings: None,
        timeout_s: 20.0,
        run_budget_s: 2.0,
        memory_mib: 2048,
        edl: None,
    };
    let mut it = args.iter();
    while let Some(a) = it.next() {
        let mut value = |name: &str| {
            it.next()
                .cloned()
                .with_context(|| format!("{name} needs a value\n{USAGE}"))
        };
        match a.as_str() {
            "--mutants" => o.mutants = Some(value(a)?.parse().context("--mutants")?),
            "--minutes" => o.minutes = Some(value(a)?.parse().context("--minutes")?),
            "--seed" => o.seed = value(a)?.parse().context("--seed")?,
            "--jobs" => o.jobs = value(a)?.parse().context("--jobs")?,
            "--findings" => o.findings = Some(PathBuf::from(value(a)?)),
            "--timeout" => o.timeout_s = value(a)?.parse().context("--timeout")?,
            "--run-budget-s" => o.run_budget_s = value(a)?.parse().context("--run-budget-s")?,
            "--memory-mib" => o.memory_mib = value(a)?.parse().context("--memory-mib")?,
            "--edl" => o.edl = Some(PathBuf::from(value(a)?)),
            "-h" | "--help" => {
                println!("{USAGE}");
                return Ok(None);
            }
            other => bail!("unknown option `{other}`\n{USAGE}"),
        }
    }
    if o.jobs == 0 {
        bail!("--jobs must be at least 1");
    }
    if !(o.timeout_s.is_finite() && o.timeout_s > 0.0 && o.timeout_s <= 3600.0) {
        bail!("--timeout must lie in (0, 3600] s");
    }
    if o.minutes
        .is_some_and(|m| !(m.is_finite() && m > 0.0 && m <= 7.0 * 24.0 * 60.0))
    {
        bail!("--minutes must lie in (0, 10080]");
    }
    if o.mutants.is_none() && o.minutes.is_none() {
        o.mutants = Some(2000);
    }
    Ok(Some(o))
}

/// Where a source lives and how it is run.
#[derive(Debug)]
struct Target {
    /// Its directory (its siblings are copied beside each mutant).
    dir: PathBuf,
    /// Its file name (the mutant keeps it).
    file: String,
    /// A study (else a case).
    study: bool,
    /// For a data source: the file it replaces and the case that reads it.
    data: Option<DataTarget>,
}

/// How a data source is run: its file, relative to the target's folder, and the text of the
/// case (written as the target's file) that reads it.
#[derive(Debug)]
struct DataTarget {
    /// The data file, relative to the folder (`soundings/el_arenosillo.txt`).
    rel: String,
    /// The case text that reads it.
    case_text: String,
}

impl Target {
    /// The file name a refusal may name with a line: the data file of a data source.
    fn data_name(&self) -> Option<&str> {
        let d = self.data.as_ref()?;
        Some(d.rel.rsplit('/').next().unwrap_or(&d.rel))
    }
}

fn ron_files_under(dir: &Path, out: &mut Vec<PathBuf>) -> Result<()> {
    let mut entries: Vec<PathBuf> = std::fs::read_dir(dir)
        .with_context(|| format!("listing {}", dir.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            ron_files_under(&p, out)?;
        } else if p.extension().is_some_and(|e| e == "ron") {
            out.push(p);
        }
    }
    Ok(())
}

/// The first identifier of a RON text (`ParSimCase`, `TumSimCase`, `Study`).
fn first_item(text: &str) -> &str {
    scan::tokenize(text)
        .into_iter()
        .find(|t| t.kind == scan::TokKind::Ident)
        .map_or("", |t| &text[t.start..t.end])
}

/// A case text (`ParSimCase`, `TumSimCase`, `FlightCase`) without a top-level `budget` gets
/// `budget: (max_wall_time_s: W)` as its first field; other texts are returned unchanged.
fn with_budget(text: &str, wall_s: f64) -> String {
    if !matches!(first_item(text), "ParSimCase" | "TumSimCase" | "FlightCase") {
        return text.to_string();
    }
    let s = scan::scan(text);
    if s.fields.iter().any(|f| f.path == "budget") {
        return text.to_string();
    }
    let toks = scan::tokenize(text);
    let Some(open) = toks.iter().find(|t| t.kind == scan::TokKind::Punct(b'(')) else {
        return text.to_string();
    };
    format!(
        "{}\n    budget: (max_wall_time_s: {wall_s:?}),{}",
        &text[..open.end],
        &text[open.end..]
    )
}

/// `text` with a Monte Carlo `runs:` above [`FULL_STUDY_MAX_RUNS`] set to [`SHRUNK_RUNS`].
fn shrink_runs(text: &str) -> Option<String> {
    let s = scan::scan(text);
    let field = s.fields.iter().find(|f| f.key == "runs")?;
    let n = s
        .numbers
        .iter()
        .find(|n| n.start > field.start && n.end <= field.value_end)?;
    let value: u64 = text[n.start..n.end].replace('_', "").parse().ok()?;
    (value > FULL_STUDY_MAX_RUNS)
        .then(|| format!("{}{SHRUNK_RUNS}{}", &text[..n.start], &text[n.end..]))
}

/// Every source: examples, validation case files, and Monte Carlo studies also shrunk; cases
/// with the run budget `wall_s` (see [`with_budget`]).
fn sources(root: &Path, wall_s: f64) -> Result<(Vec<Source>, Vec<Target>)> {
    let mut files = Vec::new();
    ron_files_under(&root.join("examples"), &mut files)?;
    ron_files_under(&root.join("validation/cases"), &mut files)?;
    let mut srcs = Vec::new();
    let mut targets = Vec::new();
    for path in files {
        let text = std::fs::read_to_string(&path)
            .with_context(|| format!("reading {}", path.display()))?;
        let text = with_budget(&text, wall_s);
        let item = first_item(&text).to_string();
        if !matches!(
            item.as_str(),
            "ParSimCase" | "TumSimCase" | "FlightCase" | "Study"
        ) {
            continue; // the validation manifest
        }
        let rel = path
            .strip_prefix(root)
            .unwrap_or(&path)
            .display()
            .to_string();
        let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
        let file = path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        let study = item == "Study";
        if study {
            if let Some(small) = shrink_runs(&text) {
                srcs.push(Source::new(format!("{rel} (runs: {SHRUNK_RUNS})"), small));
                targets.push(Target {
                    dir: dir.clone(),
                    file: file.clone(),
                    study,
                    data: None,
                });
            }
        }
        srcs.push(Source::new(rel, text));
        targets.push(Target {
            dir,
            file,
            study,
            data: None,
        });
    }
    if srcs.is_empty() {
        bail!(
            "no example or validation case file found under {}",
            root.display()
        );
    }
    let (dsrcs, dtargets) = data_sources(root, &srcs, &targets)?;
    srcs.extend(dsrcs);
    targets.extend(dtargets);
    Ok((srcs, targets))
}

/// Whether `path` is a data file the mutator handles (`.txt`, `.csv`).
fn is_data_file(path: &Path) -> bool {
    path.is_file()
        && path
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("txt") || e.eq_ignore_ascii_case("csv"))
}

/// The data sources: every `.txt`/`.csv` file a case or study names by a string relative to
/// its folder (run through the first case naming it; a study when no case does), and every
/// sounding under `examples/soundings/` that none names (run through the first ParSim example
/// with its `wind` replaced, or added, as `Sounding(path: "soundings/NAME")`).
fn data_sources(
    root: &Path,
    srcs: &[Source],
    targets: &[Target],
) -> Result<(Vec<Source>, Vec<Target>)> {
    // (data file, the index of the source that reads it); cases before studies.
    let mut found: Vec<(PathBuf, usize)> = Vec::new();
    let mut order: Vec<usize> = (0..srcs.len()).collect();
    order.sort_by_key(|&i| targets[i].study);
    for i in order {
        let text = &srcs[i].text;
        for t in scan::tokenize(text) {
            if t.kind != scan::TokKind::Str || t.end < t.start + 2 {
                continue;
            }
            let name = &text[t.start + 1..t.end - 1];
            let path = targets[i].dir.join(name);
            if name.contains('"') || !is_data_file(&path) {
                continue;
            }
            let path = path.canonicalize().unwrap_or(path);
            if !found.iter().any(|(p, _)| *p == path) {
                found.push((path, i));
            }
        }
    }
    let mut out_srcs = Vec::new();
    let mut out_targets = Vec::new();
    let rel_to = |path: &Path, dir: &Path| -> String {
        let dir = dir.canonicalize().unwrap_or_else(|_| dir.to_path_buf());
        path.strip_prefix(&dir)
            .unwrap_or(path)
            .display()
            .to_string()
    };
    let mut add = |path: &Path, case: usize, case_text: String| -> Result<()> {
        let text =
            std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
        let t = &targets[case];
        let rel = rel_to(path, &t.dir);
        let label = format!(
            "{} (read by {})",
            rel_to(path, root),
            srcs[case].label.split(" (").next().unwrap_or_default()
        );
        let name = path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        out_srcs.push(Source::data(label, &name, text));
        out_targets.push(Target {
            dir: t.dir.clone(),
            file: t.file.clone(),
            study: t.study,
            data: Some(DataTarget { rel, case_text }),
        });
        Ok(())
    };
    for (path, case) in &found {
        add(path, *case, srcs[*case].text.clone())?;
    }
    let soundings = root.join("examples/soundings");
    if soundings.is_dir() {
        let carrier = (0..srcs.len()).find(|&i| {
            first_item(&srcs[i].text) == "ParSimCase"
                && targets[i].dir.ends_with("examples")
                && srcs[i].scan.fields.iter().any(|f| f.path == "wind")
        });
        let carrier = carrier.or_else(|| {
            (0..srcs.len()).find(|&i| {
                first_item(&srcs[i].text) == "ParSimCase" && targets[i].dir.ends_with("examples")
            })
        });
        let mut files = Vec::new();
        for e in std::fs::read_dir(&soundings)
            .with_context(|| format!("listing {}", soundings.display()))?
        {
            let p = e?.path();
            if is_data_file(&p) {
                files.push(p.canonicalize().unwrap_or(p));
            }
        }
        files.sort();
        for path in files {
            if found.iter().any(|(p, _)| *p == path) {
                continue;
            }
            let Some(case) = carrier else { break };
            let name = path
                .file_name()
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_default();
            let text = with_wind(
                &srcs[case].text,
                &format!("Sounding(path: \"soundings/{name}\")"),
            );
            add(&path, case, text)?;
        }
    }
    Ok((out_srcs, out_targets))
}

/// `text` (a case) with its top-level `wind` value replaced by `wind`, or `wind: WIND` added as
/// its first field.
fn with_wind(text: &str, wind: &str) -> String {
    let s = scan::scan(text);
    if let Some(f) = s.fields.iter().find(|f| f.path == "wind") {
        let colon = text[f.start..f.value_end]
            .find(':')
            .map_or(f.start, |c| f.start + c + 1);
        return format!("{} {wind}{}", &text[..colon], &text[f.value_end..]);
    }
    let toks = scan::tokenize(text);
    match toks.iter().find(|t| t.kind == scan::TokKind::Punct(b'(')) {
        Some(open) => format!(
            "{}\n    wind: {wind},{}",
            &text[..open.end],
            &text[open.end..]
        ),
        None => text.to_string(),
    }
}

/// What happened to one file.
#[derive(Clone, Debug)]
struct Record {
    /// Mutant index (`None`: the unmutated source).
    index: Option<u64>,
    source: usize,
    kind: Option<Kind>,
    path: String,
    location: String,
    description: String,
    class: Class,
    command: String,
    status: Status,
    stderr: String,
    problems: Vec<String>,
}

/// Shared state of the workers.
struct Ctx<'a> {
    edl: &'a Path,
    limits: Limits,
    work: PathBuf,
    targets: &'a [Target],
    /// Per source directory: its files.
    siblings: BTreeMap<PathBuf, Siblings>,
    /// Per source: the numeric JSON keys of its unmutated run.
    numeric: Vec<BTreeSet<String>>,
}

/// The files of a source directory and its subdirectories, by path relative to it, as copied
/// beside each mutant (case files with the run budget, see [`with_budget`]).
type Siblings = Vec<(PathBuf, Vec<u8>)>;

fn read_siblings(dir: &Path, wall_s: f64) -> Result<Siblings> {
    let mut out = Vec::new();
    read_siblings_into(dir, Path::new(""), wall_s, &mut out)?;
    Ok(out)
}

fn read_siblings_into(dir: &Path, rel: &Path, wall_s: f64, out: &mut Siblings) -> Result<()> {
    let mut entries: Vec<PathBuf> = std::fs::read_dir(dir)
        .with_context(|| format!("listing {}", dir.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .collect();
    entries.sort();
    for p in entries {
        let Some(name) = p.file_name().map(ToOwned::to_owned) else {
            continue;
        };
        if p.is_dir() {
            read_siblings_into(&p, &rel.join(&name), wall_s, out)?;
            continue;
        }
        if !p.is_file() {
            continue;
        }
        let bytes = std::fs::read(&p).with_context(|| format!("reading {}", p.display()))?;
        let bytes = match (
            p.extension().is_some_and(|e| e == "ron"),
            String::from_utf8(bytes),
        ) {
            (true, Ok(text)) => with_budget(&text, wall_s).into_bytes(),
            (_, Ok(text)) => text.into_bytes(),
            (_, Err(e)) => e.into_bytes(),
        };
        out.push((rel.join(name), bytes));
    }
    Ok(())
}

fn write_siblings(siblings: &Siblings, to: &Path) -> Result<()> {
    std::fs::create_dir_all(to).with_context(|| format!("creating {}", to.display()))?;
    for (rel, bytes) in siblings {
        let path = to.join(rel);
        if let Some(parent) = path.parent() {
            std::fs::create_dir_all(parent)
                .with_context(|| format!("creating {}", parent.display()))?;
        }
        std::fs::write(&path, bytes).with_context(|| format!("writing {}", path.display()))?;
    }
    Ok(())
}

/// The run count `edl check` printed for a study ("ok (study of 240 runs (parsim))").
fn study_runs(check_stdout: &str) -> Option<u64> {
    let rest = check_stdout.split("study of ").nth(1)?;
    rest.split_whitespace().next()?.parse().ok()
}

fn status_text(s: Status) -> String {
    match s {
        Status::Exited(c) => format!("exit {c}"),
        Status::Signal(sig) => format!("signal {sig}"),
        Status::TimedOut => "timeout".into(),
    }
}

/// Runs `text` as the file of `target` in `dir`: check, then run or study. Returns the class,
/// the command that decided it, its outcome and the output problems.
fn exercise(
    ctx: &Ctx<'_>,
    source: usize,
    mutant: Option<&Mutant>,
    text: &str,
    dir: &Path,
) -> Result<(Class, String, Outcome, Vec<String>)> {
    let target = &ctx.targets[source];
    let siblings = ctx
        .siblings
        .get(&target.dir)
        .context("source directory not read")?;
    write_siblings(siblings, dir)?;
    match &target.data {
        Some(d) => {
            std::fs::write(dir.join(&target.file), &d.case_text).context("writing the case")?;
            std::fs::write(dir.join(&d.rel), text).context("writing the mutant")?;
        }
        None => std::fs::write(dir.join(&target.file), text).context("writing the mutant")?,
    }
    let file = target.file.as_str();
    let check = exec::run(ctx.edl, &["check", file], dir, &ctx.limits)?;
    let class = match (exec::classify_check(&check, file), target.data_name()) {
        // A data file's content is located by its own name and line.
        (Some(Class::RejectedWithoutLocation), Some(name))
            if exec::has_line(&check.stderr, name) =>
        {
            Some(Class::Rejected)
        }
        (class, _) => class,
    };
    if let Some(class) = class {
        return Ok((class, format!("edl check {file}"), check, Vec::new()));
    }
    let mut args = vec![];
    if target.study {
        args.extend(["study", file, "--out", "out", "--threads", "1"]);
        if study_runs(&check.stdout).is_none_or(|n| n > FULL_STUDY_MAX_RUNS) {
            args.extend(["--runs", "0..2"]);
        }
    } else {
        args.extend(["run", file, "--out", "out"]);
    }
    let run = exec::run(ctx.edl, &args, dir, &ctx.limits)?;
    let dropped = mutant
        .filter(|m| m.kind == Kind::DropField)
        .map(|m| m.path.rsplit(['.', ']']).next().unwrap_or(""));
    let mut scanned = exec::Scanned::default();
    if run.status == Status::Exited(0) {
        let empty = BTreeSet::new();
        let numeric = ctx.numeric.get(source).unwrap_or(&empty);
        scanned = exec::scan_outputs(&dir.join("out"), numeric, dropped);
        // The report printed on stdout is an output too.
        let printed = exec::non_finite_words(&run.stdout);
        scanned
            .non_finite
            .extend(printed.into_iter().take(5).map(|l| format!("stdout: {l}")));
    }
    let mut class = exec::classify_run(&run, &scanned);
    // A NaN/inf number that `check` let through breaks the contract even when the run copes.
    let non_finite_input = mutant.is_some_and(|m| match m.kind {
        Kind::Number(v) => mutate::NUMBER_VALUES
            .get(v)
            .is_some_and(|x| x.parse::<f64>().is_ok_and(|x| !x.is_finite())),
        _ => false,
    });
    if non_finite_input && !class.is_violation() {
        class = Class::AcceptedNonFinite;
    }
    let mut problems = scanned.non_finite;
    problems.extend(scanned.nulls);
    Ok((class, format!("edl {}", args.join(" ")), run, problems))
}

/// The message of a record for the reports: the first output problem of a non-finite output,
/// the timeout of a hang, else the first error line.
fn message(r: &Record, timeout_s: f64) -> String {
    match r.class {
        Class::NonFinite | Class::NullOutput => r.problems.first().cloned().unwrap_or_default(),
        Class::Hang => {
            let line = exec::first_line(&r.stderr);
            format!("still running after {timeout_s} s {line}")
                .trim()
                .to_string()
        }
        Class::AcceptedNonFinite => format!(
            "check ok; run {}: {}",
            status_text(r.status),
            exec::first_line(&r.stderr)
        )
        .trim_end_matches([' ', ':'])
        .to_string(),
        _ => exec::first_line(&r.stderr),
    }
}

fn record_of(
    ctx: &Ctx<'_>,
    source: usize,
    text: &str,
    mutant: Option<&Mutant>,
    dir: &Path,
) -> Result<Record> {
    let (class, command, outcome, problems) = exercise(ctx, source, mutant, text, dir)?;
    Ok(Record {
        index: mutant.map(|m| m.index),
        source,
        kind: mutant.map(|m| m.kind),
        path: mutant.map(|m| m.path.clone()).unwrap_or_default(),
        location: mutant
            .map(|m| format!("{}:{}", m.line, m.col))
            .unwrap_or_default(),
        description: mutant.map_or_else(|| "unmutated".into(), |m| m.description.clone()),
        class,
        command,
        status: outcome.status,
        stderr: outcome.stderr,
        problems,
    })
}

/// Digits masked, for grouping messages that differ only in numbers.
fn masked(s: &str) -> String {
    let mut out = String::new();
    let mut in_digits = false;
    for c in s.chars() {
        if c.is_ascii_digit() {
            if !in_digits {
                out.push('#');
            }
            in_digits = true;
        } else {
            out.push(c);
            in_digits = false;
        }
    }
    out
}

fn finding_name(r: &Record) -> String {
    match r.index {
        Some(i) => format!("{i:06}-{}", r.class.tag()),
        None => format!("unmutated-{}-{}", r.source, r.class.tag()),
    }
}

fn write_finding(
    findings: &Path,
    r: &Record,
    sources: &[Source],
    targets: &[Target],
    text: &str,
) -> Result<()> {
    let dir = findings.join(finding_name(r));
    std::fs::create_dir_all(&dir).with_context(|| format!("creating {}", dir.display()))?;
    let target = &targets[r.source];
    match (&target.data, target.data_name()) {
        (Some(d), Some(name)) => {
            std::fs::write(dir.join(&target.file), &d.case_text)?;
            std::fs::write(dir.join(name), text)?;
        }
        _ => std::fs::write(dir.join(&target.file), text)?,
    }
    let mut md = String::new();
    let _ = writeln!(md, "# {}: {}\n", r.class.name(), sources[r.source].label);
    if let Some(k) = r.kind {
        let _ = writeln!(
            md,
            "- mutation: {} at {} (`{}`): {}",
            k.name(),
            r.location,
            r.path,
            r.description
        );
    }
    let _ = writeln!(
        md,
        "- command: `{}` (in a copy of {}, beside its files)",
        r.command,
        target
            .dir
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default()
    );
    let _ = writeln!(md, "- result: {}", status_text(r.status));
    match (&target.data, target.data_name()) {
        (Some(d), Some(name)) => {
            let _ = writeln!(
                md,
                "- reproduce: copy `{}` into the source's directory and `{name}` over its `{}`, and run the command there",
                target.file, d.rel
            );
        }
        _ => {
            let _ = writeln!(
                md,
                "- reproduce: copy `{}` into the source's directory and run the command there",
                target.file
            );
        }
    }
    if !r.problems.is_empty() {
        let _ = writeln!(md, "\nNon-finite outputs:\n");
        for p in &r.problems {
            let _ = writeln!(md, "- {p}");
        }
    }
    let head: Vec<&str> = r.stderr.lines().take(30).collect();
    let _ = writeln!(
        md,
        "\nstderr (first lines):\n\n```\n{}\n```",
        head.join("\n")
    );
    std::fs::write(dir.join("finding.md"), md)?;
    Ok(())
}

/// Removes a findings directory of an earlier run; refuses a directory that is not one.
fn reset_findings(dir: &Path) -> Result<()> {
    if dir.exists() {
        let ours = dir.join("summary.md").exists()
            || std::fs::read_dir(dir)
                .map(|mut d| d.next().is_none())
                .unwrap_or(false);
        if !ours {
            bail!(
                "{} exists and is not a findings directory (no summary.md): refusing to clear it",
                dir.display()
            );
        }
        std::fs::remove_dir_all(dir).with_context(|| format!("clearing {}", dir.display()))?;
    }
    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))
}

fn build_edl(root: &Path) -> Result<PathBuf> {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let status = std::process::Command::new(cargo)
        .args(["build", "--release", "--locked", "-p", "edl-cli"])
        .current_dir(root)
        .status()
        .context("running cargo build")?;
    if !status.success() {
        bail!("cargo build --release -p edl-cli failed");
    }
    let target_dir =
        std::env::var_os("CARGO_TARGET_DIR").map_or_else(|| root.join("target"), PathBuf::from);
    Ok(target_dir.join("release/edl"))
}

/// `cargo xtask fuzz ARGS`.
pub fn main(args: &[String]) -> Result<ExitCode> {
    let Some(opts) = parse(args)? else {
        return Ok(ExitCode::SUCCESS);
    };
    let root = crate::util::workspace_root();
    let edl = match &opts.edl {
        Some(p) => p.clone(),
        None => build_edl(&root)?,
    };
    if !edl.is_file() {
        bail!("{} does not exist", edl.display());
    }
    // Each edl process runs in its mutant's directory.
    let edl = edl
        .canonicalize()
        .with_context(|| format!("resolving {}", edl.display()))?;
    let findings = opts
        .findings
        .clone()
        .unwrap_or_else(|| root.join("target/fuzz-findings"));
    reset_findings(&findings)?;
    let (srcs, targets) = sources(&root, opts.run_budget_s)?;
    let memory_bytes = exec::prlimit_available().then_some(opts.memory_mib * 1024 * 1024);
    if memory_bytes.is_none() {
        println!("fuzz: prlimit not available: no memory limit");
    }
    let work = std::env::temp_dir().join(format!("edl-fuzz-{}", std::process::id()));
    std::fs::create_dir_all(&work).with_context(|| format!("creating {}", work.display()))?;
    let mut siblings = BTreeMap::new();
    for t in &targets {
        if !siblings.contains_key(&t.dir) {
            siblings.insert(t.dir.clone(), read_siblings(&t.dir, opts.run_budget_s)?);
        }
    }
    let mut ctx = Ctx {
        siblings,
        edl: &edl,
        limits: Limits {
            timeout: Duration::from_secs_f64(opts.timeout_s),
            memory_bytes,
        },
        work: work.clone(),
        targets: &targets,
        numeric: Vec::new(),
    };
    let result = fuzz(&mut ctx, &opts, &srcs, &findings);
    let _ = std::fs::remove_dir_all(&work);
    result
}

fn fuzz(ctx: &mut Ctx<'_>, opts: &Options, srcs: &[Source], findings: &Path) -> Result<ExitCode> {
    let started = Instant::now();
    // The unmutated sources: they must pass, and they tell which JSON keys are numbers.
    let mut baseline = Vec::new();
    let mut numeric = Vec::new();
    for (i, src) in srcs.iter().enumerate() {
        let dir = ctx.work.join(format!("unmutated-{i}"));
        let r = record_of(ctx, i, &src.text, None, &dir)?;
        numeric.push(exec::numeric_json_keys(&dir.join("out")));
        let _ = std::fs::remove_dir_all(&dir);
        if r.class.is_violation() || r.class != Class::RanClean {
            write_finding(findings, &r, srcs, ctx.targets, &src.text)?;
        }
        baseline.push(r);
    }
    ctx.numeric = numeric;
    println!(
        "fuzz: {} sources, unmutated runs in {:.1} s; seed {}, {} jobs, timeout {} s, memory {}",
        srcs.len(),
        started.elapsed().as_secs_f64(),
        opts.seed,
        opts.jobs,
        opts.timeout_s,
        ctx.limits.memory_bytes.map_or_else(
            || "unlimited".into(),
            |b| format!("{} MiB", b / (1024 * 1024))
        ),
    );

    let start = Instant::now();
    let deadline = opts
        .minutes
        .map(|m| start + Duration::from_secs_f64(m * 60.0));
    let cap = opts.mutants.unwrap_or(u64::MAX);
    let next = AtomicU64::new(0);
    let stop = AtomicBool::new(false);
    let records: Mutex<Vec<Record>> = Mutex::new(Vec::new());
    let error: Mutex<Option<anyhow::Error>> = Mutex::new(None);
    let ctx: &Ctx<'_> = ctx;
    std::thread::scope(|s| {
        for _ in 0..opts.jobs {
            s.spawn(|| {
                while !stop.load(Ordering::Relaxed) {
                    if deadline.is_some_and(|d| Instant::now() >= d) {
                        break;
                    }
                    let i = next.fetch_add(1, Ordering::Relaxed);
                    if i >= cap {
                        break;
                    }
                    let outcome = (|| -> Result<Option<Record>> {
                        let Some(m) = mutate::generate(opts.seed, i, srcs) else {
                            return Ok(None);
                        };
                        let dir = ctx.work.join(format!("m{i}"));
                        let r = record_of(ctx, m.source, &m.text, Some(&m), &dir);
                        let _ = std::fs::remove_dir_all(&dir);
                        let r = r?;
                        if r.class.is_violation() || r.class == Class::NullOutput {
                            write_finding(findings, &r, srcs, ctx.targets, &m.text)?;
                        }
                        Ok(Some(r))
                    })();
                    match outcome {
                        Ok(Some(r)) => {
                            let mut all = records.lock().unwrap_or_else(|e| e.into_inner());
                            all.push(r);
                            let n = all.len();
                            if n % 250 == 0 {
                                let v = all.iter().filter(|r| r.class.is_violation()).count();
                                println!(
                                    "fuzz: {n} mutants, {v} violations, {:.0} s",
                                    start.elapsed().as_secs_f64()
                                );
                            }
                        }
                        Ok(None) => {}
                        Err(e) => {
                            *error.lock().unwrap_or_else(|e| e.into_inner()) = Some(e);
                            stop.store(true, Ordering::Relaxed);
                        }
                    }
                }
            });
        }
    });
    if let Some(e) = error.into_inner().unwrap_or_else(|e| e.into_inner()) {
        return Err(e.context("fuzz harness failure"));
    }
    let mut records = records.into_inner().unwrap_or_else(|e| e.into_inner());
    records.sort_by_key(|r| r.index);
    let elapsed = start.elapsed();
    let short = opts.minutes.is_some() && opts.mutants.is_some_and(|n| (records.len() as u64) < n);

    let summary = summary(opts, srcs, &baseline, &records, elapsed, ctx);
    std::fs::write(findings.join("summary.md"), &summary).context("writing summary.md")?;
    print!("{}", console(&summary));
    println!("fuzz: findings in {}", findings.display());
    let violations = records
        .iter()
        .chain(&baseline)
        .filter(|r| r.class.is_violation())
        .count();
    let baseline_bad = baseline
        .iter()
        .filter(|r| r.class != Class::RanClean)
        .count();
    if short {
        println!(
            "fuzz: only {} of {} mutants within {} minutes",
            records.len(),
            opts.mutants.unwrap_or(0),
            opts.minutes.unwrap_or(0.0)
        );
    }
    Ok(if violations > 0 || baseline_bad > 0 || short {
        ExitCode::FAILURE
    } else {
        ExitCode::SUCCESS
    })
}

/// The summary without its long lists, for the console.
fn console(summary: &str) -> String {
    let mut out = String::new();
    let mut lines_in_section = 0;
    for line in summary.lines() {
        if line.starts_with('#') {
            lines_in_section = 0;
        }
        lines_in_section += 1;
        if lines_in_section <= 45 {
            out.push_str(line);
            out.push('\n');
        } else if lines_in_section == 46 {
            out.push_str("... (see summary.md)\n");
        }
    }
    out
}

/// A group of violations: class, source label, field path, masked message.
type GroupKey = (Class, String, String, String);
/// Its count, mutation kinds and records.
type Group<'a> = (usize, BTreeSet<String>, Vec<&'a Record>);

/// Writes a table of `records` grouped by class, source, field path and first message (digits
/// masked); returns the number of groups. `for_review` only changes the heading.
fn group_table(
    md: &mut String,
    records: &[&Record],
    srcs: &[Source],
    timeout_s: f64,
    for_review: Option<()>,
) -> usize {
    let mut groups: BTreeMap<GroupKey, Group<'_>> = BTreeMap::new();
    for r in records {
        let msg = message(r, timeout_s);
        let e = groups
            .entry((
                r.class,
                srcs[r.source].label.clone(),
                r.path.clone(),
                masked(&msg),
            ))
            .or_default();
        e.0 += 1;
        e.1.insert(r.kind.map(Kind::name).unwrap_or_default());
        e.2.push(r);
    }
    if for_review.is_none() {
        let _ = writeln!(
            md,
            "\n## Violations: {} in {} groups\n",
            records.len(),
            groups.len()
        );
        let _ = writeln!(
            md,
            "Grouped by class, source, field path and first error line (digits masked). Each finding directory holds the mutant and its stderr.\n"
        );
    }
    let _ = writeln!(
        md,
        "| class | source | field | kinds | count | example | first line |\n|---|---|---|---|---:|---|---|"
    );
    for ((class, source, path, _), (n, kinds, rs)) in &groups {
        let ex = rs[0];
        let msg = message(ex, timeout_s);
        let _ = writeln!(
            md,
            "| {} | {} | `{}` | {} | {n} | {} ({}) | {} |",
            class.name(),
            source,
            path,
            kinds.iter().cloned().collect::<Vec<_>>().join(", "),
            finding_name(ex),
            ex.description.replace('|', "\\|"),
            msg.replace('|', "\\|")
                .chars()
                .take(160)
                .collect::<String>()
        );
    }
    groups.len()
}

fn summary(
    opts: &Options,
    srcs: &[Source],
    baseline: &[Record],
    records: &[Record],
    elapsed: Duration,
    ctx: &Ctx<'_>,
) -> String {
    let mut md = String::new();
    let violations = records.iter().filter(|r| r.class.is_violation()).count();
    let _ = writeln!(md, "# edl mutation suite (`cargo xtask fuzz`)\n");
    let _ = writeln!(
        md,
        "{} mutants of {} sources, seed {}, {} jobs, {:.1} s; per edl process: timeout {} s, memory {}. **{} violations.**\n",
        records.len(),
        srcs.len(),
        opts.seed,
        opts.jobs,
        elapsed.as_secs_f64(),
        opts.timeout_s,
        ctx.limits.memory_bytes.map_or_else(
            || "unlimited".into(),
            |b| format!("{} MiB", b / (1024 * 1024))
        ),
        violations
    );

    let _ = writeln!(md, "## Unmutated sources\n");
    for r in baseline {
        let _ = writeln!(
            md,
            "- {}: {}{}",
            srcs[r.source].label,
            r.class.name(),
            if r.class == Class::RanClean {
                String::new()
            } else {
                format!(" ({}: {})", r.command, exec::first_line(&r.stderr))
            }
        );
    }

    let _ = writeln!(md, "\n## Counts per class\n");
    let _ = writeln!(md, "| class | mutants | violation |\n|---|---:|---|");
    for c in Class::ALL {
        let n = records.iter().filter(|r| r.class == c).count();
        let _ = writeln!(
            md,
            "| {} | {n} | {} |",
            c.name(),
            if c.is_violation() { "yes" } else { "no" }
        );
    }

    let _ = writeln!(md, "\n## Counts per mutation kind\n");
    let classes: Vec<Class> = Class::ALL
        .into_iter()
        .filter(|c| records.iter().any(|r| r.class == *c))
        .collect();
    let _ = writeln!(
        md,
        "| kind | total | {} |\n|---|---:|{}",
        classes
            .iter()
            .map(|c| c.name())
            .collect::<Vec<_>>()
            .join(" | "),
        "---:|".repeat(classes.len())
    );
    for k in Kind::all() {
        let of_kind: Vec<&Record> = records.iter().filter(|r| r.kind == Some(k)).collect();
        let cells: Vec<String> = classes
            .iter()
            .map(|c| of_kind.iter().filter(|r| r.class == *c).count().to_string())
            .collect();
        let _ = writeln!(
            md,
            "| {} | {} | {} |",
            k.name(),
            of_kind.len(),
            cells.join(" | ")
        );
    }

    let violating: Vec<&Record> = records.iter().filter(|r| r.class.is_violation()).collect();
    let n_groups = group_table(&mut md, &violating, srcs, opts.timeout_s, None);
    let _ = writeln!(md, "\n(violations: {violations} in {n_groups} groups)");
    let nulls: Vec<&Record> = records
        .iter()
        .filter(|r| r.class == Class::NullOutput)
        .collect();
    let _ = writeln!(
        md,
        "\n## Nulls where the unmutated run has a number: {} (for review)\n",
        nulls.len()
    );
    let _ = writeln!(
        md,
        "Exit 0, every CSV cell and printed number finite, but a JSON `null` where the unmutated file's run has a number: serde's rendering of a non-finite float, or an optional value legitimately absent (a canopy that never opened). Not counted as violations; each is kept in the findings directory.\n"
    );
    group_table(&mut md, &nulls, srcs, opts.timeout_s, Some(()));

    // Run-time failures (exit 1 after check accepted): allowed, listed for review.
    let mut failed: BTreeMap<String, (usize, BTreeSet<String>, String)> = BTreeMap::new();
    for r in records.iter().filter(|r| r.class == Class::RunFailed) {
        let line = exec::first_line(&r.stderr);
        // Grouped by the message up to its details (state, step size), digits masked.
        let head = line.split([';', '(']).next().unwrap_or(&line);
        let e = failed.entry(masked(head)).or_default();
        e.0 += 1;
        e.1.insert(format!("{} `{}`", srcs[r.source].label, r.path));
        if e.2.is_empty() {
            e.2 = format!(
                "{line} [mutant {}: {}]",
                r.index.unwrap_or(0),
                r.description
            );
        }
    }
    let total_failed: usize = failed.values().map(|v| v.0).sum();
    let _ = writeln!(
        md,
        "\n## Run failures (exit 1 after `check` accepted): {total_failed} in {} distinct messages\n",
        failed.len()
    );
    let _ = writeln!(
        md,
        "Allowed when the failure is a run-time outcome (budget, no landing); a failure caused by an input value is a `check`/`run` gap (issue 11 class 5).\n"
    );
    let _ = writeln!(md, "| count | message (example) | sites |\n|---:|---|---|");
    let mut failed: Vec<_> = failed.into_iter().collect();
    failed.sort_by(|a, b| b.1.0.cmp(&a.1.0).then(a.0.cmp(&b.0)));
    for (_, (n, sites, example)) in failed {
        let sites: Vec<String> = sites.into_iter().take(6).collect();
        let _ = writeln!(
            md,
            "| {n} | {} | {} |",
            example
                .replace('|', "\\|")
                .chars()
                .take(200)
                .collect::<String>(),
            sites.join("; ").replace('|', "\\|")
        );
    }
    md
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn options_parse_with_defaults_and_reject_nonsense() -> Result<()> {
        let args = |s: &str| s.split_whitespace().map(String::from).collect::<Vec<_>>();
        let o = parse(&args(""))?.context("options")?;
        assert_eq!(
            (o.mutants, o.minutes, o.seed, o.jobs),
            (Some(2000), None, 11, 2)
        );
        let o = parse(&args("--minutes 5 --jobs 3 --seed 9"))?.context("options")?;
        assert_eq!(
            (o.mutants, o.minutes, o.seed, o.jobs),
            (None, Some(5.0), 9, 3)
        );
        assert!(parse(&args("--jobs 0")).is_err());
        assert!(parse(&args("--timeout 0")).is_err());
        assert!(parse(&args("--minutes inf")).is_err());
        assert!(parse(&args("--frobnicate")).is_err());
        assert!(parse(&args("--seed")).is_err());
        Ok(())
    }

    #[test]
    fn monte_carlo_runs_are_shrunk_and_small_studies_are_left() {
        let mc = "Study(method: MonteCarlo(runs: 10_000, seed: 3), x: 1)";
        assert_eq!(
            shrink_runs(mc).as_deref(),
            Some("Study(method: MonteCarlo(runs: 4, seed: 3), x: 1)")
        );
        assert_eq!(
            shrink_runs("Study(method: MonteCarlo(runs: 8, seed: 3))"),
            None
        );
        assert_eq!(shrink_runs("Study(method: Grid(axes: []))"), None);
        assert_eq!(first_item("// c\nStudy(x: 1)"), "Study");
    }

    #[test]
    fn cases_get_a_run_budget_once() {
        let case = "// c\nParSimCase(\n    name: \"x\",\n)";
        let with = with_budget(case, 2.0);
        assert_eq!(
            with,
            "// c\nParSimCase(\n    budget: (max_wall_time_s: 2.0),\n    name: \"x\",\n)"
        );
        assert_eq!(with_budget(&with, 5.0), with);
        let study = "Study(base: File(\"a.ron\"))";
        assert_eq!(with_budget(study, 2.0), study);
        let own = "TumSimCase(stages: [(budget: 1)], budget: (max_steps: 10))";
        assert_eq!(with_budget(own, 2.0), own);
    }

    #[test]
    fn study_run_counts_are_read_from_check() {
        assert_eq!(
            study_runs("s.ron: ok (study of 240 runs (parsim))\n"),
            Some(240)
        );
        assert_eq!(study_runs("c.ron: ok (ParSim case)\n"), None);
        assert_eq!(masked("a 12 b 3.5e-7"), "a # b #.#e-#");
    }

    #[test]
    fn every_repository_file_is_a_source() -> Result<()> {
        let root = crate::util::workspace_root();
        let (srcs, targets) = sources(&root, 2.0)?;
        assert_eq!(srcs.len(), targets.len());
        let labels: Vec<&str> = srcs.iter().map(|s| s.label.as_str()).collect();
        for want in [
            "examples/aspire_sr01.ron",
            "examples/stratos3_grid.ron",
            "examples/stratos3_montecarlo.ron",
            "examples/stratos3_montecarlo.ron (runs: 4)",
            "validation/cases/nesc_02.ron",
        ] {
            assert!(labels.contains(&want), "{want} missing from {labels:?}");
        }
        assert!(!labels.iter().any(|l| l.contains("manifest")));
        let studies: Vec<&str> = srcs
            .iter()
            .zip(&targets)
            .filter(|(_, t)| t.study)
            .map(|(s, _)| s.label.as_str())
            .collect();
        // the study files (whole and as 4 runs) and the soundings only a study reads
        for want in [
            "examples/stratos3_grid.ron",
            "examples/stratos3_montecarlo.ron",
            "examples/stratos3_montecarlo.ron (runs: 4)",
            "examples/stratos3_wind_montecarlo.ron",
            "examples/stratos3_wind_montecarlo.ron (runs: 4)",
        ] {
            assert!(studies.contains(&want), "{want} missing from {studies:?}");
        }
        assert!(
            studies
                .iter()
                .all(|l| l.ends_with("ron") || l.ends_with("(runs: 4)") || l.contains("read by")),
            "{studies:?}"
        );
        // Every sounding of examples/soundings/ is a data source, run through a ParSim case
        // that reads it from `soundings/`.
        let mut soundings = 0;
        for entry in std::fs::read_dir(root.join("examples/soundings"))? {
            let p = entry?.path();
            if !is_data_file(&p) {
                continue;
            }
            soundings += 1;
            let name = p.file_name().map(|n| n.to_string_lossy().into_owned());
            let name = name.unwrap_or_default();
            let hit = srcs.iter().zip(&targets).find(|(s, _)| {
                s.label
                    .starts_with(&format!("examples/soundings/{name} (read by "))
            });
            let Some((s, t)) = hit else {
                panic!("{name} is not a source: {labels:?}");
            };
            assert!(s.data.is_some());
            let d = t.data.as_ref().context("data target")?;
            assert_eq!(d.rel, format!("soundings/{name}"));
            assert!(d.case_text.contains(&format!("soundings/{name}")));
        }
        assert!(soundings >= 1);
        // The 3-D fields of the wind example are mutation sites: numbers of the release point,
        // heading, launch site and wind, and the wind's and the Earth's variants.
        let wind = srcs
            .iter()
            .find(|s| s.label == "examples/stratos3_wind.ron")
            .context("examples/stratos3_wind.ron is a source")?;
        let numbers: Vec<&str> = wind.scan.numbers.iter().map(|n| n.path.as_str()).collect();
        for want in [
            "initial.latitude_deg",
            "initial.longitude_deg",
            "initial.heading_deg",
            "launch_site.latitude_deg",
            "launch_site.longitude_deg",
            "launch_site.altitude_m",
        ] {
            assert!(numbers.contains(&want), "{want} not a site: {numbers:?}");
        }
        // its wind is a sounding, whose numbers are mutated as a data source (above)
        assert!(wind.text.contains("wind: Sounding(path: \"soundings/"));
        let variants: Vec<&str> = wind.scan.variants.iter().map(|v| v.path.as_str()).collect();
        for want in ["wind", "earth.model"] {
            assert!(
                variants.contains(&want),
                "{want} not a variant site: {variants:?}"
            );
        }
        // The reefing fields of the reefed example (issue 14) are mutation sites: the step's
        // fraction, its disreef time and inflation numbers, its trigger's and model's variants.
        let reefed = srcs
            .iter()
            .find(|s| s.label == "examples/stratos3_reefed_main.ron")
            .context("examples/stratos3_reefed_main.ron is a source")?;
        let numbers: Vec<&str> = reefed
            .scan
            .numbers
            .iter()
            .map(|n| n.path.as_str())
            .collect();
        for want in [
            "stages[1].reefing[0].drag_area_fraction",
            "stages[1].reefing[0].disreef.time_s",
            "stages[1].reefing[0].inflation.inflation_time_s",
            "stages[1].reefing[0].inflation.shock_load_factor",
        ] {
            assert!(numbers.contains(&want), "{want} not a site: {numbers:?}");
        }
        let variants: Vec<&str> = reefed
            .scan
            .variants
            .iter()
            .map(|v| v.path.as_str())
            .collect();
        for want in [
            "stages[1].reefing[0].disreef",
            "stages[1].reefing[0].inflation",
        ] {
            assert!(
                variants.contains(&want),
                "{want} not a variant site: {variants:?}"
            );
        }
        Ok(())
    }

    #[test]
    fn a_wind_is_replaced_or_added() {
        let case =
            "ParSimCase(\n    name: \"x\",\n    wind: Table(altitude_m: [0.0]),\n    body: (),\n)";
        assert_eq!(
            with_wind(case, "Sounding(path: \"s.txt\")"),
            "ParSimCase(\n    name: \"x\",\n    wind: Sounding(path: \"s.txt\"),\n    body: (),\n)"
        );
        assert_eq!(
            with_wind("ParSimCase(name: \"x\")", "None"),
            "ParSimCase(\n    wind: None,name: \"x\")"
        );
    }

    #[test]
    fn data_files_are_located_by_line() {
        assert!(exec::has_line("x: s.txt:12: bad", "s.txt"));
        assert!(exec::has_line("/tmp/a/s.txt:3:1 bad", "s.txt"));
        assert!(!exec::has_line("s.txt, line 12: bad", "s.txt"));
        assert!(!exec::has_line("s.txt: line 0: bad", "s.txt"));
        assert!(!exec::has_line("s.txt:0: bad", "s.txt"));
    }
}
