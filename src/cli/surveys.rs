//! The commands that survey rather than breed: `effort` (what each robot needs from the
//! solver) and `stats` (what random genomes grow into), with their tables.

use super::CliError;
use super::args::{EffortArgs, StatsArgs};
use crate::files::{Format, to_text};
use crate::model::DevParams;
use crate::runs::effort::{self, EffortRow};
use crate::runs::headless::check_seconds;
use crate::runs::stats::{self, Distribution, HISTOGRAM_BINS, Summary, Survey};
use std::io::{self, Write};

/// Characters of the longest histogram bar.
const BAR_WIDTH: usize = 40;

pub fn effort(args: &EffortArgs, out: &mut impl Write) -> Result<(), CliError> {
    check_seconds(args.seconds)?;
    let mut subjects = match &args.session {
        Some(path) => effort::session_subjects(path)?,
        None => effort::subjects(&effort::population(args.seed, args.genome.as_deref())?),
    };
    if let Some(task) = args.task.task {
        subjects.iter_mut().for_each(|s| s.settings.task = task);
    }
    let joints = args.min_joints.unwrap_or(0)..=args.max_joints.unwrap_or(usize::MAX);
    subjects.retain(|s| joints.contains(&s.joints()));
    if !args.robots.is_empty() {
        subjects.retain(|s| {
            args.robots
                .iter()
                .any(|a| (a.generation, a.slot()) == (s.generation, s.slot))
        });
    }
    let candidates = if args.solvers.is_empty() {
        effort::CANDIDATES.to_vec()
    } else {
        args.solvers.clone()
    };
    let runs = effort::Runs {
        seconds: args.seconds,
        drops: args.drops,
    };
    let rows = effort::measure(&subjects, runs, &candidates, args.jobs as usize);
    if args.json {
        out.write_all(to_text(&rows, Format::Json).as_bytes())?;
    } else {
        write_table(out, &rows, args.seconds)?;
    }
    Ok(())
}

pub fn stats(args: &StatsArgs, out: &mut impl Write) -> Result<(), CliError> {
    let params = args.dev.params(DevParams::default())?;
    let genomes = args.genomes as usize;
    let start = std::time::Instant::now();
    let survey = Survey::new(args.seed, params, &stats::sample(args.seed, genomes, params));
    let wall = start.elapsed().as_secs_f64();
    if args.json {
        out.write_all(to_text(&survey, Format::Json).as_bytes())?;
    } else {
        write_survey(out, &survey)?;
    }
    // On stderr, so the same command prints the same stdout.
    eprintln!(
        "{genomes} genomes in {wall:.2} s on {} threads",
        rayon::current_num_threads()
    );
    Ok(())
}

pub fn write_table(out: &mut impl Write, rows: &[EffortRow], seconds: f64) -> io::Result<()> {
    writeln!(
        out,
        "gen  robot  blocks  segments  boxes  joints  turn  solver                  wall ms  x real time  past stop rad  anchor gap mm  axis off rad  escalated %  redone %  unstable  displacement"
    )?;
    for r in rows {
        let solver = if r.rule {
            format!("rule: {}", r.solver)
        } else {
            r.solver.clone()
        };
        writeln!(
            out,
            "{:>3}  {:>5}  {:>6}  {:>8}  {:>5}  {:>6}  {:>3.0}°  {:<22}  {:>7.0}  {:>11.1}  {:>13.3}  {:>13.2}  {:>12.3}  {:>11.1}  {:>8.2}  {:<8}  {:>10.4} m",
            r.generation,
            r.robot,
            r.blocks,
            r.segments,
            r.boxes,
            r.joints,
            r.turn_deg,
            solver,
            r.wall_ms,
            seconds * 1e3 / r.wall_ms.max(1e-9),
            r.worst_stop_excess_rad,
            r.widest_anchor_gap_m * 1e3,
            r.widest_axis_error_rad,
            100.0 * r.escalated_share,
            100.0 * r.redone_share,
            if r.unstable { "yes" } else { "no" },
            r.displacement_m,
        )?;
    }
    Ok(())
}

pub fn write_survey(out: &mut impl Write, survey: &Survey) -> io::Result<()> {
    writeln!(
        out,
        "{} random genomes of seed {} (max {} steps, {} stem cells)",
        survey.genomes, survey.seed, survey.max_steps, survey.max_stem_cells
    )?;
    let v = survey.viability;
    write_summary(out, "all, no filter", &survey.all)?;
    let title = format!(
        "viable (at least {} blocks and {} actuated hinge)",
        v.min_blocks, v.min_hinges
    );
    write_summary(out, &title, &survey.viable)
}

fn write_summary(out: &mut impl Write, title: &str, s: &Summary) -> io::Result<()> {
    let share = |n: usize| 100.0 * n as f64 / s.bodies.max(1) as f64;
    writeln!(out, "\n== {title}: {} bodies", s.bodies)?;
    writeln!(
        out,
        "shape: line {} ({:.0}%), flat {} ({:.0}%), 3-D {} ({:.0}%)",
        s.shapes.line,
        share(s.shapes.line),
        s.shapes.flat,
        share(s.shapes.flat),
        s.shapes.three_d,
        share(s.shapes.three_d)
    )?;
    for d in &s.distributions {
        write_distribution(out, d)?;
    }
    Ok(())
}

fn write_distribution(out: &mut impl Write, d: &Distribution) -> io::Result<()> {
    let q: Vec<String> = d.quantiles.iter().map(|v| number(*v)).collect();
    writeln!(
        out,
        "\n{}: min {}  10% {}  25% {}  median {}  75% {}  90% {}  max {}  (mean {})",
        d.measure,
        q[0],
        q[1],
        q[2],
        q[3],
        q[4],
        q[5],
        q[6],
        number(d.mean)
    )?;
    let most = d.histogram.iter().copied().max().unwrap_or(0).max(1);
    let width = (d.high - d.low) / HISTOGRAM_BINS as f64;
    for (i, &count) in d.histogram.iter().enumerate() {
        let from = d.low + width * i as f64;
        let bar = "#".repeat((count * BAR_WIDTH).div_ceil(most));
        writeln!(
            out,
            "  {:>8} .. {:<8} {:>6}  {bar}",
            number(from),
            number(from + width),
            count
        )?;
    }
    Ok(())
}

/// Whole numbers without decimals, fractions with three.
fn number(v: f64) -> String {
    if v.fract() == 0.0 && v.abs() < 1e9 {
        format!("{v:.0}")
    } else {
        format!("{v:.3}")
    }
}
