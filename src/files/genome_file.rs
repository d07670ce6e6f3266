//! Genome files (SPEC 8): a genome, the development parameters it is meant for and where it
//! came from. Every read is validated (the genome checks itself while it is deserialised),
//! and so are the parameters.

use super::disk::{FileError, load_with, write_new};
use super::text::{Format, Names, ParseError, Peek, Versions, parse, peek, to_text};
use crate::model::{
    Block, BlockCounts, BodyPlan, Controller, DevParams, Developed, DirectGenome, Encoding, Gait, Genotype,
    GrnGenome, GrowthStep, Morphology, Task, default_max_modules,
};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// The newest version of the genome format this app reads. Version 2 added the controller
/// (a version-1 file means the oscillator), version 3 the encoding and the module limit (a
/// file without them holds a GRN genome), version 4 the Sensing controller, version 5 the
/// task, version 6 a learned gait: a genome is written at 6 when it carries a gait, else at 5
/// when its task is not flat, else at 4 when it names Sensing, at 3 otherwise.
pub const FORMAT_VERSION: u32 = VERSIONS.gaits;

const VERSIONS: Versions = Versions {
    before_sensing: 3,
    sensing: 4,
    tasks: 5,
    gaits: 6,
};

/// What decides a genome file's version.
#[derive(Clone, Copy, Debug)]
pub struct Written {
    pub controller: Controller,
    pub task: Task,
    pub gait: bool,
}

fn names(w: Written) -> Names<std::iter::Once<Controller>, std::iter::Once<Task>> {
    Names {
        controllers: std::iter::once(w.controller),
        tasks: std::iter::once(w.task),
        gait: w.gait,
    }
}

/// The version a genome file holding `written` is written at.
pub fn written_version(written: Written) -> u32 {
    VERSIONS.written(names(written))
}

/// Where a genome came from, so a lineage can be traced and replayed.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Provenance {
    /// Version of Watchmaker that wrote the file.
    #[serde(default)]
    pub app_version: String,
    /// Seed of the draw that produced this genome (generation seed for a population).
    #[serde(default)]
    pub seed: Option<u64>,
    #[serde(default)]
    pub generation: Option<u32>,
    /// Slot in its generation, 0..9.
    #[serde(default)]
    pub slot: Option<u32>,
    /// Name of the parent's file (or a description) when this genome is a mutant.
    #[serde(default)]
    pub parent: Option<String>,
    #[serde(default)]
    pub mutation_rate: Option<f64>,
    /// Draws the viability filter needed for this genome.
    #[serde(default)]
    pub draws: Option<u32>,
    /// The line limit of its generation, when it had one (at most this many of the nine
    /// were lines).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_lines: Option<usize>,
    /// How its gait was learned, when it carries one (SPEC 14).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub learned: Option<String>,
}

impl Provenance {
    pub fn new() -> Self {
        Provenance {
            app_version: env!("CARGO_PKG_VERSION").into(),
            ..Provenance::default()
        }
    }
}

/// A genome file: the genome, the development parameters it is meant for, and its provenance.
/// On disk it is a [`GenomeFile`] whose `encoding` says what `genome` holds.
#[derive(Clone, Debug, PartialEq)]
pub struct SavedGenome {
    pub format_version: u32,
    pub max_steps: usize,
    pub max_stem_cells: usize,
    pub max_modules: usize,
    /// What drove its hinges (SPEC 9); absent in version 1, which means the oscillator.
    pub controller: Controller,
    /// What it was bred on (SPEC 13); absent before version 5, which means flat ground.
    pub task: Task,
    pub provenance: Provenance,
    pub genome: Genotype,
    /// A gait learned for its body (SPEC 14); absent before version 6.
    pub gait: Option<Gait>,
}

/// A genome file's fields, `genome` being a GRN genome or a direct one.
#[derive(Serialize, Deserialize)]
struct GenomeFile<G> {
    format_version: u32,
    /// Absent before version 3, which means the GRN.
    #[serde(default)]
    encoding: Encoding,
    max_steps: usize,
    max_stem_cells: usize,
    #[serde(default = "default_max_modules")]
    max_modules: usize,
    #[serde(default)]
    controller: Controller,
    #[serde(default, skip_serializing_if = "Task::is_flat")]
    task: Task,
    provenance: Provenance,
    genome: G,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    gait: Option<Gait>,
}

