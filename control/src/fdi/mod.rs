//! Section 3.1: the adaptive sliding-mode Thau observer (ASMTO), the mapping of the fault
//! estimate to per-rotor lost thrust (eq. 5), and the threshold indicators (eq. 30).
//!
//! Names follow the paper: state x = [phi theta psi z phi' theta' psi' z'], input
//! u = [U_phi U_theta U_psi U_T] (note: not the order of eq. 2), C = I8, e_y = x_hat - y.
//! A = [[0, I4], [0, 0]], B = F = E_d = [0; diag(1/Ix, 1/Iy, 1/Iz, 1/m)] (E_d printed as a
//! column of ones cannot multiply the 4-vector v: docs/equations.md). Y = H, M1, M2, K_bar, Lambda
//! as printed in Section 4.1 (restored layout in docs/equations.md); Q = 100 I8 only enters the
//! design of K_bar, not the update. The observer is integrated with forward Euler at T = Ts.

use nalgebra::{SMatrix, SVector, Vector3, Vector4};
use serde::{Deserialize, Serialize};

mod diagnose;
pub mod observe;
pub mod probe;

pub use diagnose::{diagnose, IMPLAUSIBLE_HOLD, LEVEL_PLAUSIBLE, LOE_PLAUSIBLE};
pub use observe::observer_y;

pub type V8 = SVector<f64, 8>;
pub type M8 = SMatrix<f64, 8, 8>;
pub type M48 = SMatrix<f64, 4, 8>;

/// The observer's fixed matrices and gains (computed in fmi2ExitInitializationMode).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ObserverGains {
    /// diag(1/Ix, 1/Iy, 1/Iz, 1/m): the non-zero block of B
    pub g: Vector4<f64>,
    pub y: M8,
    pub m1: M48,
    pub m2: M48,
    pub k_bar: M8,
    /// (Ix, Iy, Iz, m) over the paper's vehicle's: the printed gains are the paper's design, so
    /// they are applied to the accelerations a fault causes (M1 and the sliding term scaled by
    /// kappa), and the observer's error dynamics are the paper's on any vehicle (unscaled, a
    /// vehicle of a fifth of the inertia makes the loop of eq. 19 five times faster, beyond
    /// forward Euler at 1 ms: the estimate diverges). 1 on the paper's vehicle.
    pub kappa: Vector4<f64>,
    pub lambda: f64,
    /// s' = alpha |M2 e_y| (not given in the paper)
    pub alpha: f64,
    /// k_hat' = l_k |H e_y|^2 (not given in the paper)
    pub l_k: f64,
    /// Projection bounds: the adaptive gains only grow, so they are capped (docs/equations.md:
    /// unbounded, the observer diverges tens of seconds after a failure).
    pub s_max: f64,
    pub k_max: f64,
}

impl ObserverGains {
    /// The paper's printed matrices. M2: rows 1-3 as printed (117/17008, 117/17014, 67/9817);
    /// row 4 recomputed from E_d^T Y with 1/m (the printed 4/555 was computed with the arm
    /// length 0.23 where 1/m belongs), of the paper's vehicle (Vehicle::default, the design's).
    pub fn paper(ix: f64, iy: f64, iz: f64, m: f64, lambda: f64, alpha: f64, l_k: f64, s_max: f64, k_max: f64) -> Self {
        let (a, r) = (0.87, 127.62);
        let p = quad_model::Vehicle::default();
        let mut y = M8::zeros();
        let mut k_bar = M8::zeros();
        let mut m1 = M48::zeros();
        let mut m2 = M48::zeros();
        let m2_printed = [(117.0, 17008.0), (117.0, 17014.0), (67.0, 9817.0), (a / p.m, r / p.m)];
        let kappa = Vector4::new(ix / p.ix, iy / p.iy, iz / p.iz, m / p.m);
        for i in 0..4 {
            y[(i, i)] = r;
            y[(i + 4, i + 4)] = r;
            y[(i, i + 4)] = a;
            y[(i + 4, i)] = a;
            k_bar[(i, i)] = 200.0;
            k_bar[(i + 4, i + 4)] = 200.0;
            k_bar[(i, i + 4)] = 1.0;
            k_bar[(i + 4, i)] = 1.0;
            m1[(i, i)] = a * kappa[i];
            m1[(i, i + 4)] = r * kappa[i];
            m2[(i, i)] = m2_printed[i].0;
            m2[(i, i + 4)] = m2_printed[i].1;
        }
        ObserverGains {
            g: Vector4::new(1.0 / ix, 1.0 / iy, 1.0 / iz, 1.0 / m),
            y,
            m1,
            m2,
            k_bar,
            kappa,
            lambda,
            alpha,
            l_k,
            s_max,
            k_max,
        }
    }
}

/// The ASMTO state.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Observer {
    pub x_hat: V8,
    /// Fault estimate, ordered like u: (U_phi, U_theta, U_psi, U_T); negative = lost.
    pub f_hat: Vector4<f64>,
    pub s: f64,
    pub k_hat: f64,
}

impl Observer {
    pub fn new(y0: &V8) -> Self {
        Observer { x_hat: *y0, f_hat: Vector4::zeros(), s: 0.0, k_hat: 0.0 }
    }

