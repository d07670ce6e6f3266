//! `watchmaker headless`: generations run by rule, printed as a table per generation (or as
//! JSON), the picked genomes saved.

use super::CliError;
use super::args::HeadlessArgs;
use crate::breeding::Settings;
use crate::files::{Format, SAVED_GENOMES_DIR, to_text, utc_timestamp};
use crate::model::DevParams;
use crate::runs::headless::{self, HeadlessRun};
use crate::runs::rows::RobotRow;
use std::io::{self, Write};
use std::path::Path;
use std::time::SystemTime;

pub fn headless(args: HeadlessArgs, out: &mut impl Write) -> Result<(), CliError> {
    let (controller, encoding) = args.control.chosen()?;
    let first_file = args
        .genomes
        .first()
        .map(|path| crate::files::load(path))
        .transpose()?;
    let settings = Settings {
        rate: args.rate.rate()?,
        params: args.dev.params(DevParams::default())?,
        viability: args.viability.viability()?,
        seed: args.seed,
        controller,
        encoding,
        task: args.control.task.or_file(first_file.map(|f| f.task)),
    };
    let out_dir = args.out.unwrap_or_else(|| {
        Path::new(SAVED_GENOMES_DIR).join(format!("headless-{}", utc_timestamp(SystemTime::now())))
    });
    let options = headless::Options {
        settings,
        generations: args.generations,
        seconds: args.seconds,
        pick: args.pick,
        out: out_dir,
        genomes: args.genomes,
        threads: args.threads.unwrap_or_else(crate::sim::cores),
        effort: args.solver,
        progress: true,
    };
    let run = headless::run(&options, |note| {
        let _ = writeln!(io::stderr(), "{note}");
    })?;
    for g in &run.generations {
        let _ = writeln!(io::stderr(), "saved {}", g.saved.display());
    }
    if args.json {
        out.write_all(to_text(&run, Format::Json).as_bytes())?;
    } else {
        write_tables(out, &run)?;
    }
    Ok(())
}

/// The per-generation tables; the same rows `--json` prints. Saved paths are left out, so
/// two runs of one command print identical text (the paths go to stderr).
pub fn write_tables(out: &mut impl Write, run: &HeadlessRun) -> io::Result<()> {
    let s = &run.settings;
    writeln!(
        out,
        "headless: seed {}{}{}, {:.2} s per generation, pick {}, mutation rate {}, {}",
        run.seed,
        super::notes::controller_note(s.controller),
        super::notes::task_note(s.task),
        run.seconds,
        run.pick,
        s.rate.get(),
        super::notes::limits(&s.params, s.encoding)
    )?;
    for g in &run.generations {
        let origin = match (g.parent, &g.adopted) {
            (Some(p), _) => format!("mutants of robot {p} of generation {}", g.generation - 1),
            (None, Some(file)) => format!("adopted {file}, unchanged as robot 1, and its mutants"),
            (None, None) => "random".to_string(),
        };
        writeln!(out, "\ngeneration {} (seed {}, {origin})", g.generation, g.seed)?;
        write_runs(out, &g.robots, g.picked)?;
        writeln!(out, "picked robot {} ({})", g.picked, run.pick)?;
    }
    Ok(())
}

/// The simulated robots, one line each, `picked` (1..=9) starred; rows without a run are
/// left out.
pub fn write_runs(out: &mut impl Write, rows: &[RobotRow], picked: usize) -> io::Result<()> {
    let ball = rows.iter().any(|r| {
        r.run
            .as_ref()
            .is_some_and(|run| run.ball_displacement_m.is_some())
    });
    writeln!(
        out,
        "robot  blocks  noop  hinge  motor  hinges  actuated  locked  displacement  joints          unstable{}",
        if ball { "  ball moved" } else { "" }
    )?;
    for (r, run) in rows.iter().filter_map(|r| Some((r, r.run.as_ref()?))) {
        let c = r.counts;
        let unstable = match run.unstable_at_s {
            Some(t) => format!("yes (at {t:.2} s)"),
            None => "no".to_string(),
        };
        let ball = match run.ball_displacement_m {
            Some(b) => format!("{unstable:<8}  {b:>8.4} m"),
            None => unstable,
        };
        writeln!(
            out,
            "{:>4}{} {:>6}  {:>4}  {:>5}  {:>5}  {:>6}  {:>8}  {:>6}  {:>10.4} m  {:<14}  {}",
            r.robot,
            if r.robot == picked { '*' } else { ' ' },
            c.total(),
            c.noop,
            c.hinge,
            c.motor,
            run.hinges,
            r.actuated_hinges,
            run.locked_hinges.len(),
            run.displacement_m,
            run.joints_text(),
            ball
        )?;
    }
    Ok(())
}
