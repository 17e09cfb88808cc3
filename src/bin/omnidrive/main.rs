//! The `omnidrive` binary: parses arguments, opens files, reports errors. All the work is in
//! the library.
//!
//! `cli` (clap) → `config` (plain, checked) → one function per command here → `files` for
//! inputs and outputs, `report` for text, `exit` for the status.

mod cli;
mod config;
mod exit;
mod files;
mod flags;
mod golden;
mod logs;
mod planned;
mod progress;
mod report;

use std::io::{self, Write};
use std::process::ExitCode;

use anyhow::{Context, Result};
use clap::{CommandFactory, Parser};
use rayon::prelude::*;

use cli::{Cli, Command};
use config::{
    CheckConfig, ConvertConfig, GenConfig, Job, OdometryConfig, PlotConfig, RetimeConfig,
};
use exit::{BadInput, Exit};
use files::{load_robot, with_output};
use omnidrive::Converter;
use omnidrive::check;
use omnidrive::convert::Reading;
use omnidrive::io::{RowWriter, Rows};
use omnidrive::path::HeadingUnit;
use omnidrive::tools::odometry::Odometry;
use planned::{Input, RetimeJob};
use progress::Progress;
use report::{LimitTable, PlannerContext, PlannerLines, RobotReport};

fn main() -> ExitCode {
    let cli = Cli::parse();
    exit::set_strict(cli.strict);
    let result = match cli.command {
        Command::Convert(args) => run(args.config(), convert),
        Command::Check(args) => run(args.config(), check),
        Command::Odometry(args) => run(args.config(), odometry),
        Command::Gen(args) => run(args.config(), generate),
        Command::Retime(args) => run(args.config(), retime),
        Command::Plot(args) => run(args.config(), plot),
        Command::Diff(args) => run(args.config(), golden::diff),
        Command::Inspect { log } => inspect(&log),
        Command::Completions { shell } => files::completions(shell, &mut Cli::command()),
    };
    let exit = match result {
        Ok(exit) => exit,
        Err(err) => exit::report(&err),
    };
    ExitCode::from(exit as u8)
}

fn inspect(log: &std::path::Path) -> Result<Exit> {
    let mut out = io::stdout().lock();
    logs::inspect(log, &mut out)?;
    out.flush()?;
    Ok(Exit::Ok)
}

/// Runs `command` on a checked config, or fails with the config's usage error.
fn run<C>(config: Result<C, exit::Usage>, command: fn(&C) -> Result<Exit>) -> Result<Exit> {
    command(&config?)
}

fn check(config: &CheckConfig) -> Result<Exit> {
    let robot = load_robot(&config.robot)?;
    for warning in robot.warnings() {
        exit::warn(format_args!("{}: {warning}", config.robot.display()))?;
    }
    let Some(input) = &config.trajectory else {
        let mut out = io::stdout().lock();
        write!(out, "{}", RobotReport::new(&robot))?;
        out.flush()?;
        return Ok(Exit::Ok);
    };
    let converter =
        Converter::new(&robot, config.options.clone()).map_err(exit::Usage::from_library)?;
    let name = input.name();
    files::warn_epoch(input, config.options.delimiter, &config.options.columns)?;
    let (report, context) = match planned::open(input, config.options.path, |r| r)? {
        Input::Rows(reader, at) => {
            at.require_timing(&name)?;
            let report = check::check_limits(&robot, &converter, reader)
                .map_err(|e| at.locate(e))
                .with_context(|| name.clone())?;
            (report, None)
        }
        Input::Planned(p) => {
            let timed = p.timed().with_context(|| name.clone())?;
            let report = check::check_states(&robot, &converter, &timed.states)
                .map_err(planned::at_sample)
                .with_context(|| name.clone())?;
            let context = PlannerContext::new("Choreo", &timed, &robot, &config.options.path);
            (report, Some(context))
        }
    };
    if config.options.path.heading_unit == HeadingUnit::Radians {
        warn_degrees_read_as_radians(&name, &report.heading)?;
    }
    let verdict = if report.within_limits {
        Exit::Ok
    } else {
        Exit::LimitExceeded
    };
    exit::print_verdict(verdict, |out| {
        if config.json {
            let mut value = serde_json::to_value(&report).map_err(io::Error::from)?;
            if let (Some(c), Some(map)) = (&context, value.as_object_mut()) {
                map.insert("planner".into(), c.json(&report));
            }
            serde_json::to_writer_pretty(&mut *out, &value).map_err(io::Error::from)?;
            writeln!(out)
        } else {
            write!(out, "{}", LimitTable(&report))?;
            match &context {
                Some(c) => write!(out, "{}", PlannerLines(&report, c)),
                None => Ok(()),
            }
        }
    })
}

