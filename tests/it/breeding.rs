//! The breeding session as a tree of generations: Back, Forward and branches on the model, and
//! session files that regrow every generation bit for bit or are refused in one line.

use crate::Scratch;
use std::fs;
use watchmaker::breeding::{Origin, Session, SessionError, fingerprint};
use watchmaker::breeding::{Population, Settings};
use watchmaker::files::{load_session, save_session};
use watchmaker::model::Controller;
use watchmaker::view::history::{Row, rows};

/// Evolves robot `robot` of the session's current generation, as the window does.
fn evolve(session: &mut Session, population: &mut Population, robot: usize) {
    population.breed(robot).unwrap();
    let from = session.current;
    session.record(Origin::Bred { from, robot }, population);
}

/// Three generations evolved from robot 5 each time, two steps back, then robot 3 of
/// generation 1: nodes 0 > 1 > 2 > 3 and 1 > 4. Returns every node's population.
fn branched() -> (Session, Vec<Population>) {
    let mut p = Population::random(Settings::default());
    let mut session = Session::start(&p);
    let mut bred = vec![p.clone()];
    for _ in 0..3 {
        evolve(&mut session, &mut p, 4);
        bred.push(p.clone());
    }
    assert_eq!((session.back(), session.back()), (Some(2), Some(1)));
    let mut at_1 = session.regrow(1).unwrap();
    evolve(&mut session, &mut at_1, 2);
    bred.push(at_1);
    (session, bred)
}

#[test]
fn back_forward_and_a_branch_keep_every_generation() {
    let (mut session, _) = branched();
    let parents: Vec<Option<usize>> = session.nodes.iter().map(|n| n.parent()).collect();
    assert_eq!(
        parents,
        [None, Some(0), Some(1), Some(2), Some(1)],
        "both branches are kept"
    );
    assert_eq!(session.current, 4);
    assert_eq!(session.nodes[1].picked, Some(2), "generation 1's latest pick");
    assert_eq!(session.path(3), [0, 1, 2, 3]);
    assert_eq!(session.back(), Some(1));
    assert_eq!(
        session.forward(),
        Some(4),
        "forward goes down the branch last visited"
    );
    assert_eq!(session.forward(), None, "the branch ends here");
    assert_eq!(
        (session.back(), session.back(), session.back()),
        (Some(1), Some(0), None)
    );
}

/// [`branched`], saved as `dir/s.ron`.
fn saved_branched(dir: &Scratch) -> (Session, Vec<Population>, std::path::PathBuf) {
    let (session, bred) = branched();
    let path = dir.path().join("s.ron");
    save_session(&path, &session).unwrap();
    (session, bred, path)
}

#[test]
fn a_session_written_and_read_back_regrows_bit_identical_genomes() {
    let dir = Scratch::new("session-roundtrip");
    let (session, bred, path) = saved_branched(&dir);
    let back = load_session(&path).unwrap();
    assert_eq!(back, session);
    for (node, population) in bred.iter().enumerate() {
        let regrown = back.regrow(node).unwrap();
        assert_eq!(regrown.generation(), population.generation());
        for (a, b) in regrown.robots().iter().zip(population.robots()) {
            assert_eq!(a.genome.fingerprint(), b.genome.fingerprint());
            assert_eq!(a.genome, b.genome, "node {node}");
            assert_eq!(
                a.body_plan, b.body_plan,
                "node {node}: the same body plans regrow"
            );
        }
    }
}

#[test]
fn a_cut_or_tampered_session_file_is_refused_in_one_line_and_left_as_it_was() {
    let dir = Scratch::new("session-bad");
    let (session, _, path) = saved_branched(&dir);
    let text = fs::read_to_string(&path).unwrap();
    let cases = [
        ("cut.ron", text[..text.len() / 2].to_string(), "truncated"),
        ("empty.ron", String::new(), "empty"),
        (
            "newer.ron",
            text.replacen("format_version: 3", "format_version: 7", 1),
            "newer",
        ),
        (
            "loop.ron",
            text.replacen("from: 0", "from: 3", 1),
            "not before it",
        ),
    ];
    for (name, bad, says) in cases {
        let file = dir.path().join(name);
        fs::write(&file, &bad).unwrap();
        let e = load_session(&file).unwrap_err().to_string();
        assert!(e.contains(says) && !e.contains('\n'), "{name}: {e}");
        assert_eq!(fs::read_to_string(&file).unwrap(), bad, "{name} is not changed");
    }
    let mut forged = session.clone();
    forged.nodes[2].fingerprint ^= 1;
    assert_eq!(forged.regrow(3).unwrap_err(), SessionError::Regrown(2));
}

