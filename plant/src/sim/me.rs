//! The plant for Model Exchange: the continuous right-hand side of the rigid body (model 2) for
//! the importer's solver, the event indicators of the ground, and the event update (touchdown
//! and crash, lift-off, the scheduled fault, the gust's start, the noise samples, the rotors'
//! reaction to instantaneous speed changes). docs/model_exchange.md describes the choices.
//!
//! The state vector ([`N_STATES`]): position, velocity (world), the attitude quaternion
//! (w, x, y, z, body to world), the body rates p, q, r, the four lagged rotor commands of the
//! motor lag, and the distance the gust has travelled past the vehicle. The quaternion is not
//! renormalised by the solver: the right-hand side uses it normalised, pulls its norm back to 1
//! (a first-order term, rate [`NORM_GAIN`]), and every event update renormalises it (the states
//! then change: valuesOfContinuousStatesChanged).
//!
//! The same [`Sim`] is advanced as in Co-Simulation, only by the importer's solver: its
//! dynamics, rotors, ground, fault and wind hold the states, and `elapsed` is the time since
//! the start. What Model Exchange keeps beside it is in [`MeState`].

use nalgebra::{Quaternion, SVector, UnitQuaternion, Vector3, Vector4};
use num_dual::Dual64;
use rand_distr::{Distribution, StandardNormal};
use serde::{Deserialize, Serialize};

use super::{Measurement, Sim, SimEvent};
use crate::{turns_near, unwrap_near, Dynamics, CRASH_TILT};
use quad_model::dynamics::rigid_body_rhs_in_air;
use quad_model::kinematics::euler_rates_from_body;
use quad_model::mixer::wrench;
use quad_model::{k, norm, Real};

/// The number of continuous states.
pub const N_STATES: usize = 18;
/// The event indicators: altitude z (touchdown), lift minus weight (lift-off from the ground).
pub const N_INDICATORS: usize = 2;
/// The rate [1/s] at which the right-hand side pulls the quaternion's norm back to 1.
pub const NORM_GAIN: f64 = 1.0;
/// The tolerance of a time event [s] (a fraction of any sub-step).
const EVENT_TOL: f64 = 1e-9;

/// The number of inputs, in the order of their value references: F_cmd_1..4, loss_1..4,
/// F_offset_1..4, wind_x, wind_y, wind_z.
pub const N_INPUTS: usize = 15;
/// The continuous outputs of [`Sim::me_outputs`], in the order of their value references: x, y,
/// z, their rates, phi, theta, psi, their rates, p, q, r, F_1..4, wind_at_x..z, airspeed.
pub const N_OUTPUTS: usize = 23;

/// The inputs the right-hand side reads (held by the importer between its calls).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Inputs {
    pub cmd: Vector4<f64>,
    pub loss: Vector4<f64>,
    pub offset: Vector4<f64>,
    pub wind: Vector3<f64>,
}

impl Inputs {
    /// The inputs as one vector, in the order of their value references.
    pub fn to_vector(&self) -> SVector<f64, N_INPUTS> {
        let mut u = SVector::<f64, N_INPUTS>::zeros();
        u.fixed_rows_mut::<4>(0).copy_from(&self.cmd);
        u.fixed_rows_mut::<4>(4).copy_from(&self.loss);
        u.fixed_rows_mut::<4>(8).copy_from(&self.offset);
        u.fixed_rows_mut::<3>(12).copy_from(&self.wind);
        u
    }
}

/// The commands, losses, offsets and wind of an input vector.
fn split<T: Real>(u: &SVector<T, N_INPUTS>) -> (Vector4<T>, Vector4<T>, Vector4<T>, Vector3<T>) {
    let v4 = |i: usize| Vector4::new(u[i], u[i + 1], u[i + 2], u[i + 3]);
    (v4(0), v4(4), v4(8), Vector3::new(u[12], u[13], u[14]))
}

/// What Model Exchange keeps beside the [`Sim`].
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct MeState {
    /// The first event update has run (the configuration is checked there).
    started: bool,
    /// The lagged commands the rotors spun at at the last event, for those without a lag: a
    /// change of their speed is a jump, whose reaction on the body acts at the next event.
    spun: [f64; 4],
    /// The held noise sample added to the outputs: position, velocity, Euler angles, Euler
    /// rates, body rates.
    noise: [f64; 15],
    /// The time of the next noise sample, since the start [s].
    next_sample: f64,
    /// The sample period of the noise [s].
    period: f64,
    /// The reaction torque about body z of the last speed jump of the rotors without a lag
    /// [N m], acting until the time event at `reaction_until` (since the start [s]) clears it.
    reaction: f64,
    reaction_until: f64,
    /// The gust has started (at its time event): the right-hand side moves it on.
    gust_started: bool,
}

