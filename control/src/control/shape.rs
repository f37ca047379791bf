//! The reference shaper: what a user types is flown as a motion the vehicle can follow.
//!
//! A reference input that jumps (a raw step of x_ref, a new heading, a reference already away
//! from the vehicle at the start) asks the position law for the whole error at once: a 1 m step
//! asks for the full tilt in one tick, the attitude law saturates the rotors, and the observer
//! reads the transient as a lost rotor. As flight stacks do with their set-points (PX4 smooths
//! and limits its position set-points to what the vehicle can fly), the shaper keeps the
//! reference the controller flies continuous: a jump is taken into an offset, shaped reference
//! = input + offset, and the offset returns to zero with a bounded speed, acceleration and jerk
//! along a braking curve (no overshoot). Its speed and acceleration are fed forward.
//!
//! Only jumps are shaped: the change of an input between two fresh measurements beyond what its
//! feed-forward velocity explains over that time, if larger than `jump` or than the axis's rate
//! limit moves over that time. A jump of the velocity feed-forward is taken into the offset's
//! velocity; a step of the acceleration feed-forward (the end of a smoothstep take-off) into a
//! part not flown yet that returns within the jerk limit without moving the reference's path.
//! A reference with consistent feed-forward (the catalogue's circles and lines) or that moves
//! within the limits passes unchanged, bit for bit; a ramp without feed-forward faster than the
//! limits is followed at the limits (a sequence of small jumps).
//!
//! A feed-forward is the reference's own derivative. One that its reference does not follow
//! (a velocity typed while the position stays, an acceleration while the velocity stays) would
//! otherwise be taken, measurement after measurement, as a jump of the reference, and the
//! shaped reference would run away at the feed-forward less the speed limit (x_ref_dot = 50 m/s
//! with x_ref held flew 800 m in 30 s). Where the feed-forward claims motion beyond the limits
//! while its reference stays exactly where it was, alike, for FF_HOLD (longer than a trajectory
//! generator holds its outputs between its own samples; a step shows once), that feed-forward
//! is not flown ([`Unfollowed`]): the vehicle comes back and holds the position. A reference
//! that moves is left to the offset as before (a raw ramp against a line is a manoeuvre: the
//! campaigns fly those).

use std::f64::consts::PI;

use nalgebra::{SVector, Vector2, Vector3};
use serde::{Deserialize, Serialize};

use crate::io::Inputs;

/// Limits of the shaped motion (tunable; docs/equations.md, "Reference shaping").
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ShapeLimits {
    /// horizontal speed, acceleration and jerk of the offset's return [m/s, m/s2, m/s3]
    pub speed: f64,
    pub accel: f64,
    pub jerk: f64,
    /// vertical speed up and down [m/s] (acceleration and jerk: those of the horizontal)
    pub climb: f64,
    pub sink: f64,
    /// yaw rate [rad/s] (acceleration: accel / 1 m, jerk: jerk / 1 m)
    pub yaw_rate: f64,
    /// smallest change of an input between two measurements beyond its feed-forward that is
    /// always shaped [m, rad] (a smaller one is shaped if faster than the rate limits)
    pub jump: f64,
}

/// Gain of the final approach (a first-order return of time constant 1 / KP) and of the
/// velocity loop that follows the braking curve [1/s].
const KP: f64 = 1.5;
const KV: f64 = 8.0;
/// The braking curve uses this share of the acceleration limit (the rest for the jerk limit's
/// delay in reaching it).
const BRAKE_SHARE: f64 = 0.6;
/// The smallest jump of the velocity feed-forward between two measurements that is always
/// shaped [m/s] (a smaller one is shaped if faster than the acceleration limit).
const VEL_JUMP: f64 = 0.02;
/// The smallest jump of the acceleration flown between two measurements that is always shaped
/// [m/s2] (a smaller one is shaped if faster than the jerk limit).
const ACC_JUMP: f64 = 0.1;
/// A measured position [m] or heading [rad] that moves more than this between two measurements
/// is not a flight but a measurement connected late (Shaper::shape).
const REANCHOR: f64 = 0.5;
/// Below these the offset is zero (and the input passes unchanged again).
const REST: [f64; 3] = [1e-4, 1e-3, 1e-2];

/// One group of axes shaped together (the horizontal as a vector: a diagonal step keeps the
/// limits of a straight one).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Offset<const N: usize> {
    pub off: SVector<f64, N>,
    pub vel: SVector<f64, N>,
    pub acc: SVector<f64, N>,
}

impl<const N: usize> Default for Offset<N> {
    fn default() -> Self {
        let zero = SVector::<f64, N>::zeros();
        Offset { off: zero, vel: zero, acc: zero }
    }
}

impl<const N: usize> Offset<N> {
    fn at_rest(&self) -> bool {
        *self == Self::default()
    }

    /// One tick of length `ts` towards zero offset with speed `v_max(direction)`, acceleration
    /// `a_max` and jerk `j_max`.
    fn step(&mut self, v_max: impl Fn(&SVector<f64, N>) -> f64, a_max: f64, j_max: f64, ts: f64) {
        if self.at_rest() {
            return;
        }
        let d = self.off.norm();
        let v_des = if d > 0.0 {
            let dir = -self.off / d;
            dir * v_max(&dir).min((2.0 * BRAKE_SHARE * a_max * d).sqrt()).min(KP * d)
        } else {
            SVector::<f64, N>::zeros()
        };
        let a_des = clamp_norm((v_des - self.vel) * KV, a_max);
        self.acc += clamp_norm(a_des - self.acc, j_max * ts);
        self.vel += self.acc * ts;
        self.off += self.vel * ts;
        if self.off.norm() < REST[0] && self.vel.norm() < REST[1] && self.acc.norm() < REST[2] {
            *self = Offset::default();
        }
    }

