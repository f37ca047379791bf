//! The spin mode's transition, planned by rollout (docs/ftc_real_motors.md, section 11).
//!
//! At a low thrust margin the first tenths of a second after a total loss decide the run: the
//! torque the pair gives costs thrust the margin does not have, and it is worth most once the
//! yaw spin has built (section 10: the optimum keeps the pair at F_max and gives one timed
//! pulse, where the LQR spreads its torque). At each communication point of the transition a
//! few candidate commands for the next block (the law's, and the same with its torque scaled)
//! are each flown on the vehicle's model followed by the spin-mode law and the position loop's
//! feedback over a horizon; the one with the least predicted altitude error is applied. The model
//! is the plant's rigid body (quad_model::dynamics, the plant's own equations), the rotors' lag
//! as the controller models it and their reaction torque, with the plant's mass as the altitude
//! loop's integral had found it before the loss. With the law's command a candidate, the plan is
//! on the model never worse than the law (a rollout of it). Everything is fixed-size: no
//! allocation, and the same bits for the same inputs.

use nalgebra::{Quaternion, SVector, UnitQuaternion, Vector3, Vector4};

use quad_model::aero::Aero;
use quad_model::dynamics::{rigid_body_rhs_in_air, rk4};
use quad_model::mixer::wrench;
use quad_model::motor::lag_towards;
use quad_model::Vehicle;

use super::spin::{self, Law, PairLimits, Schedule};

/// The candidates scale the law's torque about the pair's axis by these factors over the block;
/// what a smaller torque frees goes to the thrust (1 is the law's command).
pub const TORQUE_SCALES: [f64; 4] = [1.0, 0.0, 0.5, 2.0];
/// The model's longest sub-step [s] (RK4; the spin's 13 rad/s turn 0.065 rad in it).
pub const PREDICT_STEP: f64 = 0.005;
/// How long a candidate is held in the prediction before the law takes over [s], at least the
/// communication step (re-decided at every point: only the first step of it is flown).
pub const BLOCK: f64 = 0.02;
/// The longest communication step the transition is planned at [s] (the spin mode is flown up
/// to 50 ms steps; the work of a plan grows with the step's sub-steps).
pub const HOLD_MAX: f64 = 0.05;
/// The thrust margin (the pair's 2 F_max over the weight) below which a transition is planned
/// when no lag is told (`plan_margin` with a lag told): the campaigns lose total losses only
/// below it (docs/ftc_real_motors.md, section 9).
pub const UNTOLD_MARGIN: f64 = 1.1;
/// The longest prediction horizon (bounds the work of a tick: 8 candidates of 400 sub-steps).
pub const HORIZON_MAX: f64 = 2.0;
/// The tilted spin the plan may enter: the opposite rotor's largest share of the pair's mean
/// (spin::trim's rho_max; the tilt bound, `plan_tilt`, binds first below about 12 rad/s).
pub const TILT_SHARE: f64 = 0.15;
/// How much less altitude error [m] the tilted spin's candidate must promise to be entered: the
/// entry is latched and its prediction is a model's, so a tie or a few millimetres keep the
/// untilted law (docs/ftc_real_motors.md, section 10).
pub const TILT_GAIN: f64 = 0.02;

