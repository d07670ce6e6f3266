//! The population (SPEC 7) as a resource: the nine robots of the current generation, the
//! settings that made them and the lineage so far. It changes only through [`Breed`]
//! messages, and each change is announced as a [`GenerationStarted`] message, which the
//! arena, the clock, the measurements and the window read in that order.

use super::SimSet;
use super::session::{Grown, Origin, Session, SessionError};
use crate::model::diff::Difference;
use crate::model::viability::{self, GENERATION_SIZE, Individual};
use crate::model::{DevParams, Genome, MutationRate, Viability};
use bevy::ecs::system::SystemParam;
use bevy::prelude::*;
use serde::{Deserialize, Serialize};

/// What the next generation is made with; the window's settings panel edits these.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Settings {
    pub rate: MutationRate,
    pub params: DevParams,
    pub viability: Viability,
    /// Generation 0 is drawn from this; generation g > 0 from a seed derived from it and g.
    pub seed: u64,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            rate: MutationRate::default(),
            params: DevParams::default(),
            viability: Viability::default(),
            seed: 1,
        }
    }
}

/// Robot `slot` (0-based) of generation `generation`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct RobotRef {
    pub generation: u32,
    pub slot: usize,
}

/// How one generation was made, enough to make it again.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct GenerationRecord {
    pub generation: u32,
    pub seed: u64,
    /// None for a random generation (or a hand-made one).
    pub parent: Option<RobotRef>,
    /// Where an adopted generation's parent came from (a loaded file's name).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub source: Option<String>,
    /// How many of its first robots are genomes from outside, unchanged (0 unless adopted).
    #[serde(skip_serializing_if = "is_zero")]
    pub outsiders: usize,
    pub settings: Settings,
}

fn is_zero(n: &usize) -> bool {
    *n == 0
}

/// A genome from outside the lineage (a loaded file): the file's name, the genome and the
/// development parameters it grows with.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Outsider {
    pub source: String,
    pub genome: Genome,
    pub params: DevParams,
}

impl GenerationRecord {
    /// Its parent as files and diffs name it: "generation 0 robot 5", or the loaded file.
    pub fn parent_name(&self) -> Option<String> {
        match (&self.parent, &self.source) {
            (Some(p), _) => Some(format!("generation {} robot {}", p.generation, p.slot + 1)),
            (None, source) => source.clone(),
        }
    }
}

/// The data of the current generation. Its methods change only the data: in an app, send a
/// [`Breed`] instead, so that the change is announced and the arena respawns.
#[derive(Resource, Clone, Debug)]
pub struct Population {
    generation: u32,
    robots: Vec<Individual>,
    /// One record per generation so far, the current one last.
    lineage: Vec<GenerationRecord>,
    /// The robot the current generation's mutants come from (none for a random one).
    parent: Option<Individual>,
    pub settings: Settings,
}

impl Population {
    /// Generation 0 of `settings.seed`.
    pub fn random(settings: Settings) -> Self {
        let mut population = Population::from_individuals(settings, Vec::new());
        population.new_random(settings.seed);
        population
    }

    /// A generation made by hand (tests, or robots built outside the watchmaker loop); up to
    /// nine robots.
    pub fn from_individuals(settings: Settings, robots: Vec<Individual>) -> Self {
        assert!(
            robots.len() <= GENERATION_SIZE,
            "at most {GENERATION_SIZE} robots"
        );
        Population {
            generation: 0,
            lineage: vec![GenerationRecord {
                generation: 0,
                seed: settings.seed,
                parent: None,
                source: None,
                outsiders: 0,
                settings,
            }],
            robots,
            parent: None,
            settings,
        }
    }

    pub fn generation(&self) -> u32 {
        self.generation
    }

    pub fn robots(&self) -> &[Individual] {
        &self.robots
    }

    pub fn lineage(&self) -> &[GenerationRecord] {
        &self.lineage
    }

    pub fn current(&self) -> &GenerationRecord {
        self.lineage.last().expect("a population always has a generation")
    }

    /// What changed from the parent to robot `slot`; None for a random generation and for
    /// an adopted genome itself (the first slots of a loaded generation).
    pub fn difference(&self, slot: usize) -> Option<Difference> {
        let (parent, child) = (self.parent.as_ref()?, self.robots.get(slot)?);
        // An adopted generation's first slots are genomes from outside, not mutants.
        let record = self.current();
        let parent_name = record.parent_name().filter(|_| slot >= record.outsiders)?;
        Some(Difference::of(
            (parent_name, &parent.genome, &parent.body_plan),
            (
                format!("generation {} robot {}", self.generation, slot + 1),
                &child.genome,
                &child.body_plan,
            ),
        ))
    }

    /// A fresh lineage: generation 0 of nine random genomes from `seed`.
    pub fn new_random(&mut self, seed: u64) {
        self.settings.seed = seed;
        let s = self.settings;
        self.robots = viability::random_generation(seed, s.params, s.viability);
        self.generation = 0;
        self.parent = None;
        self.lineage = vec![GenerationRecord {
            generation: 0,
            seed,
            parent: None,
            source: None,
            outsiders: 0,
            settings: s,
        }];
    }

