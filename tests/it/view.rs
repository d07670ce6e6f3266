//! The window's command handlers and reactions, driven without a window: the sim plugins and
//! `view::controls` on `MinimalPlugins`, fed `UiAction` messages as the keys, buttons and
//! clicks send them.

use crate::Scratch;
use bevy::prelude::*;
use bevy::state::app::StatesPlugin;
use bevy_egui::EguiGlobalSettings;
use bevy_panorbit_camera::PanOrbitCamera;
use std::path::Path;
use watchmaker::breeding::Session;
use watchmaker::breeding::{Fitness, LearnPlan, Population, SearchPlan, Settings};
use watchmaker::files::saved_genomes;
use watchmaker::model::MutationRate;
use watchmaker::runs::trial::TrialResult;
use watchmaker::sim::arena::{DropSide, Layout, Pads, Robot};
use watchmaker::sim::breed::Current;
use watchmaker::sim::clock::SimClock;
use watchmaker::sim::monitor::measured_robots;
use watchmaker::view::ActionSet;
use watchmaker::view::actions::SortBy;
use watchmaker::view::actions::{
    BreedAction, CardAction, ClockAction, FileAction, HistoryAction, LearnAction, PlotAction, ReplayControl,
    SearchAction, Status, TrialAction, UiAction, ViewAction,
};
use watchmaker::view::breeding::NextSeed;
use watchmaker::view::cards::Cards;
use watchmaker::view::files::SavedList;
use watchmaker::view::history::{HistoryWindow, SessionPath};
use watchmaker::view::input::Follow;
use watchmaker::view::learning::Learnings;
use watchmaker::view::plots::Plots;
use watchmaker::view::replay::Replay;
use watchmaker::view::search::Searches;
use watchmaker::view::trial::Trials;
use watchmaker::view::{GuiRequest, Mode, Selection};

/// Generation 0 of seed 1 with the window's handlers, after its first frame.
fn controls_app(dir: &Path) -> App {
    controls_app_saving(dir, SessionPath::default())
}

/// As [`controls_app`], autosaving the session as `session_file` says.
fn controls_app_saving(dir: &Path, session_file: SessionPath) -> App {
    controls_app_of(dir, session_file, Settings::default())
}

/// As [`controls_app_saving`], generation 0 drawn with `settings`.
fn controls_app_of(dir: &Path, session_file: SessionPath, settings: Settings) -> App {
    let mut app = App::new();
    app.insert_resource(Current(Population::random(settings)));
    controls_app_on(app, dir, session_file, None)
}

/// The window's controls on `app` (which holds the population, and the session if not a new
/// one), autosaving as `session_file` says, robot `select` selected.
fn controls_app_on(mut app: App, dir: &Path, session_file: SessionPath, select: Option<usize>) -> App {
    app.insert_resource(session_file);
    app.add_plugins((MinimalPlugins, bevy::transform::TransformPlugin, StatesPlugin))
        .insert_resource(bevy::time::TimeUpdateStrategy::FixedTimesteps(1))
        .insert_resource(EguiGlobalSettings::default())
        .init_resource::<ButtonInput<MouseButton>>()
        .add_plugins(watchmaker::sim::plugin);
    watchmaker::view::controls(&mut app, dir.to_path_buf(), select);
    app.init_resource::<Outbox>()
        .add_systems(Update, ask.in_set(ActionSet::Ask));
    app.finish();
    app.cleanup();
    app.update();
    app
}

/// Actions to send in the next frame, as the keys send them: in `Update`, before the handlers.
#[derive(Resource, Default)]
struct Outbox(Vec<UiAction>);

fn ask(mut outbox: ResMut<Outbox>, mut actions: MessageWriter<UiAction>) {
    actions.write_batch(outbox.0.drain(..));
}

fn send(app: &mut App, action: UiAction) {
    app.world_mut().resource_mut::<Outbox>().0.push(action);
    // One frame for the handler, one for the sim to carry out what it asked.
    app.update();
    app.update();
}

fn camera_radius(app: &mut App) -> f32 {
    let world = app.world_mut();
    world
        .query::<&PanOrbitCamera>()
        .single(world)
        .unwrap()
        .target_radius
}

#[test]
fn a_new_generation_reaches_the_respawn_before_the_camera_and_the_measurements_reset() {
    let dir = Scratch::new("view-order");
    let mut app = controls_app(dir.path());
    watchmaker::sim::run_steps(&mut app, 30);
    let old_spacing = app.world().resource::<Pads>().spacing;
    // A parent whose mutants need other spacing, so a camera that ran before the respawn
    // would frame the old arena.
    let parent = (0..9)
        .find(|&slot| {
            let mut next = Population::random(Settings::default());
            next.breed(slot).unwrap();
            Layout::of(next.robots().iter().map(|r| &r.body_plan)).spacing != old_spacing
        })
        .expect("some parent changes the spacing");
    let old: Vec<Entity> = app
        .world_mut()
        .query_filtered::<Entity, With<Robot>>()
        .iter(app.world())
        .collect();
    send(&mut app, UiAction::View(ViewAction::Focus(parent)));
    send(&mut app, UiAction::Breed(BreedAction::FromSelected));

    let new_spacing = app.world().resource::<Pads>().spacing;
    assert_ne!(new_spacing, old_spacing);
    assert!(
        old.iter().all(|&e| app.world().get_entity(e).is_err()),
        "the old robots are gone"
    );
    // The overview the camera took is the new arena's: it ran after the respawn.
    assert_eq!(camera_radius(&mut app), 3.3 * new_spacing);
    assert_eq!(app.world().resource::<Follow>().0, None);
    // Every new robot has fresh measures for its own hinges: the reset ran after the respawn
    // (run before it, it would have measured the old robots and left these without any).
    let robots = measured_robots(app.world_mut());
    assert_eq!(robots.len(), 9);
    for (robot, m) in robots {
        let hinges = robot.assembly.joints.len() + robot.assembly.locked_hinges.len();
        assert_eq!(m.max_abs_angle.len(), hinges, "robot {}", robot.slot + 1);
        assert_eq!(m.start, None);
    }
    assert!(
        app.world().resource::<SimClock>().steps() <= 2,
        "the clock restarted"
    );
}

