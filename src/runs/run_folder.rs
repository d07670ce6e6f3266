//! A run's folder: while it runs, its state after every generation (`state.ron`, replaced
//! atomically), so a run killed at any moment goes on from its last generation; once
//! finished, its results (`evolution.csv`, `best.ron`, `session.ron`) and no state. A run
//! resumed from its state writes the bytes an uninterrupted run writes, since every draw of a
//! generation comes from the run's seed and the generation's number: no generator carries
//! over, and the survivors, the archive and the lines are the whole state.

use super::search::{Behaviour, Evaluated, GenerationLine, Search, SearchState};
use crate::breeding::{Population, SearchPlan, SearchRecord, Settings};
use crate::files::{self, FileError, Format, to_text};
use crate::model::{DevParams, Genotype, Individual, SameBodyAs};
use crate::sim::solver::SolverEffort;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// The lineage of a run, as a session file in its folder (what `gui --session` opens).
pub const SESSION_FILE: &str = "session.ron";
/// The state of an unfinished run, in its folder.
pub const STATE_FILE: &str = "state.ron";
/// A finished run's curve; its presence without a state marks the run finished.
pub const CURVE_FILE: &str = "evolution.csv";
const BEST_FILE: &str = "best.ron";
/// Written by this version; others are refused.
const STATE_FORMAT: u32 = 1;
/// A state holds a genome (~300 KB of RON) per survivor, so up to 10 000 survivors reach
/// gigabytes: far more than a document's limit.
const STATE_MAX_BYTES: u64 = 8 << 30;

/// What a run was asked for: a state resumes only the run that wrote it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunArguments {
    pub settings: Settings,
    pub plan: SearchPlan,
    pub from: Option<Genotype>,
    /// How its evaluations are solved (written as `--solver` names it).
    pub solver: SolverEffort,
}

impl RunArguments {
    pub fn of(search: &Search) -> Self {
        RunArguments {
            settings: search.settings,
            plan: search.plan,
            from: search.from.clone(),
            solver: search.effort,
        }
    }

    /// The first argument that differs between two runs, as the command line names it.
    fn first_difference(&self, other: &RunArguments) -> Option<&'static str> {
        let (a, b) = (self, other);
        let (s, t) = (&a.settings, &b.settings);
        [
            (s.seed != t.seed, "seed (with the run's number)"),
            (a.plan.population != b.plan.population, "population"),
            (
                a.plan.generations != b.plan.generations,
                "evaluations (or generations)",
            ),
            (a.plan.seconds.to_bits() != b.plan.seconds.to_bits(), "seconds"),
            (a.plan.fitness != b.plan.fitness, "fitness"),
            (a.plan.drops != b.plan.drops, "drops"),
        ]
        .into_iter()
        .find_map(|(differs, name)| differs.then_some(name))
        .or_else(|| s.first_difference(t))
        .or_else(|| (a.from != b.from).then_some("from"))
        .or_else(|| (a.solver != b.solver).then_some("solver"))
        .or_else(|| (a != b).then_some("arguments"))
    }
}

/// A survivor as its state keeps it: its genome, regrown when the run resumes (development
/// is deterministic), and what it scored.
#[derive(Clone, Debug, Serialize, Deserialize)]
struct SavedSurvivor {
    genome: Genotype,
    params: DevParams,
    draws: u32,
    viable: bool,
    same_body_as: Option<SameBodyAs>,
    distance_m: f64,
    flagged: bool,
    fitness: f64,
    confirmed: bool,
    born: u32,
    slot: usize,
}

impl From<&Evaluated> for SavedSurvivor {
    fn from(r: &Evaluated) -> Self {
        let i = &r.individual;
        SavedSurvivor {
            genome: i.genome.genotype(),
            params: i.genome.params(),
            draws: i.draws,
            viable: i.viable,
            same_body_as: i.same_body_as,
            distance_m: r.distance_m,
            flagged: r.flagged,
            fitness: r.fitness,
            confirmed: r.confirmed,
            born: r.born,
            slot: r.slot,
        }
    }
}

impl From<SavedSurvivor> for Evaluated {
    fn from(s: SavedSurvivor) -> Self {
        let mut individual = Individual::grow(s.genome, s.params);
        individual.draws = s.draws;
        individual.viable = s.viable;
        individual.same_body_as = s.same_body_as;
        Evaluated {
            individual,
            distance_m: s.distance_m,
            flagged: s.flagged,
            fitness: s.fitness,
            confirmed: s.confirmed,
            born: s.born,
            slot: s.slot,
            // Only robots that ran every drop survive a selection.
            cut_short: false,
        }
    }
}

