//! The controller's state: exactly what an FMU state holds to resume a flight bit for bit (the
//! design is rebuilt from the configuration).

use nalgebra::Vector4;
use serde::{Deserialize, Serialize};

use crate::config::{Config, Gains};
use crate::control::{plan, Asmc, PositionPid, SecondOrderFilter, Shaper};
use crate::design::Design;
use crate::fdi::{self, observer_y, Indicators, Observer, StepResidual};
use crate::io::{Heading, Inputs, Outputs};
use crate::supervisor::{self, FtcMode, Supervisor, SPIN_PROBE_WINDOW};

/// The controller's whole state (part of the FMU state).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct State {
    /// ticks run since the start (tick 0 runs at initialization)
    pub ticks: u64,
    /// time since the start reached by the last `advance` [s]: the sum of the steps, so that
    /// nothing depends on the absolute start time
    pub elapsed: f64,
    pub observer: Observer,
    pub indicators: Indicators,
    pub supervisor: Supervisor,
    pub pid: PositionPid,
    pub asmc: [Asmc; 3],
    /// set-point filters for phi_d, theta_d, psi_ref
    pub filt: [SecondOrderFilter; 3],
    /// clamped commands of the previous tick
    pub cmd_prev: Vector4<f64>,
    /// the command the plant holds over the current communication step (the last output at its
    /// start)
    pub applied: Vector4<f64>,
    /// modelled produced thrust of each rotor if healthy: `applied` through the motor lag
    pub f_prod: Vector4<f64>,
    /// f_prod at the last measurement (the state of the delayed spin design)
    pub f_prod_sample: Vector4<f64>,
    /// the fault as the observer's equivalent output injection
    pub f_eq: Vector4<f64>,
    /// the step-residual estimate with the modelled produced thrust (fdi::StepResidual)
    pub step_est: StepResidual,
    /// produced thrust under the doubted lag, motor_tau + LAG_DOUBT
    pub f_prod_doubt: Vector4<f64>,
    /// the step-residual estimate with f_prod_doubt
    pub step_doubt: StepResidual,
    /// ticks in the current and in the last complete communication step
    pub step_ticks: u32,
    pub last_step_ticks: u32,
    /// ticks each rotor's torque estimate has been above the partial-loss level
    pub partial_count: [u32; 4],
    /// ticks the four-rotor mode has not held the vehicle
    pub escalate_count: u32,
    /// four-rotor mode: the failed rotor's estimated remaining effectiveness (low-passed)
    pub eta: f64,
    /// four-rotor mode: the last tick's yaw torque could not be given
    pub yaw_given_up: bool,
    /// healthy vehicle: the last tick's yaw torque was cut at the rotors' limits
    /// (allocation::Allocation::tilt_first)
    pub yaw_cut: bool,
    /// rotor_reaction: the rotors' drag torque about z of the last command (the state of the
    /// yaw command's shaping filter)
    pub yaw_drag: f64,
    /// Spin mode entered from the four-rotor mode: the thrust [N] the partially failed rotor
    /// and its opposite each still give in it (0 after a total loss)
    pub spin_extra: f64,
    /// the tick of the current communication point has run (`answer`, or tick 0)
    pub answered: bool,
    /// emergency landing: altitude and time where the descent started
    pub landing: Option<(f64, f64)>,
    pub out: Outputs,
    /// the plant's mass as the altitude loop's integral gave it at the switch to the spin mode
    pub mass_at_switch: Option<f64>,
    /// the spin mode's probe of the failed rotor (`probing`)
    pub probe: fdi::Probe,
    /// the planned transition's last choice: the scale of the law's torque (control::plan)
    pub plan_scale: Option<f64>,
    /// the planned transition entered the tilted spin (latched: the spin mode's law is then the
    /// one about Schedule::planned_trims)
    pub plan_tilted: bool,
    /// the reference shaper (control::shape)
    pub shaper: Shaper,
    /// the measured heading made continuous (the measure stage)
    pub heading: Heading,
    /// the time of the last reading beyond what a rotor can lose (fdi::diagnose)
    pub implausible_at: Option<f64>,
    /// the plausibility checks of the inputs (plausibility)
    pub plausibility: crate::plausibility::Plausibility,
}

