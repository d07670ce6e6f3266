//! Watchmaker: breed modular robots grown by a gene regulatory network.
//!
//! `model` is the paper's developmental model in plain Rust; `sim` the Bevy plugins shared by
//! the window and the headless mode; `view` the window on top of them; `storage` reads and
//! writes genome files and `saved_genomes` the folder of them; `report` prints robot tables;
//! `cli` is what the binary runs.

pub mod build;
pub mod cli;
pub mod effort;
pub mod headless;
pub mod model;
pub mod picture;
pub mod report;
pub mod saved_genomes;
pub mod sim;
pub mod stats;
pub mod storage;
pub mod trial;
pub mod view;
