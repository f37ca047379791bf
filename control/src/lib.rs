//! quadftc: fault diagnosis and fault-tolerant control of a quadcopter after Nguyen and Hong,
//! "Fault Diagnosis and Fault-Tolerant Control Scheme for Quadcopter UAVs with a Total Loss of
//! Actuator", Energies 2019, 12(6), 1139. One module per section of the paper:
//! [`fdi`] (3.1), [`control`] (3.2, 3.3), [`allocation`] (eq. 2, 3.4), [`supervisor`]; [`fmu`]
//! binds the controller to the FMI 2.0 runtime.

#![forbid(unsafe_code)]
// The numerical functions take the scalars of their equation as they stand in the paper.
#![allow(clippy::too_many_arguments)]

pub mod allocation;
pub mod control;
pub mod fdi;
pub mod supervisor;

use std::f64::consts::PI;

use nalgebra::{Vector3, Vector4};
use quad_model::dynamics::known_accelerations;
use quad_model::kinematics::{body_from_euler_rates, rotation_zyx};
use quad_model::motor::lag_towards;
use quad_model::Vehicle;
use serde::{Deserialize, Serialize};

use allocation::Allocation;
use control::spin::{self, Schedule, SpinWeights};
use control::{Asmc, AsmcGains, PositionGains, PositionPid, SecondOrderFilter};
use fdi::{IndicatorRule, Indicators, Observer, ObserverGains, StepResidual, V8};
use supervisor::{FtcMode, Supervisor};

/// The fixed configuration: what the matrices and tables are built from at initialization
/// (fmi2ExitInitializationMode). It cannot change afterwards, so no caller can pass a vehicle
/// other than the one the observer, the allocation and the LQR tables were built for.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Config {
    pub vehicle: Vehicle,
    /// Sample time of every loop [s]
    pub ts: f64,
    pub ftc: FtcMode,
    pub f_max: f64,
    pub thrust_limits: bool,
    /// Body rates from the Euler angles and rates instead of the p, q, r inputs
    pub body_rates_from_euler: bool,
    /// observer: Lambda, alpha, l_k, s_max, k_max
    pub obs: [f64; 5],
    /// spin mode (ftc_mode 2): LQR weights
    pub spin: SpinWeights,
    /// spin mode: the opposite rotor's largest thrust as a fraction of its neighbours' mean, the
    /// tilted spin (0: stopped, the untilted design); the share at a yaw rate is the largest up
    /// to this whose spin axis tilts at most `opposite_tilt_max` in the body (spin::trim)
    pub opposite_fraction: f64,
    /// spin mode: the largest tilt of the spin axis in the body the opposite rotor may ask for [rad]
    pub opposite_tilt_max: f64,
    /// spin mode with limits: how long after the switch the transition is planned (control::plan)
    /// [s]; 0: the law alone
    pub plan_window: f64,
    /// the planned transition's prediction horizon [s]
    pub plan_horizon: f64,
    /// the transition is planned below this thrust margin, 2 F_max over the plant's weight
    pub plan_margin: f64,
    /// the largest tilt of the spin axis in the body [rad] of the tilted spin the planned
    /// transition may enter (control::plan::Rollout::best_entering); 0: never, and without
    /// effect with `opposite_fraction` > 0 (the spin mode tilted throughout)
    pub plan_tilt: f64,
    /// spin mode with limits and partial losses: entered with nothing known of the failed rotor,
    /// it commands the rotor this share of F_max for SPIN_PROBE_WINDOW and flies what it still
    /// gives (`Controller::probing`); 0: off
    pub spin_probe: f64,
    /// after a handled failure, descend at `Gains::land_rate` and touch down
    pub land_after_fault: bool,
    /// Most ticks one `advance` may run (the bound on the work of one communication step)
    pub max_step_ticks: u64,
    /// Time constant of the rotors' first-order lag [s] (0: none, the previous behaviour bit for
    /// bit). With a lag every loop uses the modelled produced thrust, the lagged command, and
    /// the spin-mode LQR is designed on the model augmented with the rotors.
    pub motor_tau: f64,
    /// The master's communication step [s] if it is longer than Ts (0: Ts): the spin-mode LQR
    /// is then designed for a loop sampled at that step with one step of delay.
    pub comm_step: f64,
    /// Spin mode with real motors (motor_tau > 0 or comm_step > Ts, the augmented design): the
    /// LQR weights. `spin` asks for a loop faster than lagging rotors or a delayed loop follow.
    pub spin_aug: SpinWeights,
    /// Augmented design: below this yaw rate the gain of this rate is used [rad/s] (the 4-state
    /// design keeps spin::R_MIN)
    pub spin_aug_r_min: f64,
    /// ftc_mode 2 with thrust limits: partial losses flown on four rotors, the spin mode only
    /// when what remains cannot hold the vehicle
    pub partial_losses: bool,
    /// The plant's rotors give the body the reaction torque -J_m dOmega/dt of their speed
    /// changes (every real rotor does; the paper's eq. 1 leaves it out): the observer models it
    /// and the yaw loop's command is shaped so that drag and reaction together give the torque
    /// asked for (`yaw_reaction_time`).
    pub rotor_reaction: bool,
}

impl Config {
    /// Whether the spin mode uses the design augmented with the motors and the step delay.
    pub fn augmented(&self) -> bool {
        self.design_lag() > 0.0 || self.delayed()
    }

    /// Whether the spin mode's transition may be planned (control::plan): physical rotors, a lag
    /// told (the prediction is only as good as its model: with the 10 ms design lag standing in
    /// for a lag not told, plant lags of 30 to 50 ms sank deeper than with the law alone), a
    /// window.
    pub fn plans(&self) -> bool {
        self.ftc == FtcMode::Spin && self.thrust_limits && self.motor_tau > 0.0 && self.plan_window > 0.0
    }

    /// The rotor lag the spin-mode LQR is designed for: motor_tau, or, told none with physical
    /// rotors, half of LAG_DOUBT. Motors of users' plants lag whether or not the controller is told;
    /// the design for 10 ms flies plant lags from 0 to 60 ms (the README's lag table), the 4-state
    /// design only up to 20 ms. The paper's setting keeps the 4-state design.
    pub fn design_lag(&self) -> f64 {
        if self.motor_tau == 0.0 && self.thrust_limits {
            0.5 * LAG_DOUBT
        } else {
            self.motor_tau
        }
    }

    /// The weights and design rate of the augmented spin-mode LQR: spin_aug and spin_aug_r_min for
    /// a lag told; told none, UNTOLD_R_TORQUE and UNTOLD_R_MIN (the 10 ms design must then hold a
    /// plant lag of up to 5 times its own).
    pub fn spin_aug_design(&self) -> (SpinWeights, f64) {
        if self.motor_tau == 0.0 {
            (SpinWeights { r_torque: UNTOLD_R_TORQUE, ..self.spin_aug }, UNTOLD_R_MIN)
        } else {
            (self.spin_aug, self.spin_aug_r_min)
        }
    }

    /// Whether the attitude gains are those of a loop sampled at `comm_step` with delay
    /// (delayed_gains): at steps of 3 Ts and more, where the step residual also takes over the
    /// diagnosis (at 2 ms the loop's own gains fly better).
    pub fn long_steps(&self) -> bool {
        self.comm_step > 2.5 * self.ts
    }

    /// Whether the spin-mode design is the one for a loop sampled at `comm_step` with delay.
    pub fn delayed(&self) -> bool {
        self.comm_step > 1.5 * self.ts
    }

    /// The step the plant holds each command for: comm_step, or Ts.
    pub fn hold(&self) -> f64 {
        self.comm_step.max(self.ts)
    }

    /// The lag the attitude and position loops see with the motor lead (`motor_lead`): the
    /// rotors' lag told shortened MOTOR_LEAD times (0 without a lag).
    pub fn lag_seen(&self) -> f64 {
        self.motor_tau / MOTOR_LEAD
    }

