//! Rotors: commanded thrust -> produced thrust.
//!
//! F_i = clamp((1 - loss_i) F_lag_i - F_offset_i, 0, F_max) with limits on, unbounded without
//! (the paper's idealisation, where a rotor may push with negative thrust). F_lag is the
//! command through an optional first-order motor lag of time constant tau, discretised exactly
//! for a command held over the sub-step (tau = 0: no lag).

use nalgebra::Vector4;
use serde::{Deserialize, Serialize};

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Rotors {
    pub f_max: f64,
    pub limits: bool,
    pub tau: f64,
    /// The rotors' reaction to their own speed changes acts on the body (Quad::substep)
    pub reaction: bool,
    /// The lagged command (equal to the command when tau = 0).
    pub lagged: Vector4<f64>,
    /// The thrust produced over the last sub-step.
    pub produced: Vector4<f64>,
}

impl Rotors {
    pub fn new(f_max: f64, limits: bool, tau: f64) -> Self {
        Rotors { f_max, limits, tau, reaction: true, lagged: Vector4::zeros(), produced: Vector4::zeros() }
    }

    /// The thrusts for a sub-step of length `h` with the command, losses and offsets held.
    pub fn produce(&mut self, cmd: &Vector4<f64>, loss: &Vector4<f64>, offset: &Vector4<f64>, h: f64) -> Vector4<f64> {
        if self.tau > 0.0 {
            let a = 1.0 - (-h / self.tau).exp();
            self.lagged = quad_model::motor::lag_towards(&self.lagged, cmd, a);
        } else {
            self.lagged = *cmd;
        }
        let f = self.thrust(&self.lagged, loss, offset);
        self.produced = f;
        f
    }

    /// The thrusts of the lagged commands `lagged` with the losses and offsets.
    pub fn thrust(&self, lagged: &Vector4<f64>, loss: &Vector4<f64>, offset: &Vector4<f64>) -> Vector4<f64> {
        let mut f = Vector4::zeros();
        for i in 0..4 {
            let raw = (1.0 - loss[i]) * lagged[i] - offset[i];
            f[i] = if self.limits { raw.clamp(0.0, self.f_max) } else { raw };
        }
        f
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn limits_clamp_to_zero_and_fmax_and_loss_scales() {
        let mut r = Rotors::new(3.0, true, 0.0);
        let f = r.produce(
            &Vector4::new(2.0, 5.0, -1.0, 2.0),
            &Vector4::new(0.5, 0.0, 0.0, 1.0),
            &Vector4::new(0.0, 0.0, 0.0, 0.0),
            1e-3,
        );
        assert_eq!(f, Vector4::new(1.0, 3.0, 0.0, 0.0));
        let f = r.produce(&Vector4::repeat(1.0), &Vector4::zeros(), &Vector4::new(1.5, 0.0, 0.0, 0.0), 1e-3);
        assert_eq!(f[0], 0.0, "an offset larger than the command never gives negative thrust");
        let mut r = Rotors::new(3.0, false, 0.0);
        let f =
            r.produce(&Vector4::new(-1.0, 5.0, 1.0, 1.0), &Vector4::zeros(), &Vector4::new(0.0, 0.0, 1.5, 0.0), 1e-3);
        assert_eq!(f, Vector4::new(-1.0, 5.0, -0.5, 1.0), "without limits thrust may be negative");
    }

    #[test]
    fn motor_lag_is_first_order() {
        let mut r = Rotors::new(10.0, true, 0.05);
        let cmd = Vector4::repeat(1.0);
        let mut f = Vector4::zeros();
        for _ in 0..50 {
            f = r.produce(&cmd, &Vector4::zeros(), &Vector4::zeros(), 1e-3);
        }
        // After one time constant: 1 - e^-1.
        assert!((f[0] - (1.0 - (-1.0f64).exp())).abs() < 1e-12, "{}", f[0]);
    }
}
