//! Tasks beyond flat ground (SPEC 13) through every layer: the arena in the robot's world,
//! the push arena's ball and its fitness, the task in files, on the command line and its
//! refusals.

use crate::Scratch;
use crate::cli::{ok, stderr, watchmaker};
use bevy::prelude::*;
use watchmaker::breeding::{Population, Settings};
use watchmaker::model::{Individual, Task, random_generation};
use watchmaker::sim::arena::{BlockPart, PartOf, Robot, Segment};
use watchmaker::sim::solver::SolverEffort;
use watchmaker::sim::terrain::BallBody;
use watchmaker::sim::{Dropping, alone_app};

/// Generation 0 of seed 1 for one generation of 11 s on `task` and `threads` threads: the
/// tables, and the folder the run wrote into.
fn headless_on(task: &str, threads: &str, dir: &std::path::Path) -> String {
    let out = format!("{task}-{threads}").replace(':', "-");
    let args = [
        "headless",
        "--seed",
        "1",
        "--task",
        task,
        "--threads",
        threads,
        "--out",
        &out,
    ];
    ok(&watchmaker(&args, dir))
}

#[test]
fn every_task_runs_the_same_on_one_and_two_threads_and_its_files_name_it() {
    let dir = Scratch::new(&format!("tasks-{}", line!()));
    let flat = headless_on("flat", "2", dir.path());
    for task in ["steps", "rough", "push"] {
        let one = headless_on(task, "1", dir.path());
        assert_eq!(
            headless_on(task, "2", dir.path()),
            one,
            "{task}: 2 threads against 1"
        );
        let named = if task == "rough" { "rough:1" } else { task };
        assert!(one.contains(&format!(", task {named},")), "{one}");
        assert_ne!(
            one.split_once('\n').unwrap().1,
            flat.split_once('\n').unwrap().1,
            "{task} is not flat"
        );
        assert_eq!(one.contains("ball moved"), task == "push", "{one}");
        let session =
            watchmaker::files::load_session(&dir.path().join(format!("{task}-1/session.ron"))).unwrap();
        assert_eq!(session.regrow(0).unwrap().current().settings.task.name(), task);
        let text = std::fs::read_to_string(dir.path().join(format!("{task}-1/session.ron"))).unwrap();
        assert!(text.contains("format_version: 5") && text.contains(&format!("task: \"{named}\"")));
        let picked = std::fs::read_dir(dir.path().join(format!("{task}-1")))
            .unwrap()
            .flatten()
            .map(|e| e.path())
            .find(|p| p.to_string_lossy().contains("gen0-"))
            .unwrap();
        let saved = watchmaker::files::load(&picked).unwrap();
        assert_eq!((saved.format_version, saved.task.name()), (5, task));
    }
    let text = std::fs::read_to_string(dir.path().join("flat-2/session.ron")).unwrap();
    assert!(
        !text.contains("task") && !text.contains("format_version: 5"),
        "flat files stay as they were"
    );
}

/// A robot of seed 2's push search that pushes its ball about 30 cm in 6 s (bred on the push
/// arena, so its file names the task).
const PUSHER: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/pusher-seed2.ron");

