//! `watchmaker gui --screenshot FILE --after-frames N`: render N frames, save the window as a
//! PNG and exit, so a test or a person can see the app without clicking. Each frame then
//! advances exactly one physics step, so frame N is t = N / 60 s whatever the renderer's speed,
//! and the picture is the same on a fast GPU and on llvmpipe. `--select` and `--replay-step`
//! stage the app first, as a click and the Replay button would. F12 saves a screenshot into
//! `screenshots/` at any time.

use super::Mode;
use super::actions::{UiAction, ViewAction};
use super::replay::ReplayStart;
use bevy::prelude::*;
use bevy::render::view::screenshot::{Screenshot, ScreenshotCaptured, save_to_disk};
use bevy::time::TimeUpdateStrategy;
use std::path::PathBuf;

#[derive(Resource, Clone, Debug)]
pub struct Request {
    pub path: PathBuf,
    pub after_frames: u32,
}

/// Frames rendered so far in screenshot mode.
#[derive(Resource, Default)]
struct Frames(u32);

pub(super) fn add(
    app: &mut App,
    select: Option<usize>,
    replay_step: Option<usize>,
    request: Option<Request>,
) {
    app.add_systems(Update, f12);
    match (select, replay_step) {
        (Some(_), Some(step)) => {
            app.insert_resource(ReplayStart(Some(step)))
                .add_systems(Startup, |mut next: ResMut<NextState<Mode>>| {
                    next.set(Mode::Replay)
                });
        }
        (Some(slot), None) => {
            app.add_systems(Startup, move |mut actions: MessageWriter<UiAction>| {
                actions.write(UiAction::View(ViewAction::Focus(slot)));
            });
        }
        _ => {}
    }
    if let Some(request) = request {
        app.insert_resource(TimeUpdateStrategy::FixedTimesteps(1))
            .insert_resource(request)
            .init_resource::<Frames>()
            .add_systems(Last, take);
    }
}

fn take(mut frames: ResMut<Frames>, request: Res<Request>, mut commands: Commands) {
    frames.0 += 1;
    if frames.0 != request.after_frames.max(1) {
        return;
    }
    commands
        .spawn(Screenshot::primary_window())
        .observe(save_to_disk(request.path.clone()))
        .observe(|_: On<ScreenshotCaptured>, mut exit: MessageWriter<AppExit>| {
            exit.write(AppExit::Success);
        });
}

fn f12(keys: Res<ButtonInput<KeyCode>>, mut commands: Commands) {
    if !keys.just_pressed(KeyCode::F12) {
        return;
    }
    let dir = PathBuf::from("screenshots");
    if let Err(e) = std::fs::create_dir_all(&dir) {
        warn!("{}: cannot create the folder: {e}", dir.display());
        return;
    }
    let name = format!(
        "watchmaker-{}.png",
        crate::files::utc_timestamp(std::time::SystemTime::now())
    );
    commands
        .spawn(Screenshot::primary_window())
        .observe(save_to_disk(dir.join(name)));
}
