//! The export layer: the blueprint's assembly steps and parts list, the meshes, and Export
//! chosen's folder with each ticked robot's build bundle, body plan and difference.

use crate::Scratch;
use crate::files::population;
use std::collections::HashSet;
use std::fs;
use std::path::Path;
use std::time::{Duration, SystemTime};
use watchmaker::breeding::{Population, Settings};
use watchmaker::export::blueprint::{Blueprint, steps};
use watchmaker::export::mesh;
use watchmaker::export::{ExportError, ExportFolder, export_chosen};
use watchmaker::files::saved_genomes::{self, saved_genome};
use watchmaker::files::{self, Development};
use watchmaker::model::{
    Block, BlockKind, BodyPlan, Controller, GenotypeDiff, HingeDrive, Voxel, tick_targets,
};
use watchmaker::sim::assembly::{Assembly, Linkage};

/// What Export chosen writes for robots `slots` of `p`.
fn export_of(
    dir: &Path,
    p: &Population,
    slots: &[usize],
    t: SystemTime,
) -> Result<ExportFolder, ExportError> {
    let chosen = saved_genomes::chosen(p, slots)?;
    export_chosen(dir, &chosen, t)
}

fn file_names(export: &ExportFolder) -> Vec<std::ffi::OsString> {
    export
        .files
        .iter()
        .map(|f| f.file_name().unwrap().to_owned())
        .collect()
}

#[test]
fn export_writes_ron_json_and_the_body_plan_of_each_chosen_robot() {
    let dir = Scratch::new("files-export");
    let p = population();
    let t = SystemTime::UNIX_EPOCH + Duration::from_secs(1_765_000_000);
    let export = export_of(dir.path(), &p, &[0, 6], t).unwrap();
    assert_eq!(export.folder, dir.path().join("export-20251206-054640"));
    let names = file_names(&export);
    let bundle = |k: usize| {
        [
            ".ron",
            ".json",
            "-blueprint.json",
            "-blocks.csv",
            "-hinges.csv",
            "-latches.csv",
            "-parts.txt",
            "-steps.txt",
            ".glb",
            ".stl",
            "-mujoco.xml",
            "-targets.csv",
            "-body.json",
        ]
        .map(|end| format!("robot{k}{end}"))
    };
    let expected: Vec<std::ffi::OsString> = bundle(1).into_iter().chain(bundle(7)).map(Into::into).collect();
    assert_eq!(names, expected);
    let per_robot = expected.len() / 2;
    for (slot, files) in [(0, &export.files[..per_robot]), (6, &export.files[per_robot..])] {
        let ron = files::load(&files[0]).unwrap();
        let json = files::load(&files[1]).unwrap();
        assert_eq!(ron, json);
        assert_eq!(ron, saved_genome(&p, slot).unwrap());
        let body: Development =
            serde_json::from_str(&fs::read_to_string(&files[per_robot - 1]).unwrap()).unwrap();
        assert_eq!(body.blocks, p.robots()[slot].body_plan.blocks);
        assert_eq!(body.steps, p.robots()[slot].genome.growth().unwrap().steps);
    }
    let again = export_of(dir.path(), &p, &[1], t).unwrap();
    assert_eq!(
        again.folder,
        dir.path().join("export-20251206-054640-1"),
        "a second export in the same second gets its own folder, numbered like files"
    );
    assert!(export_of(dir.path(), &p, &[], t).is_err(), "nothing ticked");
}

#[test]
fn an_export_of_mutants_says_what_mutated_in_each() {
    let dir = Scratch::new("files-export-diff");
    let mut p = population();
    p.breed(4).unwrap();
    let t = SystemTime::UNIX_EPOCH + Duration::from_secs(1_765_000_000);
    let export = export_of(dir.path(), &p, &[1], t).unwrap();
    let names = file_names(&export);
    let last: Vec<_> = names.iter().rev().take(2).rev().cloned().collect();
    assert_eq!(
        last,
        ["robot2-body.json", "robot2-diff.json"],
        "after the build bundle"
    );
    assert_eq!(names.len(), 14);
    let diff: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(export.files.last().unwrap()).unwrap()).unwrap();
    assert_eq!(diff["parent"], "generation 0 robot 5");
    assert_eq!(diff["child"], "generation 1 robot 2");
    let expected = p.difference(1).unwrap();
    assert_eq!(
        diff["genome"]["checkpoints_changed"],
        match &expected.genome {
            GenotypeDiff::Grn(g) => g.checkpoints_changed,
            other => panic!("a GRN lineage's diff: {other:?}"),
        }
    );
    assert_eq!(diff["body"]["blocks_after"], p.robots()[1].body_plan.blocks.len());
    assert!(
        population().difference(0).is_none(),
        "a random robot has no parent"
    );
}

