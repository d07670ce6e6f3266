//! `watchmaker population`: the nine robots of generation 0, a line each, or as JSON.

use super::args::PopulationArgs;
use super::{CliError, note_written};
use crate::breeding::{Population, Settings};
use crate::files::saved_genomes;
use crate::files::{Format, to_text};
use crate::model::{Controller, DevParams, Encoding, Viability};
use crate::runs::rows::RobotRow;
use serde::Serialize;
use std::io::{self, Write};

/// The `population --json` document.
#[derive(Serialize)]
struct PopulationDocument {
    seed: u64,
    generation: u32,
    max_steps: usize,
    max_stem_cells: usize,
    viability: Viability,
    controller: Controller,
    encoding: Encoding,
    max_modules: usize,
    robots: Vec<RobotRow>,
}

pub fn population(args: &PopulationArgs, out: &mut impl Write) -> Result<(), CliError> {
    let params = args.dev.params(DevParams::default())?;
    let viability = args.viability.viability()?;
    let (controller, encoding) = args.control.chosen()?;
    let population = Population::random(Settings {
        seed: args.seed,
        params,
        viability,
        controller,
        encoding,
        ..Settings::default()
    });
    if let Some(dir) = &args.out {
        for slot in 0..population.robots().len() {
            let written = saved_genomes::save_robot(dir, &population, slot)?;
            note_written(&dir.join(saved_genomes::robot_file_name(0, slot)), &written);
        }
    }
    let document = PopulationDocument {
        seed: args.seed,
        generation: 0,
        max_steps: params.max_steps,
        max_stem_cells: params.max_stem_cells,
        max_modules: params.max_modules,
        viability,
        controller: population.settings.controller,
        encoding: population.settings.encoding,
        robots: population
            .robots()
            .iter()
            .enumerate()
            .map(|(slot, r)| RobotRow::of(slot, r))
            .collect(),
    };
    if args.json {
        out.write_all(to_text(&document, Format::Json).as_bytes())?;
        return Ok(());
    }
    writeln!(
        out,
        "generation 0, seed {}{}: {}; redraw below {} blocks, {} actuated hinges or {} moving hinges{}",
        document.seed,
        super::notes::controller_note(document.controller),
        super::notes::limits(&params, document.encoding),
        viability.min_blocks,
        viability.min_hinges,
        viability.min_moving_hinges,
        if viability.distinct_bodies {
            ", or a body seen before"
        } else {
            ""
        }
    )?;
    Ok(write_bodies(out, &document.robots)?)
}

/// The grown robots, one line each.
pub fn write_bodies(out: &mut impl Write, rows: &[RobotRow]) -> io::Result<()> {
    writeln!(
        out,
        "robot  blocks  noop  hinge  motor  actuated  size      draws  viable"
    )?;
    for r in rows {
        let (c, [x, y, z]) = (r.counts, r.extent);
        writeln!(
            out,
            "{:>5}  {:>6}  {:>4}  {:>5}  {:>5}  {:>8}  {:<8}  {:>5}  {}",
            r.robot,
            c.total(),
            c.noop,
            c.hinge,
            c.motor,
            r.actuated_hinges,
            format!("{x}x{y}x{z}"),
            r.draws,
            if r.viable { "yes" } else { "no" }
        )?;
    }
    Ok(())
}
