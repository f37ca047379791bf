//! What the plant's allocation tests share: its value references and an instance brought to
//! Initialization Mode through the functions the fmi2 C symbols call, every log category on.
#![allow(dead_code)]

use std::ffi::CString;

use fmi2_cs::ffi as api;
use fmi2_cs::{sys, Model};
use quadplant::Plant;

pub const OK: sys::fmi2Status = sys::fmi2Status_fmi2OK;

pub fn vr(name: &str) -> u32 {
    Plant::variables().iter().find(|v| v.name == name).unwrap_or_else(|| panic!("no {name}")).vr
}

/// An instance of `kind` (fmi2CoSimulation or fmi2ModelExchange) in Initialization Mode, logging
/// every category (fmi-sys's variadic C logger; the runtime copies the callbacks).
pub fn initializing(kind: sys::fmi2Type) -> sys::fmi2Component {
    let cb = sys::fmi2CallbackFunctions {
        logger: Some(fmi_sys::fmi2::logger::callback_logger_handler),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: std::ptr::null_mut(),
    };
    let (n, g) = (CString::new("plant").unwrap(), CString::new(fmi2_cs::guid_of::<Plant>()).unwrap());
    // SAFETY: the strings and the callbacks outlive the call.
    let c = unsafe { api::instantiate::<Plant>(n.as_ptr(), kind, g.as_ptr(), std::ptr::null(), &cb, 0, 1) };
    assert!(!c.is_null());
    // SAFETY: c is a live instance.
    unsafe {
        assert_eq!(api::setup_experiment::<Plant>(c, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!(api::enter_initialization_mode::<Plant>(c), OK);
        assert_eq!(api::set_debug_logging::<Plant>(c, 1, 0, std::ptr::null()), OK);
    }
    c
}

pub fn set_real(c: sys::fmi2Component, name: &str, x: f64) {
    // SAFETY: c is a live instance; one value reference, one value.
    assert_eq!(unsafe { api::set_real::<Plant>(c, &vr(name), 1, &x) }, OK, "{name}");
}

pub fn set_integer(c: sys::fmi2Component, name: &str, x: i32) {
    // SAFETY: as set_real.
    assert_eq!(unsafe { api::set_integer::<Plant>(c, &vr(name), 1, &x) }, OK, "{name}");
}
