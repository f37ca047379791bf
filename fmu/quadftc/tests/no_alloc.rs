//! The controller's fmi2DoStep performs no heap allocation: a counting global allocator over
//! 10,000 closed-loop steps with the plant model, driven through the Rust layer the C symbols
//! call (tests/common; a global allocator in a test binary cannot see inside a dlopen'd
//! library). The plant FMU's step is checked likewise in fmu/quadplant/tests/no_alloc.rs. The
//! steps include the fault detection (which logs, with every category enabled) and the steps
//! after the reconfiguration, in each ftc_mode.

mod common;

use quad_testkit::{allocations, Counting};

use common::*;
use fmi2_cs::instance as api;
use quadftc::QuadFtc;

#[global_allocator]
static GLOBAL: Counting = Counting;

fn closed_loop(ftc_mode: i32, paper: bool) {
    closed_loop_with(ftc_mode, paper, 0.0, 1.0, 1e-3);
}

/// `motor_tau` on both sides (with comm_step = h when h > 1 ms), a loss of rotor 2 at step 3000.
fn closed_loop_with(ftc_mode: i32, paper: bool, motor_tau: f64, loss: f64, h: f64) {
    let mut cfg = plant_config(0.0, 1);
    cfg.motor_tau = motor_tau;
    let mut plant = quad_plant::sim::Sim::new(&cfg).unwrap();
    if paper {
        // The paper's setting: its eq. (1) and no thrust limits on either side.
        let mut cfg = plant_config(0.0, 1);
        cfg.kind = quad_plant::ModelKind::Paper;
        cfg.thrust_limits = false;
        plant = quad_plant::sim::Sim::new(&cfg).unwrap();
    }
    let mut l = Loop::new(true, plant, |ctrl| {
        ctrl_int(ctrl, "ftc_mode", ftc_mode);
        ctrl_bool(ctrl, "thrust_limits", !paper);
        ctrl_real(ctrl, "z_ref", 1.0);
        ctrl_real(ctrl, "motor_tau", motor_tau);
        ctrl_real(ctrl, "comm_step", if h > 1e-3 { h } else { 0.0 });
        // every category on, so the detection and the switch are logged from inside the step
        assert_eq!(unsafe { api::set_debug_logging::<QuadFtc>(ctrl, 1, 0, std::ptr::null()) }, OK);
    });
    let before = allocations();
    for k in 0..10_000 {
        if k == 3000 {
            l.loss[1] = loss;
        }
        l.step(k as f64 * h, h);
    }
    let n = allocations() - before;
    assert_eq!(
        l.ctrl_integer("failed_rotor"),
        2,
        "ftc_mode {ftc_mode}: the fault was detected inside the measured steps"
    );
    assert_eq!(n, 0, "ftc_mode {ftc_mode}: {n} heap allocations in 10,000 steps");
}

#[test]
fn no_allocation_in_the_step_path_in_every_ftc_mode() {
    closed_loop(2, false);
    closed_loop(1, true);
    closed_loop(0, true);
}

#[test]
fn no_allocation_when_a_master_iterates_on_the_inputs() {
    // Each point's tick runs twice: for a measurement 5 cm off, then again from the state
    // before it for the plant's (direct feedthrough), through the loss of rotor 2.
    let mut l = Loop::new(true, plant(0.0, 1), |ctrl| ctrl_real(ctrl, "z_ref", 1.0));
    let before = allocations();
    for k in 0..5_000 {
        if k == 3000 {
            l.loss[1] = 1.0;
        }
        l.step_iterating(k as f64 * 1e-3, 1e-3, 0.05);
    }
    let n = allocations() - before;
    assert_eq!(l.ctrl_integer("failed_rotor"), 2);
    assert!((l.plant.measure().pos[2] - 1.0).abs() < 0.05);
    assert_eq!(n, 0, "{n} heap allocations in 5,000 iterated steps");
}

#[test]
fn no_allocation_with_real_motors_partial_losses_and_long_steps() {
    // the lag-augmented spin mode, the four-rotor mode, the delayed design at 5 ms steps
    closed_loop_with(2, false, 0.02, 1.0, 1e-3);
    closed_loop_with(2, false, 0.0, 0.65, 1e-3);
    closed_loop_with(2, false, 0.0, 1.0, 5e-3);
}
