//! What the person does with the keyboard, the pointer and the camera, turned into
//! [`super::actions::UiAction`]s (and the camera's own orbit, pan and zoom).

mod camera;
mod keys;
mod picking;

pub use camera::{Aim, Follow, PanelArea};

use bevy::prelude::*;

/// The camera's state and its handler, which the headless controls need too.
pub(in crate::view) fn plugin(app: &mut App) {
    app.add_plugins(camera::plugin);
}

/// Keys and clicks, in the window only.
pub(in crate::view) fn window_plugin(app: &mut App) {
    app.add_plugins((keys::plugin, picking::plugin));
}
