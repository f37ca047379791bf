//! The binding through the Model trait, without the C layer.

use super::*;
use fmi_core::{logging::Logger, Log, Model, Store};
use nalgebra::Vector3;

// --- through the FMU binding (the Model trait), without the C layer

fn plant_with(set: &[(V, f64)], ints: &[(V, i32)]) -> (Plant, Store) {
    let mut io = Store::from_starts(&VARIABLES);
    for &(v, x) in set {
        io.set_real(v, x);
    }
    for &(v, x) in ints {
        io.set_integer(v, x);
    }
    let mut p = Plant::new();
    let mut l = Logger::silent(&[]);
    p.initialize(&mut io, 0.0, &mut Log::new(&mut l)).unwrap();
    (p, io)
}

fn step(p: &mut Plant, io: &mut Store, t: f64, h: f64) {
    let mut l = Logger::silent(&[]);
    p.do_step(io, t, h, &mut Log::new(&mut l)).unwrap();
}

/// Hover commands from `t0` for `t_end` seconds; the final position and attitude.
fn fly_from(p: &mut Plant, io: &mut Store, t0: f64, h: f64, t_end: f64) -> [f64; 6] {
    let n = (t_end / h).round() as usize;
    for k in 0..n {
        for (vr, f) in [(V::FCmd1, 1.5942), (V::FCmd2, 1.5941), (V::FCmd3, 1.5942), (V::FCmd4, 1.59415)] {
            io.set_real(vr, f);
        }
        step(p, io, t0 + k as f64 * h, h);
    }
    [io.real(V::X), io.real(V::Y), io.real(V::Z), io.real(V::Phi), io.real(V::Theta), io.real(V::Psi)]
}

fn fly(p: &mut Plant, io: &mut Store, h: f64, t_end: f64, input_fault: Option<(f64, V)>) -> [f64; 6] {
    let n = (t_end / h).round() as usize;
    for k in 0..n {
        let t = k as f64 * h;
        for (vr, f) in [(V::FCmd1, 1.5942), (V::FCmd2, 1.5941), (V::FCmd3, 1.5942), (V::FCmd4, 1.59415)] {
            io.set_real(vr, f);
        }
        if let Some((tf, vr)) = input_fault {
            if t >= tf - 1e-9 {
                io.set_real(vr, 1.0);
            }
        }
        step(p, io, t, h);
    }
    [io.real(V::X), io.real(V::Y), io.real(V::Z), io.real(V::Phi), io.real(V::Theta), io.real(V::Psi)]
}

#[test]
fn a_fault_by_input_and_by_schedule_give_identical_trajectories() {
    let (mut a, mut ia) = plant_with(&[(V::Z0, 1.0)], &[]);
    let by_input = fly(&mut a, &mut ia, 1e-3, 3.0, Some((1.5, V::Loss2)));
    let (mut b, mut ib) = plant_with(&[(V::Z0, 1.0), (V::FaultTime, 1.5), (V::FaultLoss, 1.0)], &[(V::FaultRotor, 2)]);
    let by_schedule = fly(&mut b, &mut ib, 1e-3, 3.0, None);
    assert_eq!(by_input, by_schedule);
    assert!(by_input[3].abs() > 0.01 || by_input[2] < 0.9, "the fault acted: {by_input:?}");
}

#[test]
fn communication_steps_give_the_same_state() {
    let mut states = vec![];
    for h in [0.5e-3, 1e-3, 2e-3, 10e-3] {
        let (mut p, mut io) = plant_with(&[(V::Z0, 2.0)], &[]);
        states.push(fly(&mut p, &mut io, h, 5.0, None));
    }
    for s in &states[1..] {
        for i in 0..6 {
            assert!((s[i] - states[0][i]).abs() < 1e-9, "{s:?} vs {:?}", states[0]);
        }
    }
    // 1, 2 and 10 ms steps all integrate in 1 ms sub-steps with the same held inputs: identical.
    assert_eq!(states[1], states[2]);
    assert_eq!(states[1], states[3]);
}

