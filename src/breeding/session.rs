//! A breeding session: every generation made so far, as a tree. A node says how it was made
//! (random from a seed, evolved from a robot of its parent node, a loaded genome, or the
//! best of an automated run, stored whole), the settings it was made with and which robot
//! was picked in it; evolving from an older node starts a branch and keeps the old one.
//! Generations are not stored but regrown from the root: the model is deterministic, and a
//! fingerprint of each node's nine genomes proves the regrown ones bit-identical. The sim
//! keeps the app's session and records every generation its `Breeder` makes.

use super::learning::LearnRecord;
use super::population::{Outsider, Population, Settings, SettingsError};
use super::search::{PlanError, SearchRecord};
use crate::model::{Controller, GENERATION_SIZE, Task};
use serde::{Deserialize, Serialize};
use std::collections::{HashMap, VecDeque};

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Origin {
    /// Generation 0 of a lineage from `Settings::seed`.
    Random,
    /// Mutants of robot `robot` (0-based) of node `from`, bred by a pick (named `Evolved` in
    /// session files, as they have always been written).
    #[serde(rename = "Evolved")]
    Bred { from: usize, robot: usize },
    /// Genomes from outside (the first one's mutants in the slots left), on top of node
    /// `from`.
    Loaded { from: usize, genomes: Vec<Outsider> },
    /// An automated run's best nine distinct bodies, on top of node `from`; `robot` is the
    /// one it started from (none for a run from random genomes or a file).
    Searched {
        from: usize,
        robot: Option<usize>,
        run: SearchRecord,
    },
    /// Node `from`'s nine again, robot `robot` (0-based) driven by the gait learned for it.
    Learned {
        from: usize,
        robot: usize,
        learning: LearnRecord,
    },
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Node {
    pub origin: Origin,
    /// Its generation number, as the population counts it (0 for a random one).
    pub generation: u32,
    pub settings: Settings,
    /// Blocks of each of its nine robots, so the history shows sizes without regrowing.
    pub sizes: Vec<usize>,
    /// The robot picked in this generation to make its latest child, if any.
    pub picked: Option<usize>,
    /// The child Forward goes to: the one made or visited last.
    pub forward: Option<usize>,
    /// [`fingerprint`] of its nine genomes.
    pub fingerprint: u64,
}

impl Origin {
    /// The node it was made from; none for a root.
    pub fn made_from(&self) -> Option<usize> {
        match self {
            Origin::Random => None,
            Origin::Bred { from, .. }
            | Origin::Loaded { from, .. }
            | Origin::Searched { from, .. }
            | Origin::Learned { from, .. } => Some(*from),
        }
    }

    /// The genomes from outside it holds: a load's files, a run's best bodies.
    pub fn outsiders(&self) -> &[Outsider] {
        match self {
            Origin::Loaded { genomes, .. } => genomes,
            Origin::Searched { run, .. } => &run.genomes,
            Origin::Random | Origin::Bred { .. } | Origin::Learned { .. } => &[],
        }
    }
}

impl Node {
    /// The node this one was made from; none for a root.
    pub fn parent(&self) -> Option<usize> {
        self.origin.made_from()
    }
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Session {
    /// Every generation, each after the node it was made from.
    pub nodes: Vec<Node>,
    /// The generation on show.
    pub current: usize,
}

#[derive(Debug, Clone, thiserror::Error, PartialEq, Eq)]
pub enum SessionError {
    #[error("the session has no generations")]
    Empty,
    #[error("generation node {node} comes from node {from}, which is not before it")]
    BadParent { node: usize, from: usize },
    #[error("the current generation {0} is not in the session")]
    BadCurrent(usize),
    #[error("generation node {0} picks or evolves a robot that does not exist")]
    NoSuchRobot(usize),
    #[error("generation node {0} goes forward to a node that is not one of its later ones")]
    BadForward(usize),
    #[error("generation node {0} loads no genome, or more than a generation holds")]
    BadLoad(usize),
    #[error("node {0} regrew other genomes than were bred (made by another version of Watchmaker?)")]
    Regrown(usize),
    #[error("generation node {node}'s settings: {source}")]
    Settings { node: usize, source: SettingsError },
    #[error("generation node {node}'s automated run: {source}")]
    Plan { node: usize, source: PlanError },
    #[error("generation node {node} loads a genome whose {source}")]
    LoadedParams {
        node: usize,
        source: crate::model::ParamsError,
    },
}

/// One number for a generation's genomes, in slot order.
pub fn fingerprint(population: &Population) -> u64 {
    population
        .robots()
        .iter()
        .fold(0, |h, r| h.rotate_left(7) ^ r.genome.fingerprint())
}

impl Session {
    /// A session whose first generation is `population` (a random one).
    pub fn start(population: &Population) -> Session {
        Session {
            nodes: vec![Node::of(Origin::Random, population)],
            current: 0,
        }
    }

    /// Records `population`, just made as `origin` says, as a child of the node it came from
    /// (a random one is a new root); it becomes the current one, and its id is returned.
    /// Making the same generation again (the same robot evolved with the same settings)
    /// goes back to the node already there instead of repeating it.
    pub fn record(&mut self, origin: Origin, population: &Population) -> usize {
        let node = Node::of(origin, population);
        let id = self
            .nodes
            .iter()
            .position(|n| n.origin == node.origin && n.fingerprint == node.fingerprint)
            .unwrap_or_else(|| {
                self.nodes.push(node.clone());
                self.nodes.len() - 1
            });
        match node.origin {
            Origin::Bred { from, robot }
            | Origin::Searched {
                from,
                robot: Some(robot),
                ..
            }
            | Origin::Learned { from, robot, .. } => self.nodes[from].picked = Some(robot),
            _ => {}
        }
        self.visit(id);
        id
    }

    /// Makes `node` the current one, and every node on its way from the root go forward
    /// towards it.
    pub fn visit(&mut self, node: usize) {
        let path = self.path(node);
        for pair in path.windows(2) {
            self.nodes[pair[0]].forward = Some(pair[1]);
        }
        self.current = node;
    }

    /// The robot picked in the current generation (0-based).
    pub fn pick(&mut self, robot: usize) {
        self.nodes[self.current].picked = Some(robot);
    }

    /// The generation Back goes to: the one the current one was made from.
    pub fn back_node(&self) -> Option<usize> {
        self.nodes[self.current].parent()
    }

    /// The generation Forward goes to: down the branch, to the child made or visited last.
    pub fn forward_node(&self) -> Option<usize> {
        self.nodes[self.current].forward
    }

    /// Back up the branch; none at a root.
    pub fn back(&mut self) -> Option<usize> {
        let node = self.back_node()?;
        self.visit(node);
        Some(node)
    }

    /// Down the branch again; none at its end.
    pub fn forward(&mut self) -> Option<usize> {
        let node = self.forward_node()?;
        self.visit(node);
        Some(node)
    }

    /// How many branches the tree has: its generations nothing was made from yet.
    pub fn branch_tips(&self) -> usize {
        let parents: std::collections::HashSet<usize> = self.nodes.iter().filter_map(Node::parent).collect();
        self.nodes.len() - parents.len()
    }

    /// The nodes made from `node`, oldest first.
    pub fn children(&self, node: usize) -> impl Iterator<Item = usize> + '_ {
        (node + 1..self.nodes.len()).filter(move |&n| self.nodes[n].parent() == Some(node))
    }

    /// The nodes from the root down to `node`.
    pub fn path(&self, node: usize) -> Vec<usize> {
        let mut path = vec![node];
        while let Some(parent) = self.nodes[*path.last().expect("never empty")].parent() {
            path.push(parent);
        }
        path.reverse();
        path
    }

    /// Every controller the session names: its generations' and its outsiders'.
    pub fn controllers(&self) -> impl Iterator<Item = Controller> + '_ {
        self.nodes.iter().flat_map(|node| {
            let outsiders = node.origin.outsiders().iter();
            std::iter::once(node.settings.controller).chain(outsiders.map(|o| o.controller))
        })
    }

    /// The task of every generation and of every genome it adopted.
    pub fn tasks(&self) -> impl Iterator<Item = Task> + '_ {
        self.nodes.iter().flat_map(|node| {
            let outsiders = node.origin.outsiders().iter();
            std::iter::once(node.settings.task).chain(outsiders.map(|o| o.task))
        })
    }

    /// Whether it holds a learned gait: a learning's generation, or a genome that carries one.
    pub fn has_gait(&self) -> bool {
        self.nodes.iter().any(|node| {
            matches!(node.origin, Origin::Learned { .. })
                || node.origin.outsiders().iter().any(|o| o.gait.is_some())
        })
    }

    /// Every node's parent comes before it, and `current` and every pick exist.
    pub fn check(&self) -> Result<(), SessionError> {
        if self.nodes.is_empty() {
            return Err(SessionError::Empty);
        }
        if self.current >= self.nodes.len() {
            return Err(SessionError::BadCurrent(self.current));
        }
        for (id, node) in self.nodes.iter().enumerate() {
            node.settings
                .validate()
                .map_err(|source| SessionError::Settings { node: id, source })?;
            if let Some(from) = node.parent().filter(|&from| from >= id) {
                return Err(SessionError::BadParent { node: id, from });
            }
            let evolved = match node.origin {
                Origin::Bred { robot, .. } | Origin::Learned { robot, .. } => Some(robot),
                Origin::Searched { robot, .. } => robot,
                Origin::Random | Origin::Loaded { .. } => None,
            };
            if node
                .picked
                .into_iter()
                .chain(evolved)
                .any(|r| r >= GENERATION_SIZE)
            {
                return Err(SessionError::NoSuchRobot(id));
            }
            if node.forward.is_some_and(|f| f <= id || f >= self.nodes.len()) {
                return Err(SessionError::BadForward(id));
            }
            let adopted = match &node.origin {
                Origin::Loaded { genomes, .. } => Some(genomes),
                Origin::Searched { run, .. } => {
                    run.plan
                        .validate()
                        .map_err(|source| SessionError::Plan { node: id, source })?;
                    Some(&run.genomes)
                }
                _ => None,
            };
            if let Some(genomes) = adopted {
                if !(1..=GENERATION_SIZE).contains(&genomes.len()) {
                    return Err(SessionError::BadLoad(id));
                }
                for outsider in genomes {
                    outsider
                        .params
                        .validate()
                        .map_err(|source| SessionError::LoadedParams { node: id, source })?;
                }
            }
        }
        Ok(())
    }

    /// Grows generation `node` again from its root, checking every node on the way.
    pub fn regrow(&self, node: usize) -> Result<Population, SessionError> {
        self.regrow_from(node, &mut Grown::default())
    }

    /// As [`Session::regrow`], starting from the nearest generation on the way already in
    /// `grown` and keeping there every generation it grows.
    pub fn regrow_from(&self, node: usize, grown: &mut Grown) -> Result<Population, SessionError> {
        self.check()?;
        if node >= self.nodes.len() {
            return Err(SessionError::BadCurrent(node));
        }
        let path = self.path(node);
        let start = path.iter().rposition(|&id| grown.get(id).is_some());
        let mut population = start.and_then(|i| grown.get(path[i]).cloned());
        for &id in &path[start.map_or(0, |i| i + 1)..] {
            let n = &self.nodes[id];
            let p = match (&n.origin, population.take()) {
                (Origin::Random, _) => Population::random(n.settings),
                (Origin::Bred { robot, .. }, Some(mut p)) => {
                    p.settings = n.settings;
                    p.breed(*robot).map_err(|_| SessionError::NoSuchRobot(id))?;
                    p
                }
                (Origin::Loaded { genomes, .. }, Some(mut p)) => {
                    p.settings = n.settings;
                    p.adopt_all(genomes.clone())
                        .map_err(|_| SessionError::NoSuchRobot(id))?;
                    p
                }
                (Origin::Searched { robot, run, .. }, Some(mut p)) => {
                    p.settings = n.settings;
                    p.adopt_search(*robot, run.genomes.clone())
                        .map_err(|_| SessionError::NoSuchRobot(id))?;
                    p
                }
                (Origin::Learned { robot, learning, .. }, Some(mut p)) => {
                    p.settings = n.settings;
                    p.learned(*robot, learning.gait.clone())
                        .map_err(|_| SessionError::NoSuchRobot(id))?;
                    p
                }
                (_, None) => return Err(SessionError::BadParent { node: id, from: id }),
            };
            if fingerprint(&p) != n.fingerprint {
                return Err(SessionError::Regrown(id));
            }
            grown.keep(id, p.clone());
            population = Some(p);
        }
        population.ok_or(SessionError::Empty)
    }
}