/// `state.ron`.
#[derive(Serialize, Deserialize)]
struct StateFile {
    format: u32,
    arguments: RunArguments,
    lines: Vec<GenerationLine>,
    survivors: Vec<SavedSurvivor>,
    archive: Vec<Behaviour>,
}

#[derive(Debug, thiserror::Error)]
pub enum RunFolderError {
    #[error(transparent)]
    File(#[from] FileError),
    #[error(transparent)]
    Folder(#[from] crate::files::saved_genomes::SavedGenomesError),
    #[error(
        "{0}: the state of another run, whose {1} differs: give the arguments it was started with to resume it, or another --out"
    )]
    OtherRun(String, &'static str),
    #[error("{0}: a run's state of format {1}; this version reads format {STATE_FORMAT}")]
    Format(String, u32),
    #[error("{0}: a run's state without a generation in it")]
    Empty(String),
    #[error(
        "{0}: holds best.ron or session.ron but neither evolution.csv nor state.ron: not a run's folder, give another --out"
    )]
    NotARun(String),
    #[error("{0}: {1}")]
    Curve(String, String),
    #[error("{0}: its plan: {1}")]
    Plan(String, crate::breeding::PlanError),
    #[error(transparent)]
    Lock(#[from] crate::files::LockError),
}

/// The lock file a run holds in its folder while it writes there.
pub const LOCK_FILE: &str = "lock";

/// Takes the lock of the run folder `folder` (created if missing), so that no second
/// process writes into it; release it once the run's files are written.
pub fn lock(folder: &Path) -> Result<crate::files::Lock, RunFolderError> {
    crate::files::saved_genomes::create_dir(folder)?;
    let what = format!("run folder {}", folder.display());
    Ok(crate::files::Lock::take(&folder.join(LOCK_FILE), &what)?)
}

/// What a run's folder holds.
#[derive(Debug)]
pub enum RunFolder {
    /// Nothing of the run yet.
    Fresh,
    /// Its state after its latest generation.
    Unfinished(SearchState),
    /// Its results, with the lines of its curve; it is left alone.
    Finished(Vec<GenerationLine>),
}

/// What `folder` holds of `search`'s run; a state written by another run is refused.
pub fn open(folder: &Path, search: &Search) -> Result<RunFolder, RunFolderError> {
    let state = folder.join(STATE_FILE);
    if state.exists() {
        return read_state(&state, search).map(RunFolder::Unfinished);
    }
    if folder.join(CURVE_FILE).exists() {
        return read_curve(&folder.join(CURVE_FILE)).map(RunFolder::Finished);
    }
    if [BEST_FILE, SESSION_FILE].iter().any(|f| folder.join(f).exists()) {
        return Err(RunFolderError::NotARun(folder.display().to_string()));
    }
    Ok(RunFolder::Fresh)
}

fn read_state(path: &Path, search: &Search) -> Result<SearchState, RunFolderError> {
    let file = read_state_file(path)?;
    if let Some(argument) = RunArguments::of(search).first_difference(&file.arguments) {
        return Err(RunFolderError::OtherRun(path.display().to_string(), argument));
    }
    Ok(file.into_state())
}

/// The run whose state is in `folder`, rebuilt from the arguments it was started with (to
/// run on `threads`), and its state: what the window resumes.
pub fn open_stopped(folder: &Path, threads: usize) -> Result<(Search, SearchState), RunFolderError> {
    let path = folder.join(STATE_FILE);
    let file = read_state_file(&path)?;
    let a = &file.arguments;
    let search = Search {
        settings: a.settings,
        plan: a.plan,
        from: a.from.clone(),
        threads,
        effort: a.solver,
        prune: super::search::Prune::Hopeless,
    };
    Ok((search, file.into_state()))
}

/// A state file read and checked for what any resume needs.
fn read_state_file(path: &Path) -> Result<StateFile, RunFolderError> {
    let shown = path.display().to_string();
    let text = files::read_text_up_to(path, STATE_MAX_BYTES)?;
    let file: StateFile = files::parse(&text, Format::Ron).map_err(|e| FileError::new(path, e))?;
    if file.format != STATE_FORMAT {
        return Err(RunFolderError::Format(shown, file.format));
    }
    if file.lines.is_empty() || file.survivors.is_empty() {
        return Err(RunFolderError::Empty(shown));
    }
    file.arguments
        .plan
        .validate()
        .map_err(|e| RunFolderError::Plan(shown, e))?;
    Ok(file)
}

