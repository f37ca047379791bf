//! The quadcopter plant: the paper's model (eq. 1) and a rigid-body model, rotors with limits,
//! faults and an optional motor lag, ground contact, and fixed-step RK4 ([`sim`] runs them over
//! communication steps with scheduled faults and sensor noise; the rigid body flies in the wind
//! of [`wind`] with the drag of quad_model::aero). No FMI here: the FMU crate
//! `quadplant` binds this to the fmi2-cs runtime.
//!
//! Frames and conventions (docs/design.md): z up, ZYX Euler angles, rotor 1 at +x, 2 at -y,
//! 3 at -x, 4 at +y; rotors 1 and 3 spin about -z (reaction torque +z).
#![forbid(unsafe_code)]

pub mod rotors;
pub mod sim;
pub mod wind;

use nalgebra::{Quaternion, SVector, UnitQuaternion, Vector3, Vector4};
use serde::{Deserialize, Serialize};

pub use rotors::Rotors;

use quad_model::aero::Aero;
use quad_model::dynamics::{angular_accelerations, rigid_body_rhs_in_air, rk4};
use quad_model::kinematics::{body_from_euler_rates, euler_rates_from_body, rotation_zyx};
use quad_model::mixer::wrench;
pub use quad_model::Vehicle;

/// Which equations of motion.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum ModelKind {
    /// Eq. (1) with the restored signs: Euler-angle rates treated as body rates.
    Paper,
    /// Rigid body: unit quaternion, body rates, I w' = tau - w x (I w + J_m Omega e3) - K w.
    RigidBody,
}

/// What the sensors see (before noise): the controller's inputs.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Outputs {
    pub pos: Vector3<f64>,
    pub vel: Vector3<f64>,
    /// phi, theta, psi (psi continuous: it grows without wrapping when the vehicle spins)
    pub euler: Vector3<f64>,
    pub euler_rates: Vector3<f64>,
    /// Body rates p, q, r
    pub body_rates: Vector3<f64>,
}

/// The dynamic state of either model.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum Dynamics {
    /// [x y z phi theta psi x' y' z' phi' theta' psi']
    Paper(SVector<f64, 12>),
    /// [x y z vx vy vz qw qx qy qz p q r] with the quaternion rotating body to world; and the
    /// continuous (unwrapped) yaw of the last sub-step.
    RigidBody(SVector<f64, 13>, f64),
}

fn quat(x: &SVector<f64, 13>) -> UnitQuaternion<f64> {
    UnitQuaternion::new_unchecked(Quaternion::new(x[6], x[7], x[8], x[9]))
}

/// Nearest angle to `prev` that equals `a` modulo 2 pi.
fn unwrap_near(a: f64, prev: f64) -> f64 {
    a + turns_near(a, prev)
}

/// The whole turns (a multiple of 2 pi) that take `a` nearest to `prev` (a constant of the
/// Jacobian: sim::me's outputs add it to a dual-number yaw).
fn turns_near(a: f64, prev: f64) -> f64 {
    let tau = std::f64::consts::TAU;
    tau * ((prev - a) / tau).round()
}

impl Dynamics {
    /// At rest at `pos` with yaw `psi`.
    pub fn at_rest(kind: ModelKind, pos: Vector3<f64>, psi: f64) -> Self {
        match kind {
            ModelKind::Paper => {
                let mut x = SVector::<f64, 12>::zeros();
                x.fixed_rows_mut::<3>(0).copy_from(&pos);
                x[5] = psi;
                Dynamics::Paper(x)
            }
            ModelKind::RigidBody => {
                let mut x = SVector::<f64, 13>::zeros();
                x.fixed_rows_mut::<3>(0).copy_from(&pos);
                let q = UnitQuaternion::from_euler_angles(0.0, 0.0, psi);
                x[6] = q.w;
                x[7] = q.i;
                x[8] = q.j;
                x[9] = q.k;
                Dynamics::RigidBody(x, psi)
            }
        }
    }

    pub fn outputs(&self) -> Outputs {
        match self {
            Dynamics::Paper(x) => {
                let euler = Vector3::new(x[3], x[4], x[5]);
                let euler_rates = Vector3::new(x[9], x[10], x[11]);
                Outputs {
                    pos: Vector3::new(x[0], x[1], x[2]),
                    vel: Vector3::new(x[6], x[7], x[8]),
                    euler,
                    euler_rates,
                    body_rates: body_from_euler_rates(&euler, &euler_rates),
                }
            }
            Dynamics::RigidBody(x, psi_c) => {
                let (phi, theta, psi) = quat(x).euler_angles();
                let euler = Vector3::new(phi, theta, unwrap_near(psi, *psi_c));
                let w = Vector3::new(x[10], x[11], x[12]);
                Outputs {
                    pos: Vector3::new(x[0], x[1], x[2]),
                    vel: Vector3::new(x[3], x[4], x[5]),
                    euler,
                    euler_rates: euler_rates_from_body(&euler, &w),
                    body_rates: w,
                }
            }
        }
    }