fn odometry(config: &OdometryConfig) -> Result<Exit> {
    refuse_overwrite(&config.input.stream, &config.robot, &config.output)?;
    logs::refuse_log_output(&config.output, "odometry", true)?;
    let robot = load_robot(&config.robot)?;
    let source = config.input.name();
    let path = omnidrive::PathOptions {
        heading_unit: config.options.gyro_unit,
        ..omnidrive::PathOptions::default()
    };
    files::warn_epoch(
        &config.input,
        config.options.delimiter,
        &config.options.columns,
    )?;
    let Input::Rows(input, at) = planned::open(&config.input, path, |r| r)? else {
        return Err(exit::Usage::new("odometry reads wheel positions or speeds").into());
    };
    at.require_timing(&source)?;
    let odometry = Odometry::new(&robot);
    let bag_out = logs::writes_bag(&config.output);
    with_output(&config.output, |out| {
        let mut csv = Vec::new();
        let to: &mut dyn Write = if bag_out { &mut csv } else { out };
        let summary = odometry
            .run(input, to, &config.options)
            .map_err(|e| at.locate(e))
            .with_context(|| source.clone())?;
        if bag_out {
            let csv = (&csv[..], config.options.delimiter);
            logs::write_odometry(csv, at.origin(), summary.from_positions, out)?;
        }
        if let Some((question, degrees)) = summary.gyro_unit_question() {
            let hint = if degrees { "pass" } else { "leave out" };
            exit::warn(format_args!(
                "{source}: {question} Then {hint} --heading-unit deg"
            ))?;
        }
        if let Some(suspect) = summary.slip.suspect() {
            exit::warn(format_args!("{source}: {suspect}"))?;
        }
        Ok(())
    })?;
    Ok(Exit::Ok)
}

/// Refuses an output that is the input or the robot file (compared as files).
fn refuse_overwrite(
    input: &config::Stream,
    robot: &std::path::Path,
    output: &config::Stream,
) -> Result<()> {
    files::refuse_overwrite(input.path().into_iter().chain([robot]), output.path())
}

