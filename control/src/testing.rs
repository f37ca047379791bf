//! The configuration, gains and inputs the stages' unit tests start from: the FMU's defaults
//! (the paper's vehicle, ftc_mode 2 with thrust limits, 1 ms ticks), hovering at 1 m.

use std::sync::OnceLock;

use nalgebra::{Vector3, Vector4};

use crate::config::{Config, Gains, PartialRule};
use crate::control::spin::SpinWeights;
use crate::control::{AsmcGains, PositionGains};
use crate::design::Design;
use crate::fdi::observe::Observed;
use crate::fdi::{Correction, IndicatorRule, V8};
use crate::io::Inputs;
use crate::supervisor::FtcMode;

pub fn config() -> Config {
    Config {
        vehicle: Default::default(),
        ts: 1e-3,
        ftc: FtcMode::Spin,
        f_max: 3.985,
        thrust_limits: true,
        body_rates_from_euler: false,
        obs: [5.0, 1e-4, 1e-3, 0.005, 1.0],
        spin: SpinWeights { q_rate: 1.0, q_dir: 1e3, r_torque: 1e2 },
        opposite_fraction: 0.0,
        opposite_tilt_max: 0.1,
        plan_window: 2.0,
        plan_horizon: 0.8,
        plan_margin: 1.3,
        plan_tilt: 0.2,
        spin_probe: 0.15,
        land_after_fault: false,
        max_step_ticks: 3_600_000,
        motor_tau: 0.0,
        comm_step: 0.0,
        spin_aug: SpinWeights { q_rate: 1.0, q_dir: 300.0, r_torque: 300.0 },
        spin_aug_r_min: 5.5,
        partial_losses: true,
        rotor_reaction: true,
        shape_references: true,
        aero: Default::default(),
    }
}

pub fn gains(cfg: &Config) -> Gains {
    let att = |c: f64, v: f64, gamma0: f64, alpha1: f64, alpha2: f64| AsmcGains {
        c,
        v,
        gamma0,
        alpha1,
        alpha2,
        phi: 0.5,
        gamma_max: 50.0,
        w_max: 50.0,
        sigma: 2.0,
        int_max: 1.0,
    };
    Gains {
        rule: IndicatorRule {
            d_t: 0.7,
            n_trigger: 1,
            cmd_floor: 0.1 * cfg.vehicle.hover_thrust(),
            sat_level: 0.5,
            n_confirm: 1,
        },
        att: [att(16.0, 64.0, 5.0, 2.0, 100.0), att(16.0, 64.0, 5.0, 2.0, 100.0), att(8.0, 16.0, 2.0, 1.0, 5.0)],
        pos: PositionGains {
            kp: Vector3::new(4.0, 4.0, 36.0),
            kd: Vector3::new(4.0, 4.0, 12.0),
            ki: Vector3::new(0.5, 0.5, 12.0),
            tilt_max: 0.5,
            int_max: 2.0,
        },
        filter_wn: 20.0,
        land_rate: 0.3,
        partial: PartialRule {
            level: 0.3,
            n_ticks: 10,
            margin: 0.2,
            eta_min: 0.2,
            total_level: 1.2,
            n_escalate: 30,
            eta_filter: 0.05,
        },
        spin_boost: 0.2,
        spin_boost_thrust: 1.25,
        shape: crate::control::ShapeLimits {
            speed: 2.0,
            accel: 2.0,
            jerk: 8.0,
            climb: 1.0,
            sink: 0.5,
            yaw_rate: 1.0,
            jump: 0.05,
        },
    }
}

/// At rest at 1 m, the reference there.
pub fn hover() -> Inputs {
    Inputs { pos: Vector3::new(0.0, 0.0, 1.0), r: Vector3::new(0.0, 0.0, 1.0), ..Default::default() }
}

/// An observe stage's output in free flight with no fault estimate: torque estimates `loe`,
/// modelled thrust `f_prod`.
pub fn observed(loe: Vector4<f64>, f_prod: Vector4<f64>) -> Observed {
    let correction = Correction { vf: Vector4::zeros(), corr: V8::zeros() };
    Observed {
        f_prod,
        omega: 0.0,
        xi: Vector3::zeros(),
        correction,
        f_o: Vector4::zeros(),
        loe,
        long_steps: false,
        near_ground: false,
        resting: false,
    }
}

/// The design of `config()`, built once for all the tests (its LQR tables take a while
/// unoptimised).
pub fn design() -> &'static Design {
    static DESIGN: OnceLock<Design> = OnceLock::new();
    DESIGN.get_or_init(|| Design::new(&config()).unwrap())
}

/// What eq. (1)'s Euler-rate observer reads of a rigid body at attitude `e`, Euler rates `de`
/// and residual rotor speed `omega` under the torques and thrust `tau` (observer order U_phi,
/// U_theta, U_psi, U_T) when the model assumes `u`: I (e'' - xi) - u, and the thrust row the
/// vertical force lost.
pub fn euler_reading(
    v: &quad_model::Vehicle,
    e: &Vector3<f64>,
    de: &Vector3<f64>,
    omega: f64,
    tau: &nalgebra::Vector4<f64>,
    u: &nalgebra::Vector4<f64>,
) -> nalgebra::Vector4<f64> {
    use quad_model::dynamics::known_accelerations;
    use quad_model::kinematics::{body_from_euler_rates, euler_rate_terms, euler_rates_from_body};
    let j = v.inertia();
    let w = body_from_euler_rates(e, de);
    let h = j.component_mul(&w) + Vector3::z() * (v.j_m * omega);
    let t3 = Vector3::new(tau[0], tau[1], tau[2]);
    let w_dot = (t3 - w.cross(&h) - v.k_rot.component_mul(&w)).component_div(&j);
    let eta_dd = euler_rates_from_body(e, &(w_dot - euler_rate_terms(e, de).1));
    let read = j.component_mul(&(eta_dd - known_accelerations(v, de, omega)));
    let tilt = e[0].cos() * e[1].cos();
    nalgebra::Vector4::new(read[0] - u[0], read[1] - u[1], read[2] - u[2], (tau[3] - u[3]) * tilt)
}
