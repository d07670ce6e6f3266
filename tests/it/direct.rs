//! The direct encoding (SPEC 11) through every layer, as a user meets it: a generation of
//! direct genomes, each command on one of them, an automated run, and its session reopened
//! as `gui --session` opens it.

use crate::Scratch;
use crate::cli::{ok, stderr, watchmaker};
use std::collections::HashSet;
use std::fs;
use std::path::Path;
use watchmaker::files;
use watchmaker::model::{Encoding, Genotype, SETTLE_S, Sinusoid};

/// Robot `k`'s file of `population --out gen`, loaded, and its genome's servos' sinusoids.
fn servos(dir: &Path, k: usize) -> (files::SavedGenome, Vec<(f64, f64)>) {
    let saved = files::load(&dir.join(format!("gen/gen0-robot{k}.ron"))).unwrap();
    let Genotype::Direct(d) = &saved.genome else {
        panic!("robot {k} has a direct genome");
    };
    let sinusoids = d.sinusoids(&d.develop(saved.max_modules).1);
    (saved, sinusoids)
}

#[test]
fn a_direct_generation_is_nine_distinct_viable_robots() {
    let dir = Scratch::new(&format!("direct-{}", line!()));
    let args = [
        "population",
        "--encoding",
        "direct",
        "--seed",
        "1",
        "--json",
        "--out",
        "gen",
    ];
    let doc: serde_json::Value = serde_json::from_str(&ok(&watchmaker(&args, dir.path()))).unwrap();
    assert_eq!(
        (doc["encoding"].as_str(), doc["controller"].as_str()),
        (Some("Direct"), Some("Sine"))
    );
    let robots = doc["robots"].as_array().unwrap();
    assert_eq!(robots.len(), 9);
    assert!(
        robots
            .iter()
            .all(|r| r["viable"] == true && r["actuated_hinges"].as_u64() >= Some(1))
    );
    let mut bodies = HashSet::new();
    for k in 1..=9 {
        let (saved, _) = servos(dir.path(), k);
        assert_eq!(saved.genome.encoding(), Encoding::Direct);
        assert!(
            bodies.insert(format!("{:?}", saved.body_plan().blocks)),
            "robot {k} repeats a body"
        );
    }
    let text = ok(&watchmaker(
        &["population", "--encoding", "direct", "--seed", "1"],
        dir.path(),
    ));
    assert!(text.starts_with("generation 0, seed 1, controller sine: direct genomes, at most 20 modules"));
}

/// A scratch folder with `population --encoding direct --seed 1 --out gen` in it.
fn direct_generation(line: u32) -> Scratch {
    let dir = Scratch::new(&format!("direct-{line}"));
    let args: Vec<&str> = "population --encoding direct --seed 1 --out gen"
        .split(' ')
        .collect();
    ok(&watchmaker(&args, dir.path()));
    dir
}

#[test]
fn develop_and_control_take_a_direct_genome() {
    let dir = direct_generation(line!());
    let (saved, sinusoids) = servos(dir.path(), 2);
    let file = "gen/gen0-robot2.ron";
    let develop: serde_json::Value =
        serde_json::from_str(&ok(&watchmaker(&["develop", file, "--json"], dir.path()))).unwrap();
    assert_eq!(develop["encoding"], "Direct");
    assert_eq!(
        develop["blocks"].as_array().unwrap().len(),
        saved.body_plan().blocks.len()
    );
    assert_eq!(
        develop["modules"].as_array().unwrap()[0],
        serde_json::json!([0]),
        "the root cube"
    );
    assert!(ok(&watchmaker(&["develop", file], dir.path())).starts_with("direct genome gen/gen0-robot2.ron"));

    // Every servo follows its own genes' sinusoid from t = 5 s, whatever --controller says.
    let control: serde_json::Value =
        serde_json::from_str(&ok(&watchmaker(&["control", file, "--json"], dir.path()))).unwrap();
    let hinges = control["hinges"].as_array().unwrap();
    assert_eq!(
        (control["controller"].as_str(), hinges.len()),
        (Some("Sine"), sinusoids.len())
    );
    for (h, &(amplitude_rad, phase_rad)) in hinges.iter().zip(&sinusoids) {
        let expected = Sinusoid {
            amplitude_rad,
            phase_rad,
        };
        for (n, target) in h["targets_rad"].as_array().unwrap().iter().enumerate().step_by(7) {
            let t = SETTLE_S + n as f64 / 20.0;
            assert!(
                (target.as_f64().unwrap() - expected.target(t)).abs() < 1e-12,
                "hinge {h}"
            );
        }
    }
}

