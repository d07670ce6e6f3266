//! Generations in an app (SPEC 7): the population, its session and the generations kept
//! grown are resources, and they change only through [`Breed`] messages. The [`Breeder`]
//! carries each out on the plain data of `breeding` and announces the result as a
//! [`GenerationStarted`] message, which the arena, the clock, the measurements and the window
//! read in that order, or says why not with a [`BreedRefused`].

use super::SimSet;
use crate::breeding::PopulationError;
use crate::breeding::SessionError;
use crate::breeding::{Grown, LearnRecord, Origin, Outsider, Population, SearchRecord, Session, Settings};
use bevy::ecs::system::SystemParam;
use bevy::prelude::*;

/// The app's one population, session or cache of grown generations: breeding's plain data
/// held as a resource.
#[derive(Resource, Debug, Default, Clone, PartialEq, Deref, DerefMut)]
pub struct Current<T>(pub T);

/// A request to change the population. In an app, this is the only way to: calling the
/// population's methods directly would leave the old robots standing.
#[derive(Message, Clone, Debug, PartialEq)]
pub enum Breed {
    /// Generation 0 of a fresh lineage from this seed.
    NewRandom(u64),
    /// Nine viable mutants of robot `slot` (0-based).
    Mutants(usize),
    /// Genomes from outside (loaded files), each unchanged in its slot, and mutants of the
    /// first in the slots left.
    Adopt(Vec<Outsider>),
    /// An automated run's best, each unchanged in its slot, made from robot `robot`
    /// (0-based) when the run started from one.
    Searched {
        robot: Option<usize>,
        run: Box<SearchRecord>,
    },
    /// The same nine again, robot `robot` (0-based) driven by the gait a learning found.
    Learned {
        robot: usize,
        learning: Box<LearnRecord>,
    },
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
    Bred {
        parent: usize,
    },
    Adopted {
        source: String,
    },
    /// The best of an automated run ([`SearchRecord::summary`]).
    Searched {
        robot: Option<usize>,
        summary: String,
    },
    /// The same nine, robot `robot` driven by a learned gait ([`LearnRecord::summary`]).
    Learned {
        robot: usize,
        summary: String,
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
    // The app supplies its own population (and session); the default is generation 0 of seed 1.
    if !app.world().contains_resource::<Current<Population>>() {
        app.insert_resource(Current(Population::random(Settings::default())));
    }
    let population = app.world().resource::<Current<Population>>().0.clone();
    if !app.world().contains_resource::<Current<Session>>() {
        app.insert_resource(Current(Session::start(&population)));
    }
    let mut grown = Grown::default();
    grown.keep(app.world().resource::<Current<Session>>().current, population);
    app.insert_resource(Current(grown))
        .add_message::<Breed>()
        .add_message::<GenerationStarted>()
        .add_message::<BreedRefused>()
        .add_systems(Startup, announce_first)
        .add_systems(PreUpdate, breed.in_set(SimSet::Breed));
}

fn announce_first(population: Res<Current<Population>>, mut started: MessageWriter<GenerationStarted>) {
    started.write(GenerationStarted {
        generation: population.generation(),
        cause: Cause::First,
    });
}

/// What a request changes: the population and the session that records it.
#[derive(SystemParam)]
struct Bred<'w> {
    population: ResMut<'w, Current<Population>>,
    session: ResMut<'w, Current<Session>>,
    grown: ResMut<'w, Current<Grown>>,
}

/// Carries out every request of the frame, in order, announcing each result (or why not).
fn breed(
    mut requests: MessageReader<Breed>,
    mut b: Bred,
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
            Breed::Mutants(robot) => {
                self.population.breed(robot)?;
                (Origin::Bred { from, robot }, Cause::Bred { parent: robot })
            }
            Breed::Adopt(genomes) => {
                self.population.adopt_all(genomes.clone())?;
                let source = genomes[0].source.clone();
                (Origin::Loaded { from, genomes }, Cause::Adopted { source })
            }
            Breed::Searched { robot, run } => {
                self.population.adopt_search(robot, run.genomes.clone())?;
                let summary = run.summary();
                let origin = Origin::Searched {
                    from,
                    robot,
                    run: *run,
                };
                (origin, Cause::Searched { robot, summary })
            }
            Breed::Learned { robot, learning } => {
                self.population.learned(robot, learning.gait.clone())?;
                let summary = learning.summary();
                let origin = Origin::Learned {
                    from,
                    robot,
                    learning: *learning,
                };
                (origin, Cause::Learned { robot, summary })
            }
            Breed::Restart => return Ok(Cause::Restart),
            Breed::Back => {
                let node = self.session.back_node().ok_or(BreedRefused::NoBack)?;
                return self.revisit(node);
            }
            Breed::Forward => {
                let node = self.session.forward_node().ok_or(BreedRefused::NoForward)?;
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