/// Every setting a node carries is held to the range a genome file or the command line has,
/// and named, before anything is regrown: a session whose `max_steps` asked for minutes of
/// development is refused at once.
#[test]
fn each_setting_of_a_session_file_is_checked_on_load_and_named() {
    let dir = Scratch::new("session-settings");
    let (_, _, path) = saved_branched(&dir);
    let text = fs::read_to_string(&path).unwrap();
    let cases = [
        (
            "max_steps: 20",
            "max_steps: 999999",
            "node 0's settings: max_steps = 999999 is outside 1..=200",
        ),
        (
            "max_steps: 20",
            "max_steps: 201",
            "max_steps = 201 is outside 1..=200",
        ),
        (
            "max_stem_cells: 10",
            "max_stem_cells: 0",
            "max_stem_cells = 0 is outside 1..=200",
        ),
        (
            "rate: 0.1",
            "rate: 1.5",
            "settings.rate: mutation rate 1.5 is outside",
        ),
        (
            "min_blocks: 4",
            "min_blocks: 90000",
            "min_blocks = 90000 is outside 0..=80001",
        ),
        (
            "min_hinges: 1",
            "min_hinges: 90000",
            "min_hinges = 90000 is outside 0..=80001",
        ),
        (
            "min_moving_hinges: 1",
            "min_moving_hinges: 90000",
            "min_moving_hinges = 90000 is outside 0..=80001",
        ),
        (
            "controller: Oscillator",
            "controller: Square",
            "settings.controller",
        ),
    ];
    for (from, to, says) in cases {
        assert!(text.contains(from), "{from} is in the file");
        let file = dir.path().join("bad.ron");
        let bad = text.replacen(from, to, 1);
        fs::write(&file, &bad).unwrap();
        let e = load_session(&file).unwrap_err().to_string();
        assert!(e.contains(says) && !e.contains('\n'), "{to}: {e}");
        assert_eq!(
            fs::read_to_string(&file).unwrap(),
            bad,
            "{to}: the file is not changed"
        );
    }
    // A version-1 file (before the controller) reads as the oscillator with one moving hinge.
    let v1 = text
        .replacen("format_version: 3", "format_version: 1", 1)
        .replace("                    controller: Oscillator,\n", "")
        .replace("                        min_moving_hinges: 1,\n", "");
    assert!(!v1.contains("controller") && !v1.contains("min_moving_hinges"));
    let file = dir.path().join("v1.ron");
    fs::write(&file, &v1).unwrap();
    let session = load_session(&file).unwrap();
    assert!(
        session
            .nodes
            .iter()
            .all(|n| n.settings.controller == Controller::Oscillator)
    );
    assert_eq!(session.regrow(3).unwrap().settings.viability.min_moving_hinges, 1);
    assert_eq!(fs::read_to_string(&file).unwrap(), v1, "never rewritten");
}

#[test]
fn fifty_generations_make_a_small_file() {
    let dir = Scratch::new("session-size");
    let mut p = Population::random(Settings::default());
    let mut session = Session::start(&p);
    for g in 0..50 {
        evolve(&mut session, &mut p, g % 9);
    }
    let path = dir.path().join("s.ron");
    save_session(&path, &session).unwrap();
    let bytes = fs::metadata(&path).unwrap().len();
    eprintln!("a session of 51 generations: {bytes} bytes");
    assert!(bytes < 100_000, "{bytes}");
    assert_eq!(
        fingerprint(&load_session(&path).unwrap().regrow(50).unwrap()),
        fingerprint(&p)
    );
}

#[test]
fn evolving_a_robot_again_goes_back_to_the_generation_it_made() {
    let (mut session, _) = branched();
    assert_eq!(session.back(), Some(1));
    let mut at_1 = session.regrow(1).unwrap();
    evolve(&mut session, &mut at_1, 4);
    assert_eq!(session.nodes.len(), 5, "no node repeats another");
    assert_eq!(session.current, 2);
    assert_eq!(session.forward(), Some(3), "and its branch is still there");
}

#[test]
fn the_history_lists_a_branch_under_the_generation_it_leaves() {
    let (session, _) = branched();
    let depth = |node, depth| Row { node, depth };
    assert_eq!(
        rows(&session),
        [depth(0, 0), depth(1, 0), depth(2, 0), depth(3, 0), depth(4, 1)]
    );
    let text = watchmaker::view::history::row_text(&session, 1);
    assert!(
        text.starts_with("gen 1 · robot 5 of gen 0 · picked 3 ("),
        "{text}"
    );
    assert!(text.ends_with(" · 2 branches"), "{text}");
}

