//! The cards in the side panel, one per robot in the chosen order: its number (a button that
//! selects it), its blocks, what its run did so far, its measures, its export box, and for a
//! mutant what mutated.

use super::{Cards, Mutation, RobotCard, SortBy, runs_by_slot};
use crate::breeding::Population;
use crate::model::{Morphology, SameBodyAs, Shape};
use crate::sim::arena::Robot;
use crate::sim::breed::Current;
use crate::sim::clock::{SETTLE_S, SimClock};
use crate::sim::monitor::RobotMeasure;
use crate::view::actions::{CardAction, FileAction, UiAction, ViewAction};
use crate::view::theme::{ERROR_COLOUR, SELECTED_MARK};
use crate::view::{Mode, Selection};
use bevy::ecs::system::SystemParam;
use bevy::prelude::*;
use bevy_egui::egui;
use egui::RichText;

/// What the cards read.
#[derive(SystemParam)]
pub struct CardsView<'w, 's> {
    population: Res<'w, Current<Population>>,
    robots: Query<'w, 's, (&'static Robot, &'static RobotMeasure)>,
    clock: Res<'w, SimClock>,
    selection: Res<'w, Selection>,
    mode: Res<'w, State<Mode>>,
    cards: Res<'w, Cards>,
}

/// The list's heading, the sort choice and every card.
pub fn robot_cards(ui: &mut egui::Ui, view: &CardsView, actions: &mut MessageWriter<UiAction>) {
    ui.label(RichText::new("Robots — click one in the scene, or press 1-9").strong());
    sort_choice(ui, view.cards.sort_by, actions);
    let runs = runs_by_slot(view.population.robots().len(), view.robots.iter());
    for slot in view.cards.order(&runs) {
        let selected = view.selection.selected == Some(slot);
        let stroke = if selected {
            egui::Stroke::new(2.0, SELECTED_MARK)
        } else {
            ui.visuals().widgets.noninteractive.bg_stroke
        };
        egui::Frame::group(ui.style()).stroke(stroke).show(ui, |ui| {
            ui.set_width(ui.available_width());
            robot_card(ui, view, slot, actions);
        });
    }
}

fn robot_card(ui: &mut egui::Ui, view: &CardsView, slot: usize, actions: &mut MessageWriter<UiAction>) {
    let (Some(robot), Some(card)) = (view.population.robots().get(slot), view.cards.robots.get(&slot)) else {
        return;
    };
    let spawned = view.robots.iter().find(|(r, _)| r.slot == slot);
    title_line(ui, view, slot, actions);
    ui.horizontal(|ui| {
        let locked = spawned.map_or(0, |(r, _)| r.assembly.locked_hinges.len());
        ui.label(format!("{locked} locked ·"));
        match spawned.map(|(_, m)| m) {
            Some(m) if m.unstable() => {
                ui.colored_label(ERROR_COLOUR, "unstable, frozen");
            }
            Some(m) if view.clock.seconds() > SETTLE_S => {
                ui.label(format!("moved {:.1} cm", 100.0 * m.displacement_m));
                if let Some(ball) = m.ball {
                    ui.label(format!("· ball {:.1} cm", 100.0 * ball.displacement_m));
                }
            }
            _ => {
                ui.label("moved –");
            }
        }
        let tries = if robot.draws == 1 { "try" } else { "tries" };
        ui.label(format!("· {} {tries}", robot.draws))
            .on_hover_text("genomes tried before this one grew a viable body");
        export_box(ui, slot, card, actions);
    });
    measures_line(ui, &card.morphology);
    // A line of its own: beside the export box it ran under the box and took its clicks.
    let driver = match card.gait {
        Some(_) => "learned gait".to_string(),
        None => format!("{} controller", card.controller),
    };
    let controller = format!(
        "{} genome · {driver} · {} of {} actuated hinges move · {}",
        card.encoding,
        card.moving_hinges,
        card.morphology.actuated_hinges,
        view.population.current().settings.task
    );
    ui.label(RichText::new(controller).small());
    if let Some(gait) = &card.gait {
        ui.label(RichText::new(gait).strong());
    }
    if let Some((_, m)) = spawned.filter(|(_, m)| m.joints_gave_way()) {
        joints_line(ui, m);
    }
    if let Some(same) = robot.same_body_as {
        same_body(ui, same);
    }
    if let Some(mutation) = &card.mutation {
        mutated(ui, slot, mutation);
    }
}