fn plot(config: &PlotConfig) -> Result<Exit> {
    use omnidrive::tools::plot::PlotLimits;
    logs::refuse_log_output(&config.output, "plot", false)?;
    files::refuse_overwrite(
        config
            .input
            .stream
            .path()
            .into_iter()
            .chain(config.robot.as_deref()),
        config.output.path(),
    )?;
    let robot = config.robot.as_deref().map(load_robot).transpose()?;
    let limits = robot.as_ref().map_or_else(Default::default, PlotLimits::of);
    let title = config.title(robot.as_ref());
    let source = config.input.name();
    files::warn_epoch(&config.input, config.delimiter, &config.columns)?;
    let (input, delimiter, columns): (Box<dyn io::Read + Send>, u8, omnidrive::io::Columns) =
        match planned::open(&config.input, omnidrive::PathOptions::default(), |r| r)? {
            Input::Rows(Rows::Text(reader), _) => {
                (reader, config.delimiter, config.columns.clone())
            }
            Input::Rows(Rows::Table(table), at) => {
                at.require_timing(&source)?;
                let Some(path) = &config.robot else {
                    return Err(exit::Usage::new(
                        "plot draws a converted file: a robot's log needs --robot to be \
                         converted for",
                    )
                    .into());
                };
                let robot = load_robot(path)?;
                let mut csv = Vec::new();
                Converter::new(&robot, planned::plot_options(&robot))
                    .and_then(|c| c.run(table, &mut csv))
                    .map_err(|e| at.locate(e))
                    .with_context(|| source.clone())?;
                (Box::new(io::Cursor::new(csv)), b',', Default::default())
            }
            Input::Planned(p) => {
                let Some(path) = &config.robot else {
                    return Err(exit::Usage::new(
                        "plot draws a converted file: a planner's trajectory needs --robot \
                         to be converted for",
                    )
                    .into());
                };
                let timed = p.timed().with_context(|| source.clone())?;
                let csv = planned::convert_for_plot(&load_robot(path)?, &timed.states)
                    .with_context(|| source.clone())?;
                (Box::new(io::Cursor::new(csv)), b',', Default::default())
            }
        };
    with_output(&config.output, |out| {
        let svg = omnidrive::tools::plot::plot(input, delimiter, &columns, &title, &limits)
            .with_context(|| source.clone())?;
        Ok(out.write_all(svg.as_bytes())?)
    })?;
    Ok(Exit::Ok)
}

fn retime(config: &RetimeConfig) -> Result<Exit> {
    refuse_overwrite(&config.input.stream, &config.robot, &config.output)?;
    logs::refuse_log_output(&config.output, "retime", false)?;
    let robot = load_robot(&config.robot)?;
    let source = config.input.name();
    if exit::heard(config.quiet) {
        files::warn_epoch(
            &config.input,
            config.options.delimiter,
            &config.options.columns,
        )?;
    }
    let input = planned::open(&config.input, config.options.path, |r| r)?;
    let traj_out = planned::writes_traj(&config.output);
    let summary = match input {
        // CSV to CSV streams through the library's own retime.
        Input::Rows(reader, at) if !traj_out && at.timed => {
            let mut summary = None;
            with_output(&config.output, |out| {
                let retimed =
                    omnidrive::retime::retime(&robot, reader, out, config.options.clone())
                        .map_err(|e| at.locate(e))
                        .with_context(|| source.clone())?;
                retime_warnings(config, &retimed)?;
                summary = Some(retimed);
                Ok(())
            })?;
            summary
        }
        input => Some(retime_job(config, robot, input, traj_out)?),
    };
    if let Some(s) = summary.filter(|_| !config.quiet) {
        exit::say(format_args!("{}", report::RetimeLine(&s)));
    }
    Ok(Exit::Ok)
}

/// What a retimed path warns about, before its output is kept: a heading that looks like
/// degrees; with --strict also poses dropped as repeats (the summary counts them), since the
/// output then has fewer rows than the input.
fn retime_warnings(
    config: &RetimeConfig,
    summary: &omnidrive::retime::RetimeSummary,
) -> Result<(), exit::Strict> {
    let source = config.input.name();
    if config.options.path.heading_unit == HeadingUnit::Radians && exit::heard(config.quiet) {
        warn_degrees_read_as_radians(&source, &summary.heading)?;
    }
    if exit::strict() && summary.dropped > 0 && config.options.rate.is_none() {
        exit::warn(format_args!(
            "{source}: {} poses dropped (repeats, or too close to the one before for their \
             times to differ): the output has fewer rows than the input",
            summary.dropped
        ))?;
    }
    Ok(())
}

