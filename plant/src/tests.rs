//! Physics tests of the plant. The binding is tested in the FMU crate, the FMU in tests/ (fmpy).

use super::*;
use nalgebra::{Vector3, Vector4};

fn hover(v: &Vehicle) -> Vector4<f64> {
    Vector4::repeat(v.hover_thrust())
}

fn quad(kind: ModelKind, z0: f64, ground: bool) -> Quad {
    Quad::new(Vehicle::default(), kind, Vector3::new(0.0, 0.0, z0), 0.0, Rotors::new(1e9, true, 0.0), ground, 1.0)
}

fn run(q: &mut Quad, cmd: &Vector4<f64>, t: f64, h: f64) {
    let n = (t / h).round() as usize;
    for _ in 0..n {
        q.substep(cmd, &Vector4::zeros(), &Vector4::zeros(), h);
    }
}

#[test]
fn hover_equilibrium_both_models() {
    for kind in [ModelKind::Paper, ModelKind::RigidBody] {
        let mut q = quad(kind, 1.0, true);
        let v = q.vehicle;
        run(&mut q, &hover(&v), 10.0, 1e-3);
        let o = q.dyn_.outputs();
        assert!((o.pos - Vector3::new(0.0, 0.0, 1.0)).norm() < 1e-9, "{kind:?}: {}", o.pos);
        assert!(o.euler.norm() < 1e-12 && o.vel.norm() < 1e-9, "{kind:?}");
    }
}

#[test]
fn free_fall_with_drag_matches_the_analytic_solution_and_terminal_velocity() {
    let mut q = quad(ModelKind::RigidBody, 0.0, false);
    let v = q.vehicle;
    let (m, k, g) = (v.m, v.k_tr[2], v.g);
    let tau = m / k;
    run(&mut q, &Vector4::zeros(), 20.0, 1e-3);
    let t: f64 = 20.0;
    let vz = -(m * g / k) * (1.0 - (-t / tau).exp());
    let z = -(m * g / k) * (t - tau * (1.0 - (-t / tau).exp()));
    let o = q.dyn_.outputs();
    assert!((o.vel[2] - vz).abs() < 1e-9 * vz.abs(), "{} vs {vz}", o.vel[2]);
    assert!((o.pos[2] - z).abs() < 1e-9 * z.abs(), "{} vs {z}", o.pos[2]);
    // Terminal velocity m g / K6 after many time constants (10 ms steps suffice here).
    run(&mut q, &Vector4::zeros(), 20.0 * tau, 1e-2);
    let vt = q.dyn_.outputs().vel[2];
    assert!((vt + m * g / k).abs() < 1e-6 * m * g / k, "{vt} vs {}", -m * g / k);
}

fn attitude_pulse(kind: ModelKind, spin: f64, pitch: f64) -> Outputs {
    let mut q = quad(kind, 1.0, false);
    let v = q.vehicle;
    let h = hover(&v);
    // Spin-up (yaw torque) if asked, then a roll and a small pitch pulse, then coast.
    let yaw = Vector4::new(1.0, -1.0, 1.0, -1.0) * spin;
    run(&mut q, &(h + yaw), 0.5, 1e-3);
    let pulse = Vector4::new(-pitch, -0.014, pitch, 0.014);
    run(&mut q, &(h + yaw + pulse), 0.075, 1e-3);
    run(&mut q, &(h + yaw), 0.3, 1e-3);
    q.dyn_.outputs()
}

#[test]
fn models_agree_near_hover_and_disagree_when_spinning() {
    // A 1-degree roll step: the two models agree.
    let (a, b) = (attitude_pulse(ModelKind::Paper, 0.0, 0.0), attitude_pulse(ModelKind::RigidBody, 0.0, 0.0));
    assert!(
        (0.8..1.5).contains(&a.euler[0].to_degrees()),
        "the pulse gives about a degree of roll: {}",
        a.euler[0].to_degrees()
    );
    let d = (a.euler - b.euler).norm().max((a.pos - b.pos).norm());
    assert!(d < 1e-6, "near hover the models agree: {d:e}");
    // Roll and pitch together: they differ only at second order (Euler rates vs body rates).
    let (a, b) = (attitude_pulse(ModelKind::Paper, 0.0, 0.002), attitude_pulse(ModelKind::RigidBody, 0.0, 0.002));
    let d = (a.euler - b.euler).norm();
    assert!(d < 1e-4, "{d:e}");
    let (a, b) = (attitude_pulse(ModelKind::Paper, 0.5, 0.0), attitude_pulse(ModelKind::RigidBody, 0.5, 0.0));
    assert!(a.euler_rates[2] > 1.0, "spinning: {}", a.euler_rates[2]);
    let d = (a.euler.xy() - b.euler.xy()).norm();
    assert!(d > 1e-3, "spinning, the models must differ: {d:e}");
}

