//! Growth replay (`Mode::Replay`): the selected robot's organism at step k, rebuilt from its
//! growth log and stood on its pad. This file owns the mode: entering it (the live robots
//! hidden, their clock paused), its controls and playback, and leaving it with both put back
//! as they were. What it looks like is in `cells.rs` (the scene) and `panel.rs`.

mod cells;
mod panel;

use crate::breeding::Population;
use crate::model::{ActionTable, BLOCK_EDGE_M, BodyPlan, Cell, Developed, Organism, Voxel};
use crate::sim::arena::{Pads, Segment};
use crate::sim::assembly::grid_offset_m;
use crate::sim::breed::Current;
use crate::sim::clock::SimClock;
use crate::view::ActionSet;
use crate::view::actions::{ReplayControl, Status, UiAction};
use crate::view::input::Aim;
use crate::view::{Mode, Selection};
use bevy::ecs::system::SystemParam;
use bevy::prelude::*;
use bevy_panorbit_camera::PanOrbitCamera;
use std::ops::RangeInclusive;

const REPLAY_YAW_RAD: f32 = 0.6;
const REPLAY_PITCH_RAD: f32 = 0.5;
const EDGE_M: f32 = BLOCK_EDGE_M as f32;
/// Default playback speed, development steps per second.
pub const DEFAULT_STEPS_PER_S: f32 = 2.0;
pub const STEPS_PER_S_RANGE: RangeInclusive<f32> = 0.25..=20.0;

/// The replay of robot `slot`'s growth.
#[derive(Resource, Debug)]
pub struct Replay {
    pub slot: usize,
    growth: Developed,
    /// What `growth` grew; a direct genome's replay lays its blocks.
    plan: BodyPlan,
    pub table: ActionTable,
    /// Shown: the organism after `step` development steps (row `step` of the table).
    pub step: usize,
    pub playing: bool,
    pub steps_per_s: f32,
    since_step_s: f32,
    /// World position of the zygote's cell.
    origin: Vec3,
    /// The step whose cells are in the scene, and its organism.
    pub(super) shown: Option<(usize, Organism)>,
}

impl Replay {
    /// The replay of robot `slot`'s growth, its grown organism (`plan`) standing on `pad`.
    pub fn new(slot: usize, growth: Developed, plan: &BodyPlan, pad: Vec3, step: Option<usize>) -> Replay {
        let (lo, hi) = plan.bounding_box();
        // Stand the grown organism on its pad; every earlier step fits inside its box.
        let centre = grid_offset_m(lo).midpoint(grid_offset_m(hi));
        let origin = Vec3::new(pad.x - centre.x, (0.5 - lo.y as f32) * EDGE_M, pad.z - centre.z);
        let last = growth.steps();
        Replay {
            slot,
            table: growth.action_table(),
            growth,
            plan: plan.clone(),
            step: step.map_or(0, |s| s.min(last)),
            // Opened at a chosen step it waits there; opened from the panel it plays.
            playing: step.is_none(),
            steps_per_s: DEFAULT_STEPS_PER_S,
            since_step_s: 0.0,
            origin,
            shown: None,
        }
    }

    /// The action table's column names.
    pub fn table_header(&self) -> Vec<String> {
        self.growth
            .table_header(self.table.rows.first().map_or(0, Vec::len))
    }

    /// What the scene's colours and marks mean.
    pub fn legend(&self) -> &'static str {
        match self.growth {
            Developed::Grn { .. } => {
                "green: stem cells, arrow: division plan d, tick: u · grey noop, orange hinge, blue motor"
            }
            Developed::Direct { .. } => {
                "one module a step, in node order · grey cube; a servo is its orange hinge and blue motor"
            }
        }
    }

    /// The last step: the grown organism.
    pub fn last_step(&self) -> usize {
        self.growth.steps()
    }

    pub fn set_step(&mut self, step: usize) {
        self.step = step.min(self.last_step());
    }

    /// The organism at the step to show, when that is not the one on show.
    pub(super) fn organism_to_show(&self) -> Option<Organism> {
        if self.shown.as_ref().is_some_and(|(step, _)| *step == self.step) {
            return None;
        }
        self.growth.organism_at(&self.plan, self.step).ok()
    }

    /// Where the stem cells are, for their labels: world position and "s<id>".
    pub fn stem_labels(&self) -> Vec<(Vec3, String)> {
        self.living_stems()
            .map(|(stem, cell)| (self.world(cell.pos) + Vec3::Y * 0.6 * EDGE_M, format!("s{stem}")))
            .collect()
    }

    /// The stem cells of the organism on show.
    pub(super) fn living_stems(&self) -> impl Iterator<Item = (u32, Cell)> {
        self.shown
            .iter()
            .flat_map(|(_, organism)| organism.living_stems())
    }

    pub(super) fn world(&self, v: Voxel) -> Vec3 {
        self.origin + grid_offset_m(v)
    }

    fn control(&mut self, control: ReplayControl) {
        let step = self.step;
        match control {
            ReplayControl::First => self.set_step(0),
            ReplayControl::Last => self.set_step(self.last_step()),
            ReplayControl::Back => self.seek(step.saturating_sub(1)),
            ReplayControl::Forward => self.seek(step + 1),
            ReplayControl::Seek(to) => self.seek(to),
            ReplayControl::TogglePlay => self.toggle_play(),
            ReplayControl::SetRate(rate) if rate.is_finite() => {
                self.steps_per_s = rate.clamp(*STEPS_PER_S_RANGE.start(), *STEPS_PER_S_RANGE.end());
            }
            // Leaving is the mode's business (`control` below).
            ReplayControl::SetRate(_) | ReplayControl::Leave => {}
        }
    }

    /// A step chosen by hand stops the playback there.
    fn seek(&mut self, step: usize) {
        self.playing = false;
        self.set_step(step);
    }

    /// Play, or pause; playing from the last step starts again from the zygote.
    fn toggle_play(&mut self) {
        self.playing = !self.playing;
        if self.playing && self.step == self.last_step() {
            self.step = 0;
        }
        self.since_step_s = 0.0;
    }
}

