//! The `watchmaker` binary, run as a user would: its output, its files, its errors.

use crate::Scratch;
use std::fs;
use std::io::Write;
use std::path::Path;
use std::process::{Command, Output, Stdio};

pub(crate) fn watchmaker(args: &[&str], dir: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_watchmaker"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("the binary runs")
}

fn with_stdin(args: &[&str], dir: &Path, input: &[u8]) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_watchmaker"))
        .args(args)
        .current_dir(dir)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    child.stdin.take().unwrap().write_all(input).unwrap();
    child.wait_with_output().unwrap()
}

pub(crate) fn ok(out: &Output) -> String {
    assert!(
        out.status.success(),
        "failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout.clone()).unwrap()
}

pub(crate) fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

#[test]
fn random_genome_then_develop_is_byte_identical_twice() {
    let dir = Scratch::new(&format!("cli-{}", line!()));
    let genome = ok(&watchmaker(
        &["random-genome", "--seed", "1", "--json"],
        dir.path(),
    ));
    fs::write(dir.path().join("g.json"), &genome).unwrap();
    let a = watchmaker(&["develop", "g.json", "--json"], dir.path());
    let b = watchmaker(&["develop", "g.json", "--json"], dir.path());
    assert_eq!(ok(&a), ok(&b));
    let doc: serde_json::Value = serde_json::from_str(&ok(&a)).unwrap();
    assert!(!doc["blocks"].as_array().unwrap().is_empty());
    assert!(doc["steps"].is_array());
    // Same seed, same genome, byte for byte.
    assert_eq!(
        genome,
        ok(&watchmaker(
            &["random-genome", "--seed", "1", "--json"],
            dir.path()
        ))
    );
}

#[test]
fn develop_prints_the_figure_6_table() {
    let dir = Scratch::new(&format!("cli-{}", line!()));
    let genome = ok(&watchmaker(&["random-genome", "--seed", "1"], dir.path()));
    let out = ok(&with_stdin(&["develop", "-"], dir.path(), genome.as_bytes()));
    assert!(out.contains("blocks: "), "{out}");
    assert!(out.contains("bounding box: "), "{out}");
    let table: Vec<&str> = out
        .lines()
        .skip_while(|l| !l.trim_start().starts_with("step"))
        .collect();
    assert!(table.len() >= 2, "{out}");
    assert!(table[1].contains("Birth"), "{out}");
}

#[test]
fn steps_and_stems_on_the_command_line_change_the_growth() {
    let dir = Scratch::new(&format!("cli-{}", line!()));
    let genome = ok(&watchmaker(&["random-genome", "--seed", "4"], dir.path()));
    fs::write(dir.path().join("g.ron"), &genome).unwrap();
    let short = ok(&watchmaker(
        &["develop", "g.ron", "--json", "--steps", "1"],
        dir.path(),
    ));
    let doc: serde_json::Value = serde_json::from_str(&short).unwrap();
    assert_eq!(doc["max_steps"], 1);
    assert!(doc["steps"].as_array().unwrap().len() <= 1);
    let bad = watchmaker(&["develop", "g.ron", "--steps", "0"], dir.path());
    assert!(!bad.status.success());
    assert!(
        stderr(&bad).contains("max_steps = 0 is outside 1..=200"),
        "{}",
        stderr(&bad)
    );
}

#[test]
fn mutate_writes_a_different_genome_with_its_provenance() {
    let dir = Scratch::new(&format!("cli-{}", line!()));
    fs::write(
        dir.path().join("p.ron"),
        ok(&watchmaker(&["random-genome", "--seed", "2"], dir.path())),
    )
    .unwrap();
    let out = watchmaker(
        &["mutate", "p.ron", "--seed", "5", "-o", "child.json"],
        dir.path(),
    );
    ok(&out);
    let child: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(dir.path().join("child.json")).unwrap()).unwrap();
    assert_eq!(child["provenance"]["parent"], "p.ron");
    assert_eq!(child["provenance"]["generation"], 1);
    assert_eq!(child["provenance"]["mutation_rate"], 0.1);
    // Writing again never replaces the first child.
    let again = watchmaker(
        &["mutate", "p.ron", "--seed", "6", "-o", "child.json"],
        dir.path(),
    );
    ok(&again);
    assert!(stderr(&again).contains("child-1.json"), "{}", stderr(&again));
    assert!(dir.path().join("child-1.json").exists());
    let bad_rate = watchmaker(&["mutate", "p.ron", "--seed", "5", "--rate", "2"], dir.path());
    assert!(!bad_rate.status.success());
    assert!(
        stderr(&bad_rate).contains("mutation rate 2.0 is outside"),
        "{}",
        stderr(&bad_rate)
    );
}

#[test]
fn convert_round_trips_and_never_overwrites() {
    let dir = Scratch::new(&format!("cli-{}", line!()));
    let ron = ok(&watchmaker(&["random-genome", "--seed", "3"], dir.path()));
    fs::write(dir.path().join("a.ron"), &ron).unwrap();
    ok(&watchmaker(&["convert", "a.ron", "b.json"], dir.path()));
    ok(&watchmaker(&["convert", "b.json", "c.ron"], dir.path()));
    assert_eq!(fs::read_to_string(dir.path().join("c.ron")).unwrap(), ron);
    let json = fs::read_to_string(dir.path().join("b.json")).unwrap();
    assert_eq!(
        json,
        ok(&watchmaker(
            &["random-genome", "--seed", "3", "--json"],
            dir.path()
        ))
    );
    ok(&watchmaker(&["convert", "b.json", "a.ron"], dir.path()));
    assert_eq!(
        fs::read_to_string(dir.path().join("a.ron")).unwrap(),
        ron,
        "a.ron untouched"
    );
    assert!(dir.path().join("a-1.ron").exists());
    let bad = watchmaker(&["convert", "a.ron", "out.txt"], dir.path());
    assert!(!bad.status.success() && stderr(&bad).contains(".ron or .json"));
}

#[test]
fn population_lists_nine_viable_robots() {
    let dir = Scratch::new(&format!("cli-{}", line!()));
    let out = ok(&watchmaker(&["population", "--seed", "1"], dir.path()));
    let rows: Vec<&str> = out.lines().skip(2).collect();
    assert_eq!(rows.len(), 9, "{out}");
    let doc: serde_json::Value = serde_json::from_str(&ok(&watchmaker(
        &["population", "--seed", "1", "--json", "--out", "gen"],
        dir.path(),
    )))
    .unwrap();
    let robots = doc["robots"].as_array().unwrap();
    assert_eq!(robots.len(), 9);
    for r in robots {
        assert!(r["actuated_hinges"].as_u64().unwrap() >= 1);
        assert!(r["counts"]["noop"].as_u64().unwrap() + r["counts"]["hinge"].as_u64().unwrap() >= 1);
        assert_eq!(r["viable"], true);
    }
    for k in 1..=9 {
        let saved = dir.path().join(format!("gen/gen0-robot{k}.ron"));
        let summary = ok(&watchmaker(
            &["develop", saved.to_str().unwrap(), "--json"],
            dir.path(),
        ));
        let doc: serde_json::Value = serde_json::from_str(&summary).unwrap();
        assert_eq!(
            doc["actuated_hinges"],
            robots[k - 1]["actuated_hinges"],
            "robot {k} grows again the same"
        );
        assert_eq!(
            doc["morphology"],
            robots[k - 1]["morphology"],
            "robot {k}'s measures"
        );
        let symmetry = doc["morphology"]["symmetry"].as_f64().unwrap();
        assert!((0.0..=1.0).contains(&symmetry), "robot {k}: {symmetry}");
    }
}

#[test]
fn stats_reports_both_distributions_the_same_every_time() {
    let dir = Scratch::new(&format!("cli-{}", line!()));
    let args = ["stats", "--seed", "3", "--genomes", "40", "--json"];
    let (a, b) = (watchmaker(&args, dir.path()), watchmaker(&args, dir.path()));
    assert_eq!(ok(&a), ok(&b));
    assert!(stderr(&a).contains("40 genomes in"), "{}", stderr(&a));
    let doc: serde_json::Value = serde_json::from_str(&ok(&a)).unwrap();
    let all = &doc["all"];
    assert_eq!(all["bodies"], 40);
    let shapes = &all["shapes"];
    let classes = ["line", "flat", "three_d"].map(|c| shapes[c].as_u64().unwrap());
    assert_eq!(classes.iter().sum::<u64>(), 40);
    let viable = doc["viable"]["bodies"].as_u64().unwrap();
    assert!(viable <= 40);
    for d in all["distributions"].as_array().unwrap() {
        let q: Vec<f64> = d["quantiles"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_f64().unwrap())
            .collect();
        assert!(q.windows(2).all(|w| w[0] <= w[1]), "{d}");
        assert_eq!(
            d["histogram"]
                .as_array()
                .unwrap()
                .iter()
                .map(|c| c.as_u64().unwrap())
                .sum::<u64>(),
            40
        );
    }
    let text = ok(&watchmaker(
        &["stats", "--seed", "3", "--genomes", "40"],
        dir.path(),
    ));
    assert!(
        text.contains("== all, no filter: 40 bodies") && text.contains("symmetry: min"),
        "{text}"
    );
    let zero = watchmaker(&["stats", "--genomes", "0"], dir.path());
    assert_eq!(zero.status.code(), Some(2), "{}", stderr(&zero));
}

