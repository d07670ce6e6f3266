//! The breeding session as a tree of generations: Back, Forward and branches on the model, and
//! session files that regrow every generation bit for bit or are refused in one line.

use crate::Scratch;
use std::fs;
use watchmaker::sim::population::{Population, Settings};
use watchmaker::sim::session::{Origin, Session, SessionError, fingerprint};
use watchmaker::storage::{load_session, save_session};

/// Evolves robot `robot` of the session's current generation, as the window does.
fn evolve(session: &mut Session, population: &mut Population, robot: usize) {
    population.evolve(robot).unwrap();
    let from = session.current;
    session.record(Origin::Evolved { from, robot }, population);
}

/// Three generations evolved from robot 5 each time, two steps back, then robot 3 of
/// generation 1: nodes 0 > 1 > 2 > 3 and 1 > 4. Returns every node's population.
fn branched() -> (Session, Vec<Population>) {
    let mut p = Population::random(Settings::default());
    let mut session = Session::start(&p);
    let mut bred = vec![];
    for _ in 0..3 {
        bred.push(Population::random(Settings::default()));
        evolve(&mut session, &mut p, 4);
    }
    assert_eq!((session.back(), session.back()), (Some(2), Some(1)));
    let mut at_1 = session.regrow(1).unwrap();
    evolve(&mut session, &mut at_1, 2);
    let populations = (0..session.nodes.len())
        .map(|n| session.regrow(n).unwrap())
        .collect();
    (session, populations)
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

#[test]
fn a_session_written_and_read_back_regrows_bit_identical_genomes() {
    let dir = Scratch::new("session-roundtrip");
    let (session, bred) = branched();
    let path = dir.path().join("s.ron");
    save_session(&path, &session).unwrap();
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
    let (session, _) = branched();
    let path = dir.path().join("s.ron");
    save_session(&path, &session).unwrap();
    let text = fs::read_to_string(&path).unwrap();
    let cases = [
        ("cut.ron", text[..text.len() / 2].to_string(), "truncated"),
        ("empty.ron", String::new(), "empty"),
        (
            "newer.ron",
            text.replacen("format_version: 1", "format_version: 7", 1),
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
