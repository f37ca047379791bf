//! Study harness for FTC with real motors (issue #17): the pure controller (quad-control) and
//! the pure plant (quad-plant) in one process, with the FMUs' semantics and defaults: the
//! controller's Config and Gains are read from a store holding the quadftc variable table's start
//! values, the loop is the masters' (both sides use the outputs at t, inputs held over a step).
//! `cargo run --release -p quadftc --example ftc_study -- <study> [args]` (an example of the
//! quadftc crate, kept in studies/), studies: sweep (the lag table of the README ("Real
//! motors"); `noreact`: plant without the reaction torque), weights, rmin, mismatch, matrix,
//! partial, healthy, steps, stepmismatch, trace (docs/ftc_real_motors.md).

use std::f64::consts::PI;

use fmi2_cs::{Model, Store};
use nalgebra::{Vector3, Vector4};
use quad_control::{Config, Controller, Gains, Inputs};
use quad_plant::sim::{Measurement, Sim, SimConfig};
use quad_plant::ModelKind;
use quadftc::QuadFtc;

const HOVER: f64 = 0.65 * 9.81 / 4.0;

fn vr(name: &str) -> u32 {
    QuadFtc::variables().iter().find(|v| v.name == name).unwrap_or_else(|| panic!("no {name}")).vr
}

#[derive(Clone, Debug)]
struct Case {
    rotor: usize,
    t_fault: f64,
    loss: f64,
    f_max: f64,
    plant_tau: f64,
    ctrl_tau: f64,
    reaction: bool,
    step: f64,
    noise: bool,
    circle: bool,
    stop: f64,
}

impl Case {
    fn total(rotor: usize, plant_tau: f64, ctrl_tau: f64) -> Self {
        Case {
            rotor,
            t_fault: 14.0,
            loss: 1.0,
            f_max: 2.5 * HOVER,
            plant_tau,
            ctrl_tau,
            reaction: true,
            step: 1e-3,
            noise: false,
            circle: false,
            stop: 30.0,
        }
    }
}

#[derive(Clone, Debug, Default)]
struct M {
    detect: Option<f64>,
    rotor: i32,
    spin: bool,
    partial: bool,
    drop: f64,
    tilt: f64,
    horiz: f64,
    crashed: bool,
    lost: bool,
    alt_err: f64,
    false_alarm: bool,
    max_loe_before: f64,
}

fn refs(circle: bool, t: f64) -> [f64; 9] {
    let s = (t / 4.0).clamp(0.0, 1.0);
    let (z, dz, ddz) = if t < 4.0 {
        (3.0 * s * s - 2.0 * s * s * s, (6.0 * s - 6.0 * s * s) / 4.0, (6.0 - 12.0 * s) / 16.0)
    } else {
        (1.0, 0.0, 0.0)
    };
    let mut r = [0.0, 0.0, z, 0.0, 0.0, dz, 0.0, 0.0, ddz];
    if circle && t >= 8.0 {
        let (rr, w) = (0.5, 2.0 * PI / 20.0);
        let (s, c) = (w * (t - 8.0)).sin_cos();
        r[0] = rr * s;
        r[1] = rr * (1.0 - c);
        r[3] = rr * w * c;
        r[4] = rr * w * s;
        r[6] = -rr * w * w * s;
        r[7] = rr * w * w * c;
    }
    r
}

/// The controller's store with the case's parameters; `tweak` sets more by name.
fn ctrl_store(c: &Case, tweak: &dyn Fn(&mut Store)) -> Store {
    let mut cs = Store::from_starts(QuadFtc::variables());
    cs.set_boolean(vr("thrust_limits"), true);
    cs.set_real(vr("F_max"), c.f_max);
    cs.set_real(vr("motor_tau"), c.ctrl_tau);
    tweak(&mut cs);
    cs
}

/// The plant of a case: the physical rigid body from the ground, the case's limits and lag.
fn plant(c: &Case) -> Sim {
    let noise = if c.noise { [2e-4, 2e-3, 1e-3, 2e-3] } else { [0.0; 4] };
    Sim::new(&SimConfig {
        vehicle: Default::default(),
        kind: ModelKind::RigidBody,
        f_max: c.f_max,
        thrust_limits: true,
        motor_tau: c.plant_tau,
        rotor_reaction: c.reaction,
        pos0: Vector3::new(0.0, 0.0, 0.0),
        psi0: 0.0,
        ground: true,
        crash_speed: 1.0,
        fault: (0, 0.0, 0.0),
        noise,
        seed: 1,
        max_substeps: 1_000_000,
    })
    .unwrap()
}

