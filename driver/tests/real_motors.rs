//! Fault-tolerant control with real motors (issue #17), through the FMUs in the physical setting
//! (rigid body, 0 <= F_i <= F_max on both sides, ftc_mode 2): motor lags told to the controller
//! (`motor_tau`), partial losses flown on four rotors, 20 ms communication steps (`comm_step`).
//! The bounds are the issue's; docs/ftc_real_motors.md has the design and the numbers. Every
//! experiment is a variation of the catalogue's (experiments/catalog.toml).

use quadsim::experiments::{Experiment, Metrics, HOVER};
use quadsim::{Side, Trace};

mod common;
use common::run;

fn total(rotor: usize, plant_tau: f64, told_tau: f64) -> Experiment {
    Experiment::of("scenario1_physical_mode2")
        .named(&format!("total_r{rotor}_plant{plant_tau}_told{told_tau}"))
        .loss(rotor, 14.0, 1.0)
        .plant("motor_tau", plant_tau)
        .ctrl("motor_tau", told_tau)
}

/// The largest |z - z_ref| from the fault on, and whether the spin mode (ftc_state 2) ever ran.
fn after_fault(e: &Experiment, tr: &Trace) -> (f64, bool) {
    let spec = e.spec();
    let tf = spec.fault_time().unwrap();
    let (z, state) = (tr.col("z"), tr.col("ftc_state"));
    let mut err: f64 = 0.0;
    let mut spin = false;
    for k in 0..tr.time.len() {
        if tr.time[k] >= tf {
            err = err.max((z[k] - spec.reference.at(tr.time[k])[2]).abs());
            spin |= state[k] == 2.0;
        }
    }
    (err, spin)
}