impl StateFile {
    fn into_state(self) -> SearchState {
        SearchState {
            lines: self.lines,
            survivors: self.survivors.into_iter().map(Evaluated::from).collect(),
            archive: self.archive,
        }
    }
}

fn read_curve(path: &Path) -> Result<Vec<GenerationLine>, RunFolderError> {
    let text = files::read_text(path)?;
    csv::Reader::from_reader(text.as_bytes())
        .deserialize()
        .collect::<Result<Vec<GenerationLine>, _>>()
        .map_err(|e| RunFolderError::Curve(path.display().to_string(), e.to_string()))
}

/// Replaces the run's state in `folder` (created if missing) with `state`.
pub fn write_state(folder: &Path, search: &Search, state: &SearchState) -> Result<(), RunFolderError> {
    crate::files::saved_genomes::create_dir(folder)?;
    let file = StateFile {
        format: STATE_FORMAT,
        arguments: RunArguments::of(search),
        lines: state.lines.clone(),
        survivors: state.survivors.iter().map(SavedSurvivor::from).collect(),
        archive: state.archive.clone(),
    };
    files::write_replacing(&folder.join(STATE_FILE), to_text(&file, Format::Ron).as_bytes())?;
    Ok(())
}

/// Writes a finished run's results into `folder`, replacing what a run killed while writing
/// them left, then removes its state: `evolution.csv`, `best.ron` (the best genome, its
/// provenance naming the run) and `session.ron` (a session whose current generation is the
/// run's best nine distinct bodies). Returns the paths written.
pub fn finish(
    folder: &Path,
    name: &str,
    search: &Search,
    finished: &SearchState,
) -> Result<Vec<PathBuf>, RunFolderError> {
    crate::files::saved_genomes::create_dir(folder)?;
    let mut csv = csv::Writer::from_writer(Vec::new());
    for line in &finished.lines {
        // Numbers and words into memory: this cannot fail.
        let _ = csv.serialize(line);
    }
    let mut written = vec![folder.join(CURVE_FILE)];
    files::write_replacing(&written[0], &csv.into_inner().unwrap_or_default())?;
    if let Some(first) = finished.survivors.first() {
        let best = best_genome(name, search, first);
        written.push(folder.join(BEST_FILE));
        files::write_replacing(&written[1], to_text(&best, Format::Ron).as_bytes())?;
    }
    let session = session_of(search, finished.record(search, name));
    written.push(folder.join(SESSION_FILE));
    files::save_session(written.last().expect("just pushed"), &session)?;
    match std::fs::remove_file(folder.join(STATE_FILE)) {
        Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
            return Err(FileError::io(folder.join(STATE_FILE), &e).into());
        }
        _ => {}
    }
    Ok(written)
}

/// The genome file of robot `r`, its provenance naming run `name` and its fitness.
fn best_genome(name: &str, search: &Search, r: &Evaluated) -> crate::files::SavedGenome {
    let s = &search.settings;
    let solved = match search.effort {
        SolverEffort::Rule => String::new(),
        SolverEffort::Fixed(_) => format!(", solver {}", search.effort),
    };
    let provenance = crate::files::Provenance {
        seed: Some(s.seed),
        generation: Some(r.born),
        slot: Some(r.slot as u32),
        parent: Some(format!(
            "{name}: evolve, fitness {} {:.4}{solved}",
            search.plan.fitness.name(),
            r.fitness,
        )),
        mutation_rate: Some(s.rate.get()),
        draws: Some(r.individual.draws),
        ..crate::files::Provenance::new()
    };
    crate::files::SavedGenome::new(
        r.individual.genome.genotype(),
        r.individual.genome.params(),
        s.controller,
        provenance,
    )
    .on(s.task)
}

/// A session whose root is generation 0 of the run's seed and whose current generation is
/// the run's best, recorded as an automated run.
fn session_of(search: &Search, run: SearchRecord) -> crate::breeding::Session {
    use crate::breeding::{Origin, Session};
    let mut population = Population::random(search.settings);
    let mut session = Session::start(&population);
    if population.adopt_search(None, run.genomes.clone()).is_ok() {
        let origin = Origin::Searched {
            from: 0,
            robot: None,
            run,
        };
        session.record(origin, &population);
    }
    session
}