    /// The motor lead's gain G: a command f = f_prod + G (f_wanted - f_prod), held for a step h,
    /// moves the produced thrust as a rotor of lag motor_tau / MOTOR_LEAD would,
    /// G = (1 - exp(-h / lag_seen)) / (1 - exp(-h / motor_tau)); 1 without a lag.
    pub fn motor_lead(&self) -> f64 {
        if self.motor_tau > 0.0 {
            let h = self.hold();
            (-(-h / self.lag_seen()).exp_m1()) / (-(-h / self.motor_tau).exp_m1())
        } else {
            1.0
        }
    }

    /// Whether the attitude gains are those of a delayed loop (delayed_gains): at long steps, or
    /// with a motor lag.
    pub fn delayed_attitude(&self) -> bool {
        self.long_steps() || self.motor_tau > 0.0
    }

    /// T_r = J_m / (2 d Omega_hover): a change dU of the rotors' drag torque about z comes with
    /// the reaction impulse T_r dU of the speed change it takes (U = -d sum s_i Omega_i^2 and
    /// the reaction -J_m sum s_i Omega_i' linearised at hover: both push the same way). About
    /// 0.17 s, so the reaction dominates the yaw response of fast rotors: the body torque is
    /// U + T_r U', a lead whose gain T_r / motor_tau at high frequency makes a yaw loop designed
    /// on Iz psi'' = U ring and diverge at small lags (docs/ftc_real_motors.md).
    pub fn yaw_reaction_time(&self) -> f64 {
        let v = &self.vehicle;
        v.j_m / (2.0 * v.d * (v.hover_thrust() / v.b).sqrt())
    }
}

/// How many times the motor lead shortens the rotors' lag told (Config::motor_lead). Its
/// command overshoots the wanted thrust by up to this factor on a step, which the limits clip;
/// 4 shortens a 50 ms lag to 12.5 ms (2 rang into false alarms at 20 ms steps and long lags; 3 to 6
/// flew the campaign's cases alike, 3 with three false alarms more).
pub const MOTOR_LEAD: f64 = 4.0;

/// The lags' per-tick factors, fixed by the configuration (computed at initialization, not in
/// the tick).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct LagFactors {
    /// 1 - exp(-Ts / motor_tau) (1 without a lag: f_prod is the command)
    pub motor: f64,
    /// 1 - exp(-Ts / (motor_tau + LAG_DOUBT))
    pub doubt: f64,
    /// 1 - exp(-Ts / T_r): the yaw command's shaping for the rotors' reaction
    pub yaw: f64,
    /// the motor lead's gain (Config::motor_lead)
    pub lead: f64,
    /// each axis's set-point filter frequency over filter_wn (filter_scale of the vehicle)
    pub filter: [f64; 3],
}

impl LagFactors {
    pub fn new(cfg: &Config) -> Self {
        let f = |tau: f64| if tau > 0.0 { 1.0 - (-cfg.ts / tau).exp() } else { 1.0 };
        LagFactors {
            motor: f(cfg.motor_tau),
            doubt: f(cfg.motor_tau + LAG_DOUBT),
            yaw: f(cfg.yaw_reaction_time()),
            lead: cfg.motor_lead(),
            filter: filter_scale(&cfg.vehicle),
        }
    }
}

/// The torque weight and design rate of the augmented spin-mode design when no lag is told
/// (Config::spin_aug_design). A lag told is flown best with less torque (spin_aug_r_torque 300:
/// at a low thrust margin torque costs thrust; a quarter fewer losses in the campaign's hard
/// cases); untold, that design loses a 50 ms plant lag to a limit cycle, which these hold.
pub const UNTOLD_R_TORQUE: f64 = 100.0;
pub const UNTOLD_R_MIN: f64 = 5.0;

/// At long communication steps the fault estimate is also taken under a lag this much longer
/// than told (Controller::tick): the users' plants have motors of 20 to 60 ms, whether the
/// controller is told or not [s].
pub const LAG_DOUBT: f64 = 0.02;

/// At communication steps of 3 Ts and more: consecutive fresh measurements the partial-loss rule
/// needs above its level.
pub const PARTIAL_CONFIRM_STEPS: u32 = 2;

/// The partial-loss rule and the four-rotor mode (tunable).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PartialRule {
    /// flag threshold on the torque estimate of the loss of effectiveness (fdi::torque_loe)
    pub level: f64,
    /// ticks above it for a flag
    pub n_ticks: u32,
    /// thrust margin of the four-rotor mode over m g
    pub margin: f64,
    /// smallest remaining effectiveness flown on four rotors
    pub eta_min: f64,
    /// torque estimate at a d_T flag from which the loss is total (the spin mode at once)
    pub total_level: f64,
    /// ticks four rotors may fail to hold the vehicle before the spin mode
    pub n_escalate: u32,
    /// time constant of the effectiveness estimate in four-rotor mode [s]
    pub eta_filter: f64,
}

/// The gains that may change at any communication point (tunable parameters).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Gains {
    pub rule: IndicatorRule,
    pub att: [AsmcGains; 3],
    pub pos: PositionGains,
    pub filter_wn: f64,
    pub land_rate: f64,
    pub partial: PartialRule,
    /// Augmented spin design: the pair's collective thrust is at least spin_boost_thrust m g
    /// for spin_boost [s] after the switch (its torque keeps priority)
    pub spin_boost: f64,
    pub spin_boost_thrust: f64,
}

/// The controller's inputs at one tick (the plant outputs and the references).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Inputs {
    pub euler: Vector3<f64>,
    pub euler_rates: Vector3<f64>,
    pub pos: Vector3<f64>,
    pub vel: Vector3<f64>,
    pub body_rates: Vector3<f64>,
    pub r: Vector3<f64>,
    pub dr: Vector3<f64>,
    pub ddr: Vector3<f64>,
    pub psi_ref: f64,
}

/// The controller's outputs after one tick.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Outputs {
    pub f_cmd: Vector4<f64>,
    /// (U_T, U_phi, U_theta, U_psi) requested by the controllers
    pub u: Vector4<f64>,
    pub phi_ref: f64,
    pub theta_ref: f64,
    pub f_o: Vector4<f64>,
    pub level: Vector4<f64>,
    pub flag: [bool; 4],
    /// 1..4, 0 none
    pub failed_rotor: i32,
    pub ftc_active: bool,
    pub saturated: [bool; 4],
    /// loss of effectiveness of each rotor from the torque channels (fdi::torque_loe)
    pub loe: Vector4<f64>,
    /// 0 healthy (or only reported), 1 four-rotor mode (partial loss), 2 reconfigured (spin
    /// mode or eq. 56)
    pub ftc_state: i32,
}

/// What a tick reports for the log (detections and mode switches).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Event {
    None,
    /// `four_rotor`: handled in the four-rotor mode (a partial loss)
    Detected {
        rotor: usize,
        level: f64,
        reconfigured: bool,
        four_rotor: bool,
    },
    /// From the four-rotor mode to the spin mode: what remains of `rotor` cannot hold the
    /// vehicle (`eta` the estimated remaining effectiveness)
    Escalated {
        rotor: usize,
        eta: f64,
    },
}

/// What a tick's inputs are (Controller::tick).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Sample {
    /// a new measurement, and the plant will hold this tick's command over the step (the
    /// master read the outputs after setting the inputs)
    Answered,
    /// a new measurement, but the plant already holds a command read before it
    Late,
    /// the measurement of an earlier tick, held
    Held,
}