impl<G> GenomeFile<G> {
    /// The file's genome wrapped as a genotype; a direct genome's controller is sine whatever
    /// the file says.
    fn saved(self, wrap: fn(G) -> Genotype) -> SavedGenome {
        let genome = wrap(self.genome);
        SavedGenome {
            format_version: self.format_version,
            max_steps: self.max_steps,
            max_stem_cells: self.max_stem_cells,
            max_modules: self.max_modules,
            controller: genome.controller(self.controller),
            task: self.task,
            provenance: self.provenance,
            genome,
            gait: self.gait,
        }
    }
}

impl Serialize for SavedGenome {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match &self.genome {
            Genotype::Grn(g) => self.file(g).serialize(s),
            Genotype::Direct(d) => self.file(d).serialize(s),
        }
    }
}

impl SavedGenome {
    pub fn new(genome: Genotype, params: DevParams, controller: Controller, provenance: Provenance) -> Self {
        let controller = genome.controller(controller);
        SavedGenome {
            format_version: written_version(Written {
                controller,
                task: Task::Flat,
                gait: false,
            }),
            max_steps: params.max_steps,
            max_stem_cells: params.max_stem_cells,
            max_modules: params.max_modules,
            controller,
            task: Task::Flat,
            provenance,
            genome,
            gait: None,
        }
    }

    /// The same genome, bred on `task` (its version follows).
    pub fn on(mut self, task: Task) -> Self {
        self.task = task;
        self.format_version = written_version(self.written());
        self
    }

    /// The same genome driven by `gait` (its version follows).
    pub fn with_gait(mut self, gait: Option<Gait>) -> Self {
        self.gait = gait;
        self.format_version = written_version(self.written());
        self
    }

    /// What decides its version.
    pub fn written(&self) -> Written {
        Written {
            controller: self.controller,
            task: self.task,
            gait: self.gait.is_some(),
        }
    }

    fn file<'a, G>(&'a self, genome: &'a G) -> GenomeFile<&'a G> {
        GenomeFile {
            format_version: self.format_version,
            encoding: self.genome.encoding(),
            max_steps: self.max_steps,
            max_stem_cells: self.max_stem_cells,
            max_modules: self.max_modules,
            controller: self.controller,
            task: self.task,
            provenance: self.provenance.clone(),
            genome,
            gait: self.gait.clone(),
        }
    }

    pub fn params(&self) -> DevParams {
        DevParams {
            max_steps: self.max_steps,
            max_stem_cells: self.max_stem_cells,
            max_modules: self.max_modules,
        }
    }

    /// What the genome grows into with its own parameters.
    pub fn body_plan(&self) -> BodyPlan {
        self.genome.body_plan(self.params())
    }
}

/// The `develop --json` document and the body-plan JSON of an export (SPEC 8).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Development {
    #[serde(default)]
    pub encoding: Encoding,
    pub max_steps: usize,
    pub max_stem_cells: usize,
    #[serde(default = "default_max_modules")]
    pub max_modules: usize,
    pub counts: BlockCounts,
    pub actuated_hinges: usize,
    /// Smallest and largest voxel on each axis.
    pub bounding_box: [[i32; 3]; 2],
    /// Every measure of the body (`model/body/measures.rs`).
    pub morphology: Morphology,
    /// Birth order; block 0 is the zygote's own cell.
    pub blocks: Vec<Block>,
    /// The GRN's growth log (empty for a direct genome).
    pub steps: Vec<GrowthStep>,
    /// A direct genome's nodes: the blocks each laid (empty for one not expressed, and for a
    /// GRN genome).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub modules: Vec<Vec<usize>>,
}