impl MeState {
    pub fn new(noise_period: f64) -> Self {
        MeState { period: noise_period, ..Default::default() }
    }
    /// Why the state cannot be continued from (a forged one), if it cannot.
    pub fn check(&self) -> Result<(), String> {
        let times = [self.next_sample, self.period, self.reaction, self.reaction_until];
        let mut all = self.spun.iter().chain(self.noise.iter()).chain(times.iter());
        // A plant not yet initialized has no noise period yet.
        if all.any(|x| !x.is_finite()) || self.period < 0.0 || (self.started && self.period <= 0.0) {
            return Err("the Model Exchange state is not finite (or the noise period is not positive)".into());
        }
        Ok(())
    }
}

/// What an event update decided.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Update {
    pub states_changed: bool,
    /// The next time event, since the start [s].
    pub next_event: Option<f64>,
}

fn rigid(d: &Dynamics) -> Option<&SVector<f64, 13>> {
    match d {
        Dynamics::RigidBody(x, _) => Some(x),
        Dynamics::Paper(_) => None,
    }
}

impl Sim {
    /// Why this plant cannot be integrated by an importer, if it cannot: the paper's model
    /// (Euler angles, eq. 1) and the Dryden turbulence (a sampled process) are Co-Simulation
    /// only.
    pub fn me_supported(&self) -> Result<(), String> {
        if rigid(&self.quad.dyn_).is_none() {
            return Err("model = 1 (the paper's eq. 1) is Co-Simulation only: Model Exchange integrates the rigid \
                body (model = 2)"
                .into());
        }
        if self.wind.is_turbulent() {
            return Err("turbulence_w20 > 0: the Dryden turbulence is a sampled process of the Co-Simulation \
                interface only (Model Exchange has the mean wind, shear, the gust and drag)"
                .into());
        }
        Ok(())
    }

    /// The state vector into `x` (N_STATES long).
    pub fn me_states(&self, x: &mut [f64]) {
        if let Some(s) = rigid(&self.quad.dyn_) {
            x[..13].copy_from_slice(s.as_slice());
        }
        x[13..17].copy_from_slice(self.quad.rotors.lagged.as_slice());
        x[17] = self.wind.gust_distance();
    }

    /// Sets the state vector (N_STATES long, finite).
    pub fn me_set_states(&mut self, x: &[f64]) {
        if let Dynamics::RigidBody(s, _) = &mut self.quad.dyn_ {
            s.as_mut_slice().copy_from_slice(&x[..13]);
        }
        self.quad.rotors.lagged = Vector4::from_column_slice(&x[13..17]);
        self.wind.set_gust_distance(x[17]);
    }

    /// The losses in force: the inputs' and the scheduled fault's once it acts.
    fn me_loss<T: Real>(&self, loss_in: &Vector4<T>) -> Vector4<T> {
        let mut loss = *loss_in;
        let (rotor, _, l_fault) = self.fault;
        if rotor > 0 && self.fault_active {
            loss[rotor - 1] = T::one() - (T::one() - loss[rotor - 1]) * k(1.0 - l_fault);
        }
        loss
    }

    /// The time constant each rotor's lag follows now (0: none, its speed follows the command).
    fn me_tau<T: Real>(&self, cmd: &Vector4<T>, lagged: &Vector4<T>) -> Vector4<f64> {
        let r = &self.quad.rotors;
        Vector4::from_fn(|i, _| if cmd[i] < lagged[i] { r.tau_down } else { r.tau })
    }

    /// The lagged commands in effect: the lag's state, or the command itself without a lag.
    fn me_effective<T: Real>(&self, cmd: &Vector4<T>, lagged: &Vector4<T>) -> Vector4<T> {
        let tau = self.me_tau(cmd, lagged);
        Vector4::from_fn(|i, _| if tau[i] > 0.0 { lagged[i] } else { cmd[i] })
    }

    /// The thrusts produced with the lag's state `lagged` and the inputs `u` (in the order of
    /// their value references).
    fn me_thrust_of<T: Real>(&self, lagged: &Vector4<T>, u: &SVector<T, N_INPUTS>) -> Vector4<T> {
        if self.quad.ground.crashed {
            return Vector4::zeros();
        }
        let (cmd, loss, offset, _) = split(u);
        self.quad.rotors.thrust(&self.me_effective(&cmd, lagged), &self.me_loss(&loss), &offset)
    }

    /// The thrusts produced now.
    pub fn me_thrust(&self, u: &Inputs) -> Vector4<f64> {
        self.me_thrust_of(&self.quad.rotors.lagged, &u.to_vector())
    }

    /// At rest on the ground: not lifting off (as Quad::substep decides it), with the thrusts `f`
    /// and the attitude of the states `x`.
    fn me_resting<T: Real>(&self, f: &Vector4<T>, x: &SVector<T, N_STATES>) -> bool {
        let g = &self.quad.ground;
        let v = &self.quad.vehicle;
        let q = UnitQuaternion::new_unchecked(Quaternion::new(x[6], x[7], x[8], x[9]));
        g.crashed || (g.enabled && g.on_ground && x[2] <= T::zero() && f.sum() * (q * Vector3::z())[2] <= k(v.m * v.g))
    }