/// "★ Robot 3", a button that selects it, and its blocks by kind.
fn title_line(ui: &mut egui::Ui, view: &CardsView, slot: usize, actions: &mut MessageWriter<UiAction>) {
    let selected = view.selection.selected == Some(slot);
    let counts = view.population.robots()[slot].body_plan.counts();
    ui.horizontal(|ui| {
        let title =
            RichText::new(format!("{} Robot {}", if selected { "★" } else { " " }, slot + 1)).strong();
        let title = if selected {
            title.color(SELECTED_MARK)
        } else {
            title
        };
        let live = *view.mode.get() == Mode::Live;
        let pick = ui.add_enabled(live, egui::Button::selectable(selected, title));
        if pick.clicked() {
            actions.write(UiAction::View(ViewAction::Select(slot)));
        }
        ui.label(format!(
            "{} blocks: {} noop · {} hinge · {} motor",
            counts.total(),
            counts.noop,
            counts.hinge,
            counts.motor
        ));
    });
}

fn export_box(ui: &mut egui::Ui, slot: usize, card: &RobotCard, actions: &mut MessageWriter<UiAction>) {
    ui.with_layout(egui::Layout::right_to_left(egui::Align::Center), |ui| {
        let mut chosen = card.export;
        if ui.checkbox(&mut chosen, "export").changed() {
            actions.write(UiAction::File(FileAction::Choose { slot, chosen }));
        }
    });
}

fn sort_choice(ui: &mut egui::Ui, current: SortBy, actions: &mut MessageWriter<UiAction>) {
    ui.horizontal(|ui| {
        ui.label("Sort by");
        let mut by = current;
        egui::ComboBox::from_id_salt("sort by")
            .selected_text(by.label())
            .show_ui(ui, |ui| {
                for choice in SortBy::ALL {
                    ui.selectable_value(&mut by, choice, choice.label());
                }
            });
        if by != current {
            actions.write(UiAction::Cards(CardAction::SortBy(by)));
        }
    });
}

/// Size, symmetry and regularity on the card; every measure on hover.
fn measures_line(ui: &mut egui::Ui, m: &Morphology) {
    let shape = match m.shape {
        Shape::Line => "line",
        Shape::Flat => "flat",
        Shape::ThreeD => "3-D",
    };
    let line = format!(
        "size {} · symmetry {:.2} · regularity {:.2} · {shape}",
        m.size, m.symmetry, m.regularity
    );
    let [x, y, z] = m.extent;
    let details = format!(
        "box {x} x {y} x {z} blocks\n{} segments, {} joints, {} locked hinges, {} actuated\n\
         {} limbs · limb length {:.2} · branching {:.2}\ncoverage {:.2} · proportion {:.2}",
        m.segments,
        m.joints,
        m.locked_hinges,
        m.actuated_hinges,
        m.limbs,
        m.limb_length,
        m.branching,
        m.coverage,
        m.proportion
    );
    ui.label(RichText::new(line).small()).on_hover_text(details);
}

/// A joint gave way in this run: by how much, in red.
fn joints_line(ui: &mut egui::Ui, m: &RobotMeasure) {
    let text = if m.past_stops() {
        format!("a hinge passed its stop by {:.2} rad", m.worst_stop_excess_rad())
    } else {
        format!("a hinge came {:.0} mm apart", m.widest_anchor_gap_m * 1e3)
    };
    let text = format!("{text}: this run is not to be trusted");
    ui.colored_label(ERROR_COLOUR, RichText::new(text).small());
}

/// Distinct bodies could not be had within the draws: whose body this robot repeats.
fn same_body(ui: &mut egui::Ui, same: SameBodyAs) {
    let text = match same {
        SameBodyAs::Parent => "same body as its parent".to_string(),
        SameBodyAs::Robot(k) => format!("same body as robot {}", k + 1),
    };
    ui.colored_label(ERROR_COLOUR, RichText::new(text).small());
}

/// A mutant's line, opening to the detail.
fn mutated(ui: &mut egui::Ui, slot: usize, mutation: &Mutation) {
    let wrapped = |ui: &mut egui::Ui, text: &str| {
        ui.add(egui::Label::new(RichText::new(text).small()).wrap());
    };
    wrapped(ui, &mutation.summary);
    egui::CollapsingHeader::new(RichText::new("what mutated").small())
        .id_salt(("mutated", slot))
        .show_unindented(ui, |ui| {
            for line in &mutation.detail {
                wrapped(ui, line);
            }
        });
}
