//! Work the window runs off its frame loop and reports on as it goes: an automated run or a
//! learning on a thread of its own, counting what it has done in a [`Watch`], a line per
//! generation as it is done, and its end to collect. Dropped (the window closed), it stops at
//! its next evaluation.

use crate::runs::search::{Cancelled, Watch};
use std::sync::atomic::Ordering;
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;

/// A thread's work whose state is `S` and whose lines are `L`.
#[derive(Debug)]
pub struct Job<S, L> {
    pub watch: Arc<Watch>,
    lines: Arc<Mutex<Vec<L>>>,
    /// Evaluations made before it was resumed.
    resumed_at: u64,
    /// Taken when the job is collected.
    handle: Option<JoinHandle<Result<S, Cancelled>>>,
}

impl<S: Send + 'static, L: Clone + Send + 'static> Job<S, L> {
    /// Starts `work` on a thread of its own, `earlier` lines and `resumed_at` evaluations
    /// already made; `work` adds each new line with the function it is given.
    pub fn spawn<W>(earlier: Vec<L>, resumed_at: u64, work: W) -> Self
    where
        W: FnOnce(&Watch, &dyn Fn(L)) -> Result<S, Cancelled> + Send + 'static,
    {
        let (watch, lines) = (Arc::new(Watch::default()), Arc::new(Mutex::new(earlier)));
        let (w, l) = (watch.clone(), lines.clone());
        let handle = std::thread::spawn(move || {
            let push = |line: L| {
                if let Ok(mut lines) = l.lock() {
                    lines.push(line);
                }
            };
            work(&w, &push)
        });
        Job {
            watch,
            lines,
            resumed_at,
            handle: Some(handle),
        }
    }

    /// Evaluations done so far, those before a resume included.
    pub fn done(&self) -> u64 {
        self.resumed_at + self.watch.evaluated.load(Ordering::Relaxed)
    }

    /// Done so far of `total`, 0..=1.
    pub fn fraction(&self, total: u64) -> f32 {
        self.done() as f32 / total.max(1) as f32
    }

    /// The lines so far (a copy, so the thread is never kept waiting).
    pub fn lines(&self) -> Vec<L> {
        self.lines.lock().map(|l| l.clone()).unwrap_or_default()
    }

    /// Asks the work to stop at its next evaluation.
    pub fn cancel(&self) {
        self.watch.cancel.store(true, Ordering::Relaxed);
    }

    pub fn is_finished(&self) -> bool {
        self.handle.as_ref().is_some_and(JoinHandle::is_finished)
    }

    /// Its end, once: the state, [`Cancelled`], or `Err` if its thread panicked.
    pub fn join(&mut self) -> Option<std::thread::Result<Result<S, Cancelled>>> {
        self.handle.take().map(JoinHandle::join)
    }
}

impl<S, L> Drop for Job<S, L> {
    fn drop(&mut self) {
        self.watch.cancel.store(true, Ordering::Relaxed);
    }
}