    /// The state vector.
    pub fn me_state_vector(&self) -> SVector<f64, N_STATES> {
        let mut x = SVector::<f64, N_STATES>::zeros();
        self.me_states(x.as_mut_slice());
        x
    }

    /// The derivatives into `dx` (N_STATES long). Between events the plant is autonomous: the
    /// time (`_elapsed`, since the start) acts through the time events only.
    pub fn me_derivatives(&self, me: &MeState, u: &Inputs, _elapsed: f64, dx: &mut [f64]) {
        dx.copy_from_slice(self.me_rhs(me, &self.me_state_vector(), &u.to_vector()).as_slice());
    }

    /// The right-hand side at the states `x` with the inputs `u`, in any scalar (f64, or a dual
    /// number for the Jacobian: [`Sim::me_jvp`]). The discrete part (crashed, on the ground, the
    /// fault, the gust started, the reaction until its event) is the plant's.
    pub fn me_rhs<T: Real>(
        &self,
        me: &MeState,
        x: &SVector<T, N_STATES>,
        u: &SVector<T, N_INPUTS>,
    ) -> SVector<T, N_STATES> {
        let mut dx = SVector::<T, N_STATES>::zeros();
        if self.quad.ground.crashed {
            return dx;
        }
        let (cmd, _, _, wind_in) = split(u);
        let lagged = Vector4::new(x[13], x[14], x[15], x[16]);
        let tau = self.me_tau(&cmd, &lagged);
        let dlag = Vector4::from_fn(|i, _| if tau[i] > 0.0 { (cmd[i] - lagged[i]) / k(tau[i]) } else { T::zero() });
        dx.fixed_rows_mut::<4>(13).copy_from(&dlag);
        if !self.me_rigid() {
            return dx;
        }
        let s: SVector<T, 13> = x.fixed_rows::<13>(0).into_owned();
        let f = self.me_thrust_of(&lagged, u);
        if self.me_resting(&f, x) {
            return dx;
        }
        let v = self.quad.vehicle;
        let mut w = wrench(&v, &f);
        if self.quad.rotors.reaction {
            w[3] -= k::<T>(v.j_m) * self.me_d_omega(&f, &dlag, &tau, &lagged, u);
            // Until the time event that ends it: the right-hand side up to an event is the one
            // before it (its left limit).
            w[3] += k(me.reaction);
        }
        let (pos, vel) = (Vector3::new(s[0], s[1], s[2]), Vector3::new(s[3], s[4], s[5]));
        let wind = self.wind.at_gust(&pos, &wind_in, x[17]);
        let d = rigid_body_rhs_in_air(&v, &self.quad.aero, &wind, &w, v.omega_r(&f), &s);
        dx.fixed_rows_mut::<13>(0).copy_from(&d);
        // Pull the quaternion's norm back to 1 (the solver does not keep it).
        let n2 = s[6] * s[6] + s[7] * s[7] + s[8] * s[8] + s[9] * s[9];
        for i in 6..10 {
            dx[i] -= k::<T>(NORM_GAIN) * (n2 - T::one()) * s[i];
        }
        if me.gust_started {
            dx[17] = self.wind.advection_speed(&pos, &vel);
        }
        dx
    }

    /// The rotors' acceleration dOmega/dt of the lagged rotors (the rotors without a lag change
    /// speed at events: me_update), whose reaction on the body is -J_m dOmega/dt.
    fn me_d_omega<T: Real>(
        &self,
        f: &Vector4<T>,
        dlag: &Vector4<T>,
        tau: &Vector4<f64>,
        lagged: &Vector4<T>,
        u: &SVector<T, N_INPUTS>,
    ) -> T {
        let (cmd, loss_in, offset, _) = split(u);
        let (v, r) = (&self.quad.vehicle, &self.quad.rotors);
        let loss = self.me_loss(&loss_in);
        let eff = self.me_effective(&cmd, lagged);
        let mut d_omega = T::zero();
        for i in 0..4 {
            let raw = (T::one() - loss[i]) * eff[i] - offset[i];
            let clamped = r.limits && !(raw >= T::zero() && raw <= k(r.f_max));
            if tau[i] > 0.0 && !clamped && f[i].abs() > k(1e-12) {
                let sign = k::<T>(if i == 1 || i == 3 { 1.0 } else { -1.0 });
                d_omega += sign * (T::one() - loss[i]) * dlag[i] / (k::<T>(2.0) * (k::<T>(v.b) * f[i].abs()).sqrt());
            }
        }
        d_omega
    }

    /// The event indicators into `z` (N_INDICATORS long): the altitude (a touchdown where it
    /// falls through 0), and on the ground the lift minus the weight (a lift-off where it rises
    /// through 0; 1 N in the air).
    pub fn me_indicators(&self, u: &Inputs, z: &mut [f64]) {
        let pos = self.quad.dyn_.pos();
        let g = &self.quad.ground;
        z[0] = if g.enabled && !g.crashed { pos[2] } else { 1.0 };
        z[1] = if g.enabled && g.on_ground && !g.crashed {
            let v = &self.quad.vehicle;
            self.me_thrust(u).sum() * self.quad.dyn_.thrust_axis()[2] - v.m * v.g
        } else {
            1.0
        };
    }

