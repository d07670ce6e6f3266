//! The plots window (L, egui_plot): along the current branch of the lineage, the picked
//! robot's size, symmetry and regularity and its trial displacement (where a trial was run)
//! per generation, and the fitness curves of the automated runs that made generations of
//! it; for the live generation, each robot's displacement over time, and the selected
//! robot's hinge targets (dashed) and measured angles, and under the sensing controller what
//! those hinges sensed.

use super::Plots;
use crate::breeding::{Origin, Performance, SearchRecord, Session};
use crate::sim::breed::Current;
use crate::view::PanelSet;
use crate::view::cards::Cards;
use crate::view::search::series;
use crate::view::state::Selection;
use crate::view::trial::Trials;
use bevy::prelude::*;
use bevy_egui::{EguiContexts, EguiPrimaryContextPass, egui};
use egui_plot::{Legend, Line, LineStyle, Plot, PlotPoints, Points};

const PLOT_HEIGHT: f32 = 150.0;

pub(super) fn plugin(app: &mut App) {
    app.add_systems(EguiPrimaryContextPass, window.after(PanelSet::Side));
}

/// The picked robot of one generation on the current branch.
struct Picked {
    generation: f64,
    size: f64,
    symmetry: f64,
    regularity: f64,
    /// Its displacement in the generation's trial, when one was run.
    trial_m: Option<f64>,
}

fn lineage_points(session: &Session, cards: &Cards, trials: &Trials) -> Vec<Picked> {
    session
        .path(session.current)
        .into_iter()
        .filter_map(|node| {
            let n = &session.nodes[node];
            let picked = n.picked?;
            let m = cards.by_node.get(&node)?.get(picked)?;
            let trial = trials.by_node.get(&node).and_then(|t| {
                t.ranking
                    .iter()
                    .find(|r| r.slot == picked)
                    .map(|r| f64::from(r.run.scored_m()))
            });
            Some(Picked {
                generation: f64::from(n.generation),
                size: m.size as f64,
                symmetry: m.symmetry,
                regularity: m.regularity,
                trial_m: trial,
            })
        })
        .collect()
}

fn window(
    mut contexts: EguiContexts,
    mut plots: ResMut<Plots>,
    session: Res<Current<Session>>,
    cards: Res<Cards>,
    trials: Res<Trials>,
    selection: Res<Selection>,
) -> Result {
    if !plots.open {
        return Ok(());
    }
    let ctx = contexts.ctx_mut()?.clone();
    let mut open = true;
    egui::Window::new("Plots (L)")
        .open(&mut open)
        .default_width(460.0)
        .default_height(640.0)
        .show(&ctx, |ui| {
            egui::ScrollArea::vertical()
                .auto_shrink([false, false])
                .show(ui, |ui| {
                    let points = lineage_points(&session, &cards, &trials);
                    lineage(ui, &points);
                    ui.separator();
                    automated(ui, &session);
                    ui.separator();
                    live(ui, &cards);
                    ui.separator();
                    hinges(ui, &cards, selection.selected);
                    senses(ui, &cards, selection.selected);
                });
        });
    plots.open = open;
    Ok(())
}

fn lineage(ui: &mut egui::Ui, points: &[Picked]) {
    ui.label(format!(
        "The picked robot of each generation on this branch ({} so far)",
        points.len()
    ));
    let series = |f: fn(&Picked) -> Option<f64>| -> Vec<[f64; 2]> {
        points
            .iter()
            .filter_map(|p| Some([p.generation, f(p)?]))
            .collect()
    };
    Plot::new("lineage size")
        .height(PLOT_HEIGHT / 1.5)
        .legend(Legend::default())
        .x_axis_label("generation")
        .show(ui, |plot| {
            marked_line(plot, "size (blocks)", series(|p| Some(p.size)));
        });
    Plot::new("lineage measures")
        .height(PLOT_HEIGHT)
        .legend(Legend::default())
        .x_axis_label("generation")
        .include_y(0.0)
        .include_y(1.0)
        .show(ui, |plot| {
            for (name, values) in [
                ("symmetry", series(|p| Some(p.symmetry))),
                ("regularity", series(|p| Some(p.regularity))),
                ("trial displacement (m)", series(|p| p.trial_m)),
            ] {
                marked_line(plot, name, values);
            }
        });
}

/// A line through `values` with each value marked.
fn marked_line(plot: &mut egui_plot::PlotUi, name: &str, values: Vec<[f64; 2]>) {
    plot.line(Line::new(name, PlotPoints::from(values.clone())));
    plot.points(Points::new(name, PlotPoints::from(values)).radius(3.0));
}