    fn is_finite(&self) -> bool {
        self.off.iter().chain(self.vel.iter()).chain(self.acc.iter()).all(|x| x.is_finite())
    }
}

fn clamp_norm<const N: usize>(v: SVector<f64, N>, max: f64) -> SVector<f64, N> {
    let n = v.norm();
    if n > max {
        v * (max / n)
    } else {
        v
    }
}

/// The accelerations the rotors can give the vehicle, per axis (x, y, z) [m/s2]: at most the
/// four rotors' F_max over the mass along any axis, and vertically from free fall (no thrust) to
/// that less g. An acceleration feed-forward beyond them cannot be flown, and is flown at them:
/// integrated into the shaped velocity at 10 g for FF_HOLD, a `z_ref_ddot = 100` typed alone left
/// a shaped climb at 25 m/s that braked over 160 m; at the bound the vehicle's own reach is the
/// most it climbs (docs/equations.md, "Reference shaping").
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Reach {
    pub lo: Vector3<f64>,
    pub hi: Vector3<f64>,
}

impl Reach {
    /// Without thrust limits (the paper's idealisation) nothing is out of reach.
    pub const UNBOUNDED: Reach = Reach {
        lo: Vector3::new(f64::NEG_INFINITY, f64::NEG_INFINITY, f64::NEG_INFINITY),
        hi: Vector3::new(f64::INFINITY, f64::INFINITY, f64::INFINITY),
    };

    /// Four rotors of `f_max` each on a vehicle of mass `m` in gravity `g`.
    pub fn of(f_max: f64, m: f64, g: f64) -> Reach {
        let a = 4.0 * f_max / m;
        Reach { lo: Vector3::new(-a, -a, -g), hi: Vector3::new(a, a, a - g) }
    }

    fn clamp(&self, ddr: &Vector3<f64>) -> Vector3<f64> {
        // (a NaN passes as it came: the FMU refuses it before the shaper)
        Vector3::from_fn(|i, _| if ddr[i] < self.lo[i] { self.lo[i] } else { ddr[i].min(self.hi[i]) })
    }
}

/// Feed-forward its reference does not follow, per axis (x, y, z).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Unfollowed {
    /// the velocity and acceleration feed-forward not flown [m/s, m/s2]
    pub vel: Vector3<f64>,
    pub acc: Vector3<f64>,
    /// the mismatch of the last fresh measurement [m/s, m/s2], if it was beyond the limits with
    /// the reference held, and how long it has been so, alike [s]
    pub vel_miss: [Option<f64>; 3],
    pub acc_miss: [Option<f64>; 3],
    pub vel_held: [f64; 3],
    pub acc_held: [f64; 3],
    /// the first feed-forward of the run found unfollowed: (0..5 for x_ref_dot .. z_ref_dot,
    /// x_ref_ddot .. z_ref_ddot; its value)
    pub first: Option<(u8, f64)>,
}

impl Unfollowed {
    fn is_zero(&self) -> bool {
        self.vel == Vector3::zeros() && self.acc == Vector3::zeros()
    }

    fn is_finite(&self) -> bool {
        let misses = self.vel_miss.iter().chain(self.acc_miss.iter()).flatten();
        let held = self.vel_held.iter().chain(self.acc_held.iter());
        self.vel.iter().chain(self.acc.iter()).chain(misses).chain(held).all(|x| x.is_finite())
            && self.first.is_none_or(|(v, x)| v < 6 && x.is_finite())
    }
}

/// How long a reference must stay exactly where it is while its feed-forward claims motion
/// before the feed-forward is not flown [s]: longer than a trajectory generator holds its
/// outputs between its own samples (at 4 Hz and faster), whose feed-forward is right.
pub const FF_HOLD: f64 = 0.25;

/// Whether a mismatch `miss` between a feed-forward and its reference, `beyond` the limits with
/// the reference `held` (it did not move at all over the `h` since the last measurement), has
/// stood alike (same sign, within half its size) for FF_HOLD: a feed-forward its reference does
/// not follow, not a step of the reference (which shows once) nor a reference held between a
/// generator's samples. `last` and `time` carry the mismatch and its duration.
fn persists(last: &mut Option<f64>, time: &mut f64, miss: f64, beyond: bool, held: bool, h: f64) -> bool {
    let counts = beyond && held;
    let alike = last.is_some_and(|m| m * miss > 0.0 && (m - miss).abs() <= 0.5 * m.abs().max(miss.abs()));
    *time = match (counts, alike) {
        (true, true) => *time + h,
        (true, false) => h,
        (false, _) => 0.0,
    };
    *last = counts.then_some(miss);
    counts && *time >= FF_HOLD
}

