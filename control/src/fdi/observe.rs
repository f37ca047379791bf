//! The observe stage: the fault estimates of one tick. The tick starts with `correct` (the
//! observer of eq. 19, the equivalent output injection and the step residuals corrected with the
//! measurement, and the torque estimate of the loss of effectiveness) and ends with `predict`
//! (the motor model, the observer and the step residuals over the next interval, with the
//! command the plant holds over it, which may be this tick's). Both halves live here: between
//! them the tick decides the command `predict` needs.

use nalgebra::{Vector3, Vector4};
use quad_model::dynamics::known_accelerations;
use quad_model::motor::lag_towards;

use super::{body_fault, known_term, lost_thrust, torque_loe, torque_loe_rp, BodyFrame, Correction, StepResidual, V8};
use crate::config::{Config, Gains};
use crate::design::Design;
use crate::io::{Inputs, Sample};
use crate::state::State;

/// Below this measured altitude [m] the vehicle may touch the ground (at z = 0, as the position
/// loop takes it): the observer models free flight, and a contact's reaction zeroes the body
/// rates its model says the rotors' torques give. In a gusty take-off that read as a total
/// loss on the ground (healthy campaign with wind, seed 8081: 5 of 136 flights in severe
/// turbulence, flagged at 0.07 to 0.44 s, below 0.04 m); diagnose::GROUND_CONFIRM.
pub const GROUND_BAND: f64 = 0.1;
/// Within GROUND_BAND and every body rate below this [rad/s], the vehicle rests on the ground:
/// a contact stops its rotation (the plant's zeroes the rates), so the estimates read the
/// ground's reaction, for as long as it rests (a landing in light wind bounced and flagged in
/// 37 of 40 flights). A vehicle free near the ground turns faster as soon as a rotor is lost.
pub const REST_RATE: f64 = 0.05;

/// What the start of a tick estimated.
#[derive(Clone, Copy, Debug)]
pub struct Observed {
    /// the thrust the rotors give if healthy over the interval that ends at this tick
    pub f_prod: Vector4<f64>,
    /// the rotors' residual speed of f_prod
    pub omega: f64,
    /// the known gyroscopic and drag accelerations of the rotation
    pub xi: Vector3<f64>,
    /// what the observer's prediction needs of its correction
    pub correction: Correction,
    /// eq. (5)'s lost thrust of each rotor
    pub f_o: Vector4<f64>,
    /// the torque estimate of each rotor's loss of effectiveness
    pub loe: Vector4<f64>,
    /// communication steps of 3 Ts and more: the step residual leads the diagnosis
    pub long_steps: bool,
    /// the measured altitude below GROUND_BAND: the estimates may read a ground contact
    pub near_ground: bool,
    /// near the ground and not turning (REST_RATE): the estimates read the ground's reaction
    pub resting: bool,
}

/// The observer's measurement y = [phi theta psi z phi' theta' psi' z'] (C = I8).
pub fn observer_y(inp: &Inputs) -> V8 {
    V8::from_column_slice(&[
        inp.euler[0],
        inp.euler[1],
        inp.euler[2],
        inp.pos[2],
        inp.euler_rates[0],
        inp.euler_rates[1],
        inp.euler_rates[2],
        inp.vel[2],
    ])
}

/// The start of a tick: the estimates corrected with the measurement `inp` (`fresh`: a new one).
/// f_prod, the thrust the rotors give if healthy over the interval ((k - 1) Ts, k Ts] that ends
/// at this tick, was modelled by `predict` at the end of the last tick.
pub fn correct(cfg: &Config, d: &Design, s: &mut State, g: &Gains, inp: &Inputs, fresh: bool) -> Observed {
    let v = &cfg.vehicle;
    let ts = cfg.ts;
    let f_prod = s.f_prod;
    if fresh {
        s.f_prod_sample = f_prod;
    }
    let omega = v.omega_r(&f_prod);
    let xi = known_accelerations(v, &inp.euler_rates, omega);
    let y = observer_y(inp);
    // Multi-rate fault estimate: the observer of eq. (19) corrects every tick (with the
    // measurement held between communication points, as before: its gains, 425 1/s in
    // roll, are beyond what a 20 ms sampling carries). Beside it the step residual
    // (fdi::StepResidual), twice: with the modelled produced thrust and with a lag longer by
    // LAG_DOUBT. Both are corrected here with the measurement and predicted at the end of the
    // tick with the command the plant holds next, which may be this tick's.
    if fresh {
        s.step_est.measured(&d.obs_gains, &y, s.step_ticks, ts);
        s.step_doubt.measured(&d.obs_gains, &y, s.step_ticks, ts);
        if s.step_ticks > 0 {
            s.last_step_ticks = s.step_ticks;
        }
        s.step_ticks = 0;
    }
    let (correction, f_eq) = s.observer.correct_injected(&d.obs_gains, &y, ts);
    s.f_eq = f_eq;
    // Eq. (5) and the torque estimate attribute the fault to rotors in the body frame.
    let frame = BodyFrame::new(&inp.euler, &inp.euler_rates);
    let body = |u: &Vector4<f64>, f: &Vector4<f64>| body_fault(v, &frame, omega, &xi, u, f);
    let f_o = lost_thrust(&d.alloc.e_inv, &body(&observer_input(d, &f_prod), &s.observer.f_hat));
    let long_steps = s.last_step_ticks >= 3;
    let loe = torque_estimate(cfg, d, s, g, &f_prod, long_steps, body);
    let near_ground = inp.pos[2] < GROUND_BAND;
    let resting = near_ground && inp.body_rates.amax() < REST_RATE;
    Observed { f_prod, omega, xi, correction, f_o, loe, long_steps, near_ground, resting }
}

