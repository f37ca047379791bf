//! Plausibility of the inputs: what wrong units or wiring look like in the measurements.
//!
//! Each cause is raised once per run (the FMU logs it as a warning and carries on: the standard
//! has no status for a suspicious input). Checked on fresh measurements before any flag (after
//! a failure the spin mode's motion is not the model's):
//! - angles in degrees (or rates in degrees): within a window the change of roll, pitch or yaw
//!   is about 57 times (or a 57th of) the integral of its rate; roll or pitch beyond a full turn;
//!   judged at every measurement, so that it is raised within the first tenth of a radian of
//!   a manoeuvre, before a flag (rates 57 times too large flag a rotor within 0.12 s);
//! - body rates in degrees: within a window p, q integrate to about 57 times (or a 57th of)
//!   the body rates the Euler angles and their rates give (kinematics, exact for a rigid body);
//! - altitude positive down: the vertical velocity changes against what the thrust commanded
//!   gives, over two windows in a row, while the altitude runs away from its reference (the
//!   altitude loop of a z positive down is unstable). Without the runaway, wind fools the test:
//!   the drag of a tilted vehicle in a mean wind pulls it down by up to 8 m/s2 that the thrust
//!   model does not hold, so turbulence alone gives windows against the thrust;
//! - body rates unconnected: p, q, r stay at their start values while the Euler rates move;
//! - a feed-forward its reference does not follow (raised by the reference shaper, which does
//!   not fly it: control::shape).

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use crate::io::Inputs;

/// The causes (bits of Plausibility::raised).
pub const DEGREES: u8 = 1;
pub const Z_DOWN: u8 = 2;
pub const RATES_UNCONNECTED: u8 = 4;
pub const FEED_FORWARD: u8 = 8;
pub const BODY_DEGREES: u8 = 16;
/// The causes that make every reading of the diagnosis meaningless: no rotor is flagged.
pub const MISWIRED: u8 = DEGREES | Z_DOWN | BODY_DEGREES;

/// Length of a check window [s].
pub const WINDOW: f64 = 0.25;
/// The smallest angle change [rad] and velocity change [m/s] a window judges.
const MIN_TURN: f64 = 0.1;
/// The smallest integral of a rate [rad] a window judges: rates in deg/s read a turn 57 times
/// the vehicle's, and the controller's reaction to them flags a rotor within a few hundredths
/// of a radian of rate integral, before the vehicle has turned 2 mrad.
const MIN_RATE_TURN: f64 = 0.03;
const MIN_DV: f64 = 0.3;
/// The altitude error [m] of a runaway (the shaped reference is within centimetres in flight,
/// decimetres in severe turbulence).
const AWAY: f64 = 0.5;
/// An Euler rate above this [rad/s] is motion that body rates must show.
const MOVING: f64 = 0.2;

/// What the checks accumulate (part of the controller state).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Plausibility {
    /// causes found so far (bits)
    pub raised: u8,
    /// the value that raised each cause, by bit index (for the log)
    pub value: [f64; 5],
    /// the feed-forward of FEED_FORWARD: 0..5 for x_ref_dot .. z_ref_dot, x_ref_ddot .. z_ref_ddot
    pub ff_var: u8,
    /// body rates and Euler rates at the first measurement, and whether the body rates have
    /// changed since
    pub rates0: Option<(Vector3<f64>, Vector3<f64>)>,
    pub rates_moved: bool,
    /// the window: its length so far, the Euler angles at its start and their rates' integrals,
    /// the vertical velocity at its start and the integral of the acceleration the thrust gives
    pub t: f64,
    pub angles0: [f64; 3],
    pub rate_int: [f64; 3],
    /// the integrals of p, q and of the p, q the Euler angles and rates give
    pub body_int: [f64; 2],
    pub kin_int: [f64; 2],
    pub vz0: f64,
    pub acc_int: f64,
    /// windows in a row in which the vertical velocity went against the thrust
    pub against: u32,
}