/// The shaper's state (part of the controller state).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Shaper {
    pub xy: Offset<2>,
    pub z: Offset<1>,
    pub psi: Offset<1>,
    /// whole turns (a multiple of 2 pi) added to the heading input: psi_ref is a heading, and a
    /// jump of it is flown the short way (PX4 and ArduPilot wrap the yaw error alike), so a
    /// heading that a generator wraps at +-pi is not a full turn and psi_ref = 3 pi / 2 from 0
    /// turns by -pi / 2; the shaped psi_ref is psi_ref + turns + psi.off
    pub turns: f64,
    /// the inputs of the last fresh measurement: (x, y, z, psi) and the velocity and
    /// acceleration feed-forward (x, y, z)
    pub last: Option<([f64; 4], Vector3<f64>, Vector3<f64>)>,
    /// ticks since that measurement
    pub since: u32,
    /// the position and heading measured then
    pub here: [f64; 4],
    /// feed-forward its reference does not follow (not flown)
    pub ff: Unfollowed,
    /// the part of the steps of the acceleration flown not flown yet (x, y, z) [m/s2]: it
    /// returns to zero within the jerk limit and, unlike the offset, is not integrated into the
    /// shaped velocity and position, so the reference stays on the path typed (integrated, a
    /// circle that starts at 8.8 m/s2 left its path by metres while the offset spent the step)
    pub acc: Vector3<f64>,
    /// the jerk of the acceleration flown between the last two measurements [m/s3]: a
    /// manoeuvre's acceleration is expected to go on changing so
    pub jerk: Vector3<f64>,
    /// a change of the acceleration flown taken into `acc` at the last measurement, to be told
    /// by this one from the start of a manoeuvre: a manoeuvre goes on changing so, and its
    /// change is then given back; a step does not, and stays taken [m/s2]
    pub pending: Vector3<f64>,
}

impl Shaper {
    /// The inputs with the shaped references, after a tick of length `ts` (`fresh`: the inputs
    /// are a new measurement; between two the master holds them). `reach`: the accelerations an
    /// acceleration feed-forward is flown within.
    pub fn shape(&mut self, lim: &ShapeLimits, reach: &Reach, typed: &Inputs, fresh: bool, ts: f64) -> Inputs {
        let ddr = reach.clamp(&typed.ddr);
        let within = Inputs { ddr, ..*typed };
        let inp = if ddr == typed.ddr { typed } else { &within };
        self.since = self.since.saturating_add(1);
        if fresh {
            let raw = [inp.r[0], inp.r[1], inp.r[2], inp.psi_ref];
            let here = [inp.pos[0], inp.pos[1], inp.pos[2], inp.euler[2]];
            // A measurement that jumps (a master that connects the plant's outputs only after
            // the controller's initialization: tick 0 saw the start values) anchors the shaped
            // reference again, as at the first tick.
            let jumped = (0..4).any(|i| (here[i] - self.here[i]).abs() > REANCHOR);
            if jumped && self.last.is_some() {
                (self.xy, self.z, self.psi, self.turns, self.last) = Default::default();
                (self.acc, self.jerk, self.pending) = Default::default();
            }
            self.here = here;
            match self.last {
                // The first tick: a reference away from the vehicle is a jump from where it is.
                None => {
                    self.take(|i| if (raw[i] - here[i]).abs() > lim.jump { raw[i] - here[i] } else { 0.0 });
                }
                Some((prev, prev_dr, prev_ddr)) => {
                    let h = self.since as f64 * ts;
                    self.measured(lim, inp, &typed.ddr, (raw, prev), (prev_dr, prev_ddr), h);
                }
            }
            (self.last, self.since) = (Some((raw, inp.dr, inp.ddr)), 0);
        }
        let (a, j) = (lim.accel, lim.jerk);
        self.xy.step(|_| lim.speed, a, j, ts);
        self.z.step(|dir| if dir[0] > 0.0 { lim.climb } else { lim.sink }, a, j, ts);
        self.psi.step(|_| lim.yaw_rate, a, j, ts);
        if self.acc != Vector3::zeros() {
            let xy = Vector2::new(self.acc[0], self.acc[1]);
            let xy = xy - clamp_norm(xy, j * ts);
            self.acc = Vector3::new(xy[0], xy[1], self.acc[2] - self.acc[2].clamp(-j * ts, j * ts));
        }
        let offsets_at_rest = self.xy.at_rest() && self.z.at_rest() && self.psi.at_rest();
        if offsets_at_rest && self.turns == 0.0 && self.ff.is_zero() && self.acc == Vector3::zeros() {
            return *inp;
        }
        let (xy, z, ff) = (&self.xy, &self.z, &self.ff);
        let v3 = |h: &Vector2<f64>, v: f64| Vector3::new(h[0], h[1], v);
        let ddr = (inp.ddr - ff.acc) + v3(&xy.acc, z.acc[0]);
        Inputs {
            r: inp.r + v3(&xy.off, z.off[0]),
            dr: (inp.dr - ff.vel) + v3(&xy.vel, z.vel[0]),
            ddr: if self.acc == Vector3::zeros() { ddr } else { ddr + self.acc },
            psi_ref: if self.turns == 0.0 {
                inp.psi_ref + self.psi.off[0]
            } else {
                (inp.psi_ref + self.turns) + self.psi.off[0]
            },
            ..*inp
        }
    }