/// The seven bad files of the model issue, plus a few more a user could make.
#[test]
fn bad_files_give_one_line_naming_the_problem_and_no_panic() {
    let dir = Scratch::new(&format!("cli-{}", line!()));
    let good = ok(&watchmaker(&["random-genome", "--seed", "1"], dir.path()));
    let json = ok(&watchmaker(
        &["random-genome", "--seed", "1", "--json"],
        dir.path(),
    ));
    let doc: serde_json::Value = serde_json::from_str(&json).unwrap();
    let edited = |f: &dyn Fn(&mut serde_json::Value)| {
        let mut d = doc.clone();
        f(&mut d);
        serde_json::to_string_pretty(&d).unwrap()
    };
    let cases: Vec<(&str, String, &str)> = vec![
        (
            "truncated.ron",
            good[..good.len() / 3].to_string(),
            "truncated.ron: line ",
        ),
        (
            "tag64.json",
            edited(&|d| d["genome"]["proteins"][12]["enhancer"] = 64.into()),
            "proteins[12].enhancer = 64 is outside 0..=63",
        ),
        (
            "beta.json",
            edited(&|d| d["genome"]["beta"] = 7.0.into()),
            "beta = 7.0 is outside [0.5, 2.0]",
        ),
        (
            "short.json",
            edited(&|d| {
                d["genome"]["hormones"].as_array_mut().unwrap().pop();
            }),
            "hormones has 7743 checkpoints, expected exactly 7744",
        ),
        (
            "nan.ron",
            nan_checkpoint(&good),
            "hormones[0] = NaN is not a finite number in [-1, 1]",
        ),
        (
            "late.json",
            edited(&|d| d["genome"]["proteins"].as_array_mut().unwrap().swap(3, 20)),
            "the 9 output proteins must come first",
        ),
        (
            "newer.json",
            edited(&|d| d["format_version"] = 7.into()),
            "format_version 7 is newer than this Watchmaker reads (6)",
        ),
        (
            "tag300.json",
            edited(&|d| d["genome"]["proteins"][0]["id"] = 300.into()),
            "genome.proteins[0].id",
        ),
        (
            "garbage.ron",
            "\u{0}\u{1}not a genome".into(),
            "garbage.ron: line 1",
        ),
        (
            "controller.json",
            edited(&|d| d["controller"] = "Square".into()),
            "controller: unknown variant `Square`",
        ),
    ];
    for (name, text, expected) in cases {
        fs::write(dir.path().join(name), &text).unwrap();
        let out = watchmaker(&["develop", name], dir.path());
        let err = stderr(&out);
        assert!(!out.status.success(), "{name} was accepted");
        assert_eq!(out.status.code(), Some(1), "{name}: {err}");
        assert!(err.contains(expected), "{name}: expected {expected:?} in {err:?}");
        assert_eq!(err.lines().count(), 1, "{name}: one line, got {err:?}");
        assert!(!err.contains("panicked"), "{name}: {err}");
        assert!(out.stdout.is_empty());
    }
    let missing = watchmaker(&["develop", "no/such.ron"], dir.path());
    assert!(!missing.status.success() && stderr(&missing).contains("no/such.ron: no such file"));
}

fn nan_checkpoint(ron: &str) -> String {
    let start = ron.find("hormones: [").expect("hormones in the RON") + "hormones: [".len();
    let rest = &ron[start..];
    let value_start = start + rest.find(|c: char| c == '-' || c.is_ascii_digit()).unwrap();
    let value_end = value_start + ron[value_start..].find(',').unwrap();
    format!("{}NaN{}", &ron[..value_start], &ron[value_end..])
}

/// `headless --seed 1 --generations 2 --seconds 6`, then `extra`, into folder `out`.
fn two_generations(extra: &[&str], out: &str, dir: &Path) -> String {
    let mut args = vec!["headless", "--seed", "1", "--generations", "2", "--seconds", "6"];
    args.extend_from_slice(extra);
    args.extend(["--out", out]);
    ok(&watchmaker(&args, dir))
}

#[test]
fn headless_prints_the_same_tables_twice_and_saves_each_pick() {
    let dir = Scratch::new(&format!("cli-{}", line!()));
    let farthest = ["--pick", "farthest"];
    let first = two_generations(&farthest, "a", dir.path());
    let second = two_generations(&farthest, "b", dir.path());
    assert_eq!(first, second);
    assert_eq!(first.matches("\ngeneration ").count(), 2, "{first}");
    assert!(first.contains("picked robot"));
    for run in ["a", "b"] {
        let mut files: Vec<_> = fs::read_dir(dir.path().join(run))
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        files.sort();
        assert_eq!(
            files,
            [
                "gen0-robot6.ron",
                "gen1-robot7.ron",
                "headless.ron",
                "session.ron"
            ],
            "two picks, the run and the lineage"
        );
    }
    // A saved pick loads back and grows.
    ok(&watchmaker(&["develop", "a/gen1-robot7.ron"], dir.path()));
}

/// `headless --seed SEED --seconds 6 --generations G --out o`, run in `dir/within`.
fn headless_in(within: &str, generations: &str, seed: &str, dir: &Path) -> Command {
    let mut command = Command::new(env!("CARGO_BIN_EXE_watchmaker"));
    let args = [
        "headless",
        "--seed",
        seed,
        "--seconds",
        "6",
        "--generations",
        generations,
    ];
    command
        .args(args)
        .args(["--out", "o"])
        .current_dir(dir.join(within));
    fs::create_dir_all(dir.join(within)).unwrap();
    command
}

/// `headless` killed (SIGKILL) part way keeps the generations it finished; a second process
/// is refused the folder while another holds it; run again with another seed it is refused in
/// one line and the folder is untouched; the same command finishes with the very files and
/// tables of a run never interrupted; once finished it is left alone, and with more
/// `--generations` it breeds on as a longer run does. A cut or hostile `headless.ron`, and a
/// folder of other files, are refused.
#[test]
fn a_headless_run_killed_part_way_goes_on_to_the_same_bytes() {
    let dir = Scratch::new(&format!("cli-{}", line!()));
    let d = dir.path();
    let whole = ok(&headless_in("whole", "4", "4", d).output().unwrap());
    let longer = ok(&headless_in("longer", "5", "4", d).output().unwrap());
    let cut = d.join("cut/o");
    let mut command = headless_in("cut", "4", "4", d);
    command.stdout(Stdio::null()).stderr(Stdio::null());
    let mut child = running_until(command, &cut.join("headless.ron"), "generation: 1,");
    child.kill().unwrap();
    child.wait().unwrap();
    let held = fs::OpenOptions::new().write(true).open(cut.join("lock")).unwrap();
    held.lock().unwrap();
    let second = headless_in("cut", "4", "4", d).output().unwrap();
    assert!(
        !second.status.success() && stderr(&second).contains("is in use by"),
        "{}",
        stderr(&second)
    );
    drop(held);
    // The lock file holds the pid of whoever took the lock last: not the run's.
    let run_files = |folder: &Path| {
        let mut files = run_folder(folder);
        files.retain(|(name, _)| name != "lock");
        files
    };
    let kept = run_files(&cut);
    let refused = headless_in("cut", "4", "5", d).output().unwrap();
    let e = stderr(&refused);
    assert!(!refused.status.success() && e.lines().count() == 1, "{e}");
    assert!(e.contains("o/headless.ron") && e.contains("seed differs"), "{e}");
    assert!(run_files(&cut) == kept, "the folder is untouched");

    let resumed = headless_in("cut", "4", "4", d).output().unwrap();
    assert!(
        stderr(&resumed).contains("resuming after generation 1 from o"),
        "{}",
        stderr(&resumed)
    );
    assert_eq!(
        ok(&resumed),
        whole,
        "every generation's table, the earlier ones too"
    );
    let files = run_folder(&cut);
    assert!(files == run_folder(&d.join("whole/o")), "byte for byte");
    let again = headless_in("cut", "4", "4", d).output().unwrap();
    assert!(
        stderr(&again).contains("o: finished, left alone"),
        "{}",
        stderr(&again)
    );
    assert_eq!(ok(&again), whole);
    assert!(files == run_folder(&cut), "a finished run is left alone");
    assert_eq!(ok(&headless_in("cut", "5", "4", d).output().unwrap()), longer);
    assert!(
        run_folder(&cut) == run_folder(&d.join("longer/o")),
        "one more generation"
    );

    // A cut or a hostile headless.ron is refused in one line, never with a panic.
    let state = fs::read_to_string(cut.join("headless.ron")).unwrap();
    for bad in [
        &state[..state.len() / 2],
        &state.replacen("picked: ", "picked: 1000", 1),
    ] {
        fs::write(cut.join("headless.ron"), bad).unwrap();
        let out = headless_in("cut", "5", "4", d).output().unwrap();
        let e = stderr(&out);
        assert!(
            !out.status.success() && e.lines().count() == 1 && !e.contains("panicked"),
            "{e}"
        );
        assert!(e.contains("o/headless.ron"), "{e}");
    }

    fs::create_dir_all(d.join("other/o")).unwrap();
    fs::write(d.join("other/o/notes.txt"), "mine").unwrap();
    let other = headless_in("other", "3", "4", d).output().unwrap();
    let e = stderr(&other);
    assert!(
        !other.status.success() && e.lines().count() == 1 && e.contains("not a headless run's folder"),
        "{e}"
    );
    assert_eq!(fs::read_to_string(d.join("other/o/notes.txt")).unwrap(), "mine");
}

