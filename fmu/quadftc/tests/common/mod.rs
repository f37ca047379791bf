//! A closed loop of the controller FMU, driven in-process through the runtime layer that the C
//! symbols call (fmi2_cs::instance::*::<QuadFtc>), and the pure plant model of quad-plant: the
//! controller's fmi2DoStep path without a dlopen'd library in between. `step` does not allocate.
#![allow(dead_code)]

use std::ffi::CString;

use fmi2_cs::instance as api;
use fmi2_cs::{sys, Model};
use nalgebra::{Vector3, Vector4};
use quad_plant::sim::{Sim, SimConfig};
use quad_plant::ModelKind;
use quadftc::QuadFtc;

pub const OK: sys::fmi2Status = sys::fmi2Status_fmi2OK;

pub fn vr(name: &str) -> u32 {
    QuadFtc::variables().iter().find(|v| v.name == name).unwrap_or_else(|| panic!("no {name}")).vr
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

const STATES: [&str; 15] =
    ["phi", "theta", "psi", "phi_dot", "theta_dot", "psi_dot", "x", "y", "z", "x_dot", "y_dot", "z_dot", "p", "q", "r"];
const CMDS: [&str; 4] = ["F_cmd_1", "F_cmd_2", "F_cmd_3", "F_cmd_4"];

/// The default physical plant hovering at 1 m.
pub fn plant(noise_pos: f64, seed: u64) -> Sim {
    Sim::new(&plant_config(noise_pos, seed)).unwrap()
}

pub fn plant_config(noise_pos: f64, seed: u64) -> SimConfig {
    SimConfig {
        vehicle: Default::default(),
        kind: ModelKind::RigidBody,
        f_max: 3.985,
        thrust_limits: true,
        motor_tau: 0.0,
        rotor_reaction: true,
        pos0: Vector3::new(0.0, 0.0, 1.0),
        psi0: 0.0,
        ground: true,
        crash_speed: 1.0,
        fault: (0, 0.0, 0.0),
        noise: [0.0, 0.0, noise_pos, 0.0],
        seed,
        max_substeps: 1000,
    }
}

pub struct Loop {
    pub ctrl: sys::fmi2Component,
    pub plant: Sim,
    c_in: [u32; 15],
    c_out: [u32; 4],
    /// the plant's measurement of the last exchange, in the order of STATES (z is index 8)
    pub states: [f64; 15],
    /// rotor input losses of the plant
    pub loss: Vector4<f64>,
}

pub fn ctrl_real(c: sys::fmi2Component, n: &str, x: f64) {
    assert_eq!(unsafe { api::set_real::<QuadFtc>(c, &vr(n), 1, &x) }, OK, "{n}");
}
pub fn ctrl_bool(c: sys::fmi2Component, n: &str, x: bool) {
    assert_eq!(unsafe { api::set_boolean::<QuadFtc>(c, &vr(n), 1, &(x as i32)) }, OK, "{n}");
}
pub fn ctrl_int(c: sys::fmi2Component, n: &str, x: i32) {
    assert_eq!(unsafe { api::set_integer::<QuadFtc>(c, &vr(n), 1, &x) }, OK, "{n}");
}

impl Loop {
    /// Instantiates the controller, calls `setup(ctrl)` in initialization mode, and leaves it
    /// with the plant's initial measurement fed to the controller (as the masters do).
    pub fn new(logging: bool, plant: Sim, setup: impl FnOnce(sys::fmi2Component)) -> Self {
        Self::start(logging, 0.0, plant, setup)
    }

    /// The same with the experiment starting at `t0`.
    pub fn new_at(t0: f64, plant: Sim, setup: impl FnOnce(sys::fmi2Component)) -> Self {
        Self::start(false, t0, plant, setup)
    }

    fn start(logging: bool, t0: f64, plant: Sim, setup: impl FnOnce(sys::fmi2Component)) -> Self {
        let cb = callbacks();
        let (n, g) = (CString::new("ctrl").unwrap(), CString::new(fmi2_cs::guid_of::<QuadFtc>()).unwrap());
        let ctrl = unsafe {
            api::instantiate::<QuadFtc>(
                n.as_ptr(),
                sys::fmi2Type_fmi2CoSimulation,
                g.as_ptr(),
                std::ptr::null(),
                &cb,
                0,
                logging as i32,
            )
        };
        assert!(!ctrl.is_null());
        let mut l =
            Loop { ctrl, plant, c_in: STATES.map(vr), c_out: CMDS.map(vr), states: [0.0; 15], loss: Vector4::zeros() };
        unsafe {
            assert_eq!(api::setup_experiment::<QuadFtc>(ctrl, 0, 0.0, t0, 0, 0.0), OK);
            assert_eq!(api::enter_initialization_mode::<QuadFtc>(ctrl), OK);
            setup(ctrl);
            l.plant_to_ctrl();
            assert_eq!(api::exit_initialization_mode::<QuadFtc>(ctrl), OK);
        }
        l
    }

    /// Sets the controller's measurement inputs from the plant.
    pub fn plant_to_ctrl(&mut self) {
        let m = self.plant.measure();
        let groups = [m.euler, m.euler_rates, m.pos, m.vel, m.body_rates];
        for (k, g) in groups.iter().enumerate() {
            self.states[3 * k..3 * k + 3].copy_from_slice(g.as_slice());
        }
        let s = self.states;
        self.set_states(&s);
    }

    /// Sets the controller's measurement inputs (in the order of STATES; z is index 8).
    pub fn set_states(&mut self, s: &[f64; 15]) {
        assert_eq!(unsafe { api::set_real::<QuadFtc>(self.ctrl, self.c_in.as_ptr(), 15, s.as_ptr()) }, OK);
    }

    /// One communication step of both from t, in dependency order: the plant's outputs at t
    /// set, the controller's read (they answer them: direct feedthrough), both step.
    /// Returns the command the plant held.
    pub fn step(&mut self, t: f64, h: f64) -> [f64; 4] {
        self.plant_to_ctrl();
        self.step_with_read(t, h)
    }

    /// The same, from a master that reads the controller before it sets its inputs: the
    /// command the plant holds is that of the last tick.
    pub fn step_reading_first(&mut self, t: f64, h: f64) -> [f64; 4] {
        let f = self.f_cmd();
        self.plant_to_ctrl();
        self.step_plant(t, h, f)
    }

    /// The same, from a master that iterates: a measurement `off` in z set and read first,
    /// then the plant's and read again.
    pub fn step_iterating(&mut self, t: f64, h: f64, off: f64) -> [f64; 4] {
        self.plant_to_ctrl();
        let mut s = self.states;
        s[8] += off;
        self.set_states(&s);
        let _ = self.f_cmd();
        self.plant_to_ctrl();
        self.step_with_read(t, h)
    }

    fn step_with_read(&mut self, t: f64, h: f64) -> [f64; 4] {
        let f = self.f_cmd();
        self.step_plant(t, h, f)
    }

    fn step_plant(&mut self, t: f64, h: f64, f: [f64; 4]) -> [f64; 4] {
        assert_eq!(unsafe { api::do_step::<QuadFtc>(self.ctrl, t, h, 1) }, OK);
        let zero = Vector4::zeros();
        self.plant.advance(&Vector4::from(f), &self.loss, &zero, h, |_| {}).unwrap();
        f
    }

    /// The controller's rotor commands now.
    pub fn f_cmd(&self) -> [f64; 4] {
        let mut f = [0.0; 4];
        assert_eq!(unsafe { api::get_real::<QuadFtc>(self.ctrl, self.c_out.as_ptr(), 4, f.as_mut_ptr()) }, OK);
        f
    }

    pub fn ctrl_integer(&self, n: &str) -> i32 {
        let mut x = 0;
        assert_eq!(unsafe { api::get_integer::<QuadFtc>(self.ctrl, &vr(n), 1, &mut x) }, OK);
        x
    }
}

impl Drop for Loop {
    fn drop(&mut self) {
        unsafe { api::free_instance::<QuadFtc>(self.ctrl) }
    }
}