/// What the handlers can change, to see that an action did something.
#[derive(Clone, Debug, PartialEq)]
struct Seen {
    generation: u32,
    seed: u64,
    steps: u64,
    paused: bool,
    speed: f32,
    selected: Option<usize>,
    follow: Option<usize>,
    mode: Mode,
    status: Status,
    chosen: Ticks,
    list_current: bool,
    files: usize,
    rate: f64,
    next_seed: u64,
    replay: Option<(usize, bool, f32)>,
    node: usize,
    history_open: bool,
    sort_by: SortBy,
    /// The cards' sizes in listing order.
    listed_sizes: Vec<usize>,
    trial_seconds: f64,
    trial_side: DropSide,
    trial_running: bool,
    trial_shown: bool,
    search_running: bool,
    search_population: usize,
    learn_running: bool,
    learn_tries: u64,
    plots_open: bool,
}

/// The robots' export boxes, by slot.
#[derive(Clone, Debug, PartialEq)]
struct Ticks {
    chosen: Vec<bool>,
}

fn seen(app: &App, dir: &Path) -> Seen {
    let w = app.world();
    let population = w.resource::<Current<Population>>();
    let clock = w.resource::<SimClock>();
    Seen {
        generation: population.generation(),
        seed: population.lineage()[0].seed,
        steps: clock.steps(),
        paused: clock.paused(),
        speed: clock.speed(),
        selected: w.resource::<Selection>().selected,
        follow: w.resource::<Follow>().0,
        mode: *w.resource::<State<Mode>>().get(),
        status: w.resource::<Status>().clone(),
        chosen: Ticks {
            chosen: (0..9)
                .map(|slot| w.resource::<Cards>().robots.get(&slot).is_some_and(|c| c.export))
                .collect(),
        },
        list_current: w.resource::<SavedList>().current,
        files: walk(dir),
        rate: population.settings.rate.get(),
        next_seed: w.resource::<NextSeed>().0,
        replay: w
            .get_resource::<Replay>()
            .map(|r| (r.step, r.playing, r.steps_per_s)),
        node: w.resource::<Current<Session>>().current,
        history_open: w.resource::<HistoryWindow>().open,
        sort_by: w.resource::<Cards>().sort_by,
        listed_sizes: {
            let cards = w.resource::<Cards>();
            let order = cards.order(&[]);
            order.iter().map(|&s| cards.robots[&s].morphology.size).collect()
        },
        trial_seconds: w.resource::<Trials>().seconds,
        trial_side: w.resource::<Trials>().side,
        trial_running: w.resource::<Trials>().running.is_some(),
        trial_shown: w.resource::<Trials>().shown.is_some(),
        search_running: w.resource::<Searches>().running.is_some(),
        learn_running: w.resource::<Learnings>().running.is_some(),
        learn_tries: w.resource::<Learnings>().plan.evaluations,
        search_population: w.resource::<Searches>().plan.population,
        plots_open: w.resource::<Plots>().open,
    }
}

/// Files below `dir`, exports included.
fn walk(dir: &Path) -> usize {
    std::fs::read_dir(dir).map_or(0, |entries| {
        entries
            .filter_map(Result::ok)
            .map(|e| if e.path().is_dir() { walk(&e.path()) } else { 1 })
            .sum()
    })
}

/// The name of each kind of action that can arrive in the live arena, and of the replay's
/// own controls; `kind`'s match keeps the lists whole when a kind is added.
const LIVE_KINDS: [&str; 35] = [
    "Select",
    "Focus",
    "Overview",
    "Evolve",
    "NewRandom",
    "Restart",
    "Load",
    "Configure",
    "TogglePause",
    "SetSpeed",
    "Save",
    "Export",
    "Choose",
    "RefreshList",
    "HistoryBack",
    "HistoryForward",
    "Revisit",
    "ToggleHistory",
    "EnterReplay",
    "SortBy",
    "RunTrial",
    "TrialSeconds",
    "TrialSide",
    "CloseTrial",
    "StartSearch",
    "CancelSearch",
    "SearchPlan",
    "ResumeSearch",
    "DiscardSearch",
    "StartLearning",
    "CancelLearning",
    "LearnPlan",
    "ResumeLearning",
    "DiscardLearning",
    "TogglePlots",
];
const REPLAY_CONTROLS: [&str; 8] = [
    "First",
    "Back",
    "Forward",
    "Last",
    "Seek",
    "TogglePlay",
    "SetRate",
    "Leave",
];