#[test]
fn noise_is_reproducible_by_seed() {
    let noisy = |seed: i32| {
        let (mut p, mut io) =
            plant_with(&[(V::Z0, 1.0), (V::NoiseAngle, 2e-4), (V::NoisePos, 1e-3)], &[(V::Seed, seed)]);
        fly(&mut p, &mut io, 1e-3, 0.5, None)
    };
    assert_eq!(noisy(7), noisy(7));
    assert_ne!(noisy(7), noisy(8));
    let (mut p, mut io) = plant_with(&[(V::Z0, 1.0)], &[]);
    let clean = fly(&mut p, &mut io, 1e-3, 0.5, None);
    let n = noisy(7);
    assert!((n[2] - clean[2]).abs() < 5e-3 && n[2] != clean[2]);
}

#[test]
fn absurd_inputs_are_an_error_not_a_nan_on_an_output() {
    let (mut p, mut io) = plant_with(&[(V::Z0, 1.0)], &[]);
    let before = io.real(V::Z);
    for vr in [V::FCmd1, V::FCmd2, V::FCmd3, V::FCmd4] {
        io.set_real(vr, 1e308); // four of them overflow when summed
    }
    io.set_boolean(V::ThrustLimits, false);
    let mut q = Plant::new();
    let mut l = Logger::silent(&[]);
    q.initialize(&mut io, 0.0, &mut Log::new(&mut l)).unwrap();
    let mut failed = false;
    for k in 0..100 {
        if q.do_step(&mut io, k as f64 * 1e-3, 1e-3, &mut Log::new(&mut l)).is_err() {
            failed = true;
            break;
        }
    }
    assert!(failed, "1e308 N of thrust must be reported");
    assert!(
        VARIABLES.iter().filter(|v| matches!(v.ty, fmi_core::Type::Real { .. })).all(|v| io.real(v.vr).is_finite()),
        "no output holds a NaN or Inf"
    );
    let _ = (before, &mut p);
}

/// GUI tools show a variable's description on one line of a dialog: every one (the vehicle's
/// too) is at most fmi_core::xml::MAX_DESCRIPTION characters, the rest in its details.
#[test]
fn descriptions_fit_a_dialog() {
    let long: Vec<String> = VARIABLES
        .iter()
        .filter(|v| v.description.chars().count() > fmi_core::xml::MAX_DESCRIPTION)
        .map(|v| format!("{} ({})", v.name, v.description.chars().count()))
        .collect();
    assert!(long.is_empty(), "descriptions too long: {long:?}");
    assert!(VARIABLES.iter().all(|v| !v.description.contains("  ")), "a line break left two spaces");
}

#[test]
fn committed_model_description() {
    let md = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("modelDescription.xml");
    quad_fmu_common::check_committed_model_description::<Plant>(&md);
}

#[test]
fn committed_model_description_fmi3() {
    let md = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("fmi3/modelDescription.xml");
    quad_fmu_common::check_committed_fmi3_model_description::<Plant>(&md);
}

#[test]
fn every_output_is_written() {
    quad_fmu_common::check_every_output_written::<Plant>(|io| {
        io.set_real(V::Z0, 1.0);
        for v in [V::FCmd1, V::FCmd2, V::FCmd3, V::FCmd4] {
            io.set_real(v, 1.594);
        }
    });
}

#[test]
fn a_flight_is_the_same_bit_for_bit_for_any_start_time() {
    let flight = |t0: f64| {
        let mut io = Store::from_starts(&VARIABLES);
        io.set_real(V::Z0, 1.0);
        io.set_real(V::NoisePos, 1e-3);
        io.set_integer(V::FaultRotor, 3);
        io.set_real(V::FaultTime, t0 + 1.5);
        let mut p = Plant::new();
        let mut l = Logger::silent(&[]);
        p.initialize(&mut io, t0, &mut Log::new(&mut l)).unwrap();
        fly_from(&mut p, &mut io, t0, 1e-3, 3.0)
    };
    let reference = flight(0.0);
    assert!(reference[3].abs() > 0.01 || reference[2] < 0.9, "the scheduled fault acted: {reference:?}");
    for t0 in [1e6, 1.7e9, -1e3] {
        assert_eq!(flight(t0), reference, "start time {t0}");
    }
}