impl Development {
    pub fn new(grown: &Developed, plan: &BodyPlan) -> Self {
        let (lo, hi) = plan.bounding_box();
        let params = grown.params();
        let (encoding, steps, modules) = match grown {
            Developed::Grn { growth, .. } => (Encoding::Grn, growth.steps.clone(), Vec::new()),
            Developed::Direct { laid, .. } => (Encoding::Direct, Vec::new(), laid.blocks.clone()),
        };
        Development {
            encoding,
            max_steps: params.max_steps,
            max_stem_cells: params.max_stem_cells,
            max_modules: params.max_modules,
            counts: plan.counts(),
            actuated_hinges: plan.actuated_hinges(),
            bounding_box: [lo.into(), hi.into()],
            morphology: Morphology::of(plan),
            blocks: plan.blocks.clone(),
            steps,
            modules,
        }
    }
}

/// Reads a genome document: a saved file, or a bare genome (which gets the default
/// development parameters and an empty provenance).
pub fn parse_genome(text: &str, format: Format) -> Result<SavedGenome, ParseError> {
    let peek = peek(text, format, FORMAT_VERSION)?;
    let bare = matches!(
        peek,
        Some(Peek {
            format_version: None,
            genome: false,
            ..
        })
    );
    let saved = match peek {
        _ if bare => SavedGenome::new(
            Genotype::Grn(parse(text, format)?),
            DevParams::default(),
            Controller::Oscillator,
            Provenance::default(),
        ),
        Some(Peek {
            encoding: Some(Encoding::Direct),
            ..
        }) => parse::<GenomeFile<DirectGenome>>(text, format)?.saved(Genotype::Direct),
        _ => parse::<GenomeFile<GrnGenome>>(text, format)?.saved(Genotype::Grn),
    };
    if saved.format_version == 0 {
        return Err(ParseError::VersionZero);
    }
    VERSIONS.check(saved.format_version, names(saved.written()))?;
    // The one place development parameters from outside are checked.
    saved.params().validate()?;
    if let Some(gait) = &saved.gait {
        gait.validate(saved.body_plan().motors_per_hinge().len())?;
    }
    Ok(saved)
}

/// Loads a genome file; the format comes from the extension, or from the content.
pub fn load(path: &Path) -> Result<SavedGenome, FileError> {
    load_with(path, parse_genome)
}

