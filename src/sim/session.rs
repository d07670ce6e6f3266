//! A breeding session (issue 10's model, no Bevy types in its data): every generation made
//! so far, as a tree. A node says how it was made (random from a seed, evolved from a robot
//! of its parent node, or a loaded genome), the settings it was made with and which robot
//! was picked in it; evolving from an older node starts a branch and keeps the old one.
//! Generations are not stored but regrown from the root: the model is deterministic, and a
//! fingerprint of each node's nine genomes proves the regrown ones bit-identical.

use super::population::{Population, Settings};
use crate::model::viability::GENERATION_SIZE;
use crate::model::{DevParams, Genome};
use serde::{Deserialize, Serialize};

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Origin {
    /// Generation 0 of a lineage from `Settings::seed`.
    Random,
    /// Mutants of robot `robot` (0-based) of node `from`.
    Evolved { from: usize, robot: usize },
    /// A genome from outside and eight of its mutants, on top of node `from`.
    Loaded {
        from: usize,
        source: String,
        genome: Genome,
        params: DevParams,
    },
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Node {
    pub origin: Origin,
    pub settings: Settings,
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
            Origin::Evolved { from, .. } | Origin::Loaded { from, .. } => Some(*from),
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
    #[error("node {0} regrew other genomes than were bred (made by another version of Watchmaker?)")]
    Regrown(usize),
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
            nodes: vec![Node {
                origin: Origin::Random,
                settings: population.current().settings,
                picked: None,
                forward: None,
                fingerprint: fingerprint(population),
            }],
            current: 0,
        }
    }

    /// Records `population`, just made from the current generation as `origin` says, as a
    /// child of the node it came from; it becomes the current one.
    pub fn record(&mut self, origin: Origin, population: &Population) {
        let id = self.nodes.len();
        if let Some(from) = origin.made_from() {
            let parent = &mut self.nodes[from];
            parent.forward = Some(id);
            if let Origin::Evolved { robot, .. } = origin {
                parent.picked = Some(robot);
            }
        }
        self.nodes.push(Node {
            origin,
            settings: population.current().settings,
            picked: None,
            forward: None,
            fingerprint: fingerprint(population),
        });
        self.current = id;
    }

    /// The robot picked in the current generation (0-based).
    pub fn pick(&mut self, robot: usize) {
        self.nodes[self.current].picked = Some(robot);
    }

    /// Back up the branch: the generation the current one was made from.
    pub fn back(&mut self) -> Option<usize> {
        let parent = self.nodes[self.current].parent()?;
        self.nodes[parent].forward = Some(self.current);
        self.current = parent;
        Some(parent)
    }

    /// Down the branch again, to the child made or visited last.
    pub fn forward(&mut self) -> Option<usize> {
        let child = self.nodes[self.current].forward?;
        self.current = child;
        Some(child)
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

    /// Every node's parent comes before it, and `current` and every pick exist.
    pub fn check(&self) -> Result<(), SessionError> {
        if self.nodes.is_empty() {
            return Err(SessionError::Empty);
        }
        if self.current >= self.nodes.len() {
            return Err(SessionError::BadCurrent(self.current));
        }
        for (id, node) in self.nodes.iter().enumerate() {
            if let Some(from) = node.parent().filter(|&from| from >= id) {
                return Err(SessionError::BadParent { node: id, from });
            }
            let evolved = match node.origin {
                Origin::Evolved { robot, .. } => Some(robot),
                _ => None,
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
        }
        Ok(())
    }

    /// Grows generation `node` again from its root, checking every node on the way.
    pub fn regrow(&self, node: usize) -> Result<Population, SessionError> {
        self.check()?;
        let mut population: Option<Population> = None;
        for id in self.path(node) {
            let n = &self.nodes[id];
            let p = match (&n.origin, population.take()) {
                (Origin::Random, _) => Population::random(n.settings),
                (Origin::Evolved { robot, .. }, Some(mut p)) => {
                    p.settings = n.settings;
                    p.evolve(*robot).map_err(|_| SessionError::NoSuchRobot(id))?;
                    p
                }
                (
                    Origin::Loaded {
                        source,
                        genome,
                        params,
                        ..
                    },
                    Some(mut p),
                ) => {
                    p.settings = n.settings;
                    p.adopt(genome.clone(), *params, source.clone());
                    p
                }
                (_, None) => return Err(SessionError::BadParent { node: id, from: id }),
            };
            if fingerprint(&p) != n.fingerprint {
                return Err(SessionError::Regrown(id));
            }
            population = Some(p);
        }
        population.ok_or(SessionError::Empty)
    }
}
