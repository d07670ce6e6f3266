//! Watchmaker: breed modular robots grown by a gene regulatory network.
//!
//! `model` is the paper's developmental model in plain Rust; `storage` reads and writes genome
//! files; `cli` is the command line the binary runs.

pub mod cli;
pub mod headless;
pub mod model;
pub mod sim;
pub mod storage;
