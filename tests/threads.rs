//! Several instances in one process, on different threads, are independent: two closed loops
//! (controller + plant each) run concurrently give bit-identical results to the same loops run
//! one after the other. Driven through the runtime layer the C symbols call.

use std::ffi::CString;

use fmi2_cs::instance as api;
use fmi2_cs::sys;
use quadftc::fmu::QuadFtc;
use quadplant::fmu::Plant;

fn vr<M: fmi2_cs::Model>(name: &str) -> u32 {
    M::variables().iter().find(|v| v.name == name).unwrap().vr
}

const OK: sys::fmi2Status = sys::fmi2Status_fmi2OK;

/// A take-off and hover with a total loss of `rotor` at 2 s; returns z, x, y every 10 ms.
fn fly(rotor: usize, noise_seed: i32) -> Vec<f64> {
    let cb = sys::fmi2CallbackFunctions {
        logger: Some(fmi_sys::fmi2::logger::callback_logger_handler),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: std::ptr::null_mut(),
    };
    let mut out = vec![];
    unsafe {
        let inst = |name: &str, guid: String, f: unsafe fn(sys::fmi2String, sys::fmi2Type, sys::fmi2String, sys::fmi2String, *const sys::fmi2CallbackFunctions, sys::fmi2Boolean, sys::fmi2Boolean) -> sys::fmi2Component| {
            let (n, g) = (CString::new(name).unwrap(), CString::new(guid).unwrap());
            let c = f(n.as_ptr(), sys::fmi2Type_fmi2CoSimulation, g.as_ptr(), std::ptr::null(), &cb, 0, 0);
            assert!(!c.is_null());
            c
        };
        let ctrl = inst("ctrl", fmi2_cs::guid_of::<QuadFtc>(), api::instantiate::<QuadFtc>);
        let plant = inst("plant", fmi2_cs::guid_of::<Plant>(), api::instantiate::<Plant>);
        assert_eq!(api::setup_experiment::<QuadFtc>(ctrl, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!(api::setup_experiment::<Plant>(plant, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!(api::enter_initialization_mode::<QuadFtc>(ctrl), OK);
        assert_eq!(api::enter_initialization_mode::<Plant>(plant), OK);
        let (one, sd) = (1.0, noise_seed);
        assert_eq!(api::set_real::<Plant>(plant, &vr::<Plant>("z0"), 1, &one), OK);
        assert_eq!(api::set_real::<Plant>(plant, &vr::<Plant>("noise_pos"), 1, &1e-3), OK);
        assert_eq!(api::set_integer::<Plant>(plant, &vr::<Plant>("seed"), 1, &sd), OK);
        assert_eq!(api::set_real::<QuadFtc>(ctrl, &vr::<QuadFtc>("z_ref"), 1, &one), OK);
        assert_eq!(api::exit_initialization_mode::<Plant>(plant), OK);
        let names = ["phi", "theta", "psi", "phi_dot", "theta_dot", "psi_dot", "x", "y", "z", "x_dot", "y_dot", "z_dot", "p", "q", "r"];
        let p_out: Vec<u32> = names.iter().map(|n| vr::<Plant>(n)).collect();
        let c_in: Vec<u32> = names.iter().map(|n| vr::<QuadFtc>(n)).collect();
        let c_out: Vec<u32> = (1..=4).map(|i| vr::<QuadFtc>(&format!("F_cmd_{i}"))).collect();
        let p_in: Vec<u32> = (1..=4).map(|i| vr::<Plant>(&format!("F_cmd_{i}"))).collect();
        let (mut s, mut f) = ([0.0; 15], [0.0; 4]);
        assert_eq!(api::get_real::<Plant>(plant, p_out.as_ptr(), 15, s.as_mut_ptr()), OK);
        assert_eq!(api::set_real::<QuadFtc>(ctrl, c_in.as_ptr(), 15, s.as_ptr()), OK);
        assert_eq!(api::exit_initialization_mode::<QuadFtc>(ctrl), OK);
        let loss = vr::<Plant>(&format!("loss_{rotor}"));
        for k in 0..6000 {
            let t = k as f64 * 1e-3;
            if k == 2000 {
                assert_eq!(api::set_real::<Plant>(plant, &loss, 1, &one), OK);
            }
            assert_eq!(api::get_real::<Plant>(plant, p_out.as_ptr(), 15, s.as_mut_ptr()), OK);
            assert_eq!(api::set_real::<QuadFtc>(ctrl, c_in.as_ptr(), 15, s.as_ptr()), OK);
            assert_eq!(api::get_real::<QuadFtc>(ctrl, c_out.as_ptr(), 4, f.as_mut_ptr()), OK);
            assert_eq!(api::set_real::<Plant>(plant, p_in.as_ptr(), 4, f.as_ptr()), OK);
            assert_eq!(api::do_step::<QuadFtc>(ctrl, t, 1e-3, 1), OK);
            assert_eq!(api::do_step::<Plant>(plant, t, 1e-3, 1), OK);
            if k % 10 == 9 {
                out.extend_from_slice(&[s[8], s[6], s[7]]);
            }
        }
        api::free_instance::<QuadFtc>(ctrl);
        api::free_instance::<Plant>(plant);
    }
    out
}

#[test]
fn instances_on_different_threads_are_independent() {
    let (a, b) = (fly(2, 5), fly(3, 6));
    let ta = std::thread::spawn(|| fly(2, 5));
    let tb = std::thread::spawn(|| fly(3, 6));
    let (ca, cb) = (ta.join().unwrap(), tb.join().unwrap());
    assert_eq!(a, ca, "loop A on its own thread must equal the sequential run");
    assert_eq!(b, cb, "loop B likewise");
    assert_ne!(a, b);
    // both survived their faults (z near 1 m at the end)
    assert!((a[a.len() - 3] - 1.0).abs() < 0.05 && (b[b.len() - 3] - 1.0).abs() < 0.05);
}
