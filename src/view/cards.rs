//! What the robot cards measure and the order they are listed in: each robot's morphology
//! (`model::measures`), worked out once per generation, and the measure the list is sorted
//! by. The robots keep their numbers whatever the order.

use super::actions::{CardAction, UiAction};
use crate::model::measures::Morphology;
use crate::sim::SimSet;
use crate::sim::arena::Robot;
use crate::sim::measure::RobotMeasure;
use crate::sim::population::{GenerationStarted, Population};
use crate::sim::session::Session;
use bevy::prelude::*;
use std::collections::HashMap;

/// What the list can be sorted by: the robot's number, or any measure, largest first.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum SortBy {
    #[default]
    Number,
    Size,
    Symmetry,
    Regularity,
    Joints,
    Limbs,
    LimbLength,
    Branching,
    Coverage,
    Proportion,
    /// How far it has moved since t = 5 s (live).
    Displacement,
}

impl SortBy {
    pub const ALL: [SortBy; 11] = [
        SortBy::Number,
        SortBy::Size,
        SortBy::Symmetry,
        SortBy::Regularity,
        SortBy::Joints,
        SortBy::Limbs,
        SortBy::LimbLength,
        SortBy::Branching,
        SortBy::Coverage,
        SortBy::Proportion,
        SortBy::Displacement,
    ];

    pub fn label(self) -> &'static str {
        match self {
            SortBy::Number => "number",
            SortBy::Size => "size",
            SortBy::Symmetry => "symmetry",
            SortBy::Regularity => "regularity",
            SortBy::Joints => "joints",
            SortBy::Limbs => "limbs",
            SortBy::LimbLength => "limb length",
            SortBy::Branching => "branching",
            SortBy::Coverage => "coverage",
            SortBy::Proportion => "proportion",
            SortBy::Displacement => "displacement",
        }
    }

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

/// The current generation's morphologies by slot, and the list's order.
#[derive(Resource, Debug, Default)]
pub struct Cards {
    pub morphologies: Vec<Morphology>,
    pub sort_by: SortBy,
    /// Every generation shown in this window, by session node, for the lineage plot.
    pub by_node: HashMap<usize, Vec<Morphology>>,
}

impl Cards {
    /// Slots in listing order: by the measure, largest first, ties by number.
    pub fn order(&self, runs: &[Option<&RobotMeasure>]) -> Vec<usize> {
        let mut slots: Vec<usize> = (0..self.morphologies.len()).collect();
        let key = |s: usize| {
            self.sort_by
                .key(&self.morphologies[s], runs.get(s).copied().flatten())
        };
        slots.sort_by(|&a, &b| match (key(a), key(b)) {
            (Some(x), Some(y)) => y.total_cmp(&x).then(a.cmp(&b)),
            (Some(_), None) => std::cmp::Ordering::Less,
            (None, Some(_)) => std::cmp::Ordering::Greater,
            (None, None) => a.cmp(&b),
        });
        slots
    }
}

pub(super) fn plugin(app: &mut App) {
    app.init_resource::<Cards>()
        .add_systems(PreUpdate, measure_generation.after(SimSet::Breed))
        .add_systems(Update, sort_cards);
}

/// Each body is measured once, when its generation arrives.
fn measure_generation(
    mut started: MessageReader<GenerationStarted>,
    population: Res<Population>,
    session: Res<Session>,
    mut cards: ResMut<Cards>,
) {
    if started.read().count() == 0 {
        return;
    }
    let node = session.current;
    if let Some(known) = cards.by_node.get(&node) {
        cards.morphologies = known.clone();
        return;
    }
    cards.morphologies = population
        .robots()
        .iter()
        .map(|r| Morphology::of(&r.body_plan))
        .collect();
    let morphologies = cards.morphologies.clone();
    cards.by_node.insert(node, morphologies);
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