#[test]
fn headless_json_reads_back_and_names_the_pick() {
    let dir = Scratch::new(&format!("cli-{}", line!()));
    let out = ok(&watchmaker(
        &[
            "headless",
            "--seed",
            "3",
            "--seconds",
            "1",
            "--pick",
            "4",
            "--json",
            "--out",
            "o",
        ],
        dir.path(),
    ));
    let doc: serde_json::Value = serde_json::from_str(&out).unwrap();
    let g = &doc["generations"][0];
    assert_eq!(g["picked"], 4);
    assert_eq!(g["robots"].as_array().unwrap().len(), 9);
    assert!(g["robots"][0]["displacement_m"].is_number());
    assert!(dir.path().join("o/gen0-robot4.ron").is_file());

    let random = |out: &str| {
        let text = ok(&watchmaker(
            &[
                "headless",
                "--seed",
                "3",
                "--seconds",
                "0.5",
                "--pick",
                "random",
                "--json",
                "--out",
                out,
            ],
            dir.path(),
        ));
        serde_json::from_str::<serde_json::Value>(&text).unwrap()["generations"][0]["picked"].clone()
    };
    let picked = random("r1");
    assert!((1..=9).contains(&picked.as_u64().unwrap()));
    assert_eq!(picked, random("r2"), "a random pick is drawn from the seed");
}

#[test]
fn headless_refuses_bad_arguments_in_one_line() {
    let dir = Scratch::new(&format!("cli-{}", line!()));
    for (args, says) in [
        (vec!["--generations", "0"], "--generations 0 is outside"),
        (vec!["--seconds", "-1"], "--seconds -1 is outside"),
        (vec!["--pick", "10"], "not a robot 1..=9"),
        (vec!["--rate", "2"], "rate"),
    ] {
        let out = watchmaker(&[&["headless"][..], &args].concat(), dir.path());
        assert!(!out.status.success(), "{args:?} was accepted");
        assert!(stderr(&out).contains(says), "{args:?}: {}", stderr(&out));
        assert!(!stderr(&out).contains("panicked"));
    }
}

#[test]
fn gui_refuses_bad_arguments_before_opening_a_window() {
    let dir = Scratch::new(&format!("cli-{}", line!()));
    for (args, code, says) in [
        (vec!["--select", "10"], 1, "--select 10: robots are 1..=9"),
        (vec!["--select", "0"], 1, "--select 0: robots are 1..=9"),
        (vec!["--select", "1", "--replay-step", "999"], 1, "grew in"),
        (
            vec!["--screenshot", "no/such/folder/a.png"],
            1,
            "no folder no/such/folder",
        ),
        (vec!["--screenshot", "a.jpg"], 1, "must end in .png"),
        (
            vec!["--screenshot", "a.png", "--after-frames", "0"],
            1,
            "--after-frames 0",
        ),
        (vec!["--replay-step", "3"], 2, "--select"),
        (vec!["--after-frames", "3"], 2, "--screenshot"),
    ] {
        let out = watchmaker(&[&["gui"][..], &args].concat(), dir.path());
        assert_eq!(out.status.code(), Some(code), "{args:?}: {}", stderr(&out));
        assert!(stderr(&out).contains(says), "{args:?}: {}", stderr(&out));
        assert!(!stderr(&out).contains("panicked"));
    }
    fs::write(dir.path().join("file"), "").unwrap();
    let out = watchmaker(&["gui", "--saved-genomes", "file"], dir.path());
    assert!(stderr(&out).contains("not a folder"), "{}", stderr(&out));
    // Without a display the window cannot open: one line, not winit's panic.
    for args in [&["gui"][..], &[]] {
        let out = Command::new(env!("CARGO_BIN_EXE_watchmaker"))
            .args(args)
            .current_dir(dir.path())
            .env_remove("DISPLAY")
            .env_remove("WAYLAND_DISPLAY")
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
        assert!(stderr(&out).contains("no X display"), "{}", stderr(&out));
        assert!(!stderr(&out).contains("panicked"));
    }
}

#[test]
fn diff_names_what_a_mutation_changed() {
    let dir = Scratch::new(&format!("cli-{}", line!()));
    let write = |name: &str, text: String| fs::write(dir.path().join(name), text).unwrap();
    write(
        "p.ron",
        ok(&watchmaker(&["random-genome", "--seed", "1"], dir.path())),
    );
    ok(&watchmaker(
        &["mutate", "p.ron", "--seed", "3", "-o", "c.ron"],
        dir.path(),
    ));

    let text = ok(&watchmaker(&["diff", "p.ron", "c.ron"], dir.path()));
    assert!(text.starts_with("p.ron -> c.ron: +"), "{text}");
    assert!(
        text.contains("  checkpoints: ") && text.contains("  body: "),
        "{text}"
    );
    let doc: serde_json::Value = serde_json::from_str(&ok(&watchmaker(
        &["diff", "p.ron", "c.ron", "--json"],
        dir.path(),
    )))
    .unwrap();
    // About 10% of the 7744 checkpoints are redrawn.
    let checkpoints = doc["genome"]["checkpoints_changed"].as_u64().unwrap();
    assert!((500..1100).contains(&checkpoints), "{checkpoints}");
    assert_eq!(doc["genome"]["surfaces_changed"].as_array().unwrap().len(), 64);
    // The body side agrees with what develop grows from each file.
    let blocks = |file: &str| {
        let grown: serde_json::Value =
            serde_json::from_str(&ok(&watchmaker(&["develop", file, "--json"], dir.path()))).unwrap();
        grown["blocks"].as_array().unwrap().len() as u64
    };
    assert_eq!(doc["body"]["blocks_before"].as_u64(), Some(blocks("p.ron")));
    assert_eq!(doc["body"]["blocks_after"].as_u64(), Some(blocks("c.ron")));

    let same = ok(&watchmaker(&["diff", "p.ron", "p.ron"], dir.path()));
    assert!(
        same.starts_with("p.ron -> p.ron: +0 -0 ~0 proteins; same body"),
        "{same}"
    );
    let bad = watchmaker(&["diff", "p.ron", "missing.ron"], dir.path());
    assert_eq!(bad.status.code(), Some(1));
    assert_eq!(stderr(&bad).lines().count(), 1, "{}", stderr(&bad));
}

#[test]
fn allow_same_bodies_gives_back_the_repeats_distinct_bodies_redraw() {
    let dir = Scratch::new(&format!("cli-{}", line!()));
    let robots = |args: &[&str]| -> Vec<serde_json::Value> {
        let doc: serde_json::Value = serde_json::from_str(&ok(&watchmaker(args, dir.path()))).unwrap();
        doc["robots"].as_array().unwrap().clone()
    };
    // Seed 1 without the rule: robots 1 and 7 are the same 41-block chain, as are 4 and 9.
    let off = robots(&["population", "--seed", "1", "--json", "--allow-same-bodies"]);
    assert_eq!(off[0]["counts"], off[6]["counts"]);
    assert_eq!(off[3]["counts"], off[8]["counts"]);
    let on = robots(&["population", "--seed", "1", "--json"]);
    assert_ne!(on[0]["counts"], on[6]["counts"]);
    assert_ne!(on[3]["counts"], on[8]["counts"]);
    for k in [0, 1, 2, 3, 4, 5, 7] {
        assert_eq!(
            on[k],
            off[k],
            "robot {} draws from its own stream either way",
            k + 1
        );
    }
}

