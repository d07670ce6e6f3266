//! The population (SPEC 7): the nine robots of the current generation, the settings that
//! made them and the lineage so far, as plain data. In an app it changes only through the
//! sim's `Breed` messages (`sim::breed`), so every change is announced.

use crate::model::{
    self, Compared, Controller, DevParams, Difference, DirectGenome, Encoding, GENERATION_SIZE, Gait,
    Genotype, GrnGenome, Individual, MutationRate, Nursery, Task, Viability,
};
use serde::{Deserialize, Serialize};

/// What the next generation is made with; the window's settings panel edits these.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Settings {
    pub rate: MutationRate,
    pub params: DevParams,
    pub viability: Viability,
    /// Generation 0 is drawn from this; generation g > 0 from a seed derived from it and g.
    pub seed: u64,
    /// What drives the hinges of the generation's robots (SPEC 9); files without one mean the
    /// paper's oscillator.
    #[serde(default)]
    pub controller: Controller,
    /// What a random generation is drawn as (SPEC 11); files without one mean the GRN.
    #[serde(default, skip_serializing_if = "Encoding::is_grn")]
    pub encoding: Encoding,
    /// What the generation's robots are dropped on and scored for (SPEC 13); files without
    /// one mean flat ground.
    #[serde(default, skip_serializing_if = "Task::is_flat")]
    pub task: Task,
}

/// A setting out of its range, as a file or the command line would be refused.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum SettingsError {
    #[error(transparent)]
    Params(#[from] crate::model::ParamsError),
    #[error(transparent)]
    Viability(#[from] crate::model::ViabilityError),
}

impl Settings {
    /// The first setting but the seed that differs from `other`'s, as the command line names
    /// it: what a run's folder tells a run of other arguments.
    pub fn first_difference(&self, other: &Settings) -> Option<&'static str> {
        let (s, t) = (self, other);
        [
            (s.rate != t.rate, "rate"),
            (s.params != t.params, "development parameters"),
            (s.viability != t.viability, "viability"),
            (s.controller != t.controller, "controller"),
            (s.encoding != t.encoding, "encoding"),
            (s.task != t.task, "task"),
        ]
        .into_iter()
        .find_map(|(differs, name)| differs.then_some(name))
    }

    /// The ranges a genome file and the command line hold them to (the rate and the
    /// controller are checked as they are read).
    pub fn validate(&self) -> Result<(), SettingsError> {
        self.params.validate()?;
        self.viability.validate()?;
        Ok(())
    }

    /// How the generation's robots are grown, driven and judged.
    pub fn nursery(&self) -> Nursery {
        Nursery {
            params: self.params,
            viability: self.viability,
            controller: self.controller,
            encoding: self.encoding,
        }
    }
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            rate: MutationRate::default(),
            params: DevParams::default(),
            viability: Viability::default(),
            seed: 1,
            controller: Controller::Oscillator,
            encoding: Encoding::Grn,
            task: Task::Flat,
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
    #[serde(skip_serializing_if = "model::is_zero")]
    pub outsiders: usize,
    pub settings: Settings,
}

/// A genome from outside the lineage (a loaded file): the file's name, the genome, the
/// development parameters it grows with, the controller it ran with and the task it was
/// bred on.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "OutsiderRepr", into = "OutsiderRepr")]
pub struct Outsider {
    pub source: String,
    pub genome: Genotype,
    pub params: DevParams,
    pub controller: Controller,
    pub task: Task,
    /// A gait learned for its body (SPEC 14), which drives it in its slot.
    pub gait: Option<Gait>,
}

/// An outsider on disk: a GRN genome under `genome` as before SPEC 11, a direct one under
/// `direct`.
#[derive(Serialize, Deserialize)]
struct OutsiderRepr {
    source: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    genome: Option<GrnGenome>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    direct: Option<DirectGenome>,
    params: DevParams,
    #[serde(default)]
    controller: Controller,
    #[serde(default, skip_serializing_if = "Task::is_flat")]
    task: Task,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    gait: Option<Gait>,
}

#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("outsider {0:?} must hold exactly one of genome and direct")]
pub struct OutsiderError(String);

impl TryFrom<OutsiderRepr> for Outsider {
    type Error = OutsiderError;
    fn try_from(r: OutsiderRepr) -> Result<Self, OutsiderError> {
        let genome = match (r.genome, r.direct) {
            (Some(g), None) => Genotype::Grn(g),
            (None, Some(d)) => Genotype::Direct(d),
            _ => return Err(OutsiderError(r.source)),
        };
        Ok(Outsider {
            source: r.source,
            genome,
            params: r.params,
            controller: r.controller,
            task: r.task,
            gait: r.gait,
        })
    }
}

