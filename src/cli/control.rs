//! `watchmaker control`: every hinge's target at every 20 Hz tick from t = 5 s, worked out from
//! the genome alone (no physics) or, with `--sim`, from the robot run in its world, as JSON or
//! as a row of bars per hinge.

use super::CliError;
use super::args::{ArenaCommandArgs, ControlCommandArgs};
use crate::files::{self, Format, to_text};
use crate::model::{Individual, TARGET_LIMIT_RAD};
use crate::runs::control::ControlDocument;
use crate::sim::arena::{DropTurn, arena_alone};
use std::io::Write;

pub fn control(args: &ControlCommandArgs, out: &mut impl Write) -> Result<(), CliError> {
    let saved = files::load(&args.genome)?;
    let controller = args.controller.unwrap_or(saved.controller);
    let robot = Individual::grow(saved.genome.clone(), saved.params()).with_gait(saved.gait.clone());
    let document = if args.sim {
        let task = args.task.or_file(Some(saved.task));
        ControlDocument::simulated(controller, task, &robot, args.seconds, args.drop)
    } else {
        ControlDocument::of(controller, &robot, args.seconds)
    };
    if args.json {
        out.write_all(to_text(&document, Format::Json).as_bytes())?;
    } else {
        write_rows(out, &document)?;
    }
    Ok(())
}

pub fn arena(args: &ArenaCommandArgs, out: &mut impl Write) -> Result<(), CliError> {
    let saved = files::load(&args.genome)?;
    if args.drop >= args.drops {
        return Err(CliError::NoSuchDrop {
            drop: args.drop,
            drops: args.drops,
        });
    }
    let task = args.task.or_file(Some(saved.task));
    let turn = DropTurn::nth(args.drop, args.drops);
    let arena = arena_alone(&saved.body_plan(), task, turn);
    if args.json {
        out.write_all(to_text(&arena, Format::Json).as_bytes())?;
        return Ok(());
    }
    let [x, _, z] = arena.p;
    writeln!(
        out,
        "{task}: dropped at x {x:.3} m, z {z:.3} m, level within {:.3} m of it; the arena reaches {:.3} m",
        arena.r_m,
        arena.half_side_m()
    )?;
    writeln!(out, "{} terrace boxes", arena.cuboids.len())?;
    if let Some(field) = &arena.height_field {
        writeln!(
            out,
            "a height field of {0} x {0} nodes every {1} m",
            field.side(),
            field.spacing_m
        )?;
    }
    if let Some(ball) = &arena.ball {
        let [bx, by, bz] = ball.centre;
        writeln!(
            out,
            "a ball of {} m and {} kg at ({bx:.3}, {by:.3}, {bz:.3})",
            ball.radius_m, ball.mass_kg
        )?;
    }
    Ok(())
}

/// Bars from -pi/3 (lowest) to +pi/3 (highest).
const BARS: [char; 8] = ['▁', '▂', '▃', '▄', '▅', '▆', '▇', '█'];
/// Columns of bars a row shows at most; longer runs show every k-th tick.
const COLUMNS: usize = 60;

fn write_rows(out: &mut impl Write, d: &ControlDocument) -> std::io::Result<()> {
    let ticks = d.hinges.first().map_or(0, |h| h.targets_rad.len());
    let every = ticks.div_ceil(COLUMNS).max(1);
    writeln!(
        out,
        "controller {}: {} hinges, {} ticks at {} Hz from {} s; a bar every {:.2} s, ▁ = -60°, █ = +60°",
        d.controller,
        d.hinges.len(),
        ticks,
        d.tick_hz,
        d.start_s,
        every as f64 / d.tick_hz as f64
    )?;
    writeln!(out, "hinge block stem  driven   min°   max°  targets")?;
    for h in &d.hinges {
        let (lo, hi) = h
            .targets_rad
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
                (lo.min(v), hi.max(v))
            });
        let driven = match (h.actuated, h.moving) {
            (false, _) => "free",
            (true, false) => "still",
            (true, true) => "moving",
        };
        let bars: String = h.targets_rad.iter().step_by(every).map(|&v| bar(v)).collect();
        let (lo, hi) = if ticks == 0 {
            (0.0, 0.0)
        } else {
            (lo.to_degrees(), hi.to_degrees())
        };
        writeln!(
            out,
            "{:>5} {:>5} {:>4}  {driven:<6} {lo:>6.1} {hi:>6.1}  {bars}",
            h.hinge,
            h.block,
            h.stem.map_or("-".into(), |s| s.to_string())
        )?;
    }
    if let Some(run) = &d.run {
        let flagged = if run.flagged {
            ", flagged: evolve scores it 0"
        } else {
            ""
        };
        writeln!(
            out,
            "dropped {}: {:.4} m from 5 s{flagged}",
            run.drop, run.distance_m
        )?;
    }
    Ok(())
}

fn bar(target: f64) -> char {
    let level = (target + TARGET_LIMIT_RAD) / (2.0 * TARGET_LIMIT_RAD) * BARS.len() as f64;
    BARS[(level.floor().max(0.0) as usize).min(BARS.len() - 1)]
}