/// The controller's inputs at t: the measurement and the case's reference.
fn inputs(c: &Case, m: &Measurement, t: f64) -> Inputs {
    let r = refs(c.circle, t);
    Inputs {
        euler: m.euler,
        euler_rates: m.euler_rates,
        pos: m.pos,
        vel: m.vel,
        body_rates: m.body_rates,
        r: Vector3::new(r[0], r[1], r[2]),
        dr: Vector3::new(r[3], r[4], r[5]),
        ddr: Vector3::new(r[6], r[7], r[8]),
        psi_ref: 0.0,
    }
}

fn run(c: &Case, tweak: &dyn Fn(&mut Store), verbose: bool) -> M {
    let mut sim = plant(c);
    let cs = ctrl_store(c, tweak);
    let cfg: Config = quadftc::config(&cs);
    let g: Gains = quadftc::gains(&cs, &cfg);
    let m0 = sim.measure();
    let mut ctrl = Controller::new(cfg, &g, &inputs(c, &m0, 0.0)).unwrap();
    let n = (c.stop / c.step - 1e-9).ceil() as usize;
    let mut m = M::default();
    let mut meas = m0;
    for k in 0..n {
        let t = k as f64 * c.step;
        let h = (k + 1) as f64 * c.step - t;
        let mut loss = Vector4::zeros();
        if t >= c.t_fault - 1e-9 {
            loss[c.rotor - 1] = c.loss;
        }
        // The command answers the measurement of this point (a master in dependency order).
        let inp = inputs(c, &meas, t);
        ctrl.answer(&g, &inp);
        let cmd = ctrl.state.out.f_cmd;
        ctrl.advance(|| g, &inp, h, &cmd, |_, _| {}).unwrap();
        sim.advance(&cmd, &loss, &Vector4::zeros(), h, |_| {}).unwrap();
        meas = sim.measure();
        if !m.record(c, t + h, &meas, &ctrl) {
            break;
        }
        if verbose {
            trace_line(t + h - c.t_fault, &meas, &ctrl);
        }
    }
    m
}

impl M {
    /// Drop, tilt, horizontal excursion and the verdict, for a table's cell.
    fn brief(&self) -> String {
        format!("{:.3} {:5.1} {:.3} {}", self.drop, self.tilt, self.horiz, if self.lost { "LOST" } else { "ok" })
    }

    /// What the point tt adds; false once the vehicle crashed (the flight ends).
    fn record(&mut self, c: &Case, tt: f64, meas: &Measurement, ctrl: &Controller) -> bool {
        let r = refs(c.circle, tt);
        let failed = ctrl.state.out.failed_rotor;
        if tt < c.t_fault && tt > 5.0 {
            self.max_loe_before = self.max_loe_before.max(ctrl.state.out.loe.max());
        }
        if tt < c.t_fault && failed != 0 {
            self.false_alarm = true;
        }
        if tt < c.t_fault {
            return true;
        }
        if self.detect.is_none() && failed != 0 {
            self.detect = Some(tt - c.t_fault);
            self.rotor = failed;
        }
        self.spin |= ctrl.state.out.ftc_state == 2;
        self.partial |= ctrl.state.out.ftc_state == 1;
        let (pos, e) = (meas.pos, meas.euler);
        self.drop = self.drop.max(r[2] - pos[2]);
        self.alt_err = self.alt_err.max((r[2] - pos[2]).abs());
        let tilt = (e[0].cos() * e[1].cos()).clamp(-1.0, 1.0).acos().to_degrees();
        self.tilt = self.tilt.max(tilt);
        self.horiz = self.horiz.max(((pos[0] - r[0]).powi(2) + (pos[1] - r[1]).powi(2)).sqrt());
        if tt <= c.t_fault + 30.0 && (pos[2] - r[2]).abs() > 0.5 {
            self.lost = true;
        }
        if meas.ground.crashed {
            self.crashed = true;
            self.lost = true;
            return false;
        }
        true
    }
}

/// One line of the trace study at `since` seconds after the fault: every EVERY ms (2) from FROM
/// (0 s) until UNTIL (0.1 s), from the environment.
fn trace_line(since: f64, meas: &Measurement, ctrl: &Controller) {
    let env = |k: &str, d: f64| std::env::var(k).ok().and_then(|s| s.parse().ok()).unwrap_or(d);
    let (v_every, v_from, v_until) = (env("EVERY", 2.0) as i64, env("FROM", 0.0), env("UNTIL", 0.1));
    if since < 0.0 || (since * 1000.0).round() as i64 % v_every != 0 || since >= v_until || since < v_from {
        return;
    }
    let (pos, e, f, o) = (meas.pos, meas.euler, meas.produced, &ctrl.state.out);
    println!(
        "t {since:.3} x {:6.3} y {:6.3} z {:.3} phi {:6.1} th {:6.1} r {:6.2} F {:.2} {:.2} {:.2} {:.2} \
         lvl {:.2} {:.2} {:.2} {:.2} loe {:.2} {:.2} {:.2} {:.2} eta {:.2} mode {:?}",
        pos[0],
        pos[1],
        pos[2],
        e[0].to_degrees(),
        e[1].to_degrees(),
        meas.body_rates[2],
        f[0],
        f[1],
        f[2],
        f[3],
        o.level[0],
        o.level[1],
        o.level[2],
        o.level[3],
        o.loe[0],
        o.loe[1],
        o.loe[2],
        o.loe[3],
        ctrl.state.eta,
        ctrl.state.supervisor.mode
    );
}

