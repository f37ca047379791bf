//! The physical FTC (ftc_mode 2, the default) in the physical setting (docs/design.md): rigid-body
//! plant, 0 <= F_i <= F_max = 3.985 N on both FMUs: the catalogue's experiments and variations
//! of them. Bounds of the physical FTC issue.

use quadsim::experiments::{Experiment, Metrics, HOVER};

mod common;
use common::run;

fn scenario1(rotor: usize, t_fault: f64, noise: bool, f_max: f64) -> Experiment {
    Experiment::of("scenario1_physical_mode2")
        .named(&format!("s1_r{rotor}_t{t_fault}_n{noise}_f{f_max:.2}"))
        .loss(rotor, t_fault, 1.0)
        .noise(noise)
        .f_max(f_max)
        .stop((t_fault + 30.0).max(44.0))
}

fn assert_survives(e: &Experiment, m: &Metrics, strict: bool) {
    let rotor = e.rotor().unwrap() as i32;
    let n = e.name();
    assert_eq!(m.detected_rotor, rotor, "{n}: diagnosis");
    assert!(
        m.detection_time.unwrap() <= 0.020 && m.switch_time.unwrap() <= 0.020,
        "{n}: flag {:?} switch {:?}",
        m.detection_time,
        m.switch_time
    );
    assert!(m.max_alt_drop < 0.10, "{n}: altitude drop {}", m.max_alt_drop);
    assert!(!m.lost && m.stable, "{n}: lost {} stable {}", m.lost, m.stable);
    assert!(m.min_cmd >= 0.0 && m.max_cmd <= e.thrust_max(), "{n}: commands in [{}, {}]", m.min_cmd, m.max_cmd);
    if strict {
        assert!(m.recovery_time.unwrap() <= 1.5, "{n}: back within 5 cm after {:?} s", m.recovery_time);
        assert!(m.max_horiz_exc < 0.3, "{n}: horizontal excursion {}", m.max_horiz_exc);
        assert!(m.mean_horiz_err_last10 < 0.05, "{n}: mean horizontal error {}", m.mean_horiz_err_last10);
    }
}

fn matrix(rotors: &[usize], noise: bool) {
    for &rotor in rotors {
        for t_fault in [10.0, 14.0, 17.3] {
            let e = scenario1(rotor, t_fault, noise, 3.985);
            let (_, m) = run(&e);
            assert_survives(&e, &m, true);
        }
    }
}

#[test]
fn scenario1_every_rotor_and_fault_time_rotors_1_2() {
    quad_testkit::needs_fmus!();
    matrix(&[1, 2], false);
}

#[test]
fn scenario1_every_rotor_and_fault_time_rotors_3_4() {
    quad_testkit::needs_fmus!();
    matrix(&[3, 4], false);
}

#[test]
fn scenario1_every_rotor_and_fault_time_with_noise_rotors_1_2() {
    quad_testkit::needs_fmus!();
    matrix(&[1, 2], true);
}

#[test]
fn scenario1_every_rotor_and_fault_time_with_noise_rotors_3_4() {
    quad_testkit::needs_fmus!();
    matrix(&[3, 4], true);
}

#[test]
fn scenario2_tracks_the_circle_on_three_rotors() {
    quad_testkit::needs_fmus!();
    for noise in [false, true] {
        let e = Experiment::of("scenario2_physical_mode2").noise(noise);
        let (_, m) = run(&e);
        assert!(
            m.horiz_rms_after_fault < 0.05 && m.horiz_max_after_fault < 0.2,
            "noise {noise}: RMS {} max {}",
            m.horiz_rms_after_fault,
            m.horiz_max_after_fault
        );
        assert!(m.stable && !m.lost && m.min_cmd >= 0.0 && m.max_cmd <= e.thrust_max());
    }
}

#[test]
fn survives_rotor_ceilings_from_2_2_to_4_times_hover() {
    quad_testkit::needs_fmus!();
    for k in [2.2, 2.5, 3.0, 4.0] {
        let e = scenario1(2, 14.0, false, k * HOVER);
        let (_, m) = run(&e);
        assert_survives(&e, &m, false);
    }
}

#[test]
fn emergency_landing_touches_down_softly_and_upright() {
    quad_testkit::needs_fmus!();
    let (tr, _) = run(&Experiment::of("landing_physical_mode2"));
    let last = tr.time.len() - 1;
    assert!(tr.col("crashed").iter().all(|&c| c == 0.0), "the touchdown must not be a crash");
    assert!(tr.col("on_ground")[last] != 0.0 && tr.col("z")[last] == 0.0, "it is on the ground at the end");
    let impact = tr.col("impact_speed")[last];
    assert!(impact > 0.0 && impact < 0.5, "touchdown at {impact} m/s");
    let tilt = (tr.col("phi")[last].cos() * tr.col("theta")[last].cos()).acos().to_degrees();
    assert!(tilt < 30.0, "upright: tilt {tilt} deg");
}