    /// The next generation: nine viable mutants of robot `slot` (0-based).
    pub fn evolve(&mut self, slot: usize) -> Result<(), PopulationError> {
        let parent = self
            .robots
            .get(slot)
            .ok_or(PopulationError::NoSuchRobot(slot))?
            .clone();
        let generation = self.generation + 1;
        let seed = generation_seed(self.settings.seed, generation);
        let s = self.settings;
        self.robots = viability::offspring(
            (&parent.genome, &parent.body_plan),
            s.rate,
            seed,
            s.params,
            s.viability,
        );
        self.parent = Some(parent);
        self.push_generation(seed, Some(slot), None);
        Ok(())
    }

    /// A new generation around a genome from outside (a loaded file, named by `source`),
    /// grown with the parameters it came with: slot 0 is `genome` unchanged, slots 1..9 are
    /// viable mutants of it.
    pub fn adopt(&mut self, genome: Genome, params: DevParams, source: impl Into<String>) {
        let outsider = Outsider {
            source: source.into(),
            genome,
            params,
        };
        self.adopt_all(vec![outsider])
            .expect("one genome always fits a generation");
    }

    /// A new generation around genomes from outside, each unchanged in its slot and grown
    /// with its own parameters; the slots left are viable mutants of the first, grown with
    /// its parameters.
    pub fn adopt_all(&mut self, outsiders: Vec<Outsider>) -> Result<(), PopulationError> {
        let Some(first) = outsiders.first().cloned() else {
            return Err(PopulationError::NothingToAdopt);
        };
        if outsiders.len() > GENERATION_SIZE {
            return Err(PopulationError::TooManyToAdopt(outsiders.len()));
        }
        self.settings.params = first.params;
        let generation = self.generation + 1;
        let seed = generation_seed(self.settings.seed, generation);
        let s = self.settings;
        let mut robots: Vec<Individual> = outsiders
            .iter()
            .map(|o| Individual::grow(o.genome.clone(), o.params))
            .collect();
        // Slot 0 is the parent itself, so a mutant repeating it is "same body as its parent".
        let mut taken = viability::Taken::with_parent(&robots[0].body_plan);
        for robot in &robots {
            taken.push(&robot.body_plan);
        }
        let n = robots.len();
        robots.extend(viability::mutants(
            &first.genome,
            (s.rate, seed),
            s.params,
            s.viability,
            &mut taken,
            n,
        ));
        self.parent = robots.first().cloned();
        self.robots = robots;
        self.push_generation(seed, None, Some(first.source));
        self.lineage.last_mut().expect("just pushed").outsiders = n;
        Ok(())
    }

    fn push_generation(&mut self, seed: u64, parent_slot: Option<usize>, source: Option<String>) {
        let parent = parent_slot.map(|slot| RobotRef {
            generation: self.generation,
            slot,
        });
        self.generation += 1;
        self.lineage.push(GenerationRecord {
            generation: self.generation,
            seed,
            parent,
            source,
            outsiders: 0,
            settings: self.settings,
        });
    }
}

#[derive(Debug, Clone, thiserror::Error, PartialEq, Eq)]
pub enum PopulationError {
    #[error("there is no robot {} in this generation (robots are 1..=9)", .0 + 1)]
    NoSuchRobot(usize),
    #[error("no genome to adopt")]
    NothingToAdopt,
    #[error("{0} genomes do not fit one generation of {GENERATION_SIZE}")]
    TooManyToAdopt(usize),
}