#[test]
fn headless_writes_its_lineage_as_a_session_that_regrows_its_picks() {
    let dir = Scratch::new(&format!("cli-{}", line!()));
    let args = [
        "headless",
        "--seed",
        "2",
        "--generations",
        "3",
        "--seconds",
        "1",
        "--pick",
        "random",
        "--json",
        "--out",
        "o",
    ];
    let doc: serde_json::Value = serde_json::from_str(&ok(&watchmaker(&args, dir.path()))).unwrap();
    let session = watchmaker::files::load_session(&dir.path().join("o/session.ron")).unwrap();
    assert_eq!(session.nodes.len(), 3);
    assert_eq!(session.current, 2);
    for (g, generation) in doc["generations"].as_array().unwrap().iter().enumerate() {
        let picked = generation["picked"].as_u64().unwrap() as usize - 1;
        assert_eq!(session.nodes[g].picked, Some(picked), "generation {g}");
        // The regrown generation holds the very genome the run saved for its pick.
        let regrown = session.regrow(g).unwrap();
        let saved =
            watchmaker::files::load(&dir.path().join(format!("o/gen{g}-robot{}.ron", picked + 1))).unwrap();
        assert_eq!(regrown.robots()[picked].genome, saved.genome, "generation {g}");
    }
}

#[test]
fn gui_refuses_a_cut_or_missing_session_in_one_line_and_leaves_it_as_it_was() {
    let dir = Scratch::new(&format!("cli-{}", line!()));
    let args = ["headless", "--generations", "2", "--seconds", "0.1", "--out", "o"];
    ok(&watchmaker(&args, dir.path()));
    let text = fs::read_to_string(dir.path().join("o/session.ron")).unwrap();
    fs::write(dir.path().join("cut.ron"), &text[..text.len() * 2 / 3]).unwrap();
    for args in [
        &["gui", "--session", "cut.ron"][..],
        &["gui", "cut.ron"],
        &["gui", "--session", "missing.ron"],
        &["gui", "--session", "o"],
    ] {
        let out = watchmaker(args, dir.path());
        assert_eq!(out.status.code(), Some(1), "{args:?}: {}", stderr(&out));
        let e = stderr(&out);
        assert_eq!(e.trim().lines().count(), 1, "{args:?}: {e}");
        assert!(e.contains(args.last().unwrap()) && !e.contains("panicked"), "{e}");
    }
    assert_eq!(
        fs::read_to_string(dir.path().join("cut.ron")).unwrap(),
        text[..text.len() * 2 / 3]
    );
    assert!(!dir.path().join("saved_genomes").exists(), "nothing was written");
    let out = watchmaker(&["gui", "--session", "o/session.ron", "--seed", "2"], dir.path());
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
}

#[test]
fn headless_starts_from_saved_genomes_unchanged_in_the_first_slots() {
    let dir = Scratch::new(&format!("cli-{}", line!()));
    ok(&watchmaker(
        &["population", "--seed", "3", "--out", "g"],
        dir.path(),
    ));
    let files = ["g/gen0-robot4.ron", "g/gen0-robot7.ron"];
    for given in [&files[..1], &files[..]] {
        let mut args = vec![
            "headless",
            "--generations",
            "2",
            "--seconds",
            "0.2",
            "--json",
            "--out",
            "o",
        ];
        for f in given {
            args.extend(["--genome", f]);
        }
        let _ = fs::remove_dir_all(dir.path().join("o"));
        let doc: serde_json::Value = serde_json::from_str(&ok(&watchmaker(&args, dir.path()))).unwrap();
        let first = &doc["generations"][0];
        assert_eq!(first["generation"], 1, "adopted as Load adopts");
        assert_eq!(first["adopted"], "gen0-robot4.ron");
        let session = watchmaker::files::load_session(&dir.path().join("o/session.ron")).unwrap();
        let adopted = session.regrow(1).unwrap();
        for (slot, f) in given.iter().enumerate() {
            let saved = watchmaker::files::load(&dir.path().join(f)).unwrap();
            assert_eq!(
                adopted.robots()[slot].genome,
                saved.genome,
                "{f} unchanged in slot {slot}"
            );
            assert!(adopted.difference(slot).is_none(), "slot {slot} is no mutant");
        }
        let mutant = given.len();
        assert!(
            adopted.difference(mutant).is_some(),
            "slot {mutant} is a mutant of the first"
        );
        assert_eq!(
            session.nodes.len(),
            3,
            "generation 0, the adopted one, one evolved"
        );
    }
    let mut ten = vec!["headless", "--out", "p"];
    for _ in 0..10 {
        ten.extend(["--genome", files[0]]);
    }
    for (args, says) in [
        (ten, "--genome given 10 times"),
        (
            vec!["headless", "--out", "p", "--genome", "missing.ron"],
            "missing.ron",
        ),
    ] {
        let out = watchmaker(&args, dir.path());
        assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
        assert!(
            stderr(&out).contains(says) && stderr(&out).trim().lines().count() == 1,
            "{}",
            stderr(&out)
        );
        assert!(!dir.path().join("p").exists(), "nothing was written");
    }
}

#[test]
fn headless_runs_are_identical_on_any_number_of_threads() {
    let dir = Scratch::new(&format!("cli-{}", line!()));
    let run = |threads: &str| two_generations(&["--threads", threads], &format!("o{threads}"), dir.path());
    let one = run("1");
    assert!(one.contains("generation 1"), "{one}");
    for threads in ["2", "3"] {
        assert_eq!(run(threads), one, "--threads {threads} against --threads 1");
    }
    let out = watchmaker(&["headless", "--threads", "0", "--out", "p"], dir.path());
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    assert!(stderr(&out).contains("--threads 0"), "{}", stderr(&out));
}