    /// The event update at `elapsed` (time since the start): time events (fault, gust start,
    /// noise samples), state events (touchdown and crash, lift-off), and what the inputs set
    /// since the last event change (the rotors without a lag jump to their commands, and their
    /// reaction on the body's yaw rate acts as in Co-Simulation).
    pub fn me_update(
        &mut self,
        me: &mut MeState,
        u: &Inputs,
        elapsed: f64,
        mut on_event: impl FnMut(SimEvent),
    ) -> Result<Update, String> {
        self.me_supported()?;
        if me.period.is_nan() || me.period <= 0.0 {
            return Err(format!("the noise period {} s is not positive", me.period));
        }
        let mut out = Update::default();
        self.elapsed = elapsed;
        self.wind.input = u.wind;
        if !me.started {
            me.started = true;
            me.spun = self.me_effective(&u.cmd, &self.quad.rotors.lagged).into();
            me.next_sample = 0.0;
        }
        let (rotor, t_fault, l_fault) = self.fault;
        if rotor > 0 && !self.fault_active && elapsed >= t_fault - EVENT_TOL {
            self.fault_active = true;
            on_event(SimEvent::FaultActive { rotor, loss: l_fault, at: elapsed });
        }
        if self.wind.is_gusty() && elapsed >= self.wind.gust_start() - EVENT_TOL {
            me.gust_started = true;
        }
        if me.reaction != 0.0 && elapsed >= me.reaction_until - EVENT_TOL {
            me.reaction = 0.0;
        }
        out.states_changed |= self.me_ground(u, elapsed, &mut on_event);
        out.states_changed |= self.me_spin(me, u, elapsed);
        if self.noise.iter().any(|s| *s > 0.0) && elapsed >= me.next_sample - EVENT_TOL {
            self.me_draw(me);
            while me.next_sample <= elapsed + EVENT_TOL {
                me.next_sample += me.period;
            }
        }
        out.states_changed |= self.me_normalise();
        let mut next = f64::INFINITY;
        if rotor > 0 && !self.fault_active {
            next = next.min(t_fault);
        }
        if self.wind.is_gusty() && !me.gust_started {
            next = next.min(self.wind.gust_start());
        }
        if self.noise.iter().any(|s| *s > 0.0) {
            next = next.min(me.next_sample);
        }
        if me.reaction != 0.0 {
            next = next.min(me.reaction_until);
        }
        out.next_event = next.is_finite().then_some(next.max(elapsed));
        self.check()?;
        Ok(out)
    }

    /// Lift-off and touchdown; true if the states changed.
    fn me_ground(&mut self, u: &Inputs, elapsed: f64, on_event: &mut impl FnMut(SimEvent)) -> bool {
        if !self.quad.ground.enabled || self.quad.ground.crashed {
            return false;
        }
        let f = self.me_thrust(u);
        let (z, vz) = (self.quad.dyn_.pos()[2], self.quad.dyn_.vel()[2]);
        if self.quad.ground.on_ground {
            if !self.me_resting(&f, &self.me_state_vector()) {
                self.quad.ground.on_ground = false;
            }
            return false;
        }
        // A root of z located by the solver may lie a tolerance above 0.
        if z < 0.0 || (z <= 1e-9 && vz < 0.0) {
            let speed = (-vz).max(0.0);
            let tilt = self.quad.dyn_.thrust_axis()[2].clamp(-1.0, 1.0).acos();
            let crashed = speed > self.quad.ground.crash_speed || tilt > CRASH_TILT;
            self.quad.dyn_.land();
            let g = &mut self.quad.ground;
            g.on_ground = true;
            g.impact_speed = speed;
            g.crashed |= crashed;
            if g.crashed {
                self.quad.rotors.produced = Vector4::zeros();
            }
            on_event(SimEvent::Touchdown { speed, crashed, at: elapsed });
            return true;
        }
        false
    }