    /// The world-frame direction of the thrust axis (body z).
    pub fn thrust_axis(&self) -> Vector3<f64> {
        match self {
            Dynamics::Paper(x) => rotation_zyx(&Vector3::new(x[3], x[4], x[5])).column(2).into(),
            Dynamics::RigidBody(x, _) => quat(x) * Vector3::z(),
        }
    }

    /// One RK4 step of length `h` with the rotor thrusts `f` held.
    pub fn rk4(&mut self, v: &Vehicle, f: &Vector4<f64>, h: f64) {
        self.rk4_with(v, f, 0.0, h);
    }

    /// The same with an extra yaw torque `tau_z` [N m] (the rotors' reaction to their own
    /// acceleration, Rotors::reaction).
    pub fn rk4_with(&mut self, v: &Vehicle, f: &Vector4<f64>, tau_z: f64, h: f64) {
        self.rk4_in_air(v, &Aero::default(), &Vector3::zeros(), f, tau_z, h);
    }

    /// The same in the wind `wind` [m/s, world] with the drag `aero` (the rigid body; the paper's
    /// eq. 1 flies in still air and ignores both).
    pub fn rk4_in_air(&mut self, v: &Vehicle, aero: &Aero, wind: &Vector3<f64>, f: &Vector4<f64>, tau_z: f64, h: f64) {
        let mut u = wrench(v, f);
        u[3] += tau_z;
        let om = v.omega_r(f);
        match self {
            Dynamics::Paper(x) => *x = rk4(|s| paper_rhs(v, &u, om, s), x, h),
            Dynamics::RigidBody(x, psi_c) => {
                *x = rk4(|s| rigid_body_rhs_in_air(v, aero, wind, &u, om, s), x, h);
                let n = (x[6] * x[6] + x[7] * x[7] + x[8] * x[8] + x[9] * x[9]).sqrt();
                for i in 6..10 {
                    x[i] /= n;
                }
                *psi_c = unwrap_near(quat(x).euler_angles().2, *psi_c);
            }
        }
    }

    pub fn pos(&self) -> Vector3<f64> {
        match self {
            Dynamics::Paper(x) => Vector3::new(x[0], x[1], x[2]),
            Dynamics::RigidBody(x, _) => Vector3::new(x[0], x[1], x[2]),
        }
    }

    /// The velocity [m/s, world].
    pub fn vel(&self) -> Vector3<f64> {
        match self {
            Dynamics::Paper(x) => Vector3::new(x[6], x[7], x[8]),
            Dynamics::RigidBody(x, _) => Vector3::new(x[3], x[4], x[5]),
        }
    }

    /// Ground contact: puts the vehicle on z = 0 at rest (attitude kept, rates zeroed).
    fn land(&mut self) {
        match self {
            Dynamics::Paper(x) => {
                x[2] = 0.0;
                for i in 6..12 {
                    x[i] = 0.0;
                }
            }
            Dynamics::RigidBody(x, _) => {
                x[2] = 0.0;
                for i in [3, 4, 5, 10, 11, 12] {
                    x[i] = 0.0;
                }
            }
        }
    }
}

/// Eq. (1) with the restored signs of docs/equations.md (including the corrected y equation).
fn paper_rhs(v: &Vehicle, u: &Vector4<f64>, om: f64, s: &SVector<f64, 12>) -> SVector<f64, 12> {
    let (phi, theta, psi) = (s[3], s[4], s[5]);
    let (dphi, dtheta, dpsi) = (s[9], s[10], s[11]);
    let (sp, cp) = phi.sin_cos();
    let (st, ct) = theta.sin_cos();
    let (ss, cs) = psi.sin_cos();
    let ut = u[0];
    let mut d = SVector::<f64, 12>::zeros();
    d[0] = s[6];
    d[1] = s[7];
    d[2] = s[8];
    d[3] = dphi;
    d[4] = dtheta;
    d[5] = dpsi;
    d[6] = (ut * (cp * st * cs + sp * ss) - v.k_tr[0] * s[6]) / v.m;
    d[7] = (ut * (cp * st * ss - sp * cs) - v.k_tr[1] * s[7]) / v.m;
    d[8] = -v.g + (ut * cp * ct - v.k_tr[2] * s[8]) / v.m;
    let dd = angular_accelerations(v, &Vector3::new(dphi, dtheta, dpsi), om, &Vector3::new(u[1], u[2], u[3]));
    d.fixed_rows_mut::<3>(9).copy_from(&dd);
    d
}