/// The step a replay opens at, when the command line asked for one.
#[derive(Resource, Debug, Default)]
pub struct ReplayStart(pub Option<usize>);

/// How the live view was when the replay opened.
#[derive(Resource, Debug)]
struct LiveView {
    paused: bool,
    camera: Option<Aim>,
}

/// What the replay looks like, in the window only: its panel and its cells in the scene.
pub(in crate::view) fn window_plugin(app: &mut App) {
    app.add_plugins((panel::plugin, cells::plugin));
}

pub(in crate::view) fn plugin(app: &mut App) {
    app.init_resource::<ReplayStart>()
        .add_systems(OnEnter(Mode::Replay), enter)
        .add_systems(OnExit(Mode::Replay), leave)
        .add_systems(
            Update,
            open.run_if(in_state(Mode::Live)).in_set(ActionSet::CarryOut),
        )
        .add_systems(
            Update,
            (control, play)
                .chain()
                .run_if(in_state(Mode::Replay).and_then(resource_exists::<Replay>))
                .in_set(ActionSet::CarryOut),
        );
}

fn open(
    mut actions: MessageReader<UiAction>,
    selection: Res<Selection>,
    mut status: ResMut<Status>,
    mut next: ResMut<NextState<Mode>>,
) {
    for action in actions.read() {
        let UiAction::EnterReplay = action else {
            continue;
        };
        match selection.selected {
            None => status.fail("Replay: select a robot first"),
            Some(_) => next.set(Mode::Replay),
        }
    }
}

fn control(
    mut actions: MessageReader<UiAction>,
    mut replay: ResMut<Replay>,
    mut next: ResMut<NextState<Mode>>,
) {
    for control in actions.read().filter_map(UiAction::replay) {
        match control {
            ReplayControl::Leave => next.set(Mode::Live),
            _ => replay.control(*control),
        }
    }
}

/// The live scene as the replay takes it over and gives it back.
#[derive(SystemParam)]
struct LiveScene<'w, 's> {
    clock: ResMut<'w, SimClock>,
    segments: Query<'w, 's, &'static mut Visibility, With<Segment>>,
    cameras: Query<'w, 's, &'static mut PanOrbitCamera>,
}

impl LiveScene<'_, '_> {
    fn show_robots(&mut self, shown: bool) {
        let visibility = if shown {
            Visibility::Inherited
        } else {
            Visibility::Hidden
        };
        for mut v in &mut self.segments {
            *v = visibility;
        }
    }
}

fn enter(
    mut commands: Commands,
    selection: Res<Selection>,
    population: Res<Current<Population>>,
    arena: Res<Pads>,
    mut start: ResMut<ReplayStart>,
    mut live: LiveScene,
    mut next: ResMut<NextState<Mode>>,
) {
    let Some((slot, robot)) = selection
        .selected
        .and_then(|slot| population.robots().get(slot).map(|r| (slot, r)))
    else {
        next.set(Mode::Live);
        return;
    };
    let pad = arena.pads.get(slot).copied().unwrap_or_default();
    commands.insert_resource(LiveView {
        paused: live.clock.paused(),
        camera: live.cameras.iter().next().map(Aim::of),
    });
    live.clock.set_paused(true);
    live.show_robots(false);
    for mut camera in &mut live.cameras {
        // A three-quarter view; the scene then keeps the growing organism framed.
        Aim {
            focus: pad,
            radius: None,
            yaw: Some(REPLAY_YAW_RAD),
            pitch: Some(REPLAY_PITCH_RAD),
        }
        .apply(&mut camera);
    }
    let replay = Replay::new(slot, robot.genome.clone(), &robot.body_plan, pad, start.0.take());
    commands.insert_resource(replay);
}

fn leave(mut commands: Commands, view: Option<Res<LiveView>>, mut live: LiveScene) {
    commands.remove_resource::<Replay>();
    live.show_robots(true);
    let Some(view) = view else { return };
    live.clock.set_paused(view.paused);
    if let Some(aim) = view.camera {
        for mut camera in &mut live.cameras {
            aim.apply(&mut camera);
        }
    }
    commands.remove_resource::<LiveView>();
}

fn play(time: Res<Time<Real>>, mut replay: ResMut<Replay>) {
    if !replay.playing {
        return;
    }
    replay.since_step_s += time.delta_secs();
    let period = 1.0 / replay.steps_per_s.max(0.1);
    if replay.since_step_s >= period {
        replay.since_step_s -= period;
        let next = replay.step + 1;
        replay.set_step(next);
        if replay.step == replay.last_step() {
            replay.playing = false;
        }
    }
}
