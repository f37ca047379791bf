//! Shared by the closed-loop integration tests: the packaged FMUs and one experiment run, and
//! an in-process closed loop through the runtime layer (inproc).
#![allow(dead_code)]

pub mod inproc;

use std::path::PathBuf;

use quadsim::experiments::{Experiment, Metrics};
use quadsim::Trace;

pub fn fmu_dir() -> PathBuf {
    let d = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("target/fmu");
    assert!(d.join("quadftc.fmu").exists(), "{} has no FMUs: run `cargo xtask fmu` first", d.display());
    d
}

pub fn run(e: &Experiment) -> (Trace, Metrics) {
    let tr = e.run(&fmu_dir()).unwrap_or_else(|err| panic!("{}: {err}", e.name));
    let m = Metrics::of(e, &tr);
    (tr, m)
}
