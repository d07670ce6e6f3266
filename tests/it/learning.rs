//! Learning a gait (SPEC 14): CMA-ES behaves as Hansen's does, and `learn` learns, resumes
//! and reproduces what it scored.

use rand::RngExt;
use watchmaker::model::{CmaEs, seeded_rng};

fn sphere(x: &[f64]) -> f64 {
    x.iter().map(|v| v * v).sum()
}

fn rosenbrock(x: &[f64]) -> f64 {
    x.windows(2)
        .map(|w| 100.0 * (w[0] * w[0] - w[1]).powi(2) + (w[0] - 1.0).powi(2))
        .sum()
}

/// Evaluations until a sample's cost is below 1e-8, from the start of Hansen's tutorial code
/// (purecmaes.m: x0 uniform in [0, 1)^10, sigma0 = 0.3), counted in whole generations as
/// pycma counts them; `budget` if it never gets there.
fn evaluations_to_target(f: fn(&[f64]) -> f64, seed: u64, budget: u64) -> u64 {
    let mut rng = seeded_rng(seed);
    let x0: Vec<f64> = (0..10).map(|_| rng.random::<f64>()).collect();
    let mut cma = CmaEs::new(x0, 0.3, seed);
    let mut evaluations = 0;
    while evaluations < budget {
        let samples = cma.ask();
        let costs: Vec<f64> = samples.points.iter().map(|x| f(x)).collect();
        evaluations += costs.len() as u64;
        if costs.iter().any(|&c| c < 1e-8) {
            return evaluations;
        }
        cma.tell(&samples, &costs).unwrap();
    }
    budget
}

fn median(mut v: Vec<u64>) -> u64 {
    v.sort();
    v[v.len() / 2]
}

/// The references, median evaluations over seeds 1 to 11 to reach f < 1e-8 from the same
/// start, measured with pycma 4.6.0 by tests/data/cmaes_reference.py: its `purecma` (Hansen's
/// tutorial code in Python, which this implements) and its full `CMAEvolutionStrategy` with
/// default options (active CMA and the rest). Sphere: 1 330 and 1 270; Rosenbrock: 5 470 and
/// 4 710 (one purecma seed of the 11 ended in Rosenbrock's local minimum).
const SPHERE_PURECMA: u64 = 1330;
const SPHERE_PYCMA: u64 = 1270;
const ROSENBROCK_PURECMA: u64 = 5470;
const ROSENBROCK_PYCMA: u64 = 4710;

fn within_a_quarter(got: u64, reference: u64) -> bool {
    (got as f64 - reference as f64).abs() <= 0.25 * reference as f64
}

#[test]
fn cma_es_reaches_the_sphere_and_rosenbrock_targets_in_pycmas_evaluations() {
    let seeds = 1..=11;
    let sphere_median = median(
        seeds
            .clone()
            .map(|s| evaluations_to_target(sphere, s, 100_000))
            .collect(),
    );
    let rosenbrock_median = median(
        seeds
            .map(|s| evaluations_to_target(rosenbrock, s, 100_000))
            .collect(),
    );
    eprintln!("median evaluations to 1e-8: sphere {sphere_median}, rosenbrock {rosenbrock_median}");
    for (name, got, references) in [
        ("sphere", sphere_median, [SPHERE_PURECMA, SPHERE_PYCMA]),
        (
            "rosenbrock",
            rosenbrock_median,
            [ROSENBROCK_PURECMA, ROSENBROCK_PYCMA],
        ),
    ] {
        for reference in references {
            assert!(
                within_a_quarter(got, reference),
                "{name}: median {got} evaluations, pycma's {reference}"
            );
        }
    }
}

