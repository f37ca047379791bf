//! The plant's Model Exchange calls perform no heap allocation: a counting global allocator over
//! 10,000 explicit Euler steps through the C-level functions the fmi2 symbols call (SetTime,
//! SetContinuousStates, GetDerivatives, GetEventIndicators, CompletedIntegratorStep, the
//! setters and getters), with an event update at every millisecond (the time events of the
//! noise samples, the scheduled fault logged from inside it with every category on, the motor
//! lag, a gust and a wind input set before every step), and the directional derivative of every
//! derivative and those outputs along a state and an input at every step.

mod common;

use common::{initializing, set_integer, set_real, vr, OK};
use quad_testkit::{allocations, Counting};

use fmi2_cs::ffi as api;
use fmi2_cs::sys;
use quadplant::Plant;

#[global_allocator]
static GLOBAL: Counting = Counting;
const NX: usize = 18;
/// The derivatives, in the order of the states.
const DERS: [&str; NX] = [
    "der(state_x)",
    "der(state_y)",
    "der(state_z)",
    "der(state_vx)",
    "der(state_vy)",
    "der(state_vz)",
    "der(state_qw)",
    "der(state_qx)",
    "der(state_qy)",
    "der(state_qz)",
    "der(state_p)",
    "der(state_q)",
    "der(state_r)",
    "der(state_F_lag_1)",
    "der(state_F_lag_2)",
    "der(state_F_lag_3)",
    "der(state_F_lag_4)",
    "der(state_gust_s)",
];

fn event_update(c: sys::fmi2Component) -> sys::fmi2EventInfo {
    let mut info = sys::fmi2EventInfo {
        newDiscreteStatesNeeded: 1,
        terminateSimulation: 0,
        nominalsOfContinuousStatesChanged: 0,
        valuesOfContinuousStatesChanged: 0,
        nextEventTimeDefined: 0,
        nextEventTime: 0.0,
    };
    while info.newDiscreteStatesNeeded != 0 {
        assert_eq!(unsafe { api::new_discrete_states::<Plant>(c, &mut info) }, OK);
    }
    info
}

#[test]
fn no_allocation_in_the_model_exchange_calls() {
    let c = initializing(sys::fmi2Type_fmi2ModelExchange);
    let params = [
        ("z0", 1.0),
        ("noise_pos", 1e-3),
        ("fault_time", 5.0),
        ("wind_speed", 5.0),
        ("gust_amplitude", 3.0),
        ("gust_start", 2.0),
        ("rotor_drag_x", 0.29),
        ("motor_tau", 0.0125),
        ("motor_tau_down", 0.025),
    ];
    for (name, x) in params {
        set_real(c, name, x);
    }
    set_integer(c, "fault_rotor", 2);
    assert_eq!(unsafe { api::exit_initialization_mode::<Plant>(c) }, OK);
    let mut next = event_update(c);
    assert_eq!(unsafe { api::enter_continuous_time_mode::<Plant>(c) }, OK);
    let cmds = ["F_cmd_1", "F_cmd_2", "F_cmd_3", "F_cmd_4"].map(vr);
    let winds = ["wind_x", "wind_y", "wind_z"].map(vr);
    let outs = ["x", "y", "z", "phi", "psi", "F_2", "wind_at_x", "airspeed"].map(vr);
    let (f, mut o) = ([1.594; 4], [0.0; 8]);
    let (mut x, mut dx, mut z) = ([0.0; NX], [0.0; NX], [0.0; 2]);
    let (mut enter, mut term) = (0, 0);
    // The Jacobian along vz and F_cmd_2: every derivative, then the outputs.
    let unknowns: [u32; NX + 8] = std::array::from_fn(|k| if k < NX { vr(DERS[k]) } else { outs[k - NX] });
    let (knowns, seed, mut jv) = ([vr("state_vz"), cmds[1]], [1.0, 0.5], [0.0; NX + 8]);
    let h = 1e-4;
    let mut t = 0.0;
    let mut events = 0;
    let before = allocations();
    for k in 0..10_000 {
        unsafe {
            let w = [0.5 * (k as f64 * h).sin(), 0.25, -0.1];
            assert_eq!(api::set_real::<Plant>(c, cmds.as_ptr(), 4, f.as_ptr()), OK);
            assert_eq!(api::set_real::<Plant>(c, winds.as_ptr(), 3, w.as_ptr()), OK);
            assert_eq!(api::get_continuous_states::<Plant>(c, x.as_mut_ptr(), NX), OK);
            assert_eq!(api::get_derivatives::<Plant>(c, dx.as_mut_ptr(), NX), OK);
            for i in 0..NX {
                x[i] += h * dx[i];
            }
            t = (k + 1) as f64 * h;
            assert_eq!(api::set_time::<Plant>(c, t), OK);
            assert_eq!(api::set_continuous_states::<Plant>(c, x.as_ptr(), NX), OK);
            assert_eq!(api::get_event_indicators::<Plant>(c, z.as_mut_ptr(), 2), OK);
            assert_eq!(api::completed_integrator_step::<Plant>(c, 1, &mut enter, &mut term), OK);
            assert_eq!(api::get_real::<Plant>(c, outs.as_ptr(), 8, o.as_mut_ptr()), OK);
            let (u, n) = (unknowns.as_ptr(), unknowns.len());
            let status =
                api::get_directional_derivative::<Plant>(c, u, n, knowns.as_ptr(), 2, seed.as_ptr(), jv.as_mut_ptr());
            assert_eq!(status, OK);
            if next.nextEventTimeDefined != 0 && t >= next.nextEventTime - 1e-12 {
                assert_eq!(api::enter_event_mode::<Plant>(c), OK);
                next = event_update(c);
                assert_eq!(api::enter_continuous_time_mode::<Plant>(c), OK);
                events += 1;
            }
        }
    }
    let n = allocations() - before;
    assert!((t - 1.0).abs() < 1e-9);
    assert!(events >= 999, "{events} events (the noise samples every millisecond)");
    assert!((o[2] - 1.0).abs() < 0.2, "hovering near z = 1: {}", o[2]);
    assert!(jv[5] != 0.0 && jv[NX + 7] != 0.0, "d vz' and d airspeed along the seed: {jv:?}");
    assert_eq!(n, 0, "{n} heap allocations in 10,000 Model Exchange steps");
    unsafe { api::free_instance::<Plant>(c) };
}

/// The fault's time event acts at fault_time and logs from inside the event update without
/// allocating.
#[test]
fn the_fault_time_event_allocates_nothing() {
    let c = initializing(sys::fmi2Type_fmi2ModelExchange);
    set_real(c, "fault_time", 0.5);
    set_integer(c, "fault_rotor", 2);
    assert_eq!(unsafe { api::exit_initialization_mode::<Plant>(c) }, OK);
    let info = event_update(c);
    assert!(info.nextEventTimeDefined != 0 && info.nextEventTime == 0.5);
    unsafe {
        assert_eq!(api::enter_continuous_time_mode::<Plant>(c), OK);
        assert_eq!(api::set_time::<Plant>(c, 0.5), OK);
        assert_eq!(api::enter_event_mode::<Plant>(c), OK);
    }
    let before = allocations();
    let info = event_update(c);
    assert_eq!(allocations() - before, 0);
    assert_eq!(info.nextEventTimeDefined, 0, "no event after the fault");
    unsafe { api::free_instance::<Plant>(c) };
}
