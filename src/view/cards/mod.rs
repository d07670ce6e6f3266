//! The robot cards: one record per robot of the current generation, worked out once per
//! generation (its morphology, what mutated from its parent), with what the person and the
//! run add to it (the export tick, the displacement trace), and the measure the list is
//! sorted by. The robots keep their numbers whatever the order. The cards themselves are
//! drawn by `panel.rs`.

mod panel;

pub use panel::{CardsView, robot_cards};

use crate::breeding::{Origin, Population, Session};
use crate::model::{Controller, Difference, Encoding, Morphology};
use crate::sim::arena::Robot;
use crate::sim::breed::{Current, GenerationStarted};
use crate::sim::monitor::RobotMeasure;
use crate::view::actions::{CardAction, SortBy, UiAction};
use crate::view::{ActionSet, CarryOutOrder};
use bevy::prelude::*;
use std::collections::{BTreeMap, HashMap};

impl SortBy {
    /// The value sorted on (None sorts last): the body's, or what the run measured.
    fn key(self, m: &Morphology, run: Option<&RobotMeasure>) -> Option<f64> {
        Some(match self {
            SortBy::Number => return None,
            SortBy::Size => m.size as f64,
            SortBy::Symmetry => m.symmetry,
            SortBy::Regularity => m.regularity,
            SortBy::Joints => m.joints as f64,
            SortBy::Limbs => m.limbs as f64,
            SortBy::LimbLength => m.limb_length,
            SortBy::Branching => m.branching,
            SortBy::Coverage => m.coverage,
            SortBy::Proportion => m.proportion,
            SortBy::Displacement => f64::from(run?.displacement_m),
        })
    }
}

/// What mutated in a robot from its parent: a line, and the lines `watchmaker diff` prints.
#[derive(Clone, Debug)]
pub struct Mutation {
    pub summary: String,
    pub detail: Vec<String>,
}

impl Mutation {
    fn of(difference: &Difference) -> Mutation {
        Mutation {
            summary: format!("mutated: {}", difference.summary()),
            detail: difference.details(),
        }
    }
}

/// One robot's card.
#[derive(Clone, Debug)]
pub struct RobotCard {
    pub morphology: Morphology,
    /// None for a random generation and for a genome loaded unchanged.
    pub mutation: Option<Mutation>,
    /// Its "export" box; cleared with every new generation.
    pub export: bool,
    /// (seconds, metres) of its displacement since the drop, for the plots.
    pub trace: Vec<[f64; 2]>,
    /// What drives its hinges, and how many of its actuated hinges move under it.
    pub controller: Controller,
    /// Its kind of genome.
    pub encoding: Encoding,
    pub moving_hinges: usize,
    /// Each actuated hinge's (seconds, radians) of target and of measured angle, by hinge
    /// number, for the plots.
    pub hinges: BTreeMap<usize, HingeTrace>,
    /// "learned gait: 0.42 -> 1.31 m" for a robot driven by a gait learned for it.
    pub gait: Option<String>,
}

#[derive(Clone, Debug, Default)]
pub struct HingeTrace {
    pub targets: Vec<[f64; 2]>,
    pub angles: Vec<[f64; 2]>,
    /// What a sensing hinge read at its ticks (model §12); empty under the other controllers.
    pub senses: SenseTraces,
}

/// A sensing hinge's three body senses over time, (seconds, value in [0, 1]) each.
#[derive(Clone, Debug, Default)]
pub struct SenseTraces {
    pub angle: Vec<[f64; 2]>,
    pub touch: Vec<[f64; 2]>,
    pub neighbours: Vec<[f64; 2]>,
}

/// The current generation's cards by robot (0-based slot), and the list's order.
#[derive(Resource, Debug, Default)]
pub struct Cards {
    pub robots: BTreeMap<usize, RobotCard>,
    pub sort_by: SortBy,
    /// Every generation shown in this window, by session node, for the lineage plot.
    pub by_node: HashMap<usize, Vec<Morphology>>,
}

