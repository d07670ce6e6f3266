//! The panels' shared look: the colours that mean something, and the button that asks for
//! an action. Every panel takes them from here rather than from each other.

use crate::view::actions::UiAction;
use bevy::prelude::*;
use bevy_egui::egui::{self, Color32};

/// Errors, flags and refusals.
pub const ERROR_COLOUR: Color32 = Color32::from_rgb(220, 60, 50);
/// The selected robot, card and history node.
pub const SELECTED_MARK: Color32 = Color32::from_rgb(240, 190, 40);

/// A button that writes `action` when clicked.
pub fn action_button(
    ui: &mut egui::Ui,
    enabled: bool,
    text: &str,
    action: UiAction,
    actions: &mut MessageWriter<UiAction>,
) {
    if ui.add_enabled(enabled, egui::Button::new(text)).clicked() {
        actions.write(action);
    }
}