    /// The rotors without a lag jump to their commands; in the air, the change of their speed
    /// reacts on the body about z as in Co-Simulation (Quad::substep): -J_m dOmega (with the
    /// losses now) spread over one sub-step of MAX_SUBSTEP from the event; true if the states
    /// changed.
    fn me_spin(&mut self, me: &mut MeState, u: &Inputs, elapsed: f64) -> bool {
        let tau = self.me_tau(&u.cmd, &self.quad.rotors.lagged);
        let eff = self.me_effective(&u.cmd, &self.quad.rotors.lagged);
        let before = Vector4::from_fn(|i, _| if tau[i] > 0.0 { eff[i] } else { me.spun[i] });
        let mut changed = false;
        for i in 0..4 {
            if tau[i] <= 0.0 && self.quad.rotors.lagged[i] != u.cmd[i] {
                self.quad.rotors.lagged[i] = u.cmd[i];
                changed = true;
            }
        }
        me.spun = eff.into();
        let g = self.quad.ground;
        if !self.quad.rotors.reaction || g.crashed || (g.enabled && g.on_ground) || before == eff {
            return changed;
        }
        let v = self.quad.vehicle;
        let loss = self.me_loss(&u.loss);
        let r = &self.quad.rotors;
        let d = v.omega_r(&r.thrust(&eff, &loss, &u.offset)) - v.omega_r(&r.thrust(&before, &loss, &u.offset));
        let left = me.reaction * (me.reaction_until - elapsed).max(0.0);
        me.reaction = (left - v.j_m * d) / super::MAX_SUBSTEP;
        me.reaction_until = elapsed + super::MAX_SUBSTEP;
        changed
    }

    /// Renormalises the quaternion and follows the continuous yaw; true if the states changed.
    fn me_normalise(&mut self) -> bool {
        let Dynamics::RigidBody(s, psi_c) = &mut self.quad.dyn_ else { return false };
        let n = (s[6] * s[6] + s[7] * s[7] + s[8] * s[8] + s[9] * s[9]).sqrt();
        let changed = n != 1.0;
        for i in 6..10 {
            s[i] /= n;
        }
        let q = nalgebra::UnitQuaternion::new_unchecked(nalgebra::Quaternion::new(s[6], s[7], s[8], s[9]));
        *psi_c = unwrap_near(q.euler_angles().2, *psi_c);
        changed
    }

