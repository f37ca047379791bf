//! Direct feedthrough (Model::answer): read after the inputs of a communication point are set,
//! the controller's outputs are those of that point's tick, whose command answers its own
//! measurement; read before, those of the last tick. Driven through the runtime layer the C
//! symbols call, with the plant model (tests/common).

mod common;

use common::*;

const H: f64 = 0.02;

fn hover(h: f64) -> Loop {
    Loop::new(false, plant(0.0, 1), |c| {
        ctrl_real(c, "z_ref", 1.0);
        ctrl_real(c, "comm_step", if h > 1e-3 { h } else { 0.0 });
    })
}

fn sum(f: [f64; 4]) -> f64 {
    f.iter().sum()
}

#[test]
fn the_outputs_answer_the_inputs_last_set() {
    let (mut a, mut b) = (hover(H), hover(H));
    for k in 0..50 {
        a.step(k as f64 * H, H);
        b.step(k as f64 * H, H);
    }
    // Before any input is set, reading changes nothing: the last tick's command.
    let last = a.f_cmd();
    assert_eq!(a.f_cmd(), last);
    // A measurement 0.2 m low is answered with more thrust at once.
    a.plant_to_ctrl();
    let mut low = a.states;
    low[8] -= 0.2;
    a.set_states(&low);
    let answered_low = a.f_cmd();
    assert!(sum(answered_low) > sum(last) + 0.1, "{answered_low:?} vs {last:?}");
    // Set back to the plant's: the tick runs again from the state before it, bit for bit as if
    // only the plant's had been set.
    a.plant_to_ctrl();
    b.plant_to_ctrl();
    let (fa, fb) = (a.f_cmd(), b.f_cmd());
    assert_eq!(fa.map(f64::to_bits), fb.map(f64::to_bits));
    assert_ne!(fa, answered_low);
    // And both fly on identically.
    for k in 50..150 {
        a.step(k as f64 * H, H);
        b.step(k as f64 * H, H);
    }
    assert_eq!(a.f_cmd().map(f64::to_bits), b.f_cmd().map(f64::to_bits));
    assert!((a.plant.measure().pos[2] - 1.0).abs() < 0.01);
}

/// The time from the onset to the first step over which the plant holds the spin mode's command
/// for the failed rotor (nothing, or its probe of spin_probe F_max = 0.15 x 3.985 N while the
/// pair lacks 1.3 m g), for a total loss of rotor 2 from t = 2 s at 20 ms steps, and the
/// altitude drop.
fn reaction(reading_first: bool) -> (f64, f64) {
    let mut l = hover(H);
    let (mut first, mut z_min) = (None, f64::INFINITY);
    for k in 0..250 {
        let t = k as f64 * H;
        if k == 100 {
            l.loss[1] = 1.0;
        }
        let held = if reading_first { l.step_reading_first(t, H) } else { l.step(t, H) };
        if k >= 100 && first.is_none() && held[1] <= 0.15 * 3.985 + 1e-12 {
            first = Some(t - 2.0);
        }
        z_min = z_min.min(l.plant.measure().pos[2]);
    }
    (first.expect("the failed rotor is stopped"), 1.0 - z_min)
}

#[test]
fn a_fault_is_answered_one_step_after_its_onset() {
    // The loss acts over [2.00, 2.02]; the measurement of 2.02 shows it and, read after it is
    // set, the command of 2.02 is the spin mode's.
    let (answered, drop_answered) = reaction(false);
    assert!((answered - H).abs() < 1e-9, "reacted {answered} s after the onset");
    // A master that reads first applies the command of 2.02's tick only from 2.04.
    let (read_first, drop_read_first) = reaction(true);
    assert!((read_first - 2.0 * H).abs() < 1e-9, "reacted {read_first} s after the onset");
    // The step saved is most of the drop (4 mm against 26 mm, F_max 2.5 x hover).
    assert!(
        drop_answered < 0.01 && drop_read_first < 0.05 && drop_answered < 0.5 * drop_read_first,
        "drops {drop_answered} {drop_read_first}"
    );
}