/// The controller's whole state (part of the FMU state).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Controller {
    pub cfg: Config,
    /// ticks run since the start (tick 0 runs at initialization)
    pub ticks: u64,
    /// time since the start reached by the last `advance` [s]: the sum of the steps, so that
    /// nothing depends on the absolute start time
    pub elapsed: f64,
    pub alloc: Allocation,
    pub obs_gains: ObserverGains,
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
    /// rotor_reaction: the rotors' drag torque about z of the last command (the state of the
    /// yaw command's shaping filter)
    pub yaw_drag: f64,
    /// spin-mode gain schedules, one per failed rotor (computed at initialization, ftc_mode 2)
    pub spin: Vec<Schedule>,
    /// Spin mode entered from the four-rotor mode: the thrust [N] the partially failed rotor
    /// and its opposite each still give in it (0 after a total loss)
    pub spin_extra: f64,
    /// the tick of the current communication point has run (`answer`, or tick 0)
    pub answered: bool,
    /// emergency landing: altitude and time where the descent started
    pub landing: Option<(f64, f64)>,
    pub out: Outputs,
    /// the lags' factors (LagFactors::new of the configuration)
    pub lags: LagFactors,
    /// the plant's mass as the altitude loop's integral gave it at the switch to the spin mode
    pub mass_at_switch: Option<f64>,
    /// the spin mode's probe of the failed rotor (`probing`)
    pub probe: fdi::Probe,
    /// the planned transition's last choice: the scale of the law's torque (control::plan)
    pub plan_scale: Option<f64>,
    /// the planned transition entered the tilted spin (latched: the spin mode's law is then the
    /// one about Schedule::planned_trims)
    pub plan_tilted: bool,
}

impl Controller {
    /// A controller at rest, with everything derived from the configuration computed, after
    /// its first tick (tick 0, at the start time).
    pub fn new(cfg: Config, g: &Gains, inp: &Inputs) -> Result<Self, String> {
        cfg.vehicle.check()?;
        let p = &cfg;
        let v = &p.vehicle;
        let inp = &Controller::measured(&cfg, inp);
        let (alloc, obs_gains, spin) = Controller::derived(&cfg)?;
        let hover = Vector4::repeat(v.hover_thrust());
        let mut c = Controller {
            cfg,
            ticks: 0,
            elapsed: 0.0,
            alloc,
            obs_gains,
            observer: Observer::new(&observer_y(inp)),
            indicators: Indicators::new(),
            supervisor: Supervisor::new(),
            pid: PositionPid::new(),
            asmc: [Asmc::new(&g.att[0]), Asmc::new(&g.att[1]), Asmc::new(&g.att[2])],
            filt: [SecondOrderFilter::new(0.0), SecondOrderFilter::new(0.0), SecondOrderFilter::new(inp.psi_ref)],
            cmd_prev: if p.thrust_limits { hover.map(|f| f.min(p.f_max)) } else { hover },
            applied: if p.thrust_limits { hover.map(|f| f.min(p.f_max)) } else { hover },
            f_prod: if p.thrust_limits { hover.map(|f| f.min(p.f_max)) } else { hover },
            f_prod_sample: if p.thrust_limits { hover.map(|f| f.min(p.f_max)) } else { hover },
            f_eq: Vector4::zeros(),
            step_est: StepResidual::new(&observer_y(inp)),
            f_prod_doubt: if p.thrust_limits { hover.map(|f| f.min(p.f_max)) } else { hover },
            step_doubt: StepResidual::new(&observer_y(inp)),
            step_ticks: 0,
            last_step_ticks: 0,
            partial_count: [0; 4],
            escalate_count: 0,
            eta: 1.0,
            yaw_given_up: false,
            yaw_drag: 0.0,
            spin,
            spin_extra: 0.0,
            answered: false,
            landing: None,
            out: Outputs::default(),
            lags: LagFactors::new(&cfg),
            mass_at_switch: None,
            plan_scale: None,
            plan_tilted: false,
            probe: fdi::Probe::default(),
        };
        c.tick(g, inp, Sample::Answered);
        c.answered = true;
        Ok(c)
    }

    /// The inputs with the body rates the configuration asks for.
    fn measured(cfg: &Config, inp: &Inputs) -> Inputs {
        if cfg.body_rates_from_euler {
            Inputs { body_rates: body_from_euler_rates(&inp.euler, &inp.euler_rates), ..*inp }
        } else {
            *inp
        }
    }

    /// What the configuration determines: the allocation, the observer gains and the spin-mode
    /// LQR tables (built once, at initialization).
    fn derived(cfg: &Config) -> Result<(Allocation, ObserverGains, Vec<Schedule>), String> {
        let v = &cfg.vehicle;
        if !(cfg.ts.is_finite() && cfg.ts > 0.0) {
            return Err(format!("the sample time Ts = {} is not a positive number", cfg.ts));
        }
        let alloc = Allocation::new(v.l, v.d_over_b())
            .ok_or_else(|| format!("the allocation matrix is singular (L = {}, d/b = {})", v.l, v.d_over_b()))?;
        let [lambda, alpha, l_k, s_max, k_max] = cfg.obs;
        let obs_gains = ObserverGains::paper(v.ix, v.iy, v.iz, v.m, lambda, alpha, l_k, s_max, k_max);
        if !(cfg.motor_tau.is_finite() && cfg.motor_tau >= 0.0 && cfg.comm_step.is_finite() && cfg.comm_step >= 0.0) {
            return Err(format!(
                "motor_tau = {} and comm_step = {} must be finite non-negative times",
                cfg.motor_tau, cfg.comm_step
            ));
        }
        let spin = if cfg.ftc == FtcMode::Spin {
            // The 4-state design as before, or the one augmented with the motors and the delay.
            let (w, r_min) = if cfg.augmented() { cfg.spin_aug_design() } else { (cfg.spin, spin::R_MIN) };
            let comm = if cfg.delayed() { cfg.comm_step } else { 0.0 };
            let lag = cfg.design_lag();
            let plan = [cfg.plan_window, cfg.plan_horizon, cfg.plan_margin];
            if !plan.iter().all(|x| x.is_finite() && *x >= 0.0) || cfg.plan_horizon > control::plan::HORIZON_MAX {
                return Err(format!(
                    "plan_window = {}, plan_horizon = {} and plan_margin = {} must be finite and non-negative, \
                     plan_horizon at most {} s",
                    cfg.plan_window,
                    cfg.plan_horizon,
                    cfg.plan_margin,
                    control::plan::HORIZON_MAX
                ));
            }
            if !(0.0..=1.0).contains(&cfg.spin_probe) {
                return Err(format!("spin_probe = {} must be within [0, 1] (a share of F_max)", cfg.spin_probe));
            }
            if !(cfg.opposite_fraction.is_finite() && cfg.opposite_tilt_max.is_finite()) {
                return Err(format!(
                    "opposite_fraction = {} and opposite_tilt_max = {} must be finite",
                    cfg.opposite_fraction, cfg.opposite_tilt_max
                ));
            }
            if !(0.0..=1.0).contains(&cfg.plan_tilt) {
                return Err(format!("plan_tilt = {} must be within [0, 1] rad", cfg.plan_tilt));
            }
            // (tilted throughout, the spin mode has no other tilted spin to enter)
            let plan_tilt = if cfg.opposite_fraction > 0.0 { 0.0 } else { cfg.plan_tilt };
            (0..4)
                .map(|j| {
                    Schedule::new(v, j, &w, cfg.ts, lag, comm, r_min).map(|s| {
                        s.tilted(v, cfg.opposite_fraction, cfg.opposite_tilt_max).planned_tilt(
                            v,
                            control::plan::TILT_SHARE,
                            plan_tilt,
                        )
                    })
                })
                .collect::<Result<Vec<_>, _>>()?
        } else {
            Vec::new()
        };
        Ok((alloc, obs_gains, spin))
    }

    /// The tick at the current communication point, with its new measurement `inp` (once per
    /// point; None if it has run, or if no tick lies within Ts of the point). Called when the
    /// master reads the outputs after setting the inputs (direct feedthrough): the command
    /// answers the measurement of its own point, and the plant holds it over the step.
    pub fn answer(&mut self, g: &Gains, inp: &Inputs) -> Option<(u64, Event)> {
        self.sample(g, inp, Sample::Answered)
    }

