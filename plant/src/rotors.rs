//! Rotors: commanded thrust -> produced thrust.
//!
//! F_i = clamp((1 - loss_i) F_lag_i - F_offset_i, 0, F_max) with limits on, unbounded without
//! (the paper's idealisation, where a rotor may push with negative thrust). F_lag is the
//! command through an optional first-order motor lag of time constant tau (tau_down while the
//! command is below it: the rotor braking), discretised exactly for a command held over the
//! sub-step (a time constant 0: no lag in that direction).

use nalgebra::Vector4;
use quad_model::{k, Real};
use serde::{Deserialize, Serialize};

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Rotors {
    pub f_max: f64,
    pub limits: bool,
    pub tau: f64,
    /// The lag's time constant while braking (the command below the lagged command) [s]
    pub tau_down: f64,
    /// The rotors' reaction to their own speed changes acts on the body (Quad::substep)
    pub reaction: bool,
    /// The lagged command (equal to the command when tau = 0).
    pub lagged: Vector4<f64>,
    /// The thrust produced over the last sub-step.
    pub produced: Vector4<f64>,
}

impl Rotors {
    pub fn new(f_max: f64, limits: bool, tau: f64) -> Self {
        Rotors {
            f_max,
            limits,
            tau,
            tau_down: tau,
            reaction: true,
            lagged: Vector4::zeros(),
            produced: Vector4::zeros(),
        }
    }

    /// The thrusts for a sub-step of length `h` with the command, losses and offsets held.
    pub fn produce(&mut self, cmd: &Vector4<f64>, loss: &Vector4<f64>, offset: &Vector4<f64>, h: f64) -> Vector4<f64> {
        if self.tau > 0.0 || self.tau_down > 0.0 {
            let a = |tau: f64| if tau > 0.0 { 1.0 - (-h / tau).exp() } else { 1.0 };
            self.lagged = if self.tau_down == self.tau {
                quad_model::motor::lag_towards(&self.lagged, cmd, a(self.tau))
            } else {
                quad_model::motor::lag_towards_asymmetric(&self.lagged, cmd, a(self.tau), a(self.tau_down))
            };
        } else {
            self.lagged = *cmd;
        }
        let f = self.thrust(&self.lagged, loss, offset);
        self.produced = f;
        f
    }

    /// The thrusts of the lagged commands `lagged` with the losses and offsets.
    pub fn thrust<T: Real>(&self, lagged: &Vector4<T>, loss: &Vector4<T>, offset: &Vector4<T>) -> Vector4<T> {
        let mut f = Vector4::zeros();
        for i in 0..4 {
            let raw = (T::one() - loss[i]) * lagged[i] - offset[i];
            f[i] = if self.limits { raw.clamp(T::zero(), k(self.f_max)) } else { raw };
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

    #[test]
    fn the_spin_down_has_its_own_time_constant() {
        // PX4's simulated motors: 12.5 ms up, 25 ms down.
        let mut r = Rotors::new(10.0, true, 0.0125);
        r.tau_down = 0.025;
        let (none, h) = (Vector4::zeros(), 1e-3);
        let e1 = 1.0 - (-1.0f64).exp();
        for _ in 0..13 {
            r.produce(&Vector4::new(1.0, 0.0, 0.0, 0.0), &none, &none, h);
        }
        // 13 ms of spin-up from 0 with tau = 12.5 ms.
        assert!((r.lagged[0] - (1.0 - (-13.0f64 / 12.5).exp())).abs() < 1e-12, "{}", r.lagged[0]);
        r.lagged = Vector4::repeat(1.0);
        for _ in 0..25 {
            r.produce(&Vector4::zeros(), &none, &none, h);
        }
        assert!((r.lagged[0] - (1.0 - e1)).abs() < 1e-12, "braking over tau_down: {}", r.lagged[0]);
        // Instant spin-up (tau = 0) with a lagged spin-down.
        let mut r = Rotors::new(10.0, true, 0.0);
        r.tau_down = 0.025;
        assert_eq!(r.produce(&Vector4::repeat(2.0), &none, &none, h), Vector4::repeat(2.0));
        let f = r.produce(&Vector4::zeros(), &none, &none, h);
        assert!((f[0] - 2.0 * (-1.0f64 / 25.0).exp()).abs() < 1e-12, "{}", f[0]);
    }
}