fn kind(action: &UiAction) -> &'static str {
    match action {
        UiAction::View(ViewAction::Select(_)) => "Select",
        UiAction::View(ViewAction::Focus(_)) => "Focus",
        UiAction::View(ViewAction::Overview) => "Overview",
        UiAction::Breed(BreedAction::FromSelected) => "Evolve",
        UiAction::Breed(BreedAction::NewRandom) => "NewRandom",
        UiAction::Breed(BreedAction::Restart) => "Restart",
        UiAction::Breed(BreedAction::Load(_)) => "Load",
        UiAction::Breed(BreedAction::Configure { .. }) => "Configure",
        UiAction::Clock(ClockAction::TogglePause) => "TogglePause",
        UiAction::Clock(ClockAction::SetSpeed(_)) => "SetSpeed",
        UiAction::File(FileAction::Save) => "Save",
        UiAction::File(FileAction::Export) => "Export",
        UiAction::File(FileAction::Choose { .. }) => "Choose",
        UiAction::File(FileAction::RefreshList) => "RefreshList",
        UiAction::History(HistoryAction::Back) => "HistoryBack",
        UiAction::History(HistoryAction::Forward) => "HistoryForward",
        UiAction::History(HistoryAction::Revisit(_)) => "Revisit",
        UiAction::History(HistoryAction::Toggle) => "ToggleHistory",
        UiAction::EnterReplay => "EnterReplay",
        UiAction::Cards(CardAction::SortBy(_)) => "SortBy",
        UiAction::Trial(TrialAction::Run) => "RunTrial",
        UiAction::Trial(TrialAction::SetSeconds(_)) => "TrialSeconds",
        UiAction::Trial(TrialAction::SetSide(_)) => "TrialSide",
        UiAction::Trial(TrialAction::Close) => "CloseTrial",
        UiAction::Search(SearchAction::Start) => "StartSearch",
        UiAction::Search(SearchAction::Cancel) => "CancelSearch",
        UiAction::Search(SearchAction::Plan(_)) => "SearchPlan",
        UiAction::Search(SearchAction::Resume) => "ResumeSearch",
        UiAction::Search(SearchAction::Discard) => "DiscardSearch",
        UiAction::Learn(LearnAction::Start) => "StartLearning",
        UiAction::Learn(LearnAction::Cancel) => "CancelLearning",
        UiAction::Learn(LearnAction::Plan(_)) => "LearnPlan",
        UiAction::Learn(LearnAction::Resume) => "ResumeLearning",
        UiAction::Learn(LearnAction::Discard) => "DiscardLearning",
        UiAction::Plots(PlotAction::Toggle) => "TogglePlots",
        UiAction::Replay(ReplayControl::First) => "First",
        UiAction::Replay(ReplayControl::Back) => "Back",
        UiAction::Replay(ReplayControl::Forward) => "Forward",
        UiAction::Replay(ReplayControl::Last) => "Last",
        UiAction::Replay(ReplayControl::Seek(_)) => "Seek",
        UiAction::Replay(ReplayControl::TogglePlay) => "TogglePlay",
        UiAction::Replay(ReplayControl::SetRate(_)) => "SetRate",
        UiAction::Replay(ReplayControl::Leave) => "Leave",
    }
}

type Check = fn(&Seen, &Seen) -> bool;

/// One action of every kind that can arrive in the live arena (replay controls come only
/// from the replay's panel and keys), and what handling it does.
fn live_cases(genome: &Path) -> Vec<(UiAction, Check)> {
    let settings = Settings {
        rate: MutationRate::new(0.2).unwrap(),
        ..Settings::default()
    };
    vec![
        (UiAction::View(ViewAction::Select(3)), |_, a| {
            a.selected == Some(3)
        }),
        (UiAction::View(ViewAction::Focus(4)), |_, a| {
            a.follow == Some(4) && a.selected == Some(4)
        }),
        (UiAction::View(ViewAction::Overview), |_, a| a.follow.is_none()),
        (UiAction::Breed(BreedAction::FromSelected), |b, a| {
            a.generation == b.generation + 1
        }),
        (UiAction::Breed(BreedAction::NewRandom), |b, a| {
            a.seed == b.next_seed
        }),
        (UiAction::Breed(BreedAction::Restart), |b, a| a.steps < b.steps),
        (
            UiAction::Breed(BreedAction::Load(genome.to_path_buf())),
            |b, a| a.generation == b.generation + 1 && a.status.text.starts_with("loaded "),
        ),
        (
            UiAction::Breed(BreedAction::Configure {
                settings,
                next_seed: 77,
            }),
            |_, a| a.rate == 0.2 && a.next_seed == 77,
        ),
        (UiAction::Clock(ClockAction::TogglePause), |b, a| {
            a.paused != b.paused
        }),
        (UiAction::Clock(ClockAction::SetSpeed(2.0)), |_, a| a.speed == 2.0),
        (UiAction::File(FileAction::Save), |b, a| a.files == b.files + 1),
        (UiAction::File(FileAction::Export), |_, a| {
            a.status.text.starts_with("Export failed")
        }),
        (
            UiAction::File(FileAction::Choose {
                slot: 2,
                chosen: true,
            }),
            |_, a| a.chosen.chosen[2],
        ),
        (UiAction::File(FileAction::RefreshList), |_, a| a.list_current),
        // `live` went back from generation 1 to 0, the root.
        (UiAction::History(HistoryAction::Back), |_, a| {
            a.status.error && a.status.text.contains("first generation")
        }),
        (UiAction::History(HistoryAction::Forward), |_, a| {
            a.node == 1 && a.generation == 1
        }),
        (UiAction::History(HistoryAction::Revisit(1)), |_, a| a.node == 1),
        (UiAction::History(HistoryAction::Toggle), |b, a| {
            a.history_open != b.history_open
        }),
        (UiAction::EnterReplay, |_, a| a.mode == Mode::Replay),
        (UiAction::Cards(CardAction::SortBy(SortBy::Size)), |b, a| {
            let largest_first = a.listed_sizes.windows(2).all(|w| w[0] >= w[1]);
            a.sort_by == SortBy::Size && largest_first && b.listed_sizes.len() == 9
        }),
        (UiAction::Trial(TrialAction::Run), |_, a| {
            a.trial_running || a.trial_shown
        }),
        (UiAction::Trial(TrialAction::SetSeconds(1e9)), |_, a| {
            a.trial_seconds == *watchmaker::runs::trial::TRIAL_RANGE_S.end()
        }),
        (
            UiAction::Trial(TrialAction::SetSide(DropSide::UpsideDown)),
            |_, a| a.trial_side == DropSide::UpsideDown,
        ),
        (UiAction::Trial(TrialAction::Close), |_, a| !a.trial_shown),
        (UiAction::Search(SearchAction::Start), |_, a| a.search_running),
        (UiAction::Search(SearchAction::Cancel), |_, a| {
            a.status.error && a.status.text.contains("no automated run")
        }),
        (
            UiAction::Search(SearchAction::Plan(SearchPlan {
                population: 3,
                ..SearchPlan::default()
            })),
            |_, a| a.search_population == 3,
        ),
        (UiAction::Search(SearchAction::Resume), |_, a| {
            a.status.error && a.status.text.contains("no stopped automated run to resume")
        }),
        (UiAction::Search(SearchAction::Discard), |_, a| {
            a.status.error && a.status.text.contains("no stopped automated run to discard")
        }),
        (UiAction::Learn(LearnAction::Start), |_, a| a.learn_running),
        (UiAction::Learn(LearnAction::Cancel), |_, a| {
            a.status.error && a.status.text.contains("no learning to cancel")
        }),
        (
            UiAction::Learn(LearnAction::Plan(LearnPlan {
                evaluations: 27,
                ..LearnPlan::default()
            })),
            |_, a| a.learn_tries == 27,
        ),
        (UiAction::Learn(LearnAction::Resume), |_, a| {
            a.status.error && a.status.text.contains("no stopped learning to resume")
        }),
        (UiAction::Learn(LearnAction::Discard), |_, a| {
            a.status.error && a.status.text.contains("no stopped learning to discard")
        }),
        (UiAction::Plots(PlotAction::Toggle), |b, a| {
            a.plots_open != b.plots_open
        }),
    ]
}