    /// After a solver step: follows the continuous yaw (no state changes).
    pub fn me_completed_step(&mut self, elapsed: f64) {
        self.elapsed = elapsed;
        if let Dynamics::RigidBody(s, psi_c) = &mut self.quad.dyn_ {
            let q = nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(s[6], s[7], s[8], s[9]));
            *psi_c = unwrap_near(q.euler_angles().2, *psi_c);
        }
    }

    /// A noise sample, in the order of the outputs (as Sim::measure draws them).
    fn me_draw(&mut self, me: &mut MeState) {
        let [na, nr, np, nv] = self.noise;
        let sigma = [np, nv, na, nr, nr];
        for k in 0..15 {
            let s = sigma[k / 3];
            me.noise[k] = if s > 0.0 {
                let n: f64 = StandardNormal.sample(&mut self.rng);
                s * n
            } else {
                0.0
            };
        }
    }

    /// What the sensors report now: the states' outputs plus the held noise sample.
    pub fn me_measure(&mut self, me: &MeState, u: &Inputs) -> Measurement {
        self.wind.input = u.wind;
        let produced = self.me_thrust(u);
        self.quad.rotors.produced = produced;
        let ground = self.quad.ground;
        if !self.me_rigid() {
            // The paper's model has no Model Exchange states (its first event update refuses it):
            // its outputs as they are, without the held noise.
            let o = self.quad.dyn_.outputs();
            let (pos, vel, euler, euler_rates, body_rates) = (o.pos, o.vel, o.euler, o.euler_rates, o.body_rates);
            let (wind, airspeed) = (Vector3::zeros(), o.vel.norm());
            return Measurement { pos, vel, euler, euler_rates, body_rates, produced, ground, wind, airspeed };
        }
        let y = self.me_outputs(me, &self.me_state_vector(), &u.to_vector());
        let v3 = |i: usize| Vector3::new(y[i], y[i + 1], y[i + 2]);
        Measurement {
            pos: v3(0),
            vel: v3(3),
            euler: v3(6),
            euler_rates: v3(9),
            body_rates: v3(12),
            produced,
            ground,
            wind: v3(19),
            airspeed: y[22],
        }
    }

    /// The continuous outputs ([`N_OUTPUTS`]) of the rigid body at the states `x` with the
    /// inputs `u`, in any scalar: the states' outputs plus the held noise sample, the thrusts,
    /// the wind at the vehicle and the airspeed (without noise). The yaw follows the continuous
    /// yaw (its turns are a constant).
    pub fn me_outputs<T: Real>(
        &self,
        me: &MeState,
        x: &SVector<T, N_STATES>,
        u: &SVector<T, N_INPUTS>,
    ) -> SVector<T, N_OUTPUTS> {
        let psi_c = match self.quad.dyn_ {
            Dynamics::RigidBody(_, c) => c,
            Dynamics::Paper(_) => 0.0,
        };
        let q = UnitQuaternion::new_unchecked(Quaternion::new(x[6], x[7], x[8], x[9]));
        let (phi, theta, psi) = q.euler_angles();
        let euler = Vector3::new(phi, theta, psi + k(turns_near(psi.to_subset_unchecked(), psi_c)));
        let (pos, vel, w) =
            (Vector3::new(x[0], x[1], x[2]), Vector3::new(x[3], x[4], x[5]), Vector3::new(x[10], x[11], x[12]));
        let wind = self.wind.at_gust(&pos, &Vector3::new(u[12], u[13], u[14]), x[17]);
        let mut y = SVector::<T, N_OUTPUTS>::zeros();
        for (j, part) in [pos, vel, euler, euler_rates_from_body(&euler, &w), w].iter().enumerate() {
            for i in 0..3 {
                y[3 * j + i] = part[i] + k(me.noise[3 * j + i]);
            }
        }
        let lagged = Vector4::new(x[13], x[14], x[15], x[16]);
        y.fixed_rows_mut::<4>(15).copy_from(&self.me_thrust_of(&lagged, u));
        y.fixed_rows_mut::<3>(19).copy_from(&wind);
        y[22] = norm(&(vel - wind));
        y
    }

    /// The Jacobian of the right-hand side and of the outputs at the states and inputs now,
    /// along the direction (`dx` of the states, `du` of the inputs): (J_f, J_y) (dx, du), exact
    /// (forward-mode automatic differentiation of the same equations, dual numbers). Where a
    /// branch decides (a clamped rotor, the ground, the lag's direction), the derivative is the
    /// branch's in force now.
    pub fn me_jvp(
        &self,
        me: &MeState,
        u: &Inputs,
        dx: &SVector<f64, N_STATES>,
        du: &SVector<f64, N_INPUTS>,
    ) -> (SVector<f64, N_STATES>, SVector<f64, N_OUTPUTS>) {
        let (x, u) = (self.me_state_vector(), u.to_vector());
        let xd = SVector::<Dual64, N_STATES>::from_fn(|i, _| Dual64::new(x[i], dx[i]));
        let ud = SVector::<Dual64, N_INPUTS>::from_fn(|i, _| Dual64::new(u[i], du[i]));
        let f = self.me_rhs(me, &xd, &ud);
        let y = if self.me_rigid() { self.me_outputs(me, &xd, &ud) } else { SVector::zeros() };
        (f.map(|v| v.eps), y.map(|v| v.eps))
    }

    /// Whether the plant integrates the rigid body (the states exist).
    pub fn me_rigid(&self) -> bool {
        rigid(&self.quad.dyn_).is_some()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::{SimConfig, MAX_SUBSTEP};
    use crate::{ModelKind, Vehicle};

    fn config(z0: f64) -> SimConfig {
        SimConfig {
            vehicle: Vehicle::default(),
            kind: ModelKind::RigidBody,
            f_max: 3.985,
            thrust_limits: true,
            motor_tau: 0.0,
            rotor_reaction: true,
            pos0: Vector3::new(0.0, 0.0, z0),
            psi0: 0.3,
            ground: true,
            crash_speed: 1.0,
            fault: (0, 0.0, 1.0),
            noise: [0.0; 4],
            seed: 1,
            max_substeps: 1000,
        }
    }

    fn inputs(cmd: [f64; 4]) -> Inputs {
        Inputs { cmd: Vector4::from(cmd), ..Default::default() }
    }

    /// One classical RK4 step of the Model Exchange right-hand side (the states set and read
    /// back as an importer's solver does).
    fn rk4_me(sim: &mut Sim, me: &MeState, u: &Inputs, t: f64, h: f64) {
        let mut x = [0.0; N_STATES];
        sim.me_states(&mut x);
        let f = |sim: &mut Sim, x: &[f64; N_STATES], t: f64| {
            let mut d = [0.0; N_STATES];
            sim.me_set_states(x);
            sim.me_derivatives(me, u, t, &mut d);
            d
        };
        let add = |x: &[f64; N_STATES], d: &[f64; N_STATES], a: f64| std::array::from_fn(|i| x[i] + a * d[i]);
        let k1 = f(sim, &x, t);
        let k2 = f(sim, &add(&x, &k1, h / 2.0), t + h / 2.0);
        let k3 = f(sim, &add(&x, &k2, h / 2.0), t + h / 2.0);
        let k4 = f(sim, &add(&x, &k3, h), t + h);
        let y: [f64; N_STATES] =
            std::array::from_fn(|i| x[i] + (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]) * (h / 6.0));
        sim.me_set_states(&y);
    }

    #[test]
    fn a_command_jump_reacts_on_the_yaw_rate_as_in_co_simulation() {
        let hover = Vehicle::default().hover_thrust();
        let (first, jump) = ([hover; 4], [hover + 0.4, hover - 0.3, hover + 0.2, hover - 0.1]);
        let mut cs = Sim::new(&config(1.0)).unwrap();
        let none = Vector4::zeros();
        cs.advance(&Vector4::from(first), &none, &none, 1e-3, |_| {}).unwrap();
        cs.advance(&Vector4::from(jump), &none, &none, 1e-3, |_| {}).unwrap();
        let mut me_sim = Sim::new(&config(1.0)).unwrap();
        let mut me = MeState::new(1e-3);
        let (u0, u1) = (inputs(first), inputs(jump));
        me_sim.me_update(&mut me, &u0, 0.0, |_| {}).unwrap();
        rk4_me(&mut me_sim, &me, &u0, 0.0, 1e-3);
        let up = me_sim.me_update(&mut me, &u1, 1e-3, |_| {}).unwrap();
        assert_eq!(up.next_event, Some(1e-3 + MAX_SUBSTEP), "the reaction ends at a time event");
        assert!(me.reaction != 0.0);
        rk4_me(&mut me_sim, &me, &u1, 1e-3, 1e-3);
        let (a, b) = (cs.quad.dyn_.outputs(), me_sim.quad.dyn_.outputs());
        assert!(b.body_rates[2].abs() > 1e-3, "the jump spun the body: r = {}", b.body_rates[2]);
        assert!((a.body_rates - b.body_rates).norm() < 1e-12, "{} vs {}", a.body_rates, b.body_rates);
        assert!((a.pos - b.pos).norm() < 1e-15 && (a.euler - b.euler).norm() < 1e-12);
    }

    #[test]
    fn a_touchdown_too_fast_is_a_crash_and_stops_the_derivatives() {
        let mut sim = Sim::new(&config(1.0)).unwrap();
        let mut me = MeState::new(1e-3);
        let u = inputs([0.0; 4]);
        sim.me_update(&mut me, &u, 0.0, |_| {}).unwrap();
        let (mut z, mut t) = ([0.0; N_INDICATORS], 0.0);
        while {
            sim.me_indicators(&u, &mut z);
            z[0] > 0.0
        } {
            rk4_me(&mut sim, &me, &u, t, 1e-3);
            t += 1e-3;
        }
        assert!((t - (2.0f64 / 9.81).sqrt()).abs() < 2e-3, "{t}");
        let mut events = Vec::new();
        sim.me_update(&mut me, &u, t, |e| events.push(e)).unwrap();
        assert!(matches!(events[..], [SimEvent::Touchdown { crashed: true, .. }]), "{events:?}");
        assert!(sim.quad.ground.crashed && sim.quad.dyn_.pos()[2] == 0.0);
        let mut d = [1.0; N_STATES];
        sim.me_derivatives(&me, &u, t, &mut d);
        assert!(d.iter().all(|x| *x == 0.0));
    }

    #[test]
    fn resting_on_the_ground_until_the_lift_beats_the_weight() {
        let mut sim = Sim::new(&config(0.0)).unwrap();
        let mut me = MeState::new(1e-3);
        let hover = Vehicle::default().hover_thrust();
        let (low, high) = (inputs([0.9 * hover; 4]), inputs([1.1 * hover; 4]));
        sim.me_update(&mut me, &low, 0.0, |_| {}).unwrap();
        let mut d = [1.0; N_STATES];
        sim.me_derivatives(&me, &low, 0.0, &mut d);
        assert!(d.iter().all(|x| *x == 0.0), "at rest");
        let mut z = [0.0; N_INDICATORS];
        sim.me_indicators(&low, &mut z);
        assert!(z[1] < 0.0);
        sim.me_indicators(&high, &mut z);
        assert!(z[1] > 0.0, "the lift-off indicator rises through 0");
        sim.me_derivatives(&me, &high, 0.0, &mut d);
        assert!(d[5] > 0.0, "it lifts off as soon as the lift beats the weight");
        sim.me_update(&mut me, &high, 0.0, |_| {}).unwrap();
        assert!(!sim.quad.ground.on_ground);
    }

    /// A plant with every continuous effect on: the lag (slower braking), the reaction torque,
    /// a partial fault acting, rotor and parasitic drag, a sheared mean wind and a gust under
    /// way; the random state of `case` (in the air, away from the branches: the lag's direction,
    /// the rotor limits, theta = +-90 degrees) and its inputs.
    fn random_case(rng: &mut rand_chacha::ChaCha8Rng) -> (Sim, MeState, SVector<f64, N_STATES>, Inputs) {
        use rand_distr::Uniform;
        let mut r = |a: f64, b: f64| Uniform::new(a, b).unwrap().sample(&mut *rng);
        let c = SimConfig { motor_tau: 0.02, fault: (2, 0.0, 0.4), ..config(5.0) };
        let env = crate::sim::Environment {
            wind_speed: 6.0,
            wind_from: 0.7,
            wind_shear: true,
            gust_amplitude: 3.0,
            gust_length: 20.0,
            gust_hold: 5.0,
            gust_from: 2.0,
            gust_elevation: 0.3,
            gust_start: 0.0,
            rotor_drag: Vector3::new(0.29, 0.29, 0.57),
            parasitic_drag: Vector3::new(0.009, 0.009, 0.018),
            motor_tau_down: 0.04,
            ..Default::default()
        };
        let mut sim = Sim::with_environment(&c, &env).unwrap();
        let mut me = MeState::new(1e-3);
        sim.me_update(&mut me, &inputs([1.6; 4]), 0.0, |_| {}).unwrap();
        assert!(sim.fault_active && me.gust_started);
        loop {
            let mut x = SVector::<f64, N_STATES>::zeros();
            for i in 0..3 {
                x[i] = r(-5.0, 5.0);
                x[3 + i] = r(-8.0, 8.0);
                x[10 + i] = r(-3.0, 3.0);
                me.noise[i] = r(-0.01, 0.01);
            }
            x[2] = r(1.0, 40.0);
            let q = nalgebra::UnitQuaternion::from_euler_angles(r(-1.0, 1.0), r(-1.2, 1.2), r(-3.2, 3.2));
            let scale = r(0.97, 1.03); // the solver does not keep the norm
            for (i, v) in q.coords.iter().enumerate() {
                x[[7, 8, 9, 6][i]] = scale * v;
            }
            let u = Inputs {
                cmd: Vector4::from_fn(|_, _| r(0.1, 3.9)),
                loss: Vector4::from_fn(|_, _| r(0.0, 0.5)),
                offset: Vector4::from_fn(|_, _| r(0.0, 0.2)),
                wind: Vector3::from_fn(|_, _| r(-3.0, 3.0)),
            };
            for i in 0..4 {
                x[13 + i] = r(0.1, 3.9);
            }
            x[17] = r(0.0, 60.0);
            sim.me_set_states(x.as_slice());
            let raw = (Vector4::repeat(1.0) - sim.me_loss(&u.loss)).component_mul(&x.fixed_rows::<4>(13)) - u.offset;
            let far = (0..4).all(|i| (u.cmd[i] - x[13 + i]).abs() > 0.05 && raw[i] > 0.02 && raw[i] < 3.96);
            if far {
                if let Dynamics::RigidBody(_, psi_c) = &mut sim.quad.dyn_ {
                    *psi_c = q.euler_angles().2;
                }
                return (sim, me, x, u);
            }
        }
    }

    #[test]
    fn the_jacobian_matches_central_differences_at_100_random_states_and_inputs() {
        use rand_chacha::rand_core::SeedableRng;
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(33);
        let (mut worst, mut nonzero) = (0.0f64, 0usize);
        for case in 0..100 {
            let (sim, me, x, u) = random_case(&mut rng);
            let u0 = u.to_vector();
            let eval = |x: &SVector<f64, N_STATES>, u: &SVector<f64, N_INPUTS>| {
                let (f, y) = (sim.me_rhs(&me, x, u), sim.me_outputs(&me, x, u));
                SVector::<f64, { N_STATES + N_OUTPUTS }>::from_fn(
                    |i, _| if i < N_STATES { f[i] } else { y[i - N_STATES] },
                )
            };
            for j in 0..N_STATES + N_INPUTS {
                let (mut dx, mut du) = (SVector::<f64, N_STATES>::zeros(), SVector::<f64, N_INPUTS>::zeros());
                let (x_j, h) = if j < N_STATES {
                    (x[j], 1e-6 * x[j].abs().max(1.0))
                } else {
                    (u0[j - N_STATES], 1e-6 * u0[j - N_STATES].abs().max(1.0))
                };
                let _ = x_j;
                if j < N_STATES {
                    dx[j] = 1.0
                } else {
                    du[j - N_STATES] = 1.0
                }
                let (jf, jy) = sim.me_jvp(&me, &u, &dx, &du);
                let fd = (eval(&(x + dx * h), &(u0 + du * h)) - eval(&(x - dx * h), &(u0 - du * h))) / (2.0 * h);
                let ad = SVector::<f64, { N_STATES + N_OUTPUTS }>::from_fn(|i, _| {
                    if i < N_STATES {
                        jf[i]
                    } else {
                        jy[i - N_STATES]
                    }
                });
                let scale = fd.amax().max(1.0);
                let err = (ad - fd).amax() / scale;
                worst = worst.max(err);
                nonzero += ad.iter().filter(|v| **v != 0.0).count();
                assert!(err < 1e-6, "case {case}, known {j}: AD {ad} vs central differences {fd} (relative {err:e})");
            }
        }
        // Every state and input acts on something: a Jacobian of zeros would pass trivially.
        assert!(nonzero > 100 * 150, "only {nonzero} non-zero entries; worst relative error {worst:e}");
    }

    #[test]
    fn the_paper_model_and_turbulence_are_co_simulation_only() {
        let c = SimConfig { kind: ModelKind::Paper, ..config(1.0) };
        let mut sim = Sim::new(&c).unwrap();
        let e = sim.me_update(&mut MeState::new(1e-3), &inputs([0.0; 4]), 0.0, |_| {}).unwrap_err();
        assert!(e.contains("model = 1"), "{e}");
        let env = crate::sim::Environment { turbulence_w20: 7.72, ..Default::default() };
        let mut sim = Sim::with_environment(&config(1.0), &env).unwrap();
        let e = sim.me_update(&mut MeState::new(1e-3), &inputs([0.0; 4]), 0.0, |_| {}).unwrap_err();
        assert!(e.contains("turbulence_w20"), "{e}");
    }
}
