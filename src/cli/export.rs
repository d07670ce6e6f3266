//! The commands that take a robot out of the app: `export` (everything to build it, or its
//! MuJoCo model alone) and `render` (pictures of it).

use super::CliError;
use super::args::{ExportArgs, RenderArgs};
use crate::export::picture::{self, DrawnBody};
use crate::export::{write_bundle, write_mjcf};
use crate::files::saved_genomes::create_dir;
use crate::files::{self, FileError};
use std::io::Write;

pub fn export(args: &ExportArgs, out: &mut impl Write) -> Result<(), CliError> {
    let saved = files::load(&args.genome)?;
    create_dir(&args.out)?;
    let name = args
        .genome
        .file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or("robot");
    let (grown, plan) = saved.genome.grow(saved.params());
    if args.mjcf {
        writeln!(out, "{}", write_mjcf(&args.out, name, &plan)?.display())?;
        return Ok(());
    }
    for path in write_bundle(&args.out, name, &saved, (&grown, &plan))? {
        writeln!(out, "{}", path.display())?;
    }
    Ok(())
}

pub fn render(args: &RenderArgs, out: &mut impl Write) -> Result<(), CliError> {
    let subjects: Vec<DrawnBody> = args
        .genomes
        .iter()
        .map(|g| {
            let saved = files::load(g)?;
            Ok(DrawnBody {
                file: g.clone(),
                plan: saved.body_plan(),
            })
        })
        .collect::<Result<_, FileError>>()?;
    create_dir(&args.out)?;
    let start = std::time::Instant::now();
    let size = bevy::math::UVec2::new(args.size.0, args.size.1);
    for path in picture::render(&subjects, &args.out, size, args.sheet)? {
        writeln!(out, "{}", path.display())?;
    }
    eprintln!(
        "{} pictures in {:.1} s",
        subjects.len(),
        start.elapsed().as_secs_f64()
    );
    Ok(())
}