#[test]
fn a_huge_step_is_refused_before_any_work() {
    let (mut p, mut io) = plant_with(&[(V::Z0, 1.0)], &[]);
    let mut l = Logger::silent(&[]);
    let before = p.sim().unwrap().clone();
    for h in [1e6, 1e300, f64::NAN] {
        let e = p.do_step(&mut io, 0.0, h, &mut Log::new(&mut l)).unwrap_err();
        assert!(e.0.contains("max_substeps") || e.0.contains("sub-steps"), "{}", e.0);
    }
    assert!(p.sim().unwrap() == &before, "a refused step changes nothing");
}

#[test]
fn declared_dependencies_hold() {
    let r = fmi2_cs::check::dependencies::<Plant>().unwrap();
    assert!(r.initial_pairs > 900 && r.output_pairs > 250 && r.skipped.is_empty(), "{r:?}");
    // With noise on, the noisy outputs still depend only on what they declare.
    let noisy = |i: &mut fmi2_cs::Instance<Plant>| {
        i.set_real(&[V::NoisePos as u32, V::NoiseAngle as u32, V::NoiseRate as u32, V::NoiseVel as u32], &[1e-3; 4])
    };
    fmi2_cs::check::dependencies_with::<Plant>(&noisy).unwrap();
}

// --- the wind (docs/wind.md, "In the FMU")

/// The plant alone with hover commands and `set` applied before initialization at `t0`, flown
/// for `t_end` seconds; `each_step` sets inputs before every step. Ends with the outputs the
/// wind tests compare: position, attitude, velocity, wind at the vehicle and airspeed.
fn windy(set: &dyn Fn(&mut Store), t0: f64, t_end: f64, each_step: &dyn Fn(&mut Store)) -> Vec<f64> {
    let mut io = Store::from_starts(&VARIABLES);
    io.set_real(V::Z0, 5.0);
    set(&mut io);
    let mut p = Plant::new();
    let mut l = Logger::silent(&[]);
    p.initialize(&mut io, t0, &mut Log::new(&mut l)).unwrap();
    let h = 1e-3;
    for k in 0..(t_end / h).round() as usize {
        each_step(&mut io);
        for (vr, f) in [(V::FCmd1, 1.5942), (V::FCmd2, 1.5941), (V::FCmd3, 1.5942), (V::FCmd4, 1.59415)] {
            io.set_real(vr, f);
        }
        step(&mut p, &mut io, t0 + k as f64 * h, h);
    }
    let vrs = [
        V::X,
        V::Y,
        V::Z,
        V::Phi,
        V::Theta,
        V::Psi,
        V::XDot,
        V::YDot,
        V::ZDot,
        V::WindAtX,
        V::WindAtY,
        V::WindAtZ,
        V::Airspeed,
    ];
    vrs.into_iter().map(|v| io.real(v)).collect()
}

fn no_input(_: &mut Store) {}

#[test]
fn a_steady_wind_pushes_the_plant_downwind() {
    let calm = windy(&|_| {}, 0.0, 3.0, &no_input);
    // 5 m/s from +y (azimuth pi/2): the air blows towards -y.
    let wind = |io: &mut Store| {
        io.set_real(V::WindSpeed, 5.0);
        io.set_real(V::WindFrom, std::f64::consts::FRAC_PI_2);
        io.set_real(V::RotorDragX, 0.29);
        io.set_real(V::RotorDragY, 0.29);
    };
    let windy_flight = windy(&wind, 0.0, 3.0, &no_input);
    let (dx, dy) = (windy_flight[0] - calm[0], windy_flight[1] - calm[1]);
    // The drag of 5 m/s is (0.29 + 0.01) * 5 = 1.5 N on 0.65 kg: about 7 m over 3 s before the
    // vehicle picks up speed, less as it does.
    assert!(dy < -3.0 && dx.abs() < 0.05 * dy.abs(), "drift ({dx}, {dy}) m");
    assert!(windy_flight[7] < -1.0, "y_dot = {}", windy_flight[7]);
    assert!((windy_flight[10] + 5.0).abs() < 1e-12 && windy_flight[9].abs() < 1e-12, "{windy_flight:?}");
}

