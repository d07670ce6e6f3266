//! The build bundle of one robot (`watchmaker export`, and each robot of Export chosen): the
//! blueprint tables as JSON and CSV, the parts list, the assembly steps, and the robot as
//! glTF and STL and as a MuJoCo model, next to its genome; and the window's export folder
//! of chosen robots.

use super::blueprint::{self, Blueprint, HingeRow};
use super::mesh;
use crate::files::saved_genomes::{Chosen, SavedGenomesError, create_dir};
use crate::files::{self, Development, FileError, Format, SavedGenome, to_text};
use crate::model::{self, BodyPlan, Controller, Developed, HingeDrive};
use crate::sim::assembly::Assembly;
use serde::Serialize;
use std::path::{Path, PathBuf};
use std::time::SystemTime;

#[derive(Debug, thiserror::Error)]
pub enum ExportError {
    #[error(transparent)]
    File(#[from] FileError),
    #[error(transparent)]
    Folder(#[from] SavedGenomesError),
    #[error("{path}: {source}")]
    Mesh { path: String, source: mesh::MeshError },
}

/// A hinge as a CSV row: its motor blocks in one field, separated by spaces.
#[derive(Serialize)]
struct HingeCsv<'a> {
    hinge: usize,
    block: usize,
    axis: &'a Option<String>,
    base_segment: Option<usize>,
    moving_segment: Option<usize>,
    locked: bool,
    motor_blocks: String,
    amplitude_rad: Option<f64>,
    phase_rad: Option<f64>,
}

impl<'a> HingeCsv<'a> {
    fn of(h: &'a HingeRow) -> Self {
        let motors: Vec<String> = h.motor_blocks.iter().map(usize::to_string).collect();
        HingeCsv {
            hinge: h.hinge,
            block: h.block,
            axis: &h.axis,
            base_segment: h.base_segment,
            moving_segment: h.moving_segment,
            locked: h.locked,
            motor_blocks: motors.join(" "),
            amplitude_rad: h.amplitude_rad,
            phase_rad: h.phase_rad,
        }
    }
}

/// One table as CSV with a header row.
fn csv_table<T: Serialize>(rows: impl Iterator<Item = T>) -> Vec<u8> {
    let mut writer = csv::Writer::from_writer(Vec::new());
    for row in rows {
        // Rows of numbers, words and options serialise; writing into memory cannot fail.
        let _ = writer.serialize(row);
    }
    writer.into_inner().unwrap_or_default()
}

/// The parts list as lines a person reads.
pub fn parts_text(b: &Blueprint) -> String {
    let p = &b.parts;
    let [x, y, z] = p.bounding_box_mm;
    let motors: Vec<String> = p.motors_per_hinge.iter().map(usize::to_string).collect();
    format!(
        "{} noop blocks\n{} hinge blocks\n{} motor blocks\n{} latches\nmass {:.3} kg\n\
         bounding box {x:.0} x {y:.0} x {z:.0} mm\nmotors per hinge (birth order): {}\n",
        p.noop,
        p.hinge,
        p.motor,
        p.latches,
        p.mass_kg,
        if motors.is_empty() {
            "none".into()
        } else {
            motors.join(" ")
        }
    )
}

/// Seconds of servo targets a `-targets.csv` holds, from t = 5 s.
pub const TARGETS_S: f64 = 60.0;

/// Every actuated hinge's target at each 20 Hz tick of [`TARGETS_S`] from t = 5 s: a column
/// `t_s`, then one `hinge_<k>` column per actuated hinge, radians.
fn targets_csv(plan: &BodyPlan, drives: Vec<HingeDrive>) -> Vec<u8> {
    let actuated: Vec<bool> = plan.motors_per_hinge().into_iter().map(|m| m > 0).collect();
    let targets = model::tick_targets(drives, TARGETS_S);
    let columns: Vec<(usize, &Vec<f64>)> = targets.iter().enumerate().filter(|(k, _)| actuated[*k]).collect();
    let mut writer = csv::Writer::from_writer(Vec::new());
    let header = std::iter::once("t_s".to_string()).chain(columns.iter().map(|(k, _)| format!("hinge_{k}")));
    let _ = writer.write_record(header);
    let ticks = targets.first().map_or(0, Vec::len);
    for n in 0..ticks {
        let t = model::seconds(model::SETTLE_STEPS + n as u64 * model::STEPS_PER_TICK);
        let row = std::iter::once(format!("{t:.2}")).chain(columns.iter().map(|(_, c)| c[n].to_string()));
        let _ = writer.write_record(row);
    }
    writer.into_inner().unwrap_or_default()
}

/// Writes the whole bundle for `saved` into `folder` as `<name>.ron`, `<name>.json`,
/// `<name>-blueprint.json`, `<name>-blocks.csv`, `<name>-hinges.csv`, `<name>-latches.csv`,
/// `<name>-parts.txt`, `<name>-steps.txt`, `<name>.glb`, `<name>.stl` and `<name>-mujoco.xml`
/// ([`write_mjcf`]), and for a robot not driven by sinusoids (whose amplitudes and phases
/// are in the hinge rows) nor by its senses (whose targets depend on its motion)
/// `<name>-targets.csv`, never replacing a file; returns the paths written. `growth` and
/// `plan` are what `saved` grows into.
pub fn write_bundle(
    folder: &Path,
    name: &str,
    saved: &SavedGenome,
    (grown, plan): (&Developed, &BodyPlan),
) -> Result<Vec<PathBuf>, ExportError> {
    let drives = grown.drives_with(saved.controller, plan, saved.gait.as_ref());
    let b = Blueprint::of(plan)
        .driven_by(saved.controller, &drives)
        .with_gait(saved.gait.clone())
        .on(saved.task);
    let glb = mesh::glb(plan).map_err(|source| ExportError::Mesh {
        path: folder.join(format!("{name}.glb")).display().to_string(),
        source,
    })?;
    let mut files: Vec<(String, Vec<u8>)> = vec![
        (format!("{name}.ron"), to_text(saved, Format::Ron).into_bytes()),
        (format!("{name}.json"), to_text(saved, Format::Json).into_bytes()),
        (
            format!("{name}-blueprint.json"),
            to_text(&b, Format::Json).into_bytes(),
        ),
        (format!("{name}-blocks.csv"), csv_table(b.blocks.iter())),
        (
            format!("{name}-hinges.csv"),
            csv_table(b.hinges.iter().map(HingeCsv::of)),
        ),
        (format!("{name}-latches.csv"), csv_table(b.latches.iter())),
        (format!("{name}-parts.txt"), parts_text(&b).into_bytes()),
        (
            format!("{name}-steps.txt"),
            blueprint::steps_text(&b).into_bytes(),
        ),
        (format!("{name}.glb"), glb),
        (format!("{name}.stl"), mesh::stl(plan)),
        (mjcf_file(name), mjcf_text(name, plan)),
    ];
    // The 6 s sinusoids are in the hinge rows; a learned gait has its own period, so its
    // targets are tabled; Sensing's targets exist only in a run.
    let tabled = saved.controller != Controller::Sine && !blueprint::reads_body(saved.controller);
    if tabled || saved.gait.is_some() {
        files.push((format!("{name}-targets.csv"), targets_csv(plan, drives)));
    }
    files
        .into_iter()
        .map(|(file, bytes)| Ok(files::write_new(&folder.join(file), &bytes)?))
        .collect()
}

/// The MuJoCo model's file name in a bundle named `name`.
fn mjcf_file(name: &str) -> String {
    format!("{name}-mujoco.xml")
}

/// The MuJoCo model of `plan`, as its file's bytes.
fn mjcf_text(name: &str, plan: &BodyPlan) -> Vec<u8> {
    super::mjcf(name, &Assembly::of(plan)).into_bytes()
}

/// Writes `plan` as a MuJoCo model, `<name>-mujoco.xml` in `folder`, never replacing a file.
pub fn write_mjcf(folder: &Path, name: &str, plan: &BodyPlan) -> Result<PathBuf, ExportError> {
    Ok(files::write_new(
        &folder.join(mjcf_file(name)),
        &mjcf_text(name, plan),
    )?)
}

/// What Export chosen wrote: its folder and the files in it.
#[derive(Debug)]
pub struct ExportFolder {
    pub folder: PathBuf,
    pub files: Vec<PathBuf>,
    /// Each robot's `robot<k>.ron`, in the order of the robots.
    pub genomes: Vec<PathBuf>,
}

/// Writes `robots` into a new `dir/export-<UTC timestamp>/` (`-1`, `-2`, ... when taken):
/// per robot its build bundle as `robot<k>...` ([`write_bundle`]), `robot<k>-body.json` (its
/// body plan and growth log, as `develop --json` prints them) and, for a mutant,
/// `robot<k>-diff.json` (what changed from its parent, as `diff --json` prints it).
pub fn export_chosen(dir: &Path, robots: &[Chosen], now: SystemTime) -> Result<ExportFolder, ExportError> {
    create_dir(dir)?;
    let folder = files::create_new_dir(&dir.join(format!("export-{}", files::utc_timestamp(now))))?;
    let (mut written, mut genomes) = (Vec::new(), Vec::new());
    for robot in robots {
        let (k, saved) = (robot.slot + 1, &robot.saved);
        let (grown, plan) = saved.genome.grow(saved.params());
        let body = Development::new(&grown, &plan);
        let write = |name: String, text: String| files::write_new(&folder.join(name), text.as_bytes());
        let bundle = write_bundle(&folder, &format!("robot{k}"), saved, (&grown, &plan))?;
        genomes.extend(bundle.first().cloned());
        written.extend(bundle);
        written.push(write(
            format!("robot{k}-body.json"),
            to_text(&body, Format::Json),
        )?);
        if let Some(difference) = &robot.difference {
            let text = to_text(difference, Format::Json);
            written.push(write(format!("robot{k}-diff.json"), text)?);
        }
    }
    Ok(ExportFolder {
        folder,
        files: written,
        genomes,
    })
}
