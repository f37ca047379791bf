//! quadftc: fault diagnosis and fault-tolerant control of a quadcopter after Nguyen and Hong,
//! "Fault Diagnosis and Fault-Tolerant Control Scheme for Quadcopter UAVs with a Total Loss of
//! Actuator", Energies 2019, 12(6), 1139.
//!
//! The controller is a [`Design`] built once from its [`Config`], a plain [`State`] (what an
//! FMU state holds), and [`Controller::tick`], a sequence of stages, each in the module named
//! for its job:
//! - measure ([`measured`]) and observe ([`fdi::observe`]: the observer of Section 3.1 and the
//!   step residuals, corrected at the start of the tick and predicted at its end),
//! - diagnose ([`fdi::diagnose`]), supervise ([`supervisor::supervise`]) and the spin mode's
//!   probe ([`fdi::probe`]),
//! - references ([`control::references`]), the position law and set-points
//!   ([`control::position`], 3.3), the attitude law ([`control::attitude`], 3.2) or the spin
//!   mode ([`control::spin`]) and its planned transition ([`control::plan`]),
//! - allocate ([`allocation`], eq. 2, 3.4).

#![forbid(unsafe_code)]
// The numerical functions take the scalars of their equation as they stand in the paper.
#![allow(clippy::too_many_arguments)]

pub mod allocation;
pub mod config;
pub mod control;
pub mod design;
pub mod fdi;
pub mod io;
pub mod plausibility;
pub mod state;
pub mod supervisor;
#[cfg(test)]
mod testing;

use std::sync::Arc;

use nalgebra::{Vector3, Vector4};
use quad_model::kinematics::body_from_euler_rates;
use serde::{Deserialize, Serialize};

pub use config::{
    Config, Gains, PartialRule, LAG_DOUBT, MOTOR_LEAD, PARTIAL_CONFIRM_STEPS, UNTOLD_R_MIN, UNTOLD_R_TORQUE,
};
pub use control::attitude::{delayed_gains, ATT_DELAY_MARGIN, YAW_REACTION_MARGIN};
pub use control::references::{four_rotor_heading, YAW_RESUME_RATE};
pub use control::wrap_pi;
pub use design::{filter_scale, Design, LagFactors};
pub use fdi::observer_y;
pub use io::{Event, Heading, Inputs, Outputs, Sample};
pub use state::State;
pub use supervisor::{
    SPIN_EXTRA_ETA_MIN, SPIN_EXTRA_MARGIN, SPIN_EXTRA_SETTLE, SPIN_EXTRA_SHARE, SPIN_PROBE_ETA_MIN, SPIN_PROBE_WAIT,
    SPIN_PROBE_WINDOW,
};

use control::{attitude, plan, position, references, spin};
use fdi::observe;

/// The controller: its configuration, the design built from it, and its state. Serialized as
/// the configuration and the state; the design is rebuilt from the configuration when restored.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "Stored")]
pub struct Controller {
    cfg: Config,
    #[serde(skip_serializing)]
    design: Arc<Design>,
    pub state: State,
}

/// What a serialized controller holds.
#[derive(Deserialize)]
struct Stored {
    cfg: Config,
    state: State,
}

impl TryFrom<Stored> for Controller {
    type Error = String;
    fn try_from(s: Stored) -> Result<Self, String> {
        Ok(Controller { design: Arc::new(Design::new(&s.cfg)?), cfg: s.cfg, state: s.state })
    }
}

/// The inputs with the heading made continuous (`heading`) and the body rates the
/// configuration asks for (the measure stage).
pub fn measured(cfg: &Config, heading: &mut Heading, inp: &Inputs) -> Inputs {
    let psi = heading.continuous(inp.euler[2]);
    let inp = if psi == inp.euler[2] {
        *inp
    } else {
        Inputs { euler: Vector3::new(inp.euler[0], inp.euler[1], psi), ..*inp }
    };
    if cfg.body_rates_from_euler {
        Inputs { body_rates: body_from_euler_rates(&inp.euler, &inp.euler_rates), ..inp }
    } else {
        inp
    }
}

