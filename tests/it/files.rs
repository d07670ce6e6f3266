//! The `saved_genomes/` folder as the window's Save, Load and Export buttons use it.

use crate::Scratch;
use std::fs;
use std::time::{Duration, SystemTime};
use watchmaker::model::DevParams;
use watchmaker::saved_genomes::{self, Listing, saved_genome};
use watchmaker::sim::headless_app;
use watchmaker::sim::population::{Population, Settings};
use watchmaker::storage::{self, DevelopmentReport, Format};

fn population() -> Population {
    Population::random(Settings::default())
}

#[test]
fn save_never_overwrites_and_lists_what_it_wrote() {
    let dir = Scratch::new("files-save");
    let folder = dir.path().join("saved_genomes");
    let p = population();
    let first = saved_genomes::save_robot(&folder, &p, 2).unwrap();
    let second = saved_genomes::save_robot(&folder, &p, 2).unwrap();
    assert_eq!(first.file_name().unwrap(), "gen0-robot3.ron");
    assert_ne!(first, second, "a second save gets a new name");
    assert_eq!(fs::read(&first).unwrap(), fs::read(&second).unwrap());
    let listed = saved_genomes::list(&folder).unwrap();
    assert_eq!(listed.len(), 2);
    let saved = listed[0].genome.as_ref().unwrap();
    assert_eq!(saved.genome, p.robots()[2].genome);
    assert_eq!(listed[0].summary(), "generation 0, parent none (random)");
    assert!(
        saved_genomes::save_robot(&folder, &p, 9).is_err(),
        "there is no robot 10"
    );
}

#[test]
fn a_missing_folder_lists_as_empty() {
    let dir = Scratch::new("files-missing");
    assert!(
        saved_genomes::list(&dir.path().join("nothing-here"))
            .unwrap()
            .is_empty()
    );
}

#[test]
fn corrupt_files_are_listed_with_their_problem_and_load_changes_nothing() {
    let dir = Scratch::new("files-corrupt");
    let folder = dir.path();
    let p = population();
    let good = saved_genomes::save_robot(folder, &p, 0).unwrap();
    let text = fs::read_to_string(&good).unwrap();
    fs::write(folder.join("truncated.ron"), &text[..text.len() / 2]).unwrap();
    fs::write(folder.join("binary.json"), [0u8, 0xff, 0xfe, 7]).unwrap();
    fs::write(folder.join("notes.txt"), "not a genome, not listed").unwrap();
    let listed: Vec<Listing> = saved_genomes::list(folder).unwrap();
    let names: Vec<String> = listed.iter().map(Listing::name).collect();
    assert_eq!(names, ["binary.json", "gen0-robot1.ron", "truncated.ron"]);
    assert!(
        listed[0].summary().starts_with("unreadable: "),
        "{}",
        listed[0].summary()
    );
    assert!(listed[2].summary().contains("line"), "{}", listed[2].summary());

    for bad in ["truncated.ron", "binary.json", "gone.ron"] {
        let e = saved_genomes::opening(&folder.join(bad)).unwrap_err().to_string();
        assert!(e.contains(bad), "{e}");
        assert_eq!(e.lines().count(), 1, "{e}");
    }
    assert_eq!(fs::read_to_string(&good).unwrap(), text, "nothing is lost");
}

#[test]
fn load_makes_the_file_the_parent_of_a_new_generation_grown_with_its_parameters() {
    let dir = Scratch::new("files-load");
    let saved = saved_genome(&population(), 4).unwrap();
    let mut small = saved.clone();
    (small.max_steps, small.max_stem_cells) = (12, 6);
    let path = dir.path().join("small.ron");
    storage::save_new(&path, &small, Format::Ron).unwrap();

    let mut app = headless_app(population());
    app.update();
    app.world_mut()
        .write_message(saved_genomes::opening(&path).unwrap());
    app.update();
    let p = app.world().resource::<Population>();
    assert_eq!(p.generation(), 1);
    assert_eq!(
        p.robots()[0].genome,
        saved.genome,
        "robot 1 is the file's genome unchanged"
    );
    assert!(
        p.robots()[1..].iter().all(|r| r.genome != saved.genome),
        "eight mutants"
    );
    assert_eq!(p.settings.params, DevParams::new(12, 6).unwrap());
    assert!(p.robots().iter().all(|r| r.growth.params == p.settings.params));
    assert_eq!(p.current().source.as_deref(), Some("small.ron"));
}

fn file_names(export: &saved_genomes::Export) -> Vec<std::ffi::OsString> {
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
    let export = saved_genomes::export(dir.path(), &p, &[0, 6], t).unwrap();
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
            "-body.json",
        ]
        .map(|end| format!("robot{k}{end}"))
    };
    let expected: Vec<std::ffi::OsString> = bundle(1).into_iter().chain(bundle(7)).map(Into::into).collect();
    assert_eq!(names, expected);
    let per_robot = expected.len() / 2;
    for (slot, files) in [(0, &export.files[..per_robot]), (6, &export.files[per_robot..])] {
        let ron = storage::load(&files[0]).unwrap();
        let json = storage::load(&files[1]).unwrap();
        assert_eq!(ron, json);
        assert_eq!(ron, saved_genome(&p, slot).unwrap());
        let body: DevelopmentReport =
            serde_json::from_str(&fs::read_to_string(&files[per_robot - 1]).unwrap()).unwrap();
        assert_eq!(body.blocks, p.robots()[slot].body_plan.blocks);
        assert_eq!(body.steps, p.robots()[slot].growth.steps);
    }
    let again = saved_genomes::export(dir.path(), &p, &[1], t).unwrap();
    assert_eq!(
        again.folder,
        dir.path().join("export-20251206-054640-1"),
        "a second export in the same second gets its own folder, numbered like files"
    );
    assert!(
        saved_genomes::export(dir.path(), &p, &[], t).is_err(),
        "nothing ticked"
    );
}

#[test]
fn an_export_of_mutants_says_what_mutated_in_each() {
    let dir = Scratch::new("files-export-diff");
    let mut p = population();
    p.evolve(4).unwrap();
    let t = SystemTime::UNIX_EPOCH + Duration::from_secs(1_765_000_000);
    let export = saved_genomes::export(dir.path(), &p, &[1], t).unwrap();
    let names = file_names(&export);
    let last: Vec<_> = names.iter().rev().take(2).rev().cloned().collect();
    assert_eq!(
        last,
        ["robot2-body.json", "robot2-diff.json"],
        "after the build bundle"
    );
    assert_eq!(names.len(), 12);
    let diff: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(export.files.last().unwrap()).unwrap()).unwrap();
    assert_eq!(diff["parent"], "generation 0 robot 5");
    assert_eq!(diff["child"], "generation 1 robot 2");
    let expected = p.difference(1).unwrap();
    assert_eq!(
        diff["genome"]["checkpoints_changed"],
        expected.genome.checkpoints_changed
    );
    assert_eq!(diff["body"]["blocks_after"], p.robots()[1].body_plan.blocks.len());
    assert!(
        population().difference(0).is_none(),
        "a random robot has no parent"
    );
}