impl Plausibility {
    /// One fresh measurement `inp`, `h` after the last one, with the total thrust `u_t` [N] the
    /// rotors were modelled to give over it, of a vehicle of mass `m`; `body_rates`: whether
    /// p, q, r are inputs the controller reads.
    pub fn measured(&mut self, inp: &Inputs, h: f64, u_t: f64, m: f64, g: f64, body_rates: bool) {
        let e = &inp.euler;
        if e[0].abs() > std::f64::consts::TAU || e[1].abs() > std::f64::consts::TAU {
            self.raise(DEGREES, e[0].abs().max(e[1].abs()));
        }
        let (rates0, euler0) = *self.rates0.get_or_insert((inp.body_rates, inp.euler_rates));
        self.rates_moved |= inp.body_rates != rates0;
        let moving = (inp.euler_rates - euler0).amax();
        if body_rates && !self.rates_moved && moving > MOVING {
            self.raise(RATES_UNCONNECTED, moving);
        }
        if self.t == 0.0 {
            (self.angles0, self.vz0) = ([e[0], e[1], e[2]], inp.vel[2]);
        }
        self.t += h;
        for i in 0..3 {
            self.rate_int[i] += inp.euler_rates[i] * h;
        }
        if body_rates {
            let kin = quad_model::kinematics::body_from_euler_rates(e, &inp.euler_rates);
            for i in 0..2 {
                self.body_int[i] += inp.body_rates[i] * h;
                self.kin_int[i] += kin[i] * h;
            }
        }
        self.acc_int += (u_t * e[0].cos() * e[1].cos() / m - g) * h;
        self.judge_units(e);
        if self.t >= WINDOW {
            self.judge(inp.vel[2], inp.pos[2] - inp.r[2]);
        }
    }

    /// The window so far: each Euler angle against its rate's integral (the heading made
    /// continuous by the measure stage), p and q against the body rates of the Euler angles.
    fn judge_units(&mut self, e: &Vector3<f64>) {
        for i in 0..3 {
            if let Some(ratio) = off_by_degrees(e[i] - self.angles0[i], self.rate_int[i]) {
                self.raise(DEGREES, ratio);
            }
        }
        for i in 0..2 {
            // Both are rate integrals (smooth). p, q a 57th of the Euler angles' body rates: the
            // Euler rates are in degrees (raised above).
            let ratio = self.body_int[i] / self.kin_int[i];
            if self.body_int[i].abs() > MIN_RATE_TURN && ratio > 20.0 {
                self.raise(BODY_DEGREES, ratio);
            }
        }
    }

    /// The end of a window (`dz`: the altitude less its reference).
    fn judge(&mut self, vz: f64, dz: f64) {
        let dv = vz - self.vz0;
        let runaway = dz.abs() > AWAY && dz * vz > 0.0;
        let against = runaway && dv.abs() > MIN_DV && self.acc_int.abs() > MIN_DV && dv * self.acc_int < 0.0;
        self.against = if against { self.against + 1 } else { 0 };
        if self.against >= 2 {
            self.raise(Z_DOWN, vz);
        }
        *self = Plausibility {
            raised: self.raised,
            value: self.value,
            ff_var: self.ff_var,
            against: self.against,
            ..Default::default()
        }
        .keeping(self.rates0, self.rates_moved);
    }

    fn keeping(mut self, rates0: Option<(Vector3<f64>, Vector3<f64>)>, moved: bool) -> Self {
        (self.rates0, self.rates_moved) = (rates0, moved);
        self
    }

    /// The reference shaper found feed-forward `var` (Plausibility::ff_var) at `value` not
    /// followed by its reference.
    pub fn feed_forward(&mut self, var: u8, value: f64) {
        if self.raised & FEED_FORWARD == 0 {
            self.ff_var = var;
        }
        self.raise(FEED_FORWARD, value);
    }