    /// One step of length `t`: `y` measured, `u` the wrench the rotors were commanded to give
    /// (after allocation and clamping), `delta` the known nonlinear accelerations of the rate
    /// rows (gyroscopic terms, drag, and gravity with the thrust tilt for z).
    pub fn step(&mut self, gains: &ObserverGains, y: &V8, u: &Vector4<f64>, delta: &Vector4<f64>, t: f64) {
        let c = self.correct(gains, y, t);
        self.predict(gains, &c, u, delta, t);
    }

    /// The first half of `step`: the fault estimate and the adaptive gains from the measurement
    /// `y` (they do not need the input); returns what `predict` needs of the state before.
    pub fn correct(&mut self, gains: &ObserverGains, y: &V8, t: f64) -> Correction {
        let e = self.x_hat - y;
        let m2e = gains.m2 * e;
        let n = m2e.norm();
        let v = sliding(gains, &m2e, self.s);
        let ye = gains.y * e;
        let corr = gains.k_bar * e + ye * (self.k_hat / 2.0);
        let vf = Vector4::from_fn(|i, _| v[i] + self.f_hat[i]);
        // Eq. (19): f_hat' = -Lambda M1 e_y.
        let df = -(gains.m1 * e) * gains.lambda;
        self.f_hat += df * t;
        self.s = (self.s + t * gains.alpha * n).min(gains.s_max);
        self.k_hat = (self.k_hat + t * gains.l_k * ye.norm_squared()).min(gains.k_max);
        Correction { vf, corr }
    }

    /// `injection` then `correct` on the same measurement `y`, the terms they share computed
    /// once (the same operations: bit for bit the two calls). Returns the correction and the
    /// injection.
    pub fn correct_injected(&mut self, gains: &ObserverGains, y: &V8, t: f64) -> (Correction, Vector4<f64>) {
        let e = self.x_hat - y;
        let m2e = gains.m2 * e;
        let n = m2e.norm();
        let v = sliding(gains, &m2e, self.s);
        let ye = gains.y * e;
        let corr = gains.k_bar * e + ye * (self.k_hat / 2.0);
        let f_eq = Vector4::from_fn(|i, _| self.f_hat[i] + v[i] - corr[i + 4] / gains.g[i]);
        let vf = Vector4::from_fn(|i, _| v[i] + self.f_hat[i]);
        let df = -(gains.m1 * e) * gains.lambda;
        self.f_hat += df * t;
        self.s = (self.s + t * gains.alpha * n).min(gains.s_max);
        self.k_hat = (self.k_hat + t * gains.l_k * ye.norm_squared()).min(gains.k_max);
        (Correction { vf, corr }, f_eq)
    }

    /// The second half: the state over the next `t` with the wrench `u` the rotors give over it.
    pub fn predict(&mut self, gains: &ObserverGains, c: &Correction, u: &Vector4<f64>, delta: &Vector4<f64>, t: f64) {
        let mut dx = V8::zeros();
        for i in 0..4 {
            dx[i] = self.x_hat[i + 4] - c.corr[i];
            dx[i + 4] = gains.g[i] * (u[i] + c.vf[i]) + delta[i] - c.corr[i + 4];
        }
        self.x_hat += dx * t;
    }
}

/// The sliding term v = -s M2 e_y / |M2 e_y| (eq. 11 with M2, as the proof pairs E_d with M2),
/// per channel scaled by kappa (ObserverGains::kappa).
fn sliding(gains: &ObserverGains, m2e: &Vector4<f64>, s: f64) -> Vector4<f64> {
    let n = m2e.norm();
    if n > 1e-12 {
        -m2e.component_mul(&gains.kappa) * (s / n)
    } else {
        Vector4::zeros()
    }
}

/// What Observer::predict needs of the state Observer::correct started from: the sliding term
/// plus the fault estimate, and the correction.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Correction {
    pub vf: Vector4<f64>,
    pub corr: V8,
}

/// The known part delta(x, u) of the observer model (eq. 4): the angular rows are the
/// gyroscopic and drag terms `xi`; the z row is gravity, the thrust tilt and the drag
/// (docs/equations.md: the paper linearises z at hover), with `u_t` the commanded total thrust.
pub fn known_term(v: &quad_model::Vehicle, xi: &Vector3<f64>, e: &Vector3<f64>, vz: f64, u_t: f64) -> Vector4<f64> {
    let tilt = e[0].cos() * e[1].cos();
    Vector4::new(xi[0], xi[1], xi[2], -v.g + (u_t * (tilt - 1.0) - v.k_tr[2] * vz) / v.m)
}

impl Observer {
    /// The fault as the equivalent output injection: the observer's rate rows read
    /// e_v' = g (f_hat + v - f) - corr_v, so with e_v' ~ 0, f ~ f_hat + v - corr_v / g. It follows
    /// a step of the fault without the overshoot of f_hat (whose eq. 19 dynamics are of second
    /// order, about 40 % overshoot), at the cost of the noise on e_v times K_bar / g (about
    /// 0.003 N m with the test noise).
    pub fn injection(&self, gains: &ObserverGains, y: &V8) -> Vector4<f64> {
        let e = self.x_hat - y;
        let v = sliding(gains, &(gains.m2 * e), self.s);
        let corr = gains.k_bar * e + gains.y * e * (self.k_hat / 2.0);
        Vector4::from_fn(|i, _| self.f_hat[i] + v[i] - corr[i + 4] / gains.g[i])
    }
}

