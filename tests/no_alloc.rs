//! fmi2DoStep performs no heap allocation: a counting global allocator over 10,000 closed-loop
//! steps of both FMUs, driven through the Rust layer the C symbols call
//! (fmi2_cs::instance::*::<Model>, the same code as the exported fmi2DoStep, fmi2SetReal and
//! fmi2GetReal; a global allocator in a test binary cannot see inside a dlopen'd library). The
//! steps include the fault detection (which logs, with every category enabled) and the steps
//! after the reconfiguration, in each ftc_mode.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::ffi::CString;

use fmi2_cs::instance as api;
use fmi2_cs::sys;
use quadftc::fmu::QuadFtc;
use quadplant::fmu::Plant;

struct Counting;

thread_local! {
    static ALLOCS: Cell<usize> = const { Cell::new(0) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        ALLOCS.with(|c| c.set(c.get() + 1));
        unsafe { System.alloc(l) }
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        unsafe { System.dealloc(p, l) }
    }
    unsafe fn realloc(&self, p: *mut u8, l: Layout, n: usize) -> *mut u8 {
        ALLOCS.with(|c| c.set(c.get() + 1));
        unsafe { System.realloc(p, l, n) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocs() -> usize {
    ALLOCS.with(|c| c.get())
}

fn callbacks() -> sys::fmi2CallbackFunctions {
    sys::fmi2CallbackFunctions {
        // fmi-sys's variadic C logger (formats with vsnprintf and forwards to the `log` crate).
        logger: Some(fmi_sys::fmi2::logger::callback_logger_handler),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: std::ptr::null_mut(),
    }
}

fn vr_of<M: fmi2_cs::Model>(name: &str) -> u32 {
    M::variables().iter().find(|v| v.name == name).unwrap_or_else(|| panic!("no {name}")).vr
}

unsafe fn instantiate<M: fmi2_cs::Model>(name: &str, cb: &sys::fmi2CallbackFunctions) -> sys::fmi2Component {
    let n = CString::new(name).unwrap();
    let g = CString::new(fmi2_cs::guid_of::<M>()).unwrap();
    let c = unsafe { api::instantiate::<M>(n.as_ptr(), sys::fmi2Type_fmi2CoSimulation, g.as_ptr(), std::ptr::null(), cb, 0, 1) };
    assert!(!c.is_null());
    c
}

const OK: sys::fmi2Status = sys::fmi2Status_fmi2OK;

fn closed_loop(ftc_mode: i32, paper: bool) {
    let cb = callbacks();
    unsafe {
        let ctrl = instantiate::<QuadFtc>("ctrl", &cb);
        let plant = instantiate::<Plant>("plant", &cb);
        assert_eq!(api::setup_experiment::<QuadFtc>(ctrl, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!(api::setup_experiment::<Plant>(plant, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!(api::enter_initialization_mode::<QuadFtc>(ctrl), OK);
        assert_eq!(api::enter_initialization_mode::<Plant>(plant), OK);
        let set_i = |c, vr, x: i32| assert_eq!(api::set_integer::<QuadFtc>(c, &vr, 1, &x), OK);
        set_i(ctrl, vr_of::<QuadFtc>("ftc_mode"), ftc_mode);
        let limits = (!paper) as i32;
        assert_eq!(api::set_boolean::<QuadFtc>(ctrl, &vr_of::<QuadFtc>("thrust_limits"), 1, &limits), OK);
        assert_eq!(api::set_boolean::<Plant>(plant, &vr_of::<Plant>("thrust_limits"), 1, &limits), OK);
        let model = if paper { 1 } else { 2 };
        assert_eq!(api::set_integer::<Plant>(plant, &vr_of::<Plant>("model"), 1, &model), OK);
        let one = 1.0;
        assert_eq!(api::set_real::<Plant>(plant, &vr_of::<Plant>("z0"), 1, &one), OK);
        assert_eq!(api::set_real::<QuadFtc>(ctrl, &vr_of::<QuadFtc>("z_ref"), 1, &one), OK);
        // every category on, so the detection and the switch are logged from inside the step
        assert_eq!(api::set_debug_logging::<QuadFtc>(ctrl, 1, 0, std::ptr::null()), OK);
        assert_eq!(api::exit_initialization_mode::<Plant>(plant), OK);
        let names = ["phi", "theta", "psi", "phi_dot", "theta_dot", "psi_dot", "x", "y", "z", "x_dot", "y_dot", "z_dot", "p", "q", "r"];
        let p_out: Vec<u32> = names.iter().map(|n| vr_of::<Plant>(n)).collect();
        let c_in: Vec<u32> = names.iter().map(|n| vr_of::<QuadFtc>(n)).collect();
        let cmds = ["F_cmd_1", "F_cmd_2", "F_cmd_3", "F_cmd_4"];
        let c_out: Vec<u32> = cmds.iter().map(|n| vr_of::<QuadFtc>(n)).collect();
        let p_in: Vec<u32> = cmds.iter().map(|n| vr_of::<Plant>(n)).collect();
        let mut states = [0.0; 15];
        let mut f = [0.0; 4];
        assert_eq!(api::get_real::<Plant>(plant, p_out.as_ptr(), 15, states.as_mut_ptr()), OK);
        assert_eq!(api::set_real::<QuadFtc>(ctrl, c_in.as_ptr(), 15, states.as_ptr()), OK);
        assert_eq!(api::exit_initialization_mode::<QuadFtc>(ctrl), OK);
        let loss = vr_of::<Plant>("loss_2");
        let failed = vr_of::<QuadFtc>("failed_rotor");
        let h = 1e-3;
        let before = allocs();
        let mut t = 0.0;
        for k in 0..10_000 {
            if k == 3000 {
                assert_eq!(api::set_real::<Plant>(plant, &loss, 1, &one), OK);
            }
            assert_eq!(api::get_real::<Plant>(plant, p_out.as_ptr(), 15, states.as_mut_ptr()), OK);
            assert_eq!(api::set_real::<QuadFtc>(ctrl, c_in.as_ptr(), 15, states.as_ptr()), OK);
            assert_eq!(api::get_real::<QuadFtc>(ctrl, c_out.as_ptr(), 4, f.as_mut_ptr()), OK);
            assert_eq!(api::set_real::<Plant>(plant, p_in.as_ptr(), 4, f.as_ptr()), OK);
            assert_eq!(api::do_step::<QuadFtc>(ctrl, t, h, 1), OK);
            assert_eq!(api::do_step::<Plant>(plant, t, h, 1), OK);
            t += h;
        }
        let n = allocs() - before;
        let mut rotor = 0;
        assert_eq!(api::get_integer::<QuadFtc>(ctrl, &failed, 1, &mut rotor), OK);
        assert_eq!(rotor, 2, "ftc_mode {ftc_mode}: the fault was detected inside the measured steps");
        assert_eq!(n, 0, "ftc_mode {ftc_mode}: {n} heap allocations in 10,000 steps");
        api::free_instance::<QuadFtc>(ctrl);
        api::free_instance::<Plant>(plant);
    }
}

#[test]
fn no_allocation_in_the_step_path_in_every_ftc_mode() {
    closed_loop(2, false);
    closed_loop(1, true);
    closed_loop(0, true);
}