#[test]
fn export_writes_the_build_bundle_of_robot_8_readable_by_csv_and_json_readers() {
    let dir = Scratch::new(&format!("cli-{}", line!()));
    ok(&watchmaker(
        &["population", "--seed", "1", "--out", "gen"],
        dir.path(),
    ));
    let listed = ok(&watchmaker(
        &["export", "gen/gen0-robot8.ron", "--out", "build"],
        dir.path(),
    ));
    let b = dir.path().join("build");
    let names = [
        "gen0-robot8.ron",
        "gen0-robot8.json",
        "gen0-robot8-blueprint.json",
        "gen0-robot8-blocks.csv",
        "gen0-robot8-hinges.csv",
        "gen0-robot8-latches.csv",
        "gen0-robot8-parts.txt",
        "gen0-robot8-steps.txt",
        "gen0-robot8.glb",
        "gen0-robot8.stl",
        "gen0-robot8-mujoco.xml",
        "gen0-robot8-targets.csv",
    ];
    for name in names {
        assert!(b.join(name).is_file(), "{name} missing: {listed}");
    }
    assert_eq!(listed.lines().count(), names.len());
    let doc: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(b.join("gen0-robot8-blueprint.json")).unwrap()).unwrap();
    let blocks = doc["blocks"].as_array().unwrap().len();
    assert_eq!(blocks, 18);
    let csv = fs::read_to_string(b.join("gen0-robot8-blocks.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(lines.next(), Some("block,kind,x,y,z,axis,forward"));
    assert_eq!(lines.count(), blocks);
    let hinges = fs::read_to_string(b.join("gen0-robot8-hinges.csv")).unwrap();
    assert!(hinges.starts_with(
        "hinge,block,axis,base_segment,moving_segment,locked,motor_blocks,amplitude_rad,phase_rad\n"
    ));
    assert_eq!(hinges.lines().count(), 1 + 2);
    let steps = fs::read_to_string(b.join("gen0-robot8-steps.txt")).unwrap();
    assert!(steps.starts_with("18 blocks in 1 piece\n"), "{steps}");
    assert_eq!(steps.lines().count(), 1 + 18);
    // Again: nothing is replaced, the second bundle gets new names.
    let again = ok(&watchmaker(
        &["export", "gen/gen0-robot8.ron", "--out", "build"],
        dir.path(),
    ));
    assert!(again.contains("gen0-robot8-1.glb"), "{again}");
    let missing = watchmaker(&["export", "nope.ron", "--out", "build"], dir.path());
    assert_eq!(missing.status.code(), Some(1));
    assert_eq!(stderr(&missing).lines().count(), 1, "{}", stderr(&missing));
}

/// The genome of seed 1's farthest lineage whose multibody robot 4 Rapier once panicked on
/// when it was frozen.
const PANIC_GENOME: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/seed1-farthest-gen6.ron");

#[test]
fn the_robot_rapier_panicked_on_runs_through_effort_frozen_and_flagged() {
    let dir = Scratch::new(&format!("cli-{}", line!()));
    let args = [
        "effort",
        PANIC_GENOME,
        "--robot",
        "1.4",
        "--solver",
        "mb4x1",
        "--solver",
        "mb8x4",
        "--json",
    ];
    let rows: serde_json::Value = serde_json::from_str(&ok(&watchmaker(&args, dir.path()))).unwrap();
    let rows = rows.as_array().unwrap();
    assert_eq!(rows.len(), 2);
    assert!(
        rows.iter().any(|r| r["unstable"] == true),
        "the blow-up that froze a multibody: {rows:?}"
    );
}

#[test]
fn the_genome_rapier_panicked_on_runs_through_headless() {
    let dir = Scratch::new(&format!("cli-{}", line!()));
    let args = [
        "headless",
        "--genome",
        PANIC_GENOME,
        "--seconds",
        "11",
        "--out",
        "o",
        "--json",
    ];
    let run: serde_json::Value = serde_json::from_str(&ok(&watchmaker(&args, dir.path()))).unwrap();
    assert_eq!(run["generations"][0]["robots"].as_array().unwrap().len(), 9);
}

#[test]
fn grn_and_sine_runs_are_identical_on_any_number_of_threads_and_drive_their_own_targets() {
    let dir = Scratch::new(&format!("cli-{}", line!()));
    for controller in ["grn", "sine"] {
        let run = |threads: &str| {
            let out = format!("{controller}{threads}");
            two_generations(
                &["--controller", controller, "--threads", threads],
                &out,
                dir.path(),
            )
        };
        let one = run("1");
        assert!(one.contains(&format!("controller {controller}")), "{one}");
        assert_eq!(run("2"), one, "{controller}: --threads 2 against --threads 1");
        // What it saved is version 2, names its controller and reopens.
        let folder = std::fs::read_dir(dir.path().join(format!("{controller}1"))).unwrap();
        let picked = folder
            .flatten()
            .map(|e| e.path())
            .find(|p| p.to_string_lossy().contains("gen0-"))
            .unwrap();
        let saved = watchmaker::files::load(&picked).unwrap();
        assert_eq!((saved.format_version, saved.controller.name()), (3, controller));
        let session =
            watchmaker::files::load_session(&dir.path().join(format!("{controller}1/session.ron"))).unwrap();
        let regrown = session.regrow(session.current).unwrap();
        assert_eq!(regrown.current().settings.controller.name(), controller);
        assert_ne!(
            one.split_once('\n').unwrap().1,
            two_generations(&[], &format!("{controller}-osc"), dir.path())
                .split_once('\n')
                .unwrap()
                .1,
            "{controller} moves the robots otherwise than the oscillator"
        );
    }
}

/// The oscillator's lineage keeps the numbers it had before the controllers came: the table
/// of `headless --seed 1 --generations 3 --seconds 11 --pick farthest` below its first line.
#[test]
fn an_oscillator_lineage_runs_as_before_the_controllers() {
    let dir = Scratch::new(&format!("cli-{}", line!()));
    let args = [
        "headless",
        "--seed",
        "1",
        "--generations",
        "3",
        "--seconds",
        "11",
        "--pick",
        "farthest",
        "--out",
        "o",
    ];
    let table = ok(&watchmaker(&args, dir.path()));
    let expected = include_str!("../data/headless-seed1-3x11s.txt");
    assert_eq!(table, expected, "byte for byte");
}

#[test]
fn control_prints_every_hinges_targets_at_20_hz_for_each_controller() {
    let dir = Scratch::new(&format!("cli-{}", line!()));
    ok(&watchmaker(
        &["population", "--seed", "1", "--controller", "grn", "--out", "g"],
        dir.path(),
    ));
    let genome = "g/gen0-robot2.ron";
    let grown: serde_json::Value =
        serde_json::from_str(&ok(&watchmaker(&["develop", genome, "--json"], dir.path()))).unwrap();
    let hinge_blocks: Vec<u64> = grown["blocks"]
        .as_array()
        .unwrap()
        .iter()
        .enumerate()
        .filter(|(_, b)| b["kind"] == "Hinge")
        .map(|(i, _)| i as u64)
        .collect();
    for (controller, name) in [("oscillator", "Oscillator"), ("grn", "Grn"), ("sine", "Sine")] {
        let args = [
            "control",
            genome,
            "--controller",
            controller,
            "--seconds",
            "6",
            "--json",
        ];
        let d: serde_json::Value = serde_json::from_str(&ok(&watchmaker(&args, dir.path()))).unwrap();
        assert_eq!(
            (
                d["controller"].as_str(),
                d["tick_hz"].as_u64(),
                d["start_s"].as_f64()
            ),
            (Some(name), Some(20), Some(5.0))
        );
        let hinges = d["hinges"].as_array().unwrap();
        let blocks: Vec<u64> = hinges.iter().map(|h| h["block"].as_u64().unwrap()).collect();
        assert_eq!(blocks, hinge_blocks, "{controller}: every hinge in birth order");
        for (k, h) in hinges.iter().enumerate() {
            assert_eq!(h["hinge"], k);
            let targets = h["targets_rad"].as_array().unwrap();
            assert_eq!(targets.len(), 120, "6 s at 20 Hz");
            assert!(
                targets
                    .iter()
                    .all(|t| t.as_f64().unwrap().abs() <= std::f64::consts::FRAC_PI_3 + 1e-12)
            );
        }
        if controller == "oscillator" {
            // SPEC 6: towards -pi/3 for 3 s, every third hinge inverted.
            assert_eq!(
                hinges[0]["targets_rad"][0].as_f64(),
                Some(-std::f64::consts::FRAC_PI_3)
            );
            assert_eq!(
                hinges[0]["targets_rad"][60].as_f64(),
                Some(std::f64::consts::FRAC_PI_3)
            );
        }
        let text = ok(&watchmaker(
            &["control", genome, "--controller", controller],
            dir.path(),
        ));
        assert_eq!(text.lines().count(), 2 + hinges.len(), "{text}");
    }
    let bad = watchmaker(&["control", genome, "--controller", "square"], dir.path());
    assert_eq!(bad.status.code(), Some(2), "clap refuses it");
    let missing = watchmaker(&["control", "nowhere.ron"], dir.path());
    assert_eq!(
        (missing.status.code(), stderr(&missing).lines().count()),
        (Some(1), 1)
    );
}

#[test]
fn min_moving_hinges_redraws_robots_whose_targets_hold_still() {
    let dir = Scratch::new(&format!("cli-{}", line!()));
    let args = [
        "population",
        "--seed",
        "1",
        "--controller",
        "grn",
        "--min-moving-hinges",
        "2",
        "--out",
        "m",
    ];
    ok(&watchmaker(&args, dir.path()));
    for k in 1..=9 {
        let genome = format!("m/gen0-robot{k}.ron");
        let d: serde_json::Value =
            serde_json::from_str(&ok(&watchmaker(&["control", &genome, "--json"], dir.path()))).unwrap();
        let moving = d["hinges"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|h| h["moving"] == true)
            .count();
        assert!(moving >= 2, "robot {k}: {moving} moving hinges");
    }
    let out = watchmaker(
        &["population", "--seed", "1", "--min-moving-hinges", "99999999"],
        dir.path(),
    );
    assert_eq!(out.status.code(), Some(1));
    assert!(
        stderr(&out).contains("min_moving_hinges = 99999999 is outside"),
        "{}",
        stderr(&out)
    );
}

/// A version-1 genome file (before the controllers) opens as the oscillator everywhere and
/// is never rewritten.
#[test]
fn a_version_1_genome_opens_as_the_oscillator_and_stays_as_it_was() {
    let dir = Scratch::new(&format!("cli-{}", line!()));
    let before = std::fs::read(PANIC_GENOME).unwrap();
    assert!(String::from_utf8_lossy(&before).contains("format_version: 1"));
    let d: serde_json::Value =
        serde_json::from_str(&ok(&watchmaker(&["control", PANIC_GENOME, "--json"], dir.path()))).unwrap();
    assert_eq!(d["controller"], "Oscillator");
    ok(&watchmaker(&["develop", PANIC_GENOME], dir.path()));
    ok(&watchmaker(&["convert", PANIC_GENOME, "v2.json"], dir.path()));
    let copy = watchmaker::files::load(&dir.path().join("v2.json")).unwrap();
    assert_eq!(
        (copy.format_version, copy.controller),
        (3, watchmaker::model::Controller::Oscillator)
    );
    assert_eq!(std::fs::read(PANIC_GENOME).unwrap(), before, "unchanged on disk");
}

/// `evolve --solver C` names C in its best genome, whose fitness is what `effort --drops 3`
/// measures alone at four times C (the leader's distance is confirmed so: the smallest of
/// the three turned drops).
#[test]
fn evolve_under_a_candidate_solver_scores_as_effort_measures_it() {
    let dir = Scratch::new(&format!("cli-{}", line!()));
    let args = [
        "evolve",
        "--seed",
        "3",
        "--population",
        "2",
        "--generations",
        "0",
        "--seconds",
        "6",
        "--solver",
        "4x1",
        "--out",
        "o",
    ];
    ok(&watchmaker(&args, dir.path()));
    let best = watchmaker::files::load(&dir.path().join("o/run-0/best.ron")).unwrap();
    let parent = best.provenance.parent.unwrap();
    let (scored, by) = parent.split_once(", solver ").expect("the solver is named");
    assert_eq!(by, "4x1");
    let fitness: f64 = scored.rsplit(' ').next().unwrap().parse().unwrap();
    let args = [
        "effort",
        "o/run-0/best.ron",
        "--robot",
        "1.1",
        "--seconds",
        "6",
        "--solver",
        "8x2",
        "--drops",
        "3",
        "--json",
    ];
    let rows: serde_json::Value = serde_json::from_str(&ok(&watchmaker(&args, dir.path()))).unwrap();
    let drops: Vec<f64> = (0..3)
        .map(|k| rows[k]["displacement_m"].as_f64().unwrap())
        .collect();
    let turns: Vec<f64> = (0..3)
        .map(|k| rows[k]["turn_deg"].as_f64().unwrap().round())
        .collect();
    assert_eq!(turns, [0.0, 120.0, 240.0]);
    let alone = drops.iter().copied().fold(f64::INFINITY, f64::min);
    assert!(
        fitness > 0.0 && (alone - fitness).abs() < 5e-5,
        "{drops:?} m alone (the smallest is the fitness), {fitness} in evolve"
    );
}

/// `evolve` writes a folder per run, the same for `--runs 2` as for two single runs, and
/// `compare` reads two such folders.
#[test]
fn evolve_writes_each_run_and_compare_reads_two_groups() {
    let dir = Scratch::new(&format!("cli-{}", line!()));
    let base = [
        "evolve",
        "--seed",
        "3",
        "--population",
        "3",
        "--generations",
        "1",
        "--seconds",
        "6",
    ];
    let with = |extra: &[&str]| {
        let mut args = base.to_vec();
        args.extend_from_slice(extra);
        ok(&watchmaker(&args, dir.path()))
    };
    let both = with(&["--runs", "2", "--out", "a"]);
    assert_eq!(both.lines().count(), 4, "two generations of two runs: {both}");
    with(&["--first-run", "1", "--out", "b"]);
    let csv = |path: &str| fs::read_to_string(dir.path().join(path)).unwrap();
    assert_eq!(
        csv("a/run-1/evolution.csv"),
        csv("b/run-1/evolution.csv"),
        "run 1 alone draws as run 1 of two"
    );
    assert!(
        csv("a/run-0/evolution.csv")
            .starts_with("generation,evaluations,best,median,mean,p25,p75,best_size,archive\n")
    );
    let best = watchmaker::files::load(&dir.path().join("a/run-0/best.ron")).unwrap();
    assert!(best.provenance.parent.unwrap().starts_with("run-0: evolve"));
    let session_file = dir.path().join("a/run-0/session.ron");
    let session = watchmaker::files::load_session(&session_file).unwrap();
    assert_eq!(session.regrow(session.current).unwrap().robots().len(), 9);
    let watchmaker::breeding::Origin::Searched { run, robot: None, .. } = &session.nodes[1].origin else {
        panic!("the run's generation is recorded as an automated run");
    };
    assert_eq!(
        (
            run.plan.population,
            run.curve.len(),
            run.genomes[0].genome.fingerprint()
        ),
        (3, 2, best.genome.fingerprint())
    );
    // A tampered plan is refused on load, in one line.
    let text = fs::read_to_string(&session_file).unwrap();
    let bad = dir.path().join("bad.ron");
    fs::write(&bad, text.replacen("population: 3", "population: 1", 1)).unwrap();
    let e = watchmaker::files::load_session(&bad).unwrap_err().to_string();
    assert!(e.contains("automated run") && !e.contains('\n'), "{e}");
    let json: serde_json::Value =
        serde_json::from_str(&ok(&watchmaker(&["compare", "a", "b", "--json"], dir.path()))).unwrap();
    let checkpoints = json["checkpoints"].as_array().unwrap();
    assert_eq!(checkpoints.len(), 3);
    assert_eq!(
        (
            checkpoints[2]["a"]["n"].as_u64(),
            checkpoints[2]["b"]["n"].as_u64()
        ),
        (Some(2), Some(1))
    );
    let e: Vec<u64> = checkpoints
        .iter()
        .map(|c| c["evaluations"].as_u64().unwrap())
        .collect();
    assert_eq!(e, [1, 3, 6], "25%, 50% and 100% of 6 evaluations");
    let missing = watchmaker(&["compare", "a", "nowhere"], dir.path());
    assert_eq!(
        (missing.status.code(), stderr(&missing).lines().count()),
        (Some(1), 1)
    );
}

/// Generation 0 of seed 1 under Sensing, saved in `s/`.
fn sensing_population(dir: &Path) {
    let args = [
        "population",
        "--seed",
        "1",
        "--controller",
        "sensing",
        "--out",
        "s",
    ];
    ok(&watchmaker(&args, dir));
}

/// SPEC 12 without physics: a genome whose input identifiers are all multiples of 4 reads
/// only the clock, so `control` prints under Sensing exactly what it prints under Grn; a
/// population drawn under Sensing is saved at format_version 4.
#[test]
fn control_under_sensing_of_inputs_that_all_read_the_clock_prints_the_grn_targets() {
    let dir = Scratch::new(&format!("cli-{}", line!()));
    sensing_population(dir.path());
    let text = fs::read_to_string(dir.path().join("s/gen0-robot2.ron")).unwrap();
    assert!(text.contains("format_version: 4") && text.contains("controller: Sensing"));
    ok(&watchmaker(
        &["convert", "s/gen0-robot2.ron", "s/robot2.json"],
        dir.path(),
    ));
    let mut doc: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(dir.path().join("s/robot2.json")).unwrap()).unwrap();
    let mut inputs = 0;
    for p in doc["genome"]["proteins"].as_array_mut().unwrap() {
        if p["kind"] == "Input" {
            let id = p["id"].as_u64().unwrap();
            p["id"] = (id - id % 4).into();
            inputs += 1;
        }
    }
    assert!(inputs > 0);
    fs::write(
        dir.path().join("clock.json"),
        serde_json::to_string(&doc).unwrap(),
    )
    .unwrap();
    let targets = |controller: &str| -> serde_json::Value {
        let args = ["control", "clock.json", "--controller", controller, "--json"];
        let d: serde_json::Value = serde_json::from_str(&ok(&watchmaker(&args, dir.path()))).unwrap();
        d["hinges"]
            .as_array()
            .unwrap()
            .iter()
            .map(|h| h["targets_rad"].clone())
            .collect()
    };
    let (grn, sensing) = (targets("grn"), targets("sensing"));
    let nonzero = |h: &serde_json::Value| h.as_array().unwrap().iter().any(|t| t.as_f64() != Some(0.0));
    assert!(
        grn.as_array().unwrap().iter().any(nonzero),
        "hinges that are driven"
    );
    assert_eq!(sensing, grn);
}