/// The multi-rate fault estimate of long communication steps: the measurement predicted over
/// each step from the last one with the input the plant held and the last estimate; at the next
/// measurement the rate residual of the whole step gives the fault directly,
/// f_step += (rate - predicted rate) / (g h). One update per measurement, never fed back into
/// the observer; its noise falls as 1/h.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct StepResidual {
    /// the observer's measurement predicted over the current communication step
    pub y_pred: V8,
    /// the fault from the residual of the last communication step
    pub f_step: Vector4<f64>,
    /// the modelled thrust of each rotor summed over the current step's ticks
    pub f_sum: Vector4<f64>,
    /// its mean over the last complete step: what f_step is a loss of
    pub f_mean: Vector4<f64>,
}

impl StepResidual {
    pub fn new(y0: &V8) -> Self {
        StepResidual { y_pred: *y0, f_step: Vector4::zeros(), f_sum: Vector4::zeros(), f_mean: Vector4::zeros() }
    }

    /// A fresh measurement `y` after a step of `n` ticks of length `ts` (0: the first, nothing to
    /// compare).
    pub fn measured(&mut self, gains: &ObserverGains, y: &V8, n: u32, ts: f64) {
        if n > 0 {
            let h = n as f64 * ts;
            for i in 0..4 {
                self.f_step[i] += (y[i + 4] - self.y_pred[i + 4]) / (gains.g[i] * h);
            }
            self.f_mean = self.f_sum / n as f64;
        }
        self.f_sum = Vector4::zeros();
        self.y_pred = *y;
    }

    /// One tick of the prediction with the wrench `u` the rotors give (their thrusts `f`) and
    /// the known term `delta`.
    pub fn predict(
        &mut self,
        gains: &ObserverGains,
        f: &Vector4<f64>,
        u: &Vector4<f64>,
        delta: &Vector4<f64>,
        ts: f64,
    ) {
        self.f_sum += f;
        for i in 0..4 {
            self.y_pred[i] += self.y_pred[i + 4] * ts;
            self.y_pred[i + 4] += (gains.g[i] * (u[i] + self.f_step[i]) + delta[i]) * ts;
        }
    }

    pub fn is_finite(&self) -> bool {
        let v = [self.f_step, self.f_sum, self.f_mean];
        self.y_pred.iter().chain(v.iter().flat_map(|x| x.iter())).all(|x| x.is_finite())
    }
}

/// The spin mode's probe of a failed rotor (State::probing): what the rotor still gives,
/// from the body's angular momentum about roll and pitch over a window of fresh measurements,
/// I (w1 - w0) = integral of (tau - w x (I w + J_m Omega e3) - K_rot w) dt, with the modelled
/// torque tau leaving the probed rotor out; what is left over is eta times its probe's
/// modelled thrust along its torque column, and sqrt(eta) times its gyroscopic term (its speed
/// goes with the square root of what it gives). Rigid-body equations of the body rates (the plant's),
/// not the observer's eq. (1) in Euler rates, which at the spin mode's tilt and rates reads
/// the transition itself as a torque (a 0.95 loss read 0.06 to 0.24 there).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Probe {
    /// whether the spin mode was entered with nothing known of the rotor (State::probing)
    pub armed: bool,
    /// whether the window has its first measurement
    pub started: bool,
    /// body rates at the window's first and at its last measurement
    pub w0: Vector3<f64>,
    pub w_last: Vector3<f64>,
    /// -w x h - K_rot w at the last measurement (its trapezoid with the next one)
    pub known_last: Vector3<f64>,
    /// the integrals up to the last measurement: modelled torque and known terms, the probe,
    /// and the probed rotor's gyroscopic term at full effectiveness
    pub torque: Vector3<f64>,
    pub probe: f64,
    pub gyro: Vector3<f64>,
    /// the same since the last measurement (the gyroscopic term's rotor speed), and its length
    pub torque_since: Vector3<f64>,
    pub probe_since: f64,
    pub speed_since: f64,
    pub h_since: f64,
}

impl Default for Probe {
    fn default() -> Self {
        Probe {
            armed: false,
            started: false,
            w0: Vector3::zeros(),
            w_last: Vector3::zeros(),
            known_last: Vector3::zeros(),
            torque: Vector3::zeros(),
            probe: 0.0,
            gyro: Vector3::zeros(),
            torque_since: Vector3::zeros(),
            probe_since: 0.0,
            speed_since: 0.0,
            h_since: 0.0,
        }
    }
}

impl Probe {
    /// One tick of length `ts` over which the rotors were modelled to give the torque `tau`
    /// (the probed rotor left out) and the probed rotor its probe's thrust `f_probe`.
    pub fn tick(&mut self, v: &quad_model::Vehicle, tau: &Vector3<f64>, f_probe: f64, ts: f64) {
        if self.started {
            self.torque_since += tau * ts;
            self.probe_since += f_probe * ts;
            self.speed_since += (f_probe.max(0.0) / v.b).sqrt() * ts;
            self.h_since += ts;
        }
    }