#[test]
fn the_same_seed_draws_the_same_samples_on_any_pool() {
    let draw = |threads| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let mut cma = CmaEs::new(vec![0.5; 7], 0.25, 42);
            let mut all = Vec::new();
            for _ in 0..5 {
                let samples = cma.ask();
                let costs: Vec<f64> = samples.points.iter().map(|x| rosenbrock(x)).collect();
                cma.tell(&samples, &costs).unwrap();
                all.push(samples);
            }
            all
        })
    };
    assert_eq!(draw(1), draw(2));
}

mod learn {
    use crate::Scratch;
    use crate::cli::{ok, run_folder, running_until, stderr, watchmaker};
    use std::fs;
    use std::path::Path;
    use std::process::{Command, Stdio};
    use watchmaker::files;
    use watchmaker::sim::assembly::Assembly;
    use watchmaker::sim::solver::Solver;

    /// Robot 6 of seed 4's generation 0: seven blocks, three actuated hinges.
    fn three_hinges(dir: &Path) -> String {
        ok(&watchmaker(&["population", "--seed", "4", "--out", "g"], dir));
        let robot = "g/gen0-robot6.ron";
        let saved = files::load(&dir.join(robot)).unwrap();
        assert_eq!(saved.body_plan().actuated_hinges(), 3);
        robot.into()
    }