/// What the prediction needs of the controller at this point.
#[derive(Clone, Copy, Debug)]
pub struct Rollout<'a> {
    pub v: &'a Vehicle,
    /// the plant's mass as the altitude loop's integral found it before the loss [kg]
    pub mass: f64,
    pub s: &'a Schedule,
    pub f_max: f64,
    /// the rotors' lag as the controller models it [s] (0: none)
    pub motor_tau: f64,
    pub reaction: bool,
    /// the drag beyond K4..K6 the controller is told (Config::aero), against the ground velocity
    /// as the position loop feeds it forward (no wind is known)
    pub aero: &'a Aero,
    /// the position loop's acceleration with gravity (world) at this point, and its
    /// proportional and derivative gains: in the prediction it changes with the predicted
    /// position and velocity as the loop's would (its integral held)
    pub acc: Vector3<f64>,
    pub kp: Vector3<f64>,
    pub kd: Vector3<f64>,
    /// the altitude reference [m], held over the horizon
    pub z_ref: f64,
    /// the pair's mean floor of the transition's boost [N] and how long it still lasts [s]
    pub boost: Option<(f64, f64)>,
    /// how long the plant holds a command [s] (the communication step); the law decides in the
    /// prediction every max(hold, PREDICT_STEP), and the plan runs only where the command
    /// answers its own measurement
    pub hold: f64,
    /// how long a candidate is held before the law takes over [s]
    pub block: f64,
    pub horizon: f64,
    /// the law flown is the one about the tilted spin the plan may enter (Schedule::planned_tilt)
    pub tilted: bool,
}

/// The predicted vehicle: rigid-body state (position, velocity, quaternion w x y z, body rates)
/// and the rotors' lagged thrusts (before the loss).
#[derive(Clone, Copy, Debug)]
pub struct Predicted {
    pub x: SVector<f64, 13>,
    pub lag: Vector4<f64>,
}

impl Predicted {
    pub fn new(
        pos: &Vector3<f64>,
        vel: &Vector3<f64>,
        euler: &Vector3<f64>,
        rates: &Vector3<f64>,
        lag: &Vector4<f64>,
    ) -> Self {
        let q = UnitQuaternion::from_euler_angles(euler[0], euler[1], euler[2]);
        let mut x = SVector::<f64, 13>::zeros();
        x.fixed_rows_mut::<3>(0).copy_from(pos);
        x.fixed_rows_mut::<3>(3).copy_from(vel);
        x[6] = q.w;
        x[7] = q.i;
        x[8] = q.j;
        x[9] = q.k;
        x.fixed_rows_mut::<3>(10).copy_from(rates);
        Predicted { x, lag: *lag }
    }

    fn rotation(&self) -> nalgebra::Matrix3<f64> {
        let q = UnitQuaternion::new_normalize(Quaternion::new(self.x[6], self.x[7], self.x[8], self.x[9]));
        *q.to_rotation_matrix().matrix()
    }
}