    fn raise(&mut self, cause: u8, value: f64) {
        if self.raised & cause == 0 {
            self.raised |= cause;
            self.value[cause.trailing_zeros() as usize] = value;
        }
    }

    pub fn is_finite(&self) -> bool {
        let r = self.rates0.is_none_or(|(a, b)| a.iter().chain(b.iter()).all(|x| x.is_finite()));
        let v = [self.t, self.vz0, self.acc_int];
        let w = self.angles0.iter().chain(&self.rate_int).chain(&self.body_int).chain(&self.kin_int);
        r && v.iter().chain(w).all(|x| x.is_finite()) && self.ff_var < 6
    }
}

/// The ratio of a turn to the integral of its rate `int` where they disagree by about 57
/// (degrees against radians; 20 and 1/20 leave room for noise): a rate integral of more than
/// MIN_RATE_TURN over a turn 20 times smaller (rates too large), or a turn of more than MIN_TURN
/// over an integral 20 times smaller (angles too large). The rate integral is smooth, an angle
/// change has the noise of two samples: the first needs less.
fn off_by_degrees(turn: f64, int: f64) -> Option<f64> {
    let ratio = turn / int;
    let rates_large = int.abs() > MIN_RATE_TURN && ratio > 0.0 && ratio < 0.05;
    let angles_large = turn.abs() > MIN_TURN && ratio > 20.0;
    (rates_large || angles_large).then_some(ratio)
}

#[cfg(test)]
mod tests {
    use super::*;

    const M: f64 = 0.65;
    const G: f64 = 9.81;

    /// A flight sampled every 1 ms for `secs`: roll = a sin(w t) (rate a w cos), the vertical
    /// velocity `vz(t)`, the body rates the Euler rates unless `unconnected`.
    fn fly(secs: f64, angle_scale: f64, z_sign: f64, unconnected: bool, u_t: f64) -> Plausibility {
        let mut p = Plausibility::default();
        let (a, w, h) = (0.2, 3.0, 1e-3);
        for k in 0..(secs / h) as usize {
            let t = k as f64 * h;
            let mut inp = Inputs::default();
            inp.euler[0] = angle_scale * a * (w * t).sin();
            inp.euler_rates[0] = a * w * (w * t).cos();
            inp.body_rates = if unconnected { Vector3::zeros() } else { inp.euler_rates };
            // the vehicle climbs as the thrust above its weight makes it, away from its reference 0
            inp.vel[2] = z_sign * (u_t / M - G) * t;
            inp.pos[2] = z_sign * (u_t / M - G) * t * t / 2.0;
            p.measured(&inp, h, u_t, M, G, true);
        }
        p
    }

    #[test]
    fn a_consistent_flight_raises_nothing() {
        assert_eq!(fly(3.0, 1.0, 1.0, false, 1.2 * M * G).raised, 0);
        // nor does hovering still with the body rates at zero throughout (nothing moves)
        let mut p = Plausibility::default();
        for _ in 0..3000 {
            p.measured(&Inputs::default(), 1e-3, M * G, M, G, true);
        }
        assert_eq!(p.raised, 0);
    }

    #[test]
    fn angles_in_degrees_are_raised() {
        let p = fly(1.0, 180.0 / std::f64::consts::PI, 1.0, false, M * G);
        assert_eq!(p.raised, DEGREES);
        // (a roll of 0.2 rad reads 11.5 "rad": beyond a turn before the first window's ratio)
        assert!(p.value[0] > std::f64::consts::TAU, "value {}", p.value[0]);
        // a smaller roll: the window's ratio of the angle's change to its rate's integral, 57
        let mut p = Plausibility::default();
        for k in 0..1000 {
            let t = k as f64 * 1e-3;
            let mut inp = Inputs::default();
            inp.euler[0] = 180.0 / std::f64::consts::PI * 0.05 * (3.0 * t).sin();
            inp.euler_rates[0] = 0.05 * 3.0 * (3.0 * t).cos();
            inp.body_rates = inp.euler_rates;
            p.measured(&inp, 1e-3, M * G, M, G, true);
        }
        assert_eq!(p.raised, DEGREES);
        // (raised at the first tenth of a radian, 12 ms in: the integral's rectangle rule lags)
        assert!((p.value[0] - 57.3).abs() < 6.0, "ratio {}", p.value[0]);
    }