    fn args<'a>(robot: &'a str, out: &'a str, threads: &'a str) -> Vec<&'a str> {
        vec![
            "learn",
            robot,
            "--evaluations",
            "60",
            "--seconds",
            "8",
            "--drops",
            "2",
            "--threads",
            threads,
            "--out",
            out,
        ]
    }

    /// The `best` column of learning.csv.
    fn bests(dir: &Path) -> Vec<f64> {
        let text = fs::read_to_string(dir.join("learning.csv")).unwrap();
        let mut lines = text.lines();
        assert_eq!(lines.next(), Some("evaluations,best,median,sigma"));
        lines
            .map(|l| l.split(',').nth(1).unwrap().parse().unwrap())
            .collect()
    }

    /// A learning of a three-hinge robot for 63 tries (seven generations of nine): its best
    /// never falls; learned.ron run again by `effort` on the learning's drops at the effort
    /// that confirmed the best gives the recorded distance to the bit; one thread or two
    /// write the same files; killed with SIGKILL part way, the same command finishes with the
    /// very files of a learning never stopped, and a third time leaves them alone.
    #[test]
    fn a_learned_gait_never_falls_reproduces_its_distance_and_resumes_to_the_same_bytes() {
        let dir = Scratch::new(&format!("learn-{}", line!()));
        let robot = three_hinges(dir.path());
        let said = ok(&watchmaker(&args(&robot, "two", "2"), dir.path()));
        assert!(said.contains("learned gait: "), "{said}");
        let best = bests(&dir.path().join("two"));
        assert_eq!(best.len(), 7);
        assert!(best.windows(2).all(|w| w[1] >= w[0]), "the best fell: {best:?}");
        let learned = files::load(&dir.path().join("two/learned.ron")).unwrap();
        let gait = learned.gait.clone().expect("learned.ron carries its gait");
        assert_eq!(gait.hinges.len(), 3);
        assert_eq!(learned.format_version, 6);
        let fourfold = watchmaker::sim::solver::SolverEffort::Fixed(
            Solver::by_rule(&Assembly::of(&learned.body_plan())).fourfold(),
        );
        let solver = fourfold.to_string();
        let rows = ok(&watchmaker(
            &[
                "effort",
                "two/learned.ron",
                "--robot",
                "1.1",
                "--solver",
                &solver,
                "--drops",
                "2",
                "--seconds",
                "8",
                "--json",
            ],
            dir.path(),
        ));
        let rows: serde_json::Value = serde_json::from_str(&rows).unwrap();
        let rows = rows.as_array().unwrap();
        assert_eq!(rows.len(), 2, "two drops of robot 1");
        let distance = rows
            .iter()
            .map(|r| r["displacement_m"].as_f64().unwrap() as f32 as f64)
            .fold(f64::INFINITY, f64::min);
        assert!(rows.iter().all(|r| r["unstable"] == false));
        assert_eq!(
            distance.to_bits(),
            best[6].to_bits(),
            "{distance} against {}",
            best[6]
        );

        let control = ok(&watchmaker(&["control", "two/learned.ron", "--json"], dir.path()));
        let control: serde_json::Value = serde_json::from_str(&control).unwrap();
        assert_eq!(control["gait"]["period_s"].as_f64(), Some(gait.period_s));
        let tick = |t: f64| (t * 20.0).round() as usize;
        for h in &gait.hinges {
            let targets = &control["hinges"][h.hinge]["targets_rad"];
            let t = 5.0 + 0.35;
            let want = h.amplitude * (2.0 * std::f64::consts::PI * 0.35 / gait.period_s + h.phase).sin();
            assert!(
                (targets[tick(0.35)].as_f64().unwrap() - want).abs() < 1e-9,
                "hinge {} at {t} s",
                h.hinge
            );
        }
        ok(&watchmaker(
            &["export", "two/learned.ron", "--out", "bundle"],
            dir.path(),
        ));
        let blueprint = fs::read_to_string(dir.path().join("bundle/learned-blueprint.json")).unwrap();
        assert!(blueprint.contains("\"gait\""), "the blueprint names the gait");
        assert!(
            dir.path().join("bundle/learned-targets.csv").exists(),
            "its own period is tabled"
        );

        ok(&watchmaker(&args(&robot, "one", "1"), dir.path()));
        assert_eq!(
            run_folder(&dir.path().join("one")),
            run_folder(&dir.path().join("two"))
        );

        let cut = dir.path().join("cut");
        let mut command = Command::new(env!("CARGO_BIN_EXE_watchmaker"));
        command.args(args(&robot, "cut", "2")).current_dir(dir.path());
        command.stdout(Stdio::null()).stderr(Stdio::null());
        let mut child = running_until(command, &cut.join("state.ron"), "evaluations: 27,");
        child.kill().unwrap();
        child.wait().unwrap();
        assert!(!cut.join("learned.ron").exists());
        let resumed = watchmaker(&args(&robot, "cut", "2"), dir.path());
        assert!(
            stderr(&resumed).contains("resuming after generation 3"),
            "{}",
            stderr(&resumed)
        );
        assert_eq!(
            ok(&resumed),
            said,
            "the lines it prints, the earlier ones again first"
        );
        assert_eq!(run_folder(&cut), run_folder(&dir.path().join("two")));
        let again = ok(&watchmaker(&args(&robot, "cut", "2"), dir.path()));
        assert!(again.contains("left alone"), "{again}");
        assert_eq!(run_folder(&cut), run_folder(&dir.path().join("two")));
    }

    /// What cannot be learned is refused in one line, naming what is wrong.
    #[test]
    fn a_learning_that_cannot_work_is_refused_in_one_line() {
        let dir = Scratch::new(&format!("learn-{}", line!()));
        let robot = three_hinges(dir.path());
        for (extra, says) in [
            (vec!["--seconds", "4"], "settle"),
            (vec!["--evaluations", "0"], "evaluations"),
            (vec!["--drops", "0"], "drops"),
            (vec!["--task", "stairs"], "stairs"),
            (vec!["--robot", "0.3"], "session"),
        ] {
            let mut a = vec!["learn", robot.as_str()];
            a.extend(extra);
            let out = watchmaker(&a, dir.path());
            let e = stderr(&out);
            let first = e.lines().next().unwrap_or_default();
            assert!(!out.status.success() && !e.contains("panicked"), "{e}");
            assert!(first.contains("error") && first.contains(says), "{says}: {e}");
        }
        let out = watchmaker(&["learn", "missing.ron"], dir.path());
        assert!(!out.status.success() && stderr(&out).contains("missing.ron"));
    }
}