    /// A fresh measurement `h` after the last: the jumps of the references `raw` since `prev`
    /// (and of the velocity feed-forward since `prev_dr`, `prev_ddr`) taken into the offset, or,
    /// where they repeat as a feed-forward its reference does not follow, that feed-forward cut.
    fn measured(
        &mut self,
        lim: &ShapeLimits,
        inp: &Inputs,
        typed_ddr: &Vector3<f64>,
        (raw, prev): ([f64; 4], [f64; 4]),
        (prev_dr, prev_ddr): (Vector3<f64>, Vector3<f64>),
        h: f64,
    ) {
        let before = self.ff;
        // (a ramp with no feed-forward faster than the limits is shaped too)
        let rate = [lim.speed, lim.speed, lim.climb.max(lim.sink), lim.yaw_rate];
        let mut jumps = [0.0; 4];
        for i in 0..4 {
            let d = raw[i] - prev[i];
            let ff = if i < 3 { 0.5 * (inp.dr[i] + prev_dr[i]) * h } else { 0.0 };
            let j = d - ff;
            let beyond = j.abs() > lim.jump || j.abs() > rate[i] * h;
            let f = &mut self.ff;
            if i < 3 && persists(&mut f.vel_miss[i], &mut f.vel_held[i], -j / h, beyond, d == 0.0, h) {
                f.vel[i] = inp.dr[i];
                f.first.get_or_insert((i as u8, inp.dr[i]));
            } else {
                if i < 3 {
                    f.vel[i] = 0.0;
                }
                jumps[i] = if beyond { j } else { 0.0 };
            }
        }
        self.take(|i| jumps[i]);
        // A jump of the velocity flown (a circle that starts at its speed, a feed-forward cut
        // or flown again) is a step of the acceleration asked: taken into the offset's
        // velocity, so the shaped velocity is continuous.
        let moved = lim.accel * h;
        let mut dv = [0.0; 3];
        for i in 0..3 {
            let dvr = inp.dr[i] - prev_dr[i];
            let j = dvr - 0.5 * (inp.ddr[i] + prev_ddr[i]) * h;
            let beyond = j.abs() > VEL_JUMP || j.abs() > moved;
            let f = &mut self.ff;
            f.acc[i] = if f.vel[i] != 0.0 {
                // (the velocity not flown, nor is its derivative)
                (f.acc_miss[i], f.acc_held[i]) = (None, 0.0);
                inp.ddr[i]
            } else if persists(&mut f.acc_miss[i], &mut f.acc_held[i], -j / h, beyond, dvr == 0.0, h) {
                f.first.get_or_insert((3 + i as u8, typed_ddr[i]));
                inp.ddr[i]
            } else {
                0.0
            };
            let (cut, was) = (&self.ff, &before);
            let j = (inp.dr[i] - cut.vel[i])
                - (prev_dr[i] - was.vel[i])
                - 0.5 * ((inp.ddr[i] - cut.acc[i]) + (prev_ddr[i] - was.acc[i])) * h;
            dv[i] = if j.abs() > VEL_JUMP || j.abs() > moved { j } else { 0.0 };
        }
        self.take_velocity(|i| dv[i]);
        self.take_acceleration_steps(lim, inp, &before, prev_ddr, h);
    }

    /// A step of the acceleration flown (the end of a smoothstep take-off: -1.9 m/s2 to 0 at
    /// once over 5 m in 4 s) is a step of the attitude set-point where the vehicle is tilted
    /// against a wind, and a step of every rotor's command: taken into `acc`, so the
    /// acceleration flown moves within the jerk limit (a feed-forward cut or flown again
    /// included). A change beyond what the last jerk explains is taken at once and told at the
    /// next measurement: not continued, it was a step; continued, it was a manoeuvre's
    /// (a circle's acceleration changes at any jerk), which is given back and flown as typed.
    fn take_acceleration_steps(
        &mut self,
        lim: &ShapeLimits,
        inp: &Inputs,
        before: &Unfollowed,
        prev_ddr: Vector3<f64>,
        h: f64,
    ) {
        for i in 0..3 {
            let da = (inp.ddr[i] - self.ff.acc[i]) - (prev_ddr[i] - before.acc[i]);
            let j = da - self.jerk[i] * h;
            let beyond = j.abs() > ACC_JUMP || j.abs() > lim.jerk * h;
            let acc = &mut self.acc[i];
            if self.pending[i] != 0.0 {
                if !beyond {
                    // (what is left of it: `acc` has returned towards zero since)
                    let c = -self.pending[i];
                    *acc -= if c < 0.0 { acc.clamp(c, 0.0) } else { acc.clamp(0.0, c) };
                }
                self.pending[i] = 0.0;
            } else if beyond {
                *acc -= j;
                self.pending[i] = j;
            }
            self.jerk[i] = da / h;
        }
    }

    /// Takes each jump `jump(i)` of (x, y, z, psi) into the offset (0: none), so that the shaped
    /// reference does not move.
    fn take(&mut self, jump: impl Fn(usize) -> f64) {
        for i in 0..4 {
            let j = jump(i);
            if j != 0.0 {
                match i {
                    0 | 1 => self.xy.off[i] -= j,
                    2 => self.z.off[0] -= j,
                    _ => self.take_heading(j),
                }
            }
        }
    }

    /// Takes a jump `j` of the heading input into the offset, less the whole turns that bring
    /// the turn still to fly (-offset) within [-pi, pi] (the nearest equivalent heading); a turn
    /// within them is taken as it is, bit for bit.
    fn take_heading(&mut self, j: f64) {
        let to_fly = j - self.psi.off[0];
        if to_fly.abs() <= PI {
            self.psi.off[0] -= j;
            return;
        }
        let k = super::whole_turns(to_fly);
        self.turns -= k;
        self.psi.off[0] -= j - k;
    }