/// The observer's input (U_phi, U_theta, U_psi, U_T) of the thrusts `f`.
fn observer_input(d: &Design, f: &Vector4<f64>) -> Vector4<f64> {
    let w = d.alloc.wrench(f);
    Vector4::new(w[1], w[2], w[3], w[0])
}

/// The torque estimate of the loss of effectiveness: from the injection at short steps (in the
/// body frame, fdi::body_fault), from the step residual at communication steps of 3 Ts and more.
fn torque_estimate(
    cfg: &Config,
    d: &Design,
    s: &State,
    g: &Gains,
    f_prod: &Vector4<f64>,
    long_steps: bool,
    body: impl Fn(&Vector4<f64>, &Vector4<f64>) -> Vector4<f64>,
) -> Vector4<f64> {
    if long_steps {
        // At long steps from roll and pitch alone (fdi::torque_loe_rp: the yaw channel's model
        // errors read as equal losses of two opposite rotors), over no less than half the hover
        // thrust (a rotor commanded near zero gives too little for a ratio: its torque errors
        // would read as large losses). A loss shows whatever the lag; what a lag the model lacks
        // (a lag not told, or longer than told) reads as a loss under one hypothesis only: the
        // smaller reading counts.
        let floor = 0.5 * cfg.vehicle.hover_thrust();
        // Each over the thrust its rotor was modelled to give over the step the residual is of.
        // The residual is of eq. (1)'s Euler rows: in the body frame (fdi::body_fault) under
        // the step's mean input, at this measurement's attitude and rates.
        let loe = |r: &StepResidual| {
            torque_loe_rp(&d.alloc.e, &body(&observer_input(d, &r.f_mean), &r.f_step), &r.f_mean, floor)
        };
        loe(&s.step_est).zip_map(&loe(&s.step_doubt), f64::min)
    } else {
        // The injection reads the fault as what the input the model assumes leaves
        // unexplained: under the doubted lag it reads it shifted by the difference of the
        // two inputs (the observer's input order U_phi, U_theta, U_psi, U_T).
        let fd = s.f_prod_doubt;
        let (u_obs, u_doubt) = (observer_input(d, f_prod), observer_input(d, &fd));
        let f_doubt = s.f_eq + u_obs - u_doubt;
        let a = torque_loe(&d.alloc.e, &body(&u_obs, &s.f_eq), f_prod, g.rule.cmd_floor);
        let b = torque_loe(&d.alloc.e, &body(&u_doubt, &f_doubt), &fd, g.rule.cmd_floor);
        a.zip_map(&b, f64::min)
    }
}