#[test]
fn the_wind_input_is_a_mean_wind_of_the_same_value_to_the_bit() {
    let mean = |io: &mut Store| {
        io.set_real(V::WindSpeed, 3.0);
        io.set_real(V::WindFrom, 0.7);
        io.set_real(V::RotorDragX, 0.29);
        io.set_real(V::ParasiticDragZ, 0.018);
    };
    // The mean wind's vector, as the plant evaluates it.
    let mut io = Store::from_starts(&VARIABLES);
    mean(&mut io);
    let mut p = Plant::new();
    p.initialize(&mut io, 0.0, &mut Log::new(&mut Logger::silent(&[]))).unwrap();
    let w = [io.real(V::WindAtX), io.real(V::WindAtY), io.real(V::WindAtZ)];
    assert!(w[0] < -1.0 && w[1] < -1.0 && w[2] == 0.0, "{w:?}");
    let by_mean = windy(&mean, 0.0, 2.0, &no_input);
    let by_input = windy(
        &|io: &mut Store| {
            io.set_real(V::RotorDragX, 0.29);
            io.set_real(V::ParasiticDragZ, 0.018);
        },
        0.0,
        2.0,
        &|io: &mut Store| {
            io.set_real(V::WindX, w[0]);
            io.set_real(V::WindY, w[1]);
        },
    );
    assert_eq!(by_mean, by_input);
    assert!(by_mean[6] < -0.5, "it moved downwind: {by_mean:?}");
}

#[test]
fn the_airspeed_output_is_the_speed_through_the_wind() {
    let gusty = |io: &mut Store| {
        io.set_real(V::WindSpeed, 4.0);
        io.set_real(V::TurbulenceW20, quad_plant::wind::W20_MODERATE);
        io.set_real(V::RotorDragX, 0.29);
        io.set_real(V::RotorDragY, 0.29);
    };
    let o = windy(&gusty, 0.0, 1.5, &|io: &mut Store| io.set_real(V::WindZ, 0.5));
    let (v, w) = (Vector3::new(o[6], o[7], o[8]), Vector3::new(o[9], o[10], o[11]));
    assert_eq!(o[12], (v - w).norm());
    assert!(o[12] > 1.0 && v.norm() > 0.1, "the vehicle moves and the air through it: {o:?}");
}

#[test]
fn a_windy_flight_is_the_same_bit_for_bit_for_any_start_time() {
    let flight = |t0: f64| {
        let set = move |io: &mut Store| {
            io.set_real(V::WindSpeed, 2.0);
            io.set_real(V::TurbulenceW20, quad_plant::wind::W20_LIGHT);
            io.set_real(V::GustAmplitude, 3.0);
            io.set_real(V::GustStart, t0 + 1.0);
            io.set_real(V::RotorDragX, 0.29);
            io.set_real(V::MotorTauDown, 0.025);
            io.set_real(V::MotorTau, 0.0125);
        };
        windy(&set, t0, 2.5, &|io: &mut Store| io.set_real(V::WindX, 0.25))
    };
    let reference = flight(0.0);
    let no_gust = windy(
        &|io: &mut Store| {
            io.set_real(V::WindSpeed, 2.0);
            io.set_real(V::TurbulenceW20, quad_plant::wind::W20_LIGHT);
            io.set_real(V::RotorDragX, 0.29);
            io.set_real(V::MotorTauDown, 0.025);
            io.set_real(V::MotorTau, 0.0125);
        },
        0.0,
        2.5,
        &|io: &mut Store| io.set_real(V::WindX, 0.25),
    );
    assert_ne!(reference, no_gust, "the gust acted");
    for t0 in [1e6, -1e3] {
        assert_eq!(flight(t0), reference, "start time {t0}");
    }
}

