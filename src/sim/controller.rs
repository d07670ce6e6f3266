//! The controllers (SPEC 9): every jointed hinge of a robot gets its lineage's drive as a
//! component (the GRN's own state with it), made from the robot's genome and hinge births as
//! the robot is dropped. The stepper asks each actuated hinge's drive for the target of every
//! step it takes.

use super::SimSet;
use super::arena::{Hinge, Robot};
use super::breed::Current;
use crate::breeding::Population;
use crate::model::{HingeDrive, TickRecord, Wiring};
use bevy::prelude::*;
use std::collections::BTreeMap;

/// A hinge's controller and its state, and the target it set last (for the plots).
#[derive(Component, Debug)]
pub struct HingeControl {
    pub drive: HingeDrive,
    pub target_rad: f32,
}

impl HingeControl {
    /// The target for physics step `step` (steps never go back).
    pub fn target(&mut self, step: u64) -> f32 {
        self.target_rad = self.drive.target(step) as f32;
        self.target_rad
    }
}

/// Asked for on a robot (`control --sim`): every tick of its jointed actuated hinges as they
/// ran, by hinge number, and the wiring their senses are reported with; where its centre of
/// mass and the push arena's ball were before each tick.
#[derive(Component, Clone, Debug, Default)]
pub struct TickLog {
    pub wiring: Wiring,
    pub hinges: BTreeMap<usize, Vec<TickRecord>>,
    pub centre_of_mass: Vec<Vec3>,
    pub ball: Vec<Vec3>,
}

pub(super) fn plugin(app: &mut App) {
    app.add_systems(PreUpdate, attach.after(SimSet::Spawn).before(SimSet::Reset));
}

/// Each new hinge's drive, by the controller of the generation it belongs to.
fn attach(
    hinges: Query<(Entity, &Hinge, &bevy_rapier3d::prelude::RapierContextEntityLink), Added<Hinge>>,
    robots: Query<&Robot>,
    population: Res<Current<Population>>,
    mut commands: Commands,
) {
    let controller = population.current().settings.controller;
    let mut drives = std::collections::HashMap::new();
    for (entity, hinge, link) in &hinges {
        let Ok(robot) = robots.get(link.0) else { continue };
        let Some(individual) = population.robots().get(robot.slot) else {
            continue;
        };
        let all = drives
            .entry(robot.slot)
            .or_insert_with(|| individual.drives(controller));
        // A body built by hand, not grown from its genome, has hinges without births: they
        // keep the paper's oscillator.
        let drive = all
            .get(hinge.hinge)
            .cloned()
            .unwrap_or(HingeDrive::Oscillator { hinge: hinge.hinge });
        commands.entity(entity).insert(HingeControl {
            drive,
            target_rad: 0.0,
        });
    }
}