    /// A roll manoeuvre of 0.05 rad at 3 rad/s sampled every `h` with the Euler rates scaled
    /// by `euler_scale` and the body rates by `body_scale` (the angles in rad); when the first
    /// cause is raised [s].
    fn scaled_rates(euler_scale: f64, body_scale: f64, yaw_rate: f64, h: f64) -> (Plausibility, Option<f64>) {
        let mut p = Plausibility::default();
        for k in 0..(1.0 / h) as usize {
            let t = k as f64 * h;
            let mut inp =
                Inputs { euler: Vector3::new(0.05 * (3.0 * t).sin(), 0.02, yaw_rate * t), ..Default::default() };
            let de = Vector3::new(0.15 * (3.0 * t).cos(), 0.0, yaw_rate);
            inp.euler_rates = de * euler_scale;
            inp.body_rates = quad_model::kinematics::body_from_euler_rates(&inp.euler, &de) * body_scale;
            p.measured(&inp, h, M * G, M, G, true);
            if p.raised != 0 {
                return (p, Some(t));
            }
        }
        (p, None)
    }

    #[test]
    fn a_heading_in_degrees_is_raised_at_its_first_turn() {
        // a yaw turn at 0.5 rad/s with psi in degrees, its rate in rad/s
        let mut p = Plausibility::default();
        let mut raised = None;
        for k in 0..250 {
            let t = k as f64 * 1e-3;
            let mut inp = Inputs::default();
            inp.euler[2] = (0.5 * t).to_degrees();
            inp.euler_rates[2] = 0.5;
            inp.body_rates[2] = 0.5;
            p.measured(&inp, 1e-3, M * G, M, G, true);
            if p.raised != 0 && raised.is_none() {
                raised = Some(t);
            }
        }
        assert_eq!(p.raised, DEGREES);
        assert!(raised.unwrap() < 0.01 && p.value[0] > 20.0, "{raised:?} {}", p.value[0]);
    }

    #[test]
    fn noisy_hover_raises_nothing() {
        // Three times the catalogue's sensor noise (2e-4 rad, 2e-3 rad/s, as the campaigns'
        // largest) on a slow sway of 5 mrad while turning at 0.3 rad/s, for a minute at each
        // step: no window reads units.
        let mut seed = 0x9e37_79b9_7f4a_7c15_u64;
        let mut gauss = |sigma: f64| {
            // (the sum of 12 uniforms less 6: unit variance)
            let mut sum = -6.0;
            for _ in 0..12 {
                seed ^= seed << 13;
                seed ^= seed >> 7;
                seed ^= seed << 17;
                sum += (seed >> 11) as f64 / (1u64 << 53) as f64;
            }
            sigma * sum
        };
        for h in [1e-3, 1e-2] {
            let mut p = Plausibility::default();
            for k in 0..(60.0 / h) as usize {
                let t = k as f64 * h;
                let mut inp = Inputs::default();
                let (a, w) = (0.005, std::f64::consts::PI);
                let (e, de) = (
                    Vector3::new(a * (w * t).sin(), a * (w * t).cos(), 0.3 * t),
                    Vector3::new(a * w * (w * t).cos(), -a * w * (w * t).sin(), 0.3),
                );
                inp.euler = e.map(|x| x + gauss(6e-4));
                inp.euler_rates = de.map(|x| x + gauss(6e-3));
                inp.body_rates = quad_model::kinematics::body_from_euler_rates(&e, &de).map(|x| x + gauss(6e-3));
                p.measured(&inp, h, M * G, M, G, true);
            }
            assert_eq!(p.raised, 0, "h = {h}: {:?}", p.value);
        }
    }

