//! The commands on genome files: draw one, grow one, mutate one, convert one, and what
//! changed from one to another; with the text they print.

use super::args::{ConvertArgs, DevelopArgs, DiffArgs, MutateArgs, OutputArgs, RandomGenomeArgs};
use super::{CliError, note_written};
use crate::files::{self, Development, Format, Provenance, SavedGenome, to_text};
use crate::model::{
    BodyPlan, Compared, Controller, DevParams, Developed, Difference, DirectGenome, Genotype, GrnGenome,
    Growth, Laid, Module, seeded_rng,
};
use std::io::{self, Write};
use std::path::Path;

pub fn random_genome(args: &RandomGenomeArgs, out: &mut impl Write) -> Result<(), CliError> {
    let params = args.dev.params(DevParams::default())?;
    let genome = Genotype::random(args.encoding, &mut seeded_rng(args.seed));
    let provenance = Provenance {
        seed: Some(args.seed),
        ..Provenance::new()
    };
    emit(
        out,
        &SavedGenome::new(genome, params, Controller::Oscillator, provenance),
        &args.output,
    )
}

pub fn develop(args: &DevelopArgs, out: &mut impl Write) -> Result<(), CliError> {
    let saved = files::load(&args.file)?;
    let params = args.dev.params(saved.params())?;
    let (grown, plan) = saved.genome.grow(params);
    if args.json {
        let development = Development::new(&grown, &plan);
        out.write_all(to_text(&development, Format::Json).as_bytes())?;
        return Ok(());
    }
    match &grown {
        Developed::Grn { genome, growth } => write_summary(out, &args.file, genome, growth, &plan)?,
        Developed::Direct { genome, laid, .. } => {
            write_direct_summary(out, &args.file, (genome, laid), params.max_modules, &plan)?
        }
    }
    Ok(())
}

pub fn mutate(args: &MutateArgs, out: &mut impl Write) -> Result<(), CliError> {
    let rate = args.rate.rate()?;
    let parent = files::load(&args.file)?;
    let child = parent
        .genome
        .mutate(rate, parent.params(), &mut seeded_rng(args.seed));
    let provenance = Provenance {
        seed: Some(args.seed),
        generation: Some(parent.provenance.generation.unwrap_or(0) + 1),
        parent: Some(args.file.display().to_string()),
        mutation_rate: Some(rate.get()),
        ..Provenance::new()
    };
    emit(
        out,
        &SavedGenome::new(child, parent.params(), parent.controller, provenance).on(parent.task),
        &args.output,
    )
}

pub fn convert(args: &ConvertArgs) -> Result<(), CliError> {
    let output = &args.output;
    let format = Format::from_path(output).ok_or_else(|| CliError::NoFormat(output.display().to_string()))?;
    let mut saved = files::load(&args.input)?;
    // The copy is written in today's format; the file read is left as it is.
    saved.format_version = files::written_version(saved.written());
    let written = files::save_new(output, &saved, format)?;
    note_written(output, &written);
    Ok(())
}

pub fn diff(args: &DiffArgs, out: &mut impl Write) -> Result<(), CliError> {
    let (a, b) = (files::load(&args.parent)?, files::load(&args.child)?);
    let (parent_plan, child_plan) = (a.body_plan(), b.body_plan());
    let parent = Compared {
        name: args.parent.display().to_string(),
        genome: &a.genome,
        plan: &parent_plan,
    };
    let child = Compared {
        name: args.child.display().to_string(),
        genome: &b.genome,
        plan: &child_plan,
    };
    let difference = Difference::of(parent, child).with_controllers(a.controller, b.controller);
    if args.json {
        out.write_all(to_text(&difference, Format::Json).as_bytes())?;
    } else {
        write_difference(out, &difference)?;
    }
    Ok(())
}

/// Writes a genome document to `-o FILE` or stdout.
fn emit(out: &mut impl Write, saved: &SavedGenome, args: &OutputArgs) -> Result<(), CliError> {
    let by_extension = args.out.as_deref().and_then(Format::from_path);
    let format = match (args.json, by_extension) {
        (true, Some(Format::Ron)) => return Err(CliError::JsonToRon),
        (true, _) => Format::Json,
        (false, Some(f)) => f,
        (false, None) => Format::Ron,
    };
    match &args.out {
        Some(path) => {
            let written = files::save_new(path, saved, format)?;
            note_written(path, &written);
        }
        None => out.write_all(to_text(saved, format).as_bytes())?,
    }
    Ok(())
}

/// `diff` as text: a summary line, then every change.
fn write_difference(out: &mut impl Write, d: &Difference) -> io::Result<()> {
    writeln!(out, "{} -> {}: {}", d.parent, d.child, d.summary())?;
    for line in d.details() {
        writeln!(out, "  {line}")?;
    }
    Ok(())
}

fn write_summary(
    out: &mut impl Write,
    file: &Path,
    genome: &GrnGenome,
    growth: &Growth,
    plan: &BodyPlan,
) -> io::Result<()> {
    use crate::model::ProteinKind::*;
    let table = growth.action_table();
    let stems = table.rows.first().map_or(0, Vec::len);
    writeln!(
        out,
        "genome {}: {} proteins ({} outputs, {} inputs, {} regulatory), beta {:.4}, delta {:.4}",
        file.display(),
        genome.proteins.len(),
        genome.count(Output),
        genome.count(Input),
        genome.count(Regulatory),
        genome.beta,
        genome.delta
    )?;
    writeln!(
        out,
        "growth: {} of at most {} steps, {} of at most {} stem cells",
        growth.steps.len(),
        growth.params.max_steps,
        stems,
        growth.params.max_stem_cells
    )?;
    write_body(out, plan)?;
    writeln!(
        out,
        "\nactions per step and stem cell (Figure 6: SyDn = symmetric division creating stem n, AsD, Diff, Turn R/L/T/B, SpD):"
    )?;
    write!(out, "{table}")
}

/// `develop`'s text for a direct genome: its nodes, those laid, and the body.
fn write_direct_summary(
    out: &mut impl Write,
    file: &Path,
    (genome, laid): (&DirectGenome, &Laid),
    max_modules: usize,
    plan: &BodyPlan,
) -> io::Result<()> {
    let servos = genome
        .nodes
        .iter()
        .filter(|n| matches!(n.module, Module::Servo { .. }));
    writeln!(
        out,
        "direct genome {}: {} nodes ({} servos), at most {max_modules} modules expressed",
        file.display(),
        genome.nodes.len() + 1,
        servos.count(),
    )?;
    let expressed = laid.blocks.iter().filter(|b| !b.is_empty()).count();
    writeln!(out, "modules laid: {expressed} of {}", laid.blocks.len())?;
    write_body(out, plan)
}

/// The body's block counts and bounding box.
fn write_body(out: &mut impl Write, plan: &BodyPlan) -> io::Result<()> {
    let counts = plan.counts();
    let (lo, hi) = plan.bounding_box();
    let extent = plan.extent();
    writeln!(
        out,
        "blocks: {} (noop {}, hinge {}, motor {}); actuated hinges: {}",
        counts.total(),
        counts.noop,
        counts.hinge,
        counts.motor,
        plan.actuated_hinges()
    )?;
    writeln!(
        out,
        "bounding box: x {}..{}, y {}..{}, z {}..{} ({} x {} x {} blocks)",
        lo.x, hi.x, lo.y, hi.y, lo.z, hi.z, extent.x, extent.y, extent.z
    )
}
