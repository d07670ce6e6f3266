//! Every hinge's target at every 20 Hz tick from t = 5 s, worked out from the genome alone (no
//! physics): what `control` prints and what an export gives a builder to program.

use crate::model::{self, BodyPlan, Controller, Developed, TICK_HZ};
use serde::Serialize;

/// The `control --json` document.
#[derive(Serialize)]
pub struct ControlDocument {
    pub controller: Controller,
    pub tick_hz: u64,
    pub start_s: f64,
    pub hinges: Vec<HingeTargets>,
}

#[derive(Serialize)]
pub struct HingeTargets {
    /// Birth order.
    pub hinge: usize,
    /// Its block in the body plan.
    pub block: usize,
    /// The stem cell that made it (none for a direct genome's servo).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stem: Option<u32>,
    pub actuated: bool,
    pub moving: bool,
    pub targets_rad: Vec<f64>,
}

impl ControlDocument {
    /// Every hinge of `growth`'s body at every tick of `seconds` from t = 5 s.
    pub fn of(controller: Controller, grown: &Developed, plan: &BodyPlan, seconds: f64) -> Self {
        let controller = grown.controller(controller);
        let drives = || grown.drives(controller, plan);
        let targets = model::tick_targets(drives(), seconds);
        let moving = model::moving(drives());
        let motors = plan.motors_per_hinge();
        let hinges = plan
            .hinges()
            .into_iter()
            .zip(targets)
            .enumerate()
            .map(|(hinge, (block, targets_rad))| HingeTargets {
                hinge,
                block,
                stem: grown.growth().map(|g| g.births[hinge].stem),
                actuated: motors[hinge] > 0,
                moving: motors[hinge] > 0 && moving[hinge],
                targets_rad,
            })
            .collect();
        ControlDocument {
            controller,
            tick_hz: TICK_HZ,
            start_s: model::SETTLE_S,
            hinges,
        }
    }
}
