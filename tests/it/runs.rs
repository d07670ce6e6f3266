//! Batch runs: the flags a run raises, the rows it reports and the rule that picks by them.

use std::f32::consts::FRAC_PI_3;
use watchmaker::breeding::{Pick, Population, Settings};
use watchmaker::model::Controller;
use watchmaker::runs::headless::{self, Options};
use watchmaker::sim::monitor::RobotMeasure;
use watchmaker::sim::solver::SolverEffort;

fn run_row(displacement_m: f32, worst_stop_excess_rad: f32) -> watchmaker::runs::rows::RunRow {
    watchmaker::runs::rows::RunRow {
        hinges: 1,
        locked_hinges: vec![],
        segments: 2,
        displacement_m,
        ball_displacement_m: None,
        core: [0.0; 3],
        centre_of_mass: [0.0; 3],
        max_abs_angle_rad: vec![Some(FRAC_PI_3 + worst_stop_excess_rad)],
        unstable: false,
        unstable_at_s: None,
        worst_stop_excess_rad,
        past_stops: worst_stop_excess_rad > 0.05,
        widest_anchor_gap_m: 0.0,
        joints_apart: false,
    }
}

#[test]
fn a_robot_whose_hinge_passed_its_stop_is_flagged_and_wins_farthest_only_when_all_did() {
    let mut within = RobotMeasure::default();
    within.max_abs_angle = vec![Some(FRAC_PI_3 + 0.04), None, Some(0.3)];
    assert!((within.worst_stop_excess_rad() - 0.04).abs() < 1e-6);
    assert!(!within.past_stops(), "0.04 rad past is within the tolerance");
    let mut past = RobotMeasure::default();
    past.max_abs_angle = vec![Some(0.2), Some(FRAC_PI_3 + 0.3)];
    assert!(past.past_stops());
    assert!((past.worst_stop_excess_rad() - 0.3).abs() < 1e-6);
    assert_eq!(RobotMeasure::default().worst_stop_excess_rad(), 0.0);

    use watchmaker::breeding::{Pick, pick};
    let rows = [run_row(0.5, 0.3), run_row(0.2, 0.0), run_row(0.3, 0.01)];
    assert_eq!(pick(Pick::Farthest, &rows, 1), 2, "the farthest honest robot");
    let all_past = [run_row(0.5, 0.3), run_row(0.7, 0.2)];
    assert_eq!(
        pick(Pick::Farthest, &all_past, 1),
        1,
        "the farthest when every one passed"
    );
    let mut table = Vec::new();
    let row = |slot, run| watchmaker::runs::rows::RobotRow {
        run: Some(run),
        ..watchmaker::runs::rows::RobotRow::of(slot, &Population::random(Settings::default()).robots()[slot])
    };
    watchmaker::cli::headless::write_runs(&mut table, &[row(0, rows[0].clone()), row(1, rows[1].clone())], 1)
        .unwrap();
    let table = String::from_utf8(table).unwrap();
    assert!(table.contains("joints"), "{table}");
    assert!(table.lines().nth(1).unwrap().contains("0.30 rad past"), "{table}");
    assert!(table.lines().nth(2).unwrap().contains(" ok "), "{table}");
    let mut apart = RobotMeasure::default();
    apart.widest_anchor_gap_m = 0.026;
    assert!(apart.joints_apart() && apart.joints_gave_way() && !apart.past_stops());
}

/// Seed 1's farthest lineage under `controller`, 8 generations of 20 s, picked as `headless
/// --pick farthest` picks: the robots selection for movement breeds must keep their joints
/// (SPEC 5's stops, 0.05 rad; anchors, 1 cm). None of up to 40 joints may be flagged, and at
/// most three in all.
fn the_farthest_lineage_of_seed_1_keeps_its_joints(controller: Controller) {
    let dir = crate::Scratch::new(&format!("runs-farthest-lineage-{controller:?}"));
    let options = Options {
        settings: Settings {
            controller,
            ..Settings::default()
        },
        generations: 8,
        seconds: 20.0,
        pick: Pick::Farthest,
        out: dir.path().join("o"),
        genomes: Vec::new(),
        threads: watchmaker::sim::cores(),
        effort: SolverEffort::Rule,
        progress: false,
    };
    let run = headless::run(&options, |_| {}).unwrap();
    let mut flagged = Vec::new();
    for g in &run.generations {
        for r in &g.robots {
            let run = r.run.as_ref().unwrap();
            if run.joints_gave_way() || run.unstable {
                flagged.push((
                    g.generation,
                    r.robot,
                    r.morphology.joints,
                    run.worst_stop_excess_rad,
                ));
            }
        }
    }
    eprintln!("{controller:?}: flagged (generation, robot, joints, rad past): {flagged:?}");
    assert!(
        flagged.iter().all(|&(_, _, joints, _)| joints > 40),
        "{controller:?}: a robot of up to 40 joints gave way: {flagged:?}"
    );
    assert!(
        flagged.len() <= 3,
        "{controller:?}: {} flagged: {flagged:?}",
        flagged.len()
    );
}

