//! Control allocation (Section 3.4): the inverse of eq. (2) (quad_model::mixer) and eq. (56)
//! generalised to any failed rotor. Wrench ordering: (U_T, U_phi, U_theta, U_psi).

use nalgebra::{Matrix3, Matrix4, Vector3, Vector4};
use quad_model::mixer::e_matrix;
use serde::{Deserialize, Serialize};

/// The allocation matrices, computed once from the vehicle parameters (fmi2ExitInitializationMode).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Allocation {
    pub e: Matrix4<f64>,
    pub e_inv: Matrix4<f64>,
    /// For a failed rotor j (index 0..3): the inverse of the 3x3 map from the three remaining
    /// thrusts to (U_T, U_phi, U_theta), i.e. eq. (56) with yaw given up.
    pub reduced_inv: [Matrix3<f64>; 4],
}

impl Allocation {
    pub fn new(l: f64, d_over_b: f64) -> Option<Self> {
        let e = e_matrix(l, d_over_b);
        let e_inv = e.try_inverse()?;
        let mut reduced_inv = [Matrix3::zeros(); 4];
        for (j, r) in reduced_inv.iter_mut().enumerate() {
            let mut m = Matrix3::zeros();
            for (col, k) in (0..4).filter(|&k| k != j).enumerate() {
                for row in 0..3 {
                    m[(row, col)] = e[(row, k)];
                }
            }
            *r = m.try_inverse()?;
        }
        Some(Allocation { e, e_inv, reduced_inv })
    }

    /// Healthy vehicle: F = E^-1 (U_T, U_phi, U_theta, U_psi).
    pub fn healthy(&self, u: &Vector4<f64>) -> Vector4<f64> {
        self.e_inv * u
    }

    /// Eq. (56) for failed rotor `j` (0..3): the failed rotor gets 0 and yaw is given up.
    /// For rotor 2 this is F4 = U_phi / L, F1 = (U_T - F4 - U_theta/L) / 2,
    /// F3 = (U_T - F4 + U_theta/L) / 2.
    pub fn reconfigured(&self, j: usize, u: &Vector4<f64>) -> Vector4<f64> {
        let f3 = self.reduced_inv[j] * Vector3::new(u[0], u[1], u[2]);
        let mut f = Vector4::zeros();
        for (col, k) in (0..4).filter(|&k| k != j).enumerate() {
            f[k] = f3[col];
        }
        f
    }

    pub fn wrench(&self, f: &Vector4<f64>) -> Vector4<f64> {
        self.e * f
    }

    /// Healthy vehicle at its limits: eq. (2)'s F = E^-1 U wherever every rotor can give it;
    /// else, in this order, the roll and pitch torques (scaled together, so their direction is
    /// kept), the total thrust nearest U_T, then the yaw torque nearest the request, each rotor
    /// within [0, f_max]. Roll and pitch first, as PX4's mixer does: clipping each rotor
    /// instead takes the torque a tilted vehicle at full thrust needs to stay upright (in
    /// moderate and severe turbulence, healthy flights were lost so). The thrust direction
    /// (1, 1, 1, 1) and the yaw direction n = (1, -1, 1, -1) move the pairs (1, 3) and (2, 4)
    /// each by an offset of its own, so the torques fit where each pair's spread is within f_max.
    pub fn tilt_first(&self, u: &Vector4<f64>, f_max: f64) -> Vector4<f64> {
        let full = self.e_inv * u;
        if full.iter().all(|f| (0.0..=f_max).contains(f)) {
            return full;
        }
        let rp = self.e_inv * Vector4::new(0.0, u[1], u[2], 0.0);
        let spread = (rp[0] - rp[2]).abs().max((rp[1] - rp[3]).abs());
        let rp = if spread > f_max { rp * (f_max / spread) } else { rp };
        // the offsets a of rotors 1 and 3 and b of rotors 2 and 4 that keep them within bounds
        let (a_lo, a_hi) = (-rp[0].min(rp[2]), f_max - rp[0].max(rp[2]));
        let (b_lo, b_hi) = (-rp[1].min(rp[3]), f_max - rp[1].max(rp[3]));
        // thrust offset c = (a + b) / 2, yaw offset s = (a - b) / 2 (max after min: where
        // rounding leaves an empty interval, its lower end, and the clamp below)
        let c = (u[0] / 4.0).min(0.5 * (a_hi + b_hi)).max(0.5 * (a_lo + b_lo));
        let s_req = (self.e_inv * Vector4::new(0.0, 0.0, 0.0, u[3]))[0];
        let s = s_req.min((a_hi - c).min(c - b_lo)).max((a_lo - c).max(c - b_hi));
        let n = Vector4::new(1.0, -1.0, 1.0, -1.0);
        (rp + Vector4::repeat(c) + n * s).map(|f| f.clamp(0.0, f_max))
    }