/// The replay's step, if one is open.
fn step(a: &Seen) -> Option<usize> {
    a.replay.map(|r| r.0)
}

/// Every kind of action in a replay: its own controls, the files, and a refusal for the rest.
fn replay_cases(genome: &Path) -> Vec<(UiAction, Check)> {
    let refused: Check = |_, a| a.status.error && a.status.text.contains("leave the replay");
    let mut cases: Vec<(UiAction, Check)> = live_cases(genome)
        .into_iter()
        .map(|(action, check)| match action {
            UiAction::File(_) | UiAction::Cards(_) | UiAction::Plots(_) => (action, check),
            _ => (action, refused),
        })
        .collect();
    cases.extend([
        (
            UiAction::Replay(ReplayControl::First),
            (|_, a| step(a) == Some(0)) as Check,
        ),
        (UiAction::Replay(ReplayControl::Back), |_, a| step(a) == Some(1)),
        (UiAction::Replay(ReplayControl::Forward), |_, a| {
            step(a) == Some(3)
        }),
        (UiAction::Replay(ReplayControl::Last), |_, a| step(a) > Some(3)),
        (UiAction::Replay(ReplayControl::Seek(1)), |_, a| {
            step(a) == Some(1)
        }),
        (UiAction::Replay(ReplayControl::TogglePlay), |_, a| {
            a.replay.is_some_and(|r| r.1)
        }),
        (UiAction::Replay(ReplayControl::SetRate(5.0)), |_, a| {
            a.replay.is_some_and(|r| r.2 == 5.0)
        }),
        (UiAction::Replay(ReplayControl::Leave), |_, a| {
            a.mode == Mode::Live && a.replay.is_none()
        }),
    ]);
    cases
}

/// The live arena after 30 steps with robot 1 selected and followed, back at generation 0
/// after evolving robot 1 once.
fn live(dir: &Path) -> App {
    let mut app = controls_app(dir);
    send(&mut app, UiAction::View(ViewAction::Select(0)));
    send(&mut app, UiAction::Breed(BreedAction::FromSelected));
    send(&mut app, UiAction::History(HistoryAction::Back));
    watchmaker::sim::run_steps(&mut app, 30);
    send(&mut app, UiAction::View(ViewAction::Focus(0)));
    *app.world_mut().resource_mut::<Status>() = Status::default();
    app
}

/// Robot 1's growth replay, paused at step 2.
fn in_replay(dir: &Path) -> App {
    let mut app = live(dir);
    send(&mut app, UiAction::EnterReplay);
    // The EnterReplay that opened it is not read again, as a refusal, by the replay's handlers.
    assert_eq!(*app.world().resource::<Status>(), Status::default());
    send(&mut app, UiAction::Replay(ReplayControl::TogglePlay));
    send(&mut app, UiAction::Replay(ReplayControl::Seek(2)));
    assert_eq!(app.world().resource::<Replay>().step, 2);
    app
}

#[test]
fn every_ui_action_is_handled_in_each_mode_it_can_arrive_in() {
    let dir = Scratch::new("view-actions");
    let folder = dir.path().join("saved_genomes");
    let genome = saved_genomes::save_robot(
        &dir.path().join("genomes"),
        &Population::random(Settings::default()),
        4,
    )
    .unwrap();
    let live_kinds: Vec<&str> = live_cases(&genome).iter().map(|(a, _)| kind(a)).collect();
    let replay_kinds: Vec<&str> = replay_cases(&genome).iter().map(|(a, _)| kind(a)).collect();
    assert_eq!(
        live_kinds, LIVE_KINDS,
        "every kind that can arrive live is tried live"
    );
    let every: Vec<&str> = LIVE_KINDS.iter().chain(&REPLAY_CONTROLS).copied().collect();
    assert_eq!(replay_kinds, every, "every kind is tried in a replay");
    for (mode, cases) in [
        (Mode::Live, live_cases(&genome)),
        (Mode::Replay, replay_cases(&genome)),
    ] {
        for (action, handled) in cases {
            let _ = std::fs::remove_dir_all(&folder);
            let mut app = match mode {
                Mode::Live => live(&folder),
                Mode::Replay => in_replay(&folder),
            };
            assert_eq!(*app.world().resource::<State<Mode>>().get(), mode);
            // A clean status line, so a refusal seen afterwards is this action's.
            *app.world_mut().resource_mut::<Status>() = Status::default();
            let before = seen(&app, &folder);
            send(&mut app, action.clone());
            let after = seen(&app, &folder);
            assert!(
                handled(&before, &after),
                "{mode:?}: {action:?} did not do its work: {before:#?} -> {after:#?}"
            );
        }
    }
}