#[test]
fn rigid_body_conserves_angular_momentum_and_the_quaternion_norm() {
    // an asymmetric body (Iy != Ix) tumbles
    let v = Vehicle { k_rot: Vector3::zeros(), j_m: 0.0, iy: 9.0e-3, ..Vehicle::default() };
    let mut d = Dynamics::at_rest(ModelKind::RigidBody, Vector3::zeros(), 0.0);
    if let Dynamics::RigidBody(x, _) = &mut d {
        x[10] = 1.0;
        x[11] = 2.0;
        x[12] = 3.0;
    }
    let momentum = |d: &Dynamics| match d {
        Dynamics::RigidBody(x, _) => {
            let q = UnitQuaternion::new_unchecked(Quaternion::new(x[6], x[7], x[8], x[9]));
            let w = Vector3::new(x[10], x[11], x[12]);
            (q * v.inertia().component_mul(&w), Quaternion::new(x[6], x[7], x[8], x[9]).norm())
        }
        _ => unreachable!(),
    };
    let (l0, _) = momentum(&d);
    let no_thrust = Vector4::zeros();
    for _ in 0..10_000 {
        d.rk4(&v, &no_thrust, 1e-3);
        let (_, n) = momentum(&d);
        assert!((n - 1.0).abs() < 1e-12, "quaternion norm {n}");
    }
    let (l1, _) = momentum(&d);
    assert!((l1 - l0).norm() < 1e-9 * l0.norm(), "{l0} -> {l1}");
}

#[test]
fn rk4_is_fourth_order() {
    let v = Vehicle::default();
    let f = Vector4::new(1.5, 1.7, 1.4, 1.6);
    let sim = |h: f64| {
        let mut d = Dynamics::at_rest(ModelKind::RigidBody, Vector3::zeros(), 0.0);
        if let Dynamics::RigidBody(x, _) = &mut d {
            x[10] = 2.0;
            x[11] = -1.0;
            x[12] = 5.0;
        }
        for _ in 0..(1.0 / h).round() as usize {
            d.rk4(&v, &f, h);
        }
        d.outputs()
    };
    let reference = sim(1e-4);
    let err = |o: Outputs| (o.euler - reference.euler).norm() + (o.pos - reference.pos).norm();
    let (e1, e2) = (err(sim(0.02)), err(sim(0.01)));
    let ratio = e1 / e2;
    assert!((12.0..20.0).contains(&ratio), "halving h divides the error by {ratio} (expected ~16): {e1:e} {e2:e}");
}

#[test]
fn limits_never_give_negative_thrust_and_loss_zero_thrust() {
    let mut q = quad(ModelKind::RigidBody, 1.0, false);
    q.rotors = Rotors::new(3.985, true, 0.0);
    for k in 0..1000 {
        let cmd = Vector4::new(-5.0 + k as f64 * 0.01, 10.0, 1.0, 2.0);
        q.substep(&cmd, &Vector4::new(0.0, 0.0, 1.0, 0.3), &Vector4::new(0.0, 0.5, 0.0, 0.0), 1e-3);
        let f = q.rotors.produced;
        assert!(f.iter().all(|&x| (0.0..=3.985).contains(&x)), "{f}");
        assert_eq!(f[2], 0.0);
    }
}