    /// A fresh measurement of the body rates `w` with the residual rotor speed `omega` of the
    /// other rotors; `rotor` is the probed one (0..3).
    pub fn measured(&mut self, v: &quad_model::Vehicle, w: &Vector3<f64>, omega: f64, rotor: usize) {
        let h = v.inertia().component_mul(w) + Vector3::z() * (v.j_m * omega);
        let known = -w.cross(&h) - v.k_rot.component_mul(w);
        if self.started {
            self.torque += self.torque_since + (self.known_last + known) * (0.5 * self.h_since);
            self.probe += self.probe_since;
            // -w x (J_m Omega_j e3) of the probed rotor at full effectiveness (Omega's sign
            // of rotor j, as in Vehicle::omega_r), with w the mean of the two measurements.
            let sign = if rotor % 2 == 1 { 1.0 } else { -1.0 };
            let wm = (self.w_last + w) * 0.5;
            self.gyro -= wm.cross(&Vector3::z()) * (v.j_m * sign * self.speed_since);
        } else {
            *self = Probe { armed: self.armed, started: true, w0: *w, ..Probe::default() };
        }
        self.w_last = *w;
        self.known_last = known;
        self.torque_since = Vector3::zeros();
        self.probe_since = 0.0;
        self.speed_since = 0.0;
        self.h_since = 0.0;
    }

    /// The probed rotor's effectiveness eta: the roll and pitch torque left over, projected on
    /// the rotor's roll and pitch column `col` (N m per N), is eta P + sqrt(eta) G with P the
    /// probe's integral and G its gyroscopic term's projection; None before a window of two
    /// measurements. A reading below nothing (noise) is returned as it is, negative.
    pub fn eta(&self, v: &quad_model::Vehicle, col: (f64, f64)) -> Option<f64> {
        if !self.started || self.probe <= 0.0 {
            return None;
        }
        let r = v.inertia().component_mul(&(self.w_last - self.w0)) - self.torque;
        let n = col.0 * col.0 + col.1 * col.1;
        let (rp, gp) = ((col.0 * r[0] + col.1 * r[1]) / n, (col.0 * self.gyro[0] + col.1 * self.gyro[1]) / n);
        if rp <= 0.0 {
            return Some(rp / self.probe);
        }
        // The positive root of P x^2 + G x - r = 0, x = sqrt(eta). With G < 0, eta = 0 and
        // eta = (G / P)^2 both balance (r = 0): a total loss may read up to (G / P)^2 (0.002 to
        // 0.007 in the unit test, under SPIN_PROBE_ETA_MIN).
        let x = (-gp + (gp * gp + 4.0 * self.probe * rp).sqrt()) / (2.0 * self.probe);
        Some(x * x)
    }

    pub fn is_finite(&self) -> bool {
        let v = [self.w0, self.w_last, self.known_last, self.torque, self.gyro, self.torque_since];
        let s = [self.probe, self.probe_since, self.speed_since, self.h_since];
        v.iter().flat_map(|x| x.iter()).chain(s.iter()).all(|x| x.is_finite())
    }
}

/// The smallest cos(phi) cos(theta) the thrust row of [`body_fault`] divides by (a vehicle
/// tilted 78 degrees and more is being lost whatever its rotors).
const TILT_FLOOR: f64 = 0.2;

/// What [`body_fault`] needs of a tick's attitude `e` and Euler rates `de` (computed once).
#[derive(Clone, Copy, Debug)]
pub struct BodyFrame {
    /// W(e) of omega = W e'
    pub w: nalgebra::Matrix3<f64>,
    /// the body rates W e'
    pub rates: Vector3<f64>,
    /// W' e'
    pub coupling: Vector3<f64>,
    /// cos(phi) cos(theta), at least TILT_FLOOR
    pub tilt: f64,
}

impl BodyFrame {
    pub fn new(e: &Vector3<f64>, de: &Vector3<f64>) -> Self {
        let (w, coupling) = quad_model::kinematics::euler_rate_terms(e, de);
        BodyFrame { w, rates: w * de, coupling, tilt: w[(2, 2)].max(TILT_FLOOR) }
    }
}

/// The observer's fault estimate `f` (observer order, under its input `u`) in the body frame,
/// before it is attributed to rotors: in the `frame` of the tick's attitude and Euler rates, at
/// the residual rotor speed `omega`, with `xi` the known part of the Euler accelerations
/// (known_accelerations). The observer is eq. (1) in Euler angles: it explains the Euler
/// accelerations as e'' = xi + I^-1 (u + f), while the rotors act on the body rates: with
/// omega = W(e) e', I omega' + omega x (I omega + J_m Omega e3) + K_rot omega = tau, and
/// omega' = W e'' + W' e'. So the torque the rotors give is that tau, and the fault tau - u.
/// Level and at rest this is f (W = I, W' = 0, and the paper's xi is the rigid body's terms at
/// W = I). Tilted, the Euler rows mix: a total loss of rotor 3 at phi = -0.53, theta = 0.31 (a
/// turbulent cruise) read eq. (5) levels of -2.9 and 2.3 on rotors 1 and 2, beyond the
/// plausibility bound. The thrust row, a vertical force, is the thrust lost times
/// cos(phi) cos(theta).
pub fn body_fault(
    v: &quad_model::Vehicle,
    frame: &BodyFrame,
    omega: f64,
    xi: &Vector3<f64>,
    u: &Vector4<f64>,
    f: &Vector4<f64>,
) -> Vector4<f64> {
    let j = v.inertia();
    let eta_dd = xi + Vector3::new(u[0] + f[0], u[1] + f[1], u[2] + f[2]).component_div(&j);
    let w = frame.rates;
    let w_dot = frame.w * eta_dd + frame.coupling;
    let h = j.component_mul(&w) + Vector3::z() * (v.j_m * omega);
    let tau = j.component_mul(&w_dot) + w.cross(&h) + v.k_rot.component_mul(&w);
    Vector4::new(tau[0] - u[0], tau[1] - u[1], tau[2] - u[2], f[3] / frame.tilt)
}