#[test]
fn the_paper_model_refuses_wind_at_initialization() {
    for (v, x) in [(V::WindSpeed, 1.0), (V::TurbulenceW20, 7.72), (V::GustAmplitude, 1.0), (V::RotorDragZ, 0.5)] {
        let mut io = Store::from_starts(&VARIABLES);
        io.set_integer(V::Model, 1);
        io.set_real(v, x);
        let e = Plant::new().initialize(&mut io, 0.0, &mut Log::new(&mut Logger::silent(&[]))).err().unwrap();
        assert!(e.0.contains("model 2"), "{}", e.0);
    }
    // Through the runtime: fmi2ExitInitializationMode fails with a log line.
    let lines = std::sync::Arc::new(std::sync::Mutex::new(Vec::<String>::new()));
    let sink = lines.clone();
    let mut i = fmi2_cs::Instance::<Plant>::instantiate("p", &fmi2_cs::guid_of::<Plant>(), None, true, move |m| {
        sink.lock().unwrap().push(m.message.to_string())
    })
    .unwrap();
    i.set_integer(&[V::Model as u32], &[1]).unwrap();
    i.set_real(&[V::WindSpeed as u32], &[2.0]).unwrap();
    i.setup_experiment(None, 0.0, None).unwrap();
    i.enter_initialization_mode().unwrap();
    assert!(i.exit_initialization_mode().is_err());
    let log = lines.lock().unwrap().join("\n");
    assert!(log.contains("fmi2ExitInitializationMode") && log.contains("model 2"), "{log}");
}

#[test]
fn a_nan_or_absurd_wind_input_is_refused_with_a_log_line() {
    let ready = || {
        let lines = std::sync::Arc::new(std::sync::Mutex::new(Vec::<String>::new()));
        let sink = lines.clone();
        let mut i = fmi2_cs::Instance::<Plant>::instantiate("p", &fmi2_cs::guid_of::<Plant>(), None, true, move |m| {
            sink.lock().unwrap().push(m.message.to_string())
        })
        .unwrap();
        i.setup_experiment(None, 0.0, None).unwrap();
        i.enter_initialization_mode().unwrap();
        i.exit_initialization_mode().unwrap();
        (i, lines)
    };
    for (v, x, name, shown) in [
        (V::WindX, f64::NAN, "wind_x", "NaN"),
        (V::WindY, 1e3, "wind_y", "1000"),
        (V::WindZ, -f64::INFINITY, "wind_z", "inf"),
    ] {
        let (mut i, lines) = ready();
        assert!(i.set_real(&[v as u32], &[x]).is_err());
        let log = lines.lock().unwrap().join("\n");
        assert!(log.contains("fmi2SetReal") && log.contains(name) && log.contains(shown), "{log}");
    }
    let (mut i, _) = ready();
    i.set_real(&[V::WindX as u32, V::WindY as u32, V::WindZ as u32], &[-30.0, 12.0, 1.0]).unwrap();
    i.do_step(0.0, 1e-3, true).unwrap();
}

#[test]
fn an_additive_thrust_loss_is_never_a_gain() {
    // F_offset_i is a loss: a negative one (a rotor giving more than commanded, which eq. 5 reads
    // as the opposite rotor's loss) is refused by the setters
    for v in [V::FOffset1, V::FOffset2, V::FOffset3, V::FOffset4] {
        let var = VARIABLES.iter().find(|x| x.vr == v as u32).unwrap();
        let valid = |x| fmi_core::Instance::<Plant, fmi2_cs::states::Fmi2>::valid_real(var, x);
        assert!(valid(0.0).is_ok() && valid(0.4).is_ok(), "{}", var.name);
        assert!(valid(-0.5).unwrap_err().contains("outside [0, inf]"), "{}", var.name);
    }
}

// --- what the start says (fmi2ExitInitializationMode)