#[test]
fn the_farthest_oscillator_lineage_of_seed_1_keeps_its_joints() {
    the_farthest_lineage_of_seed_1_keeps_its_joints(Controller::Oscillator);
}

#[test]
fn the_farthest_sine_lineage_of_seed_1_keeps_its_joints() {
    the_farthest_lineage_of_seed_1_keeps_its_joints(Controller::Sine);
}

#[test]
fn the_farthest_grn_lineage_of_seed_1_keeps_its_joints() {
    the_farthest_lineage_of_seed_1_keeps_its_joints(Controller::Grn);
}

/// A distance search of 4 robots a generation, two drops each, at the rule.
fn small_distance_search(
    settings: Settings,
    generations: u32,
    seconds: f64,
    threads: usize,
) -> watchmaker::runs::search::Search {
    use watchmaker::breeding::SearchPlan;
    use watchmaker::runs::search::{Fitness, Search};
    Search {
        settings,
        plan: SearchPlan {
            population: 4,
            generations,
            seconds,
            fitness: Fitness::Distance,
            drops: 2,
        },
        from: None,
        threads,
        effort: SolverEffort::Rule,
        prune: watchmaker::runs::search::Prune::Hopeless,
    }
}

/// The search `search` makes for 1 thread and for 2, each run to the end.
fn on_one_thread_and_two(
    search: &dyn Fn(usize) -> watchmaker::runs::search::Search,
) -> (
    watchmaker::runs::search::SearchState,
    watchmaker::runs::search::SearchState,
) {
    use watchmaker::runs::search::{Watch, run};
    let finished = |threads| run(&search(threads), &Watch::default(), None, |_| {}).unwrap();
    (finished(1), finished(2))
}

/// A child whose drops so far score at or below the mu-th parent is not run on: the search
/// runs fewer drops and keeps the very survivors, lines and files of one that runs every drop.
#[test]
fn stopping_a_hopeless_childs_drops_keeps_every_survivor_bit_for_bit() {
    use watchmaker::breeding::SearchPlan;
    use watchmaker::runs::search::{Prune, Watch, run};
    let settings = Settings {
        seed: 3,
        ..Settings::default()
    };
    let search = |prune| {
        let s = small_distance_search(settings, 3, 7.0, 2);
        let plan = SearchPlan { drops: 3, ..s.plan };
        watchmaker::runs::search::Search { plan, prune, ..s }
    };
    let finished = |prune| {
        let watch = Watch::default();
        let state = run(&search(prune), &watch, None, |_| {}).unwrap();
        (state, watch.drops.into_inner())
    };
    let (pruned, pruned_drops) = finished(Prune::Hopeless);
    let (every, every_drops) = finished(Prune::Never);
    assert!(
        pruned_drops < every_drops,
        "{pruned_drops} drops against {every_drops}"
    );
    assert_eq!(pruned.lines, every.lines);
    assert_eq!(pruned.archive, every.archive);
    let kept = |state: &watchmaker::runs::search::SearchState| -> Vec<_> {
        let survivors = state.survivors.iter();
        survivors
            .map(|r| {
                (
                    r.individual.genome.fingerprint(),
                    r.fitness.to_bits(),
                    r.distance_m.to_bits(),
                    r.born,
                )
            })
            .collect()
    };
    assert_eq!(kept(&pruned), kept(&every));
    let record = |state: &watchmaker::runs::search::SearchState, prune| state.record(&search(prune), "run");
    assert_eq!(record(&pruned, Prune::Hopeless), record(&every, Prune::Never));
}

