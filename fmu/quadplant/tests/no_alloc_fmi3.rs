//! The plant's fmi3DoStep performs no heap allocation either: the FMI 3.0 C entry points over
//! 10,000 steps with a total loss injected half-way, every log category on (the fault is logged
//! from inside the step, through the renaming sink and the importer's fmi3LogMessageCallback).

use quad_testkit::{allocations, Counting};
use std::cell::Cell;
use std::ffi::CString;

use fmi2_cs::Model;
use fmi3_cs::{ffi as api, sys};
use quadplant::Plant;

thread_local! {
    static LOGGED: Cell<usize> = const { Cell::new(0) };
}

#[global_allocator]
static GLOBAL: Counting = Counting;

unsafe extern "C" fn log_message(
    _: sys::fmi3InstanceEnvironment,
    _: sys::fmi3Status,
    _: sys::fmi3String,
    _: sys::fmi3String,
) {
    LOGGED.with(|c| c.set(c.get() + 1));
}

fn vr(name: &str) -> u32 {
    Plant::variables().iter().find(|v| v.name == name).unwrap().vr
}

#[test]
fn no_allocation_in_the_plant_fmi3_step() {
    const OK: sys::fmi3Status = sys::fmi3Status_fmi3OK;
    let (n, t) = (CString::new("plant").unwrap(), CString::new(fmi3_cs::instantiation_token::<Plant>()).unwrap());
    let null = std::ptr::null_mut();
    let c = unsafe {
        api::instantiate_co_simulation::<Plant>(
            n.as_ptr(),
            t.as_ptr(),
            std::ptr::null(),
            false,
            true,
            false,
            false,
            std::ptr::null(),
            0,
            null,
            Some(log_message),
            None,
        )
    };
    assert!(!c.is_null());
    let set = |name: &str, x: f64| assert_eq!(unsafe { api::set_float64::<Plant>(c, &vr(name), 1, &x, 1) }, OK);
    for (name, x) in [("z0", 1.0), ("noise_pos", 1e-3), ("fault_time", 5.0)] {
        set(name, x);
    }
    unsafe {
        assert_eq!(api::set_int32::<Plant>(c, &vr("fault_rotor"), 1, &2, 1), OK);
        assert_eq!(api::set_debug_logging::<Plant>(c, true, 0, std::ptr::null()), OK);
        assert_eq!(api::enter_initialization_mode::<Plant>(c, false, 0.0, 0.0, false, 0.0), OK);
        assert_eq!(api::exit_initialization_mode::<Plant>(c), OK);
    }
    let cmds = ["F_cmd_1", "F_cmd_2", "F_cmd_3", "F_cmd_4"].map(vr);
    let outs = ["x", "y", "z", "phi", "theta", "psi", "F_2"].map(vr);
    let (f, mut o) = ([1.594; 4], [0.0; 7]);
    let (mut e, mut term, mut early, mut last) = (false, false, false, 0.0);
    let (before, logged) = (allocations(), LOGGED.with(|a| a.get()));
    let mut warned = 0;
    for k in 0..10_000 {
        unsafe {
            assert_eq!(api::set_float64::<Plant>(c, cmds.as_ptr(), 4, f.as_ptr(), 4), OK);
            let st = api::do_step::<Plant>(c, k as f64 * 1e-3, 1e-3, true, &mut e, &mut term, &mut early, &mut last);
            // the step the vehicle crashes in (it is not flown) logs that warning and returns it
            assert!(st == OK || st == sys::fmi3Status_fmi3Warning, "{st}");
            warned += (st != OK) as u32;
            assert_eq!(api::get_float64::<Plant>(c, outs.as_ptr(), 7, o.as_mut_ptr(), 7), OK);
        }
    }
    let n = allocations() - before;
    assert_eq!(o[6], 0.0, "rotor 2 lost its thrust inside the measured steps");
    assert!(LOGGED.with(|a| a.get()) > logged, "the fault was logged from inside a step");
    assert_eq!(n, 0, "{n} heap allocations in 10,000 plant steps");
    assert_eq!(warned, 1, "one step returned fmi3Warning: the crash's");
    assert!(!e && !term && !early && (last - 10.0).abs() < 1e-9, "{last}");
    unsafe { api::free_instance::<Plant>(c) };
}