/// SPEC 12 in the world: `control --sim` reports every jointed actuated hinge's senses,
/// signals and neighbours at each tick, and feeding the reported senses to each hinge's GRN
/// again gives the reported targets and signals, bit for bit.
#[test]
fn control_sim_reports_the_senses_that_replayed_through_the_grn_give_its_targets() {
    use std::f64::consts::FRAC_PI_3;
    use watchmaker::model::{BodySenses, Controller, HingeDrive, Senses};
    let dir = Scratch::new(&format!("cli-{}", line!()));
    sensing_population(dir.path());
    let (mut touched, mut heard) = (0, 0);
    for k in 1..=9 {
        let genome = format!("s/gen0-robot{k}.ron");
        let args = ["control", &genome, "--sim", "--seconds", "2", "--json"];
        let d: serde_json::Value = serde_json::from_str(&ok(&watchmaker(&args, dir.path()))).unwrap();
        assert_eq!(
            (d["controller"].as_str(), d["physics"].as_bool()),
            (Some("Sensing"), Some(true))
        );
        let saved = watchmaker::files::load(&dir.path().join(&genome)).unwrap();
        let robot = watchmaker::model::Individual::grow(saved.genome.clone(), saved.params());
        let mut drives = robot.drives(Controller::Sensing);
        let f = |v: &serde_json::Value| v.as_f64().unwrap();
        let hinges = d["hinges"].as_array().unwrap();
        let signal_of = |h: u64, n: usize| {
            hinges
                .iter()
                .find(|x| x["hinge"] == h)
                .map(|x| f(&x["signal"][n]))
        };
        for h in hinges {
            assert_eq!(h["actuated"], true);
            let HingeDrive::Sensing(hinge) = &mut drives[h["hinge"].as_u64().unwrap() as usize] else {
                panic!("a Sensing drive")
            };
            let neighbours: Vec<u64> = h["neighbours"]
                .as_array()
                .unwrap()
                .iter()
                .map(|n| n.as_u64().unwrap())
                .collect();
            assert_eq!(h["targets_rad"].as_array().unwrap().len(), 40, "2 s at 20 Hz");
            for n in 0..40 {
                let s = &h["senses"][n];
                let body = BodySenses {
                    angle: f(&s[1]),
                    touch: f(&s[2]),
                    neighbours: f(&s[3]),
                };
                let angle = ((f(&h["angle_rad"][n]) + FRAC_PI_3) / (2.0 * FRAC_PI_3)).clamp(0.0, 1.0);
                assert_eq!(body.angle.to_bits(), angle.to_bits(), "robot {k} tick {n}");
                let before: Vec<f64> = neighbours
                    .iter()
                    .filter_map(|&m| if n == 0 { None } else { signal_of(m, n - 1) })
                    .collect();
                let mean = if before.is_empty() {
                    0.5
                } else {
                    before.iter().sum::<f64>() / before.len() as f64
                };
                assert_eq!(body.neighbours.to_bits(), mean.to_bits(), "robot {k} tick {n}");
                touched += usize::from(body.touch == 1.0);
                heard += usize::from(!neighbours.is_empty());
                hinge.tick_on(Senses {
                    clock_x: f(&s[0]),
                    body,
                });
                assert_eq!(
                    hinge.target().to_bits(),
                    f(&h["targets_rad"][n]).to_bits(),
                    "robot {k} tick {n}"
                );
                assert_eq!(hinge.signal().to_bits(), f(&h["signal"][n]).to_bits());
            }
        }
    }
    assert!(touched > 0 && heard > 0, "touch {touched}, neighbours {heard}");
}

