//! Clicking a robot: any block of it, or its pad, selects it, a double-click also flies the
//! camera there, and the one under the pointer is hinted. egui's picking backend sits on top
//! of the meshes, so a click on the panel never reaches a robot behind it. A drag (orbiting
//! the camera) that happens to end on the robot it started on is not a click.

use crate::view::actions::{UiAction, ViewAction};
use crate::view::scenery::RobotMesh;
use crate::view::{Mode, Selection};
use bevy::picking::pointer::PointerButton;
use bevy::prelude::*;

/// Further than this between press and release, in logical pixels, is a drag.
const CLICK_SLOP_PX: f32 = 5.0;

/// Where the last primary press happened.
#[derive(Resource, Debug, Default)]
struct PressedAt(Option<Vec2>);

pub(super) fn plugin(app: &mut App) {
    app.init_resource::<PressedAt>()
        .add_observer(press)
        .add_observer(click)
        .add_observer(over)
        .add_observer(out);
}

fn press(ev: On<Pointer<Press>>, mut pressed: ResMut<PressedAt>) {
    if ev.event.button == PointerButton::Primary {
        pressed.0 = Some(ev.pointer_location.position);
    }
}

fn click(
    mut ev: On<Pointer<Click>>,
    meshes: Query<&RobotMesh>,
    pressed: Res<PressedAt>,
    mode: Res<State<Mode>>,
    mut actions: MessageWriter<UiAction>,
) {
    let Ok(robot) = meshes.get(ev.entity) else { return };
    ev.propagate(false);
    let dragged = pressed
        .0
        .is_some_and(|at| at.distance(ev.pointer_location.position) > CLICK_SLOP_PX);
    if ev.event.button != PointerButton::Primary || dragged || *mode.get() != Mode::Live {
        return;
    }
    actions.write(UiAction::View(if ev.event.count >= 2 {
        ViewAction::Focus(robot.slot)
    } else {
        ViewAction::Select(robot.slot)
    }));
}

fn over(ev: On<Pointer<Over>>, meshes: Query<&RobotMesh>, mut selection: ResMut<Selection>) {
    if let Ok(robot) = meshes.get(ev.entity) {
        selection.hovered = Some(robot.slot);
    }
}

fn out(ev: On<Pointer<Out>>, meshes: Query<&RobotMesh>, mut selection: ResMut<Selection>) {
    if let Ok(robot) = meshes.get(ev.entity)
        && selection.hovered == Some(robot.slot)
    {
        selection.hovered = None;
    }
}