#[test]
fn ground_drop_crash_soft_landing_and_rest() {
    // Dropped from 2 m with the rotors off: a crash at the analytic impact speed.
    let mut q = quad(ModelKind::RigidBody, 2.0, true);
    let v = q.vehicle;
    let mut contact = Contact::None;
    for _ in 0..2000 {
        contact = q.substep(&Vector4::zeros(), &Vector4::zeros(), &Vector4::zeros(), 1e-3);
        if contact != Contact::None {
            break;
        }
    }
    // Analytic: with tau = m/K6, z(t) = 2 - (m g/K6)(t - tau (1 - e^-t/tau)); solve z = 0.
    let (m, k, g) = (v.m, v.k_tr[2], v.g);
    let tau = m / k;
    let z = |t: f64| 2.0 - (m * g / k) * (t - tau * (1.0 - (-t / tau).exp()));
    let (mut lo, mut hi) = (0.0, 2.0);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if z(mid) > 0.0 {
            lo = mid
        } else {
            hi = mid
        }
    }
    let v_imp = (m * g / k) * (1.0 - (-lo / tau).exp());
    let Contact::Touchdown { speed, crashed } = contact else { panic!("no touchdown") };
    assert!(crashed && q.ground.crashed);
    // A crash ends the flight: full thrust no longer lifts the wreck.
    run(&mut q, &(hover(&v) * 2.0), 1.0, 1e-3);
    assert!(q.dyn_.pos()[2] == 0.0 && q.rotors.produced == Vector4::zeros());
    // The touchdown is detected at the end of the 1 ms sub-step that crosses z = 0.
    assert!((speed - v_imp).abs() < g * 1e-3 + 1e-6, "{speed} vs {v_imp}");
    // A slow descent is not a crash.
    let mut q = quad(ModelKind::RigidBody, 0.2, true);
    let cmd = hover(&v) * 0.98;
    run(&mut q, &cmd, 3.0, 1e-3);
    assert!(q.ground.on_ground && !q.ground.crashed && q.ground.impact_speed < 0.5, "{:?}", q.ground);
    // Resting with low thrust stays on the ground; full thrust lifts off.
    run(&mut q, &cmd, 5.0, 1e-3);
    assert_eq!(q.dyn_.pos()[2], 0.0);
    run(&mut q, &(hover(&v) * 1.2), 1.0, 1e-3);
    assert!(q.dyn_.pos()[2] > 0.1 && !q.ground.on_ground);
}

#[test]
fn euler_rates_stay_finite_through_the_singularity() {
    let r = euler_rates_from_body(&Vector3::new(0.1, std::f64::consts::FRAC_PI_2, 0.0), &Vector3::new(0.3, 0.2, 0.1));
    assert!(r.iter().all(|x| x.is_finite()), "{r}");
}

#[test]
fn a_vehicle_placed_in_the_air_starts_in_hover_trim_and_one_on_the_ground_at_rest() {
    let v = Vehicle::default();
    let start = |z0: f64, f_max: f64| {
        Quad::new(v, ModelKind::RigidBody, Vector3::new(0.0, 0.0, z0), 0.0, Rotors::new(f_max, true, 0.05), true, 1.0)
    };
    assert_eq!(start(1.0, 10.0).rotors.lagged, hover(&v));
    assert_eq!(start(1.0, 1.0).rotors.lagged, Vector4::repeat(1.0), "capped at F_max");
    assert_eq!(start(0.0, 10.0).rotors.lagged, Vector4::zeros());
    // Held at the hover command through a 50 ms lag, it neither drops nor turns (from rest it
    // dropped about 30 mm within 0.2 s).
    let mut q = start(1.0, 10.0);
    run(&mut q, &hover(&v), 0.2, 1e-3);
    let o = q.dyn_.outputs();
    assert!((o.pos[2] - 1.0).abs() < 1e-12 && o.body_rates.norm() < 1e-12, "{:?} {:?}", o.pos, o.body_rates);
    // A rotor lost from the start: the three left were already spinning, no yaw impulse (from
    // rest their spin-up gave the body 0.15 rad/s of yaw rate in the first millisecond, 50 times
    // what their yaw drag gives).
    let lost = Vector4::new(0.0, 1.0, 0.0, 0.0);
    let yaw_rate_after_1ms = |mut q: Quad| {
        q.substep(&hover(&v), &lost, &Vector4::zeros(), 1e-3);
        q.dyn_.outputs().body_rates[2]
    };
    let mut from_rest = start(1.0, 10.0);
    from_rest.rotors.lagged = Vector4::zeros();
    let (r, r_rest) = (yaw_rate_after_1ms(start(1.0, 10.0)), yaw_rate_after_1ms(from_rest));
    // (what is left is the yaw drag torque of the three rotors, eq. 2, over 1 ms)
    let drag = wrench(&v, &Vector4::new(1.0, 0.0, 1.0, 1.0).component_mul(&hover(&v)))[3] * 1e-3 / v.iz;
    assert!((r - drag).abs() < 0.01 * drag.abs() && r_rest.abs() > 40.0 * r.abs(), "r = {r}, drag {drag}, {r_rest}");
}