impl From<Outsider> for OutsiderRepr {
    fn from(o: Outsider) -> Self {
        let (genome, direct) = match o.genome {
            Genotype::Grn(g) => (Some(g), None),
            Genotype::Direct(d) => (None, Some(d)),
        };
        OutsiderRepr {
            source: o.source,
            genome,
            direct,
            params: o.params,
            controller: o.controller,
            task: o.task,
            gait: o.gait,
        }
    }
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
/// `sim::breed::Breed` instead, so that the change is announced and the arena respawns.
#[derive(Clone, Debug)]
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
        // An evolved generation's parent ran the generation before's controller; an adopted
        // one's parent is the outsider, whose controller the generation took.
        let before = match record.parent {
            Some(_) => self
                .lineage
                .iter()
                .rev()
                .nth(1)
                .map_or(record.settings.controller, |r| r.settings.controller),
            None => record.settings.controller,
        };
        let (parent_genome, child_genome) = (parent.genome.genotype(), child.genome.genotype());
        let difference = Difference::of(
            Compared {
                name: parent_name,
                genome: &parent_genome,
                plan: &parent.body_plan,
            },
            Compared {
                name: format!("generation {} robot {}", self.generation, slot + 1),
                genome: &child_genome,
                plan: &child.body_plan,
            },
        );
        Some(difference.with_controllers(before, record.settings.controller))
    }

    /// A fresh lineage: generation 0 of nine random genomes from `seed`.
    pub fn new_random(&mut self, seed: u64) {
        self.settings.seed = seed;
        let s = self.settings;
        self.robots = model::random_generation(seed, s.nursery());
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

    /// The next generation: nine viable mutants of robot `slot` (0-based), bred from it.
    pub fn breed(&mut self, slot: usize) -> Result<(), PopulationError> {
        let parent = self
            .robots
            .get(slot)
            .ok_or(PopulationError::NoSuchRobot(slot))?
            .clone();
        let generation = self.generation + 1;
        let seed = generation_seed(self.settings.seed, generation);
        let s = self.settings;
        self.robots = model::offspring(&parent, s.rate, seed, s.nursery());
        self.parent = Some(parent);
        self.push_generation(seed, Some(slot), None);
        Ok(())
    }

    /// A new generation around a genome from outside (a loaded file, named by `source`),
    /// grown with the parameters it came with: slot 0 is `genome` unchanged, slots 1..9 are
    /// viable mutants of it.
    pub fn adopt(&mut self, genome: Genotype, params: DevParams, source: impl Into<String>) {
        let outsider = Outsider {
            source: source.into(),
            genome,
            params,
            controller: self.settings.controller,
            task: self.settings.task,
            gait: None,
        };
        self.adopt_outsider(outsider);
    }

    /// A new generation around one genome from outside, with its own parameters and
    /// controller (as [`Population::adopt_all`] makes it; one always fits).
    pub fn adopt_outsider(&mut self, outsider: Outsider) {
        self.adopt_around(outsider, Vec::new());
    }

    /// A new generation around genomes from outside, each unchanged in its slot and grown
    /// with its own parameters; the slots left are viable mutants of the first, grown with
    /// its parameters. The generation runs the first one's controller and task (a lineage
    /// has one of each).
    pub fn adopt_all(&mut self, outsiders: Vec<Outsider>) -> Result<(), PopulationError> {
        if outsiders.len() > GENERATION_SIZE {
            return Err(PopulationError::TooManyToAdopt(outsiders.len()));
        }
        let mut outsiders = outsiders.into_iter();
        let first = outsiders.next().ok_or(PopulationError::NothingToAdopt)?;
        self.adopt_around(first, outsiders.collect());
        Ok(())
    }

    /// [`Population::adopt_all`] of `first` and `others`, at most nine in all.
    fn adopt_around(&mut self, first: Outsider, others: Vec<Outsider>) {
        self.settings.params = first.params;
        self.settings.controller = first.genome.controller(first.controller);
        self.settings.encoding = first.genome.encoding();
        self.settings.task = first.task;
        let generation = self.generation + 1;
        let seed = generation_seed(self.settings.seed, generation);
        let s = self.settings;
        let mut robots: Vec<Individual> = std::iter::once(&first)
            .chain(&others)
            .map(|o| Individual::grow(o.genome.clone(), o.params).with_gait(o.gait.clone()))
            .collect();
        // Slot 0 is the parent itself, so a mutant repeating it is "same body as its parent".
        let mut taken = model::Taken::with_parent(&robots[0].body_plan);
        for robot in &robots {
            taken.push(&robot.body_plan);
        }
        let n = robots.len();
        robots.extend(model::mutants(
            &first.genome,
            (s.rate, seed),
            s.nursery(),
            &mut taken,
            n,
        ));
        self.parent = robots.first().cloned();
        self.robots = robots;
        self.push_generation(seed, None, Some(first.source));
        self.lineage.last_mut().expect("just pushed").outsiders = n;
    }

    /// A new generation of an automated run's best (each unchanged in its slot, as
    /// [`Population::adopt_all`] makes it). A run started from robot `robot` of this
    /// generation is its parent: every robot's difference is then what changed from it.
    pub fn adopt_search(&mut self, robot: Option<usize>, best: Vec<Outsider>) -> Result<(), PopulationError> {
        let parent = match robot {
            Some(slot) => Some(
                self.robots
                    .get(slot)
                    .ok_or(PopulationError::NoSuchRobot(slot))?
                    .clone(),
            ),
            None => None,
        };
        let from = self.generation;
        self.adopt_all(best)?;
        let record = self.lineage.last_mut().expect("just pushed");
        record.source = Some("automated run".into());
        if let (Some(parent), Some(slot)) = (parent, robot) {
            self.parent = Some(parent);
            record.parent = Some(RobotRef {
                generation: from,
                slot,
            });
            record.outsiders = 0;
        }
        Ok(())
    }

    /// A new generation of the same nine, robot `slot` (0-based) now driven by `gait`: a
    /// learning's result. Its mutants go back to the lineage's controller.
    pub fn learned(&mut self, slot: usize, gait: Gait) -> Result<(), PopulationError> {
        let robot = self
            .robots
            .get_mut(slot)
            .ok_or(PopulationError::NoSuchRobot(slot))?;
        robot.gait = Some(gait);
        let seed = self.current().seed;
        self.parent = None;
        self.push_generation(seed, Some(slot), Some("learned gait".into()));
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