/// A search gives the same curve and survivors on one thread and on two; its leader's
/// distance fitness is the smaller displacement of its two drops (the second turned by half
/// a turn and solved twice as hard) at four times the rule's effort, bit for bit as the
/// robot runs alone, and not what the rule gives.
#[test]
fn evolution_is_the_same_on_any_number_of_threads_and_scores_distance_by_the_sim() {
    let settings = Settings {
        seed: 5,
        ..Settings::default()
    };
    let search = |threads| small_distance_search(settings, 2, 7.0, threads);
    let (one, two) = on_one_thread_and_two(&search);
    assert_eq!(one.lines, two.lines);
    assert_eq!(
        one.lines.iter().map(|l| l.evaluations).collect::<Vec<_>>(),
        [4, 8, 12]
    );
    for (a, b) in one.survivors.iter().zip(&two.survivors) {
        assert_eq!(
            (a.individual.genome.fingerprint(), a.fitness.to_bits()),
            (b.individual.genome.fingerprint(), b.fitness.to_bits())
        );
    }
    // Its distance is the smaller of its two drops at fourfold the rule, the second turned
    // by half a turn and solved with twice those passes.
    let best = &one.survivors[0];
    assert!(best.confirmed, "the leader is confirmed");
    let drop = |turn: f32, effort: SolverEffort| {
        let alone = Population::from_individuals(search(1).settings, vec![best.individual.clone()]);
        let mut app = watchmaker::sim::headless_app_on(alone, 1);
        app.insert_resource(watchmaker::sim::arena::DropTurn(turn));
        app.insert_resource(effort);
        watchmaker::sim::run_steps(&mut app, watchmaker::sim::physics::steps_in(7.0));
        let (_, m) = watchmaker::sim::monitor::measured_robots(app.world_mut())[0];
        f64::from(m.displacement_m)
    };
    let rule = watchmaker::sim::solver::Solver::by_rule(&watchmaker::sim::assembly::Assembly::of(
        &best.individual.body_plan,
    ));
    let unturned = drop(0.0, SolverEffort::Fixed(rule.fourfold()));
    let turned = drop(
        std::f32::consts::PI,
        SolverEffort::Fixed(rule.fourfold().with_twice_the_passes()),
    );
    assert_ne!(
        unturned.to_bits(),
        turned.to_bits(),
        "a turned drop is another trajectory"
    );
    assert_eq!(best.distance_m.to_bits(), unturned.min(turned).to_bits());
    let by_rule = drop(0.0, SolverEffort::Rule).min(drop(
        std::f32::consts::PI,
        SolverEffort::Fixed(rule.with_twice_the_passes()),
    ));
    assert_ne!(
        by_rule.to_bits(),
        best.distance_m.to_bits(),
        "the rule's measure is replaced"
    );
    assert!(
        one.lines.windows(2).all(|w| w[1].best >= w[0].best),
        "(mu + lambda) keeps the best"
    );
}

/// SPEC 12's closed loop in a search: a Sensing run gives the same curve and survivors on
/// one thread and on two, and its robots move.
#[test]
fn a_sensing_evolution_is_the_same_on_one_thread_and_two() {
    use watchmaker::runs::search;
    let settings = Settings {
        seed: 3,
        controller: Controller::Sensing,
        ..Settings::default()
    };
    let (one, two) = on_one_thread_and_two(&|threads| small_distance_search(settings, 1, 8.0, threads));
    assert_eq!(one.lines, two.lines);
    let key = |r: &search::Evaluated| (r.individual.genome.fingerprint(), r.fitness.to_bits());
    assert_eq!(
        one.survivors.iter().map(key).collect::<Vec<_>>(),
        two.survivors.iter().map(key).collect::<Vec<_>>()
    );
    assert!(one.survivors[0].fitness > 0.0, "{:?}", one.lines);
}

/// A robot kept after every draw failed the viability filter (here none can pass: no body of
/// these parameters reaches 1 000 blocks) is not run and scores nothing, so it can neither
/// lead a distance search nor join a novelty search's archive.
#[test]
fn a_robot_kept_non_viable_is_not_run_and_leads_no_search() {
    use watchmaker::model::Viability;
    use watchmaker::runs::search::{Fitness, Watch, run};
    let settings = Settings {
        seed: 2,
        viability: Viability {
            min_blocks: 1000,
            ..Viability::default()
        },
        ..Settings::default()
    };
    for fitness in [Fitness::Distance, Fitness::Novelty] {
        let mut search = small_distance_search(settings, 1, 8.0, 1);
        search.plan.fitness = fitness;
        let done = run(&search, &Watch::default(), None, |_| {}).unwrap();
        for r in &done.survivors {
            assert!(!r.individual.viable, "{fitness:?}: every draw fails the filter");
            assert_eq!(
                (r.distance_m, r.fitness, r.confirmed),
                (0.0, 0.0, false),
                "{fitness:?}: a robot kept non-viable ran or scored"
            );
        }
        assert!(
            done.lines.iter().all(|l| l.best == 0.0 && l.archive == 0),
            "{fitness:?}: {:?}",
            done.lines
        );
    }
}