#[test]
fn a_lagging_rotor_reacts_on_the_body_about_z() {
    // Rotor 4 (spinning about +z) stopped with a 50 ms lag, the others held: the body takes up
    // the angular momentum the rotors give away, Iz dr = -J_m dOmega (yaw drag aside: K3 off).
    let v = Vehicle { k_rot: Vector3::zeros(), ..Vehicle::default() };
    let mut rotors = Rotors::new(10.0, true, 0.05);
    rotors.lagged = hover(&v);
    let mut q = Quad::new(v, ModelKind::RigidBody, Vector3::new(0.0, 0.0, 10.0), 0.0, rotors, false, 1.0);
    let om0 = v.omega_r(&hover(&v));
    let cmd = Vector4::new(v.hover_thrust(), v.hover_thrust(), v.hover_thrust(), 0.0);
    // The yaw torque of the rotors' drag in eq. (2), integrated alongside, is subtracted.
    let (h, mut drag) = (1e-3, 0.0);
    for _ in 0..300 {
        q.substep(&cmd, &Vector4::zeros(), &Vector4::zeros(), h);
        drag += wrench(&v, &q.rotors.produced)[3] * h;
    }
    let om1 = v.omega_r(&q.rotors.produced);
    let r = q.dyn_.outputs().body_rates[2];
    let expected = (-v.j_m * (om1 - om0) + drag) / v.iz;
    assert!((r - expected).abs() < 1e-3 * expected.abs(), "r = {r}, expected {expected}");
    // Without the term (rotor_reaction off) only the drag torque turns it.
    let mut rotors = Rotors::new(10.0, true, 0.05);
    rotors.lagged = hover(&v);
    rotors.reaction = false;
    let mut q = Quad::new(v, ModelKind::RigidBody, Vector3::new(0.0, 0.0, 10.0), 0.0, rotors, false, 1.0);
    for _ in 0..300 {
        q.substep(&cmd, &Vector4::zeros(), &Vector4::zeros(), h);
    }
    let r0 = q.dyn_.outputs().body_rates[2];
    assert!((r0 - drag / v.iz).abs() < 1e-3 * (drag / v.iz).abs(), "r = {r0}, expected {}", drag / v.iz);
}

/// A digest of every measurement of two flights (both models, motor lag, sensor noise, a fault,
/// ground contact) through the plant's public API.
fn reference_flights_digest(setup: impl Fn(&mut sim::SimConfig) -> sim::Sim) -> u64 {
    let mut digest: u64 = 0xcbf2_9ce4_8422_2325;
    let mut eat = |x: f64| {
        for b in x.to_bits().to_le_bytes() {
            digest = (digest ^ b as u64).wrapping_mul(0x0000_0100_0000_01b3);
        }
    };
    for kind in [ModelKind::Paper, ModelKind::RigidBody] {
        let mut c = sim::SimConfig {
            vehicle: Vehicle::default(),
            kind,
            f_max: 3.985,
            thrust_limits: true,
            motor_tau: 0.02,
            rotor_reaction: true,
            pos0: Vector3::new(0.1, -0.2, 0.5),
            psi0: 0.3,
            ground: true,
            crash_speed: 1.0,
            fault: (2, 1.5, 0.01),
            noise: [1e-3, 2e-3, 3e-3, 4e-3],
            seed: 7,
            max_substeps: 1000,
        };
        let mut s = setup(&mut c);
        let h = hover(&Vehicle::default());
        for k in 0..300 {
            let t = k as f64 * 0.01;
            // A climb, then a slow yaw and roll-pitch wobble: every state moves.
            let w = Vector4::new((3.0 * t).sin(), (2.0 * t).cos(), -(1.7 * t).sin(), 0.5 * (t * 5.0).cos());
            let cmd = h * (1.02 + 0.01 * (0.7 * t).sin()) + w * 0.002;
            s.advance(&cmd, &Vector4::zeros(), &Vector4::new(0.0, 0.0, 0.01, 0.0), 0.01, |_| {}).unwrap();
            let m = s.measure();
            for v in [m.pos, m.vel, m.euler, m.euler_rates, m.body_rates] {
                v.iter().for_each(|x| eat(*x));
            }
            m.produced.iter().for_each(|x| eat(*x));
            eat(m.ground.impact_speed);
        }
    }
    digest
}

/// The digest of [`reference_flights_digest`] as the plant gave it before wind, aerodynamic drag
/// and the spin-down lag existed, with the start in hover trim (Quad::new; libm results may
/// differ in the last bit on other platforms).
const REFERENCE_DIGEST: u64 = 0x96f3ebd39aa3bb9c;