/// `watchmaker gui --saved-genomes DIR`.
pub(crate) fn gui_request(dir: &Path) -> GuiRequest {
    GuiRequest {
        open: None,
        session: None,
        seed: 1,
        select: None,
        replay_step: None,
        screenshot: None,
        after_frames: 1,
        saved_genomes: dir.to_path_buf(),
        controller: watchmaker::model::Controller::Oscillator,
        encoding: watchmaker::model::Encoding::Grn,
        task: watchmaker::model::Task::Flat,
        min_moving_hinges: 1,
        max_lines: watchmaker::view::WINDOW_MAX_LINES,
        search_plan: SearchPlan::default(),
        learn_plan: LearnPlan::default(),
    }
}

#[test]
fn the_window_opened_on_a_genome_file_starts_from_it_as_load_does() {
    let dir = Scratch::new("view-open-genome");
    let bred = Population::random(Settings::default());
    let genome = saved_genomes::save_robot(dir.path(), &bred, 4).unwrap();
    let options = GuiRequest {
        open: Some(genome),
        ..gui_request(dir.path())
    }
    .check()
    .unwrap();
    assert_eq!(options.population.generation(), 1);
    assert_eq!(options.population.robots()[0].genome, bred.robots()[4].genome);
    assert_eq!(options.select, Some(0), "the opened genome is selected");
    assert_eq!(parents(&options.session), [None, Some(0)]);
    let path = options.session_file.path.unwrap();
    assert!(
        path.starts_with(dir.path().join("sessions")),
        "{}",
        path.display()
    );
    assert!(!path.exists(), "written at the first change, not before");
}

fn genomes(app: &App) -> Vec<watchmaker::model::Genotype> {
    let population = app.world().resource::<Current<Population>>();
    population.robots().iter().map(|r| r.genome.genotype()).collect()
}

fn parents(session: &Session) -> Vec<Option<usize>> {
    session.nodes.iter().map(|n| n.parent()).collect()
}

#[test]
fn back_a_branch_and_picks_are_autosaved_and_the_session_reopens_where_it_was() {
    let dir = Scratch::new("view-history");
    let file = dir.path().join("sessions").join("s.ron");
    let mut app = controls_app_saving(dir.path(), SessionPath::new_file(file.clone()));
    for _ in 0..3 {
        send(&mut app, UiAction::View(ViewAction::Select(4)));
        send(&mut app, UiAction::Breed(BreedAction::FromSelected));
    }
    send(&mut app, UiAction::History(HistoryAction::Back));
    send(&mut app, UiAction::History(HistoryAction::Back));
    assert_eq!(app.world().resource::<Current<Population>>().generation(), 1);
    assert_eq!(
        app.world().resource::<Selection>().selected,
        Some(4),
        "a generation shown again comes back with its pick selected"
    );
    send(&mut app, UiAction::View(ViewAction::Select(2)));
    send(&mut app, UiAction::Breed(BreedAction::FromSelected));
    send(&mut app, UiAction::View(ViewAction::Select(6)));
    let session = app.world().resource::<Current<Session>>().0.clone();
    assert_eq!(parents(&session), [None, Some(0), Some(1), Some(2), Some(1)]);
    assert_eq!(session.current, 4);
    assert_eq!(session.nodes[4].picked, Some(6));
    assert_eq!(
        watchmaker::files::load_session(&file).unwrap(),
        session,
        "every change is on disk"
    );

    let reopened = GuiRequest {
        session: Some(file.clone()),
        ..gui_request(dir.path())
    }
    .check()
    .unwrap();
    assert_eq!(reopened.session, session);
    assert_eq!(reopened.select, Some(6), "the same selection");
    let regrown: Vec<_> = reopened
        .population
        .robots()
        .iter()
        .map(|r| r.genome.clone())
        .collect();
    assert_eq!(regrown, genomes(&app), "the same nine genomes, bit for bit");
    assert_eq!(reopened.session_file.path.as_deref(), Some(file.as_path()));
}

#[test]
fn a_session_opened_from_the_load_list_replaces_the_session_and_is_autosaved_into() {
    let dir = Scratch::new("view-open-session");
    let first = dir.path().join("sessions").join("first.ron");
    let mut app = controls_app_saving(dir.path(), SessionPath::new_file(first.clone()));
    send(&mut app, UiAction::View(ViewAction::Select(1)));
    send(&mut app, UiAction::Breed(BreedAction::FromSelected));
    send(&mut app, UiAction::View(ViewAction::Select(3)));
    let bred = genomes(&app);
    let session = app.world().resource::<Current<Session>>().0.clone();
    // The first window closes (and lets go of its session) before the second opens it.
    drop(app);

    let other = dir.path().join("sessions").join("other.ron");
    let mut app = controls_app_saving(dir.path(), SessionPath::new_file(other.clone()));
    send(&mut app, UiAction::File(FileAction::RefreshList));
    let listed: Vec<_> = app
        .world()
        .resource::<SavedList>()
        .sessions
        .iter()
        .map(|s| s.name())
        .collect();
    assert_eq!(listed, ["first.ron"]);
    send(&mut app, UiAction::Breed(BreedAction::Load(first.clone())));
    assert_eq!(app.world().resource::<Current<Session>>().0, session);
    assert_eq!(genomes(&app), bred);
    assert_eq!(app.world().resource::<Selection>().selected, Some(3));
    send(&mut app, UiAction::Breed(BreedAction::FromSelected));
    let grown = watchmaker::files::load_session(&first).unwrap();
    assert_eq!(grown.nodes.len(), 3, "the opened file goes on being written");
    assert!(!other.exists(), "the new window's own file was never needed");
}

