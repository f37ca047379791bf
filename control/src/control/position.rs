//! Section 3.3: the position PID (eq. 54) and the thrust and attitude set-points (eq. 55).
//!
//!   R_cmd'' = R_d'' + Kd (R_d' - R') + Kp (R_d - R) + Ki integral(R_d - R)          (eq. 54)
//!   U_T = m |(X'', Y'', Z'' + g)|, phi_d = asin(m (X'' sin psi - Y'' cos psi) / U_T),
//!   theta_d = atan2(X'' cos psi + Y'' sin psi, Z'' + g)       (eq. 55, sign-correct form)
//! The known translational drag K4..K6 is compensated in the commanded acceleration; the tilt is
//! limited (EQUATIONS.md: 0.5 rad) and the integral is bounded.

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// The share of the available acceleration the horizontal keeps when the vertical asks for all of
/// it (a tilt of 17 degrees): with none, a vehicle sinking after a rotor loss drifts unchecked
/// (total loss, 50 ms motor lag, F_max 2.5 x hover: 1.15 m off, 0.77 m with 0.3).
pub const XY_RESERVE: f64 = 0.3;
/// At a low thrust margin the reserve's tilt would cost more than the margin (at 1.01, 17
/// degrees sink the vehicle at 0.03 g): the reserve leaves the vertical at least this share of
/// the margin over hover (campaign losses at margins below 1.1: 29 -> 24, docs/ftc_real_motors.md).
pub const XY_VERTICAL_SHARE: f64 = 0.5;

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PositionGains {
    pub kp: Vector3<f64>,
    pub kd: Vector3<f64>,
    pub ki: Vector3<f64>,
    pub tilt_max: f64,
    pub int_max: f64,
}

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PositionPid {
    pub int_e: Vector3<f64>,
}

/// What eq. (54) and (55) give.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Setpoints {
    /// The commanded acceleration including gravity compensation (world frame): m * this is
    /// the desired thrust vector.
    pub acc: Vector3<f64>,
    pub u_t: f64,
    pub phi_d: f64,
    pub theta_d: f64,
}

impl PositionPid {
    pub fn new() -> Self {
        PositionPid { int_e: Vector3::zeros() }
    }

    /// The horizontal acceleration kept when the vertical asks for all of `acc_max`: XY_RESERVE
    /// of it, but never more than leaves the vertical its hover need (g and the integral's
    /// correction, e.g. for a heavier vehicle) plus XY_VERTICAL_SHARE of the margin above it.
    pub fn reserve(&self, k: &PositionGains, g: f64, acc_max: f64) -> f64 {
        let hover = (g + k.ki[2] * self.int_e[2]).max(0.5 * g);
        let keep = hover + XY_VERTICAL_SHARE * (acc_max - hover).max(0.0);
        (acc_max * acc_max - keep * keep).max(0.0).sqrt().min(XY_RESERVE * acc_max)
    }

    /// `integrate` false holds the integral (e.g. while on the ground before take-off).
    #[allow(clippy::too_many_arguments)]
    pub fn step(
        &mut self,
        k: &PositionGains,
        pos: &Vector3<f64>,
        vel: &Vector3<f64>,
        r: &Vector3<f64>,
        dr: &Vector3<f64>,
        ddr: &Vector3<f64>,
        psi: f64,
        m: f64,
        g: f64,
        k_drag: &Vector3<f64>,
        t: f64,
        integrate: bool,
        acc_max: f64,
    ) -> Setpoints {
        let e = r - pos;
        if integrate {
            self.int_e = (self.int_e + e * t).map(|x| x.clamp(-k.int_max, k.int_max));
        }
        let mut acc = ddr + k.kd.component_mul(&(dr - vel)) + k.kp.component_mul(&e) + k.ki.component_mul(&self.int_e);
        acc += k_drag.component_mul(vel) / m;
        acc[2] += g;
        // Never ask for thrust pointing down; limit the tilt of the thrust vector.
        acc[2] = acc[2].max(0.1 * g);
        let horiz = (acc[0] * acc[0] + acc[1] * acc[1]).sqrt();
        let max_h = acc[2] * k.tilt_max.tan();
        // Vertical first: where the rotors cannot give the whole vector (acc_max, the thrust
        // available over m), the horizontal part gets only what the vertical leaves, but never
        // less than XY_RESERVE of it. A tilt the thrust cannot pay for sinks the vehicle: at a
        // thrust margin of 1.09, any tilt beyond 24 degrees.
        let max_h = max_h.min((acc_max * acc_max - acc[2] * acc[2]).max(0.0).sqrt().max(self.reserve(k, g, acc_max)));
        if horiz > max_h {
            acc[0] *= max_h / horiz;
            acc[1] *= max_h / horiz;
        }
        let u_t = m * acc.norm();
        let (sp, cp) = psi.sin_cos();
        let phi_d = (m * (acc[0] * sp - acc[1] * cp) / u_t).clamp(-1.0, 1.0).asin();
        let theta_d = (acc[0] * cp + acc[1] * sp).atan2(acc[2]);
        Setpoints { acc, u_t, phi_d, theta_d }
    }
}