#[test]
#[cfg(all(target_os = "linux", target_arch = "x86_64"))]
fn flights_are_those_of_the_plant_before_wind() {
    assert_eq!(reference_flights_digest(|c| sim::Sim::new(c).unwrap()), REFERENCE_DIGEST);
    // The default environment, and a spin-down set equal to the spin-up, change nothing.
    let env = sim::Environment::default();
    assert_eq!(reference_flights_digest(|c| sim::Sim::with_environment(c, &env).unwrap()), REFERENCE_DIGEST);
    let digest = reference_flights_digest(|c| {
        let env = sim::Environment { motor_tau_down: c.motor_tau, ..env };
        sim::Sim::with_environment(c, &env).unwrap()
    });
    assert_eq!(digest, REFERENCE_DIGEST);
    // The digest sees a change: a slower spin-down changes the flights.
    let digest = reference_flights_digest(|c| {
        let env = sim::Environment { motor_tau_down: 2.0 * c.motor_tau, ..env };
        sim::Sim::with_environment(c, &env).unwrap()
    });
    assert_ne!(digest, REFERENCE_DIGEST);
}

fn config(kind: ModelKind, seed: u64, noise: f64) -> sim::SimConfig {
    sim::SimConfig {
        vehicle: Vehicle::default(),
        kind,
        f_max: 3.985,
        thrust_limits: true,
        motor_tau: 0.02,
        rotor_reaction: true,
        pos0: Vector3::new(0.0, 0.0, 5.0),
        psi0: 0.0,
        ground: true,
        crash_speed: 1.0,
        fault: (0, 0.0, 0.0),
        noise: [noise; 4],
        seed,
        max_substeps: 1000,
    }
}

/// Every effect on: a sheared mean wind, moderate turbulence, a gust, both drags, a slow brake.
fn windy() -> sim::Environment {
    sim::Environment {
        wind_speed: 5.0,
        wind_from: 0.4,
        wind_shear: true,
        turbulence_w20: crate::wind::W20_MODERATE,
        gust_amplitude: 3.0,
        gust_length: 4.0,
        gust_from: -1.0,
        gust_start: 0.5,
        rotor_drag: Vector3::new(0.29, 0.29, 0.57),
        parasitic_drag: Vector3::new(0.009, 0.009, 0.018),
        motor_tau_down: 0.04,
        ..sim::Environment::default()
    }
}

/// Every measurement of 2 s of hover commands, as bits.
fn fly(s: &mut sim::Sim, steps: usize) -> Vec<u64> {
    let mut out = Vec::new();
    let h = hover(&s.quad.vehicle);
    for _ in 0..steps {
        s.advance(&h, &Vector4::zeros(), &Vector4::zeros(), 0.01, |_| {}).unwrap();
        let m = s.measure();
        for v in [m.pos, m.vel, m.euler, m.body_rates, m.wind] {
            out.extend(v.iter().map(|x| x.to_bits()));
        }
        out.push(m.airspeed.to_bits());
    }
    out
}

#[test]
fn windy_flights_rerun_to_the_bit_and_the_seed_changes_them() {
    let run =
        |seed| fly(&mut sim::Sim::with_environment(&config(ModelKind::RigidBody, seed, 0.0), &windy()).unwrap(), 200);
    let (a, b, c) = (run(3), run(3), run(4));
    assert_eq!(a, b);
    assert_ne!(a, c);
    // A saved state (the FMU's get/set state) continues the same.
    let mut s = sim::Sim::with_environment(&config(ModelKind::RigidBody, 3, 0.0), &windy()).unwrap();
    let first = fly(&mut s, 100);
    let mut copy = s.clone();
    assert_eq!([first, fly(&mut copy, 100)].concat(), a);
}

#[test]
fn the_turbulence_leaves_the_sensor_noise_as_it_was() {
    // The noise is what the measurement adds to the truth: the same draws with and without wind.
    let noise = |env: &sim::Environment| {
        let mut s = sim::Sim::with_environment(&config(ModelKind::RigidBody, 9, 0.01), env).unwrap();
        let h = hover(&s.quad.vehicle);
        let mut out = Vec::new();
        for _ in 0..100 {
            s.advance(&h, &Vector4::zeros(), &Vector4::zeros(), 0.01, |_| {}).unwrap();
            let truth = s.quad.dyn_.outputs().pos;
            out.push(s.measure().pos - truth);
        }
        out
    };
    let (calm, windy) = (noise(&sim::Environment::default()), noise(&windy()));
    assert!(calm.iter().zip(&windy).all(|(a, b)| (a - b).norm() < 1e-12));
}