    /// Allocation with priorities for a vehicle whose rotor i can give at most `p_max[i]`
    /// (its remaining effectiveness times F_max): produced thrusts P in [0, p_max] with, in
    /// this order, as much of the total thrust U_T as possible, then of the roll and pitch
    /// torques (scaled together, so their direction is kept), then the yaw torque nearest the
    /// request. Eq. (2) has a one-dimensional null space for (U_T, U_phi, U_theta),
    /// n = (1, -1, 1, -1): yaw is the torque that moves along it, so every stage is a search
    /// over the scale of its own term and the position s on n, and each bound P_i in
    /// [0, p_max_i] is linear in both. Fixed size, no iteration: 4 x 4 pairs of bounds.
    pub fn prioritised(&self, u: &Vector4<f64>, p_max: &Vector4<f64>) -> Vector4<f64> {
        let full = self.e_inv * u;
        if full.iter().zip(p_max.iter()).all(|(&f, &m)| (0.0..=m).contains(&f)) {
            return full;
        }
        let n = Vector4::new(1.0, -1.0, 1.0, -1.0);
        let p_t = Vector4::repeat(u[0].max(0.0) / 4.0);
        let p_rp = self.e_inv * Vector4::new(0.0, u[1], u[2], 0.0);
        // yaw request as a position on n: E^-1 (0, 0, 0, U_psi) = s n
        let s_req = (self.e_inv * Vector4::new(0.0, 0.0, 0.0, u[3]))[0];
        let k_t = max_scale(&Vector4::zeros(), &p_t, &n, p_max);
        let base = p_t * k_t;
        let k_rp = max_scale(&base, &p_rp, &n, p_max);
        let base = base + p_rp * k_rp;
        let (lo, hi) = s_interval(&base, &n, p_max);
        let s = s_req.clamp(lo, hi.max(lo));
        (base + n * s).zip_map(p_max, |f, m| f.clamp(0.0, m))
    }
}

/// The interval of s for which 0 <= base + s n <= p_max (n_i = +-1).
fn s_interval(base: &Vector4<f64>, n: &Vector4<f64>, p_max: &Vector4<f64>) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
    for i in 0..4 {
        let (a, b) = if n[i] > 0.0 { (-base[i], p_max[i] - base[i]) } else { (base[i] - p_max[i], base[i]) };
        lo = lo.max(a);
        hi = hi.min(b);
    }
    (lo, hi)
}

/// The largest k in [0, 1] for which some s gives 0 <= base + k dir + s n <= p_max, assuming
/// k = 0 is feasible (or as close to feasible as it gets).
fn max_scale(base: &Vector4<f64>, dir: &Vector4<f64>, n: &Vector4<f64>, p_max: &Vector4<f64>) -> f64 {
    // lower bound on s from rotor i: l_i(k) = l0_i + l1_i k; upper: h_i(k) = h0_i + h1_i k.
    let mut l = [(0.0, 0.0); 4];
    let mut h = [(0.0, 0.0); 4];
    for i in 0..4 {
        if n[i] > 0.0 {
            l[i] = (-base[i], -dir[i]);
            h[i] = (p_max[i] - base[i], -dir[i]);
        } else {
            l[i] = (base[i] - p_max[i], dir[i]);
            h[i] = (base[i], dir[i]);
        }
    }
    let mut k: f64 = 1.0;
    for a in &l {
        for b in &h {
            // l_a(k) <= h_b(k): c0 + c1 k <= 0
            let (c0, c1) = (a.0 - b.0, a.1 - b.1);
            if c0 + c1 * k > 0.0 {
                k = if c1 > 0.0 { (-c0 / c1).max(0.0) } else { 0.0 };
            }
        }
    }
    k.clamp(0.0, 1.0)
}