#[test]
fn export_mutate_and_diff_take_a_direct_genome() {
    let dir = direct_generation(line!());
    let (saved, sinusoids) = servos(dir.path(), 2);
    let file = "gen/gen0-robot2.ron";
    let listed = ok(&watchmaker(&["export", file, "--out", "bundle"], dir.path()));
    assert!(
        !listed.contains("targets.csv"),
        "a sine robot's schedule is in its hinge rows"
    );
    let hinge_rows = fs::read_to_string(dir.path().join("bundle/gen0-robot2-hinges.csv")).unwrap();
    for (row, (amplitude, phase)) in hinge_rows.lines().skip(1).zip(&sinusoids) {
        assert!(row.ends_with(&format!(",{amplitude},{phase}")), "{row}");
    }
    let again = files::load(&dir.path().join("bundle/gen0-robot2.json")).unwrap();
    assert_eq!(again.genome, saved.genome, "the bundle's genome is the file's");

    ok(&watchmaker(
        &["mutate", file, "--seed", "4", "-o", "child.ron"],
        dir.path(),
    ));
    let child = files::load(&dir.path().join("child.ron")).unwrap();
    assert_ne!(child.genome, saved.genome);
    let diff = ok(&watchmaker(&["diff", file, "child.ron"], dir.path()));
    assert!(diff.lines().next().unwrap().contains(" modules"), "{diff}");
}

#[test]
fn direct_arguments_out_of_place_are_refused_in_one_line() {
    let dir = Scratch::new(&format!("direct-{}", line!()));
    let refused = |line: &str, expected: &str| {
        let args: Vec<&str> = line.split(' ').collect();
        let out = watchmaker(&args, dir.path());
        let e = stderr(&out);
        assert!(!out.status.success() && e.contains(expected), "{args:?}: {e}");
        assert_eq!(e.trim_end().lines().count(), 1, "{args:?}: {e}");
    };
    refused(
        "population --seed 1 --encoding direct --controller grn",
        "a direct genome's servos run the sine controller",
    );
    refused(
        "population --seed 1 --encoding direct --max-modules 0",
        "max_modules = 0 is outside 1..=1000",
    );
    let out = watchmaker(
        &["population", "--seed", "1", "--encoding", "lsystem"],
        dir.path(),
    );
    assert!(!out.status.success() && stderr(&out).contains("unknown encoding \"lsystem\""));
}

#[test]
fn a_direct_search_is_the_same_on_one_and_two_threads_and_its_session_reopens() {
    let dir = Scratch::new(&format!("direct-{}", line!()));
    let run = |threads: &str, out: &str| {
        let args = [
            "evolve",
            "--encoding",
            "direct",
            "--max-modules",
            "6",
            "--seed",
            "2",
            "--population",
            "5",
            "--generations",
            "3",
            "--seconds",
            "8",
            "--threads",
            threads,
            "--out",
            out,
        ];
        ok(&watchmaker(&args, dir.path()))
    };
    assert_eq!(run("1", "one"), run("2", "two"), "the lines it prints");
    for file in ["evolution.csv", "best.ron"] {
        let read = |run: &str| fs::read(dir.path().join(run).join("run-0").join(file)).unwrap();
        assert_eq!(read("one"), read("two"), "{file}, bit for bit");
    }
    let best = files::load(&dir.path().join("one/run-0/best.ron")).unwrap();
    assert_eq!(best.genome.encoding(), Encoding::Direct);
    let session = dir.path().join("one/run-0/session.ron");
    let opened = watchmaker::view::GuiRequest {
        session: Some(session.clone()),
        ..crate::view::gui_request(dir.path())
    }
    .check()
    .unwrap();
    let robots = opened.population.robots();
    assert_eq!(robots.len(), 9);
    assert_eq!(robots[0].genome, best.genome, "the run's best first");
    assert!(robots.iter().all(|r| r.genome.encoding() == Encoding::Direct));
    assert!(
        robots.iter().all(|r| r.body_plan.modules() <= 6),
        "held to --max-modules"
    );
    assert_eq!(opened.population.settings.encoding, Encoding::Direct);
}