    /// Takes each jump `dv(i)` of the velocity flown (x, y, z) into the offset's velocity (0:
    /// none).
    fn take_velocity(&mut self, dv: impl Fn(usize) -> f64) {
        for i in 0..3 {
            let j = dv(i);
            if j != 0.0 {
                match i {
                    0 | 1 => self.xy.vel[i] -= j,
                    _ => self.z.vel[0] -= j,
                }
            }
        }
    }

    pub fn is_finite(&self) -> bool {
        let last =
            self.last.is_none_or(|(r, dr, ddr)| r.iter().chain(dr.iter()).chain(ddr.iter()).all(|x| x.is_finite()));
        self.xy.is_finite()
            && self.z.is_finite()
            && self.psi.is_finite()
            && self.turns.is_finite()
            && last
            && self.ff.is_finite()
            && self.acc.iter().chain(self.jerk.iter()).chain(self.pending.iter()).all(|x| x.is_finite())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    pub fn limits() -> ShapeLimits {
        ShapeLimits { speed: 2.0, accel: 2.0, jerk: 8.0, climb: 1.0, sink: 0.5, yaw_rate: 1.0, jump: 0.05 }
    }

    fn hover(x_ref: f64) -> Inputs {
        let mut inp = Inputs { r: Vector3::new(x_ref, 0.0, 1.0), ..Default::default() };
        inp.pos[2] = 1.0;
        inp
    }

    #[test]
    fn a_reference_with_its_feed_forward_passes_unchanged() {
        let (lim, ts) = (limits(), 1e-3);
        let mut sh = Shaper::default();
        for k in 0..5000 {
            let t = k as f64 * ts;
            let w = 2.0 * std::f64::consts::PI / 5.0;
            let mut inp = hover(0.0);
            inp.r = Vector3::new((w * t).sin(), 1.0 - (w * t).cos(), 1.0 + 0.04 * (t / ts).floor() * ts);
            inp.dr = Vector3::new(w * (w * t).cos(), w * (w * t).sin(), 0.04);
            inp.ddr = Vector3::new(-w * w * (w * t).sin(), w * w * (w * t).cos(), 0.0);
            inp.pos = inp.r;
            // (the paper's vehicle at 2.5 x hover: the circle's 1.6 m/s2 is well within reach)
            assert_eq!(sh.shape(&lim, &Reach::of(3.98, 0.65, 9.81), &inp, true, ts), inp, "t = {t}");
        }
    }

    #[test]
    fn a_line_sampled_every_20_ticks_passes_unchanged() {
        let (lim, ts) = (limits(), 1e-3);
        let mut sh = Shaper::default();
        let mut inp = hover(0.0);
        for k in 0..4000 {
            if k % 20 == 0 {
                inp.r[0] = 3.0 * k as f64 * ts;
                inp.dr[0] = 3.0;
                inp.pos = inp.r;
            }
            assert_eq!(sh.shape(&lim, &Reach::UNBOUNDED, &inp, k % 20 == 0, ts), inp, "tick {k}");
        }
    }

    #[test]
    fn a_step_is_flown_within_the_limits_without_overshoot() {
        let (lim, ts) = (limits(), 1e-3);
        let mut sh = Shaper::default();
        sh.shape(&lim, &Reach::UNBOUNDED, &hover(0.0), true, ts);
        let (mut prev_a, mut peak_v, mut peak_a, mut last_x) = (0.0_f64, 0.0_f64, 0.0_f64, 0.0);
        let mut done = None;
        for k in 1..6000 {
            let s = sh.shape(&lim, &Reach::UNBOUNDED, &hover(1.0), true, ts);
            // continuous: never more than the speed limit times a tick
            assert!((s.r[0] - last_x).abs() <= lim.speed * ts + 1e-9, "tick {k}: {} -> {}", last_x, s.r[0]);
            assert!(s.r[0] <= 1.0 + 1e-6, "overshoot at tick {k}: {}", s.r[0]);
            assert!((s.ddr[0] - prev_a).abs() <= lim.jerk * ts + 1e-9);
            (peak_v, peak_a) = (peak_v.max(s.dr[0].abs()), peak_a.max(s.ddr[0].abs()));
            (prev_a, last_x) = (s.ddr[0], s.r[0]);
            if done.is_none() && s == hover(1.0) {
                done = Some(k);
            }
        }
        assert!(peak_v <= lim.speed + 1e-9 && peak_v > 0.8 * lim.speed.min(1.2), "peak speed {peak_v}");
        assert!(peak_a <= lim.accel + 1e-9, "peak acceleration {peak_a}");
        // the input passes unchanged again once the offset is spent (within 4 s for 1 m)
        let k = done.expect("the offset returned to zero");
        assert!(k < 4000, "at rest after {k} ticks");
        assert_eq!(sh.xy, Offset::default());
    }

    #[test]
    fn a_reference_away_from_the_vehicle_at_the_start_starts_from_the_vehicle() {
        let (lim, ts) = (limits(), 1e-3);
        let mut sh = Shaper::default();
        let mut inp = hover(1.0);
        inp.psi_ref = 1.5;
        let s = sh.shape(&lim, &Reach::UNBOUNDED, &inp, true, ts);
        assert!(s.r[0].abs() < 1e-6 && s.psi_ref.abs() < 1e-6, "{} {}", s.r[0], s.psi_ref);
        // a small error is the position law's, not the shaper's
        let mut sh = Shaper::default();
        assert_eq!(sh.shape(&lim, &Reach::UNBOUNDED, &hover(0.03), true, ts), hover(0.03));
    }

    #[test]
    fn a_heading_is_turned_to_the_short_way() {
        // psi_ref = 3 pi / 2 typed at 1 s with the vehicle at 0 is a turn of -pi / 2
        let (lim, ts) = (limits(), 1e-3);
        let mut sh = Shaper::default();
        let mut last = 0.0;
        for k in 0..8000 {
            let mut inp = hover(0.0);
            inp.psi_ref = if k < 1000 { 0.0 } else { 1.5 * PI };
            let s = sh.shape(&lim, &Reach::UNBOUNDED, &inp, true, ts);
            assert!((s.psi_ref - last).abs() <= lim.yaw_rate * ts + 1e-9, "tick {k}: {last} -> {}", s.psi_ref);
            assert!((-0.5 * PI - 1e-6..=0.0).contains(&s.psi_ref), "tick {k}: {}", s.psi_ref);
            last = s.psi_ref;
        }
        assert!((last + 0.5 * PI).abs() < 1e-3 && sh.turns == -2.0 * PI, "{last} {}", sh.turns);
        // A heading that its generator wraps into (-pi, pi], turning through pi at 0.5 rad/s
        // (within the limits), is flown as the continuous turn it is.
        let mut sh = Shaper::default();
        for k in 0..4000 {
            let a = 2.5 + 0.5 * k as f64 * ts;
            let mut inp = hover(0.0);
            (inp.psi_ref, inp.euler[2]) = (crate::control::wrap_pi(a), a);
            let s = sh.shape(&lim, &Reach::UNBOUNDED, &inp, true, ts);
            assert!((s.psi_ref - a).abs() < 1e-3, "tick {k}: {} for {a}", s.psi_ref);
        }
        assert_eq!(sh.turns, 2.0 * PI);
    }

    #[test]
    fn a_ramp_faster_than_the_limits_is_flown_at_them_a_slower_one_passes() {
        // psi_ref ramps to 2 rad at 4 rad/s (shaped: at most 1 rad/s) or at 0.8 rad/s (raw)
        let (lim, ts) = (limits(), 1e-3);
        for (rate, shaped) in [(4.0, true), (0.8, false)] {
            let mut sh = Shaper::default();
            let (mut last, mut differ) = (hover(0.0), 0);
            for k in 0..6000 {
                let mut inp = hover(0.0);
                inp.psi_ref = (rate * k as f64 * ts).min(2.0);
                last = sh.shape(&lim, &Reach::UNBOUNDED, &inp, true, ts);
                differ += usize::from(last != inp);
                assert!(sh.psi.vel[0] <= lim.yaw_rate + 1e-9, "rate {}", sh.psi.vel[0]);
            }
            // shaped, it lags the ramp for the 1.5 s the ramp takes beyond 0.5 s and the tail
            assert_eq!(differ > 1500, shaped, "rate {rate}: {differ} ticks shaped");
            assert!((last.psi_ref - 2.0).abs() < 1e-3, "{}", last.psi_ref);
        }
    }

    #[test]
    fn a_jump_of_the_velocity_feed_forward_is_flown_within_the_acceleration_limit() {
        // a circle of 0.5 m radius and 20 s period started at its speed (0.157 m/s at once)
        let (lim, ts) = (limits(), 1e-3);
        let mut sh = Shaper::default();
        let w = 2.0 * std::f64::consts::PI / 20.0;
        let (mut prev_v, mut shaped) = (0.0_f64, 0);
        for k in 0..4000 {
            let tau = (k as f64 - 1000.0) * ts;
            let mut inp = hover(0.0);
            if tau >= 0.0 {
                inp.r[0] = 0.5 * (w * tau).sin();
                inp.dr[0] = 0.5 * w * (w * tau).cos();
                inp.ddr[0] = -0.5 * w * w * (w * tau).sin();
            }
            let s = sh.shape(&lim, &Reach::UNBOUNDED, &inp, true, ts);
            assert!((s.dr[0] - prev_v).abs() <= lim.accel * ts + 1e-6, "tick {k}: {} -> {}", prev_v, s.dr[0]);
            prev_v = s.dr[0];
            shaped += usize::from(s != inp);
        }
        assert!(shaped > 100, "{shaped} ticks shaped");
        // (the offset of the lag, a few mm, returns along the final approach)
        assert!(sh.xy.off.norm() < 1e-3 && sh.xy.vel.norm() < 1e-3, "{:?}", sh.xy);
    }

    #[test]
    fn the_end_of_a_smoothstep_take_off_is_flown_within_the_jerk_limit() {
        // z = 5 m s^2 (3 - 2 s) with s = t / 4 s and its feed-forward: the acceleration steps from
        // -1.875 m/s2 to 0 at 4 s. Flown, it moves within the jerk limit and is the input's again
        // 0.24 s later; the position and velocity are the input's throughout.
        let (lim, ts) = (limits(), 1e-3);
        for every in [1, 20] {
            let mut sh = Shaper::default();
            let (mut prev_a, mut done) = (None::<f64>, None);
            for k in 0..6000 {
                let t = (k - k % every) as f64 * ts;
                let s = (t / 4.0).min(1.0);
                let mut inp = hover(0.0);
                inp.r[2] = 5.0 * s * s * (3.0 - 2.0 * s);
                inp.dr[2] = 5.0 * 6.0 * s * (1.0 - s) / 4.0;
                inp.ddr[2] = if s < 1.0 { 5.0 * (6.0 - 12.0 * s) / 16.0 } else { 0.0 };
                inp.pos[2] = inp.r[2];
                let out = sh.shape(&lim, &Reach::UNBOUNDED, &inp, k % every == 0, ts);
                assert_eq!((out.r, out.dr), (inp.r, inp.dr), "every {every}, tick {k}");
                if let Some(a) = prev_a {
                    // (between a generator's samples the input's own acceleration holds)
                    let allowed = lim.jerk * ts + if k % every == 0 { 0.1 } else { 0.0 };
                    assert!((out.ddr[2] - a).abs() <= allowed + 1e-9, "every {every}, tick {k}: {a} -> {}", out.ddr[2]);
                }
                prev_a = Some(out.ddr[2]);
                if k > 4000 && done.is_none() && out == inp {
                    done = Some(k);
                }
            }
            assert!(done.is_some_and(|k| k <= 4240), "every {every}: the input's again from tick {done:?}");
        }
    }

    #[test]
    fn a_manoeuvre_whose_acceleration_changes_faster_than_the_jerk_limit_is_flown_as_typed() {
        // circles of 2 m at 3 s (18 m/s3) and 1 m at 2 s (31 m/s3) with their feed-forward, at
        // 1 ms and 20 ms measurements: a continued change of the acceleration is a manoeuvre's,
        // not a step (had each change beyond the jerk limit been taken into the shaper's offset,
        // the shaped reference ran 52 and 111 m away); only the first change is held back, for
        // one measurement
        let (lim, ts) = (limits(), 1e-3);
        for (r, period) in [(2.0, 3.0), (1.0, 2.0)] {
            let w = 2.0 * PI / period;
            for every in [1, 20] {
                let mut sh = Shaper::default();
                for k in 0..10000 {
                    let t = (k - k % every) as f64 * ts;
                    let mut inp = hover(0.0);
                    let (s, c) = (w * t).sin_cos();
                    inp.r = Vector3::new(r * s, r * (1.0 - c), 1.0);
                    inp.dr = Vector3::new(r * w * c, r * w * s, 0.0);
                    inp.ddr = Vector3::new(-r * w * w * s, r * w * w * c, 0.0);
                    inp.pos = inp.r;
                    let out = sh.shape(&lim, &Reach::UNBOUNDED, &inp, k % every == 0, ts);
                    let case = format!("r {r}, period {period}, every {every}, tick {k}");
                    assert_eq!((out.r, out.dr), (inp.r, inp.dr), "{case}");
                    if k >= 2 * every {
                        assert_eq!(out.ddr, inp.ddr, "{case}");
                    }
                }
            }
        }
    }

    #[test]
    fn a_measurement_connected_after_the_first_tick_anchors_the_reference_again() {
        // tick 0 sees the start values (z = 0), the next the vehicle hovering at z_ref = 1
        let (lim, ts) = (limits(), 1e-3);
        let mut sh = Shaper::default();
        let mut first = hover(0.0);
        first.pos[2] = 0.0;
        assert!(sh.shape(&lim, &Reach::UNBOUNDED, &first, true, ts).r[2].abs() < 1e-6);
        for _ in 0..10 {
            assert_eq!(sh.shape(&lim, &Reach::UNBOUNDED, &hover(0.0), true, ts), hover(0.0));
        }
    }

    #[test]
    fn a_feed_forward_its_reference_does_not_follow_is_not_flown() {
        // x_ref_dot = 50 m/s (or z_ref_ddot = 5 m/s2) typed with the reference held, at 1 ms and
        // 20 ms measurements, then set back to 0: the shaped reference stays where the input is
        // (it ran away at the feed-forward less the speed limit), and the input passes unchanged
        // again afterwards.
        let (lim, ts) = (limits(), 1e-3);
        for every in [1, 20] {
            for (var, value) in [(0u8, 50.0), (5u8, 5.0), (1u8, -3.0)] {
                let mut sh = Shaper::default();
                let (mut far, mut fast, mut last) = (0.0_f64, 0.0_f64, hover(0.0));
                for k in 0..16000 {
                    let mut inp = hover(0.0);
                    if (1000..10000).contains(&k) {
                        match var {
                            0 | 1 => inp.dr[var as usize] = value,
                            _ => inp.ddr[2] = value,
                        }
                    }
                    let s = sh.shape(&lim, &Reach::UNBOUNDED, &inp, k % every == 0, ts);
                    far = far.max((s.r - inp.r).norm());
                    if k > 1000 + 3 * every {
                        fast = fast.max(s.dr.norm());
                    }
                    last = s;
                }
                let case = format!("every {every} ticks, variable {var} = {value}");
                // (found after FF_HOLD: until then it is flown, as a generator's held outputs
                // need, within the limits; then the offset brings the vehicle back: 0.22 m at
                // x_ref_dot = 50 m/s, 0.38 m at z_ref_ddot = 5 m/s2)
                assert!(far < 0.5, "{case}: {far} m from the input");
                // (what is flown is the offset's return, within the limits)
                assert!(fast <= lim.speed + 1e-9, "{case}: flown at {fast} m/s");
                assert_eq!(last, hover(0.0), "{case}");
                assert_eq!(sh.ff.first, Some((var, value)), "{case}");
            }
        }
    }

    #[test]
    fn an_acceleration_feed_forward_beyond_the_rotors_reach_is_flown_at_it() {
        // z_ref_ddot = 100 m/s2 (or x_ref_ddot = -100) typed alone, on the paper's vehicle at
        // 2.5 x hover (up to 14.7 m/s2 up, 24.5 across): flown at the reach until found
        // unfollowed, it leaves a shaped motion of at most the reach times FF_HOLD that a brake
        // at the acceleration limit ends within 10 m (3.4 m up, 9.3 m across; flown at 100 m/s2
        // for FF_HOLD, the shaped climb reached 25 m/s and braked over 160 m); the variable is
        // reported with the value typed.
        let (lim, ts, reach) = (limits(), 1e-3, Reach::of(3.98, 0.65, 9.81));
        for (var, axis, value) in [(5u8, 2, 100.0), (3u8, 0, -100.0)] {
            let mut sh = Shaper::default();
            let (mut far, mut fast) = (0.0_f64, 0.0_f64);
            for k in 0..16000 {
                let mut inp = hover(0.0);
                if (1000..10000).contains(&k) {
                    inp.ddr[axis] = value;
                }
                let s = sh.shape(&lim, &reach, &inp, true, ts);
                assert!(s.ddr[axis] <= reach.hi[axis] + lim.accel + 1e-9, "tick {k}: {}", s.ddr[axis]);
                assert!(s.ddr[axis] >= reach.lo[axis] - lim.accel - 1e-9, "tick {k}: {}", s.ddr[axis]);
                far = far.max((s.r - inp.r).norm());
                fast = fast.max(s.dr.norm());
            }
            let case = format!("variable {var} = {value}");
            assert!(far < 10.0, "{case}: {far} m from the input");
            let most = reach.hi[axis].max(-reach.lo[axis]) * FF_HOLD;
            assert!(fast < 1.05 * most, "{case}: flown at {fast} m/s, above {most}");
            assert_eq!(sh.ff.first, Some((var, value)), "{case}");
        }
    }

    #[test]
    fn a_line_whose_generator_holds_its_outputs_is_flown_as_before() {
        // a line at 8 m/s from a generator that updates x_ref and x_ref_dot every 10 ms (or
        // 200 ms), measured every 1 ms: between its samples the reference stays where it was
        // while its feed-forward says 8 m/s; shorter than FF_HOLD, that is a reference to
        // extrapolate, not a feed-forward to drop
        let (lim, ts) = (limits(), 1e-3);
        for every in [10, 200] {
            let mut sh = Shaper::default();
            let (mut inp, mut worst) = (hover(0.0), 0.0_f64);
            for k in 0..3000 {
                if k % every == 0 {
                    inp.r[0] = 8.0 * k as f64 * ts;
                    inp.dr[0] = 8.0;
                }
                inp.pos[0] = 8.0 * k as f64 * ts;
                let s = sh.shape(&lim, &Reach::UNBOUNDED, &inp, true, ts);
                assert_eq!(sh.ff.vel, Vector3::zeros(), "every {every}: tick {k}");
                worst = worst.max((s.r[0] - 8.0 * k as f64 * ts).abs());
            }
            assert_eq!(sh.ff.first, None);
            // (at 100 Hz the shaped line stays within 4 cm of the line; at 5 Hz the held steps
            // are jumps the offset takes, as they always were: within 1.3 m)
            assert!(worst < if every == 10 { 0.04 } else { 1.3 }, "every {every}: {worst} m off the line");
        }
    }

    #[test]
    fn a_step_during_a_line_is_not_taken_for_a_feed_forward_it_does_not_follow() {
        // a line at 3 m/s along x with its feed-forward, a raw step back of 0.5 m at 2 s
        let (lim, ts) = (limits(), 1e-3);
        let mut sh = Shaper::default();
        for k in 0..4000 {
            let t = k as f64 * ts;
            let mut inp = hover(3.0 * t - if t >= 2.0 { 0.5 } else { 0.0 });
            inp.dr[0] = 3.0;
            inp.pos = inp.r;
            sh.shape(&lim, &Reach::UNBOUNDED, &inp, true, ts);
            assert_eq!(sh.ff, Unfollowed::default(), "t = {t}");
        }
    }

    #[test]
    fn climbs_and_sinks_at_their_own_limits() {
        let (lim, ts) = (limits(), 1e-3);
        for (dz, v_max) in [(2.0, lim.climb), (-2.0, lim.sink)] {
            let mut sh = Shaper::default();
            sh.shape(&lim, &Reach::UNBOUNDED, &hover(0.0), true, ts);
            let mut inp = hover(0.0);
            inp.r[2] += dz;
            let peak =
                (0..8000).map(|_| sh.shape(&lim, &Reach::UNBOUNDED, &inp, true, ts).dr[2].abs()).fold(0.0, f64::max);
            assert!(peak <= v_max + 1e-9 && peak > 0.9 * v_max, "dz {dz}: {peak}");
        }
    }
}
