//! The plant's fmi2DoStep performs no heap allocation: a counting global allocator over 10,000
//! steps through the Rust layer the C symbols call, with a total loss injected half-way (the
//! scheduled fault is logged from inside the step, every category on) and sensor noise, in the
//! wind: mean wind, severe turbulence, a gust, drag, and a wind input set before every step.

mod common;

use common::{initializing, set_integer, set_real, vr, OK};
use quad_testkit::{allocations, Counting};

use fmi2_cs::instance as api;
use fmi2_cs::sys;
use quadplant::Plant;

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn no_allocation_in_the_plant_step() {
    let c = initializing(sys::fmi2Type_fmi2CoSimulation);
    let wind = [
        ("wind_speed", 5.0),
        ("turbulence_w20", 23.15),
        ("gust_amplitude", 3.0),
        ("gust_start", 2.0),
        ("rotor_drag_x", 0.29),
        ("rotor_drag_y", 0.29),
        ("parasitic_drag_z", 0.018),
        ("motor_tau", 0.0125),
        ("motor_tau_down", 0.025),
    ];
    for (name, x) in [("z0", 1.0), ("noise_pos", 1e-3), ("fault_time", 5.0)].into_iter().chain(wind) {
        set_real(c, name, x);
    }
    set_integer(c, "fault_rotor", 2);
    assert_eq!(unsafe { api::exit_initialization_mode::<Plant>(c) }, OK);
    let cmds = ["F_cmd_1", "F_cmd_2", "F_cmd_3", "F_cmd_4"].map(vr);
    let outs = ["x", "y", "z", "phi", "theta", "psi", "F_2", "wind_at_x", "airspeed"].map(vr);
    let winds = ["wind_x", "wind_y", "wind_z"].map(vr);
    let (f, mut o) = ([1.594; 4], [0.0; 9]);
    let mut wind_seen = (f64::INFINITY, f64::NEG_INFINITY);
    let before = allocations();
    for k in 0..10_000 {
        unsafe {
            let w = [0.5 * (k as f64 * 1e-3).sin(), 0.25, -0.1];
            assert_eq!(api::set_real::<Plant>(c, cmds.as_ptr(), 4, f.as_ptr()), OK);
            assert_eq!(api::set_real::<Plant>(c, winds.as_ptr(), 3, w.as_ptr()), OK);
            assert_eq!(api::do_step::<Plant>(c, k as f64 * 1e-3, 1e-3, 1), OK);
            assert_eq!(api::get_real::<Plant>(c, outs.as_ptr(), 9, o.as_mut_ptr()), OK);
        }
        wind_seen = (wind_seen.0.min(o[7]), wind_seen.1.max(o[7]));
    }
    let n = allocations() - before;
    assert_eq!(o[6], 0.0, "rotor 2 lost its thrust inside the measured steps");
    assert!(wind_seen.1 - wind_seen.0 > 1.0 && o[8] > 0.0, "the wind blew: {wind_seen:?}, airspeed {}", o[8]);
    assert_eq!(n, 0, "{n} heap allocations in 10,000 plant steps");
    unsafe { api::free_instance::<Plant>(c) };
}