/// Saves a genome document under `path` (or a free variant of it) in `format`.
pub fn save_new(path: &Path, saved: &SavedGenome, format: Format) -> Result<PathBuf, FileError> {
    write_new(path, to_text(saved, format).as_bytes())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::files::text::parse;
    use crate::model::seeded_rng;
    use proptest::prelude::*;

    fn grn(s: &mut SavedGenome) -> &mut GrnGenome {
        match &mut s.genome {
            Genotype::Grn(g) => g,
            Genotype::Direct(_) => panic!("a GRN genome"),
        }
    }

    fn saved(seed: u64) -> SavedGenome {
        let provenance = Provenance {
            seed: Some(seed),
            ..Provenance::new()
        };
        SavedGenome::new(
            Genotype::Grn(GrnGenome::random(&mut seeded_rng(seed))),
            DevParams::default(),
            Controller::Oscillator,
            provenance,
        )
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(32))]
        #[test]
        fn ron_and_json_round_trips_are_exact(seed in any::<u64>()) {
            let s = saved(seed);
            for format in [Format::Ron, Format::Json] {
                let back = parse_genome(&to_text(&s, format), format).unwrap();
                prop_assert_eq!(&back, &s);
                // bit-exact floats, not just ==
                for (a, b) in back.genome.grn().unwrap().hormones.iter().zip(&s.genome.grn().unwrap().hormones) {
                    prop_assert_eq!(a.to_bits(), b.to_bits());
                }
            }
        }

        #[test]
        fn growth_json_round_trips(seed in any::<u64>()) {
            let g = GrnGenome::random(&mut seeded_rng(seed));
            let (grown, plan) = Genotype::Grn(g).grow(DevParams::default());
            let development = Development::new(&grown, &plan);
            let back: Development = parse(&to_text(&development, Format::Json), Format::Json).unwrap();
            prop_assert_eq!(back, development);
        }
    }

    #[test]
    fn a_bare_genome_is_accepted_with_default_parameters() {
        let g = saved(3).genome;
        for format in [Format::Ron, Format::Json] {
            let back = parse_genome(&to_text(g.grn().unwrap(), format), format).unwrap();
            assert_eq!(back.genome, g);
            assert_eq!(back.params(), DevParams::default());
        }
    }

    #[test]
    fn a_genome_bred_off_flat_ground_is_written_at_version_5_and_refused_below_it() {
        let flat = to_text(&saved(4), Format::Ron);
        assert!(flat.contains("format_version: 3") && !flat.contains("task"));
        assert_eq!(parse_genome(&flat, Format::Ron).unwrap().task, Task::Flat);
        for task in [Task::Steps, Task::Rough { seed: 12 }, Task::Push] {
            let on = saved(4).on(task);
            for format in [Format::Ron, Format::Json] {
                let text = to_text(&on, format);
                let back = parse_genome(&text, format).unwrap();
                assert_eq!((back.format_version, back.task), (5, task));
                assert!(text.contains(&format!("\"{task}\"")), "{text}");
            }
            let older = to_text(&on, Format::Ron).replacen("format_version: 5", "format_version: 4", 1);
            assert_eq!(
                parse_genome(&older, Format::Ron).unwrap_err().to_string(),
                format!("the {task} task needs format_version 5, and this file says 4")
            );
        }
        let unknown = to_text(&saved(4).on(Task::Steps), Format::Ron).replacen("\"steps\"", "\"stairs\"", 1);
        let error = parse_genome(&unknown, Format::Ron).unwrap_err().to_string();
        assert!(error.contains("unknown task \"stairs\""), "{error}");
    }

    #[test]
    fn a_genome_with_a_gait_is_written_at_version_6_and_refused_below_it_or_out_of_range() {
        let hinges = |s: &SavedGenome| s.body_plan().motors_per_hinge().len();
        let plain = (1..).map(saved).find(|s| hinges(s) > 0).unwrap();
        let hinges = hinges(&plain);
        let gait = crate::model::Gait::start(&[0]);
        let with = plain.clone().on(Task::Steps).with_gait(Some(gait.clone()));
        let text = to_text(&with, Format::Ron);
        assert!(text.contains("format_version: 6") && text.contains("period_s: 6.0"));
        let back = parse_genome(&text, Format::Ron).unwrap();
        assert_eq!((back.gait.as_ref(), back.task), (Some(&gait), Task::Steps));
        assert_eq!(
            parse_genome(&to_text(&with, Format::Json), Format::Json).unwrap(),
            back
        );
        assert!(
            !to_text(&plain, Format::Ron).contains("gait"),
            "no gait, no field"
        );
        let older = text.replacen("format_version: 6", "format_version: 5", 1);
        let e = parse_genome(&older, Format::Ron).unwrap_err().to_string();
        assert_eq!(e, "a learned gait needs format_version 6, and this file says 5");
        let slow = text.replacen("period_s: 6.0", "period_s: 30.0", 1);
        let e = parse_genome(&slow, Format::Ron).unwrap_err().to_string();
        assert!(e.contains("period must be 1..=12 s, not 30"), "{e}");
        let beyond = text.replacen("hinge: 0,", &format!("hinge: {hinges},"), 1);
        let e = parse_genome(&beyond, Format::Ron).unwrap_err().to_string();
        assert!(e.contains(&format!("names hinge {hinges}")), "{e}");
    }

    #[test]
    fn a_version_1_file_reads_as_the_oscillator() {
        let mut v1 = to_text(&saved(4), Format::Ron).replacen("format_version: 3", "format_version: 1", 1);
        v1 = v1.replacen("    controller: Oscillator,\n", "", 1);
        assert!(!v1.contains("controller"), "{}", &v1[..200]);
        let back = parse_genome(&v1, Format::Ron).unwrap();
        assert_eq!(
            (back.format_version, back.controller),
            (1, Controller::Oscillator)
        );
        let mut grn = saved(4);
        grn.controller = Controller::Grn;
        assert_eq!(
            parse_genome(&to_text(&grn, Format::Json), Format::Json).unwrap(),
            grn
        );
    }

    #[test]
    fn only_a_sensing_genome_is_written_at_version_4() {
        let sensing = SavedGenome::new(
            saved(5).genome,
            DevParams::default(),
            Controller::Sensing,
            Provenance::new(),
        );
        let text = to_text(&sensing, Format::Ron);
        assert!(text.contains("format_version: 4") && text.contains("controller: Sensing"));
        assert_eq!(parse_genome(&text, Format::Ron).unwrap(), sensing);
        assert!(to_text(&saved(5), Format::Ron).contains("format_version: 3"));
    }

    #[test]
    fn json_field_names_are_the_spec_ones() {
        let g = Genotype::Grn(GrnGenome::random(&mut seeded_rng(1)));
        let (grown, plan) = g.develop(DevParams::default());
        let json: serde_json::Value = serde_json::to_value(Development::new(&grown, &plan)).unwrap();
        let hinge = json["blocks"]
            .as_array()
            .unwrap()
            .iter()
            .find(|b| b["kind"] == "Hinge");
        if let Some(h) = hinge {
            assert_eq!(h["axis"].as_array().unwrap().len(), 3);
            assert_eq!(h["forward"].as_array().unwrap().len(), 3);
        }
        let organism = grown.organism_at(&plan, grown.steps()).unwrap();
        let zygote: [i32; 3] = organism.cells()[0].pos.into();
        assert_eq!(json["blocks"][0]["pos"], serde_json::json!(zygote));
        let noop = json["blocks"]
            .as_array()
            .unwrap()
            .iter()
            .find(|b| b["kind"] == "Noop")
            .unwrap();
        assert!(noop.get("axis").is_none() && noop.get("forward").is_none());
        let first = &json["steps"][0];
        assert_eq!(first["t"], 0);
        assert_eq!(first["actions"][0]["stem"], 0);
        assert!(first["actions"][0]["action"].is_string());
        let saved = serde_json::to_value(saved(1)).unwrap();
        assert_eq!(saved["genome"]["proteins"][0]["kind"], "Output");
        assert_eq!(saved["genome"]["hormones"].as_array().unwrap().len(), 7744);
        assert_eq!(saved["format_version"], 3);
        assert_eq!(saved["controller"], "Oscillator");
    }

    /// Bad genome files, each with its format and what its error must say.
    fn bad_files() -> Vec<(String, Format, &'static str)> {
        let mut files = bad_genomes();
        files.extend(bad_texts());
        files
    }

    /// Genomes out of range, written out whole.
    fn bad_genomes() -> Vec<(String, Format, &'static str)> {
        let mut hormones_short = saved(1);
        grn(&mut hormones_short).hormones.pop();
        let mut outputs_late = saved(1);
        grn(&mut outputs_late).proteins.swap(0, 12);
        let mut tag = saved(1);
        grn(&mut tag).proteins[12].enhancer = 64;
        let mut beta = saved(1);
        grn(&mut beta).beta = 7.0;
        let mut nan = saved(1);
        grn(&mut nan).hormones[100] = f64::NAN;
        vec![
            (
                to_text(&tag, Format::Ron),
                Format::Ron,
                "proteins[12].enhancer = 64 is outside 0..=63",
            ),
            (
                to_text(&beta, Format::Ron),
                Format::Ron,
                "beta = 7.0 is outside [0.5, 2.0]",
            ),
            (
                to_text(&hormones_short, Format::Json),
                Format::Json,
                "hormones has 7743 checkpoints",
            ),
            (to_text(&nan, Format::Ron), Format::Ron, "hormones[100] = NaN"),
            (to_text(&outputs_late, Format::Ron), Format::Ron, "proteins[0] is"),
        ]
    }

    /// A good file's text cut, emptied or edited by hand.
    fn bad_texts() -> Vec<(String, Format, &'static str)> {
        let good = to_text(&saved(1), Format::Ron);
        let json = to_text(&saved(1), Format::Json);
        let swap_first = |text: &str, from: &str, to: &str| text.replacen(from, to, 1);
        vec![
            (good[..good.len() / 2].to_string(), Format::Ron, "line "),
            (
                swap_first(&good, "format_version: 3", "format_version: 7"),
                Format::Ron,
                "format_version 7 is newer",
            ),
            (
                swap_first(&good, "controller: Oscillator", "controller: Sensing"),
                Format::Ron,
                "the sensing controller needs format_version 4, and this file says 3",
            ),
            (
                swap_first(&json, "\"format_version\": 3", "\"format_version\": 9"),
                Format::Json,
                "format_version 9 is newer",
            ),
            (
                swap_first(&good, "max_steps: 20", "max_steps: 0"),
                Format::Ron,
                "max_steps = 0 is outside",
            ),
            (
                swap_first(&json, "\"beta\": ", "\"beta\": \"x\", \"zz\": "),
                Format::Json,
                "genome.beta",
            ),
            (
                swap_first(&good, "controller: Oscillator", "controller: Square"),
                Format::Ron,
                "controller",
            ),
            ("  \n".into(), Format::Json, "the file is empty"),
            ("[1, 2]".into(), Format::Json, "expected"),
        ]
    }

    fn direct(seed: u64) -> SavedGenome {
        let genome = Genotype::random(Encoding::Direct, &mut seeded_rng(seed));
        SavedGenome::new(
            genome,
            DevParams::default(),
            Controller::Oscillator,
            Provenance::new(),
        )
    }

    #[test]
    fn a_direct_genome_file_round_trips_and_says_its_encoding() {
        for seed in 0..16 {
            let d = direct(seed);
            assert_eq!(
                d.controller,
                Controller::Sine,
                "a direct genome's servos are sine-driven"
            );
            for format in [Format::Ron, Format::Json] {
                let text = to_text(&d, format);
                assert!(text.contains("Direct") && text.contains("nodes"), "{text}");
                assert_eq!(parse_genome(&text, format).unwrap(), d);
            }
        }
        let json = serde_json::to_value(direct(1)).unwrap();
        assert_eq!(json["encoding"], "Direct");
        assert_eq!(json["max_modules"], 20);
        assert!(json["genome"]["nodes"][0]["parent"].is_number());
    }

    /// Direct genome files edited by hand, each with what its error must say.
    fn bad_direct_files() -> Vec<(String, Format, &'static str)> {
        let good = to_text(&direct(1), Format::Ron);
        let json = to_text(&direct(1), Format::Json);
        let mut late = direct(1);
        if let Genotype::Direct(d) = &mut late.genome {
            d.nodes[0].parent = 3;
        }
        let mut face = direct(1);
        if let Genotype::Direct(d) = &mut face.genome {
            d.nodes[0].face = 6;
        }
        let mut many = direct(1);
        if let Genotype::Direct(d) = &mut many.genome {
            d.nodes = vec![d.nodes[0]; 1001];
        }
        vec![
            (
                to_text(&late, Format::Ron),
                Format::Ron,
                "node 1 names parent 3, which does not come before it",
            ),
            (
                to_text(&face, Format::Json),
                Format::Json,
                "node 1 names face 6; faces are 0..=5",
            ),
            (
                to_text(&many, Format::Json),
                Format::Json,
                "1001 nodes are more than a direct genome may hold (1000)",
            ),
            (
                good.replacen("max_modules: 20", "max_modules: 5000", 1),
                Format::Ron,
                "max_modules = 5000 is outside 1..=1000",
            ),
            (
                json.replacen("\"Direct\"", "\"LSystem\"", 1),
                Format::Json,
                "encoding",
            ),
            (
                good.replacen("encoding: Direct", "encoding: Grn", 1),
                Format::Ron,
                "genome",
            ),
            (good[..good.len() * 2 / 3].to_string(), Format::Ron, "line "),
        ]
    }

    #[test]
    fn each_bad_direct_file_is_refused_in_one_line() {
        for (text, format, expected) in bad_direct_files() {
            let err = parse_genome(&text, format).unwrap_err().to_string();
            assert!(err.contains(expected), "expected {expected:?} in {err:?}");
            assert!(!err.contains('\n'), "one line: {err:?}");
        }
    }

    #[test]
    fn each_bad_file_is_refused_with_its_field_named() {
        for (text, format, expected) in bad_files() {
            let err = parse_genome(&text, format).unwrap_err().to_string();
            assert!(err.contains(expected), "expected {expected:?} in {err:?}");
            assert!(!err.contains('\n'), "one line: {err:?}");
        }
    }
}