    #[test]
    fn a_slow_pitch_with_its_rate_in_degrees_is_raised_within_a_few_milliradians() {
        // As flown with phi_dot .. psi_dot in deg/s: the attitude law's rate feedback, 57 times
        // too strong, lets pitch creep (1.4 mrad in 0.12 s) while its rate reads 0.02 "rad/s";
        // eq. (5) flagged a rotor at 0.123 s
        let mut p = Plausibility::default();
        let d = 180.0 / std::f64::consts::PI;
        let mut raised = None;
        for k in 0..125 {
            let t = k as f64 * 1e-3;
            let mut inp = Inputs::default();
            inp.euler[1] = 0.09 * t * t;
            inp.euler_rates[1] = d * 0.18 * t;
            inp.body_rates[1] = 0.18 * t;
            p.measured(&inp, 1e-3, M * G, M, G, true);
            if p.raised != 0 && raised.is_none() {
                raised = Some(t);
            }
        }
        assert_eq!(p.raised, DEGREES);
        assert!(raised.unwrap() < 0.1, "raised at {raised:?}");
    }

    #[test]
    fn rates_in_degrees_are_raised_early_in_a_manoeuvre() {
        let d = 180.0 / std::f64::consts::PI;
        for h in [1e-3, 2e-2] {
            // Euler rates (and body rates) in deg/s: within 40 ms, before a flag could come
            let (p, at) = scaled_rates(d, d, 0.0, h);
            assert_eq!(p.raised, DEGREES, "h = {h}");
            assert!(at.unwrap() <= 0.04 + h, "h = {h}: raised at {at:?}");
            // only p, q, r in deg/s
            let (p, at) = scaled_rates(1.0, d, 0.0, h);
            assert_eq!(p.raised, BODY_DEGREES, "h = {h}");
            assert!(at.unwrap() <= 0.04 + h && (p.value[4] - d).abs() < 6.0, "h = {h}: {at:?} {}", p.value[4]);
            // consistent, also while yawing at 2 rad/s tilted: nothing
            assert_eq!(scaled_rates(1.0, 1.0, 2.0, h).1, None, "h = {h}");
        }
    }

    #[test]
    fn an_altitude_positive_down_is_raised() {
        let p = fly(1.5, 1.0, -1.0, false, 1.3 * M * G);
        assert_eq!(p.raised, Z_DOWN);
    }

    #[test]
    fn a_climb_slowing_to_its_reference_against_a_drag_the_thrust_model_lacks_raises_nothing() {
        // A take-off into a mean wind (case cruise_0ms_light): the tilted vehicle's drag pulls
        // it down by 3 m/s2 more than the thrust model says, so its climb at 1.2 m/s slows by
        // 0.4 m/s a window while the thrust says it speeds up by 0.7; it nears its reference.
        let mut p = Plausibility::default();
        let (h, slow) = (1e-3, 0.75);
        for k in 0..1000 {
            let t = k as f64 * h;
            let mut inp = Inputs::default();
            let tt = t.min(slow);
            inp.vel[2] = 1.2 * (1.0 - tt / slow);
            inp.pos[2] = 1.2 * (tt - tt * tt / (2.0 * slow));
            inp.r[2] = 1.2 * slow / 2.0;
            p.measured(&inp, h, 1.3 * M * G, M, G, true);
        }
        assert_eq!(p.raised, 0);
    }

    #[test]
    fn body_rates_left_at_their_start_values_are_raised() {
        let p = fly(1.0, 1.0, 1.0, true, M * G);
        assert_eq!(p.raised, RATES_UNCONNECTED);
        assert!(p.value[2] > MOVING);
    }
}