/// The allocation stage outside the spin mode: eq. (2) inverse, or eq. (56) for the failed
/// rotor (`reconf`), or with priorities around a partially failed rotor (`partial`): produced
/// thrusts within what each rotor can give, and the failed rotor's command its share over its
/// effectiveness. `u` is what the loops ask for; `heading` the measured yaw.
pub fn allocate(
    cfg: &crate::Config,
    d: &crate::Design,
    s: &mut crate::State,
    g: &crate::Gains,
    u: &Vector4<f64>,
    reconf: Option<usize>,
    partial: Option<usize>,
    heading: f64,
) -> Vector4<f64> {
    // The rotors' reaction: the body gets U + T_r U' from a drag torque U, so the drag
    // torque commanded follows the yaw torque asked for through a first-order filter of
    // time constant T_r (U + T_r U' = asked), from the drag torque the last command gave
    // (so a yaw torque the rotors could not give does not wind it up). u keeps what the
    // yaw loop asked for.
    let mut u_alloc = *u;
    if cfg.rotor_reaction && reconf.is_none() {
        u_alloc[3] = s.yaw_drag + (u[3] - s.yaw_drag) * d.lags.yaw;
    }
    let u = u_alloc;
    match (reconf, partial) {
        (Some(j), _) => d.alloc.reconfigured(j, &u),
        (None, Some(j)) => {
            let eta = s.eta.max(g.partial.eta_min).clamp(1e-3, 1.0);
            let mut cap = Vector4::repeat(cfg.f_max);
            cap[j] = eta * cfg.f_max;
            let mut f = d.alloc.prioritised(&u, &cap);
            s.yaw_given_up = (d.alloc.wrench(&f)[3] - u[3]).abs() > 1e-9;
            if s.yaw_given_up {
                // the heading reference follows the vehicle, at rest
                s.filt[2] = crate::control::SecondOrderFilter::new(heading);
            }
            f[j] /= eta;
            f
        }
        (None, None) if cfg.thrust_limits => {
            let f = d.alloc.tilt_first(&u, cfg.f_max);
            s.yaw_cut = (d.alloc.wrench(&f)[3] - u[3]).abs() > 1e-9;
            f
        }
        (None, None) => d.alloc.healthy(&u),
    }
}