impl Node {
    fn of(origin: Origin, population: &Population) -> Node {
        Node {
            origin,
            generation: population.generation(),
            settings: population.current().settings,
            sizes: population
                .robots()
                .iter()
                .map(|r| r.body_plan.blocks.len())
                .collect(),
            picked: None,
            forward: None,
            fingerprint: fingerprint(population),
        }
    }
}

/// The generations of the app's session grown last, by node: going back to one is then
/// instant. Not saved; a reopened session regrows what it visits.
#[derive(Debug, Default)]
pub struct Grown {
    populations: HashMap<usize, Population>,
    /// Oldest first, so the oldest is forgotten first.
    order: VecDeque<usize>,
}

/// Generations kept grown (each holds nine genomes of 7744 checkpoints, about 0.6 MB).
const GROWN_KEPT: usize = 64;

impl Grown {
    pub fn get(&self, node: usize) -> Option<&Population> {
        self.populations.get(&node)
    }

    /// Keeps `population` as node `node`, forgetting the oldest beyond [`GROWN_KEPT`].
    pub fn keep(&mut self, node: usize, population: Population) {
        if self.populations.insert(node, population).is_none() {
            self.order.push_back(node);
        }
        while self.order.len() > GROWN_KEPT {
            if let Some(old) = self.order.pop_front() {
                self.populations.remove(&old);
            }
        }
    }
}