/// The end of a tick: the motor model, the observer and the step residuals over the next
/// interval (k Ts, (k + 1) Ts], with the command the plant holds over it: this tick's if it
/// answers the measurement (`f_cmd`), else the step's (`applied`, set by `advance`). Through the
/// lag (exact for a held command, the plant's own discretisation) this is the thrust the rotors
/// give if healthy.
pub fn predict(
    cfg: &Config,
    d: &Design,
    s: &mut State,
    g: &Gains,
    inp: &Inputs,
    how: Sample,
    f_cmd: &Vector4<f64>,
    obs: &Observed,
    probing: bool,
) {
    let c = &obs.correction;
    let (p, ts) = (cfg, cfg.ts);
    let v = &p.vehicle;
    let next = if how == Sample::Answered { *f_cmd } else { s.applied };
    s.applied = next;
    // The rotors' speeds follow the thrust they give: a rotor handled as failed at what is
    // left of it (the plant's loss scales the thrust, and its speed with it).
    let left = s.thrust_left(g);
    // (healthy, every rotor at 1: f times left is f, bit for bit, and its speed the one the
    // start of the tick had from the same thrust)
    let whole = left == Vector4::repeat(1.0);
    let omega_before = if whole { obs.omega } else { v.omega_r(&s.f_prod.component_mul(&left)) };
    s.f_prod = if p.motor_tau > 0.0 { lag_towards(&s.f_prod, &next, d.lags.motor) } else { next };
    s.f_prod_doubt = lag_towards(&s.f_prod_doubt, &next, d.lags.doubt);
    // The model of what the rotors give, the probed rotor left out (its probe is a question).
    let f = if probing { s.f_prod.component_mul(&left) } else { s.f_prod };
    // The reaction of the modelled speed change on the body, -J_m dOmega/dt about z (a jump
    // when the lag is not told: the plant spreads the same impulse over its own lag).
    let omega = v.omega_r(&f);
    let reaction = if p.rotor_reaction {
        let omega_left = if whole { omega } else { v.omega_r(&f.component_mul(&left)) };
        -v.j_m * (omega_left - omega_before) / ts
    } else {
        0.0
    };
    let w = d.alloc.wrench(&f);
    let u = Vector4::new(w[1], w[2], w[3], w[0]);
    let xi = known_accelerations(v, &inp.euler_rates, omega);
    let mut delta = known_term(v, &xi, &inp.euler, inp.vel[2], w[0]);
    delta[2] += reaction / v.iz;
    // (f_mean stays over the modelled command: the ratio is of what the probe asked)
    s.step_est.predict(&d.obs_gains, &s.f_prod, &u, &delta, ts);
    let fd = if probing { s.f_prod_doubt.component_mul(&left) } else { s.f_prod_doubt };
    let wd = d.alloc.wrench(&fd);
    let u_doubt = Vector4::new(wd[1], wd[2], wd[3], wd[0]);
    s.step_doubt.predict(&d.obs_gains, &s.f_prod_doubt, &u_doubt, &delta, ts);
    s.step_ticks = s.step_ticks.saturating_add(1);
    s.observer.predict(&d.obs_gains, c, &u, &delta, ts);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing;

    #[test]
    fn at_long_steps_the_step_residual_of_a_tilted_turn_reads_the_loss_on_its_rotor() {
        let cfg = testing::config();
        let (g, d) = (testing::gains(&cfg), testing::design());
        let v = &cfg.vehicle;
        let mut s = State::new(&cfg, &g, &testing::hover());
        // rotor 3 lost over a step at a turbulent cruise's attitude and rates
        let (e, de, omega) = (Vector3::new(0.53, -0.31, 1.0), Vector3::new(4.0, -3.5, -1.5), 300.0);
        let f = Vector4::repeat(2.4);
        let mut left = f;
        left[2] = 0.0;
        let (u, tau) = (observer_input(d, &f), observer_input(d, &left));
        let read = testing::euler_reading(v, &e, &de, omega, &tau, &u);
        for r in [&mut s.step_est, &mut s.step_doubt] {
            (r.f_step, r.f_mean) = (read, f);
        }
        let xi = known_accelerations(v, &de, omega);
        let frame = BodyFrame::new(&e, &de);
        let body = |u: &Vector4<f64>, f: &Vector4<f64>| body_fault(v, &frame, omega, &xi, u, f);
        let loe = torque_estimate(&cfg, d, &s, &g, &f, true, body);
        // (from roll and pitch alone the opposite rotor reads the loss as a gain)
        assert!((loe - Vector4::new(-1.0, 0.0, 1.0, 0.0)).norm() < 1e-9, "{loe}");
        // Read in Euler rates the same residual is a partial loss (below the long steps' total
        // level 0.95: four rotors, not the spin mode) and a healthy rotor reads past
        // partial_level.
        let euler = torque_loe_rp(&d.alloc.e, &read, &f, 0.5 * v.hover_thrust());
        assert!(euler[2] < 0.8 && euler[1] > g.partial.level, "{euler}");
    }

    #[test]
    fn hovering_on_the_modelled_thrust_reads_no_loss() {
        let cfg = testing::config();
        let (g, d, inp) = (testing::gains(&cfg), testing::design(), testing::hover());
        let mut s = State::new(&cfg, &g, &inp);
        for _ in 0..200 {
            let obs = correct(&cfg, d, &mut s, &g, &inp, true);
            let f = s.f_prod;
            predict(&cfg, d, &mut s, &g, &inp, Sample::Answered, &f, &obs, false);
        }
        let obs = correct(&cfg, d, &mut s, &g, &inp, true);
        assert!(!obs.long_steps);
        assert!(obs.loe.amax() < 1e-9 && obs.f_o.amax() < 1e-9, "loe {:?}, f_o {:?}", obs.loe, obs.f_o);
        assert_eq!((s.step_ticks, s.last_step_ticks), (0, 1));
    }

    #[test]
    fn a_held_tick_predicts_with_the_command_the_plant_holds() {
        let cfg = testing::config();
        let (g, d, inp) = (testing::gains(&cfg), testing::design(), testing::hover());
        let mut s = State::new(&cfg, &g, &inp);
        let held = s.applied;
        let obs = correct(&cfg, d, &mut s, &g, &inp, true);
        // (no lag: the modelled thrust is the command held)
        predict(&cfg, d, &mut s, &g, &inp, Sample::Held, &Vector4::zeros(), &obs, false);
        assert_eq!((s.applied, s.f_prod), (held, held));
        predict(&cfg, d, &mut s, &g, &inp, Sample::Answered, &Vector4::zeros(), &obs, false);
        assert_eq!((s.applied, s.f_prod), (Vector4::zeros(), Vector4::zeros()));
        assert_eq!(s.step_ticks, 2);
    }
}