/// The command stage: the rotor thrusts `raw` within the limits (zero once touched down), the
/// motor lead outside the spin mode, and the failed rotor's command (the probe's, or none);
/// returns the command and which rotors the limits clipped.
pub fn command(
    cfg: &crate::Config,
    d: &crate::Design,
    s: &mut crate::State,
    g: &crate::Gains,
    raw: Vector4<f64>,
    touched_down: bool,
    spin_mode: bool,
    reconf: Option<usize>,
    probing: bool,
) -> (Vector4<f64>, [bool; 4]) {
    let p = cfg;
    let raw = if touched_down { Vector4::zeros() } else { raw };
    let limit = |f: &Vector4<f64>| if p.thrust_limits { f.map(|x| x.clamp(0.0, p.f_max)) } else { *f };
    // The drag torque the rotors are meant to give (the partially failed rotor at its
    // effectiveness), before the lead.
    s.yaw_drag = d.alloc.wrench(&limit(&raw).component_mul(&s.thrust_left(g)))[3];
    // The motor lead (lag told, outside the spin mode, whose LQR has the rotors' states): the
    // command that moves the modelled produced thrust towards the wanted one as a rotor
    // MOTOR_LEAD times faster would (Config::motor_lead).
    let raw =
        if p.motor_tau > 0.0 && !spin_mode && !touched_down { s.f_prod + (raw - s.f_prod) * d.lags.lead } else { raw };
    let mut f_cmd = raw;
    let mut saturated = [false; 4];
    if p.thrust_limits {
        for i in 0..4 {
            f_cmd[i] = raw[i].clamp(0.0, p.f_max);
            saturated[i] = raw[i] <= 0.0 || raw[i] >= p.f_max;
        }
    }
    if let (Some(j), true) = (reconf, s.spin_extra == 0.0) {
        f_cmd[j] = if probing { p.spin_probe.min(1.0) * p.f_max } else { 0.0 };
    }
    s.cmd_prev = f_cmd;
    (f_cmd, saturated)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn alloc() -> Allocation {
        Allocation::new(0.23, 7.5e-7 / 3.13e-5).unwrap()
    }

    #[test]
    fn healthy_round_trip() {
        let a = alloc();
        let u = Vector4::new(6.5, 0.01, -0.02, 0.003);
        assert!((a.wrench(&a.healthy(&u)) - u).norm() < 1e-12);
        let hover = a.healthy(&Vector4::new(4.0 * 1.594, 0.0, 0.0, 0.0));
        assert!(hover.iter().all(|f| (f - 1.594).abs() < 1e-12));
    }

    #[test]
    fn reconfigured_round_trip_for_every_failed_rotor() {
        let a = alloc();
        let u = Vector4::new(6.4, 0.02, -0.03, 0.0);
        for j in 0..4 {
            let f = a.reconfigured(j, &u);
            assert_eq!(f[j], 0.0, "rotor {} must get no command", j + 1);
            let w = a.wrench(&f);
            for row in 0..3 {
                assert!((w[row] - u[row]).abs() < 1e-12, "rotor {} row {row}: {} vs {}", j + 1, w[row], u[row]);
            }
        }
    }

    #[test]
    fn prioritised_keeps_thrust_then_roll_pitch_and_gives_up_yaw() {
        let a = alloc();
        let fm = 3.507; // 2.2 x hover
                        // Within the limits it is eq. (2)'s inverse.
        let u = Vector4::new(6.4, 0.02, -0.01, 0.001);
        let caps = Vector4::repeat(fm);
        assert_eq!(a.prioritised(&u, &caps), a.healthy(&u));
        // Rotor 2 at 35 %: the trim of the issue, F2 = F4 = 1.23, F1 = F3 = 1.96, yaw given up.
        let caps = Vector4::new(fm, 0.35 * fm, fm, fm);
        let f = a.prioritised(&Vector4::new(0.65 * 9.81, 0.0, 0.0, 0.0), &caps);
        let w = a.wrench(&f);
        assert!((w[0] - 0.65 * 9.81).abs() < 1e-12 && w[1].abs() < 1e-12 && w[2].abs() < 1e-12, "{w}");
        assert!((f[1] - 0.35 * fm).abs() < 1e-12 && (f[0] - 1.96).abs() < 0.01, "{f}");
        // A roll request beyond what is left is scaled, thrust kept, bounds held.
        let f = a.prioritised(&Vector4::new(0.65 * 9.81, 0.5, 0.1, 0.0), &caps);
        let w = a.wrench(&f);
        assert!((w[0] - 0.65 * 9.81).abs() < 1e-9, "{w}");
        assert!(w[1] > 0.0 && (w[2] / w[1] - 0.2).abs() < 1e-9, "direction kept: {w}");
        assert!(f.iter().zip(caps.iter()).all(|(&x, &m)| (-1e-12..=m + 1e-12).contains(&x)), "{f}");
    }

    #[test]
    fn tilt_first_keeps_roll_and_pitch_then_thrust_then_yaw() {
        let a = alloc();
        let fm = 3.507; // 2.2 x hover
        let within = |f: &Vector4<f64>| f.iter().all(|x| (0.0..=fm).contains(x));
        // Within the limits it is eq. (2)'s inverse, to the bit.
        let u = Vector4::new(6.4, 0.02, -0.01, 0.001);
        assert_eq!(a.tilt_first(&u, fm), a.healthy(&u));
        // Full thrust with a roll and a pitch torque and some yaw: the torques are kept, the
        // thrust gives way, and the yaw is what the most thrust leaves (each pair at its
        // ceiling). Clipping each rotor instead loses a quarter of the roll and nearly all the pitch.
        let u = Vector4::new(4.0 * fm, 0.2, -0.1, 0.02);
        let f = a.tilt_first(&u, fm);
        let w = a.wrench(&f);
        assert!(within(&f), "{f}");
        assert!((w[1] - u[1]).abs() < 1e-12 && (w[2] - u[2]).abs() < 1e-12, "{w}");
        // the most thrust that leaves room for them: each pair's spread below f_max
        let (d13, d24) = (0.1 / 0.23, 0.2 / 0.23);
        assert!((w[0] - (4.0 * fm - d13 - d24)).abs() < 1e-9, "{w}");
        assert!((f[0].max(f[2]) - fm).abs() < 1e-12 && (f[1].max(f[3]) - fm).abs() < 1e-12, "{f}");
        let clipped = a.healthy(&u).map(|x| x.clamp(0.0, fm));
        let wc = a.wrench(&clipped);
        assert!(wc[1] < 0.8 * u[1] && wc[2].abs() < 0.1 * u[2].abs(), "{wc}");
        // A yaw request beyond what the thrust leaves is cut; the thrust is kept.
        let u = Vector4::new(0.4, 0.0, 0.0, 0.05);
        let (f, w) = (a.tilt_first(&u, fm), a.wrench(&a.tilt_first(&u, fm)));
        assert!(within(&f) && (w[0] - 0.4).abs() < 1e-12 && w[1].abs() + w[2].abs() < 1e-12, "{w}");
        assert!((w[3] - 4.0 * (7.5e-7 / 3.13e-5) * 0.1).abs() < 1e-12, "{w}");
        // Torques beyond any thrust: scaled together (direction kept), each pair spanning
        // [0, f_max], at the thrust asked for.
        let u = Vector4::new(2.0 * fm, 3.0, 1.5, 0.0);
        let w = a.wrench(&a.tilt_first(&u, fm));
        assert!((w[1] / w[2] - 2.0).abs() < 1e-12, "{w}");
        assert!((w[1] - fm * 0.23).abs() < 1e-9, "{w}");
        assert!((w[0] - u[0]).abs() < 1e-9, "{w}");
        // Little thrust and a torque: the thrust rises just enough for it, no rotor below 0.
        let u = Vector4::new(0.2, 0.3, 0.0, 0.0);
        let f = a.tilt_first(&u, fm);
        let w = a.wrench(&f);
        assert!(within(&f) && (w[1] - 0.3).abs() < 1e-12, "{f}");
        assert!(f[1].min(f[3]) < 1e-12, "{f}");
    }

    #[test]
    fn eq_56_printed_form_for_rotor_2() {
        let a = alloc();
        let (ut, uphi, utheta) = (6.4, 0.05, -0.02);
        let f = a.reconfigured(1, &Vector4::new(ut, uphi, utheta, 0.7));
        let f4 = uphi / 0.23;
        assert!((f[3] - f4).abs() < 1e-12);
        assert!((f[0] - (ut - f4 - utheta / 0.23) / 2.0).abs() < 1e-12);
        assert!((f[2] - (ut - f4 + utheta / 0.23) / 2.0).abs() < 1e-12);
    }

    mod stage {
        use super::super::*;
        use crate::testing;
        use crate::{Config, State};

        #[test]
        fn the_healthy_allocation_gives_the_wrench_asked_for() {
            let cfg = Config { rotor_reaction: false, ..testing::config() };
            // (rotor_reaction is not part of the design)
            let (g, d) = (testing::gains(&cfg), testing::design());
            let mut s = State::new(&cfg, &g, &testing::hover());
            let u = Vector4::new(6.5, 0.01, -0.02, 0.003);
            let f = allocate(&cfg, d, &mut s, &g, &u, None, None, 0.0);
            assert!((d.alloc.wrench(&f) - u).amax() < 1e-12);
        }

        #[test]
        fn the_command_is_within_the_limits_and_the_failed_rotor_stopped() {
            let cfg = testing::config();
            let (g, d) = (testing::gains(&cfg), testing::design());
            let mut s = State::new(&cfg, &g, &testing::hover());
            let raw = Vector4::new(5.0, -1.0, 2.0, 2.0);
            let (f, sat) = command(&cfg, d, &mut s, &g, raw, false, false, None, false);
            assert_eq!((f, sat), (Vector4::new(cfg.f_max, 0.0, 2.0, 2.0), [true, true, false, false]));
            assert_eq!(s.cmd_prev, f);
            let (f, _) = command(&cfg, d, &mut s, &g, raw, false, true, Some(3), false);
            assert_eq!(f[3], 0.0);
            let (f, _) = command(&cfg, d, &mut s, &g, raw, false, true, Some(3), true);
            assert_eq!(f[3], cfg.spin_probe * cfg.f_max);
            let (f, _) = command(&cfg, d, &mut s, &g, raw, true, false, None, false);
            assert_eq!(f, Vector4::zeros());
        }
    }
}