/// Retimes an input read whole (a planner's file, or CSV for a `.traj` output) and writes
/// the rows as CSV or, with `traj_out`, as a Choreo trajectory.
fn retime_job(
    config: &RetimeConfig,
    robot: omnidrive::Robot,
    input: Input,
    traj_out: bool,
) -> Result<omnidrive::retime::RetimeSummary> {
    let source = config.input.name();
    let job = RetimeJob::new(
        input,
        robot,
        config.options.clone(),
        config.ignore_path_constraints,
        &config.given,
    )
    .with_context(|| source.clone())?;
    let retimed =
        omnidrive::retime::retime_states(&job.robot, &job.states, job.timed, job.options.clone())
            .map_err(|e| {
                let error = anyhow::Error::from(e);
                match job.own_speeds(&config.given) {
                    Some(note) => error.context(note),
                    None => error,
                }
            })
            .with_context(|| source.clone())?;
    retime_warnings(config, &retimed.summary)?;
    let mut note = None;
    with_output(&config.output, |out| {
        if traj_out {
            // Choreo keeps a trajectory's name equal to its file's stem.
            let name = config.output.path().and_then(|p| p.file_stem());
            let name = name.map_or("omnidrive".into(), |s| s.to_string_lossy());
            let (poses, rows) = (job.poses(), &retimed.rows);
            note = planned::write_traj(out, &name, &job.robot, &poses, rows, &job.marks)?;
        } else {
            let options = &job.options;
            let (delimiter, twist) = (options.output_delimiter, options.emit_twist);
            omnidrive::retime::write_csv(out, delimiter, twist, &retimed.rows)?;
        }
        Ok(())
    })?;
    if let Some(note) = note.filter(|_| !config.quiet) {
        exit::say(format_args!("note: {}: {note}", config.output.name()));
    }
    Ok(retimed.summary)
}

fn generate(config: &GenConfig) -> Result<Exit> {
    logs::refuse_log_output(&config.output, "gen", false)?;
    let rows = config.spec.rows()?;
    with_output(&config.output, |out| {
        let mut w = RowWriter::new(out, None, config.delimiter);
        w.header(&["t", "x", "y", "phi"].map(String::from))?;
        for (t, [x, y, phi]) in rows {
            w.row(&[t, x, y, phi])?;
        }
        w.finish()?;
        Ok(())
    })?;
    Ok(Exit::Ok)
}

fn convert(config: &ConvertConfig) -> Result<Exit> {
    let inputs = config.jobs.iter().filter_map(|j| j.input.path());
    files::refuse_overwrite(
        inputs.chain([config.robot.as_path()]),
        config.jobs.iter().filter_map(|j| j.output.path()),
    )?;
    for job in &config.jobs {
        logs::refuse_log_output(&job.output, "convert", true)?;
    }
    let robot = load_robot(&config.robot)?;
    if let Some(dir) = &config.out_dir {
        std::fs::create_dir_all(dir)
            .map_err(|e| BadInput(format!("{}: cannot create folder: {e}", dir.display())))?;
    }
    let workers = config.threads.min(config.jobs.len()).max(1);
    // Each conversion can use a reading thread of its own when there are threads to spare.
    let reading = if config.threads >= 2 * workers {
        Reading::OwnThread
    } else {
        Reading::ThisThread
    };
    let progress = Progress::new(config);
    // Warnings are looked for when they are said, or when --strict makes them errors.
    let warns = exit::heard(config.quiet);
    for warning in robot.warnings() {
        exit::warn_unless(
            config.quiet,
            format_args!("{}: {warning}", config.robot.display()),
        )?;
    }
    if config.jobs.len() == 1 {
        let converter = Converter::new(&robot, config.job_options(&config.jobs[0]))
            .map_err(exit::Usage::from_library)?;
        convert_one(
            &converter,
            &config.jobs[0],
            (config.planner, &config.log),
            reading,
            &progress,
            warns,
        )?;
        progress.finish();
        return Ok(Exit::Ok);
    }
    let run_job = |job: &Job| {
        let done = Converter::new(&robot, config.job_options(job))
            .map_err(|e| exit::Usage::from_library(e).into())
            .and_then(|converter| {
                let how = (config.planner, &config.log);
                convert_one(&converter, job, how, reading, &progress, warns)
            });
        progress.file_done();
        done
    };
    let results: Vec<Result<()>> =
        match rayon::ThreadPoolBuilder::new().num_threads(workers).build() {
            Ok(pool) => pool.install(|| config.jobs.par_iter().map(run_job).collect()),
            // No threads to be had: one file after another on this thread.
            Err(_) => config.jobs.iter().map(run_job).collect(),
        };
    progress.finish();
    let mut status = Exit::Ok;
    let mut failed = 0;
    for err in results.iter().filter_map(|r| r.as_ref().err()) {
        failed += 1;
        status = status.max(exit::report(err));
    }
    if failed == config.jobs.len() {
        exit::say(format_args!("all {failed} files failed"));
    } else if failed > 0 {
        exit::say(format_args!(
            "{failed} of {} files failed; the others were converted",
            config.jobs.len()
        ));
    }
    Ok(status)
}