    fn sample(&mut self, g: &Gains, inp: &Inputs, how: Sample) -> Option<(u64, Event)> {
        if self.answered {
            return None;
        }
        self.answered = true;
        // The first tick at or after the point, if it lies within Ts of it (at steps shorter
        // than Ts it may have run already).
        if self.ticks_before(self.elapsed + self.cfg.ts) <= self.ticks {
            return None;
        }
        self.ticks += 1;
        Some((self.ticks, self.tick(g, inp, how)))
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
        let end = self.elapsed + h;
        if !(h.is_finite() && h >= 0.0 && (end / ts).is_finite()) {
            return Err(format!("the step h = {h} is not a finite non-negative time"));
        }
        let last = self.ticks_before(end);
        let n = last.saturating_sub(self.ticks);
        if n > self.cfg.max_step_ticks {
            return Err(format!(
                "the step h = {h} s needs {n} ticks of Ts = {ts} s, more than max_step_ticks = {}",
                self.cfg.max_step_ticks
            ));
        }
        self.applied = *held;
        if !self.answered || self.ticks < last {
            let g = &gains();
            // A measurement not answered: its tick runs now, but the plant already holds the
            // command read before it.
            if let Some((k, ev)) = self.sample(g, inp, Sample::Late) {
                on_event(k, ev);
            }
            while self.ticks < last {
                self.ticks += 1;
                let ev = self.tick(g, inp, Sample::Held);
                on_event(self.ticks, ev);
            }
        }
        self.elapsed = end;
        self.answered = false;
        Ok(())
    }