impl Rollout<'_> {
    fn failed(&self) -> usize {
        self.s.geometry.failed
    }

    /// The spin-mode law at a predicted state, with `held` the command the plant holds and
    /// `start` the state the prediction started from.
    pub fn law(&self, st: &Predicted, start: &Predicted, held: &Vector4<f64>, elapsed: f64) -> Vector4<f64> {
        let geo = &self.s.geometry;
        let j = self.failed();
        let mut fp = st.lag;
        fp[j] = 0.0;
        let mut fa = *held;
        fa[j] = 0.0;
        let (wp, wa) = (wrench(self.v, &fp), wrench(self.v, &fa));
        let motor = geo.motor_states(&wp, &wa);
        let w = Vector3::new(st.x[10], st.x[11], st.x[12]);
        let dp = start.x.fixed_rows::<3>(0) - st.x.fixed_rows::<3>(0);
        let dv = start.x.fixed_rows::<3>(3) - st.x.fixed_rows::<3>(3);
        let acc = self.acc + self.kp.component_mul(&dp) + self.kd.component_mul(&dv);
        let (tau, u_t, rho) = spin::control(
            self.s,
            self.v,
            &acc,
            &st.rotation(),
            &w,
            &motor,
            Law { answered: true, tilted: self.tilted },
        );
        let floor = self.boost.and_then(|(f, left)| (elapsed < left).then_some(f));
        let f = spin::thrusts(geo, self.v.l, tau, u_t, rho, 0.0, 0.0, Some(PairLimits { f_max: self.f_max, floor }));
        self.limit(&f)
    }

    fn limit(&self, f: &Vector4<f64>) -> Vector4<f64> {
        let mut f = f.map(|x| x.clamp(0.0, self.f_max));
        f[self.failed()] = 0.0;
        f
    }

    /// The law's command with its torque about the pair's axis scaled by `k`: the difference
    /// at most F_max / 2 each way, what a smaller one frees added to the pair's mean.
    pub fn scaled(&self, f: &Vector4<f64>, k: f64) -> Vector4<f64> {
        if k == 1.0 {
            return *f; // the law's own, to the bit
        }
        let (a, b) = self.s.geometry.pair;
        let (mean, d) = (0.5 * (f[a] + f[b]), 0.5 * (f[b] - f[a]));
        let d2 = (k * d).clamp(-0.5 * self.f_max, 0.5 * self.f_max);
        let mean2 = (mean + (d.abs() - d2.abs()).max(0.0)).clamp(d2.abs(), self.f_max - d2.abs());
        let mut g = *f;
        g[a] = mean2 - d2;
        g[b] = mean2 + d2;
        self.limit(&g)
    }

    /// The predicted cost of holding `first` over the block and then the law: the largest
    /// altitude error over the horizon, or at its end the error where the vertical speed left
    /// stops (a sink at `brake` [m/s^2], a climb at g), whichever is more. Both ways: a
    /// candidate that lifts the vehicle past its reference is no better than one that sinks.
    pub fn cost(&self, st0: &Predicted, first: &Vector4<f64>, brake: f64) -> f64 {
        let mut plant = *self.v;
        plant.m = self.mass;
        let v = &plant;
        let hp = self.hold.max(PREDICT_STEP);
        let n_sub = (hp / PREDICT_STEP - 1e-9).ceil().max(1.0);
        let hs = hp / n_sub;
        let a = if self.motor_tau > 0.0 { 1.0 - (-hs / self.motor_tau).exp() } else { 1.0 };
        let n = (self.horizon / hp).round().max(1.0) as usize;
        let nb = (self.block / hp).round().max(1.0) as usize;
        let mut st = *st0;
        let mut left = Vector4::repeat(1.0);
        left[self.failed()] = 0.0;
        let mut err: f64 = (st.x[2] - self.z_ref).abs();
        let mut held = *first;
        for k in 0..n {
            if k >= nb {
                held = self.law(&st, st0, &held, k as f64 * hp);
            }
            for _ in 0..n_sub as usize {
                let before = st.lag.component_mul(&left);
                st.lag = lag_towards(&st.lag, &held, a);
                let f = st.lag.component_mul(&left);
                let mut u = wrench(v, &f);
                if self.reaction {
                    u[3] -= v.j_m * (v.omega_r(&f) - v.omega_r(&before)) / hs;
                }
                let om = v.omega_r(&f);
                st.x = rk4(|s| rigid_body_rhs_in_air(v, self.aero, &Vector3::zeros(), &u, om, s), &st.x, hs);
                let q = (st.x[6] * st.x[6] + st.x[7] * st.x[7] + st.x[8] * st.x[8] + st.x[9] * st.x[9]).sqrt();
                for i in 6..10 {
                    st.x[i] /= q;
                }
            }
            err = err.max((st.x[2] - self.z_ref).abs());
        }
        let vz = st.x[5];
        let stop = if vz < 0.0 { -vz * vz / (2.0 * brake) } else { vz * vz / (2.0 * v.g) };
        err.max((st.x[2] + stop - self.z_ref).abs())
    }

    /// The torque scale of the candidate of least predicted cost (the law's, 1, on a tie).
    pub fn best(&self, st: &Predicted, law: &Vector4<f64>, brake: f64) -> f64 {
        self.least(st, law, brake).0
    }

    fn least(&self, st: &Predicted, law: &Vector4<f64>, brake: f64) -> (f64, f64) {
        let mut best = (1.0, self.cost(st, law, brake));
        for &k in &TORQUE_SCALES[1..] {
            let cost = self.cost(st, &self.scaled(law, k), brake);
            if cost < best.1 {
                best = (k, cost);
            }
        }
        best
    }

    /// The candidate of least predicted cost among the law's and, where the schedule has one,
    /// the law's about the tilted spin (its command at this point from the prediction's law;
    /// `held` the command the plant holds): the torque scale and whether it enters the tilted
    /// spin, and the command to apply. The untilted law's wins a tie.
    pub fn best_entering(
        &self,
        st: &Predicted,
        law: &Vector4<f64>,
        held: &Vector4<f64>,
        brake: f64,
    ) -> (f64, bool, Vector4<f64>) {
        let (k, cost) = self.least(st, law, brake);
        if self.tilted || !self.s.plans_tilt() {
            return (k, self.tilted, self.scaled(law, k));
        }
        let t = Rollout { tilted: true, ..*self };
        let first = t.law(st, st, held, 0.0);
        let (kt, cost_t) = t.least(st, &first, brake);
        if cost_t + TILT_GAIN < cost {
            (kt, true, t.scaled(&first, kt))
        } else {
            (k, false, self.scaled(law, k))
        }
    }
}

