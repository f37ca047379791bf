//! The cost of one controller tick (healthy, reconfigured in each ftc_mode, and a planned tick of
//! the spin mode's transition) and of one 1 ms
//! plant step (each model), without the FMI layer. Run with `cargo xtask bench`.

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, BatchSize, Criterion};
use fmi_core::{Model, Store};
use nalgebra::Vector4;
use quad_control::supervisor::FtcMode;
use quad_control::{Controller, Gains, Inputs, Sample};
use quad_plant::sim::{Sim, SimConfig};
use quad_plant::ModelKind;
use quadftc::{config, gains, inputs, QuadFtc, V};

fn controller(ftc_mode: i32, failed: Option<usize>) -> (Controller, Gains, Inputs) {
    controller_with(ftc_mode, failed, |_| {})
}

fn controller_with(ftc_mode: i32, failed: Option<usize>, set: impl Fn(&mut Store)) -> (Controller, Gains, Inputs) {
    let mut io = Store::from_starts(QuadFtc::variables());
    set(&mut io);
    io.set_integer(V::FtcModeP, ftc_mode);
    io.set_real(V::Z, 1.0);
    io.set_real(V::ZRef, 1.0);
    let cfg = config(&io);
    let g = gains(&io, &cfg);
    let inp = inputs(&io);
    let mut c = Controller::new(cfg, &g, &inp).unwrap();
    if let Some(j) = failed {
        c.state.supervisor.on_flag(j, FtcMode::from_int(ftc_mode), 0.0);
    }
    // 0.1 s in 1 ms communication steps (the planned transition runs at steps up to 50 ms)
    for _ in 0..100 {
        let held = c.state.out.f_cmd;
        c.advance(|| g, &inp, 1e-3, &held, |_, _| {}).unwrap();
    }
    (c, g, inp)
}

fn bench_tick(cr: &mut Criterion) {
    let mut g = cr.benchmark_group("controller_tick");
    for (name, mode, failed) in
        [("healthy", 2, None), ("mode0_reported", 0, Some(1)), ("mode1_eq56", 1, Some(1)), ("mode2_spin", 2, Some(1))]
    {
        let (mut c, gains, inp) = controller(mode, failed);
        g.bench_function(name, |b| b.iter(|| black_box(c.tick(black_box(&gains), black_box(&inp), Sample::Held))));
    }
    // The tick an FMU runs at 1 ms steps: each with a fresh measurement (the observer's and the
    // step residuals' corrections, the plausibility checks, the shaper's jump checks), where the
    // ticks above hold the last one.
    let (mut c, gains, inp) = controller(2, None);
    g.bench_function("healthy_fresh", |b| {
        b.iter(|| black_box(c.tick(black_box(&gains), black_box(&inp), Sample::Answered)))
    });
    // The first tick of the spin mode at a thrust margin of 1.06 with a 35 ms lag told: the
    // transition is planned (control::plan: eight candidates flown 0.8 s ahead, four of the
    // untilted law and four of the tilted spin it may enter). Each iteration
    // ticks a fresh copy, so that every one is inside the plan's window.
    let (c0, gains, inp) = controller_with(2, Some(1), |io| {
        io.set_real(V::FMax, 1.06 * 0.65 * 9.81 / 2.0);
        io.set_real(V::MotorTau, 0.035);
    });
    g.bench_function("mode2_spin_planned", |b| {
        b.iter_batched_ref(
            || c0.clone(),
            |c| black_box(c.tick(black_box(&gains), black_box(&inp), Sample::Answered)),
            BatchSize::SmallInput,
        )
    });
    g.finish();
}

fn bench_plant(cr: &mut Criterion) {
    let mut g = cr.benchmark_group("plant_step_1ms");
    for (name, kind) in [("paper", ModelKind::Paper), ("rigid_body", ModelKind::RigidBody)] {
        let cfg = SimConfig {
            vehicle: Default::default(),
            kind,
            f_max: 3.985,
            thrust_limits: true,
            motor_tau: 0.0,
            rotor_reaction: true,
            pos0: nalgebra::Vector3::new(0.0, 0.0, 1.0),
            psi0: 0.0,
            ground: true,
            crash_speed: 1.0,
            fault: (0, 0.0, 0.0),
            noise: [0.0; 4],
            seed: 1,
            max_substeps: 1000,
        };
        let mut sim = Sim::new(&cfg).unwrap();
        let (cmd, zero) = (Vector4::repeat(1.6), Vector4::zeros());
        g.bench_function(name, |b| {
            b.iter(|| {
                sim.advance(&cmd, &zero, &zero, 1e-3, |_| {}).unwrap();
                black_box(sim.quad.dyn_.pos()[2])
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench_tick, bench_plant);
criterion_main!(benches);