/// The seed of generation `generation` of a lineage started from `seed` (SplitMix64 of both,
/// so neighbouring generations get unrelated streams).
pub fn generation_seed(seed: u64, generation: u32) -> u64 {
    let mut z = seed ^ u64::from(generation).wrapping_mul(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// A request to change the population. In an app, this is the only way to: calling the
/// population's methods directly would leave the old robots standing.
#[derive(Message, Clone, Debug, PartialEq)]
pub enum Breed {
    /// Generation 0 of a fresh lineage from this seed.
    NewRandom(u64),
    /// Nine viable mutants of robot `slot` (0-based).
    Evolve(usize),
    /// Genomes from outside (loaded files), each unchanged in its slot, and mutants of the
    /// first in the slots left.
    Adopt(Vec<Outsider>),
    /// Drop the same robots again.
    Restart,
    /// The generation the current one was made from (the session's Back).
    Back,
    /// Down the branch again (the session's Forward).
    Forward,
    /// Generation node `node` of the session, shown again.
    Revisit(usize),
    /// Another session (a reopened file) replaces this one, at its current generation.
    Resume(Box<Session>),
}

/// A generation has been made (or dropped again): the robots in the arena are about to be
/// these. Sent once for the generation the app starts with, then once per carried-out
/// [`Breed`].
#[derive(Message, Clone, Debug, PartialEq)]
pub struct GenerationStarted {
    pub generation: u32,
    pub cause: Cause,
}

#[derive(Clone, Debug, PartialEq)]
pub enum Cause {
    /// The generation the app was started with.
    First,
    Random {
        seed: u64,
    },
    /// Mutants of robot `parent` (0-based) of the previous generation.
    Evolved {
        parent: usize,
    },
    Adopted {
        source: String,
    },
    /// The same robots, dropped again.
    Restart,
    /// An earlier generation of the session, shown again (Back, Forward or the history).
    Revisited {
        node: usize,
    },
    /// A reopened session, at the generation it was left at.
    Resumed {
        node: usize,
    },
}

impl GenerationStarted {
    /// False for a restart: the robots are the ones already there.
    pub fn is_new(&self) -> bool {
        self.cause != Cause::Restart
    }
}

/// A [`Breed`] request that could not be carried out; nothing changed.
#[derive(Message, Clone, Debug, PartialEq, thiserror::Error)]
pub enum BreedRefused {
    #[error("{0}")]
    Population(#[from] PopulationError),
    #[error("Back: this is the first generation of its lineage")]
    NoBack,
    #[error("Forward: no generation was made from this one yet")]
    NoForward,
    #[error("the session cannot be regrown: {0}")]
    Session(#[from] SessionError),
}

pub(super) fn plugin(app: &mut App) {
    // The app supplies its own Population; this default is generation 0 of seed 1.
    if !app.world().contains_resource::<Population>() {
        app.insert_resource(Population::random(Settings::default()));
    }
    app.add_message::<Breed>()
        .add_message::<GenerationStarted>()
        .add_message::<BreedRefused>()
        .add_systems(Startup, announce_first)
        .add_systems(PreUpdate, breed.in_set(SimSet::Breed));
}

fn announce_first(population: Res<Population>, mut started: MessageWriter<GenerationStarted>) {
    started.write(GenerationStarted {
        generation: population.generation(),
        cause: Cause::First,
    });
}

/// What a request changes: the population and the session that records it.
#[derive(SystemParam)]
struct Breeding<'w> {
    population: ResMut<'w, Population>,
    session: ResMut<'w, Session>,
    grown: ResMut<'w, Grown>,
}

/// Carries out every request of the frame, in order, announcing each result (or why not).
fn breed(
    mut requests: MessageReader<Breed>,
    mut b: Breeding,
    mut started: MessageWriter<GenerationStarted>,
    mut refused: MessageWriter<BreedRefused>,
) {
    for request in requests.read() {
        let mut breeder = Breeder {
            population: &mut b.population,
            session: &mut b.session,
            grown: &mut b.grown,
        };
        match breeder.carry_out(request.clone()) {
            Ok(cause) => {
                started.write(GenerationStarted {
                    generation: b.population.generation(),
                    cause,
                });
            }
            Err(e) => {
                warn!("{e}");
                refused.write(e);
            }
        }
    }
}

/// A [`Breed`] request carried out on plain data: what the sim's `breed` system does, and
/// what a caller without an app (the window's start-up) can do the same way.
pub struct Breeder<'a> {
    pub population: &'a mut Population,
    pub session: &'a mut Session,
    pub grown: &'a mut Grown,
}

impl Breeder<'_> {
    /// Changes the population as asked and records it in the session; on an error nothing
    /// has changed.
    pub fn carry_out(&mut self, request: Breed) -> Result<Cause, BreedRefused> {
        let from = self.session.current;
        let (origin, cause) = match request {
            Breed::NewRandom(seed) => {
                self.population.new_random(seed);
                (Origin::Random, Cause::Random { seed })
            }
            Breed::Evolve(robot) => {
                self.population.evolve(robot)?;
                (Origin::Evolved { from, robot }, Cause::Evolved { parent: robot })
            }
            Breed::Adopt(genomes) => {
                self.population.adopt_all(genomes.clone())?;
                let source = genomes[0].source.clone();
                (Origin::Loaded { from, genomes }, Cause::Adopted { source })
            }
            Breed::Restart => return Ok(Cause::Restart),
            Breed::Back => {
                let node = self.session.before().ok_or(BreedRefused::NoBack)?;
                return self.revisit(node);
            }
            Breed::Forward => {
                let node = self.session.after().ok_or(BreedRefused::NoForward)?;
                return self.revisit(node);
            }
            Breed::Revisit(node) => return self.revisit(node),
            Breed::Resume(session) => return self.resume(*session),
        };
        let node = self.session.record(origin, self.population);
        self.grown.keep(node, self.population.clone());
        Ok(cause)
    }

    fn revisit(&mut self, node: usize) -> Result<Cause, BreedRefused> {
        *self.population = self.session.regrow_from(node, self.grown)?;
        self.session.visit(node);
        Ok(Cause::Revisited { node })
    }

    fn resume(&mut self, session: Session) -> Result<Cause, BreedRefused> {
        let mut grown = Grown::default();
        let node = session.current;
        *self.population = session.regrow_from(node, &mut grown)?;
        *self.session = session;
        *self.grown = grown;
        Ok(Cause::Resumed { node })
    }
}
