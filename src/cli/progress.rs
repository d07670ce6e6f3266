//! How far `evolve` has got, for a person and for a script: a bar of every run's evaluations
//! with the evaluations per second and the time left for the whole command, or, with
//! `--json`, a JSON line per generation on stderr; and Ctrl-C, SIGTERM and SIGHUP, which stop
//! the runs at their next evaluation with their state as of their last generation kept.

use crate::runs::search::{GenerationLine, Watch};
use indicatif::{ProgressBar, ProgressStyle};
use serde::Serialize;
use std::io::Write;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::time::{Duration, Instant};

/// A stop was asked for by a signal.
static INTERRUPTED: AtomicBool = AtomicBool::new(false);

/// How often the bar is redrawn and a signal looked for.
const TICK: Duration = Duration::from_millis(100);

/// A signal stops `evolve` at its next evaluation; a second one ends the process at once.
pub fn stop_on_signals() {
    // Fails only if a handler is already set, and then that one stays.
    let _ = ctrlc::set_handler(|| {
        if INTERRUPTED.swap(true, Ordering::SeqCst) {
            std::process::exit(130);
        }
    });
}

/// One `--json` progress line.
#[derive(Serialize)]
struct ProgressLine {
    run: u64,
    generation: u32,
    /// The run's evaluations so far and in all.
    evaluations: u64,
    run_evaluations: u64,
    /// The command's evaluations so far and in all (every run).
    done: u64,
    total: u64,
    /// Evaluations made by this process per second of wall time.
    per_second: f64,
    /// At that rate, the seconds until the command is done.
    seconds_left: f64,
    /// Drops this process has run in the run under way, its leaders' confirmations included:
    /// fewer than evaluations x drops where children that could no longer survive were
    /// stopped early.
    drops: u64,
}

pub struct Progress {
    bar: ProgressBar,
    json: bool,
    total: u64,
    /// Evaluations of the runs before the one under way, whole.
    before: AtomicU64,
    /// The one under way's evaluations made before this process (resumed).
    resumed: AtomicU64,
    /// Evaluations this process did not make (finished and resumed runs).
    skipped: AtomicU64,
    started: Instant,
}

impl Progress {
    pub fn new(total: u64, json: bool) -> Progress {
        let template = "run {msg} [{wide_bar}] {pos}/{len} evaluations, {per_sec}, {eta} left (all runs)";
        Progress::with_template(total, json, template)
    }

    /// A learning's bar: its tries, their rate and the time left.
    pub fn learning(total: u64) -> Progress {
        let template = "learning [{wide_bar}] {pos}/{len} tries, {per_sec}, {eta} left";
        Progress::with_template(total, false, template)
    }

    fn with_template(total: u64, json: bool, template: &str) -> Progress {
        let bar = if json {
            ProgressBar::hidden()
        } else {
            ProgressBar::new(total)
        };
        bar.set_style(
            ProgressStyle::with_template(template)
                .expect("a valid template")
                .progress_chars("=> "),
        );
        Progress {
            bar,
            json,
            total,
            before: AtomicU64::new(0),
            resumed: AtomicU64::new(0),
            skipped: AtomicU64::new(0),
            started: Instant::now(),
        }
    }

    /// Run `run` starts, `already` of its evaluations made before.
    pub fn run_begins(&self, run: u64, already: u64) {
        self.resumed.store(already, Ordering::Relaxed);
        self.skipped.fetch_add(already, Ordering::Relaxed);
        self.bar.set_message(run.to_string());
        self.bar
            .set_position(self.before.load(Ordering::Relaxed) + already);
        self.bar.reset_eta();
    }

    /// The run under way has ended, after `evaluations` in all.
    pub fn run_ends(&self, evaluations: u64) {
        self.before.fetch_add(evaluations, Ordering::Relaxed);
        self.resumed.store(0, Ordering::Relaxed);
    }

    /// `work` (the run under way, counting in `watch`) with the bar following it and a
    /// signal cancelling it.
    pub fn follow<R>(&self, watch: &Watch, work: impl FnOnce() -> R) -> R {
        let stop = AtomicBool::new(false);
        std::thread::scope(|scope| {
            scope.spawn(|| {
                while !stop.load(Ordering::Relaxed) {
                    if INTERRUPTED.load(Ordering::Relaxed) {
                        watch.cancel.store(true, Ordering::Relaxed);
                    }
                    let made = watch.evaluated.load(Ordering::Relaxed);
                    let base = self.before.load(Ordering::Relaxed) + self.resumed.load(Ordering::Relaxed);
                    self.bar.set_position(base + made);
                    std::thread::sleep(TICK);
                }
            });
            let result = work();
            stop.store(true, Ordering::Relaxed);
            result
        })
    }

    /// Run `run` has done generation `line`, of `run_evaluations` in all, `watch` counting
    /// its drops: a JSON line with `--json`.
    pub fn generation(&self, run: u64, line: &GenerationLine, run_evaluations: u64, watch: &Watch) {
        if !self.json {
            return;
        }
        let done = self.before.load(Ordering::Relaxed) + line.evaluations;
        let made = done.saturating_sub(self.skipped.load(Ordering::Relaxed));
        let per_second = made as f64 / self.started.elapsed().as_secs_f64().max(1e-9);
        let left = self.total.saturating_sub(done) as f64;
        let progress = ProgressLine {
            run,
            generation: line.generation,
            evaluations: line.evaluations,
            run_evaluations,
            done,
            total: self.total,
            per_second,
            seconds_left: if per_second > 0.0 { left / per_second } else { 0.0 },
            drops: watch.drops.load(Ordering::Relaxed),
        };
        if let Ok(text) = serde_json::to_string(&progress) {
            let _ = writeln!(std::io::stderr(), "{text}");
        }
    }

    /// A line on stderr, above the bar.
    pub fn note(&self, text: &str) {
        let _ = self.above(|| writeln!(std::io::stderr(), "{text}"));
    }

    /// `print` with the bar cleared, then drawn again under what it printed.
    pub fn above<R>(&self, print: impl FnOnce() -> R) -> R {
        self.bar.suspend(print)
    }

    pub fn finish(&self) {
        self.bar.finish_and_clear();
    }
}
