//! Watchmaker: breed modular robots grown by a gene regulatory network. The folders are the
//! layers, each importing only those above it in this list:
//!
//! - `model`: the paper in plain Rust (genome, GRN, hormones, growth, body plan, measures).
//! - `breeding`: populations, the session's tree of generations and the pick rules, plain data.
//! - `sim`: Bevy plugins without a window (generations, physics, arena, controller, measures).
//! - `files`: genome and session files on disk, and the `saved_genomes/` folder.
//! - `export`: the build bundle, the MuJoCo model, the block palette, offscreen pictures.
//! - `runs`: batch work on the sim: headless runs, trials, solver effort, statistics.
//! - `view`: the window: meshes, camera, picking, the egui panels, growth replay.
//! - `cli`: clap and dispatch, and everything the commands print.

pub mod breeding;
pub mod cli;
pub mod export;
pub mod files;
pub mod model;
pub mod runs;
pub mod sim;
pub mod view;