/// Converts one file, reading as `reading` and `planner` say, and looking for what to warn
/// about when `warns`.
fn convert_one(
    converter: &Converter,
    job: &Job,
    (planner, log): (omnidrive::planner::ReadOptions, &logs::LogOptions),
    reading: Reading,
    progress: &Progress,
    warns: bool,
) -> Result<()> {
    let source = job.input.name();
    let options = converter.options();
    if warns {
        files::warn_epoch(
            &job.source(planner, log),
            options.delimiter,
            &options.columns,
        )?;
    }
    let input = planned::open(&job.source(planner, log), options.path, |r| {
        progress.wrap(r)
    })?;
    let bag_out = logs::writes_bag(&job.output);
    with_output(&job.output, |out| {
        // A failure to write is the output's, not the input's: no input name on it.
        let located = |e: omnidrive::Error,
                       at: &dyn Fn(omnidrive::Error) -> anyhow::Error,
                       output: &dyn Fn(omnidrive::Error) -> anyhow::Error| {
            if files::is_output_failure(&e) {
                output(e)
            } else {
                at(e).context(source.clone())
            }
        };
        // A bag is written from the CSV rows once they are all converted.
        let mut csv = Vec::new();
        let to: &mut dyn Write = if bag_out { &mut csv } else { out };
        let (summary, origin) = match input {
            Input::Rows(input, at) => {
                at.require_timing(&source)?;
                let summary = match reading {
                    Reading::OwnThread => converter.run(input, to),
                    Reading::ThisThread => converter.run_on_one_thread(input, to),
                }
                .map_err(|e| located(e, &|e| at.locate(e), &|e| at.output_failure(e, &source)))?;
                (summary, at.origin())
            }
            Input::Planned(p) => {
                let timed = p.timed().with_context(|| source.clone())?;
                let summary = converter
                    .run_states(&timed.states, to)
                    .map_err(|e| located(e, &planned::at_sample, &|e| e.into()))?;
                (summary, 0)
            }
        };
        if bag_out {
            logs::write_wheels((&csv, options.output_delimiter), origin, out)?;
        }
        progress.rows(summary.rows);
        if warns && options.path.heading_unit == HeadingUnit::Radians {
            warn_degrees_read_as_radians(&source, &summary.heading)?;
        }
        Ok(())
    })
}

/// Warns, as every command that reads a trajectory does, when a heading read in radians
/// looks like degrees.
fn warn_degrees_read_as_radians(
    source: &str,
    heading: &omnidrive::path::HeadingSpan,
) -> Result<(), exit::Strict> {
    match heading.degrees_question() {
        Some(question) => exit::warn(format_args!(
            "{source}: {question} Then pass --heading-unit deg"
        )),
        None => Ok(()),
    }
}