fn show(label: &str, m: &M) {
    println!(
        "{label:40} det {:>6} r{} P{} spin {} drop {:6.3} tilt {:5.1} horiz {:6.3} alt_err {:6.3} {}{}",
        m.detect.map_or("-".into(), |d| format!("{:.0}ms", d * 1e3)),
        m.rotor,
        m.partial as u8,
        m.spin as u8,
        m.drop,
        m.tilt,
        m.horiz,
        m.alt_err,
        if m.crashed {
            "CRASH "
        } else if m.lost {
            "LOST "
        } else {
            "ok "
        },
        if m.false_alarm { "FALSE-ALARM" } else { "" }
    );
    if m.max_loe_before > 0.15 {
        println!("    max torque LoE before the fault {:.3}", m.max_loe_before);
    }
}

fn num(args: &[String], k: usize, d: f64) -> f64 {
    args.get(k).and_then(|s| s.parse().ok()).unwrap_or(d)
}

fn set(cs: &mut Store, name: &str, x: f64) {
    cs.set_real(vr(name), x);
}

/// Total loss, plant lag 10..100 ms, the controller told (motor_tau = the plant's) or not;
/// `noreact`: the plant without the rotors' reaction torque.
fn sweep(args: &[String]) {
    let none = |_: &mut Store| {};
    let rotors: Vec<usize> = if args.iter().any(|s| s == "r2") { vec![2] } else { vec![1, 2, 3, 4] };
    let react = !args.iter().any(|s| s == "noreact");
    for ms in [10, 20, 30, 40, 50, 60, 70, 80, 90, 100] {
        let tau = ms as f64 * 1e-3;
        for &rotor in &rotors {
            let mut c = Case::total(rotor, tau, tau);
            c.reaction = react;
            show(&format!("r{rotor} plant {ms} ms told"), &run(&c, &none, false));
            c.ctrl_tau = 0.0;
            show(&format!("r{rotor} plant {ms} ms not told"), &run(&c, &none, false));
        }
    }
}

/// The augmented design's weights (boost and r_min as given) at 20 and 50 ms.
fn weights(args: &[String]) {
    let (boost, rmin) = (num(args, 2, 0.2), num(args, 3, 5.0));
    for qr in [0.3, 1.0, 3.0] {
        for qd in [30.0, 100.0, 300.0, 1000.0] {
            for rt in [10.0, 30.0, 100.0, 300.0] {
                let tw = |cs: &mut Store| {
                    set(cs, "spin_boost", boost);
                    set(cs, "spin_aug_r_min", rmin);
                    set(cs, "spin_aug_q_rate", qr);
                    set(cs, "spin_aug_q_dir", qd);
                    set(cs, "spin_aug_r_torque", rt);
                };
                let a = run(&Case::total(2, 0.02, 0.02), &tw, false);
                let b = run(&Case::total(2, 0.05, 0.05), &tw, false);
                println!("w {qr:4} {qd:5} {rt:5}  20ms: {}  50ms: {}", a.brief(), b.brief());
            }
        }
    }
}

/// r_min of the augmented design at 20 and 50 ms.
fn rmin(args: &[String]) {
    let react = !args.iter().any(|s| s == "noreact");
    for rmin in [2.0, 3.0, 4.0, 5.0, 6.0, 8.0, 10.0] {
        let tw = |cs: &mut Store| set(cs, "spin_aug_r_min", rmin);
        let (mut ca, mut cb) = (Case::total(2, 0.02, 0.02), Case::total(2, 0.05, 0.05));
        ca.reaction = react;
        cb.reaction = react;
        let a = run(&ca, &tw, false);
        let b = run(&cb, &tw, false);
        println!("r_min {rmin:4}  20ms: {}  50ms: {}", a.brief(), b.brief());
    }
}

/// Design lag T against plant lags 0.5 T .. 1.5 T.
fn mismatch() {
    let none = |_: &mut Store| {};
    for ms in [20.0, 50.0] {
        for f in [0.5, 0.75, 1.0, 1.25, 1.5] {
            let c = Case::total(2, f * ms * 1e-3, ms * 1e-3);
            show(&format!("told {ms} ms, plant {:.0} ms", f * ms), &run(&c, &none, false));
        }
    }
}