/// `control --sim --drop upside-down`: the robot turned over before it drops, and how far it
/// went reported beside its ticks; `--drop` alone, without a world to drop into, is refused.
#[test]
fn control_sim_drops_a_robot_upside_down_and_reports_its_distance() {
    let dir = Scratch::new(&format!("cli-{}", line!()));
    sensing_population(dir.path());
    let genome = "s/gen0-robot1.ron";
    let control = |drop: &str, json: bool| {
        let mut args = vec!["control", genome, "--sim", "--seconds", "2", "--drop", drop];
        args.extend(json.then_some("--json"));
        ok(&watchmaker(&args, dir.path()))
    };
    let run = |drop: &str| {
        let d: serde_json::Value = serde_json::from_str(&control(drop, true)).unwrap();
        assert_eq!(d["run"]["drop"], drop);
        assert!(d["run"]["flagged"].is_boolean());
        (d["run"]["distance_m"].as_f64().unwrap(), d["hinges"].clone())
    };
    let (upright, upright_ticks) = run("upright");
    let (over, over_ticks) = run("upside-down");
    assert!(upright >= 0.0 && over >= 0.0);
    assert_ne!(
        upright_ticks, over_ticks,
        "turned over, the hinges sense another body"
    );
    let text = control("upside-down", false);
    assert!(text.contains("dropped upside-down: "), "{text}");
    for args in [
        vec!["control", genome, "--drop", "upside-down"],
        vec!["control", genome, "--sim", "--drop", "sideways"],
    ] {
        let out = watchmaker(&args, dir.path());
        assert!(!out.status.success(), "{args:?} was accepted");
        assert!(!stderr(&out).contains("panicked"), "{}", stderr(&out));
    }
    let without = ok(&watchmaker(&["control", genome, "--json"], dir.path()));
    assert!(!without.contains("\"run\""), "no run without --sim");
}

/// A small run of `evolve` into `out`: three generations of children after generation 0.
fn small_evolve(out: &str) -> Vec<String> {
    let args = [
        "evolve",
        "--seed",
        "4",
        "--population",
        "3",
        "--generations",
        "3",
        "--seconds",
        "6",
        "--drops",
        "1",
        "--threads",
        "1",
        "--out",
        out,
    ];
    args.iter().map(|a| a.to_string()).collect()
}

fn run_args(args: &[String], dir: &Path) -> Output {
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    watchmaker(&args, dir)
}

/// Starts `args` and waits until the run's state holds generation `generation` (a run is
/// killed while the generation after it is being evaluated).
fn started_until(args: &[String], dir: &Path, generation: u32) -> std::process::Child {
    let mut command = Command::new(env!("CARGO_BIN_EXE_watchmaker"));
    command
        .args(args)
        .current_dir(dir)
        .stdout(Stdio::null())
        .stderr(Stdio::piped());
    let state = dir.join(args.last().unwrap()).join("run-0/state.ron");
    running_until(command, &state, &format!("generation: {generation},"))
}

