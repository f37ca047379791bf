//! The configuration fixed at initialization, its regime predicates, and the gains tunable at
//! any communication point.

use quad_model::Vehicle;
use serde::{Deserialize, Serialize};

use crate::control::spin::SpinWeights;
use crate::control::{AsmcGains, PositionGains};
use crate::fdi::IndicatorRule;
use crate::supervisor::FtcMode;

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
    /// gives (`State::probing`); 0: off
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
    /// Raw jumps of the references are flown as a bounded motion (control::shape)
    pub shape_references: bool,
    /// the plant's rotor and parasitic drag as the controller is told it (fed forward)
    pub aero: quad_model::aero::Aero,
}

impl Config {
    /// Whether the spin mode uses the design augmented with the motors and the step delay.
    pub fn augmented(&self) -> bool {
        self.design_lag() > 0.0 || self.delayed()
    }

    /// Whether the spin mode's transition may be planned (control::plan): physical rotors (with
    /// a lag told, or the design lag standing in for one not told, then only below
    /// plan::UNTOLD_MARGIN), a window.
    pub fn plans(&self) -> bool {
        self.ftc == FtcMode::Spin && self.thrust_limits && self.design_lag() > 0.0 && self.plan_window > 0.0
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

/// The torque weight and design rate of the augmented spin-mode design when no lag is told
/// (Config::spin_aug_design). A lag told is flown best with less torque (spin_aug_r_torque 300:
/// at a low thrust margin torque costs thrust; a quarter fewer losses in the campaign's hard
/// cases); untold, that design loses a 50 ms plant lag to a limit cycle, which these hold.
pub const UNTOLD_R_TORQUE: f64 = 100.0;
pub const UNTOLD_R_MIN: f64 = 5.0;

/// At long communication steps the fault estimate is also taken under a lag this much longer
/// than told (fdi::observe): the users' plants have motors of 20 to 60 ms, whether the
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
    /// the reference shaper's limits (control::shape)
    pub shape: crate::control::ShapeLimits,
}