fn live(ui: &mut egui::Ui, cards: &Cards) {
    ui.label(
        "This generation: displacement since t = 5 s of each robot's centre of mass (on push, of its ball)",
    );
    Plot::new("live displacement")
        .height(PLOT_HEIGHT)
        .legend(Legend::default())
        .x_axis_label("s")
        .y_axis_label("m")
        .show(ui, |plot| {
            for (slot, card) in cards.robots.iter().filter(|(_, c)| !c.trace.is_empty()) {
                plot.line(Line::new(
                    format!("robot {}", slot + 1),
                    PlotPoints::from(card.trace.clone()),
                ));
            }
        });
}

/// The fitness curves of the automated runs that made generations of this branch.
fn automated(ui: &mut egui::Ui, session: &Session) {
    let runs: Vec<(u32, &SearchRecord)> = session
        .path(session.current)
        .into_iter()
        .filter_map(|node| match &session.nodes[node].origin {
            Origin::Searched { run, .. } => Some((session.nodes[node].generation, run)),
            _ => None,
        })
        .collect();
    if runs.is_empty() {
        ui.label("No automated run (A) made a generation of this branch yet.");
        return;
    }
    ui.label("Automated runs of this branch: the survivors' best (solid) and median (dashed) fitness");
    Plot::new("automated runs")
        .height(PLOT_HEIGHT)
        .legend(Legend::default())
        .x_axis_label("evaluations")
        .include_y(0.0)
        .show(ui, |plot| {
            for (k, (generation, run)) in runs.iter().enumerate() {
                let colour = hue(k);
                let name = format!("gen {generation}: {}", run.plan.fitness.name());
                let series = |f| series(&run.curve, f);
                plot.line(Line::new(name.clone(), series(|p| p.best)).color(colour));
                plot.line(
                    Line::new(name, series(|p| p.median))
                        .color(colour)
                        .style(LineStyle::dashed_loose()),
                );
            }
        });
}

/// The `k`th of a run of colours that stay apart (golden-ratio steps round the hue circle).
fn hue(k: usize) -> egui::Color32 {
    egui::ecolor::Hsva::new((k as f32 * 0.618_034).fract(), 0.85, 0.9, 1.0).into()
}

/// Hinges drawn at most, so the legend stays readable.
const HINGES_SHOWN: usize = 4;

fn hinges(ui: &mut egui::Ui, cards: &Cards, selected: Option<usize>) {
    let Some((slot, card)) = selected.and_then(|s| Some((s, cards.robots.get(&s)?))) else {
        ui.label("Select a robot to see its hinges' targets and angles.");
        return;
    };
    ui.label(format!(
        "Robot {}, {} controller: each actuated hinge's target (dashed) and angle, rad{}",
        slot + 1,
        card.controller,
        if card.hinges.len() > HINGES_SHOWN {
            format!(" (the first {HINGES_SHOWN} of {})", card.hinges.len())
        } else {
            String::new()
        }
    ));
    Plot::new("hinge targets")
        .height(PLOT_HEIGHT)
        .legend(Legend::default())
        .x_axis_label("s")
        .y_axis_label("rad")
        .include_y(-1.1)
        .include_y(1.1)
        .show(ui, |plot| {
            for (k, (hinge, trace)) in card.hinges.iter().take(HINGES_SHOWN).enumerate() {
                let colour = hue(k);
                let name = format!("hinge {hinge}");
                plot.line(
                    Line::new(name.clone(), PlotPoints::from(trace.targets.clone()))
                        .color(colour)
                        .style(LineStyle::dashed_loose()),
                );
                plot.line(Line::new(name, PlotPoints::from(trace.angles.clone())).color(colour));
            }
        });
}

/// The same hinges' body senses, in their colours: the angle sense solid, touch dotted, the
/// neighbours' signals dashed. Only a sensing hinge has any.
fn senses(ui: &mut egui::Ui, cards: &Cards, selected: Option<usize>) {
    let Some(card) = selected.and_then(|s| cards.robots.get(&s)) else {
        return;
    };
    let shown: Vec<_> = card.hinges.iter().take(HINGES_SHOWN).collect();
    if shown.iter().all(|(_, trace)| trace.senses.angle.is_empty()) {
        return;
    }
    ui.label("What they sensed, 0 to 1: angle (solid), touch (dotted), neighbours' signals (dashed)");
    Plot::new("hinge senses")
        .height(PLOT_HEIGHT)
        .legend(Legend::default())
        .x_axis_label("s")
        .include_y(0.0)
        .include_y(1.0)
        .show(ui, |plot| {
            for (k, (hinge, trace)) in shown.into_iter().enumerate() {
                let colour = hue(k);
                let senses = &trace.senses;
                // One name for the three lines: one legend entry per hinge, as in the plot above.
                let name = format!("hinge {hinge}");
                for (values, style) in [
                    (&senses.angle, LineStyle::Solid),
                    (&senses.touch, LineStyle::dotted_dense()),
                    (&senses.neighbours, LineStyle::dashed_dense()),
                ] {
                    let line = Line::new(name.clone(), PlotPoints::from(values.clone()));
                    plot.line(line.color(colour).style(style));
                }
            }
        });
}
