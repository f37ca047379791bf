//! The plant's Model Exchange calls as a solver makes them, through the safe fmi2 API the C
//! symbols call: GetDerivatives alone, one right-hand-side evaluation (SetTime,
//! SetContinuousStates, GetDerivatives), GetEventIndicators, an event update, and the
//! directional derivative (one column of the Jacobian: every derivative and continuous output
//! along one state; the whole Jacobian, 33 columns); beside them the Co-Simulation step
//! (fmi2DoStep of 1 ms, four RK4 stages each). Run with `cargo xtask bench`, or alone with
//! `cargo bench -p quadplant --bench model_exchange`.

use criterion::{criterion_group, criterion_main, Criterion};
use fmi2_cs::{Instance, Model, Shared};
use quadplant::Plant;
use std::hint::black_box;

fn vr(name: &str) -> u32 {
    Plant::variables().iter().find(|v| v.name == name).unwrap().vr
}

fn hovering(me: bool) -> Instance<Plant> {
    let guid = fmi2_cs::guid_of::<Plant>();
    let mut p = if me {
        Instance::<Plant>::instantiate_model_exchange("me", &guid, None, false, |_| {}).unwrap()
    } else {
        Instance::<Plant>::instantiate("cs", &guid, None, false, |_| {}).unwrap()
    };
    let cmds = ["F_cmd_1", "F_cmd_2", "F_cmd_3", "F_cmd_4"].map(vr);
    p.set_real(&[vr("z0")], &[1.0]).unwrap();
    p.set_real(&cmds, &[1.6, 1.59, 1.6, 1.59]).unwrap();
    p.setup_experiment(None, 0.0, None).unwrap();
    p.enter_initialization_mode().unwrap();
    p.exit_initialization_mode().unwrap();
    if me {
        p.new_discrete_states().unwrap();
        p.enter_continuous_time_mode().unwrap();
    }
    p
}

fn bench(cr: &mut Criterion) {
    let mut g = cr.benchmark_group("plant");
    let mut p = hovering(true);
    let (mut x, mut dx, mut z) = ([0.0; 18], [0.0; 18], [0.0; 2]);
    p.get_continuous_states(&mut x).unwrap();
    g.bench_function("me_get_derivatives", |b| {
        b.iter(|| {
            p.get_derivatives(&mut dx).unwrap();
            black_box(dx[5])
        })
    });
    let mut t = 0.0;
    g.bench_function("me_rhs_evaluation", |b| {
        b.iter(|| {
            t += 1e-6;
            p.set_time(t).unwrap();
            p.set_continuous_states(black_box(&x)).unwrap();
            p.get_derivatives(&mut dx).unwrap();
            black_box(dx[12])
        })
    });
    g.bench_function("me_get_event_indicators", |b| {
        b.iter(|| {
            p.get_event_indicators(&mut z).unwrap();
            black_box(z[0])
        })
    });
    g.bench_function("me_event_update", |b| {
        b.iter(|| {
            p.enter_event_mode().unwrap();
            let u = p.new_discrete_states().unwrap();
            p.enter_continuous_time_mode().unwrap();
            black_box(u.states_changed)
        })
    });
    // The unknowns: the derivatives (named der(..)) and the continuous outputs.
    let outputs = ["x", "y", "z", "x_dot", "y_dot", "z_dot", "phi", "theta", "psi", "phi_dot", "theta_dot", "psi_dot"];
    let unknowns: Vec<u32> = Plant::variables()
        .iter()
        .filter(|v| v.name.starts_with("der(") || outputs.contains(&v.name) || ["p", "q", "r"].contains(&v.name))
        .map(|v| v.vr)
        .collect();
    let knowns: Vec<u32> =
        Plant::variables().iter().filter(|v| v.name.starts_with("state_") || v.vr < 15).map(|v| v.vr).collect();
    assert_eq!((unknowns.len(), knowns.len()), (33, 33));
    let mut column = vec![0.0; unknowns.len()];
    g.bench_function("me_directional_derivative", |b| {
        b.iter(|| {
            p.get_directional_derivative(&unknowns, &[vr("state_qx")], &[1.0], &mut column).unwrap();
            black_box(column[4])
        })
    });
    g.bench_function("me_jacobian_33_columns", |b| {
        b.iter(|| {
            for &k in &knowns {
                p.get_directional_derivative(&unknowns, &[k], &[1.0], &mut column).unwrap();
            }
            black_box(column[4])
        })
    });
    let mut c = hovering(false);
    let mut tc = 0.0;
    g.bench_function("cs_do_step_1ms", |b| {
        b.iter(|| {
            c.do_step(tc, 1e-3, true).unwrap();
            tc += 1e-3;
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