impl Cards {
    /// Slots in listing order: by the measure, largest first, ties by number.
    pub fn order(&self, runs: &[Option<&RobotMeasure>]) -> Vec<usize> {
        let mut slots: Vec<usize> = self.robots.keys().copied().collect();
        let key = |s: usize| {
            self.sort_by
                .key(&self.robots[&s].morphology, runs.get(s).copied().flatten())
        };
        slots.sort_by(|&a, &b| match (key(a), key(b)) {
            (Some(x), Some(y)) => y.total_cmp(&x).then(a.cmp(&b)),
            (Some(_), None) => std::cmp::Ordering::Less,
            (None, Some(_)) => std::cmp::Ordering::Greater,
            (None, None) => a.cmp(&b),
        });
        slots
    }

    /// The robots ticked for export, by number.
    pub fn ticked(&self) -> Vec<usize> {
        self.robots
            .iter()
            .filter(|(_, c)| c.export)
            .map(|(&s, _)| s)
            .collect()
    }
}

pub(in crate::view) fn plugin(app: &mut App) {
    app.init_resource::<Cards>().add_systems(
        Update,
        (sort_cards, deal_cards)
            .chain()
            .in_set(ActionSet::CarryOut)
            .in_set(CarryOutOrder::Cards),
    );
}

/// Each new generation gets its cards, its bodies measured once; a restart keeps them.
fn deal_cards(
    mut started: MessageReader<GenerationStarted>,
    population: Res<Current<Population>>,
    session: Res<Current<Session>>,
    mut cards: ResMut<Cards>,
) {
    if !started.read().any(GenerationStarted::is_new) {
        return;
    }
    let node = session.current;
    let morphologies = cards.by_node.get(&node).cloned().unwrap_or_else(|| {
        let measured: Vec<Morphology> = population
            .robots()
            .iter()
            .map(|r| Morphology::of(&r.body_plan))
            .collect();
        measured
    });
    cards.by_node.insert(node, morphologies.clone());
    cards.robots = morphologies
        .into_iter()
        .enumerate()
        .map(|(slot, morphology)| {
            let mutation = population.difference(slot).as_ref().map(Mutation::of);
            let robot = &population.robots()[slot];
            let controller = robot.genome.controller(population.current().settings.controller);
            let card = RobotCard {
                morphology,
                mutation,
                export: false,
                trace: Vec::new(),
                controller,
                encoding: robot.genome.encoding(),
                moving_hinges: robot.moving_hinges(controller),
                hinges: BTreeMap::new(),
                gait: gait_line(&session, slot, robot),
            };
            (slot, card)
        })
        .collect();
}

/// What a card says of a robot's learned gait: before and after when its generation is the
/// learning's, else its period.
fn gait_line(session: &Session, slot: usize, robot: &crate::model::Individual) -> Option<String> {
    let gait = robot.gait.as_ref()?;
    Some(match &session.nodes[session.current].origin {
        Origin::Learned { robot, learning, .. } if *robot == slot => format!(
            "learned gait: {:.2} -> {:.2} m (period {:.1} s)",
            learning.before_m, learning.after_m, gait.period_s
        ),
        _ => format!("learned gait (period {:.1} s)", gait.period_s),
    })
}

fn sort_cards(mut actions: MessageReader<UiAction>, mut cards: ResMut<Cards>) {
    for action in actions.read().filter_map(UiAction::cards) {
        match *action {
            CardAction::SortBy(by) => cards.sort_by = by,
        }
    }
}

/// The run measures of the spawned robots by slot.
pub fn runs_by_slot<'a>(
    slots: usize,
    robots: impl Iterator<Item = (&'a Robot, &'a RobotMeasure)>,
) -> Vec<Option<&'a RobotMeasure>> {
    let mut runs = vec![None; slots];
    for (r, m) in robots {
        if let Some(run) = runs.get_mut(r.slot) {
            *run = Some(m);
        }
    }
    runs
}
