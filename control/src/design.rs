//! The design: everything the controller derives from its `Config` once, at initialization
//! (the allocation, the observer gains, the spin-mode LQR schedules, the lags' per-tick factors
//! and the regime the configuration puts the tick in). Immutable and never serialized: a
//! restored state rebuilds it from its configuration.

use quad_model::Vehicle;
use serde::{Deserialize, Serialize};

use crate::allocation::Allocation;
use crate::config::{Config, LAG_DOUBT};
use crate::control::spin::{self, Schedule};
use crate::control::{plan, Reach};
use crate::fdi::ObserverGains;
use crate::supervisor::{FtcMode, SPIN_EXTRA_MARGIN, SPIN_EXTRA_SHARE};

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

/// What the configuration decides for every tick (the predicates of `Config`, evaluated once).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Regime {
    /// ftc_mode 2: the spin mode handles a total loss
    pub spin_ftc: bool,
    /// partial losses flown on four rotors (ftc_mode 2 with thrust limits)
    pub partial_on: bool,
    /// the spin mode's pair limits (augmented design with thrust limits)
    pub pair_limits: bool,
    /// Config::delayed
    pub delayed: bool,
    /// Config::delayed_attitude
    pub delayed_attitude: bool,
    /// Config::plans
    pub plans: bool,
    /// the spin mode may probe the failed rotor (`State::probing`)
    pub can_probe: bool,
    /// the command at which a rotor counts as at its limit
    pub at_max: f64,
    /// the thrust the failed rotor and its opposite may add in the spin mode, at most
    /// (`Design::extra_thrust`)
    pub extra_short: f64,
}

/// Everything derived from the configuration (built once, at initialization).
#[derive(Clone, Debug, PartialEq)]
pub struct Design {
    pub alloc: Allocation,
    pub obs_gains: ObserverGains,
    /// spin-mode gain schedules, one per failed rotor (ftc_mode 2; empty otherwise)
    pub spin: Vec<Schedule>,
    pub lags: LagFactors,
    pub regime: Regime,
    /// the accelerations a feed-forward is flown within (control::shape)
    pub reach: Reach,
}

impl Design {
    /// The design of `cfg`, or why `cfg` has none.
    pub fn new(cfg: &Config) -> Result<Self, String> {
        cfg.vehicle.check()?;
        cfg.aero.check()?;
        let v = &cfg.vehicle;
        if !(cfg.ts.is_finite() && cfg.ts > 0.0) {
            return Err(format!("the sample time Ts = {} is not a positive number", cfg.ts));
        }
        if cfg.thrust_limits && cfg.f_max.partial_cmp(&v.hover_thrust()) != Some(std::cmp::Ordering::Greater) {
            return Err(format!(
                "F_max = {:.4} N is not above the hover thrust m g / 4 = {:.4} N: four rotors cannot lift the vehicle \
                 (F_max is one rotor's largest thrust; m = {:.4} kg)",
                cfg.f_max,
                v.hover_thrust(),
                v.m
            ));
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
            check_spin(cfg)?;
            spin_schedules(cfg)?
        } else {
            Vec::new()
        };
        let reach = if cfg.thrust_limits { Reach::of(cfg.f_max, v.m, v.g) } else { Reach::UNBOUNDED };
        Ok(Design { alloc, obs_gains, spin, lags: LagFactors::new(cfg), regime: Regime::new(cfg), reach })
    }

    /// The thrust the failed rotor at effectiveness `eta` and its opposite each give in the spin
    /// mode (`spin_extra`): a share of it, and only what the pair lacks for a margin of
    /// SPIN_EXTRA_MARGIN (a mismatch of the two is a torque the spin mode can only steer around).
    pub fn extra_thrust(&self, f_max: f64, eta: f64) -> f64 {
        (SPIN_EXTRA_SHARE * eta * f_max).min(self.regime.extra_short)
    }
}

impl Regime {
    fn new(cfg: &Config) -> Self {
        let v = &cfg.vehicle;
        let spin_ftc = cfg.ftc == FtcMode::Spin;
        let partial_on = cfg.partial_losses && spin_ftc && cfg.thrust_limits;
        let short = 0.5 * (SPIN_EXTRA_MARGIN * v.m * v.g - 2.0 * cfg.f_max);
        let extra_short = short.max(0.0);
        Regime {
            spin_ftc,
            partial_on,
            pair_limits: cfg.augmented() && cfg.thrust_limits,
            delayed: cfg.delayed(),
            delayed_attitude: cfg.delayed_attitude(),
            plans: cfg.plans(),
            can_probe: cfg.spin_probe > 0.0
                && partial_on
                && (SPIN_EXTRA_SHARE * 1.0 * cfg.f_max).min(extra_short) > 0.0,
            at_max: cfg.f_max * (1.0 - 1e-9),
            extra_short,
        }
    }
}