/// Every rotor, fault times, noise, F_max, with a lag told.
fn matrix(args: &[String]) {
    let none = |_: &mut Store| {};
    let tau = num(args, 2, 0.02);
    for fm in [2.2, 2.5, 3.0, 4.0] {
        for rotor in 1..=4 {
            for (t_fault, noise) in [(10.0, false), (14.0, true), (17.3, true)] {
                let mut c = Case::total(rotor, tau, tau);
                c.f_max = fm * HOVER;
                c.t_fault = t_fault;
                c.noise = noise;
                c.stop = t_fault + 16.0;
                show(&format!("fmax {fm} r{rotor} t {t_fault} noise {noise} tau {tau}"), &run(&c, &none, false));
            }
        }
    }
}

/// Partial losses of every rotor, F_max 2.2..4 x hover; `noise`.
fn partial(args: &[String]) {
    let none = |_: &mut Store| {};
    let tau = num(args, 2, 0.0);
    let noise = args.iter().any(|s| s == "noise");
    for fm in [2.2, 2.5, 3.0, 4.0] {
        for loss in [0.3, 0.5, 0.6, 0.65, 0.7, 0.8, 0.9, 0.95, 1.0] {
            for rotor in [1, 2, 3, 4] {
                let mut c = Case::total(rotor, tau, tau);
                c.loss = loss;
                c.f_max = fm * HOVER;
                c.noise = noise;
                show(&format!("fmax {fm} loss {loss} r{rotor} tau {tau}"), &run(&c, &none, false));
            }
        }
    }
}

/// Fault-free flights: false alarms and the largest torque estimate.
fn healthy() {
    for step in [1e-3, 2e-3, 5e-3, 1e-2, 2e-2] {
        for circle in [false, true] {
            for noise in [false, true] {
                let mut c = Case::total(2, 0.0, 0.0);
                c.t_fault = 40.0;
                c.stop = 40.0;
                c.step = step;
                c.circle = circle;
                c.noise = noise;
                let tw = |cs: &mut Store| set(cs, "comm_step", step);
                let m = run(&c, &tw, false);
                show(&format!("healthy step {step} circle {circle} noise {noise}"), &m);
                println!("    max torque LoE {:.3}", m.max_loe_before);
            }
        }
    }
}

/// Communication steps, hover and circle, total loss of rotor 2, told comm_step or not.
fn steps(args: &[String]) {
    let tau = num(args, 2, 0.0);
    for step in [1e-3, 2e-3, 5e-3, 1e-2, 2e-2] {
        for circle in [false, true] {
            for noise in [false, true] {
                for told in [false, true] {
                    let mut c = Case::total(2, tau, tau);
                    c.step = step;
                    c.circle = circle;
                    c.noise = noise;
                    let tw = |cs: &mut Store| set(cs, "comm_step", if told { step } else { 0.0 });
                    show(&format!("step {step} circle {circle} noise {noise} told {told}"), &run(&c, &tw, false));
                }
            }
        }
    }
}

/// comm_step told against the step actually used.
fn stepmismatch() {
    for (told, step) in [(0.02, 0.001), (0.02, 0.005), (0.02, 0.01), (0.01, 0.02), (0.02, 0.02), (0.005, 0.02)] {
        for circle in [false, true] {
            let mut c = Case::total(2, 0.0, 0.0);
            c.step = step;
            c.circle = circle;
            let tw = |cs: &mut Store| set(cs, "comm_step", told);
            show(&format!("comm_step {told} step {step} circle {circle}"), &run(&c, &tw, false));
        }
    }
}

/// One flight with a trace: trace <motor_tau> <loss> <F_max / hover> <step>
fn trace(args: &[String]) {
    let tau = num(args, 2, 0.05);
    let mut c = Case::total(2, tau, tau);
    c.loss = num(args, 3, 1.0);
    c.f_max = num(args, 4, 2.5) * HOVER;
    c.step = num(args, 5, 1e-3);
    let step = c.step;
    let tw = move |cs: &mut Store| set(cs, "comm_step", if step > 1.5e-3 { step } else { 0.0 });
    show("trace", &run(&c, &tw, true));
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let study = args.get(1).map(String::as_str).unwrap_or("sweep");
    match study {
        "sweep" => sweep(&args),
        "weights" => weights(&args),
        "rmin" => rmin(&args),
        "mismatch" => mismatch(),
        "matrix" => matrix(&args),
        "partial" => partial(&args),
        "healthy" => healthy(),
        "steps" => steps(&args),
        "stepmismatch" => stepmismatch(),
        "trace" => trace(&args),
        _ => eprintln!("unknown study {study}"),
    }
}