#[test]
fn the_push_fitness_is_the_balls_displacement_that_control_reports() {
    let dir = Scratch::new(&format!("tasks-{}", line!()));
    let control = ok(&watchmaker(
        &["control", PUSHER, "--sim", "--seconds", "6", "--json"],
        dir.path(),
    ));
    let control: serde_json::Value = serde_json::from_str(&control).unwrap();
    assert_eq!(control["task"], "push", "the file's task");
    let ticks = control["centre_of_mass_m"].as_array().unwrap().len();
    assert_eq!((ticks, control["ball_m"].as_array().unwrap().len()), (120, 120));
    let pushed = control["fitness"]["push"].as_f64().unwrap();
    assert!(!control["run"]["flagged"].as_bool().unwrap());
    assert!(pushed > 0.1, "the robot pushed its ball: {pushed}");
    // What `evolve` scores a drop by: the robot alone at the rule, unturned. `effort` runs
    // that drop of the same robot, robot 1 of the genome adopted.
    let args = [
        "effort",
        PUSHER,
        "--robot",
        "1.1",
        "--solver",
        "rule",
        "--seconds",
        "11",
        "--json",
    ];
    let effort: serde_json::Value = serde_json::from_str(&ok(&watchmaker(&args, dir.path()))).unwrap();
    let ball = effort[0]["ball_displacement_m"].as_f64().unwrap();
    assert_eq!(pushed as f32, ball as f32);
    // The first tick is where the ball began (t = 5 s); the fitness runs from there to the
    // end, a few steps after the last tick.
    let at = |k: usize, axis: usize| control["ball_m"][k][axis].as_f64().unwrap();
    let to_last = ((at(ticks - 1, 0) - at(0, 0)).powi(2) + (at(ticks - 1, 2) - at(0, 2)).powi(2)).sqrt();
    assert!((to_last - pushed).abs() < 0.01, "{to_last} against {pushed}");
    let args = [
        "control",
        PUSHER,
        "--sim",
        "--task",
        "flat",
        "--seconds",
        "2",
        "--json",
    ];
    let flat: serde_json::Value = serde_json::from_str(&ok(&watchmaker(&args, dir.path()))).unwrap();
    assert_eq!(flat["task"], "flat");
    assert!(flat.get("ball_m").is_none() && flat["fitness"].get("push").is_none());
}

/// Robot `individual` alone on `task`, dropped as `evolve`'s drop `k` of `n`, after its
/// first update.
fn dropped(individual: Individual, task: Task, k: u32, n: u32) -> App {
    let settings = Settings {
        task,
        ..Settings::default()
    };
    let dropping = Dropping::nth(SolverEffort::Rule, &individual, k, n);
    let mut app = alone_app(settings, individual, dropping);
    app.update();
    app
}

/// The largest x of robot's blocks as spawned, from its segments' poses and parts' boxes.
fn blocks_reach_x(app: &mut App) -> f32 {
    let world = app.world_mut();
    let segments: Vec<(Entity, Transform)> = world
        .query_filtered::<(Entity, &Transform), (With<Segment>, With<PartOf>)>()
        .iter(world)
        .map(|(e, t)| (e, *t))
        .collect();
    let mut reach = f32::NEG_INFINITY;
    let mut parts = world.query::<(&BlockPart, &Transform, &ChildOf)>();
    for (part, local, child_of) in parts.iter(world) {
        let Some((_, segment)) = segments.iter().find(|(e, _)| *e == child_of.parent()) else {
            continue;
        };
        for corner in 0..8 {
            let sign = |bit: usize| if corner & bit == 0 { -1.0 } else { 1.0 };
            let offset = Vec3::new(sign(1), sign(2), sign(4)) * part.half_extents;
            reach = reach.max(segment.transform_point(local.translation + offset).x);
        }
    }
    reach
}

#[test]
fn the_ball_rests_a_centimetre_beyond_the_robot_along_x_for_a_turned_drop_too() {
    let robots = random_generation(2, Settings::default().nursery());
    for (k, n) in [(0, 1), (1, 3), (2, 3)] {
        let mut app = dropped(robots[4].clone(), Task::Push, k, n);
        let reach = blocks_reach_x(&mut app);
        let world = app.world_mut();
        let ball = *world
            .query_filtered::<&Transform, With<BallBody>>()
            .single(world)
            .unwrap();
        let gap = ball.translation.x - 0.05 - reach;
        assert!(
            (gap - 0.01).abs() < 1e-4,
            "drop {k} of {n}: {gap} m between the robot and its ball"
        );
        let robot = world.query::<&Robot>().single(world).unwrap();
        assert_eq!(ball.translation.z, robot.arena.p[2] as f32);
        assert!((ball.translation.y - 0.05).abs() < 1e-6);
    }
}