/// The spin mode's parameters: within their ranges.
fn check_spin(cfg: &Config) -> Result<(), String> {
    let plan = [cfg.plan_window, cfg.plan_horizon, cfg.plan_margin];
    if !plan.iter().all(|x| x.is_finite() && *x >= 0.0) || cfg.plan_horizon > plan::HORIZON_MAX {
        return Err(format!(
            "plan_window = {}, plan_horizon = {} and plan_margin = {} must be finite and non-negative, \
             plan_horizon at most {} s",
            cfg.plan_window,
            cfg.plan_horizon,
            cfg.plan_margin,
            plan::HORIZON_MAX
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
    Ok(())
}

/// The spin-mode LQR schedules, one per failed rotor.
fn spin_schedules(cfg: &Config) -> Result<Vec<Schedule>, String> {
    let v = &cfg.vehicle;
    // The 4-state design as before, or the one augmented with the motors and the delay.
    let (w, r_min) = if cfg.augmented() { cfg.spin_aug_design() } else { (cfg.spin, spin::R_MIN) };
    let comm = if cfg.delayed() { cfg.comm_step } else { 0.0 };
    let lag = cfg.design_lag();
    // (tilted throughout, the spin mode has no other tilted spin to enter)
    let plan_tilt = if cfg.opposite_fraction > 0.0 { 0.0 } else { cfg.plan_tilt };
    (0..4)
        .map(|j| {
            Schedule::new(v, j, &w, cfg.ts, lag, comm, r_min).map(|s| {
                s.tilted(v, cfg.opposite_fraction, cfg.opposite_tilt_max).planned_tilt(v, plan::TILT_SHARE, plan_tilt)
            })
        })
        .collect()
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing;

    #[test]
    fn the_regime_follows_the_configuration() {
        let cfg = testing::config();
        let d = testing::design();
        let r = d.regime;
        assert!(r.spin_ftc && r.partial_on && r.can_probe && r.pair_limits);
        // No lag told: the transition planned with the design lag standing in, the attitude
        // loops' own gains; without thrust limits nothing to plan.
        assert!(r.plans && !r.delayed && !r.delayed_attitude);
        assert!(!Regime::new(&Config { thrust_limits: false, ..cfg }).plans);
        assert_eq!(d.spin.len(), 4);
        let r = Regime::new(&Config { motor_tau: 0.03, ..cfg });
        assert!(r.plans && r.delayed_attitude && !r.delayed);
        // ftc_mode 1: no spin tables, no partial losses, nothing to probe.
        let d = Design::new(&Config { ftc: FtcMode::Paper, ..cfg }).unwrap();
        assert!(d.spin.is_empty() && !d.regime.can_probe && !d.regime.partial_on && !d.regime.spin_ftc);
    }

    #[test]
    fn a_configuration_without_a_design_is_refused() {
        let cfg = testing::config();
        for bad in [
            Config { ts: 0.0, ..cfg },
            Config { motor_tau: -1.0, ..cfg },
            Config { comm_step: f64::NAN, ..cfg },
            Config { spin_probe: 2.0, ..cfg },
            Config { plan_horizon: 10.0, ..cfg },
            Config { plan_tilt: 2.0, ..cfg },
        ] {
            assert!(Design::new(&bad).is_err(), "{bad:?}");
        }
    }

    #[test]
    fn the_extra_thrust_is_a_share_of_the_rotor_and_at_most_what_the_pair_lacks() {
        let cfg = testing::config();
        let d = testing::design();
        let v = &cfg.vehicle;
        let short = 0.5 * (SPIN_EXTRA_MARGIN * v.m * v.g - 2.0 * cfg.f_max);
        assert!(short > 0.0);
        assert_eq!(d.extra_thrust(cfg.f_max, 1.0), short);
        assert_eq!(d.extra_thrust(cfg.f_max, 0.01), SPIN_EXTRA_SHARE * 0.01 * cfg.f_max);
        // A pair that lifts the margin alone gets nothing from the failed rotor: no probe.
        let r = Regime::new(&Config { f_max: 10.0, ..cfg });
        assert_eq!(r.extra_short, 0.0);
        assert!(!r.can_probe);
    }
}
