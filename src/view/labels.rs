//! Labels painted over the scene: the pad numbers in the live arena, the stem-cell ids in a
//! replay. They go where the panels leave room.

use super::input::PanelArea;
use super::replay::Replay;
use super::scenery::PAD_FRACTION;
use super::theme::SELECTED_MARK;
use super::{Mode, Selection};
use crate::sim::arena::Pads;
use crate::view::PanelSet;
use bevy::prelude::*;
use bevy_egui::{EguiContexts, EguiPrimaryContextPass, egui};
use bevy_panorbit_camera::PanOrbitCamera;
use egui::{Align2, Color32, FontId};

const STEM_LABEL_COLOUR: Color32 = Color32::from_rgb(20, 90, 30);

pub(in crate::view) fn plugin(app: &mut App) {
    app.add_systems(EguiPrimaryContextPass, labels.in_set(PanelSet::Labels));
}

fn labels(
    mut contexts: EguiContexts,
    area: Res<PanelArea>,
    mode: Res<State<Mode>>,
    arena: Res<Pads>,
    selection: Res<Selection>,
    replay: Option<Res<Replay>>,
    cameras: Query<(&Camera, &GlobalTransform), With<PanOrbitCamera>>,
) -> Result {
    let ctx = contexts.ctx_mut()?.clone();
    let Ok((camera, transform)) = cameras.single() else {
        return Ok(());
    };
    let viewport = ctx.viewport_rect();
    let scene = egui::Rect::from_min_max(viewport.min, viewport.max - egui::vec2(area.right, area.bottom));
    let painter = ctx
        .layer_painter(egui::LayerId::new(
            egui::Order::Background,
            egui::Id::new("scene-labels"),
        ))
        .with_clip_rect(scene);
    let project = |world: Vec3| {
        camera
            .world_to_viewport(transform, world)
            .ok()
            .map(|p| egui::pos2(p.x, p.y) + scene.min.to_vec2())
    };
    let font = FontId::proportional(15.0);
    match replay.filter(|_| *mode.get() == Mode::Replay) {
        Some(replay) => {
            for (world, text) in replay.stem_labels() {
                if let Some(p) = project(world) {
                    painter.text(p, Align2::CENTER_BOTTOM, text, font.clone(), STEM_LABEL_COLOUR);
                }
            }
        }
        None => {
            let half = 0.5 * PAD_FRACTION * arena.spacing;
            for (slot, pad) in arena.pads.iter().enumerate() {
                if let Some(p) = project(*pad + Vec3::new(-half, 0.0, half)) {
                    pad_number(&painter, p, slot, selection.selected == Some(slot), &font);
                }
            }
        }
    }
    Ok(())
}

/// Robot `slot`'s number in a disc at a pad's corner, lit for the selected robot.
fn pad_number(painter: &egui::Painter, at: egui::Pos2, slot: usize, selected: bool, font: &FontId) {
    let (fill, ink) = if selected {
        (SELECTED_MARK, Color32::BLACK)
    } else {
        (Color32::from_rgba_unmultiplied(30, 34, 40, 210), Color32::WHITE)
    };
    painter.circle_filled(at, 11.0, fill);
    painter.text(
        at,
        Align2::CENTER_CENTER,
        (slot + 1).to_string(),
        font.clone(),
        ink,
    );
}
