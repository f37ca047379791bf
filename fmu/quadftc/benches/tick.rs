//! The cost of one controller tick (healthy, and reconfigured in each ftc_mode) and of one 1 ms
//! plant step (each model), without the FMI layer. Run with `cargo xtask bench`.

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use fmi2_cs::{Model, Store};
use nalgebra::Vector4;
use quad_control::supervisor::FtcMode;
use quad_control::{Controller, Gains, Inputs, Sample};
use quad_plant::sim::{Sim, SimConfig};
use quad_plant::ModelKind;
use quadftc::{config, gains, inputs, QuadFtc, V};

fn controller(ftc_mode: i32, failed: Option<usize>) -> (Controller, Gains, Inputs) {
    let mut io = Store::from_starts(QuadFtc::variables());
    io.set_integer(V::FtcModeP, ftc_mode);
    io.set_real(V::Z, 1.0);
    io.set_real(V::ZRef, 1.0);
    let cfg = config(&io);
    let g = gains(&io, &cfg);
    let inp = inputs(&io);
    let mut c = Controller::new(cfg, &g, &inp).unwrap();
    if let Some(j) = failed {
        c.supervisor.on_flag(j, FtcMode::from_int(ftc_mode), 0.0);
    }
    let held = c.out.f_cmd;
    c.advance(|| g, &inp, 0.1, &held, |_, _| {}).unwrap();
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