#[test]
fn the_wind_pushes_the_rigid_body_through_the_drag_of_the_airspeed() {
    // At rest and level in a steady 6 m/s wind from +x: the drag of the airspeed v - w = (6, 0, 0)
    // accelerates it towards -x by (K4 + dx + cx |v_air|) 6 / m.
    let env = sim::Environment {
        wind_speed: 6.0,
        rotor_drag: Vector3::new(0.29, 0.2, 0.57),
        parasitic_drag: Vector3::new(0.009, 0.02, 0.018),
        ..sim::Environment::default()
    };
    let v = Vehicle::default();
    let a_want = -(v.k_tr[0] + 0.29 + 0.009 * 6.0) * 6.0 / v.m;
    // The equations of motion against the formula.
    let aero = env.aero();
    let mut x = nalgebra::SVector::<f64, 13>::zeros();
    x[6] = 1.0;
    x[4] = 1.5; // moving at 1.5 m/s along y: the airspeed gains a y part
    let u = Vector4::new(v.m * v.g, 0.0, 0.0, 0.0);
    let d = quad_model::dynamics::rigid_body_rhs_in_air(&v, &aero, &Vector3::new(-6.0, 0.0, 0.0), &u, 0.0, &x);
    let va = Vector3::new(6.0, 1.5, 0.0);
    let n = va.norm();
    let want = -Vector3::new((v.k_tr[0] + 0.29 + 0.009 * n) * 6.0, (v.k_tr[1] + 0.2 + 0.02 * n) * 1.5, 0.0) / v.m;
    assert!((d.fixed_rows::<3>(3) - want).norm() < 1e-12, "{} vs {want}", d.fixed_rows::<3>(3));
    // Through the plant: 10 ms of hover thrust, the measured wind and airspeed.
    let mut c = config(ModelKind::RigidBody, 1, 0.0);
    c.motor_tau = 0.0;
    let mut s = sim::Sim::with_environment(&c, &env).unwrap();
    s.quad.rotors.lagged = hover(&v);
    let m = s.measure();
    assert_eq!((m.wind, m.airspeed), (Vector3::new(-6.0, 0.0, 0.0), 6.0));
    s.advance(&hover(&v), &Vector4::zeros(), &Vector4::zeros(), 0.01, |_| {}).unwrap();
    let vx = s.quad.dyn_.vel()[0];
    assert!((vx / (a_want * 0.01) - 1.0).abs() < 1e-2, "{vx} vs {}", a_want * 0.01);
    // The world-frame wind input adds to the wind model's.
    s.set_wind_input(Vector3::new(1.0, 2.0, -0.5));
    let m = s.measure();
    assert!((m.wind - Vector3::new(-5.0, 2.0, -0.5)).norm() < 1e-12);
    assert!((m.airspeed - (m.vel - m.wind).norm()).abs() < 1e-12);
}

#[test]
fn the_wind_input_alone_blows_on_the_rigid_body_and_the_paper_model_refuses_wind() {
    let v = Vehicle::default();
    let mut s = sim::Sim::new(&config(ModelKind::RigidBody, 1, 0.0)).unwrap();
    s.set_wind_input(Vector3::new(0.0, 4.0, 0.0));
    s.advance(&hover(&v), &Vector4::zeros(), &Vector4::zeros(), 0.1, |_| {}).unwrap();
    assert!(s.quad.dyn_.vel()[1] > 0.0, "the input drags it along +y");
    let paper = config(ModelKind::Paper, 1, 0.0);
    for env in [
        sim::Environment { wind_speed: 1.0, ..Default::default() },
        sim::Environment { rotor_drag: Vector3::new(0.1, 0.0, 0.0), ..Default::default() },
    ] {
        assert!(sim::Sim::with_environment(&paper, &env).unwrap_err().contains("model 2"));
    }
    assert!(
        sim::Sim::with_environment(&paper, &sim::Environment { motor_tau_down: 0.05, ..Default::default() }).is_ok()
    );
    let bad = sim::Environment { wind_z0: 1.0, ..Default::default() };
    assert!(sim::Sim::with_environment(&config(ModelKind::RigidBody, 1, 0.0), &bad).unwrap_err().contains("wind_z0"));
    let bad = sim::Environment { gust_start: f64::NAN, ..Default::default() };
    assert!(sim::Sim::with_environment(&config(ModelKind::RigidBody, 1, 0.0), &bad).is_err());
}