/// The plan stage: the transition planned by rollout. At a low thrust margin, for plan_window
/// after the switch to the spin mode (`spin`, the failed rotor), the least predicted altitude
/// error among the law's command `raw` and the same with its torque scaled; `raw` itself
/// otherwise.
pub fn transition(
    cfg: &crate::Config,
    d: &crate::Design,
    s: &mut crate::State,
    g: &crate::Gains,
    inp: &crate::Inputs,
    sp: &super::position::Setpoints,
    z_ref: f64,
    raw: Vector4<f64>,
    spin: Option<usize>,
    how: crate::Sample,
    t: f64,
    probing: bool,
) -> Vector4<f64> {
    let (p, v, ts) = (cfg, &cfg.vehicle, cfg.ts);
    let Some(j) = spin.filter(|_| how == crate::Sample::Answered && s.spin_extra == 0.0) else {
        return raw;
    };
    let since = t - s.supervisor.t_switch;
    // The plant's mass as the altitude loop's integral had found it at the switch
    // (before the sink winds it up): the margin the prediction flies with.
    let hover = (v.g + g.pos.ki[2] * s.pid.int_e[2]).clamp(0.5 * v.g, 2.0 * v.g);
    let mass = *s.mass_at_switch.get_or_insert(v.m * hover / v.g);
    // The command is held over the communication step: the told one, or the last
    // step's length if longer (a master may not tell it).
    let hold = p.comm_step.max(s.last_step_ticks as f64 * ts).max(ts);
    // Told no lag, the prediction flies the design lag for the plant's: only below
    // UNTOLD_MARGIN, where the law alone loses vehicles (above it the model's error costs
    // more than the plan gains: at 1.25, 4 to 11 mm deeper and twice the tilt).
    let margin = if p.motor_tau > 0.0 { p.plan_margin } else { p.plan_margin.min(UNTOLD_MARGIN) };
    let low_margin = 2.0 * p.f_max < margin * mass * needed_acceleration(cfg, inp, mass);
    if !(d.regime.plans && since < p.plan_window && low_margin && hold <= HOLD_MAX) {
        return raw;
    }
    let ro = Rollout {
        v,
        mass,
        s: &d.spin[j],
        f_max: p.f_max,
        motor_tau: p.design_lag(),
        reaction: p.rotor_reaction,
        aero: &p.aero,
        acc: sp.acc,
        kp: g.pos.kp,
        kd: g.pos.kd,
        z_ref,
        boost: Some((g.spin_boost_thrust * v.m * v.g / 2.0, g.spin_boost - since)),
        hold,
        block: BLOCK.max(hold),
        horizon: p.plan_horizon,
        tilted: s.plan_tilted,
    };
    let mut law = raw.map(|x| x.clamp(0.0, p.f_max));
    law[j] = 0.0;
    // At steps shorter than the prediction's, the choice is made every
    // PREDICT_STEP and its torque scale kept in between (a fifth of the work at
    // 1 ms steps).
    let every = (PREDICT_STEP / hold).round().max(1.0) as u64;
    let tick_in = (since / ts).round() as u64;
    if !(tick_in.is_multiple_of(every) || s.plan_scale.is_none()) {
        return ro.scaled(&law, s.plan_scale.unwrap_or(1.0));
    }
    // (the probed rotor's modelled thrust is the probe's, not the plant's)
    let mut fp = s.f_prod;
    if probing {
        fp[j] = 0.0;
    }
    let st = Predicted::new(&inp.pos, &inp.vel, &inp.euler, &inp.body_rates, &fp);
    let mut held = s.applied;
    held[j] = 0.0;
    let brake = (2.0 * p.f_max / mass - v.g).max(0.01 * v.g);
    let (k, tilted, cmd) = ro.best_entering(&st, &law, &held, brake);
    s.plan_scale = Some(k);
    s.plan_tilted = tilted;
    cmd
}

