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

/// The measured heading made continuous. A plant that wraps psi into (-pi, pi] (most
/// simulators do; quadplant's is continuous) reads a jump of 2 pi at each wrap, which the
/// attitude law would fly as a full turn back and the diagnosis read as a yaw torque. Where
/// the measurement jumps by more than pi (a turn of 157 rad/s at 20 ms steps, beyond any
/// vehicle's) whole turns are added; a continuous heading passes bit for bit.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Heading {
    /// the last measured psi, as measured
    pub last: f64,
    /// the whole turns (a multiple of 2 pi) added to it
    pub turns: f64,
}

impl Heading {
    pub fn new(psi: f64) -> Self {
        Heading { last: psi, turns: 0.0 }
    }

    /// The continuous heading of the measurement `psi`.
    pub fn continuous(&mut self, psi: f64) -> f64 {
        let jump = psi - self.last;
        if jump.abs() > std::f64::consts::PI {
            self.turns -= crate::control::whole_turns(jump);
        }
        self.last = psi;
        if self.turns == 0.0 {
            psi
        } else {
            psi + self.turns
        }
    }

    pub fn is_finite(&self) -> bool {
        self.last.is_finite() && self.turns.is_finite()
    }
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_heading_wrapped_at_pi_is_made_continuous_and_a_continuous_one_passes_bit_for_bit() {
        let wrap = crate::control::wrap_pi;
        let (mut wrapped, mut continuous) = (Heading::new(0.0), Heading::new(0.0));
        // a turn of 3 revolutions at 12.7 rad/s (the spin mode's) sampled every 20 ms, and back
        for k in (0..750).chain((0..750).rev()) {
            let psi = 0.254 * k as f64;
            assert!((wrapped.continuous(wrap(psi)) - psi).abs() < 1e-12, "k = {k}");
            assert_eq!(continuous.continuous(psi).to_bits(), psi.to_bits());
        }
        assert_eq!(continuous.turns, 0.0);
    }
}