/// Eq. (5): lost thrust per rotor, f_o = -E^-1 P f_hat, with P reordering (U_phi, U_theta,
/// U_psi, U_T) into eq. (2)'s (U_T, U_phi, U_theta, U_psi). Positive when thrust is lost.
pub fn lost_thrust(e_inv: &nalgebra::Matrix4<f64>, f_hat: &Vector4<f64>) -> Vector4<f64> {
    -(e_inv * Vector4::new(f_hat[3], f_hat[0], f_hat[1], f_hat[2]))
}

/// The loss of effectiveness of each rotor from the torque channels alone, under the
/// single-fault hypothesis: the lost torques (roll, pitch, yaw) projected on rotor i's column of
/// eq. (2), l_i = c_i . tau_lost / |c_i|^2, over the thrust the rotor would produce if healthy.
/// The torque channels of the observer converge in milliseconds (gain Lambda 127.62 / I), the
/// thrust channel in about 0.2 s (the same gain over m), so eq. (5), which mixes all four, first
/// reads about 3/4 of a partial loss; this estimate reads all of it within ~10 ms.
pub fn torque_loe(e: &nalgebra::Matrix4<f64>, f_hat: &Vector4<f64>, f_prod: &Vector4<f64>, floor: f64) -> Vector4<f64> {
    let lost = nalgebra::Vector3::new(-f_hat[0], -f_hat[1], -f_hat[2]);
    Vector4::from_fn(|i, _| {
        let c = nalgebra::Vector3::new(e[(1, i)], e[(2, i)], e[(3, i)]);
        c.dot(&lost) / c.norm_squared() / f_prod[i].max(floor)
    })
}

/// torque_loe from the roll and pitch torques alone (communication steps of 3 Ts and more). A loss
/// l of rotor i removes L l of roll or pitch torque (its sign tells the rotor from its opposite)
/// and only (d/b) l of yaw torque, ten times less; the yaw channel carries the model's largest
/// errors at long steps (the rotors' reaction torque J_m dOmega/dt of a lag not told, the yaw
/// loop's limit cycle of a held input), which the full projection reads as equal losses of two
/// opposite rotors. The denominator's `floor` bounds the ratio of a rotor that gives little.
pub fn torque_loe_rp(e: &nalgebra::Matrix4<f64>, f: &Vector4<f64>, f_prod: &Vector4<f64>, floor: f64) -> Vector4<f64> {
    Vector4::from_fn(|i, _| {
        let (a, b) = (e[(1, i)], e[(2, i)]);
        -(a * f[0] + b * f[1]) / (a * a + b * b) / f_prod[i].max(floor)
    })
}

/// Eq. (30) indicators on the estimated loss of effectiveness (eq. 33).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Indicators {
    pub level: Vector4<f64>,
    /// consecutive ticks above the threshold
    pub count: [u32; 4],
    /// fresh measurements (communication points) in the current run above the threshold
    pub fresh: [u32; 4],
    /// latched flags (until fmi2Reset)
    pub flag: [bool; 4],
    /// first rotor flagged (0..3)
    pub failed: Option<usize>,
}

/// The indicator rule's parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IndicatorRule {
    /// d_T (0.7): larger losses trigger the reconfiguration
    pub d_t: f64,
    /// ticks the level must stay above d_T
    pub n_trigger: u32,
    /// floor of the command in the level's denominator [N] (0.1 m g / 4)
    pub cmd_floor: f64,
    /// with thrust limits: a rotor commanded at F_max whose level exceeds this counts as failed
    /// (it can be neither compensated nor would it reach d_T: docs/equations.md); <= 0 disables
    pub sat_level: f64,
    /// consecutive measurements (communication points) the level must be above the threshold
    pub n_confirm: u32,
}

impl Indicators {
    pub fn new() -> Self {
        Indicators { level: Vector4::zeros(), count: [0; 4], fresh: [0; 4], flag: [false; 4], failed: None }
    }