/// The acceleration the thrust must give to fly on unaccelerated: g, and against the drag the
/// controller is told at the measured attitude and ground velocity (a cruise at 8 m/s with the
/// recommended drag of docs/wind.md needs 1.29 g: a margin of 1.5 over the weight is 1.16 there).
fn needed_acceleration(cfg: &crate::Config, inp: &crate::Inputs, mass: f64) -> f64 {
    let g = cfg.vehicle.g;
    if cfg.aero.is_zero() {
        return g;
    }
    let r = UnitQuaternion::from_euler_angles(inp.euler[0], inp.euler[1], inp.euler[2]);
    (Vector3::z() * g - cfg.aero.force(&r, &inp.vel) / mass).norm()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::spin::SpinWeights;

    const NO_DRAG: Aero = Aero { rotor_drag: Vector3::new(0.0, 0.0, 0.0), parasitic: Vector3::new(0.0, 0.0, 0.0) };

    fn rollout<'a>(v: &'a Vehicle, s: &'a Schedule, horizon: f64) -> Rollout<'a> {
        Rollout {
            v,
            mass: v.m * 1.08,
            s,
            f_max: 1.1 * v.m * 1.08 * v.g / 2.0,
            motor_tau: 0.03,
            reaction: true,
            aero: &NO_DRAG,
            acc: Vector3::new(0.0, 0.0, v.g),
            kp: Vector3::new(4.0, 4.0, 36.0),
            kd: Vector3::new(4.0, 4.0, 12.0),
            z_ref: 1.0,
            boost: None,
            hold: 0.02,
            block: BLOCK,
            horizon,
            tilted: false,
        }
    }

    #[test]
    fn the_thrust_needed_counts_the_drag_the_controller_is_told() {
        let mut cfg = crate::testing::config();
        let mut inp = crate::testing::hover();
        inp.vel = Vector3::new(8.0, 0.0, 0.0);
        let m = cfg.vehicle.m;
        // told none: the weight alone, whatever the speed
        assert_eq!(needed_acceleration(&cfg, &inp, m), cfg.vehicle.g);
        // the recommended drag (docs/wind.md) at 8 m/s, level: 0.29 * 8 + 0.009 * 64 N against
        cfg.aero = Aero { rotor_drag: Vector3::new(0.29, 0.29, 0.57), parasitic: Vector3::new(0.009, 0.009, 0.018) };
        let drag = 0.29 * 8.0 + 0.009 * 64.0;
        let want = (cfg.vehicle.g.powi(2) + (drag / m).powi(2)).sqrt();
        assert!((needed_acceleration(&cfg, &inp, m) - want).abs() < 1e-12);
        // (level, the cruise needs 10 % more than the weight; tilted as it flies, 29 %)
        assert!(want / cfg.vehicle.g > 1.08, "{}", want / cfg.vehicle.g);
    }

    #[test]
    fn a_candidate_moves_the_torque_it_does_not_give_into_the_thrust() {
        let v = Vehicle::default();
        let s = Schedule::new(&v, 1, &SpinWeights { q_rate: 1.0, q_dir: 300.0, r_torque: 300.0 }, 1e-3, 0.03, 0.0, 5.5)
            .unwrap();
        let ro = rollout(&v, &s, 0.5);
        let fm = ro.f_max;
        // Rotor 2 lost: rotors 1 and 3 carry, 4 opposite.
        let law = Vector4::new(0.7 * fm, 0.0, 0.9 * fm, 0.0);
        assert_eq!(ro.scaled(&law, 1.0), law);
        let none = ro.scaled(&law, 0.0);
        assert_eq!((none[0], none[2]), (0.9 * fm, 0.9 * fm), "the pair at the mean plus what the torque took");
        let twice = ro.scaled(&law, 2.0);
        assert!((twice[2] - twice[0] - 0.4 * fm).abs() < 1e-12 && twice[2] == fm, "{twice:?}");
        let up = ro.scaled(&Vector4::new(0.95 * fm, 0.3, fm, 0.0), 0.0);
        assert_eq!((up[0], up[1], up[2]), (fm, 0.0, fm), "never past F_max, the failed rotor at nothing");
    }

    #[test]
    fn the_tilted_spin_is_a_candidate_only_where_the_schedule_has_it() {
        let v = Vehicle::default();
        let w = SpinWeights { q_rate: 1.0, q_dir: 300.0, r_torque: 300.0 };
        let flat = Schedule::new(&v, 1, &w, 1e-3, 0.03, 0.0, 5.5).unwrap();
        let tilt = flat.clone().planned_tilt(&v, TILT_SHARE, 0.2);
        assert!(!flat.plans_tilt() && tilt.plans_tilt());
        // Spinning at 12 rad/s in the untilted hover, sinking at 0.3 m/s below the reference.
        let (j, o) = (tilt.geometry.failed, tilt.geometry.opposite);
        let ro = rollout(&v, &flat, 0.5);
        let hover = ro.mass * v.g / 2.0;
        let mut f = Vector4::repeat(hover);
        (f[j], f[o]) = (0.0, 0.0);
        let st = Predicted::new(
            &Vector3::new(0.0, 0.0, 0.9),
            &Vector3::new(0.0, 0.0, -0.3),
            &Vector3::zeros(),
            &Vector3::new(0.0, 0.0, 12.0 * flat.geometry.spin_sign),
            &f,
        );
        let law = ro.law(&st, &st, &f, 0.0);
        assert_eq!(law[o], 0.0, "the untilted law stops the opposite rotor");
        // Without planned trims: the untilted candidates alone, as `best`, to the bit.
        let (k, tilted, cmd) = ro.best_entering(&st, &law, &f, 0.5);
        assert_eq!((k, tilted), (ro.best(&st, &law, 0.5), false));
        assert_eq!(cmd, ro.scaled(&law, k));
        // With them, the tilted law's command brings the opposite rotor in.
        let rt = Rollout { s: &tilt, tilted: true, ..ro };
        let first = rt.law(&st, &st, &f, 0.0);
        assert!(first[o] > 0.02 * ro.f_max && first[j] == 0.0, "{first:?}");
        // Entered, the law stays the tilted one (latched).
        let (_, still, _) = rt.best_entering(&st, &first, &f, 0.5);
        assert!(still);
    }

    #[test]
    fn the_prediction_flies_the_plants_rigid_body_and_charges_the_sink_it_leaves() {
        // Held for the whole horizon (block = horizon), nothing pushing and no lag: a free fall
        // from rest, whose drop and speed the cost charges with the stopping distance at `brake`.
        let v = Vehicle::default();
        let s = Schedule::new(&v, 1, &SpinWeights { q_rate: 1.0, q_dir: 300.0, r_torque: 300.0 }, 1e-3, 0.03, 0.0, 5.5)
            .unwrap();
        let mut ro = rollout(&v, &s, 0.1);
        ro.block = 0.1;
        ro.motor_tau = 0.0;
        let st = Predicted::new(
            &Vector3::new(0.0, 0.0, 1.0),
            &Vector3::zeros(),
            &Vector3::zeros(),
            &Vector3::zeros(),
            &Vector4::zeros(),
        );
        let (t, brake) = (0.1, 0.5);
        let cost = ro.cost(&st, &Vector4::zeros(), brake);
        let (drop, speed) = (v.g * t * t / 2.0, v.g * t);
        let want = drop + speed * speed / (2.0 * brake);
        // The vertical drag (K6 v / m) takes a little off both.
        assert!(cost < want && cost > 0.99 * want, "cost {cost} against {want} without drag");
        // At the hover thrust on the pair, with the rotors' states there, the vehicle stays put.
        let hover = ro.mass * v.g / 2.0;
        let f = Vector4::new(hover, 0.0, hover, 0.0);
        let st =
            Predicted::new(&Vector3::new(0.0, 0.0, 1.0), &Vector3::zeros(), &Vector3::zeros(), &Vector3::zeros(), &f);
        assert!(ro.cost(&st, &f, brake) < 1e-9);
    }

    mod stage {
        use super::super::*;
        use crate::supervisor::FtcMode;
        use crate::testing;
        use crate::{Config, Design, Sample, State};

        #[test]
        fn only_an_answered_spin_mode_tick_at_a_low_margin_in_the_window_is_planned() {
            let cfg = testing::config();
            let (g, d, inp) = (testing::gains(&cfg), testing::design(), testing::hover());
            let mut s = State::new(&cfg, &g, &inp);
            let sp = crate::control::position::Setpoints {
                acc: Vector3::new(0.0, 0.0, 9.81),
                u_t: 6.4,
                phi_d: 0.0,
                theta_d: 0.0,
            };
            let raw = Vector4::new(3.0, 0.0, 0.5, 3.0);
            assert_eq!(transition(&cfg, d, &mut s, &g, &inp, &sp, 1.0, raw, None, Sample::Answered, 0.1, false), raw);
            s.supervisor.on_flag(1, FtcMode::Spin, 0.1);
            assert_eq!(transition(&cfg, d, &mut s, &g, &inp, &sp, 1.0, raw, Some(1), Sample::Held, 0.1, false), raw);
            assert_eq!(s.mass_at_switch, None);
            // Answered: the mass at the switch is kept; at this margin (2.5 x hover) nothing planned.
            assert_eq!(
                transition(&cfg, d, &mut s, &g, &inp, &sp, 1.0, raw, Some(1), Sample::Answered, 0.1, false),
                raw
            );
            assert!((s.mass_at_switch.unwrap() - cfg.vehicle.m).abs() < 1e-12);
            // A thrust margin of 1.06, a lag told or not (the design lag standing in; below
            // UNTOLD_MARGIN): planned, the law's command with its torque scaled.
            for motor_tau in [0.035, 0.0] {
                let cfg = Config { motor_tau, f_max: 1.06 * cfg.vehicle.m * cfg.vehicle.g / 2.0, ..cfg };
                let d = Design::new(&cfg).unwrap();
                let mut s = State::new(&cfg, &g, &inp);
                s.supervisor.on_flag(1, FtcMode::Spin, 0.1);
                let f = transition(&cfg, &d, &mut s, &g, &inp, &sp, 1.0, raw, Some(1), Sample::Answered, 0.1, false);
                assert!(s.plan_scale.is_some() && f != raw, "{motor_tau}: {f:?} {:?}", s.plan_scale);
            }
        }
    }
}