impl Default for PositionPid {
    fn default() -> Self {
        Self::new()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn gains() -> PositionGains {
        PositionGains {
            kp: Vector3::new(4.0, 4.0, 16.0),
            kd: Vector3::new(4.0, 4.0, 8.0),
            ki: Vector3::new(0.5, 0.5, 4.0),
            tilt_max: 0.5,
            int_max: 2.0,
        }
    }

    /// A step of the default vehicle (0.65 kg) at rest references' rates, Ts = 1 ms.
    fn step(
        pid: &mut PositionPid,
        pos: &Vector3<f64>,
        vel: &Vector3<f64>,
        r: &Vector3<f64>,
        psi: f64,
        acc_max: f64,
    ) -> Setpoints {
        let z = Vector3::zeros();
        pid.step(&gains(), pos, vel, r, &z, &z, psi, 0.65, 9.81, &z, 1e-3, true, acc_max)
    }

    #[test]
    fn hover_thrust_and_signs_of_the_attitude_setpoints() {
        let mut pid = PositionPid::new();
        let z = Vector3::zeros();
        let s = step(&mut pid, &z, &z, &z, 0.0, f64::INFINITY);
        assert!((s.u_t - 0.65 * 9.81).abs() < 1e-12 && s.phi_d == 0.0 && s.theta_d == 0.0);
        // Target ahead in +x: pitch forward (theta > 0 tilts thrust to +x in ZYX, z up).
        let s = step(&mut pid, &z, &z, &Vector3::new(0.1, 0.0, 0.0), 0.0, f64::INFINITY);
        assert!(s.theta_d > 0.0 && s.phi_d.abs() < 1e-12);
        // Target in +y: roll negative (phi > 0 tilts thrust to -y).
        let mut pid = PositionPid::new();
        let s = step(&mut pid, &z, &z, &Vector3::new(0.0, 0.1, 0.0), 0.0, f64::INFINITY);
        assert!(s.phi_d < 0.0 && s.theta_d.abs() < 1e-12);
        // Far away: the tilt stays within the limit.
        let s = step(&mut pid, &z, &z, &Vector3::new(100.0, 100.0, 0.0), 0.3, f64::INFINITY);
        let axis = s.acc.normalize();
        assert!(axis[2].acos() <= 0.5 + 1e-12);
    }

    #[test]
    fn the_vertical_comes_first_when_the_thrust_is_short() {
        // Sinking 1 m/s, 1 m off in x, with thrust for 1.15 g: the vertical keeps its demand and
        // the horizontal gets XY_RESERVE of the available acceleration, not the 0.5 rad tilt.
        let g = 9.81;
        let z = Vector3::zeros();
        let vel = Vector3::new(0.0, 0.0, -1.0);
        let r = Vector3::new(1.0, 0.0, 0.0);
        let free = step(&mut PositionPid::new(), &z, &vel, &r, 0.0, f64::INFINITY);
        let acc_max = 1.15 * g;
        let s = step(&mut PositionPid::new(), &z, &vel, &r, 0.0, acc_max);
        assert_eq!(s.acc[2], free.acc[2]);
        assert!(free.acc[2] > acc_max && free.acc[0] > XY_RESERVE * acc_max);
        assert!((s.acc[0] - XY_RESERVE * acc_max).abs() < 1e-12 && s.acc[1] == 0.0, "{:?}", s.acc);
        // At a margin of 1.02 the reserve leaves the vertical 1.01 g: a tilt of 8 degrees, not 17.
        let acc_max = 1.02 * g;
        let s = step(&mut PositionPid::new(), &z, &vel, &r, 0.0, acc_max);
        let keep = g + XY_VERTICAL_SHARE * 0.02 * g;
        assert!((s.acc[0] - (acc_max * acc_max - keep * keep).sqrt()).abs() < 1e-9, "{:?}", s.acc);
        assert!(s.acc[0] < 0.15 * g && s.acc[2] == free.acc[2]);
        // With thrust to spare the limit changes nothing.
        let s = step(&mut PositionPid::new(), &z, &vel, &r, 0.0, 3.0 * g);
        assert_eq!(s.acc, free.acc);
    }

    #[test]
    fn the_integral_removes_a_constant_offset() {
        // A point mass with a constant unknown downward force.
        let mut pid = PositionPid::new();
        let (mut pos, mut vel) = (Vector3::new(0.0, 0.0, 1.0), Vector3::zeros());
        let r = Vector3::new(0.0, 0.0, 1.0);
        for _ in 0..30000 {
            let s = step(&mut pid, &pos, &vel, &r, 0.0, f64::INFINITY);
            let a = s.acc - Vector3::new(0.0, 0.0, 9.81) - Vector3::new(0.0, 0.0, 0.5 / 0.65);
            vel += a * 1e-3;
            pos += vel * 1e-3;
        }
        assert!((pos[2] - 1.0).abs() < 1e-4, "z = {}", pos[2]);
    }
}
