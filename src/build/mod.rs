//! From a bred robot to a physical build (`watchmaker export`, and Export chosen in the
//! window): the blueprint tables as JSON and CSV, the parts list, the assembly steps, and
//! the robot as glTF and STL, next to its genome.

pub mod blueprint;
pub mod mesh;

use crate::model::BodyPlan;
use crate::storage::{self, FileError, Format, SavedGenome};
use blueprint::{Blueprint, HingeRow};
use serde::Serialize;
use std::path::{Path, PathBuf};

#[derive(Debug, thiserror::Error)]
pub enum BuildError {
    #[error(transparent)]
    File(#[from] FileError),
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

/// Writes the whole bundle for `saved` into `folder` as `<name>.ron`, `<name>.json`,
/// `<name>-blueprint.json`, `<name>-blocks.csv`, `<name>-hinges.csv`, `<name>-latches.csv`,
/// `<name>-parts.txt`, `<name>-steps.txt`, `<name>.glb` and `<name>.stl`, never replacing a
/// file; returns the paths written. `plan` is what `saved` grows into.
pub fn write_bundle(
    folder: &Path,
    name: &str,
    saved: &SavedGenome,
    plan: &BodyPlan,
) -> Result<Vec<PathBuf>, BuildError> {
    let b = Blueprint::of(plan);
    let glb = mesh::glb(plan).map_err(|source| BuildError::Mesh {
        path: folder.join(format!("{name}.glb")).display().to_string(),
        source,
    })?;
    let files: Vec<(String, Vec<u8>)> = vec![
        (
            format!("{name}.ron"),
            storage::to_text(saved, Format::Ron).into_bytes(),
        ),
        (
            format!("{name}.json"),
            storage::to_text(saved, Format::Json).into_bytes(),
        ),
        (
            format!("{name}-blueprint.json"),
            storage::to_text(&b, Format::Json).into_bytes(),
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
    ];
    files
        .into_iter()
        .map(|(file, bytes)| Ok(storage::write_new(&folder.join(file), &bytes)?))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::blueprint::{Blueprint, steps};
    use super::mesh;
    use crate::model::{Block, BlockKind, BodyPlan, Voxel};
    use crate::sim::assembly::Assembly;
    use crate::sim::population::{Population, Settings};
    use std::collections::HashSet;

    fn plans() -> Vec<BodyPlan> {
        let mut plans: Vec<BodyPlan> = Population::random(Settings::default())
            .robots()
            .iter()
            .map(|r| r.body_plan.clone())
            .collect();
        // Two pieces that do not touch: a noop line and, apart from it, a motor pair.
        let at = |x, kind| Block::new(Voxel::new(x, 0, 0), kind);
        plans.push(BodyPlan {
            blocks: vec![
                at(0, BlockKind::Noop),
                at(5, BlockKind::Motor),
                at(1, BlockKind::Noop),
                at(6, BlockKind::Motor),
            ],
        });
        plans
    }

    #[test]
    fn every_step_latches_to_an_earlier_block_of_its_piece_and_every_block_comes_once() {
        for (k, plan) in plans().iter().enumerate() {
            let steps = steps(plan);
            let mut placed: Vec<Option<usize>> = vec![None; plan.blocks.len()];
            for s in &steps {
                assert!(placed[s.block].is_none(), "plan {k}: block {} twice", s.block);
                if let Some(to) = s.latched_to {
                    assert_eq!(placed[to], Some(s.piece), "plan {k}: step {}", s.step);
                    let d = plan.blocks[s.block].pos - plan.blocks[to].pos;
                    assert_eq!(d.abs().sum(), 1, "plan {k}: step {} shares no face", s.step);
                } else {
                    let starts = steps.iter().filter(|t| t.piece == s.piece).count();
                    assert!(starts >= 1 && s.piece >= 1);
                }
                placed[s.block] = Some(s.piece);
            }
            assert!(
                placed.iter().all(Option::is_some),
                "plan {k}: a block never placed"
            );
        }
        let split = Blueprint::of(plans().last().unwrap());
        assert_eq!(split.pieces, 2, "the motor pair is a second piece");
        assert_eq!(split.steps[2].latched_to, None, "piece 2 starts on its own");
    }

    #[test]
    fn the_parts_list_weighs_what_the_simulation_weighs() {
        for plan in plans() {
            let parts = Blueprint::of(&plan).parts;
            let sim = Assembly::of(&plan).mass_kg();
            assert!(
                (parts.mass_kg - f64::from(sim)).abs() < 1e-5,
                "{} vs {sim}",
                parts.mass_kg
            );
            let latches = Blueprint::of(&plan).latches.len();
            assert_eq!(parts.latches, latches);
        }
    }

    #[test]
    fn the_glb_has_a_node_per_block_and_the_stl_a_pair_of_triangles_per_outer_face() {
        for plan in plans() {
            let glb = mesh::glb(&plan).unwrap();
            let gltf = gltf::Gltf::from_slice(&glb).unwrap();
            assert_eq!(gltf.nodes().count(), plan.blocks.len());
            assert_eq!(gltf.scenes().count(), 1);
            let names: HashSet<String> = gltf.nodes().filter_map(|n| n.name().map(String::from)).collect();
            assert!(names.contains("block 0 noop") || plan.blocks[0].kind != BlockKind::Noop);
            let latches = Blueprint::of(&plan).latches.len();
            let triangles = stl_io::read_stl(&mut std::io::Cursor::new(mesh::stl(&plan))).unwrap();
            assert_eq!(triangles.faces.len(), 2 * (6 * plan.blocks.len() - 2 * latches));
        }
    }
}