impl Controller {
    /// A controller at rest, with everything derived from the configuration computed, after
    /// its first tick (tick 0, at the start time).
    pub fn new(cfg: Config, g: &Gains, inp: &Inputs) -> Result<Self, String> {
        let design = Arc::new(Design::new(&cfg)?);
        let inp = &measured(&cfg, &mut Heading::new(inp.euler[2]), inp);
        let mut c = Controller { cfg, design, state: State::new(&cfg, g, inp) };
        c.tick(g, inp, Sample::Answered);
        c.state.answered = true;
        Ok(c)
    }

    /// The fixed configuration.
    pub fn cfg(&self) -> &Config {
        &self.cfg
    }

    /// What the configuration determines (built once, at initialization).
    pub fn design(&self) -> &Design {
        &self.design
    }

    /// The outputs of the last tick.
    pub fn out(&self) -> &Outputs {
        &self.state.out
    }

    /// The tick at the current communication point, with its new measurement `inp` (once per
    /// point; None if it has run, or if no tick lies within Ts of the point). Called when the
    /// master reads the outputs after setting the inputs (direct feedthrough): the command
    /// answers the measurement of its own point, and the plant holds it over the step.
    pub fn answer(&mut self, g: &Gains, inp: &Inputs) -> Option<(u64, Event)> {
        self.sample(g, inp, Sample::Answered)
    }

    fn sample(&mut self, g: &Gains, inp: &Inputs, how: Sample) -> Option<(u64, Event)> {
        if self.state.answered {
            return None;
        }
        self.state.answered = true;
        // The first tick at or after the point, if it lies within Ts of it (at steps shorter
        // than Ts it may have run already).
        if self.ticks_before(self.state.elapsed + self.cfg.ts) <= self.state.ticks {
            return None;
        }
        self.state.ticks += 1;
        Some((self.state.ticks, self.tick(g, inp, how)))
    }

    /// The number of the last tick strictly before time `t` since the start, with a tolerance
    /// that does not grow with the absolute time (a step meant to end on a tick does, whatever
    /// the float sums of h).
    fn ticks_before(&self, t: f64) -> u64 {
        let x = t / self.cfg.ts;
        ((x - 1e-6 - 1e-12 * x).ceil() - 1.0).max(0.0) as u64
    }

    /// Advances the controller over a communication step of length `h` with the inputs `inp`
    /// of its start held and the plant holding `held` (the command the master read last): the
    /// tick at the start with the new measurement (unless `answer` ran it), then a tick at every
    /// k Ts (since the start) strictly within the step; the one at its end is the next point's.
    /// Refuses, before any work, a step that would need more than `max_step_ticks` ticks.
    /// `gains` is called only if a tick runs (an answered 1 ms step runs none).
    /// `on_event(k, event)` reports what tick k detected.
    pub fn advance(
        &mut self,
        gains: impl FnOnce() -> Gains,
        inp: &Inputs,
        h: f64,
        held: &Vector4<f64>,
        mut on_event: impl FnMut(u64, Event),
    ) -> Result<(), String> {
        let ts = self.cfg.ts;
        let end = self.state.elapsed + h;
        if !(h.is_finite() && h >= 0.0 && (end / ts).is_finite()) {
            return Err(format!("the step h = {h} is not a finite non-negative time"));
        }
        let last = self.ticks_before(end);
        let n = last.saturating_sub(self.state.ticks);
        if n > self.cfg.max_step_ticks {
            return Err(format!(
                "the step h = {h} s needs {n} ticks of Ts = {ts} s, more than max_step_ticks = {}",
                self.cfg.max_step_ticks
            ));
        }
        self.state.applied = *held;
        if !self.state.answered || self.state.ticks < last {
            let g = &gains();
            // A measurement not answered: its tick runs now, but the plant already holds the
            // command read before it.
            if let Some((k, ev)) = self.sample(g, inp, Sample::Late) {
                on_event(k, ev);
            }
            while self.state.ticks < last {
                self.state.ticks += 1;
                let ev = self.tick(g, inp, Sample::Held);
                on_event(self.state.ticks, ev);
            }
        }
        self.state.elapsed = end;
        self.state.answered = false;
        Ok(())
    }

    /// Why a restored controller state is not one this controller can continue from (the
    /// design is built from the configuration, so only the state can be inconsistent).
    pub fn check(&self) -> Result<(), String> {
        self.cfg.vehicle.check()?;
        let ts = self.cfg.ts;
        if !(ts.is_finite() && ts > 0.0) {
            return Err(format!("Ts = {ts} is not a positive number"));
        }
        self.state.check(&self.cfg, &self.design)
    }

