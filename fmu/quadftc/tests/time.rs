//! Behaviour never depends on the absolute start time, and the work of one step is bounded.

mod common;

use std::time::Instant;

use common::*;
use fmi2_cs::instance as api;
use quadftc::QuadFtc;

/// A 5 s flight to x_ref = 0.5 m with a total loss of rotor 2 at 3 s, started at `t0`; returns
/// the rotor commands at every step.
fn fly(t0: f64) -> Vec<[f64; 4]> {
    let mut l = Loop::new_at(t0, plant(1e-3, 3), |ctrl| {
        ctrl_real(ctrl, "z_ref", 1.0);
        ctrl_real(ctrl, "x_ref", 0.5);
    });
    let h = 1e-3;
    (0..5000)
        .map(|k| {
            if k == 3000 {
                l.loss[1] = 1.0;
            }
            // The master's time as masters compute it: start + k h.
            l.step(t0 + k as f64 * h, h);
            l.f_cmd()
        })
        .collect()
}

#[test]
fn the_closed_loop_is_the_same_bit_for_bit_for_any_start_time() {
    let reference = fly(0.0);
    assert!(
        reference[2990].iter().all(|f| *f > 1.0),
        "hovering on four rotors before the fault: {:?}",
        reference[2990]
    );
    assert_eq!(reference[4999][1], 0.0, "rotor 2 is switched off after the fault");
    for t0 in [1e6, 1.7e9, -1e3, 123.456] {
        assert!(fly(t0) == reference, "start time {t0} changes the flight");
    }
}

#[test]
fn a_huge_step_is_refused_at_once() {
    for h in [1e6, 1e300] {
        let l = Loop::new_at(0.0, plant(0.0, 1), |ctrl| ctrl_real(ctrl, "z_ref", 1.0));
        let t = Instant::now();
        let st = unsafe { api::do_step::<QuadFtc>(l.ctrl, 0.0, h, 1) };
        assert_eq!(st, fmi2_cs::sys::fmi2Status_fmi2Error, "h = {h}");
        assert!(t.elapsed().as_secs_f64() < 0.5, "h = {h} took {:?} to refuse", t.elapsed());
    }
}