/// Generation 0 of seed 1, and a body in two pieces that do not touch: a noop line and,
/// apart from it, a motor pair.
fn plans() -> Vec<BodyPlan> {
    let mut plans: Vec<BodyPlan> = population()
        .robots()
        .iter()
        .map(|r| r.body_plan.clone())
        .collect();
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

/// What a builder programs: for the sine controller each hinge's amplitude and phase in the
/// hinge rows; for the GRN (and the oscillator) every actuated hinge's target at 20 Hz for
/// 60 s, the same targets `control` prints.
#[test]
fn the_bundle_carries_the_servo_program_of_each_controller() {
    let dir = Scratch::new("export-controllers");
    for controller in Controller::ALL {
        let p = Population::random(Settings {
            controller,
            ..Settings::default()
        });
        let export = export_of(
            &dir.path().join(controller.name()),
            &p,
            &[3],
            SystemTime::UNIX_EPOCH,
        )
        .unwrap();
        let file = |end: &str| {
            export
                .files
                .iter()
                .find(|f| f.to_string_lossy().ends_with(end))
                .cloned()
        };
        let robot = &p.robots()[3];
        let drives = || robot.drives(controller);
        let hinges = fs::read_to_string(file("-hinges.csv").unwrap()).unwrap();
        let mut rows = hinges.lines();
        assert!(rows.next().unwrap().ends_with(",amplitude_rad,phase_rad"));
        if controller == Controller::Sine {
            assert!(file("-targets.csv").is_none(), "the sinusoids say it all");
            for (row, drive) in rows.zip(drives()) {
                let HingeDrive::Sine(s) = drive else {
                    panic!("a sine drive")
                };
                assert!(
                    row.ends_with(&format!(",{},{}", s.amplitude_rad, s.phase_rad)),
                    "{row}"
                );
            }
            continue;
        }
        assert!(rows.all(|r| r.ends_with(",,")), "no sinusoid: empty columns");
        let blueprint = fs::read_to_string(file("-blueprint.json").unwrap()).unwrap();
        let reads_body = controller == Controller::Sensing;
        assert!(blueprint.contains(&format!("\"program_depends_on_body\": {reads_body}")));
        if reads_body {
            assert!(file("-targets.csv").is_none(), "its targets depend on its motion");
            continue;
        }
        let targets = fs::read_to_string(file("-targets.csv").unwrap()).unwrap();
        let expected = tick_targets(drives(), 60.0);
        let lines: Vec<&str> = targets.lines().collect();
        assert_eq!(lines.len(), 1 + 1200, "a header and 60 s at 20 Hz");
        let actuated: Vec<usize> = (0..expected.len())
            .filter(|&k| robot.body_plan.motors_per_hinge()[k] > 0)
            .collect();
        let header: Vec<String> = std::iter::once("t_s".into())
            .chain(actuated.iter().map(|k| format!("hinge_{k}")))
            .collect();
        assert_eq!(lines[0], header.join(","));
        for n in [0, 1, 599, 1199] {
            let cells: Vec<&str> = lines[1 + n].split(',').collect();
            assert_eq!(cells[0], format!("{:.2}", 5.0 + n as f64 / 20.0));
            for (cell, &k) in cells[1..].iter().zip(&actuated) {
                assert_eq!(
                    cell.parse::<f64>().unwrap().to_bits(),
                    expected[k][n].to_bits(),
                    "{controller} tick {n} hinge {k}"
                );
            }
        }
    }
}

/// The robots the MuJoCo model is checked on: generation 0 of seeds 1 to 3 and the bred large
/// bodies of `large-gen7.json` (41 to 288 blocks), each with the robot's own assembly.
fn mjcf_subjects() -> Vec<(String, Assembly)> {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/large-gen7.json");
    let saved = files::load(Path::new(path)).unwrap();
    let mut large = population();
    large.adopt(saved.genome.clone(), saved.params(), "large-gen7.json");
    let seeds = (1..=3).map(|seed| {
        Population::random(Settings {
            seed,
            ..Settings::default()
        })
    });
    seeds
        .chain([large])
        .flat_map(|p| {
            let seed = p.settings.seed;
            let robots: Vec<_> = p.robots().iter().map(|r| Assembly::of(&r.body_plan)).collect();
            robots
                .into_iter()
                .enumerate()
                .map(move |(k, a)| (format!("seed{seed}-{k}"), a))
        })
        .collect()
}

/// A number attribute of an XML element.
fn number(node: roxmltree::Node, name: &str) -> f64 {
    node.attribute(name).unwrap().parse().unwrap()
}

fn numbers(node: roxmltree::Node, name: &str) -> Vec<f64> {
    let text = node.attribute(name).unwrap();
    text.split(' ').map(|v| v.parse().unwrap()).collect()
}

#[test]
fn the_mujoco_model_has_the_assemblys_bodies_joints_stops_masses_and_servos() {
    use watchmaker::export::{body_name, hinge_name, mjcf};
    use watchmaker::sim::physics::{HINGE_LIMIT_RAD, MOTOR_STIFFNESS_NM_PER_RAD};
    let subjects = mjcf_subjects();
    assert!(subjects.iter().any(|(_, a)| a.joints.len() > 40));
    for (name, a) in &subjects {
        let xml = mjcf(name, a);
        let doc = roxmltree::Document::parse(&xml).unwrap_or_else(|e| panic!("{name}: {e}"));
        let elements = |tag: &'static str| doc.descendants().filter(move |n| n.has_tag_name(tag));
        let bodies: Vec<_> = elements("body").collect();
        assert_eq!(bodies.len(), a.segments.len(), "{name}");
        for (s, segment) in a.segments.iter().enumerate() {
            let body = bodies
                .iter()
                .find(|b| b.attribute("name") == Some(&body_name(s)))
                .unwrap();
            let inertial = body.children().find(|c| c.has_tag_name("inertial")).unwrap();
            let mass: f32 = segment.parts.iter().map(|p| p.mass_kg).sum();
            assert!(
                (number(inertial, "mass") - f64::from(mass)).abs() < 1e-6,
                "{name} {s}"
            );
            let boxes = body.children().filter(|c| c.has_tag_name("geom")).count();
            assert_eq!(boxes, segment.collision_boxes().len(), "{name} {s}");
        }
        let total: f64 = elements("inertial").map(|i| number(i, "mass")).sum();
        let mass = f64::from(a.mass_kg());
        assert!(
            (total - mass).abs() < 1e-5 * mass,
            "{name}: {total} kg against {mass}"
        );
        let hinges: Vec<_> = elements("joint")
            .filter(|j| j.attribute("type") == Some("hinge"))
            .collect();
        let loops = elements("connect").count() / 2;
        assert_eq!(hinges.len() + loops, a.joints.len(), "{name}");
        for hinge in &hinges {
            let range = numbers(*hinge, "range");
            let limit = f64::from(HINGE_LIMIT_RAD);
            assert!((range[0] + limit).abs() < 1e-6 && (range[1] - limit).abs() < 1e-6);
            let number_of = |n: &str| n.trim_start_matches("hinge_").parse::<usize>().unwrap();
            let joint = a
                .joints
                .iter()
                .find(|j| j.hinge == number_of(hinge.attribute("name").unwrap()));
            let joint = joint.unwrap();
            // The hinge sits in its child body: the base or the moving segment.
            let body = hinge.parent().unwrap().attribute("name").unwrap();
            assert!(body == body_name(joint.base) || body == body_name(joint.moving));
        }
        let servos: Vec<_> = elements("position").collect();
        let links = a.linkages();
        let in_tree = |k: usize| links[k] != Linkage::ClosesLoop;
        let actuated = (0..a.joints.len()).filter(|&k| a.joints[k].actuated() && in_tree(k));
        assert_eq!(servos.len(), actuated.count(), "{name}");
        for servo in servos {
            let joint = a
                .joints
                .iter()
                .find(|j| hinge_name(j.hinge) == servo.attribute("joint").unwrap());
            let torque = f64::from(joint.unwrap().max_torque_nm());
            let range = numbers(servo, "forcerange");
            assert!((range[0] + torque).abs() < 1e-6 && (range[1] - torque).abs() < 1e-6);
            assert_eq!(number(servo, "kp"), f64::from(MOTOR_STIFFNESS_NM_PER_RAD));
        }
    }
}