impl State {
    /// At rest, before tick 0, with the measurement `inp`.
    pub fn new(cfg: &Config, g: &crate::Gains, inp: &Inputs) -> Self {
        let hover = Vector4::repeat(cfg.vehicle.hover_thrust());
        let held = if cfg.thrust_limits { hover.map(|f| f.min(cfg.f_max)) } else { hover };
        // The heading set-point starts where the first tick's shaped reference is: a psi_ref away
        // from the heading at the start is a jump the shaper flies from the heading.
        let jump = cfg.shape_references && (inp.psi_ref - inp.euler[2]).abs() > g.shape.jump;
        let psi0 = if jump { inp.euler[2] } else { inp.psi_ref };
        State {
            ticks: 0,
            elapsed: 0.0,
            observer: Observer::new(&observer_y(inp)),
            indicators: Indicators::new(),
            supervisor: Supervisor::new(),
            pid: PositionPid::new(),
            asmc: [Asmc::new(&g.att[0]), Asmc::new(&g.att[1]), Asmc::new(&g.att[2])],
            filt: [SecondOrderFilter::new(0.0), SecondOrderFilter::new(0.0), SecondOrderFilter::new(psi0)],
            cmd_prev: held,
            applied: held,
            f_prod: held,
            f_prod_sample: held,
            f_eq: Vector4::zeros(),
            step_est: StepResidual::new(&observer_y(inp)),
            f_prod_doubt: held,
            step_doubt: StepResidual::new(&observer_y(inp)),
            step_ticks: 0,
            last_step_ticks: 0,
            partial_count: [0; 4],
            escalate_count: 0,
            eta: 1.0,
            yaw_given_up: false,
            yaw_cut: false,
            yaw_drag: 0.0,
            spin_extra: 0.0,
            answered: false,
            landing: None,
            out: Outputs::default(),
            mass_at_switch: None,
            probe: fdi::Probe::default(),
            plan_scale: None,
            plan_tilted: false,
            shaper: Shaper::default(),
            heading: Heading::new(inp.euler[2]),
            implausible_at: None,
            plausibility: Default::default(),
        }
    }

    /// Whether four rotors, one of them at effectiveness `eta`, can hold the vehicle: the
    /// thrust at zero roll and pitch torque, 2 F_max + 2 eta F_max (the failed rotor's opposite
    /// must match it), reaches (1 + margin) m g, and eta is at least eta_min (below it the roll or
    /// pitch authority around the failed rotor is too small: the spin mode).
    pub fn holds(cfg: &Config, g: &Gains, eta: f64) -> bool {
        let (v, r) = (&cfg.vehicle, &g.partial);
        eta >= r.eta_min && 2.0 * cfg.f_max * (1.0 + eta) >= (1.0 + r.margin) * v.m * v.g
    }

    /// Whether the spin mode probes the failed rotor at this tick: physical spin mode with
    /// partial losses on, nothing known of the rotor (armed at the switch; `spin_extra` 0),
    /// within SPIN_PROBE_WINDOW of the switch, and a pair short of SPIN_EXTRA_MARGIN (else there
    /// is nothing to gain).
    pub fn probing(&self, d: &Design, t: f64) -> bool {
        d.regime.can_probe
            && self.probe.armed
            && self.supervisor.reconfigured().is_some()
            && self.spin_extra == 0.0
            && t - self.supervisor.t_switch < SPIN_PROBE_WINDOW
    }

    /// The fraction of its thrust each rotor gives as the supervisor handles it: 0 for a rotor
    /// reconfigured around, the estimated effectiveness for one flown in the four-rotor mode.
    pub fn thrust_left(&self, g: &Gains) -> Vector4<f64> {
        let mut left = Vector4::repeat(1.0);
        if let Some(j) = self.supervisor.reconfigured() {
            left[j] = if self.spin_extra > 0.0 { self.eta } else { 0.0 };
        } else if let Some(j) = self.supervisor.partial() {
            left[j] = self.eta.max(g.partial.eta_min).clamp(0.0, 1.0);
        }
        left
    }

    /// The thrust the rotors can give at zero roll and pitch torque as the supervisor handles
    /// them (N): 4 F_max healthy, 2 F_max (1 + eta) in the four-rotor mode, the pair and the
    /// opposite's share in the spin mode, the pair under eq. (56); unbounded without limits.
    pub fn thrust_available(&self, cfg: &Config, g: &Gains) -> f64 {
        let p = cfg;
        if !p.thrust_limits {
            return f64::INFINITY;
        }
        match (self.supervisor.reconfigured(), self.supervisor.partial()) {
            (Some(_), _) if p.ftc == FtcMode::Spin => (2.0 + p.opposite_fraction) * p.f_max + 2.0 * self.spin_extra,
            (Some(_), _) => 2.0 * p.f_max,
            (None, Some(j)) => 2.0 * p.f_max * (1.0 + self.thrust_left(g)[j]),
            (None, None) => 4.0 * p.f_max,
        }
    }

