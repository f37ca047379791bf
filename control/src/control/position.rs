//! Section 3.3: the position PID (eq. 54) and the thrust and attitude set-points (eq. 55).
//!
//!   R_cmd'' = R_d'' + Kd (R_d' - R') + Kp (R_d - R) + Ki integral(R_d - R)          (eq. 54)
//!   U_T = m |(X'', Y'', Z'' + g)|, phi_d = asin(m (X'' sin psi - Y'' cos psi) / U_T),
//!   theta_d = atan2(X'' cos psi + Y'' sin psi, Z'' + g)       (eq. 55, sign-correct form)
//! The known translational drag K4..K6 is compensated in the commanded acceleration; the tilt is
//! limited (docs/equations.md: 0.5 rad) and the integral is bounded.

use nalgebra::{UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

/// The share of the available acceleration the horizontal keeps when the vertical asks for all of
/// it (a tilt of 17 degrees): with none, a vehicle sinking after a rotor loss drifts unchecked
/// (total loss, 50 ms motor lag, F_max 2.5 x hover: 1.15 m off, 0.77 m with 0.3).
pub const XY_RESERVE: f64 = 0.3;
/// At a low thrust margin the reserve's tilt would cost more than the margin (at 1.01, 17
/// degrees sink the vehicle at 0.03 g): the reserve leaves the vertical at least this share of
/// the margin over hover (campaign losses at margins below 1.1: 29 -> 24 with 0.5; 0.7 since the
/// altitude integral no longer winds up, which had kept the thrust vector near vertical while
/// the thrust was short: docs/ftc_real_motors.md, sections 7 and 13).
pub const XY_VERTICAL_SHARE: f64 = 0.7;
/// Above the reference, the share of the upward acceleration the thrust left gives that the
/// sink towards it may need to stop there (the rest for the error left on arrival).
pub const VERTICAL_BRAKE_SHARE: f64 = 0.5;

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
        let held = self.int_e;
        if integrate {
            self.int_e = (self.int_e + e * t).map(|x| x.clamp(-k.int_max, k.int_max));
        }
        let pid = |int: &Vector3<f64>| {
            let mut acc = ddr + k.kd.component_mul(&(dr - vel)) + k.kp.component_mul(&e) + k.ki.component_mul(int);
            acc += k_drag.component_mul(vel) / m;
            acc[2] += g;
            acc
        };
        // Above the reference and sinking, only as fast as the thrust left can stop at it: at a low
        // margin the rotors lift a few percent more than the weight, so a sink of 0.4 m/s takes
        // metres to brake (the spin mode's altitude cycled +-0.5 m with a 7 s period). What the
        // vertical command gains from the sink's limit, for an integral int_z:
        let above = -e[2];
        let brake = |int_z: f64| {
            if !(above > 0.0 && vel[2] < dr[2] && acc_max.is_finite() && k.kd[2] > 0.0) {
                return 0.0;
            }
            let hover = (g + k.ki[2] * int_z).max(0.5 * g);
            let v_floor = dr[2] - (2.0 * VERTICAL_BRAKE_SHARE * (acc_max - hover).max(0.0) * above).sqrt();
            k.kd[2] * (v_floor - (dr[2] + k.kp[2] / k.kd[2] * e[2])).max(0.0)
        };
        let mut acc = pid(&self.int_e);
        // Anti-windup: an axis the rotors cannot serve further in the error's direction holds its
        // integral (the vertical beyond the thrust available, at the floor below, or kept to the
        // sink it can brake; the horizontal beyond what the vertical leaves it). Wound up over a
        // sink at a low margin, the altitude integral (Ki_z = 12) overshot the reference by 0.5 m
        // after every climb.
        let (mut reserve, mut braked) = (self.reserve(k, g, acc_max), brake(self.int_e[2]));
        let clipped_h = acc[0].hypot(acc[1]) > horizontal_max(k, acc[2].max(0.1 * g), acc_max, reserve);
        let wound = [
            clipped_h && e[0] * acc[0] > 0.0,
            clipped_h && e[1] * acc[1] > 0.0,
            (acc[2] >= acc_max && e[2] > 0.0) || (acc[2] <= 0.1 * g && e[2] < 0.0) || braked > 0.0,
        ];
        // (held, the integral changes the reserve and the brake)
        if integrate && wound.iter().any(|&w| w) {
            for i in 0..3 {
                if wound[i] {
                    self.int_e[i] = held[i];
                }
            }
            acc = pid(&self.int_e);
            reserve = self.reserve(k, g, acc_max);
            braked = brake(self.int_e[2]);
        }
        acc[2] += braked;
        // Never ask for thrust pointing down; limit the tilt of the thrust vector.
        acc[2] = acc[2].max(0.1 * g);
        let horiz = (acc[0] * acc[0] + acc[1] * acc[1]).sqrt();
        let max_h = horizontal_max(k, acc[2], acc_max, reserve);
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

/// The largest horizontal acceleration for a vertical `acc_z`: the tilt limit, and vertical
/// first: where the rotors cannot give the whole vector (acc_max, the thrust available over m),
/// the horizontal part gets only what the vertical leaves, but never less than the reserve. A
/// tilt the thrust cannot pay for sinks the vehicle: at a thrust margin of 1.09, any tilt beyond
/// 24 degrees.
fn horizontal_max(k: &PositionGains, acc_z: f64, acc_max: f64, reserve: f64) -> f64 {
    (acc_z * k.tilt_max.tan()).min((acc_max * acc_max - acc_z * acc_z).max(0.0).sqrt().max(reserve))
}

impl Default for PositionPid {
    fn default() -> Self {
        Self::new()
    }
}

/// The position stage: eq. (54) and (55) on the reference `refs`, within the thrust the rotors
/// can give as the supervisor handles them, and the set-point filters (phi_d, theta_d and the
/// heading, the four-rotor mode's in that mode: `partial`).
pub fn set_points(
    cfg: &crate::Config,
    d: &crate::Design,
    s: &mut crate::State,
    g: &crate::Gains,
    inp: &crate::Inputs,
    refs: &super::references::References,
    partial: Option<usize>,
) -> Setpoints {
    let (v, ts) = (&cfg.vehicle, cfg.ts);
    let (e, de) = (inp.euler, inp.euler_rates);
    let airborne = inp.pos[2] > 0.01 || refs.r[2] > 0.01;
    let acc_max = s.thrust_available(cfg, g) / v.m;
    let (r, dr) = (&refs.r, &refs.dr);
    // The rotor and parasitic drag the controller is told (Config::aero), fed forward as K4..K6
    // are, against the ground velocity: the airspeed is not measured, so a wind's share is left
    // to the loop's integral (docs/wind.md).
    let ddr = if cfg.aero.is_zero() {
        refs.ddr
    } else {
        refs.ddr - cfg.aero.force(&UnitQuaternion::from_euler_angles(e[0], e[1], e[2]), &inp.vel) / v.m
    };
    let sp = s.pid.step(&g.pos, &inp.pos, &inp.vel, r, dr, &ddr, e[2], v.m, v.g, &v.k_tr, ts, airborne, acc_max);
    let wn = d.lags.filter.map(|f| g.filter_wn * f);
    s.filt[0].step(sp.phi_d, wn[0], ts);
    s.filt[1].step(sp.theta_d, wn[1], ts);
    let psi_ref = match partial {
        Some(_) => super::references::four_rotor_heading(inp.psi_ref, e[2], de[2], s.yaw_given_up),
        None => inp.psi_ref,
    };
    s.filt[2].step(psi_ref, wn[2], ts);
    sp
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
        // Sinking 1 m/s, 2 m off in x, with thrust for 1.5 g: the vertical keeps its demand and
        // the horizontal gets XY_RESERVE of the available acceleration, not the 0.5 rad tilt.
        let g = 9.81;
        let z = Vector3::zeros();
        let vel = Vector3::new(0.0, 0.0, -1.0);
        let r = Vector3::new(2.0, 0.0, 0.0);
        let free = step(&mut PositionPid::new(), &z, &vel, &r, 0.0, f64::INFINITY);
        let acc_max = 1.5 * g;
        let s = step(&mut PositionPid::new(), &z, &vel, &r, 0.0, acc_max);
        assert_eq!(s.acc[2], free.acc[2]);
        assert!(free.acc[2] > acc_max && free.acc[0] > XY_RESERVE * acc_max);
        assert!((s.acc[0] - XY_RESERVE * acc_max).abs() < 1e-12 && s.acc[1] == 0.0, "{:?}", s.acc);
        // At a margin of 1.02 the reserve leaves the vertical 1.014 g: a tilt of 6 degrees, not 17.
        let acc_max = 1.02 * g;
        let s = step(&mut PositionPid::new(), &z, &vel, &r, 0.0, acc_max);
        let keep = g + XY_VERTICAL_SHARE * 0.02 * g;
        assert!((s.acc[0] - (acc_max * acc_max - keep * keep).sqrt()).abs() < 1e-9, "{:?}", s.acc);
        assert!(s.acc[0] < 0.15 * g && s.acc[2] == free.acc[2]);
        // With thrust to spare the limit changes nothing.
        let s = step(&mut PositionPid::new(), &z, &vel, &r, 0.0, 3.0 * g);
        assert_eq!(s.acc, free.acc);
    }

    /// A point mass under the loop's vertical command, clipped to what the rotors give
    /// ([0.1 g, acc_max]), from `z0` at rest to the reference 1 m: the largest error below and
    /// above the reference after it is first reached, over 20 s.
    fn vertical_flight(z0: f64, acc_max: f64, brake: bool) -> (f64, f64) {
        let g = 9.81;
        let mut pid = PositionPid::new();
        let (mut pos, mut vel) = (Vector3::new(0.0, 0.0, z0), Vector3::zeros());
        let r = Vector3::new(0.0, 0.0, 1.0);
        let z = Vector3::zeros();
        let (mut below, mut above, mut reached) = (0.0_f64, 0.0_f64, false);
        for _ in 0..20000 {
            // Without the braking rule: the same loop told of no limit above the reference.
            let limit = if brake || pos[2] < 1.0 { acc_max } else { f64::INFINITY };
            let s = pid.step(&gains(), &pos, &vel, &r, &z, &z, 0.0, 0.65, g, &z, 1e-3, true, limit);
            vel[2] += (s.acc[2].clamp(0.1 * g, acc_max) - g) * 1e-3;
            pos[2] += vel[2] * 1e-3;
            reached |= (pos[2] - 1.0) * (z0 - 1.0) <= 0.0;
            if reached {
                below = below.max(1.0 - pos[2]);
                above = above.max(pos[2] - 1.0);
            }
        }
        (below, above)
    }

    #[test]
    fn at_a_low_margin_the_altitude_neither_winds_up_nor_sinks_faster_than_it_can_brake() {
        let g = 9.81;
        // From 0.5 m below with 2 % of thrust to spare: the integral held while the thrust is
        // short, so the climb does not overshoot by what it wound up.
        let (_, above) = vertical_flight(0.5, 1.02 * g, true);
        assert!(above < 0.05, "overshoot {above} m");
        let mut pid = PositionPid::new();
        let (pos, vel, r, z) = (Vector3::zeros(), Vector3::zeros(), Vector3::new(0.0, 0.0, 0.5), Vector3::zeros());
        for _ in 0..1000 {
            pid.step(&gains(), &pos, &vel, &r, &z, &z, 0.0, 0.65, g, &z, 1e-3, true, 1.02 * g);
        }
        assert_eq!(pid.int_e[2], 0.0, "the integral wound up while the thrust was short");
        // From 0.5 m above: the sink is kept to what 2 % can stop, where the linear loop sinks at
        // up to a metre per second and undershoots by far more.
        let (below, _) = vertical_flight(1.5, 1.02 * g, true);
        let (below_free, _) = vertical_flight(1.5, 1.02 * g, false);
        assert!(below < 0.05 && below_free > 0.2, "undershoot {below} m, {below_free} m without the rule");
        // With thrust to spare the rule changes nothing.
        let mut a = PositionPid::new();
        let mut b = PositionPid::new();
        let (pos, vel, r) = (Vector3::new(0.0, 0.0, 1.5), Vector3::new(0.0, 0.0, -1.0), Vector3::new(0.0, 0.0, 1.0));
        let sa = a.step(&gains(), &pos, &vel, &r, &z, &z, 0.0, 0.65, g, &z, 1e-3, true, 4.0 * g);
        let sb = b.step(&gains(), &pos, &vel, &r, &z, &z, 0.0, 0.65, g, &z, 1e-3, true, f64::INFINITY);
        assert_eq!(sa.acc, sb.acc);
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

    mod stage {
        use super::super::*;
        use crate::control::references::landing;
        use crate::testing;
        use crate::State;

        #[test]
        fn hovering_on_the_reference_asks_for_the_weight_and_no_tilt() {
            let cfg = testing::config();
            let (g, d, inp) = (testing::gains(&cfg), testing::design(), testing::hover());
            let mut s = State::new(&cfg, &g, &inp);
            let refs = landing(&mut None, g.land_rate, &inp, 0.0, false);
            let sp = set_points(&cfg, d, &mut s, &g, &inp, &refs, None);
            let v = &cfg.vehicle;
            assert!((sp.u_t - v.m * v.g).abs() < 1e-12 && sp.phi_d == 0.0 && sp.theta_d == 0.0, "{sp:?}");
            assert_eq!([s.filt[0].x, s.filt[1].x, s.filt[2].x], [0.0; 3]);
            // the four-rotor mode turning fast: the heading reference is the heading
            let turning =
                crate::Inputs { euler: Vector3::new(0.0, 0.0, 1.0), euler_rates: Vector3::new(0.0, 0.0, 2.0), ..inp };
            let mut s = State::new(&cfg, &g, &inp);
            s.filt[2] = crate::control::SecondOrderFilter::new(1.0);
            set_points(&cfg, d, &mut s, &g, &turning, &refs, Some(0));
            assert_eq!(s.filt[2].x, 1.0);
        }
    }
}
