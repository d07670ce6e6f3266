//! `watchmaker session FILE`: a session's tree as the history window lists it, each node
//! numbered, the current one marked, automated runs with their plan and best fitness; and
//! `--export G.K`, robot K of generation G written as a genome file as the window's Save
//! writes it.

use super::args::{RobotAddress, SessionArgs};
use super::{CliError, note_written};
use crate::breeding::{LearnRecord, Origin, Session, row_text, rows};
use crate::files::{self, Format, SAVED_GENOMES_DIR, saved_genomes, to_text};
use crate::model::Task;
use serde::Serialize;
use std::io::Write;
use std::path::{Path, PathBuf};

/// The `session --json` document.
#[derive(Serialize)]
struct SessionDocument {
    file: PathBuf,
    current: usize,
    nodes: Vec<NodeDocument>,
}

#[derive(Serialize)]
struct NodeDocument {
    node: usize,
    generation: u32,
    /// The node it was made from.
    parent: Option<usize>,
    /// Branches deep in the tree.
    depth: usize,
    /// What its robots were dropped on and scored for.
    task: Task,
    /// The history window's line.
    text: String,
    /// The robot picked in it (from 1).
    picked: Option<usize>,
    sizes: Vec<usize>,
    run: Option<RunDocument>,
    /// A learning's generation: the robot (from 1), the plan, the gait and its distances.
    #[serde(skip_serializing_if = "Option::is_none")]
    learned: Option<LearnDocument>,
}

#[derive(Serialize)]
struct LearnDocument {
    robot: usize,
    #[serde(flatten)]
    record: LearnRecord,
}

/// An automated run recorded in a node.
#[derive(Serialize)]
struct RunDocument {
    fitness: &'static str,
    population: usize,
    generations: u32,
    seconds: f64,
    drops: u32,
    seed: u64,
    evaluations: u64,
    best: f64,
}

pub fn session(args: &SessionArgs, out: &mut impl Write) -> Result<(), CliError> {
    let session = files::load_session(&args.file)?;
    if let Some(address) = args.export {
        let dir = args
            .out
            .clone()
            .unwrap_or_else(|| PathBuf::from(SAVED_GENOMES_DIR));
        let asked = export(&session, address, args.node, &dir)?;
        note_written(&asked.0, &asked.1);
        return Ok(());
    }
    let document = SessionDocument {
        file: args.file.clone(),
        current: session.current,
        nodes: rows(&session)
            .into_iter()
            .map(|row| node_document(&session, row.node, row.depth))
            .collect(),
    };
    if args.json {
        out.write_all(to_text(&document, Format::Json).as_bytes())?;
        return Ok(());
    }
    for node in &document.nodes {
        let mark = if node.node == session.current { '>' } else { ' ' };
        let indent = "  ".repeat(node.depth);
        writeln!(out, "{mark}{:>4}  {indent}{}", node.node, node.text)?;
    }
    Ok(())
}

fn node_document(session: &Session, node: usize, depth: usize) -> NodeDocument {
    let n = &session.nodes[node];
    let run = match &n.origin {
        Origin::Searched { run, .. } => Some(RunDocument {
            fitness: run.plan.fitness.name(),
            population: run.plan.population,
            generations: run.plan.generations,
            seconds: run.plan.seconds,
            drops: run.plan.drops_run(),
            seed: run.seed,
            evaluations: run.curve.last().map_or(0, |p| p.evaluations),
            best: run.best(),
        }),
        Origin::Random | Origin::Bred { .. } | Origin::Loaded { .. } | Origin::Learned { .. } => None,
    };
    let learned = match &n.origin {
        Origin::Learned { robot, learning, .. } => Some(LearnDocument {
            robot: robot + 1,
            record: learning.clone(),
        }),
        Origin::Random | Origin::Bred { .. } | Origin::Loaded { .. } | Origin::Searched { .. } => None,
    };
    NodeDocument {
        node,
        generation: n.generation,
        parent: n.parent(),
        depth,
        task: n.settings.task,
        text: row_text(session, node),
        picked: n.picked.map(|k| k + 1),
        sizes: n.sizes.clone(),
        run,
        learned,
    }
}

/// Robot `address` regrown and written into `dir`; the name asked for and the one written.
fn export(
    session: &Session,
    address: RobotAddress,
    node: Option<usize>,
    dir: &Path,
) -> Result<(PathBuf, PathBuf), CliError> {
    let node = node_of(session, address.generation, node)?;
    let population = session.regrow(node)?;
    let slot = address.slot();
    let asked = dir.join(saved_genomes::robot_file_name(address.generation, slot));
    let written = saved_genomes::save_robot(dir, &population, slot)?;
    Ok((asked, written))
}

/// The node of generation `generation`: the one given, or the only one.
pub(super) fn node_of(session: &Session, generation: u32, node: Option<usize>) -> Result<usize, CliError> {
    let of_generation: Vec<usize> = (0..session.nodes.len())
        .filter(|&n| session.nodes[n].generation == generation)
        .collect();
    match (node, of_generation.as_slice()) {
        (Some(n), nodes) if nodes.contains(&n) => Ok(n),
        (Some(n), _) => Err(CliError::NoSuchGeneration(format!(
            "node {n} is not a node of generation {generation}"
        ))),
        (None, [one]) => Ok(*one),
        (None, []) => Err(CliError::NoSuchGeneration(format!(
            "the session has no generation {generation}"
        ))),
        (None, many) => Err(CliError::NoSuchGeneration(format!(
            "generation {generation} is in {} branches (nodes {}): choose one with --node",
            many.len(),
            many.iter()
                .map(ToString::to_string)
                .collect::<Vec<_>>()
                .join(", ")
        ))),
    }
}
