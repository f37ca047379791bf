//! What a tick reads and writes: its inputs, its outputs, the event it reports, and what its
//! inputs are.

use nalgebra::{Vector3, Vector4};
use serde::{Deserialize, Serialize};

/// The controller's inputs at one tick (the plant outputs and the references).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Inputs {
    pub euler: Vector3<f64>,
    pub euler_rates: Vector3<f64>,
    pub pos: Vector3<f64>,
    pub vel: Vector3<f64>,
    pub body_rates: Vector3<f64>,
    pub r: Vector3<f64>,
    pub dr: Vector3<f64>,
    pub ddr: Vector3<f64>,
    pub psi_ref: f64,
}

/// The controller's outputs after one tick.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Outputs {
    pub f_cmd: Vector4<f64>,
    /// (U_T, U_phi, U_theta, U_psi) requested by the controllers
    pub u: Vector4<f64>,
    pub phi_ref: f64,
    pub theta_ref: f64,
    pub f_o: Vector4<f64>,
    pub level: Vector4<f64>,
    pub flag: [bool; 4],
    /// 1..4, 0 none
    pub failed_rotor: i32,
    pub ftc_active: bool,
    pub saturated: [bool; 4],
    /// loss of effectiveness of each rotor from the torque channels (fdi::torque_loe)
    pub loe: Vector4<f64>,
    /// 0 healthy (or only reported), 1 four-rotor mode (partial loss), 2 reconfigured (spin
    /// mode or eq. 56)
    pub ftc_state: i32,
}

/// What a tick reports for the log (detections and mode switches).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Event {
    None,
    /// `four_rotor`: handled in the four-rotor mode (a partial loss)
    /// `near_max`: the rotor was commanded near the controller's F_max (command, F_max [N]):
    /// what a plant of a lower F_max reads as a loss
    Detected {
        rotor: usize,
        level: f64,
        reconfigured: bool,
        four_rotor: bool,
        near_max: Option<(f64, f64)>,
    },
    /// From the four-rotor mode to the spin mode: what remains of `rotor` cannot hold the
    /// vehicle (`eta` the estimated remaining effectiveness)
    Escalated {
        rotor: usize,
        eta: f64,
    },
    /// A reading beyond what a rotor can lose (fdi::diagnose: LEVEL_PLAUSIBLE, LOE_PLAUSIBLE):
    /// not a failure but a model or wiring inconsistent with the plant. The run's first only.
    Inconsistent {
        rotor: usize,
        level: f64,
        loe: f64,
    },
}

/// What a tick's inputs are (Controller::tick).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Sample {
    /// a new measurement, and the plant will hold this tick's command over the step (the
    /// master read the outputs after setting the inputs)
    Answered,
    /// a new measurement, but the plant already holds a command read before it
    Late,
    /// the measurement of an earlier tick, held
    Held,
}