    /// Whether four rotors, one of them at effectiveness `eta`, can hold the vehicle
    /// (State::holds).
    pub fn holds(&self, g: &Gains, eta: f64) -> bool {
        State::holds(&self.cfg, g, eta)
    }

    /// The fraction of its thrust each rotor gives as the supervisor handles it (State::thrust_left).
    pub fn thrust_left(&self, g: &Gains) -> Vector4<f64> {
        self.state.thrust_left(g)
    }

    /// The thrust the rotors can give at zero roll and pitch torque (State::thrust_available).
    pub fn thrust_available(&self, g: &Gains) -> f64 {
        self.state.thrust_available(&self.cfg, g)
    }

    /// One controller tick (sample time Ts); `how`: whether `inp` is a new measurement (taken
    /// at this tick) and whether this tick's command is the one the plant will hold.
    pub fn tick(&mut self, g: &Gains, inp: &Inputs, how: Sample) -> Event {
        let (cfg, d, s) = (&self.cfg, &*self.design, &mut self.state);
        let t = s.ticks as f64 * cfg.ts;
        let fresh = how != Sample::Held;
        let inp = &measured(cfg, &mut s.heading, inp);
        // The references as flown: raw jumps shaped to what the vehicle can follow.
        let shaped = if cfg.shape_references { s.shaper.shape(&g.shape, &d.reach, inp, fresh, cfg.ts) } else { *inp };
        if let Some((var, value)) = s.shaper.ff.first {
            s.plausibility.feed_forward(var, value);
        }
        let inp = &shaped;
        let obs = observe::correct(cfg, d, s, g, inp, fresh);
        if fresh && s.indicators.failed.is_none() {
            let (v, h) = (&cfg.vehicle, s.last_step_ticks.max(1) as f64 * cfg.ts);
            s.plausibility.measured(inp, h, obs.f_prod.sum(), v.m, v.g, !cfg.body_rates_from_euler);
        }
        let (flagged, doubt) = fdi::diagnose(cfg, d, s, g, &obs, fresh, t);
        let event = match supervisor::supervise(cfg, d, s, g, &obs, flagged, t) {
            Event::None => doubt,
            ev => ev,
        };
        fdi::probe::learn(cfg, d, s, inp, &obs.f_prod, t, fresh);
        let (reconf, partial) = (s.supervisor.reconfigured(), s.supervisor.partial());
        let handled = reconf.is_some() || partial.is_some();
        let refs = references::landing(&mut s.landing, g.land_rate, inp, t, cfg.land_after_fault && handled);
        let sp = position::set_points(cfg, d, s, g, inp, &refs, partial);
        // The spin mode (ftc_mode 2 after a total loss), or the attitude loops and eq. (2) or
        // (56) or the four-rotor allocation.
        let spin_j = reconf.filter(|_| d.regime.spin_ftc);
        let (u, raw) = match spin_j {
            Some(j) => spin::fly(cfg, d, s, g, inp, &obs.f_prod, &sp, j, how, t),
            None => {
                let u = attitude::law(cfg, d, s, g, inp, &obs.xi, sp.u_t, reconf, partial);
                (u, allocation::allocate(cfg, d, s, g, &u, reconf, partial, inp.euler[2]))
            }
        };
        let probing = s.probing(d, t);
        let raw = plan::transition(cfg, d, s, g, inp, &sp, refs.r[2], raw, spin_j, how, t, probing);
        let (f_cmd, saturated) =
            allocation::command(cfg, d, s, g, raw, refs.touched_down, spin_j.is_some(), reconf, probing);
        observe::predict(cfg, d, s, g, inp, how, &f_cmd, &obs, probing);
        s.out = Outputs {
            f_cmd,
            u,
            phi_ref: sp.phi_d,
            theta_ref: sp.theta_d,
            f_o: obs.f_o,
            level: s.indicators.level,
            flag: s.indicators.flag,
            failed_rotor: s.supervisor.failed_rotor().map_or(0, |j| j as i32 + 1),
            ftc_active: handled,
            saturated,
            loe: obs.loe,
            ftc_state: if reconf.is_some() {
                2
            } else if partial.is_some() {
                1
            } else {
                0
            },
        };
        event
    }
}
