//! The attitude stage (Section 3.2): the ASMC with RBF per axis on the filtered set-points, its
//! gains for a loop sampled at the master's step with delay (`delayed_gains`).

use nalgebra::{Vector3, Vector4};

use super::AsmcGains;
use crate::config::{Config, Gains, LAG_DOUBT};
use crate::design::Design;
use crate::io::Inputs;
use crate::state::State;

/// The wrench (U_T, U_phi, U_theta, U_psi) the attitude loops ask for with the collective
/// `u_t`; yaw given up after eq. (56) (`reconf`), its adaptation frozen in the four-rotor mode
/// (`partial`). `xi` the known gyroscopic and drag accelerations.
pub fn law(
    cfg: &Config,
    d: &Design,
    s: &mut State,
    g: &Gains,
    inp: &Inputs,
    xi: &Vector3<f64>,
    u_t: f64,
    reconf: Option<usize>,
    partial: Option<usize>,
) -> Vector4<f64> {
    let (v, ts) = (&cfg.vehicle, cfg.ts);
    let (e, de) = (inp.euler, inp.euler_rates);
    let mut u = Vector4::new(u_t, 0.0, 0.0, 0.0);
    let inertia = v.inertia();
    for a in 0..3 {
        if a == 2 && reconf.is_some() {
            continue;
        }
        let f = &s.filt[a];
        // Four-rotor mode: yaw has the lowest priority and may be given up; its
        // adaptation is frozen, so that a yaw error the rotors cannot correct never winds
        // the integrators up. So too while the healthy allocation cuts yaw at the rotors'
        // limits (s.yaw_cut): in moderate turbulence at full thrust the adapted yaw request
        // grew to 1.5 N m (the rotors give at most 0.15 N m at hover thrust) and spun the
        // vehicle up.
        let adapt = !(a == 2 && (partial.is_some() || s.yaw_cut));
        let ga = if d.regime.delayed_attitude { delayed_gains(&g.att[a], cfg, a == 2) } else { g.att[a] };
        if d.regime.delayed_attitude {
            s.asmc[a].gamma = s.asmc[a].gamma.min(ga.gamma_max);
        }
        u[a + 1] = s.asmc[a].step(&ga, e[a], de[a], f.x, f.dx, f.ddx, xi[a], 1.0 / inertia[a], ts, adapt);
    }
    u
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
pub fn delayed_gains(k: &AsmcGains, cfg: &Config, yaw: bool) -> AsmcGains {
    // A controller told no lag allows for half of LAG_DOUBT: motors of users' plants lag
    // whether or not the controller is told (at 20 ms steps with an 18 ms lag not told, the loop
    // designed for none rings into a limit cycle).
    let untold = if cfg.motor_tau == 0.0 { 0.5 * LAG_DOUBT } else { 0.0 };
    let td = 1.5 * cfg.hold() + cfg.lag_seen() + untold;
    let v = &cfg.vehicle;
    let t_r = v.j_m / (2.0 * v.d * (v.hover_thrust() / v.b).sqrt());
    // With rotor_reaction the yaw command is shaped for the reaction (allocation::allocate), and the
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing;

    #[test]
    fn at_rest_on_the_set_points_the_loops_ask_for_no_torque_and_restore_an_error() {
        let cfg = testing::config();
        let (g, d, inp) = (testing::gains(&cfg), testing::design(), testing::hover());
        let mut s = State::new(&cfg, &g, &inp);
        let u = law(&cfg, d, &mut s, &g, &inp, &Vector3::zeros(), 6.0, None, None);
        assert_eq!(u, Vector4::new(6.0, 0.0, 0.0, 0.0));
        let tilted = Inputs { euler: Vector3::new(0.1, -0.1, 0.2), ..inp };
        let u = law(&cfg, d, &mut s, &g, &tilted, &Vector3::zeros(), 6.0, None, None);
        assert!(u[1] < 0.0 && u[2] > 0.0 && u[3] < 0.0, "{u:?}");
        // eq. (56): yaw given up
        let u = law(&cfg, d, &mut s, &g, &tilted, &Vector3::zeros(), 6.0, Some(0), None);
        assert_eq!(u[3], 0.0);
    }

    #[test]
    fn the_delayed_gains_keep_the_rate_loop_within_its_margin() {
        let cfg = Config { comm_step: 0.02, ..testing::config() };
        let g = testing::gains(&cfg);
        let k = delayed_gains(&g.att[0], &cfg, false);
        let td = 1.5 * cfg.hold() + cfg.lag_seen() + 0.5 * LAG_DOUBT;
        assert!(k.c * td <= ATT_DELAY_MARGIN * (1.0 + 1e-12) && k.c < g.att[0].c);
        assert!(k.gamma_max <= (ATT_DELAY_MARGIN / td - k.c).max(0.0) * k.phi * (1.0 + 1e-12));
        // at Ts the gains are the loop's own
        let own = testing::config();
        assert_eq!(delayed_gains(&g.att[0], &own, false).c, g.att[0].c);
    }
}