/// A plant in Initialization Mode with `set`, recording every log line with its level.
type Lines = std::sync::Arc<std::sync::Mutex<Vec<(fmi_core::logging::Level, String)>>>;
fn initializing(set: &[(V, f64)]) -> (fmi2_cs::Instance<Plant>, Lines) {
    let lines = Lines::default();
    let sink = lines.clone();
    let mut i = fmi2_cs::Instance::<Plant>::instantiate("p", &fmi2_cs::guid_of::<Plant>(), None, true, move |m| {
        sink.lock().unwrap().push((m.level, m.message.to_string()))
    })
    .unwrap();
    i.setup_experiment(None, 0.0, None).unwrap();
    i.enter_initialization_mode().unwrap();
    for &(v, x) in set {
        i.set_real(&[v as u32], &[x]).unwrap();
    }
    (i, lines)
}

#[test]
fn a_start_below_the_ground_is_refused_naming_z0() {
    // z is up: z0 = -1 is a z-down altitude (or a typo), not "start on the ground"
    let (mut i, lines) = initializing(&[(V::Z0, -1.0)]);
    assert!(i.exit_initialization_mode().is_err());
    let log = lines.lock().unwrap().iter().map(|l| l.1.clone()).collect::<Vec<_>>().join("\n");
    assert!(log.contains("fmi2ExitInitializationMode") && log.contains("z0 = -1") && log.contains("z0 = 1"), "{log}");
    // Without the ground z is a coordinate like any other.
    let (mut i, _) = initializing(&[(V::Z0, -1.0)]);
    i.set_boolean(&[V::Ground as u32], &[false]).unwrap();
    i.exit_initialization_mode().unwrap();
    let mut z = [0.0];
    i.get_real(&[V::Z as u32], &mut z).unwrap();
    assert_eq!(z, [-1.0]);
}

#[test]
fn an_f_max_below_the_hover_thrust_is_warned_of_once() {
    let (mut i, lines) = initializing(&[(V::Z0, 1.0), (V::FMax, 1.5)]);
    // initialize runs again for each getter after a setter in Initialization Mode
    for x in [1.0, 2.0] {
        i.set_real(&[V::Z0 as u32], &[x]).unwrap();
        i.get_real(&[V::Z as u32], &mut [0.0]).unwrap();
    }
    i.exit_initialization_mode().unwrap();
    let warned: Vec<_> =
        lines.lock().unwrap().iter().filter(|l| l.0 == fmi_core::logging::Level::Warning).cloned().collect();
    assert_eq!(warned.len(), 1, "{warned:?}");
    assert!(warned[0].1.contains("F_max = 1.5 N") && warned[0].1.contains("1.594"), "{warned:?}");
    // A ceiling above the hover thrust says nothing.
    let (mut i, lines) = initializing(&[(V::Z0, 1.0), (V::FMax, 1.7)]);
    i.exit_initialization_mode().unwrap();
    assert!(lines.lock().unwrap().iter().all(|l| l.0 != fmi_core::logging::Level::Warning));
}

#[test]
fn the_thrusts_at_the_start_are_those_the_rotors_start_with() {
    let thrusts = |set: &[(V, f64)]| {
        let (mut i, _) = initializing(set);
        i.exit_initialization_mode().unwrap();
        let mut f = [0.0; 4];
        i.get_real(&[V::F1 as u32, V::F2 as u32, V::F3 as u32, V::F4 as u32], &mut f).unwrap();
        f
    };
    let hover = quad_model::Vehicle::default().hover_thrust();
    // In the air with a lag: hover trim, less a rotor lost from the start.
    let f = thrusts(&[(V::Z0, 1.0), (V::MotorTau, 0.03), (V::Loss2, 1.0)]);
    assert_eq!(f, [hover, 0.0, hover, hover]);
    // On the ground: at rest.
    assert_eq!(thrusts(&[(V::MotorTau, 0.03)]), [0.0; 4]);
    // Without a lag a rotor gives its command (clamped) from the start, as under Model Exchange.
    let f = thrusts(&[(V::Z0, 1.0), (V::FCmd1, 1.2), (V::FCmd3, 9.0)]);
    assert_eq!(f, [1.2, 0.0, F_MAX_DEFAULT, 0.0]);
}