    /// Updates the levels from the lost thrust `f_o` and the previous clamped commands, and
    /// returns the rotor flagged on this tick, if any (the first one flagged is latched).
    /// `fresh`: this tick is the first after a new measurement. A flag needs the level above
    /// the threshold for `n_trigger` ticks and at two consecutive measurements: with
    /// communication steps longer than Ts the inputs are held, and a manoeuvre can make the
    /// estimate swing through the threshold between two measurements; a failure persists.
    pub fn update(
        &mut self,
        rule: &IndicatorRule,
        f_o: &Vector4<f64>,
        cmd_prev: &Vector4<f64>,
        at_max: &[bool; 4],
        fresh: bool,
        allow: &[bool; 4],
    ) -> Option<usize> {
        let mut new_flag: Option<usize> = None;
        for i in 0..4 {
            // Signed: a rotor that seems to gain thrust is never flagged.
            self.level[i] = f_o[i] / cmd_prev[i].max(rule.cmd_floor);
            let above =
                self.level[i] > rule.d_t || (rule.sat_level > 0.0 && at_max[i] && self.level[i] > rule.sat_level);
            self.count[i] = if above { self.count[i].saturating_add(1) } else { 0 };
            self.fresh[i] = if !above {
                0
            } else if fresh {
                self.fresh[i].saturating_add(1)
            } else {
                self.fresh[i]
            };
            if self.count[i] >= rule.n_trigger
                && allow[i]
                && (rule.n_confirm <= 1 || self.fresh[i] >= rule.n_confirm)
                && !self.flag[i]
                && self.failed.is_none()
            {
                self.flag[i] = true;
                if new_flag.is_none_or(|j| self.level[i] > self.level[j]) {
                    new_flag = Some(i);
                }
            }
        }
        if let Some(j) = new_flag {
            // Only the first rotor is kept: after a total loss the spin makes others look faulty.
            for i in 0..4 {
                self.flag[i] = i == j;
            }
            self.failed = Some(j);
        }
        new_flag
    }
}

impl Indicators {
    /// Flags rotor j from another rule (the partial-loss rule), with the same latching.
    pub fn force_flag(&mut self, j: usize) {
        if self.failed.is_none() {
            for i in 0..4 {
                self.flag[i] = i == j;
            }
            self.failed = Some(j);
        }
    }
}