/// Ground contact parameters and what it reports.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Ground {
    pub enabled: bool,
    /// A touchdown faster than this [m/s] is a crash.
    pub crash_speed: f64,
    pub on_ground: bool,
    /// Vertical speed at the last touchdown [m/s].
    pub impact_speed: f64,
    pub crashed: bool,
}

/// Tilt above which a touchdown is a crash (60 degrees).
pub const CRASH_TILT: f64 = std::f64::consts::FRAC_PI_3;

/// The whole vehicle: dynamics, rotors and ground.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Quad {
    pub vehicle: Vehicle,
    pub dyn_: Dynamics,
    pub rotors: Rotors,
    pub ground: Ground,
    /// Drag against the airspeed beyond K4..K6 (the rigid body only; none by default)
    pub aero: Aero,
    /// The wind at the vehicle over the next sub-step [m/s, world] (sim::Sim sets it)
    pub wind: Vector3<f64>,
}

/// What a sub-step of the ground model decided (for the log).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Contact {
    None,
    Touchdown { speed: f64, crashed: bool },
}

impl Quad {
    pub fn new(
        vehicle: Vehicle,
        kind: ModelKind,
        pos: Vector3<f64>,
        psi: f64,
        mut rotors: Rotors,
        ground: bool,
        crash_speed: f64,
    ) -> Self {
        let on_ground = ground && pos[2] <= 0.0;
        // A vehicle placed in the air is in hover trim: its rotors already give the hover thrust
        // (capped at F_max), as the controller assumes at its start. Started from rest, a lag
        // would drop it at every start (30 mm at 50 ms), and three rotors spinning up beside a
        // rotor lost from the start would react on the body as a yaw impulse no fault gives.
        // On the ground the rotors start at rest.
        if !on_ground {
            let f = vehicle.hover_thrust();
            rotors.lagged = Vector4::repeat(if rotors.limits { f.min(rotors.f_max) } else { f });
        }
        Quad {
            vehicle,
            dyn_: Dynamics::at_rest(
                kind,
                Vector3::new(pos[0], pos[1], if ground { pos[2].max(0.0) } else { pos[2] }),
                psi,
            ),
            rotors,
            ground: Ground { enabled: ground, crash_speed, on_ground, impact_speed: 0.0, crashed: false },
            aero: Aero::default(),
            wind: Vector3::zeros(),
        }
    }

    /// One sub-step of length `h`: rotors (with the commands and losses held), RK4, ground.
    pub fn substep(&mut self, cmd: &Vector4<f64>, loss: &Vector4<f64>, offset: &Vector4<f64>, h: f64) -> Contact {
        if self.ground.crashed {
            // A crash ends the flight: the wreck stays where it hit the ground, rotors stopped.
            self.rotors.produced = Vector4::zeros();
            return Contact::None;
        }
        let v = self.vehicle;
        let before = self.rotors.thrust(&self.rotors.lagged, loss, offset);
        let f = self.rotors.produce(cmd, loss, offset, h);
        // A rotor whose speed changes exchanges angular momentum with the body: the change of
        // J_m w_i reacts on it about z (I w' + J_m Omega' e3 = tau - w x h). Without a lag the
        // speeds reach the command within the sub-step and the same momentum J_m dOmega is
        // exchanged there, so the plant is continuous in motor_tau at 0 (rotor_reaction off:
        // the paper's eq. 1). The loss or offset changing is not a motor acceleration: both
        // thrusts are taken with this sub-step's loss.
        let tau_z = if self.rotors.reaction { -v.j_m * (v.omega_r(&f) - v.omega_r(&before)) / h } else { 0.0 };
        if self.ground.enabled && self.ground.on_ground {
            // Resting on the ground: it lifts off only when thrust beats weight.
            let lift = f.sum() * self.dyn_.thrust_axis()[2];
            if lift <= v.m * v.g {
                return Contact::None;
            }
            self.ground.on_ground = false;
        }
        self.dyn_.rk4_in_air(&v, &self.aero, &self.wind, &f, tau_z, h);
        if self.ground.enabled && self.dyn_.pos()[2] < 0.0 {
            let o = self.dyn_.outputs();
            let speed = (-o.vel[2]).max(0.0);
            let tilt = self.dyn_.thrust_axis()[2].clamp(-1.0, 1.0).acos();
            let crashed = speed > self.ground.crash_speed || tilt > CRASH_TILT;
            self.dyn_.land();
            self.ground.on_ground = true;
            self.ground.impact_speed = speed;
            self.ground.crashed |= crashed;
            return Contact::Touchdown { speed, crashed };
        }
        Contact::None
    }
}

#[cfg(test)]
mod tests;