/// Runs a 6 s trial of the controls app's nine from the window, landing `side` up, and waits
/// for its ranking.
fn trial_from_the_window(dir: &Path, side: DropSide) -> (App, u64, TrialResult) {
    let mut app = controls_app(dir);
    send(&mut app, UiAction::Trial(TrialAction::SetSeconds(6.0)));
    send(&mut app, UiAction::Trial(TrialAction::SetSide(side)));
    send(&mut app, UiAction::Trial(TrialAction::Run));
    let steps_before = app.world().resource::<SimClock>().steps();
    let started = std::time::Instant::now();
    while app.world().resource::<Trials>().shown.is_none() {
        assert!(started.elapsed().as_secs() < 600, "the trial never finished");
        app.update();
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    let (node, result) = app.world().resource::<Trials>().shown.clone().unwrap();
    assert_eq!(node, app.world().resource::<Current<Session>>().current);
    (app, steps_before, result)
}

/// The same robots as the controls app's, run 6 s by the headless mode's app landing `side` up.
fn headless_runs(side: DropSide) -> Vec<watchmaker::runs::rows::RunRow> {
    let mut headless = watchmaker::sim::headless_app(Population::random(Settings::default()));
    headless.insert_resource(side);
    watchmaker::sim::run_steps(&mut headless, 360);
    measured_robots(headless.world_mut())
        .into_iter()
        .map(|(robot, m)| watchmaker::runs::rows::RunRow::of(robot, m))
        .collect()
}

/// The trial's ranking matches `runs` robot for robot, farthest first as `--pick farthest`.
fn ranks_as(result: &TrialResult, runs: &[watchmaker::runs::rows::RunRow]) {
    let farthest = watchmaker::breeding::pick(watchmaker::breeding::Pick::Farthest, runs, 0);
    assert_eq!(result.ranking[0].slot, farthest);
    for row in &result.ranking {
        assert_eq!(
            row.run.displacement_m,
            runs[row.slot].displacement_m,
            "robot {}",
            row.slot + 1
        );
    }
}

#[test]
fn a_trial_runs_off_the_frame_loop_and_ranks_as_headless_farthest_does() {
    let dir = Scratch::new("view-trial");
    let (app, steps_before, result) = trial_from_the_window(dir.path(), DropSide::Upright);
    assert_eq!((result.ranking.len(), result.seconds), (9, 6.0));
    assert!(app.world().resource::<Status>().text.contains("went farthest"));
    assert!(
        app.world().resource::<SimClock>().steps() > steps_before,
        "the live arena ran on meanwhile"
    );
    ranks_as(&result, &headless_runs(DropSide::Upright));
}

/// "upside down" beside Run trial lands the nine turned over: the ranking is the headless
/// mode's for an upside-down drop, and not the upright one's.
#[test]
fn a_trial_upside_down_ranks_the_robots_turned_over() {
    let dir = Scratch::new("view-trial-over");
    let (_app, _, result) = trial_from_the_window(dir.path(), DropSide::UpsideDown);
    assert_eq!(result.side, DropSide::UpsideDown);
    ranks_as(&result, &headless_runs(DropSide::UpsideDown));
    let upright = headless_runs(DropSide::Upright);
    assert!(
        result
            .ranking
            .iter()
            .any(|row| row.run.displacement_m != upright[row.slot].displacement_m),
        "turned over, the robots ran exactly as upright"
    );
}

/// Settings choose the next generation's controller: after Configure and Evolve the new
/// generation runs it, its cards name it, its hinges carry its drives, and a saved robot's
/// file records it.
#[test]
fn the_settings_choose_the_controller_of_the_next_generation() {
    use watchmaker::model::Controller;
    use watchmaker::model::HingeDrive;
    use watchmaker::sim::controller::HingeControl;
    use watchmaker::view::cards::Cards;
    let dir = Scratch::new("view-controller");
    let mut app = controls_app(dir.path());
    let settings = Settings {
        controller: Controller::Sine,
        ..Settings::default()
    };
    send(
        &mut app,
        UiAction::Breed(BreedAction::Configure {
            settings,
            next_seed: 2,
        }),
    );
    send(&mut app, UiAction::View(ViewAction::Select(4)));
    send(&mut app, UiAction::Breed(BreedAction::FromSelected));
    let population = app.world().resource::<Current<Population>>().0.clone();
    assert_eq!(
        (population.generation(), population.current().settings.controller),
        (1, Controller::Sine)
    );
    let cards = app.world().resource::<Cards>();
    assert!(
        cards
            .robots
            .values()
            .all(|c| c.controller == Controller::Sine && c.moving_hinges >= 1)
    );
    let mut q = app.world_mut().query::<&HingeControl>();
    let drives: Vec<bool> = q
        .iter(app.world())
        .map(|c| matches!(c.drive, HingeDrive::Sine(_)))
        .collect();
    assert!(
        !drives.is_empty() && drives.iter().all(|&sine| sine),
        "every hinge driven by its sinusoid"
    );
    send(&mut app, UiAction::View(ViewAction::Select(4)));
    send(&mut app, UiAction::File(FileAction::Save));
    let saved = dir.path().join("gen1-robot5.ron");
    let saved = watchmaker::files::load(&saved)
        .unwrap_or_else(|e| panic!("{e}: {:?}", app.world().resource::<Status>().text));
    assert_eq!((saved.format_version, saved.controller), (3, Controller::Sine));
}

/// New random with the direct encoding set draws direct genomes; a pick mutates them by
/// SPEC 11, the cards say so, and Save then Load brings one back unchanged.
#[test]
fn the_settings_choose_the_direct_encoding_and_its_picks_mutate_by_spec_11() {
    use watchmaker::model::GenotypeDiff;
    use watchmaker::model::{Controller, Encoding};
    use watchmaker::view::cards::Cards;
    let dir = Scratch::new("view-direct");
    let mut app = controls_app(dir.path());
    let settings = Settings {
        encoding: Encoding::Direct,
        controller: Controller::Sine,
        ..Settings::default()
    };
    let configure = BreedAction::Configure {
        settings,
        next_seed: 3,
    };
    send(&mut app, UiAction::Breed(configure));
    send(&mut app, UiAction::Breed(BreedAction::NewRandom));
    let direct = |app: &App| genomes(app).iter().all(|g| g.encoding() == Encoding::Direct);
    assert!(direct(&app), "New random draws direct genomes");
    send(&mut app, UiAction::View(ViewAction::Select(4)));
    send(&mut app, UiAction::Breed(BreedAction::FromSelected));
    let population = app.world().resource::<Current<Population>>().0.clone();
    assert_eq!(population.generation(), 1);
    assert!(direct(&app), "their mutants too");
    let difference = population.difference(2).unwrap();
    assert!(
        matches!(difference.genome, GenotypeDiff::Direct(_)),
        "{difference:?}"
    );
    let cards = app.world().resource::<Cards>();
    assert!(
        cards
            .robots
            .values()
            .all(|c| c.encoding == Encoding::Direct && c.controller == Controller::Sine)
    );
    send(&mut app, UiAction::View(ViewAction::Select(3)));
    send(&mut app, UiAction::File(FileAction::Save));
    let file = dir.path().join("gen1-robot4.ron");
    let saved = watchmaker::files::load(&file).unwrap();
    assert_eq!(saved.genome, population.robots()[3].genome);
    send(&mut app, UiAction::Breed(BreedAction::Load(file)));
    let loaded = app.world().resource::<Current<Population>>().0.clone();
    assert_eq!(
        (loaded.generation(), &loaded.robots()[0].genome.genotype()),
        (2, &saved.genome)
    );
    assert!(direct(&app), "a loaded direct genome's mutants are direct");
}

/// Evolve automatically runs off the frame loop from the selected robot, the arena running
/// on; its best nine distinct bodies become a generation made from that robot, recorded
/// whole in the session, autosaved, and reopened exactly. Cancel records nothing.
#[test]
fn an_automated_run_makes_a_generation_from_the_selected_robot() {
    use watchmaker::breeding::Origin;
    use watchmaker::view::history::row_text;
    let dir = Scratch::new("view-search");
    let file = dir.path().join("session.ron");
    let mut app = controls_app_saving(dir.path(), SessionPath::new_file(file.clone()));
    let plan = SearchPlan {
        population: 3,
        generations: 2,
        seconds: 6.0,
        fitness: Fitness::Distance,
        drops: 1,
    };
    send(&mut app, UiAction::Search(SearchAction::Plan(plan)));
    send(&mut app, UiAction::View(ViewAction::Select(4)));
    send(&mut app, UiAction::Search(SearchAction::Start));
    assert!(app.world().resource::<Searches>().running.is_some());
    send(&mut app, UiAction::Search(SearchAction::Cancel));
    wait_for_search(&mut app);
    assert!(app.world().resource::<Status>().text.contains("cancelled"));
    assert_eq!(app.world().resource::<Current<Session>>().nodes.len(), 1);

    send(&mut app, UiAction::View(ViewAction::Select(4)));
    send(&mut app, UiAction::Search(SearchAction::Start));
    let steps_before = app.world().resource::<SimClock>().steps();
    let steps_during = wait_for_search(&mut app);
    app.update();
    assert!(steps_during > steps_before, "the arena ran on");
    let session = app.world().resource::<Current<Session>>().0.clone();
    assert_eq!((session.nodes.len(), session.current), (2, 1));
    assert_eq!(session.nodes[0].picked, Some(4));
    let Origin::Searched {
        from: 0,
        robot: Some(4),
        run,
    } = &session.nodes[1].origin
    else {
        panic!("not an automated run's generation: {:?}", session.nodes[1].origin);
    };
    assert_eq!((run.plan, run.curve.len()), (plan, 3));
    assert!(run.curve.windows(2).all(|w| w[1].best >= w[0].best));
    let population = app.world().resource::<Current<Population>>().0.clone();
    assert_eq!(population.generation(), 1);
    for (robot, outsider) in population.robots().iter().zip(&run.genomes) {
        assert_eq!(robot.genome, outsider.genome, "{}", outsider.source);
    }
    let row = row_text(&session, 1);
    assert!(
        row.contains("automated from robot 5 of gen 0") && row.contains("best"),
        "{row}"
    );
    assert!(app.world().resource::<Status>().text.contains("automated run"));
    // The autosaved file holds it all: reopened, it regrows the same nine.
    let saved = watchmaker::files::load_session(&file).unwrap();
    assert_eq!(saved, session);
    let regrown = saved.regrow(1).unwrap();
    assert_eq!(
        regrown.robots().iter().map(|r| &r.genome).collect::<Vec<_>>(),
        population.robots().iter().map(|r| &r.genome).collect::<Vec<_>>()
    );
}

/// The plan of the runs cut and resumed below.
const SHORT_PLAN: SearchPlan = SearchPlan {
    population: 3,
    generations: 2,
    seconds: 6.0,
    fitness: Fitness::Distance,
    drops: 1,
};

/// A new session autosaved as `dir/session.ron` with an automated run from robot 5 under way.
fn run_from_robot_5(dir: &Path) -> App {
    let file = dir.join("session.ron");
    let mut app = controls_app_saving(dir, SessionPath::new_file(file));
    send(&mut app, UiAction::Search(SearchAction::Plan(SHORT_PLAN)));
    send(&mut app, UiAction::View(ViewAction::Select(4)));
    send(&mut app, UiAction::Search(SearchAction::Start));
    assert!(app.world().resource::<Searches>().running.is_some());
    app
}

/// The generation an automated run made, as the session records it.
fn searched(session: &Session) -> watchmaker::breeding::Origin {
    session.nodes[session.current].origin.clone()
}

/// The window closed during an automated run (its app dropped: the run stops at its next
/// evaluation) keeps the run's state beside the session; the session reopened offers it, and
/// resumed it makes the generation an uninterrupted run makes, and takes its state away.
#[test]
fn an_automated_run_cut_by_closing_the_window_resumes_to_the_same_generation() {
    let dir = Scratch::new("view-search-resume");
    let (whole, cut) = (dir.path().join("whole"), dir.path().join("cut"));
    let mut app = run_from_robot_5(&whole);
    wait_for_search(&mut app);
    app.update();
    let uninterrupted = searched(&app.world().resource::<Current<Session>>().0);
    assert!(
        !whole.join("session.automated").exists(),
        "a finished run leaves no state"
    );

    let app = run_from_robot_5(&cut);
    let state = cut.join("session.automated/state.ron");
    let started = std::time::Instant::now();
    while !std::fs::read_to_string(&state).is_ok_and(|s| s.contains("generation: 0,")) {
        assert!(started.elapsed().as_secs() < 900, "no state after generation 0");
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    drop(app);
    let reopened = GuiRequest {
        session: Some(cut.join("session.ron")),
        ..gui_request(&cut)
    }
    .check()
    .unwrap();
    let mut app = App::new();
    app.insert_resource(Current(reopened.population))
        .insert_resource(Current(reopened.session));
    let mut app = controls_app_on(app, &cut, reopened.session_file, reopened.select);
    let offer = app.world().resource::<Status>().text.clone();
    assert!(
        offer.contains("automated run from robot 5 of gen 0, stopped after generation")
            && offer.contains("Shift+A resumes it"),
        "{offer}"
    );
    send(&mut app, UiAction::Search(SearchAction::Resume));
    assert!(app.world().resource::<Status>().text.contains("resumed"));
    wait_for_search(&mut app);
    app.update();
    let session = app.world().resource::<Current<Session>>().0.clone();
    assert_eq!((session.nodes.len(), session.current), (2, 1));
    assert_eq!(
        searched(&session),
        uninterrupted,
        "the same generation, its run's record whole"
    );
    assert!(!cut.join("session.automated").exists(), "its state is gone");
}

/// Runs frames until the automated run is taken in; the most steps the arena's clock showed
/// meanwhile.
fn wait_for_search(app: &mut App) -> u64 {
    let started = std::time::Instant::now();
    let mut steps = 0;
    while app.world().resource::<Searches>().running.is_some() {
        assert!(
            started.elapsed().as_secs() < 900,
            "the automated run never finished"
        );
        steps = steps.max(app.world().resource::<SimClock>().steps());
        app.update();
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    steps
}

/// The plots sample what each actuated hinge sensed beside its target and angle under the
/// sensing controller (SPEC 12's three body senses, each in [0, 1], one sample per angle), and
/// nothing of the kind under the oscillator.
#[test]
fn the_plots_trace_the_senses_of_sensing_hinges_only() {
    use watchmaker::model::Controller;
    for (controller, sensed) in [(Controller::Sensing, true), (Controller::Oscillator, false)] {
        let dir = Scratch::new(&format!("view-senses-{controller:?}"));
        let settings = Settings {
            controller,
            ..Settings::default()
        };
        let mut app = controls_app_of(dir.path(), SessionPath::default(), settings);
        while app.world().resource::<SimClock>().seconds() < 6.5 {
            app.update();
        }
        let cards = app.world().resource::<Cards>();
        let traces: Vec<_> = cards.robots.values().flat_map(|c| c.hinges.values()).collect();
        assert!(!traces.is_empty() && traces.iter().all(|t| !t.angles.is_empty()));
        for t in &traces {
            let senses = [&t.senses.angle, &t.senses.touch, &t.senses.neighbours];
            // A sample may fall before a hinge's first tick, which has sensed nothing yet.
            let n = t.angles.len();
            let expected = if sensed { n.saturating_sub(1)..=n } else { 0..=0 };
            assert!(
                senses.iter().all(|s| expected.contains(&s.len())),
                "{controller:?}"
            );
            assert!(!sensed || !t.senses.angle.is_empty());
            assert!(
                senses
                    .iter()
                    .flat_map(|s| s.iter())
                    .all(|&[_, v]| (0.0..=1.0).contains(&v))
            );
        }
    }
}

/// A learning's generation: the same nine, the robot that learned selected and driven by its
/// gait, its card saying before and after; Evolve from it draws mutants without a gait.
#[test]
fn a_learned_gait_is_a_generation_of_the_same_nine_whose_card_says_before_and_after() {
    use watchmaker::breeding::LearnRecord;
    use watchmaker::model::Gait;
    use watchmaker::sim::breed::Breed;
    let dir = Scratch::new("view-learned");
    let mut app = controls_app(dir.path());
    let before: Vec<_> = app.world().resource::<Current<Population>>().robots().to_vec();
    let actuated = before[2].actuated();
    let learning = LearnRecord {
        plan: LearnPlan::default(),
        gait: Gait::start(&actuated),
        before_m: 0.42,
        after_m: 1.31,
        evaluations: 300,
    };
    app.world_mut().write_message(Breed::Learned {
        robot: 2,
        learning: Box::new(learning.clone()),
    });
    app.update();
    let population = app.world().resource::<Current<Population>>();
    assert_eq!(population.generation(), 1);
    for (k, (now, was)) in population.robots().iter().zip(&before).enumerate() {
        assert_eq!(now.genome, was.genome);
        assert_eq!(now.gait.is_some(), k == 2);
    }
    assert_eq!(app.world().resource::<Selection>().selected, Some(2));
    let card = &app.world().resource::<Cards>().robots[&2];
    assert_eq!(
        card.gait.as_deref(),
        Some("learned gait: 0.42 -> 1.31 m (period 6.0 s)")
    );
    assert_eq!(app.world().resource::<Cards>().robots[&1].gait, None);
    let session = app.world().resource::<Current<Session>>().0.clone();
    let path = dir.path().join("learned.ron");
    watchmaker::files::save_session(&path, &session).unwrap();
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(
        text.contains("format_version: 6"),
        "a session with a gait says so"
    );
    assert_eq!(watchmaker::files::load_session(&path).unwrap(), session);
    let older = text.replacen("format_version: 6", "format_version: 5", 1);
    let e = watchmaker::files::parse_session(&older, watchmaker::files::Format::Ron).unwrap_err();
    assert_eq!(
        e.to_string(),
        "a learned gait needs format_version 6, and this file says 5"
    );
    app.world_mut().write_message(Breed::Mutants(2));
    app.update();
    let population = app.world().resource::<Current<Population>>();
    assert!(
        population.robots().iter().all(|r| r.gait.is_none()),
        "mutants go back to the controller"
    );
}