    /// Why this state is not one the controller of `cfg` can continue from.
    pub fn check(&self, cfg: &Config, d: &Design) -> Result<(), String> {
        let ts = cfg.ts;
        if !(self.elapsed.is_finite() && self.elapsed >= 0.0) {
            return Err(format!("the elapsed time {} is not a finite non-negative time", self.elapsed));
        }
        // The tick count and the elapsed time must agree within a tick.
        let due = (self.elapsed / ts + 1e-6 + 1e-12 * self.elapsed / ts).floor();
        if (self.ticks as f64 - due).abs() > 1.0 {
            return Err(format!("{} ticks do not match the elapsed time {} s", self.ticks, self.elapsed));
        }
        if cfg.ftc == FtcMode::Spin && d.spin.len() != 4 {
            return Err(format!("{} spin-mode schedules instead of 4", d.spin.len()));
        }
        self.check_outputs(cfg)?;
        self.check_loops(d)?;
        self.check_modes(cfg)
    }

    /// The outputs, the motor model, the step estimates and the spin mode's states.
    fn check_outputs(&self, cfg: &Config) -> Result<(), String> {
        let o = &self.out;
        if !o.f_cmd.iter().chain(o.u.iter()).chain(o.f_o.iter()).chain(o.level.iter()).all(|x| x.is_finite())
            || !self.cmd_prev.iter().all(|x| x.is_finite())
        {
            return Err("an output or the previous command is not finite".into());
        }
        // The real-motor states: finite, the effectiveness in [0, 1].
        let motor = [self.applied, self.f_prod, self.f_prod_sample, self.f_eq, self.f_prod_doubt, o.loe];
        let finite_motor = motor.iter().flat_map(|x| x.iter()).all(|x| x.is_finite())
            && self.step_est.is_finite()
            && self.step_doubt.is_finite()
            && self.probe.is_finite();
        if !self.shaper.is_finite()
            || !self.heading.is_finite()
            || !self.plausibility.is_finite()
            || self.implausible_at.is_some_and(|t| !t.is_finite())
        {
            return Err("a state of the reference shaper is not finite".into());
        }
        if !finite_motor
            || !self.yaw_drag.is_finite()
            || !(0.0..=1.0).contains(&self.eta)
            || !(0.0..=cfg.f_max).contains(&self.spin_extra)
        {
            return Err("a state of the motor model, the step estimate or the four-rotor mode is not finite".into());
        }
        if let Some(k) = self.plan_scale {
            if !plan::TORQUE_SCALES.contains(&k) {
                return Err(format!("the planned transition's torque scale {k} is not one of its candidates"));
            }
        }
        if let Some(m) = self.mass_at_switch {
            let v = &cfg.vehicle;
            if !(0.5 * v.m..=2.0 * v.m).contains(&m) {
                return Err(format!("the plant's mass at the switch, {m} kg, is not within 0.5 to 2 times m"));
            }
        }
        if !(0..=2).contains(&o.ftc_state) {
            return Err(format!("ftc_state {} is not 0..2", o.ftc_state));
        }
        if !(0..=4).contains(&o.failed_rotor) {
            return Err(format!("failed rotor {} is not 0..4", o.failed_rotor));
        }
        Ok(())
    }

    /// The observer, the indicators and the control loops.
    fn check_loops(&self, d: &Design) -> Result<(), String> {
        let (ob, ind) = (&self.observer, &self.indicators);
        let og = &d.obs_gains;
        let finite =
            ob.x_hat.iter().chain(ob.f_hat.iter()).chain(ind.level.iter()).chain(self.pid.int_e.iter()).copied();
        let finite =
            finite.chain(self.asmc.iter().flat_map(|a| [a.int_e, a.gamma, a.s].into_iter().chain(a.w.iter().copied())));
        if !finite.chain(self.filt.iter().flat_map(|f| [f.x, f.dx, f.ddx])).all(|x| x.is_finite()) {
            return Err("a state of the observer, the indicators or a control loop is not finite".into());
        }
        if !((0.0..=og.s_max).contains(&ob.s) && (0.0..=og.k_max).contains(&ob.k_hat)) {
            return Err(format!("the observer's adaptive gains s = {}, k_hat = {} are out of bounds", ob.s, ob.k_hat));
        }
        if ind.failed.is_some_and(|j| j > 3) {
            return Err("the indicators name a rotor other than 1..4".into());
        }
        Ok(())
    }

    /// The supervisor's mode and the landing reference.
    fn check_modes(&self, cfg: &Config) -> Result<(), String> {
        // The switch time is NaN until a switch, then a time of the flight.
        match self.supervisor.mode {
            supervisor::Mode::Healthy if self.supervisor.t_switch.is_nan() => {}
            supervisor::Mode::Reported(j) | supervisor::Mode::Handled(j) | supervisor::Mode::Partial(j)
                if j <= 3 && (0.0..=self.elapsed + cfg.ts).contains(&self.supervisor.t_switch) => {}
            m => return Err(format!("the supervisor's mode {m:?} at {} s is not valid", self.supervisor.t_switch)),
        }
        if let Some((z, t)) = self.landing {
            if !(z.is_finite() && t.is_finite()) {
                return Err("the landing reference is not finite".into());
            }
        }
        Ok(())
    }
}