#[test]
fn the_load_list_shows_sessions_newest_first_and_a_bad_one_in_one_line() {
    let dir = Scratch::new("session-list");
    let (session, _) = branched();
    let folder = dir.path().join(watchmaker::files::saved_genomes::SESSIONS);
    fs::create_dir_all(&folder).unwrap();
    save_session(&folder.join("a.ron"), &session).unwrap();
    save_session(&folder.join("b.ron"), &session).unwrap();
    fs::write(folder.join("c.ron"), "(format_version: 1, session: (nodes: [").unwrap();
    let now = std::time::SystemTime::now();
    for (name, age_s) in [("a.ron", 0), ("b.ron", 20), ("c.ron", 10)] {
        let file = fs::File::options().write(true).open(folder.join(name)).unwrap();
        file.set_modified(now - std::time::Duration::from_secs(age_s))
            .unwrap();
    }
    let listed = watchmaker::files::saved_genomes::list_sessions(dir.path()).unwrap();
    let names: Vec<String> = listed.iter().map(|l| l.name()).collect();
    assert_eq!(names, ["a.ron", "c.ron", "b.ron"], "the last written first");
    assert_eq!(listed[0].summary(), "5 generations, 2 branches, at generation 2");
    let bad = listed[1].summary();
    assert!(bad.starts_with("unreadable: ") && !bad.contains('\n'), "{bad}");
}

#[test]
fn grown_generations_beyond_the_last_64_are_forgotten_and_regrown_on_demand() {
    let (session, bred) = branched();
    let mut grown = watchmaker::breeding::Grown::default();
    for node in 0..70 {
        grown.keep(100 + node, bred[0].clone());
    }
    assert!(grown.get(105).is_none() && grown.get(106).is_some() && grown.get(169).is_some());
    let regrown = session.regrow_from(3, &mut grown).unwrap();
    assert_eq!(fingerprint(&regrown), fingerprint(&bred[3]));
    assert!(
        grown.get(3).is_some() && grown.get(0).is_some(),
        "its path is kept"
    );
}

/// A lineage bred under Sensing is written at format_version 4 (older Watchmakers refuse it
/// in one line), reopens and regrows the same nine robots; a version-3 file naming Sensing
/// is refused.
#[test]
fn a_session_bred_under_sensing_saves_at_version_4_and_regrows_the_same_robots() {
    let dir = Scratch::new("session-sensing");
    let mut p = Population::random(Settings {
        controller: Controller::Sensing,
        ..Settings::default()
    });
    let mut session = Session::start(&p);
    evolve(&mut session, &mut p, 2);
    let path = dir.path().join("sensing.ron");
    save_session(&path, &session).unwrap();
    let text = fs::read_to_string(&path).unwrap();
    assert!(text.contains("format_version: 4") && text.contains("controller: Sensing"));
    let back = load_session(&path).unwrap();
    assert_eq!(back, session);
    let regrown = back.regrow(1).unwrap();
    assert_eq!(regrown.settings.controller, Controller::Sensing);
    for (a, b) in regrown.robots().iter().zip(p.robots()) {
        assert_eq!((&a.genome, &a.body_plan), (&b.genome, &b.body_plan));
    }
    let older = dir.path().join("older.ron");
    fs::write(&older, text.replacen("format_version: 4", "format_version: 3", 1)).unwrap();
    let refused = load_session(&older).unwrap_err().to_string();
    assert!(
        refused.contains("the sensing controller needs format_version 4"),
        "{refused}"
    );
    assert!(!refused.contains('\n'), "{refused}");
}

/// A line limit of 3 holds on seeds 1 to 20 (at most 3 of the nine are lines), is recorded in
/// the session and reopens the same nine; without a limit the draws are today's.
#[test]
fn at_most_three_lines_hold_on_twenty_seeds_and_a_session_keeps_the_limit() {
    use watchmaker::model::{GENERATION_SIZE, Shape, Viability};
    let limited = |seed| Settings {
        seed,
        viability: Viability {
            max_lines: 3,
            ..Viability::default()
        },
        ..Settings::default()
    };
    let lines = |p: &Population| {
        p.robots()
            .iter()
            .filter(|r| Shape::of(&r.body_plan) == Shape::Line)
            .count()
    };
    let mut limited_lines = 0;
    for seed in 1..=20 {
        let population = Population::random(limited(seed));
        assert!(
            lines(&population) <= 3,
            "seed {seed}: {} lines",
            lines(&population)
        );
        assert!(population.robots().iter().all(|r| r.viable), "seed {seed}");
        limited_lines += lines(&population);
        let unlimited = Population::random(Settings {
            seed,
            ..Settings::default()
        });
        assert_eq!(unlimited.settings.viability.max_lines, GENERATION_SIZE);
    }
    assert!(limited_lines > 0, "lines still come, up to the limit");
    let population = Population::random(limited(7));
    let session = Session::start(&population);
    let text = watchmaker::files::to_text(&session, watchmaker::files::Format::Ron);
    assert!(text.contains("max_lines: 3"), "the session records the limit");
    let back: Session = watchmaker::files::parse(&text, watchmaker::files::Format::Ron).unwrap();
    let regrown = back.regrow(0).unwrap();
    assert_eq!(regrown.robots(), population.robots());
    let plain = Session::start(&Population::random(Settings::default()));
    let text = watchmaker::files::to_text(&plain, watchmaker::files::Format::Ron);
    assert!(
        !text.contains("max_lines"),
        "no limit, no field: files stay as they were"
    );
}