/// Starts `command` and waits until `file` holds `text`, to kill it part way.
pub(crate) fn running_until(mut command: Command, file: &Path, text: &str) -> std::process::Child {
    let mut child = command.spawn().unwrap();
    // A guard against a run that never gets there, not a measure of its speed.
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(900);
    while !fs::read_to_string(file).is_ok_and(|s| s.contains(text)) {
        assert!(
            std::time::Instant::now() < deadline,
            "{} never held {text}",
            file.display()
        );
        let ended = child.try_wait().unwrap();
        assert!(
            ended.is_none(),
            "the run ended before {} held {text}",
            file.display()
        );
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    child
}

/// The run's folder: its file names and their bytes.
pub(crate) fn run_folder(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut files: Vec<(String, Vec<u8>)> = fs::read_dir(dir)
        .unwrap()
        .flatten()
        .map(|e| {
            (
                e.file_name().to_string_lossy().into_owned(),
                fs::read(e.path()).unwrap(),
            )
        })
        .collect();
    files.sort();
    files
}

/// An `evolve` run killed (SIGKILL) while a generation is being evaluated leaves its state
/// after the last whole generation; run again with other arguments it is refused in one line
/// that names the argument, and the state is untouched; run again with the same command it
/// finishes with the very files of a run never interrupted, and a third time it is left alone.
#[test]
fn an_evolve_run_killed_mid_generation_resumes_to_the_same_bytes() {
    let dir = Scratch::new(&format!("cli-{}", line!()));
    let whole = ok(&run_args(&small_evolve("whole"), dir.path()));
    let mut child = started_until(&small_evolve("cut"), dir.path(), 1);
    child.kill().unwrap();
    child.wait().unwrap();
    let cut = dir.path().join("cut/run-0");
    let state = fs::read(cut.join("state.ron")).unwrap();
    assert!(!cut.join("evolution.csv").exists());
    let mut other = small_evolve("cut");
    other[8] = "7".into();
    let refused = run_args(&other, dir.path());
    let e = stderr(&refused);
    assert!(!refused.status.success() && e.lines().count() == 1, "{e}");
    assert!(e.contains("state.ron") && e.contains("seconds differs"), "{e}");
    assert_eq!(
        fs::read(cut.join("state.ron")).unwrap(),
        state,
        "the state is untouched"
    );
    let resumed = run_args(&small_evolve("cut"), dir.path());
    assert!(
        stderr(&resumed).contains("run 0: resuming after generation 1"),
        "{}",
        stderr(&resumed)
    );
    assert_eq!(
        ok(&resumed),
        whole,
        "the lines it prints, the earlier ones again first"
    );
    let files = run_folder(&cut);
    let names: Vec<&str> = files.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(names, ["best.ron", "evolution.csv", "session.ron"]);
    assert!(
        files == run_folder(&dir.path().join("whole/run-0")),
        "byte for byte"
    );
    let again = run_args(&small_evolve("cut"), dir.path());
    assert!(
        stderr(&again).contains("finished in cut/run-0, left alone"),
        "{}",
        stderr(&again)
    );
    assert!(files == run_folder(&cut), "a finished run is left alone");
}

/// Ctrl-C (SIGINT) stops `evolve` with a line that says how to resume and the shell's code
/// for an interrupt; the same command with `--json` resumes it to an uninterrupted run's
/// files, with a progress line a generation on stderr.
#[test]
fn an_evolve_run_stopped_by_ctrl_c_resumes_to_the_same_bytes() {
    let dir = Scratch::new(&format!("cli-{}", line!()));
    ok(&run_args(&small_evolve("whole"), dir.path()));
    let child = started_until(&small_evolve("cut"), dir.path(), 0);
    let kill = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status();
    assert!(kill.unwrap().success());
    let stopped = child.wait_with_output().unwrap();
    let e = stderr(&stopped);
    assert_eq!(stopped.status.code(), Some(130), "{e}");
    let last = e.lines().last().unwrap_or_default();
    assert!(last.starts_with("watchmaker: interrupted: run 0 stopped"), "{e}");
    assert!(last.contains("give the same command again to resume it"), "{e}");
    let mut json = small_evolve("cut");
    json.push("--json".into());
    let resumed = run_args(&json, dir.path());
    let document: serde_json::Value = serde_json::from_str(&ok(&resumed)).unwrap();
    assert_eq!(document["runs"][0]["generations"].as_array().unwrap().len(), 4);
    let progress: Vec<serde_json::Value> = stderr(&resumed)
        .lines()
        .filter(|l| l.starts_with('{'))
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    let last = progress.last().expect("a progress line a generation");
    assert_eq!(
        (last["done"].as_u64(), last["total"].as_u64()),
        (Some(12), Some(12))
    );
    assert!(last["per_second"].as_f64().unwrap() > 0.0);
    assert!(last["drops"].as_u64().is_some_and(|d| d > 0), "{last}");
    let cut = run_folder(&dir.path().join("cut/run-0"));
    assert!(
        cut == run_folder(&dir.path().join("whole/run-0")),
        "byte for byte"
    );
}

/// Plans that cannot work are refused in one line before anything runs.
#[test]
fn evolve_refuses_a_plan_that_cannot_work_in_one_line() {
    let dir = Scratch::new(&format!("cli-{}", line!()));
    let refusals = [
        (["--seconds", "5"], "more than the 5 s settle"),
        (["--population", "1"], "population must be 2..=10000, not 1"),
        (["--evaluations", "20"], "20 evaluations cannot be run"),
    ];
    for (extra, says) in refusals {
        let mut args = vec!["evolve", "--population", "36", "--out", "o"];
        if extra[0] == "--population" {
            args.truncate(1);
            args.extend(["--out", "o"]);
        }
        args.extend(extra);
        let out = watchmaker(&args, dir.path());
        let e = stderr(&out);
        assert!(
            !out.status.success() && e.lines().count() == 1 && e.contains(says),
            "{args:?}: {e}"
        );
        assert!(!dir.path().join("o").exists(), "nothing is written");
    }
}

/// `session FILE` prints the tree with the automated run's best fitness; `--export G.K`
/// writes robot K of generation G, which `develop` grows into the body the session regrows
/// for it (what the window shows).
#[test]
fn session_prints_the_tree_and_exports_a_robot_that_develops_into_its_body() {
    let dir = Scratch::new(&format!("cli-{}", line!()));
    let mut args = small_evolve("o");
    args[6] = "0".into();
    ok(&run_args(&args, dir.path()));
    let file = "o/run-0/session.ron";
    let tree = ok(&watchmaker(&["session", file], dir.path()));
    assert_eq!(tree.lines().count(), 2, "{tree}");
    assert!(
        tree.lines()
            .nth(1)
            .unwrap()
            .starts_with(">   1  gen 1 · automated run (distance"),
        "{tree}"
    );
    let json: serde_json::Value =
        serde_json::from_str(&ok(&watchmaker(&["session", file, "--json"], dir.path()))).unwrap();
    let run = &json["nodes"][1]["run"];
    assert_eq!(
        (run["fitness"].as_str(), run["evaluations"].as_u64()),
        (Some("distance"), Some(3))
    );
    let session = watchmaker::files::load_session(&dir.path().join(file)).unwrap();
    let shown = session.regrow(1).unwrap();
    for (address, slot) in [("1.2", 1), ("0.9", 8)] {
        let out = watchmaker(&["session", file, "--export", address, "--out", "g"], dir.path());
        assert!(out.status.success(), "{}", stderr(&out));
        let generation = address.split('.').next().unwrap();
        let genome = format!("g/gen{generation}-robot{}.ron", slot + 1);
        let grown: serde_json::Value =
            serde_json::from_str(&ok(&watchmaker(&["develop", &genome, "--json"], dir.path()))).unwrap();
        let node = if generation == "1" {
            shown.clone()
        } else {
            session.regrow(0).unwrap()
        };
        let body = serde_json::to_value(&node.robots()[slot].body_plan.blocks).unwrap();
        assert_eq!(grown["blocks"], body, "robot {address}");
    }
    for (bad, says) in [("2.1", "no generation 2"), ("1.10", "is not G.K")] {
        let out = watchmaker(&["session", file, "--export", bad], dir.path());
        let e = stderr(&out);
        assert!(!out.status.success() && e.contains(says), "{bad}: {e}");
    }
}

/// Whether Python can import MuJoCo (`pip install mujoco`).
fn mujoco_installed() -> bool {
    Command::new("python3")
        .args(["-c", "import mujoco"])
        .output()
        .is_ok_and(|o| o.status.success())
}

#[test]
fn export_mjcf_writes_a_model_that_mujoco_loads_with_the_robots_bodies_and_servos() {
    let dir = Scratch::new(&format!("cli-{}", line!()));
    ok(&watchmaker(
        &["population", "--seed", "1", "--out", "gen"],
        dir.path(),
    ));
    let listed = ok(&watchmaker(
        &["export", "gen/gen0-robot1.ron", "--out", "mj", "--mjcf"],
        dir.path(),
    ));
    assert_eq!(listed.trim(), "mj/gen0-robot1-mujoco.xml");
    let model = dir.path().join("mj/gen0-robot1-mujoco.xml");
    assert_eq!(fs::read_dir(dir.path().join("mj")).unwrap().count(), 1);
    let xml = fs::read_to_string(&model).unwrap();
    let doc = roxmltree::Document::parse(&xml).unwrap();
    let count = |tag: &str| doc.descendants().filter(|n| n.has_tag_name(tag)).count();
    let saved = watchmaker::files::load(&dir.path().join("gen/gen0-robot1.ron")).unwrap();
    let assembly = watchmaker::sim::assembly::Assembly::of(&saved.body_plan());
    assert_eq!(count("body"), assembly.segments.len());
    if !mujoco_installed() {
        eprintln!("skipped loading into MuJoCo: python3 cannot import mujoco (pip install mujoco)");
        return;
    }
    let check = format!(
        "import mujoco; m = mujoco.MjModel.from_xml_path({:?}); print(m.nbody - 1, m.njnt - 1, m.nu)",
        model.display().to_string()
    );
    let loaded = Command::new("python3").args(["-c", &check]).output().unwrap();
    let printed = ok(&loaded);
    let actuated = assembly.joints.iter().filter(|j| j.actuated()).count();
    let expected = format!("{} {} {actuated}", assembly.segments.len(), assembly.joints.len());
    assert_eq!(printed.trim(), expected);
}

/// A second `evolve` into a run folder another `evolve` is writing is refused in one line
/// naming the process that holds it, and touches nothing; the first ends with the files of a
/// run never disturbed, and once it has ended the second leaves the finished run alone.
#[test]
fn a_second_evolve_on_a_run_under_way_is_refused_naming_its_process() {
    let dir = Scratch::new(&format!("cli-{}", line!()));
    ok(&run_args(&small_evolve("whole"), dir.path()));
    let child = started_until(&small_evolve("busy"), dir.path(), 1);
    let second = run_args(&small_evolve("busy"), dir.path());
    let e = stderr(&second);
    assert!(!second.status.success(), "the second run was let in: {e}");
    assert_eq!(e.trim().lines().count(), 1, "{e}");
    assert!(
        e.contains(&format!("is in use by process {}", child.id())) && e.contains("busy/run-0"),
        "{e}"
    );
    let first = child.wait_with_output().unwrap();
    assert!(
        first.status.success(),
        "{}",
        String::from_utf8_lossy(&first.stderr)
    );
    assert_eq!(
        run_folder(&dir.path().join("busy/run-0")),
        run_folder(&dir.path().join("whole/run-0")),
        "the same files, and no lock left behind"
    );
    let third = run_args(&small_evolve("busy"), dir.path());
    assert!(stderr(&third).contains("left alone"), "{}", stderr(&third));
}