#[test]
fn the_papers_reconfiguration_tilts_and_swings_with_physical_rotors() {
    quad_testkit::needs_fmus!();
    for kind in ["scenario1_physical_mode1", "scenario2_physical_mode1"] {
        // With the default gains eq. (56) barely holds the vehicle: the roll loop asks for
        // negative thrust half of the time, and it tilts beyond 50 degrees and swings 2 m away
        // before it comes back (the spin mode: 7 mm). Until the position loop held its integrals
        // while the thrust was short it ran away (20 m RMS).
        let e = Experiment::of(kind);
        let (_, m) = run(&e);
        assert!(
            m.max_horiz_exc > 1.0 && m.horiz_rms_after_fault > 0.3 && m.max_tilt_deg > 50.0,
            "{kind}: eq. (56) with 0 <= F <= F_max tilts and swings: {m:?}"
        );
        assert!(!m.lost && m.mean_horiz_err_last10 < 0.2, "{kind}: and comes back: {m:?}");
        assert!(m.min_cmd >= 0.0 && m.max_cmd <= e.thrust_max(), "limits hold even so");
        // With the faster set-point filter of the first design (60 rad/s, docs/equations.md) it
        // fails as well: tilted beyond 30 degrees and metres away from the reference.
        let (_, m) = run(&e.ctrl("filter_wn", 60.0));
        assert!(
            m.max_horiz_exc > 1.0 && m.max_tilt_deg > 30.0,
            "{kind}: with the faster filter eq. (56) fails too: {m:?}"
        );
    }
}

#[test]
fn body_rates_derived_from_euler_angles_work_too() {
    quad_testkit::needs_fmus!();
    let e = scenario1(2, 14.0, false, 3.985).ctrl("body_rates_source", 1);
    let (_, m) = run(&e);
    assert_survives(&e, &m, true);
}

#[test]
fn longer_communication_steps_fly_both_scenarios_without_false_alarms() {
    quad_testkit::needs_fmus!();
    for step in [2e-3, 5e-3] {
        for base in
            [Experiment::of("scenario1_physical_mode2").loss(3, 14.0, 1.0), Experiment::of("scenario2_physical_mode2")]
        {
            let e = base.clone().named(&format!("step{step}_{}", base.name())).step(step).noise(true);
            let (tr, m) = run(&e);
            let before: Vec<f64> =
                tr.time.iter().zip(tr.col("failed_rotor")).filter(|(t, _)| **t < 14.0).map(|(_, f)| *f).collect();
            assert!(before.iter().all(|&f| f == 0.0), "{}: a flag before the fault", e.name());
            assert_survives(&e, &m, true);
        }
    }
}

#[test]
fn a_row_holds_the_command_the_plant_holds_over_its_step_and_the_flag_decided_on_its_sample() {
    quad_testkit::needs_fmus!();
    // Ideal motors: over a step the plant produces exactly what it holds, so the thrust it
    // reports at the end of the step is the command recorded at its start (clamped, times the
    // effectiveness). At 20 ms steps a total loss entering at 14 s shows in the sample of
    // 14.02 s, and that row's command answers it.
    let e = scenario1(2, 14.0, false, 3.985).step(0.02);
    let (tr, m) = run(&e);
    let (t, f_max) = (&tr.time, e.thrust_max());
    for i in 1..=4 {
        let (cmd, f) = (tr.col(&format!("F_cmd_{i}")), tr.col(&format!("F_{i}")));
        for k in 0..t.len() - 1 {
            let eff = if i == 2 && t[k] >= 14.0 - 1e-9 { 0.0 } else { 1.0 };
            let held = (eff * cmd[k]).clamp(0.0, f_max);
            assert_eq!(
                f[k + 1],
                held,
                "rotor {i} over [{}, {}]: produced {} for the row's command {}",
                t[k],
                t[k + 1],
                f[k + 1],
                cmd[k]
            );
        }
    }
    let d = m.detection_time.unwrap();
    assert!((d - 0.02).abs() < 1e-9, "flagged in the row of the first sample after the fault: {d}");
    let k = t.iter().position(|&x| (x - 14.02).abs() < 1e-9).unwrap();
    let cmd4 = tr.col("F_cmd_4");
    assert!(
        cmd4[k] < cmd4[k - 1] - 0.1,
        "the opposite rotor's command falls in that row: {} -> {}",
        cmd4[k - 1],
        cmd4[k]
    );
    assert_survives(&e, &m, false);
}

/// A plant with the rotor and parasitic drag of a vehicle of this size (docs/wind.md) on the
/// 3 m/s line, total loss of rotor 3 at cruise speed: the controller told the drag feeds it
/// forward and tracks the line within 1 cm (0.12 m behind it, not told); both fly the loss.
#[test]
fn the_drag_the_controller_is_told_is_fed_forward_at_cruise_speed() {
    quad_testkit::needs_fmus!();
    let drag = [
        ("rotor_drag_x", 0.29),
        ("rotor_drag_y", 0.29),
        ("rotor_drag_z", 0.57),
        ("parasitic_drag_x", 0.009),
        ("parasitic_drag_y", 0.009),
        ("parasitic_drag_z", 0.018),
    ];
    let with = |told: bool| {
        let e = Experiment::of("line_physical_mode2").named(&format!("line_drag_told{told}"));
        drag.iter().fold(e, |e, &(n, x)| {
            let e = e.plant(n, x);
            if told {
                e.ctrl(n, x)
            } else {
                e
            }
        })
    };
    let (_, untold) = run(&with(false));
    let (_, told) = run(&with(true));
    assert!(untold.mean_horiz_err_last10 > 0.05, "not told: {}", untold.mean_horiz_err_last10);
    assert!(told.mean_horiz_err_last10 < 0.01, "told: {}", told.mean_horiz_err_last10);
    for m in [&untold, &told] {
        assert_eq!(m.detected_rotor, 3);
        assert!(!m.lost && m.stable && !m.false_alarm, "{m:?}");
    }
    assert!(told.horiz_rms_after_fault < 0.5 * untold.horiz_rms_after_fault);
}