    /// Why a restored controller state is not one this controller can continue from.
    pub fn check(&self) -> Result<(), String> {
        self.cfg.vehicle.check()?;
        let ts = self.cfg.ts;
        if !(ts.is_finite() && ts > 0.0) {
            return Err(format!("Ts = {ts} is not a positive number"));
        }
        if !(self.elapsed.is_finite() && self.elapsed >= 0.0) {
            return Err(format!("the elapsed time {} is not a finite non-negative time", self.elapsed));
        }
        // The tick count and the elapsed time must agree within a tick.
        let due = (self.elapsed / ts + 1e-6 + 1e-12 * self.elapsed / ts).floor();
        if (self.ticks as f64 - due).abs() > 1.0 {
            return Err(format!("{} ticks do not match the elapsed time {} s", self.ticks, self.elapsed));
        }
        if self.cfg.ftc == FtcMode::Spin && self.spin.len() != 4 {
            return Err(format!("{} spin-mode schedules instead of 4", self.spin.len()));
        }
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
        if !finite_motor
            || !self.yaw_drag.is_finite()
            || !(0.0..=1.0).contains(&self.eta)
            || !(0.0..=self.cfg.f_max).contains(&self.spin_extra)
        {
            return Err("a state of the motor model, the step estimate or the four-rotor mode is not finite".into());
        }
        if let Some(k) = self.plan_scale {
            if !control::plan::TORQUE_SCALES.contains(&k) {
                return Err(format!("the planned transition's torque scale {k} is not one of its candidates"));
            }
        }
        if let Some(m) = self.mass_at_switch {
            let v = &self.cfg.vehicle;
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
        let (ob, ind) = (&self.observer, &self.indicators);
        let og = &self.obs_gains;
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
        // The switch time is NaN until a switch, then a time of the flight.
        match self.supervisor.mode {
            supervisor::Mode::Healthy if self.supervisor.t_switch.is_nan() => {}
            supervisor::Mode::Reported(j) | supervisor::Mode::Handled(j) | supervisor::Mode::Partial(j)
                if j <= 3 && (0.0..=self.elapsed + ts).contains(&self.supervisor.t_switch) => {}
            m => return Err(format!("the supervisor's mode {m:?} at {} s is not valid", self.supervisor.t_switch)),
        }
        // What is derived from the configuration must be what the configuration gives.
        let fresh = Controller::derived(&self.cfg)?;
        if fresh.0 != self.alloc
            || fresh.1 != self.obs_gains
            || fresh.2 != self.spin
            || LagFactors::new(&self.cfg) != self.lags
        {
            return Err("the allocation, observer or spin-mode tables do not match the configuration".into());
        }
        if let Some((z, t)) = self.landing {
            if !(z.is_finite() && t.is_finite()) {
                return Err("the landing reference is not finite".into());
            }
        }
        Ok(())
    }

    /// Whether four rotors, one of them at effectiveness `eta`, can hold the vehicle: the
    /// thrust at zero roll and pitch torque, 2 F_max + 2 eta F_max (the failed rotor's opposite
    /// must match it), reaches (1 + margin) m g, and eta is at least eta_min (below it the roll or
    /// pitch authority around the failed rotor is too small: the spin mode).
    pub fn holds(&self, g: &Gains, eta: f64) -> bool {
        let (v, r) = (&self.cfg.vehicle, &g.partial);
        eta >= r.eta_min && 2.0 * self.cfg.f_max * (1.0 + eta) >= (1.0 + r.margin) * v.m * v.g
    }

    /// The thrust the failed rotor at effectiveness `eta` and its opposite each give in the spin
    /// mode (`spin_extra`): a share of it, and only what the pair lacks for a margin of
    /// SPIN_EXTRA_MARGIN (a mismatch of the two is a torque the spin mode can only steer around).
    fn extra_thrust(&self, eta: f64) -> f64 {
        let (p, v) = (&self.cfg, &self.cfg.vehicle);
        let short = 0.5 * (SPIN_EXTRA_MARGIN * v.m * v.g - 2.0 * p.f_max);
        (SPIN_EXTRA_SHARE * eta * p.f_max).min(short.max(0.0))
    }

    /// Whether the spin mode probes the failed rotor at this tick: physical spin mode with
    /// partial losses on, nothing known of the rotor (armed at the switch; `spin_extra` 0),
    /// within SPIN_PROBE_WINDOW of the switch, and a pair short of SPIN_EXTRA_MARGIN (else there
    /// is nothing to gain).
    fn probing(&self, t: f64) -> bool {
        let p = &self.cfg;
        p.spin_probe > 0.0
            && self.probe.armed
            && p.partial_losses
            && p.ftc == FtcMode::Spin
            && p.thrust_limits
            && self.supervisor.reconfigured().is_some()
            && self.spin_extra == 0.0
            && t - self.supervisor.t_switch < SPIN_PROBE_WINDOW
            && self.extra_thrust(1.0) > 0.0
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
    pub fn thrust_available(&self, g: &Gains) -> f64 {
        let p = &self.cfg;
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

    /// One controller tick (sample time Ts); `how`: whether `inp` is a new measurement (taken
    /// at this tick) and whether this tick's command is the one the plant will hold.
    pub fn tick(&mut self, g: &Gains, inp: &Inputs, how: Sample) -> Event {
        let p = self.cfg;
        let t = self.ticks as f64 * p.ts;
        let inp = &Controller::measured(&p, inp);
        let v = &p.vehicle;
        let ts = p.ts;
        let fresh = how != Sample::Held;
        // --- Motor model: f_prod is the thrust the rotors give if healthy over the interval
        // ((k - 1) Ts, k Ts] that ends at this tick, modelled at the end of the last tick with
        // the command the plant held over it (below).
        let f_prod = self.f_prod;
        if fresh {
            self.f_prod_sample = f_prod;
        }
        let omega = v.omega_r(&f_prod);
        let (e, de) = (inp.euler, inp.euler_rates);

        // --- Section 3.1: fault diagnosis, with the wrench the rotors give if healthy.
        let w = self.alloc.wrench(&f_prod);
        let u_obs = Vector4::new(w[1], w[2], w[3], w[0]);
        let xi = known_accelerations(v, &de, omega);
        let y = observer_y(inp);
        // Multi-rate fault estimate: the observer of eq. (19) corrects every tick (with the
        // measurement held between communication points, as before: its gains, 425 1/s in
        // roll, are beyond what a 20 ms sampling carries). Beside it the step residual
        // (fdi::StepResidual), twice: with the modelled produced thrust and with a lag longer by
        // LAG_DOUBT. Both are corrected here with the measurement and predicted at the end of the
        // tick with the command the plant holds next, which may be this tick's.
        if fresh {
            self.step_est.measured(&self.obs_gains, &y, self.step_ticks, ts);
            self.step_doubt.measured(&self.obs_gains, &y, self.step_ticks, ts);
            if self.step_ticks > 0 {
                self.last_step_ticks = self.step_ticks;
            }
            self.step_ticks = 0;
        }
        let (fd, wd) = (self.f_prod_doubt, self.alloc.wrench(&self.f_prod_doubt));
        // The observer's input order (U_phi, U_theta, U_psi, U_T) under the doubted lag.
        let u_doubt = Vector4::new(wd[1], wd[2], wd[3], wd[0]);
        self.f_eq = self.observer.injection(&self.obs_gains, &y);
        let correction = self.observer.correct(&self.obs_gains, &y, ts);
        let f_o = fdi::lost_thrust(&self.alloc.e_inv, &self.observer.f_hat);
        // The torque estimate of the loss of effectiveness: from the injection at short steps,
        // from the step residual at communication steps of 3 Ts and more.
        // At long steps from roll and pitch alone (fdi::torque_loe_rp: the yaw channel's model
        // errors read as equal losses of two opposite rotors), over no less than half the hover
        // thrust (a rotor commanded near zero gives too little for a ratio: its torque errors
        // would read as large losses).
        let long_steps = self.last_step_ticks >= 3;
        let loe = if long_steps {
            // A loss shows whatever the lag; what a lag the model lacks (a lag not told, or longer
            // than told) reads as a loss under one hypothesis only: the smaller reading counts.
            let floor = 0.5 * v.hover_thrust();
            // Each over the thrust its rotor was modelled to give over the step the residual is of.
            let a = fdi::torque_loe_rp(&self.alloc.e, &self.step_est.f_step, &self.step_est.f_mean, floor);
            let b = fdi::torque_loe_rp(&self.alloc.e, &self.step_doubt.f_step, &self.step_doubt.f_mean, floor);
            a.zip_map(&b, f64::min)
        } else {
            // The injection reads the fault as what the input the model assumes leaves
            // unexplained: under the doubted lag it reads it shifted by the difference of the
            // two inputs.
            let f_doubt = self.f_eq + u_obs - u_doubt;
            let a = fdi::torque_loe(&self.alloc.e, &self.f_eq, &f_prod, g.rule.cmd_floor);
            let b = fdi::torque_loe(&self.alloc.e, &f_doubt, &fd, g.rule.cmd_floor);
            a.zip_map(&b, f64::min)
        };
        let at_max: [bool; 4] =
            if p.thrust_limits { self.cmd_prev.map(|f| f >= p.f_max * (1.0 - 1e-9)).into() } else { [false; 4] };
        let mut event = Event::None;
        let pr = &g.partial;
        // Eq. (5)'s level past d_T with the torque estimate past total_level is a total loss (the
        // step residual does not overshoot: at long steps a total loss reads 0.95).
        let total_level = if long_steps { 0.95 } else { pr.total_level };
        let reads_total = |level: f64, loe: f64| level > g.rule.d_t && loe >= total_level;
        let partial_on = p.partial_losses && p.ftc == FtcMode::Spin && p.thrust_limits;
        // At long communication steps eq. (5)'s levels swing with a manoeuvre (the observer
        // corrects with held measurements), and with a lag the model lacks they swing at any
        // step: in the physical FTC a flag needs the same rotor's torque estimate above the
        // partial-loss level.
        let allow: [bool; 4] = if long_steps || partial_on { loe.map(|l| l > pr.level).into() } else { [true; 4] };
        let mut flagged = self.indicators.update(&g.rule, &f_o, &f_prod, &at_max, fresh, &allow);
        if partial_on && flagged.is_none() && self.indicators.failed.is_none() {
            // Partial losses: the torque estimate above its level for n_ticks.
            let mut best: Option<usize> = None;
            // At long steps the estimate changes only with a fresh measurement, one residual per
            // step: the count is of consecutive fresh measurements above the level, at least two
            // (a failure persists; one step's residual of a manoeuvre does not).
            let need = if long_steps {
                pr.n_ticks.div_ceil(self.last_step_ticks.max(1)).max(PARTIAL_CONFIRM_STEPS)
            } else {
                pr.n_ticks
            };
            for i in 0..4 {
                if !long_steps || fresh {
                    self.partial_count[i] = if loe[i] > pr.level { self.partial_count[i].saturating_add(1) } else { 0 };
                }
                if self.partial_count[i] >= need && best.is_none_or(|b| loe[i] > loe[b]) {
                    best = Some(i);
                }
            }
            if let Some(j) = best {
                self.indicators.force_flag(j);
                flagged = Some(j);
            }
        }
        if let Some(j) = flagged {
            // Eq. (5)'s level past d_T with the torque estimate past total_level: a total loss,
            // the spin mode at once (as before). Any other flag: four rotors first, rotor j
            // capped at what the estimate says is left; the injection estimate overshoots a step
            // (up to 1.5 x within ~10 ms, settled in ~35 ms), so the spin mode waits until the
            // low-passed estimate has said for n_escalate ticks that four rotors cannot hold.
            // The step residual does not overshoot: there a total loss reads 0.95.
            let total = reads_total(self.indicators.level[j], loe[j]);
            if partial_on && !total {
                self.eta = (1.0 - loe[j]).clamp(pr.eta_min.clamp(0.0, 1.0), 1.0);
                self.supervisor.on_flag_partial(j, t);
            } else {
                self.supervisor.on_flag(j, p.ftc, t);
                self.probe.armed = true;
            }
            event = Event::Detected {
                rotor: j,
                level: self.indicators.level[j],
                reconfigured: self.supervisor.reconfigured().is_some(),
                four_rotor: self.supervisor.partial().is_some(),
            };
        }
        if let Some(j) = self.supervisor.partial() {
            let eta = (1.0 - loe[j]).clamp(0.0, 1.0);
            self.eta += (eta - self.eta) * (ts / pr.eta_filter.max(ts)).min(1.0);
            self.escalate_count = if self.holds(g, self.eta) { 0 } else { self.escalate_count.saturating_add(1) };
            // The rule of the flag still applies: eq. (5)'s level past d_T with the torque estimate
            // past total_level is a total loss (a flag a tick or two early reads it still rising).
            let total = reads_total(self.indicators.level[j], loe[j]);
            if total || self.escalate_count >= pr.n_escalate {
                // What four rotors cannot hold, the spin mode flies with what is left of the
                // failed rotor (matched by its opposite, so the two give no torque about their
                // axis), a share of the estimate kept for its error; none after a total loss.
                // The estimate counts only once it has settled (a 0.93 loss escalated at once
                // read 0.84: the failed rotor then gave half what its opposite matched).
                let settled = t - self.supervisor.t_switch >= SPIN_EXTRA_SETTLE;
                self.spin_extra =
                    if total || !settled || p.ftc != FtcMode::Spin || !p.thrust_limits || self.eta < SPIN_EXTRA_ETA_MIN
                    {
                        0.0
                    } else {
                        self.extra_thrust(self.eta)
                    };
                // Nothing settled is known of the rotor (or it reads under a tenth): the spin mode
                // probes it. A settled estimate read as total later (a 0.6 loss flown 11 s on
                // four rotors read so for a tick) is not probed: that rotor gives a lot.
                self.probe.armed = !settled || self.eta < SPIN_EXTRA_ETA_MIN;
                self.supervisor.escalate(t);
                event = Event::Escalated { rotor: j, eta: self.eta };
            }
        }
        // --- The spin mode learns what the failed rotor still gives: entered with nothing
        // known of it (a flag read as total, or escalated before the estimate settled), it
        // commands the rotor spin_probe F_max for SPIN_PROBE_WINDOW and reads what it gives from
        // the body rates (fdi::Probe); a near-total loss (0.9 to 0.98) then flies as spin_extra,
        // its opposite matched. At a margin of 1.02 the 4 % such a rotor gives is twice the margin.
        if let (Some(j), true) = (self.supervisor.reconfigured(), self.probing(t)) {
            let since = t - self.supervisor.t_switch;
            // f_prod models the tick's interval that ends now: the rest of the rotors' torque,
            // and the probe's thrust.
            let mut rest = f_prod;
            rest[j] = 0.0;
            let w = self.alloc.wrench(&rest);
            self.probe.tick(v, &Vector3::new(w[1], w[2], w[3]), f_prod[j], ts);
            if fresh && since >= SPIN_PROBE_WAIT {
                self.probe.measured(v, &inp.body_rates, v.omega_r(&rest), j);
            }
            if since + ts >= SPIN_PROBE_WINDOW - 0.5 * ts {
                let col = (self.alloc.e[(1, j)], self.alloc.e[(2, j)]);
                let eta = self.probe.eta(v, col).unwrap_or(0.0);
                if eta >= SPIN_PROBE_ETA_MIN {
                    self.eta = eta.min(1.0);
                    self.spin_extra = self.extra_thrust(self.eta);
                }
            }
        }
        let reconf = self.supervisor.reconfigured();
        let partial = self.supervisor.partial();

        // --- Emergency landing after a handled failure: the altitude reference descends.
        let (mut r, mut dr, mut ddr) = (inp.r, inp.dr, inp.ddr);
        let mut touched_down = false;
        if p.land_after_fault && (reconf.is_some() || partial.is_some()) {
            let (z0, t0) = *self.landing.get_or_insert((inp.pos[2], t));
            let z = (z0 - g.land_rate * (t - t0)).max(0.0);
            r[2] = z;
            dr[2] = if z > 0.0 { -g.land_rate } else { 0.0 };
            ddr[2] = 0.0;
            touched_down = z == 0.0 && inp.pos[2] < 0.03;
        }

        // --- Section 3.3: position PID and the attitude set-points.
        let airborne = inp.pos[2] > 0.01 || r[2] > 0.01;
        let acc_max = self.thrust_available(g) / v.m;
        let sp =
            self.pid.step(&g.pos, &inp.pos, &inp.vel, &r, &dr, &ddr, e[2], v.m, v.g, &v.k_tr, ts, airborne, acc_max);
        let wn = self.lags.filter.map(|f| g.filter_wn * f);
        self.filt[0].step(sp.phi_d, wn[0], ts);
        self.filt[1].step(sp.theta_d, wn[1], ts);
        let psi_ref = match partial {
            Some(_) => four_rotor_heading(inp.psi_ref, e[2], de[2], self.yaw_given_up),
            None => inp.psi_ref,
        };
        self.filt[2].step(psi_ref, wn[2], ts);

        let spin_mode = p.ftc == FtcMode::Spin && reconf.is_some();
        let mut u = Vector4::new(sp.u_t, 0.0, 0.0, 0.0);
        let raw = if let (true, Some(j)) = (spin_mode, reconf) {
            // --- ftc_mode 2: the spinning vehicle's thrust axis (control::spin).
            let s = &self.spin[j];
            let geo = &s.geometry;
            let rot = rotation_zyx(&e);
            // Motor states of the augmented design: the produced torques of the healthy-rotor
            // model (the failed rotor at what is left of it: nothing after a total loss), at the
            // measurement for the delayed design, and the torque command the plant holds (zero
            // gains where a design has no such state).
            let left_j = self.thrust_left(g)[j];
            let mut fp = if p.delayed() { self.f_prod_sample } else { f_prod };
            fp[j] *= left_j;
            let wp = self.alloc.wrench(&fp);
            // The torque command held over the coming step (`advance` sets it before a Late or
            // Held tick); answered, this tick's command is it (the design without the step's
            // delay, whose gain on it is zero).
            let mut fa = self.applied;
            fa[j] *= left_j;
            let wa = self.alloc.wrench(&fa);
            let motor = geo.motor_states(&wp, &wa);
            let law = spin::Law { answered: how == Sample::Answered, tilted: self.plan_tilted };
            let (tau, u_t, rho) = spin::control(s, v, &sp.acc, &rot, &inp.body_rates, &motor, law);
            u[0] = u_t;
            u[1 + geo.axis] = tau;
            // Transition: the pair's thrust at least spin_boost_thrust m g. Faster rotor spin-up
            // raises the coupling J_m Omega through which the pair's torque turns the roll rate
            // the spinning-down rotors leave, the yaw spin builds faster, and the climb offsets
            // the drop; capped in m g so that a high F_max does not make it a climb.
            let boost = t - self.supervisor.t_switch < g.spin_boost;
            let limits = (p.augmented() && p.thrust_limits).then(|| spin::PairLimits {
                f_max: p.f_max,
                floor: boost.then(|| g.spin_boost_thrust * v.m * v.g / 2.0),
            });
            spin::thrusts(geo, v.l, tau, u_t, rho, self.spin_extra, left_j, limits)
        } else {
            // --- Section 3.2: ASMC with RBF per axis; yaw given up after eq. (56).
            let inertia = v.inertia();
            for a in 0..3 {
                if a == 2 && reconf.is_some() {
                    continue;
                }
                let f = &self.filt[a];
                // Four-rotor mode: yaw has the lowest priority and may be given up; its
                // adaptation is frozen, so that a yaw error the rotors cannot correct never winds
                // the integrators up.
                let adapt = !(a == 2 && partial.is_some());
                let ga = if p.delayed_attitude() { delayed_gains(&g.att[a], &p, a == 2) } else { g.att[a] };
                if p.delayed_attitude() {
                    self.asmc[a].gamma = self.asmc[a].gamma.min(ga.gamma_max);
                }
                u[a + 1] = self.asmc[a].step(&ga, e[a], de[a], f.x, f.dx, f.ddx, xi[a], 1.0 / inertia[a], ts, adapt);
            }
            // The rotors' reaction: the body gets U + T_r U' from a drag torque U, so the drag
            // torque commanded follows the yaw torque asked for through a first-order filter of
            // time constant T_r (U + T_r U' = asked), from the drag torque the last command gave
            // (so a yaw torque the rotors could not give does not wind it up). u keeps what the
            // yaw loop asked for.
            let mut u_alloc = u;
            if p.rotor_reaction && reconf.is_none() {
                u_alloc[3] = self.yaw_drag + (u[3] - self.yaw_drag) * self.lags.yaw;
            }
            let u = u_alloc;
            // --- Allocation: eq. (2) inverse, or eq. (56) for the failed rotor, or with
            // priorities around a partially failed rotor: produced thrusts within what each rotor
            // can give, and the failed rotor's command its share over its effectiveness.
            match (reconf, partial) {
                (Some(j), _) => self.alloc.reconfigured(j, &u),
                (None, Some(j)) => {
                    let eta = self.eta.max(g.partial.eta_min).clamp(1e-3, 1.0);
                    let mut cap = Vector4::repeat(p.f_max);
                    cap[j] = eta * p.f_max;
                    let mut f = self.alloc.prioritised(&u, &cap);
                    self.yaw_given_up = (self.alloc.wrench(&f)[3] - u[3]).abs() > 1e-9;
                    if self.yaw_given_up {
                        // the heading reference follows the vehicle, at rest
                        self.filt[2] = SecondOrderFilter::new(e[2]);
                    }
                    f[j] /= eta;
                    f
                }
                (None, None) => self.alloc.healthy(&u),
            }
        };
        // --- The transition planned by rollout (control::plan): at a low thrust margin, for
        // plan_window after the switch, the least predicted altitude error among the law's
        // command and the same with its torque scaled.
        let probing = self.probing(t);
        let raw = match reconf {
            Some(j) if spin_mode && how == Sample::Answered && self.spin_extra == 0.0 => {
                let since = t - self.supervisor.t_switch;
                // The plant's mass as the altitude loop's integral had found it at the switch
                // (before the sink winds it up): the margin the prediction flies with.
                let hover = (v.g + g.pos.ki[2] * self.pid.int_e[2]).clamp(0.5 * v.g, 2.0 * v.g);
                let mass = *self.mass_at_switch.get_or_insert(v.m * hover / v.g);
                // The command is held over the communication step: the told one, or the last
                // step's length if longer (a master may not tell it).
                let hold = p.comm_step.max(self.last_step_ticks as f64 * ts).max(ts);
                let low_margin = 2.0 * p.f_max < p.plan_margin * mass * v.g;
                if p.plans() && since < p.plan_window && low_margin && hold <= control::plan::HOLD_MAX {
                    let ro = control::plan::Rollout {
                        v,
                        mass,
                        s: &self.spin[j],
                        f_max: p.f_max,
                        motor_tau: p.motor_tau,
                        reaction: p.rotor_reaction,
                        acc: sp.acc,
                        kp: g.pos.kp,
                        kd: g.pos.kd,
                        z_ref: r[2],
                        boost: Some((g.spin_boost_thrust * v.m * v.g / 2.0, g.spin_boost - since)),
                        hold,
                        block: control::plan::BLOCK.max(hold),
                        horizon: p.plan_horizon,
                        tilted: self.plan_tilted,
                    };
                    let mut law = raw.map(|x| x.clamp(0.0, p.f_max));
                    law[j] = 0.0;
                    // At steps shorter than the prediction's, the choice is made every
                    // PREDICT_STEP and its torque scale kept in between (a fifth of the work at
                    // 1 ms steps).
                    let every = (control::plan::PREDICT_STEP / hold).round().max(1.0) as u64;
                    let tick_in = (since / ts).round() as u64;
                    if tick_in.is_multiple_of(every) || self.plan_scale.is_none() {
                        // (the probed rotor's modelled thrust is the probe's, not the plant's)
                        let mut fp = self.f_prod;
                        if probing {
                            fp[j] = 0.0;
                        }
                        let st = control::plan::Predicted::new(&inp.pos, &inp.vel, &e, &inp.body_rates, &fp);
                        let mut held = self.applied;
                        held[j] = 0.0;
                        let brake = (2.0 * p.f_max / mass - v.g).max(0.01 * v.g);
                        let (k, tilted, cmd) = ro.best_entering(&st, &law, &held, brake);
                        self.plan_scale = Some(k);
                        self.plan_tilted = tilted;
                        cmd
                    } else {
                        ro.scaled(&law, self.plan_scale.unwrap_or(1.0))
                    }
                } else {
                    raw
                }
            }
            _ => raw,
        };
        let raw = if touched_down { Vector4::zeros() } else { raw };
        let limit = |f: &Vector4<f64>| if p.thrust_limits { f.map(|x| x.clamp(0.0, p.f_max)) } else { *f };
        // The drag torque the rotors are meant to give (the partially failed rotor at its
        // effectiveness), before the lead.
        self.yaw_drag = self.alloc.wrench(&limit(&raw).component_mul(&self.thrust_left(g)))[3];
        // The motor lead (lag told, outside the spin mode, whose LQR has the rotors' states): the
        // command that moves the modelled produced thrust towards the wanted one as a rotor
        // MOTOR_LEAD times faster would (Config::motor_lead).
        let raw = if p.motor_tau > 0.0 && !spin_mode && !touched_down {
            self.f_prod + (raw - self.f_prod) * self.lags.lead
        } else {
            raw
        };
        let mut f_cmd = raw;
        let mut saturated = [false; 4];
        if p.thrust_limits {
            for i in 0..4 {
                f_cmd[i] = raw[i].clamp(0.0, p.f_max);
                saturated[i] = raw[i] <= 0.0 || raw[i] >= p.f_max;
            }
        }
        if let (Some(j), true) = (reconf, self.spin_extra == 0.0) {
            f_cmd[j] = if probing { p.spin_probe.min(1.0) * p.f_max } else { 0.0 };
        }
        self.cmd_prev = f_cmd;
        self.predict_next(g, inp, how, &f_cmd, &correction, probing);
        self.out = Outputs {
            f_cmd,
            u,
            phi_ref: sp.phi_d,
            theta_ref: sp.theta_d,
            f_o,
            level: self.indicators.level,
            flag: self.indicators.flag,
            failed_rotor: self.supervisor.failed_rotor().map_or(0, |j| j as i32 + 1),
            ftc_active: reconf.is_some() || partial.is_some(),
            saturated,
            loe,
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

impl Controller {
    /// The end of a tick: the motor model, the observer and the step residuals over the next
    /// interval (k Ts, (k + 1) Ts], with the command the plant holds over it: this tick's if it
    /// answers the measurement (`f_cmd`), else the step's (`applied`, set by `advance`). Through the lag (exact for a held command, the plant's own
    /// discretisation) this is the thrust the rotors give if healthy.
    fn predict_next(
        &mut self,
        g: &Gains,
        inp: &Inputs,
        how: Sample,
        f_cmd: &Vector4<f64>,
        c: &fdi::Correction,
        probing: bool,
    ) {
        let (p, ts) = (self.cfg, self.cfg.ts);
        let v = &p.vehicle;
        let next = if how == Sample::Answered { *f_cmd } else { self.applied };
        self.applied = next;
        // The rotors' speeds follow the thrust they give: a rotor handled as failed at what is
        // left of it (the plant's loss scales the thrust, and its speed with it).
        let left = self.thrust_left(g);
        let omega_before = v.omega_r(&self.f_prod.component_mul(&left));
        self.f_prod = if p.motor_tau > 0.0 { lag_towards(&self.f_prod, &next, self.lags.motor) } else { next };
        self.f_prod_doubt = lag_towards(&self.f_prod_doubt, &next, self.lags.doubt);
        // The model of what the rotors give, the probed rotor left out (its probe is a question).
        let f = if probing { self.f_prod.component_mul(&left) } else { self.f_prod };
        // The reaction of the modelled speed change on the body, -J_m dOmega/dt about z (a jump
        // when the lag is not told: the plant spreads the same impulse over its own lag).
        let reaction =
            if p.rotor_reaction { -v.j_m * (v.omega_r(&f.component_mul(&left)) - omega_before) / ts } else { 0.0 };
        let w = self.alloc.wrench(&f);
        let u = Vector4::new(w[1], w[2], w[3], w[0]);
        let xi = known_accelerations(v, &inp.euler_rates, v.omega_r(&f));
        let mut delta = fdi::known_term(v, &xi, &inp.euler, inp.vel[2], w[0]);
        delta[2] += reaction / v.iz;
        // (f_mean stays over the modelled command: the ratio is of what the probe asked)
        self.step_est.predict(&self.obs_gains, &self.f_prod, &u, &delta, ts);
        let fd = if probing { self.f_prod_doubt.component_mul(&left) } else { self.f_prod_doubt };
        let wd = self.alloc.wrench(&fd);
        let u_doubt = Vector4::new(wd[1], wd[2], wd[3], wd[0]);
        self.step_doubt.predict(&self.obs_gains, &self.f_prod_doubt, &u_doubt, &delta, ts);
        self.step_ticks = self.step_ticks.saturating_add(1);
        self.observer.predict(&self.obs_gains, c, &u, &delta, ts);
    }
}

/// The spin mode entered from the four-rotor mode flies the failed rotor at this share of
/// what its estimated effectiveness leaves (`Controller::spin_extra`).
pub const SPIN_EXTRA_SHARE: f64 = 0.8;
/// ... if that effectiveness is at least this, and the four-rotor mode has flown for this long
/// [s] (the estimate has settled: eta_filter is 0.05 s).
pub const SPIN_EXTRA_ETA_MIN: f64 = 0.1;
pub const SPIN_EXTRA_SETTLE: f64 = 0.2;
/// ... and only as much as the pair lacks for this thrust over m g.
pub const SPIN_EXTRA_MARGIN: f64 = 1.3;
/// The spin mode entered with nothing known of the failed rotor commands it `spin_probe` F_max
/// (unmatched, its torque is eta spin_probe F_max L: for a 0.9 loss a twentieth of F_max L) for
/// this long [s] after the switch, ...
pub const SPIN_PROBE_WINDOW: f64 = 0.25;
/// ... reads the body's angular momentum from this time on (the rotors' lag, the spin-down of
/// the opposite rotor) to the window's last measurement (fdi::Probe) ...
pub const SPIN_PROBE_WAIT: f64 = 0.1;
/// ... and flies what the rotor gives (spin_extra) if its effectiveness reads at least this.
pub const SPIN_PROBE_ETA_MIN: f64 = 0.02;

/// Four-rotor mode: the heading is tracked again only below this yaw rate [rad/s].
pub const YAW_RESUME_RATE: f64 = 0.5;

/// The four-rotor mode's heading reference: the nearest equivalent of `psi_ref` (turns given up
/// are never unwound), or, while the rotors cannot give the yaw torque asked for (`given_up`) or
/// the vehicle still turns faster than YAW_RESUME_RATE, the heading itself: the yaw loop then
/// only damps the turn (a reference pulling it round would flip its demand each half turn, and
/// past half a turn pull it on: a 0.59 loss at 2.2 x hover spun up from 2 to 7 rad/s that way
/// and was lost).
pub fn four_rotor_heading(psi_ref: f64, heading: f64, yaw_rate: f64, given_up: bool) -> f64 {
    if given_up || yaw_rate.abs() > YAW_RESUME_RATE {
        heading
    } else {
        heading + wrap_pi(psi_ref - heading)
    }
}

/// Rate-gain margin of the attitude loops sampled at the master's step: K T_d at most this.
pub const ATT_DELAY_MARGIN: f64 = 0.6;
/// Yaw at the master's step: K T_r at most this (delayed_gains).
pub const YAW_REACTION_MARGIN: f64 = 0.5;

/// The attitude gains for a loop sampled at `comm_step` with one step of delay (Config::long_steps).
/// Near the sliding surface the ASMC is a rate loop e'' ~ -(c + Gamma / phi) e' (the switching
/// term inside its boundary layer adds Gamma / phi); the held command reaches the rotors after
/// the step's delay, half a step of hold and the lag the loop sees, T_d = 1.5 h + motor_tau / MOTOR_LEAD
/// (+ LAG_DOUBT / 2 with no lag told), and a rate
/// loop of gain K has the phase margin 90 deg - K T_d: beyond K T_d ~ 0.6 it rings, and the
/// switching gain, adapted from |s|, grows with the ringing to Gamma_max (a limit cycle of
/// +-2 rad/s in yaw at 10 ms steps, read as faults). So c is scaled down to at most 0.6 / T_d (v
/// with its square: the damping of the PID kept) and Gamma capped at what the rest leaves.
/// Yaw: a rotor whose speed changes gives the body the reaction impulse J_m dOmega, which the
/// drag torque d/b dF takes T_r = J_m / (2 d Omega_hover) to match (~0.17 s): over a step the yaw
/// rate answers the command itself, r ~ T_r U_psi / Iz, so a yaw rate gain K closes a sampled
/// loop of gain K T_r with a step of delay, which oscillates beyond ~0.5 (whether the lag is told
/// or not: the plant's rotors have one). The yaw gain is also kept below 0.5 / T_r.
pub fn delayed_gains(k: &control::AsmcGains, cfg: &Config, yaw: bool) -> control::AsmcGains {
    // A controller told no lag allows for half of LAG_DOUBT: motors of users' plants lag
    // whether or not the controller is told (at 20 ms steps with an 18 ms lag not told, the loop
    // designed for none rings into a limit cycle).
    let untold = if cfg.motor_tau == 0.0 { 0.5 * LAG_DOUBT } else { 0.0 };
    let td = 1.5 * cfg.hold() + cfg.lag_seen() + untold;
    let v = &cfg.vehicle;
    let t_r = v.j_m / (2.0 * v.d * (v.hover_thrust() / v.b).sqrt());
    // With rotor_reaction the yaw command is shaped for the reaction (Controller::tick), and the
    // yaw loop is again one of Iz psi'' = U.
    let k_max = if yaw && !cfg.rotor_reaction {
        (ATT_DELAY_MARGIN / td).min(YAW_REACTION_MARGIN / t_r)
    } else {
        ATT_DELAY_MARGIN / td
    };
    let mut k = *k;
    if k.c > k_max {
        let r = k_max / k.c;
        k.c *= r;
        k.v *= r * r;
    }
    k.gamma_max = k.gamma_max.min((k_max - k.c).max(0.0) * k.phi);
    // Near the sliding surface the RBF weights' adaptation (eq. 48) closes a loop on s of its
    // own, s' = -W^T D with (W^T D)' = alpha2 |D|^2 s, which only the switching term damps:
    // s'' + (Gamma / phi) s' + alpha2 |D|^2 s = 0, an oscillator of 16 rad/s on the default
    // gains. Where the cap leaves Gamma below gamma0, alpha2 goes down with the square of the
    // cap, so that the oscillator keeps the damping ratio it has at gamma0 (none at 20 ms steps:
    // left undamped, it grew into a roll limit cycle of +-10 to 60 degrees in the four-rotor mode,
    // the three partial losses lost in the campaign; docs/ftc_real_motors.md section 12).
    if k.gamma0 > 0.0 && k.gamma_max < k.gamma0 {
        k.alpha2 *= (k.gamma_max / k.gamma0).powi(2);
    }
    k
}

/// The natural frequency of each axis's set-point filter over `filter_wn`: 1 on the paper's
/// vehicle and on more agile ones; on a less agile vehicle (less angular acceleration per newton of
/// thrust: m L / Ix for roll, m L / Iy for pitch, (d/b) m / Iz for yaw, against the paper
/// vehicle's) slower by the square root of the ratio, so that a step of the attitude set-point
/// asks the rotors for the same share of their thrust as on the paper's vehicle (the filter's
/// peak acceleration goes with wn^2). Unscaled, vehicles of 2 to 4 times the paper's mass (and,
/// scaled alike, 1.3 to 1.6 times its length) were asked for 1.3 to 1.6 times that share at the
/// circle's start, which an untold motor lag made the diagnosis read as a loss (48 false alarms,
/// 23 of them lost, in 10,000 runs of `campaign --vehicle-mass 0.25 4`).
pub fn filter_scale(v: &Vehicle) -> [f64; 3] {
    let p = Vehicle::default();
    let ratio = [
        (v.m * v.l / v.ix) / (p.m * p.l / p.ix),
        (v.m * v.l / v.iy) / (p.m * p.l / p.iy),
        (v.d_over_b() * v.m / v.iz) / (p.d_over_b() * p.m / p.iz),
    ];
    ratio.map(|r| if r < 1.0 { r.sqrt() } else { 1.0 })
}

/// The angle in [-pi, pi).
pub fn wrap_pi(a: f64) -> f64 {
    (a + PI).rem_euclid(2.0 * PI) - PI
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_four_rotor_heading_is_tracked_again_only_when_the_turn_has_slowed() {
        // Heading 3 rad (and 3 + 2 pi), psi_ref 0: the nearest equivalent is behind (0, 2 pi);
        // turning fast or with yaw given up, the heading itself.
        assert_eq!(four_rotor_heading(0.0, 3.0, 0.3, false), 0.0);
        assert!((four_rotor_heading(0.0, 3.0 + 2.0 * PI, -0.3, false) - 2.0 * PI).abs() < 1e-12);
        // Just past half a turn the nearest equivalent is ahead (2 pi): only a slow turn goes there.
        assert!((four_rotor_heading(0.0, 3.3, 0.2, false) - 2.0 * PI).abs() < 1e-12);
        assert_eq!(four_rotor_heading(0.0, 3.3, 1.0, false), 3.3);
        assert_eq!(four_rotor_heading(0.0, 3.3, -1.0, false), 3.3);
        assert_eq!(four_rotor_heading(0.0, 3.3, 0.0, true), 3.3);
    }
}