impl Default for Indicators {
    fn default() -> Self {
        Self::new()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The probe against the rigid body it is about: a spin-mode transition (rates of 1 to 4
    /// rad/s, thrusts moving), rotor 3 probed at 1.8 N or 0.55 N (0.5 and 0.15 F_max) with an
    /// effectiveness eta, measured every tick (1 ms steps) or every 20 (20 ms). The rotors'
    /// gyroscopic term is the plant's (with what the probed rotor gives). Within 0.003 but for a
    /// total loss at the small probe, which reads 0.007 (Probe::eta: (G / P)^2).
    #[test]
    fn the_probe_reads_what_a_failed_rotor_still_gives_from_the_body_rates() {
        use quad_model::dynamics::{rigid_body_rhs, rk4};
        use quad_model::mixer::{e_matrix, wrench};
        let v = quad_model::Vehicle::default();
        let (j, ts) = (2, 1e-3);
        let e = e_matrix(v.l, v.d_over_b());
        for (every, probe_thrust) in [(1, 1.8), (20, 1.8), (1, 0.55), (20, 0.55)] {
            for eta in [0.0, 0.03, 0.1, 0.3] {
                let mut s = SVector::<f64, 13>::zeros();
                s[6] = 1.0;
                s.fixed_rows_mut::<3>(10).copy_from(&Vector3::new(0.8, -1.2, 3.0));
                let rates = |s: &SVector<f64, 13>| Vector3::new(s[10], s[11], s[12]);
                let mut probe = Probe::default();
                let rest0 = Vector4::new(0.2, 3.0, 0.0, 2.6);
                probe.measured(&v, &rates(&s), v.omega_r(&rest0), j);
                for k in 0..150 {
                    let x = k as f64 * ts;
                    let f = Vector4::new(
                        0.2 * (-x / 0.04).exp(),
                        3.0 - 0.8 * (x / 0.03).sin().abs(),
                        probe_thrust,
                        2.6 + 0.3 * x,
                    );
                    let (mut rest, mut actual) = (f, f);
                    rest[j] = 0.0;
                    actual[j] *= eta;
                    let u = wrench(&v, &actual);
                    s = rk4(|y| rigid_body_rhs(&v, &u, v.omega_r(&actual), y), &s, ts);
                    let w = wrench(&v, &rest);
                    probe.tick(&v, &Vector3::new(w[1], w[2], w[3]), f[j], ts);
                    if (k + 1) % every == 0 {
                        probe.measured(&v, &rates(&s), v.omega_r(&rest), j);
                    }
                }
                let read = probe.eta(&v, (e[(1, j)], e[(2, j)])).unwrap();
                let tol = if eta == 0.0 { 0.01 } else { 0.004 };
                assert!((read - eta).abs() < tol, "every {every} ticks, eta {eta}: read {read}");
                assert!(probe.is_finite());
            }
        }
        // Before a window of two measurements there is nothing to read.
        assert_eq!(Probe::default().eta(&v, (0.0, 0.2)), None);
    }

    fn gains() -> ObserverGains {
        ObserverGains::paper(7.5e-3, 7.5e-3, 1.3e-2, 0.65, 4.0, 1e-4, 1e-3, 0.1, 1.0)
    }

    /// One forward-Euler step of the double integrators: rates' = g u + gravity.
    fn linear_plant(g: &ObserverGains, x: &mut V8, u: &Vector4<f64>, gravity: &Vector4<f64>, dt: f64) {
        for i in 0..4 {
            let acc = g.g[i] * u[i] + gravity[i];
            x[i] += x[i + 4] * dt;
            x[i + 4] += acc * dt;
        }
    }

    /// A linear test case: a double integrator per channel driven by u plus a constant fault.
    /// The estimate must converge to the fault (roll within ~10 ms, thrust within ~1.5 s).
    #[test]
    fn observer_converges_on_a_linear_plant() {
        let g = gains();
        let fault = Vector4::new(-0.01, 0.005, -0.002, -0.7);
        let u = Vector4::new(0.0, 0.0, 0.0, 0.65 * 9.81);
        let mut x = V8::zeros();
        let mut obs = Observer::new(&x);
        let dt = 1e-3;
        let gravity = Vector4::new(0.0, 0.0, 0.0, -9.81);
        for k in 0..3000 {
            obs.step(&g, &x, &u, &gravity, dt);
            linear_plant(&g, &mut x, &(u + fault), &gravity, dt);
            if k == 30 {
                assert!((obs.f_hat[0] - fault[0]).abs() < 1e-3, "roll at 30 ms: {}", obs.f_hat[0]);
            }
        }
        for i in 0..4 {
            assert!(
                (obs.f_hat[i] - fault[i]).abs() < 0.01 * fault[i].abs().max(0.01),
                "channel {i}: {} vs {}",
                obs.f_hat[i],
                fault[i]
            );
        }
        assert!(obs.s <= g.s_max && obs.k_hat <= g.k_max);
    }

    #[test]
    fn on_a_vehicle_of_other_inertia_the_observer_is_the_papers_in_the_accelerations() {
        // The same flight on the paper's vehicle and on one of a fifth (and of three times) its
        // inertia and mass, with the fault of the same acceleration: the estimates agree over
        // 3 s once scaled back (f_hat / kappa), and stay finite (unscaled, a fifth diverges).
        let p = quad_model::Vehicle::default();
        let run = |c: f64| {
            let g = ObserverGains::paper(c * p.ix, c * p.iy, c * p.iz, c * p.m, 1.0, 1.0, 1.0, 3.0, 3.0);
            let fault = Vector4::new(-0.01, 0.005, -0.002, -0.7) * c;
            let u = Vector4::new(0.0, 0.0, 0.0, 0.65 * 9.81 * c);
            let gravity = Vector4::new(0.0, 0.0, 0.0, -9.81);
            let (mut x, dt) = (V8::zeros(), 1e-3);
            let mut obs = Observer::new(&x);
            let mut worst: f64 = 0.0;
            for _ in 0..3000 {
                obs.step(&g, &x, &u, &gravity, dt);
                linear_plant(&g, &mut x, &(u + fault), &gravity, dt);
                worst = worst.max(obs.f_hat.norm());
            }
            (obs.f_hat / c, obs.injection(&g, &x) / c, worst)
        };
        let (f1, i1, _) = run(1.0);
        for c in [0.2, 3.0] {
            let (f, i, worst) = run(c);
            assert!(worst.is_finite() && worst < 10.0 * c, "c = {c}: |f_hat| reached {worst}");
            assert!((f - f1).norm() < 1e-6 && (i - i1).norm() < 1e-6, "c = {c}: {f} / {i} against {f1} / {i1}");
        }
    }

    #[test]
    fn lost_thrust_maps_a_rotor_loss_back_to_that_rotor() {
        let a = crate::allocation::Allocation::new(0.23, 7.5e-7 / 3.13e-5).unwrap();
        for j in 0..4 {
            let mut lost = Vector4::zeros();
            lost[j] = 0.8;
            let w = a.wrench(&lost); // (U_T, U_phi, U_theta, U_psi) lost
            let f_hat = -Vector4::new(w[1], w[2], w[3], w[0]);
            let f_o = lost_thrust(&a.e_inv, &f_hat);
            assert!((f_o - lost).norm() < 1e-12, "rotor {}: {f_o}", j + 1);
        }
    }

    #[test]
    fn a_loss_read_in_euler_rates_at_a_tilt_maps_back_to_its_rotor_in_the_body_frame() {
        use quad_model::dynamics::known_accelerations;
        let v = crate::testing::config().vehicle;
        let a = crate::allocation::Allocation::new(v.l, v.d_over_b()).unwrap();
        // a turbulent cruise's attitude (wind campaign case 955 of seed 606), rotor 3 lost
        let f = Vector4::new(2.4, 2.4, 2.4, 2.4);
        let mut lost = Vector4::zeros();
        lost[2] = f[2];
        let reorder = |w: Vector4<f64>| Vector4::new(w[1], w[2], w[3], w[0]);
        let (u, tau) = (reorder(a.wrench(&f)), reorder(a.wrench(&(f - lost))));
        for (e, de, omega) in [
            (Vector3::new(-0.53, 0.31, 1.0), Vector3::zeros(), 0.0),
            (Vector3::new(-0.53, 0.31, 1.0), Vector3::new(4.0, -3.5, 1.5), 300.0),
            (Vector3::zeros(), Vector3::new(4.0, -3.5, 1.5), 300.0),
            (Vector3::zeros(), Vector3::zeros(), 300.0),
        ] {
            // the rigid body under tau, and what the Euler-rate observer reads of it
            let f_hat = crate::testing::euler_reading(&v, &e, &de, omega, &tau, &u);
            let xi = known_accelerations(&v, &de, omega);
            let body = lost_thrust(&a.e_inv, &body_fault(&v, &BodyFrame::new(&e, &de), omega, &xi, &u, &f_hat));
            assert!((body - lost).norm() < 1e-9, "e {e}, de {de}: {body} against {lost}");
            if de == Vector3::zeros() && e == Vector3::zeros() {
                // level and at rest the Euler rows are the body's
                assert!((lost_thrust(&a.e_inv, &f_hat) - lost).norm() < 1e-9);
            } else if e != Vector3::zeros() {
                // read in Euler rates, eq. 5 puts a whole rotor's thrust on a healthy one
                let euler = lost_thrust(&a.e_inv, &f_hat);
                assert!((0..4).any(|i| i != 2 && euler[i].abs() > f[i]), "{euler}");
            }
        }
    }

    #[test]
    fn the_torque_estimate_reads_a_single_rotor_loss_from_the_torques_alone() {
        let a = crate::allocation::Allocation::new(0.23, 7.5e-7 / 3.13e-5).unwrap();
        let f_prod = Vector4::new(1.6, 2.0, 1.2, 1.6);
        for j in 0..4 {
            let mut lost = Vector4::zeros();
            lost[j] = 0.65 * f_prod[j];
            let w = a.wrench(&lost);
            // The thrust channel is wrong (still converging): the estimate does not use it.
            let f_hat = -Vector4::new(w[1], w[2], w[3], 0.3 * w[0]);
            let loe = torque_loe(&a.e, &f_hat, &f_prod, 0.16);
            assert!((loe[j] - 0.65).abs() < 1e-12, "rotor {}: {loe}", j + 1);
            for i in (0..4).filter(|&i| i != j) {
                assert!(loe[i] < 0.01, "rotor {} looks faulty after a loss of rotor {}: {loe}", i + 1, j + 1);
            }
        }
    }

    #[test]
    fn indicator_needs_the_trigger_time_and_latches_the_first_rotor() {
        let rule = IndicatorRule { d_t: 0.7, n_trigger: 3, cmd_floor: 0.16, sat_level: 0.0, n_confirm: 1 };
        let mut ind = Indicators::new();
        let cmd = Vector4::repeat(1.6);
        let f_o = Vector4::new(0.0, 1.5, 0.0, 0.0); // level 0.94 on rotor 2
        assert_eq!(ind.update(&rule, &f_o, &cmd, &[false; 4], true, &[true; 4]), None);
        assert_eq!(ind.update(&rule, &f_o, &cmd, &[false; 4], true, &[true; 4]), None);
        assert_eq!(ind.update(&rule, &f_o, &cmd, &[false; 4], true, &[true; 4]), Some(1));
        let later = Vector4::new(1.5, 1.5, 1.5, 1.5);
        for _ in 0..10 {
            assert_eq!(ind.update(&rule, &later, &cmd, &[false; 4], true, &[true; 4]), None);
        }
        assert_eq!(ind.flag, [false, true, false, false]);
        // A level just below d_T never flags; a negative level (thrust gained) never flags.
        let mut ind = Indicators::new();
        for _ in 0..100 {
            ind.update(&rule, &Vector4::new(1.1, -3.0, 0.0, 0.0), &cmd, &[false; 4], true, &[true; 4]);
        }
        assert_eq!(ind.failed, None);
    }

    #[test]
    fn a_flag_needs_two_consecutive_measurements_above_the_threshold() {
        // 5 ticks per measurement: above for 5 ticks (one measurement), then below: no flag.
        let rule = IndicatorRule { d_t: 0.7, n_trigger: 1, cmd_floor: 0.16, sat_level: 0.0, n_confirm: 2 };
        let cmd = Vector4::repeat(1.6);
        let hi = Vector4::new(0.0, 0.0, 1.5, 0.0);
        let mut ind = Indicators::new();
        for k in 0..5 {
            assert_eq!(ind.update(&rule, &hi, &cmd, &[false; 4], k == 0, &[true; 4]), None);
        }
        ind.update(&rule, &Vector4::zeros(), &cmd, &[false; 4], true, &[true; 4]);
        assert_eq!(ind.failed, None);
        // Above at two consecutive measurements: flagged on the first tick of the second.
        for k in 0..5 {
            assert_eq!(ind.update(&rule, &hi, &cmd, &[false; 4], k == 0, &[true; 4]), None);
        }
        assert_eq!(ind.update(&rule, &hi, &cmd, &[false; 4], true, &[true; 4]), Some(2));
    }

    #[test]
    fn the_shared_correction_is_the_injection_and_the_correction_bit_for_bit() {
        let g = ObserverGains::paper(0.0075, 0.0075, 0.013, 0.65, 5.0, 1e-4, 1e-3, 0.005, 1.0);
        let mut a = Observer::new(&V8::from_fn(|i, _| 0.1 * i as f64));
        a.x_hat[4] += 0.3;
        a.f_hat[1] = 0.05;
        a.s = 0.002;
        a.k_hat = 0.4;
        let mut b = a;
        let y = V8::from_fn(|i, _| 0.1 * i as f64 + 0.01 * (i as f64).sin());
        let f_eq = a.injection(&g, &y);
        let c = a.correct(&g, &y, 1e-3);
        assert_eq!(b.correct_injected(&g, &y, 1e-3), (c, f_eq));
        assert_eq!(a, b);
    }
}
