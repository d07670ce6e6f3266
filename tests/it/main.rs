//! One integration-test binary (it links once): the CLI as a user runs it.

mod cli;