/// A loss of `loss` of `rotor` at 14 s in hover, F_max `f_max`, at `step`, with `extra`
/// parameters (Real) on either side.
fn hover_loss(
    name: &str,
    rotor: usize,
    loss: f64,
    f_max: f64,
    step: f64,
    extra: &[(Side, &'static str, f64)],
) -> Experiment {
    let e = Experiment::of("scenario1_physical_mode2").named(name).loss(rotor, 14.0, loss).f_max(f_max).step(step);
    extra.iter().fold(e, |e, &(side, n, x)| if side == Side::Plant { e.plant(n, x) } else { e.ctrl(n, x) })
}

fn in_limits(e: &Experiment, m: &Metrics) {
    let f_max = e.thrust_max();
    assert!(m.min_cmd >= 0.0 && m.max_cmd <= f_max, "{}: commands in [{}, {}]", e.name(), m.min_cmd, m.max_cmd);
}

#[test]
fn total_loss_of_any_rotor_with_a_20_ms_motor_lag() {
    quad_testkit::needs_fmus!();
    for rotor in 1..=4 {
        let e = total(rotor, 0.02, 0.02);
        let (_, m) = run(&e);
        let n = e.name();
        assert_eq!(m.detected_rotor, rotor as i32, "{n}: diagnosis");
        assert!(!m.lost && m.stable, "{n}: lost {} stable {}", m.lost, m.stable);
        assert!(m.max_alt_drop < 0.03, "{n}: altitude drop {}", m.max_alt_drop);
        assert!(m.max_tilt_deg < 15.0, "{n}: tilt {} deg", m.max_tilt_deg);
        assert!(m.max_horiz_exc < 0.3, "{n}: horizontal error {}", m.max_horiz_exc);
        in_limits(&e, &m);
    }
}

#[test]
fn total_loss_of_any_rotor_with_a_50_ms_motor_lag() {
    quad_testkit::needs_fmus!();
    for rotor in 1..=4 {
        let e = total(rotor, 0.05, 0.05);
        let (_, m) = run(&e);
        let n = e.name();
        assert!(!m.lost && m.stable, "{n}: lost {} stable {}", m.lost, m.stable);
        assert!(m.max_alt_drop < 0.3, "{n}: altitude drop {}", m.max_alt_drop);
        assert!(m.max_tilt_deg < 40.0, "{n}: tilt {} deg", m.max_tilt_deg);
        assert!(m.max_horiz_exc < 1.0, "{n}: horizontal error {}", m.max_horiz_exc);
        in_limits(&e, &m);
    }
}

#[test]
fn a_lag_the_controller_is_told_of_is_flown_far_beyond_one_it_is_not() {
    quad_testkit::needs_fmus!();
    // Not told, the spin mode is designed for half of LAG_DOUBT (10 ms): it flies 0 to 50 ms and
    // loses the vehicle from 60 ms on; told, it flies 70 ms, and a design for 50 ms holds plant
    // lags of 25 and 75 ms.
    let (_, m) = run(&total(2, 0.07, 0.0));
    assert!(m.lost, "70 ms not told: {m:?}");
    for (plant, told) in [(0.0, 0.0), (0.03, 0.0), (0.05, 0.0), (0.07, 0.07), (0.025, 0.05), (0.075, 0.05)] {
        let e = total(2, plant, told);
        let (_, m) = run(&e);
        assert!(!m.lost && m.stable, "{}: {m:?}", e.name());
    }
}

#[test]
fn a_loss_of_065_at_2_2_x_hover_is_flown_on_four_rotors() {
    quad_testkit::needs_fmus!();
    for rotor in 1..=4 {
        let e = Experiment::of("scenario1_physical_mode2")
            .named(&format!("partial_r{rotor}"))
            .loss(rotor, 14.0, 0.65)
            .f_max(2.2 * HOVER);
        let (tr, m) = run(&e);
        let (err, spin) = after_fault(&e, &tr);
        let n = e.name();
        assert_eq!(m.detected_rotor, rotor as i32, "{n}: diagnosis");
        assert!(m.detection_time.unwrap() <= 0.05 && m.switch_time.unwrap() <= 0.05, "{n}: {m:?}");
        assert!(!spin, "{n}: the spin mode ran");
        assert!(err < 0.2, "{n}: {err} m off the altitude reference");
        assert!(!m.lost && m.stable, "{n}: lost {} stable {}", m.lost, m.stable);
        in_limits(&e, &m);
    }
}

#[test]
fn a_loss_of_065_at_2_2_x_hover_is_flown_on_four_rotors_at_20_ms_steps() {
    quad_testkit::needs_fmus!();
    // The same loss at the longest step, with no lag and with a 47.5 ms lag told: the
    // vehicle spins at 2.9 rad/s in yaw (given up) and the attitude loops hold it. Before the RBF
    // adaptation was bounded with the switching term (delayed_gains), its undamped loop rang into
    // a roll limit cycle of +-10 degrees and more and the vehicle was lost.
    for rotor in 1..=4 {
        for lag in [0.0, 0.0475] {
            let e = hover_loss(
                &format!("partial_step20_r{rotor}_lag{lag}"),
                rotor,
                0.65,
                2.2 * HOVER,
                0.02,
                &[
                    (Side::Plant, "motor_tau", lag),
                    (Side::Controller, "motor_tau", lag),
                    (Side::Controller, "comm_step", 0.02),
                ],
            );
            let (tr, m) = run(&e);
            let (err, spin) = after_fault(&e, &tr);
            let n = e.name();
            assert_eq!(m.detected_rotor, rotor as i32, "{n}: diagnosis");
            assert!(!spin, "{n}: the spin mode ran");
            assert!(err < 0.2 && m.max_tilt_deg < 10.0, "{n}: {err} m off, tilt {} deg", m.max_tilt_deg);
            assert!(!m.lost && m.stable, "{n}: lost {} stable {}", m.lost, m.stable);
            in_limits(&e, &m);
        }
    }
}

#[test]
fn losses_from_one_half_are_decided_within_50_ms() {
    quad_testkit::needs_fmus!();
    for (loss, four_rotors) in [(0.5, true), (0.65, true), (0.7, true), (0.9, false), (1.0, false)] {
        let e = Experiment::of("scenario1_physical_mode2").named(&format!("loss{loss}")).loss(3, 14.0, loss);
        let (tr, m) = run(&e);
        let (_, spin) = after_fault(&e, &tr);
        assert!(m.detection_time.unwrap() <= 0.05 && m.switch_time.unwrap() <= 0.05, "{}: {m:?}", e.name());
        assert_eq!(spin, !four_rotors, "{}: spin mode", e.name());
        assert!(!m.lost && m.stable, "{}: {m:?}", e.name());
    }
}

#[test]
fn twenty_ms_communication_steps_fly_both_scenarios() {
    quad_testkit::needs_fmus!();
    for base in
        [Experiment::of("scenario1_physical_mode2").loss(3, 14.0, 1.0), Experiment::of("scenario2_physical_mode2")]
    {
        for noise in [false, true] {
            let e = base.clone().named(&format!("step20_{}_{noise}", base.name())).step(0.02).noise(noise);
            let e = e.ctrl("comm_step", 0.02);
            let (tr, m) = run(&e);
            let n = e.name();
            let before = tr.time.iter().zip(tr.col("failed_rotor")).filter(|(t, _)| **t < 14.0);
            assert!(before.into_iter().all(|(_, f)| *f == 0.0), "{n}: a flag before the fault");
            assert_eq!(m.detected_rotor, e.rotor().unwrap() as i32, "{n}: diagnosis");
            assert!(!m.lost && m.stable, "{n}: {m:?}");
            in_limits(&e, &m);
        }
    }
}

#[test]
fn masters_with_steps_of_30_and_50_ms_are_flown_too() {
    quad_testkit::needs_fmus!();
    // Beyond the 20 ms (comm_step told): a total loss survives, a healthy flight with
    // the test noise raises no flag. (At 100 ms the attitude loop oscillates: docs, Open.)
    for step in [0.03, 0.05] {
        let e = Experiment::of("scenario1_physical_mode2")
            .named(&format!("total_step{step}"))
            .loss(3, 14.0, 1.0)
            .step(step)
            .ctrl("comm_step", step);
        let (tr, m) = run(&e);
        let n = e.name();
        let before = tr.time.iter().zip(tr.col("failed_rotor")).filter(|(t, _)| **t < 14.0);
        assert!(before.into_iter().all(|(_, f)| *f == 0.0), "{n}: a flag before the fault");
        assert_eq!(m.detected_rotor, 3, "{n}: diagnosis");
        assert!(!m.lost && m.stable && m.max_alt_drop < 0.15, "{n}: lost {} drop {}", m.lost, m.max_alt_drop);
        in_limits(&e, &m);
        let e = Experiment::of("hover_physical")
            .named(&format!("healthy_step{step}"))
            .step(step)
            .noise(true)
            .ctrl("comm_step", step);
        let (_, m) = run(&e);
        assert!(!m.false_alarm && m.detected_rotor == 0 && m.stable, "{}: {m:?}", e.name());
    }
}

#[test]
fn a_spin_mode_after_the_four_rotor_mode_keeps_what_the_failed_rotor_still_gives() {
    quad_testkit::needs_fmus!();
    // A loss of 0.77 at F_max 2.26 x hover on a plant 8 % heavier, a 29 ms lag told, 10 ms
    // steps (case 2454 of the seed-1 campaign, without its noise): yaw cannot be held on four
    // rotors, the vehicle spins up and the spin mode takes over; with the failed rotor off the
    // pair would lift 1.04 x the weight. The failed rotor and its opposite keep giving the same
    // thrust (Controller::spin_extra).
    let e = hover_loss(
        "spin_extra",
        3,
        0.77,
        3.5955,
        0.01,
        &[
            (Side::Plant, "m", 0.7035),
            (Side::Plant, "motor_tau", 0.0288),
            (Side::Controller, "motor_tau", 0.0288),
            (Side::Controller, "comm_step", 0.01),
        ],
    );
    let (tr, m) = run(&e);
    let (err, spin) = after_fault(&e, &tr);
    let (state, f3, f1) = (tr.col("ftc_state"), tr.col("F_cmd_3"), tr.col("F_cmd_1"));
    let kept = (0..tr.time.len()).filter(|&k| state[k] == 2.0).all(|k| f3[k] > 0.0 && f1[k] > 0.0);
    assert!(spin && kept, "the spin mode ran ({spin}) with rotors 3 and 1 on ({kept})");
    assert!(!m.lost && err < 0.3, "{err} m off the altitude reference");
    in_limits(&e, &m);
}

/// A loss of `loss` of `rotor` in hover at F_max 2.2 x hover on a plant 8 % heavier (the pair
/// alone lifts 1.02 x the weight), a 30 ms lag told, at `step`, with the spin-mode probe at
/// `probe` (0: off).
fn near_total(rotor: usize, loss: f64, step: f64, probe: f64) -> Experiment {
    hover_loss(
        &format!("near_total_r{rotor}_loss{loss}_step{step}_probe{probe}"),
        rotor,
        loss,
        2.2 * HOVER,
        step,
        &[
            (Side::Plant, "m", 1.08 * 0.65),
            (Side::Plant, "motor_tau", 0.03),
            (Side::Controller, "motor_tau", 0.03),
            (Side::Controller, "comm_step", step),
            (Side::Controller, "spin_probe", probe),
        ],
    )
}

#[test]
fn a_near_total_loss_read_as_total_is_flown_with_what_the_rotor_still_gives() {
    quad_testkit::needs_fmus!();
    // The flag reads a 0.9 loss as total (the estimate overshoots), so the spin mode starts with
    // nothing known of the rotor. Probed for 0.25 s it reads what the rotor gives from the body
    // rates, and the rotor and its opposite give it: 8 % more thrust where the pair has 2 %.
    for rotor in 1..=4 {
        let e = near_total(rotor, 0.9, 0.01, 0.15);
        let (tr, m) = run(&e);
        let (_, off) = run(&near_total(rotor, 0.9, 0.01, 0.0));
        let n = e.name();
        assert!(off.lost, "{n}: without the probe the pair alone sinks {} m", off.max_alt_drop);
        assert!(!m.lost && m.max_alt_drop < 0.2, "{n}: probed, the drop is {} m", m.max_alt_drop);
        assert!(m.max_tilt_deg < 25.0 && m.horiz_max_after_fault < 1.0, "{n}: {m:?}");
        // after the probe's window the failed rotor and its opposite are on
        let (state, time) = (tr.col("ftc_state"), &tr.time);
        let (fj, fo) = (tr.col(&format!("F_cmd_{rotor}")), tr.col(&format!("F_cmd_{}", (rotor + 1) % 4 + 1)));
        let t_on = 14.0 + m.detection_time.unwrap() + 0.3;
        let on = (0..time.len()).filter(|&k| time[k] > t_on).all(|k| state[k] == 2.0 && fj[k] > 0.0 && fo[k] > 0.0);
        assert!(on, "{n}: rotors {rotor} and its opposite on in the spin mode");
        in_limits(&e, &m);
    }
    // At 1 ms steps, a 0.95 loss: unprobed, the pair alone (with the plan's tilted spin, which
    // lifts it from 0.48 m: docs/ftc_real_motors.md, section 10) sinks 0.33 m, probed 0.12 m.
    let (_, m) = run(&near_total(2, 0.95, 0.001, 0.15));
    let (_, off) = run(&near_total(2, 0.95, 0.001, 0.0));
    assert!(m.max_alt_drop < 0.2 && off.max_alt_drop > 0.3, "{} m against {} m", m.max_alt_drop, off.max_alt_drop);
}

#[test]
fn a_total_loss_is_probed_and_flown_on_the_pair_alone() {
    quad_testkit::needs_fmus!();
    // The same plant with the rotor gone, at F_max 2.5 x hover (the pair lifts 1.16 x the
    // weight): the probe reads nothing, so after its window the failed rotor and its opposite
    // get no command; at a margin the pair has (3 x hover) the spin mode never probes and flies
    // bit for bit as without it.
    let (tr, m) = run(&near_total(3, 1.0, 0.01, 0.15).f_max(2.5 * HOVER));
    assert!(!m.lost && m.max_alt_drop < 0.2, "{m:?}");
    let t_off = 14.0 + m.detection_time.unwrap() + 0.3;
    let (f3, f1) = (tr.col("F_cmd_3"), tr.col("F_cmd_1"));
    let off = (0..tr.time.len()).filter(|&k| tr.time[k] > t_off).all(|k| f3[k] == 0.0 && f1[k] == 0.0);
    assert!(off, "rotors 3 and 1 stopped after the probe");
    let fly = |probe: f64| run(&near_total(3, 1.0, 0.01, probe).f_max(3.0 * HOVER)).0;
    let (a, b) = (fly(0.15), fly(0.0));
    for c in ["F_cmd_1", "F_cmd_2", "F_cmd_3", "F_cmd_4", "z"] {
        assert!(a.col(c).iter().zip(b.col(c)).all(|(x, y)| x.to_bits() == y.to_bits()), "{c} differs");
    }
}

#[test]
fn the_tilted_spin_lifts_with_the_opposite_rotor_too() {
    quad_testkit::needs_fmus!();
    // opposite_fraction 0.15 (tilt unbounded): the opposite rotor at 0.15 of the pair, the spin
    // axis tilted in the body so that the gyroscopic terms hold its torque. The nonlinear
    // equilibrium (studies/transition.py --tilted-spin) has the pair at 3.074 N
    // against 3.188 N with the rotor stopped (3.6 % less) and the axis 15.2 degrees off body z.
    // The transition pays for it (drop 6.6 cm, tilt 50 degrees, 3.3 m off, against 0.7 cm, 14
    // degrees and 0.2 m stopped): docs/ftc_real_motors.md, section 9.
    for rotor in 1..=4 {
        let e = total(rotor, 0.02, 0.02).ctrl("opposite_fraction", 0.15).ctrl("opposite_tilt_max", 1.0);
        let (tr, m) = run(&e);
        let n = e.name();
        assert!(!m.lost && m.stable && m.max_alt_drop < 0.1, "{n}: lost {} drop {}", m.lost, m.max_alt_drop);
        in_limits(&e, &m);
        // the last 5 s, in the spinning hover
        let from = tr.time.iter().position(|&t| t >= 25.0).unwrap();
        let mean = |c: &str| tr.col(c)[from..].iter().sum::<f64>() / (tr.time.len() - from) as f64;
        let opposite = (rotor + 1) % 4 + 1;
        let pair: Vec<usize> = (1..=4).filter(|&i| i != rotor && i != opposite).collect();
        let f_pair = 0.5 * (mean(&format!("F_cmd_{}", pair[0])) + mean(&format!("F_cmd_{}", pair[1])));
        let f_opp = mean(&format!("F_cmd_{opposite}"));
        let (phi, theta) = (tr.col("phi"), tr.col("theta"));
        let tilt = (from..tr.time.len()).map(|k| (phi[k].cos() * theta[k].cos()).acos().to_degrees()).sum::<f64>()
            / (tr.time.len() - from) as f64;
        assert!((f_pair - 3.074).abs() < 0.01, "{n}: the pair's mean thrust {f_pair} N");
        assert!((f_opp / f_pair - 0.15).abs() < 0.005, "{n}: the opposite rotor at {} of the pair", f_opp / f_pair);
        assert!((tilt - 15.2).abs() < 1.0, "{n}: the spin axis {tilt} deg off body z");
    }
}

/// A vehicle's parameters by name: mass, arm, inertia (x = y, z), b, d, J_m, rotational and
/// translational drag.
#[allow(clippy::too_many_arguments)]
fn vehicle(
    m: f64,
    l: f64,
    i_xy: f64,
    i_z: f64,
    b: f64,
    d: f64,
    j_m: f64,
    k_rot: f64,
    k_tr: f64,
) -> Vec<(&'static str, f64)> {
    let mut v = vec![("m", m), ("L", l), ("Ix", i_xy), ("Iy", i_xy), ("Iz", i_z), ("b", b), ("d", d), ("J_m", j_m)];
    v.extend(["K1", "K2", "K3"].map(|k| (k, k_rot)));
    v.extend(["K4", "K5", "K6"].map(|k| (k, k_tr)));
    v
}

/// Vehicles other than the paper's, for both FMUs.
fn vehicles() -> [(&'static str, Vec<(&'static str, f64)>); 2] {
    [
        ("heavy", vehicle(1.5, 0.25, 0.02, 0.035, 5e-5, 1.2e-6, 1e-4, 0.03, 0.02)),
        ("small", vehicle(0.3, 0.12, 0.0015, 0.0028, 1e-5, 2.4e-7, 1e-5, 0.004, 0.005)),
    ]
}

#[test]
fn other_vehicles_are_diagnosed_and_flown_as_the_papers() {
    quad_testkit::needs_fmus!();
    // A 1.5 kg vehicle of 2.7 times the paper's inertia and a 0.3 kg one of a fifth: the
    // observer's gains are the paper's design applied to the accelerations (ObserverGains::
    // kappa), the spin-mode LQR weighs the torque as the acceleration it gives. Unscaled, the
    // small vehicle's estimate diverged (non-finite at 23 s, an error), its total losses were
    // read as 0.77 and it fell at 20 ms steps; the heavy one's were diagnosed in 11 ms.
    for (name, params) in vehicles() {
        let m = params.iter().find(|p| p.0 == "m").unwrap().1;
        let hover = m * 9.81 / 4.0;
        let with = |e: Experiment, k: f64| params.iter().fold(e.f_max(k * hover), |e, &(n, x)| e.both(n, x));
        for rotor in 1..=4 {
            let e = with(total(rotor, 0.02, 0.02), 2.5);
            let (tr, m) = run(&e);
            let n = e.name();
            assert_eq!(m.detected_rotor, rotor as i32, "{name} {n}: diagnosis");
            assert!(m.detection_time.unwrap() <= 0.008, "{name} {n}: detected after {:?}", m.detection_time);
            // a total loss goes to the spin mode at once, not through the four-rotor mode
            let tf = e.t_fault().unwrap();
            let state = tr.col("ftc_state");
            let first = (0..tr.time.len()).find(|&k| tr.time[k] >= tf && state[k] != 0.0).unwrap();
            assert_eq!(state[first], 2.0, "{name} {n}: first handled as ftc_state {}", state[first]);
            assert!(
                !m.lost && m.stable && m.max_alt_drop < 0.05,
                "{name} {n}: lost {} drop {}",
                m.lost,
                m.max_alt_drop
            );
            assert!(
                m.max_tilt_deg < 25.0 && m.max_horiz_exc < 0.5,
                "{name} {n}: {} deg, {} m",
                m.max_tilt_deg,
                m.max_horiz_exc
            );
            in_limits(&e, &m);
        }
        let e = with(Experiment::of("scenario1_physical_mode2").named("partial").loss(2, 14.0, 0.65), 2.2);
        let e = e.both("motor_tau", 0.02);
        let (tr, m) = run(&e);
        let (err, spin) = after_fault(&e, &tr);
        assert!(!spin && !m.lost && err < 0.2, "{name} partial 0.65: spin mode {spin}, {err} m off");
        // 20 ms steps, no lag told (the spin-mode weights scaled to the vehicle's inertia)
        let e = with(total(2, 0.0, 0.0), 2.5).step(0.02).ctrl("comm_step", 0.02);
        let (_, m) = run(&e);
        assert!(
            !m.lost && m.stable && m.max_alt_drop < 0.05,
            "{name} 20 ms steps: lost {} drop {}",
            m.lost,
            m.max_alt_drop
        );
        in_limits(&e, &m);
        let (_, m) = run(&with(Experiment::of("hover_physical").named("healthy"), 2.5));
        assert!(!m.false_alarm && m.detected_rotor == 0, "{name}: a healthy hover flagged rotor {}", m.detected_rotor);
    }
}

#[test]
fn a_heavy_vehicle_with_a_lag_not_told_raises_no_false_alarm_at_the_circles_start() {
    quad_testkit::needs_fmus!();
    // The paper's vehicle scaled to 4 times its mass (length 1.59 times; campaign.scaled_vehicle's
    // laws): per newton of thrust it turns 1.59 times slower, and with the set-point filter
    // unscaled the circle's start at 8 s asked the rotors for 1.59 times the paper vehicle's share
    // of their thrust; with a 10 ms lag not told the diagnosis read it as a loss of rotor 1 at
    // 8.013 s (`filter_scale`).
    let lam = 4f64.cbrt();
    let paper = [
        ("m", 0.65, 3),
        ("L", 0.23, 1),
        ("Ix", 0.0075, 5),
        ("Iy", 0.0075, 5),
        ("Iz", 0.013, 5),
        ("b", 3.13e-5, 4),
        ("d", 7.5e-7, 5),
        ("J_m", 6e-5, 5),
        ("K1", 0.012, 4),
        ("K2", 0.012, 4),
        ("K3", 0.012, 4),
        ("K4", 0.01, 2),
        ("K5", 0.01, 2),
        ("K6", 0.01, 2),
    ];
    let e =
        Experiment::of("scenario2_physical_mode2").named("heavy_circle").loss(1, 14.0, 1.0).f_max(2.5 * 4.0 * HOVER);
    let e = paper.iter().fold(e, |e, &(n, x, k)| e.both(n, x * lam.powi(k))).plant("motor_tau", 0.01);
    let (tr, m) = run(&e);
    let before = tr.time.iter().zip(tr.col("failed_rotor")).filter(|(t, _)| **t < 14.0);
    assert!(before.into_iter().all(|(_, f)| *f == 0.0), "a flag before the fault: first at {:?}", m.first_flag_time);
    assert_eq!(m.detected_rotor, 1);
    assert!(!m.lost && m.stable, "{m:?}");
    in_limits(&e, &m);
}

/// A total loss of `rotor` in hover at a thrust margin of 1.06 (F_max 1.06 x half the weight
/// of a plant 8 % heavier than the controller's model), a 35 ms lag told, at `step`.
fn low_margin(rotor: usize, step: f64, plan_window: f64) -> Experiment {
    low_margin_lag(rotor, 1.06, step, plan_window, 0.035, true)
}

/// The same at `margin`, with the plant's `lag`, told or not.
fn low_margin_lag(rotor: usize, margin: f64, step: f64, plan_window: f64, lag: f64, told: bool) -> Experiment {
    let m = 0.7;
    hover_loss(
        &format!("low_margin_r{rotor}_m{margin}_step{step}_plan{plan_window}_lag{lag}_told{told}"),
        rotor,
        1.0,
        margin * m * 9.81 / 2.0,
        step,
        &[
            (Side::Plant, "m", m),
            (Side::Plant, "motor_tau", lag),
            (Side::Controller, "motor_tau", if told { lag } else { 0.0 }),
            (Side::Controller, "comm_step", step),
            (Side::Controller, "plan_window", plan_window),
        ],
    )
}

#[test]
fn at_a_low_thrust_margin_the_planned_transition_flies_what_the_law_alone_loses() {
    quad_testkit::needs_fmus!();
    // The law's LQR spends the pair's thrust on torque while the spin that makes it effective
    // builds; the rollout (control::plan) gives it where the prediction says it pays.
    for rotor in 1..=4 {
        let (_, law) = run(&low_margin(rotor, 0.01, 0.0));
        let e = low_margin(rotor, 0.01, 1.0);
        let (_, plan) = run(&e);
        let n = e.name();
        assert!(law.lost && law.max_alt_drop > 0.5, "{n}: the law alone sinks {} m", law.max_alt_drop);
        assert!(!plan.lost && plan.max_alt_drop < 0.45, "{n}: planned, the drop is {} m", plan.max_alt_drop);
        assert_eq!(plan.detected_rotor, rotor as i32);
        in_limits(&e, &plan);
    }
    // At 20 ms steps the plan holds the command over the step it is applied for.
    let (_, law) = run(&low_margin(2, 0.02, 0.0));
    let (_, plan) = run(&low_margin(2, 0.02, 1.0));
    assert!(
        plan.max_alt_drop < law.max_alt_drop - 0.08,
        "20 ms: {} m against {} m",
        plan.max_alt_drop,
        law.max_alt_drop
    );
}

#[test]
fn told_no_lag_the_transition_is_planned_below_a_margin_of_1_1() {
    quad_testkit::needs_fmus!();
    // At a margin of 1.01, an 8 ms lag not told, 10 ms steps, the prediction flies the 10 ms
    // design lag for the plant's: the law alone sinks 0.80 m, planned 0.30 m (the campaigns'
    // not-told losses were all at margins of 1.00 to 1.03).
    for rotor in 1..=4 {
        let (_, law) = run(&low_margin_lag(rotor, 1.01, 0.01, 0.0, 0.008, false));
        let e = low_margin_lag(rotor, 1.01, 0.01, 2.0, 0.008, false);
        let (_, plan) = run(&e);
        let n = e.name();
        assert!(law.lost && law.max_alt_drop > 0.5, "{n}: the law alone sinks {} m", law.max_alt_drop);
        assert!(!plan.lost && plan.max_alt_drop < 0.4, "{n}: planned, the drop is {} m", plan.max_alt_drop);
        assert_eq!(plan.detected_rotor, rotor as i32);
        in_limits(&e, &plan);
    }
}

#[test]
fn at_the_lowest_margins_the_plan_enters_the_tilted_spin() {
    quad_testkit::needs_fmus!();
    // A total loss in hover at a thrust margin of 1.014 (the plant 8.8 % heavier than the
    // controller's model), a 13 ms lag told, 20 ms steps: the untilted spin sinks on with the
    // pair at F_max; the plan brings the opposite rotor in (the tilted spin, which lifts with
    // every rotor) where it predicts 2 cm less altitude error (docs/ftc_real_motors.md, section 10).
    let m = 0.7072;
    let fly = |rotor: usize, tilt: f64| {
        let e = hover_loss(
            &format!("tilted_r{rotor}_plan_tilt{tilt}"),
            rotor,
            1.0,
            1.014 * m * 9.81 / 2.0,
            0.02,
            &[
                (Side::Plant, "m", m),
                (Side::Plant, "motor_tau", 0.013),
                (Side::Controller, "motor_tau", 0.013),
                (Side::Controller, "comm_step", 0.02),
                (Side::Controller, "plan_tilt", tilt),
            ],
        );
        let (tr, r) = run(&e);
        (e, tr, r)
    };
    for rotor in 1..=4 {
        let opposite = (rotor + 1) % 4 + 1;
        let (_, tr, untilted) = fly(rotor, 0.0);
        let (e, tr_t, tilted) = fly(rotor, 0.2);
        let n = e.name();
        assert!(untilted.lost && untilted.max_alt_drop > 0.6, "{n}: untilted, the drop is {} m", untilted.max_alt_drop);
        assert!(!tilted.lost && tilted.max_alt_drop < 0.45, "{n}: tilted, the drop is {} m", tilted.max_alt_drop);
        assert_eq!(tilted.detected_rotor, rotor as i32);
        in_limits(&e, &tilted);
        // The opposite rotor is stopped in the untilted spin and gives thrust in the tilted one.
        let late = |tr: &Trace| {
            let col = tr.col(&format!("F_cmd_{opposite}"));
            tr.time.iter().zip(col).filter(|(t, _)| **t > 20.0).map(|(_, f)| *f).fold(0.0, f64::max)
        };
        assert_eq!(late(&tr), 0.0, "{n}: the opposite rotor untilted");
        assert!(late(&tr_t) > 0.05 * e.thrust_max(), "{n}: the opposite rotor tilted gives {} N", late(&tr_t));
    }
}

#[test]
fn above_the_plan_margin_the_spin_mode_is_the_law_bit_for_bit() {
    quad_testkit::needs_fmus!();
    // F_max 3 x hover (a margin of 1.5 after a total loss): no plan, the same commands.
    let fly = |window: f64| run(&total(2, 0.02, 0.02).f_max(3.0 * HOVER).ctrl("plan_window", window)).0;
    let (a, b) = (fly(1.0), fly(0.0));
    for c in ["F_cmd_1", "F_cmd_2", "F_cmd_3", "F_cmd_4", "z"] {
        assert!(a.col(c).iter().zip(b.col(c)).all(|(x, y)| x.to_bits() == y.to_bits()), "{c} differs");
    }
}

#[test]
fn a_vehicle_started_in_hover_neither_drops_under_a_lag_nor_is_lost_with_a_rotor_lost_from_the_start() {
    quad_testkit::needs_fmus!();
    // Hovering at 1 m from t = 0 with a 50 ms lag told: the plant's rotors already give the
    // hover thrust (started at rest they dropped the vehicle 30 mm in the first 0.2 s).
    let e = Experiment::of("ssp_hover_physical").named("hover_lag50").both("motor_tau", 0.05).stop(2.0);
    let (tr, m) = run(&e);
    let worst = tr.col("z").iter().map(|z| (z - 1.0).abs()).fold(0.0, f64::max);
    assert!(worst < 1e-3 && !m.false_alarm, "altitude error {worst} m, false alarm {}", m.false_alarm);
    // A rotor lost from t = 0 (set in initialization): read at first as an implausible yaw
    // impulse of the other rotors' spin-up, not flagged for 0.2 s, and the vehicle crashed.
    for (rotor, tau) in [(1, 0.0), (2, 0.03), (3, 0.0), (4, 0.05)] {
        let e = Experiment::of("ssp_hover_physical")
            .named(&format!("lost_from_the_start_r{rotor}_lag{tau}"))
            .loss(rotor, 0.0, 1.0)
            .both("motor_tau", tau)
            .stop(30.0);
        let (_, m) = run(&e);
        let n = e.name();
        assert_eq!(m.detected_rotor, rotor as i32, "{n}: diagnosis");
        assert!(m.detection_time.unwrap() <= 0.010, "{n}: flagged after {:?} s", m.detection_time);
        assert!(!m.lost && m.max_alt_drop < 0.05, "{n}: lost {}, altitude drop {}", m.lost, m.max_alt_drop);
        in_limits(&e, &m);
    }
}
