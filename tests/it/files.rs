//! Files on disk: the `saved_genomes/` folder as the window's Save and Load buttons use it,
//! and the writes that never lose or replace a file.

use crate::Scratch;
use std::fs;
use watchmaker::breeding::{Population, Settings};
use watchmaker::files::saved_genomes::{self, Listing, saved_genome};
use watchmaker::files::{self, Format, MAX_FILE_BYTES, load, write_new, write_replacing};
use watchmaker::model::DevParams;
use watchmaker::sim::breed::Current;
use watchmaker::sim::headless_app;
use watchmaker::view::breeding::request;

pub fn population() -> Population {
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
        let e = files::load_document(&folder.join(bad)).unwrap_err().to_string();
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
    files::save_new(&path, &small, Format::Ron).unwrap();

    let mut app = headless_app(population());
    app.update();
    app.world_mut()
        .write_message(request(files::load_document(&path).unwrap(), &path));
    app.update();
    let p = app.world().resource::<Current<Population>>();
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
    assert!(p.robots().iter().all(|r| r.genome.params() == p.settings.params));
    assert_eq!(p.current().source.as_deref(), Some("small.ron"));
}

#[test]
fn write_new_never_overwrites_and_leaves_no_temporary_files() {
    let dir = Scratch::new("write");
    let path = dir.path().join("g.ron");
    let first = write_new(&path, b"one").unwrap();
    let second = write_new(&path, b"two").unwrap();
    let third = write_new(&path, b"three").unwrap();
    assert_eq!(first, path);
    assert_eq!(second, dir.path().join("g-1.ron"));
    assert_eq!(third, dir.path().join("g-2.ron"));
    assert_eq!(fs::read(&path).unwrap(), b"one");
    assert_eq!(fs::read(&second).unwrap(), b"two");
    let names: Vec<_> = fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names.len(), 3, "{names:?}");
    let missing = write_new(&dir.path().join("nope/g.ron"), b"x").unwrap_err();
    assert!(
        missing.problem.to_string().contains("does not exist"),
        "{missing}"
    );
}

#[test]
fn an_oversized_or_missing_file_is_refused_before_parsing() {
    let dir = Scratch::new("load");
    let big = dir.path().join("big.ron");
    fs::write(&big, vec![b' '; (MAX_FILE_BYTES + 10) as usize]).unwrap();
    assert!(
        load(&big)
            .unwrap_err()
            .problem
            .to_string()
            .contains("larger than")
    );
    assert!(
        load(&dir.path().join("none.ron"))
            .unwrap_err()
            .problem
            .to_string()
            .contains("no such file")
    );
    assert!(
        load(dir.path())
            .unwrap_err()
            .problem
            .to_string()
            .contains("folder")
    );
    let binary = dir.path().join("bin.ron");
    fs::write(&binary, [0xff, 0xfe, 0x00]).unwrap();
    assert!(load(&binary).unwrap_err().problem.to_string().contains("UTF-8"));
}

#[test]
fn write_replacing_swaps_the_whole_file_or_leaves_the_old_one() {
    let dir = Scratch::new("replace");
    let path = dir.path().join("session.ron");
    write_replacing(&path, b"first version").unwrap();
    write_replacing(&path, b"second").unwrap();
    assert_eq!(fs::read(&path).unwrap(), b"second");
    let names: Vec<_> = fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names, ["session.ron"], "no temporary file is left");
    // A replacement that cannot land (a folder stands in the way) changes nothing.
    let blocked = dir.path().join("blocked.ron");
    fs::create_dir(&blocked).unwrap();
    fs::write(blocked.join("inside"), b"x").unwrap();
    assert!(write_replacing(&blocked, b"new").is_err());
    assert!(blocked.join("inside").is_file());
    assert!(write_replacing(&dir.path().join("nope/s.ron"), b"x").is_err());
    assert_eq!(
        fs::read_dir(dir.path()).unwrap().count(),
        2,
        "nothing left behind"
    );
}