#[test]
fn a_robot_starts_on_level_ground_inside_its_terraces_and_touches_them_as_ground() {
    let robots = random_generation(3, Settings::default().nursery());
    let mut app = dropped(robots[0].clone(), Task::Steps, 0, 1);
    let world = app.world_mut();
    let robot = world.query::<&Robot>().single(world).unwrap();
    let arena = robot.arena.clone();
    assert_eq!(arena.cuboids.len(), 40);
    let terraces = world
        .query_filtered::<&Name, With<watchmaker::sim::physics::Ground>>()
        .iter(world)
        .filter(|n| n.as_str().starts_with("Terrace"))
        .count();
    assert_eq!(terraces, 40, "every box is ground the robot meets and touches");
    // The robot's blocks lie within the level square about its drop point.
    let reach = blocks_reach_x(&mut app);
    assert!(f64::from(reach) - arena.p[0] <= arena.r_m - 0.05 + 1e-4);
    let population = Population::random(Settings {
        task: Task::Rough { seed: 9 },
        ..Settings::default()
    });
    assert_eq!(population.settings.task.to_string(), "rough:9");
}

#[test]
fn a_bad_task_is_refused_in_one_line_naming_it() {
    let dir = Scratch::new(&format!("tasks-{}", line!()));
    ok(&watchmaker(
        &["random-genome", "--seed", "2", "-o", "g.ron"],
        dir.path(),
    ));
    for (args, says) in [
        (vec!["headless", "--task", "rough:abc", "--out", "o"], "--task"),
        (vec!["headless", "--task", "stairs", "--out", "o"], "--task"),
        (
            vec!["evolve", "--fitness", "push", "--task", "flat", "--out", "o"],
            "push fitness",
        ),
        (
            vec!["evolve", "--fitness", "push", "--out", "o"],
            "the task is flat",
        ),
        (
            vec!["arena", "g.ron", "--task", "stairs"],
            "unknown task \"stairs\"",
        ),
    ] {
        let out = watchmaker(&args, dir.path());
        assert!(!out.status.success(), "{args:?} was accepted");
        let err = stderr(&out);
        assert!(err.contains(says), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{err}");
        assert!(!dir.path().join("o").exists(), "{args:?} wrote nothing");
    }
    // A session naming a task this build does not know: one line, naming the field.
    ok(&watchmaker(
        &[
            "headless",
            "--seed",
            "1",
            "--seconds",
            "6",
            "--task",
            "steps",
            "--out",
            "s",
        ],
        dir.path(),
    ));
    let path = dir.path().join("s/session.ron");
    let text = std::fs::read_to_string(&path)
        .unwrap()
        .replace("task: \"steps\"", "task: \"stairs\"");
    std::fs::write(&path, &text).unwrap();
    let out = watchmaker(&["session", "s/session.ron"], dir.path());
    assert_eq!(out.status.code(), Some(1));
    let err = stderr(&out);
    assert!(
        err.contains("unknown task \"stairs\"") && err.trim().lines().count() == 1,
        "{err}"
    );
    assert_eq!(
        std::fs::read_to_string(&path).unwrap(),
        text,
        "the file is left as it was"
    );
}

#[test]
fn the_arena_command_prints_what_the_robot_is_dropped_into() {
    let dir = Scratch::new(&format!("tasks-{}", line!()));
    ok(&watchmaker(
        &["random-genome", "--seed", "2", "-o", "g.ron"],
        dir.path(),
    ));
    let arena = |task: &str, drop: &str| -> serde_json::Value {
        let args = [
            "arena", "g.ron", "--task", task, "--drop", drop, "--drops", "3", "--json",
        ];
        serde_json::from_str(&ok(&watchmaker(&args, dir.path()))).unwrap()
    };
    let steps = arena("steps", "0");
    assert_eq!(
        (steps["task"].as_str(), steps["cuboids"].as_array().unwrap().len()),
        (Some("steps"), 40)
    );
    assert!(steps["height_field"].is_null() && steps["ball"].is_null());
    let rough = arena("rough:4", "0");
    let field = &rough["height_field"];
    assert_eq!(field["spacing_m"], 0.1);
    let side = field["heights_m"].as_array().unwrap().len();
    assert!(side > 50 && field["heights_m"][0].as_array().unwrap().len() == side);
    let push = arena("push", "1");
    assert_eq!(push["ball"]["radius_m"], 0.05);
    assert_eq!(push["p"][2], push["ball"]["centre"][2]);
    let flat = arena("flat", "2");
    assert!(flat["cuboids"].as_array().unwrap().is_empty() && flat["ball"].is_null());
    assert_eq!(
        flat["p"],
        arena("steps", "2")["p"],
        "the task does not move the drop point"
    );
}
