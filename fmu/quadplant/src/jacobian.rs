//! The plant's partial derivatives (fmi2GetDirectionalDerivative, fmi3GetDirectionalDerivative
//! and fmi3GetAdjointDerivative, fmi_core::jacobian): the exact Jacobian of the right-hand side
//! and the outputs of quad_plant::sim::me (forward-mode automatic differentiation,
//! `Sim::me_jvp`), and its structure as ModelStructure declares it (docs/model_exchange.md).

use fmi_core::{Interface, ModelError, Store};
use nalgebra::SVector;
use quad_plant::sim::me::{N_INPUTS, N_OUTPUTS, N_STATES};

use crate::{inputs, Plant, DERIVATIVES, STATES, V};

// The inputs' value references are the positions of quad_plant::sim::me's input vector.
const _: () = assert!(
    V::FCmd1 as u32 == 0 && V::Loss1 as u32 == 4 && V::FOffset1 as u32 == 8 && V::WindX as u32 == 12 && N_INPUTS == 15
);

/// The continuous outputs, in the order of `Sim::me_outputs`.
pub(crate) const OUTPUTS: [u32; N_OUTPUTS] = [
    V::X as u32,
    V::Y as u32,
    V::Z as u32,
    V::XDot as u32,
    V::YDot as u32,
    V::ZDot as u32,
    V::Phi as u32,
    V::Theta as u32,
    V::Psi as u32,
    V::PhiDot as u32,
    V::ThetaDot as u32,
    V::PsiDot as u32,
    V::P as u32,
    V::Q as u32,
    V::R as u32,
    V::F1 as u32,
    V::F2 as u32,
    V::F3 as u32,
    V::F4 as u32,
    V::WindAtX as u32,
    V::WindAtY as u32,
    V::WindAtZ as u32,
    V::Airspeed as u32,
];

/// The state k's value reference.
const fn s(k: usize) -> u32 {
    STATES[k]
}

// The structure, from the equations (quad_plant::sim::me; the test
// `the_jacobian_has_the_declared_structure` checks it both ways against the computed
// Jacobian): position' = velocity; velocity' from the thrust (the lag, the commands, losses and
// offsets of every rotor), the attitude, the drag against the airspeed (the velocity, the wind:
// its shear with the altitude, the gust's distance, the wind inputs); the quaternion's from
// itself (its norm) and the body rates; the body rates' from themselves and the thrusts (their
// torques, the rotors' gyroscopic and reaction terms); each lag from itself and its command;
// the gust's distance from the speed through the mean wind.
const VELOCITY: [u32; 28] = [
    s(2),
    s(3),
    s(4),
    s(5),
    s(6),
    s(7),
    s(8),
    s(9),
    s(13),
    s(14),
    s(15),
    s(16),
    s(17),
    0,
    1,
    2,
    3,
    4,
    5,
    6,
    7,
    8,
    9,
    10,
    11,
    12,
    13,
    14,
];
const ATTITUDE: [u32; 7] = [s(6), s(7), s(8), s(9), s(10), s(11), s(12)];
const RATES: [u32; 19] = [s(10), s(11), s(12), s(13), s(14), s(15), s(16), 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11];
const QUATERNION: [u32; 4] = [s(6), s(7), s(8), s(9)];
const GUST: [u32; 4] = [s(2), s(3), s(4), s(5)];

/// The knowns of each derivative, in the order of the states.
pub(crate) static DERIVATIVE_KNOWNS: [&[u32]; N_STATES] = [
    &[s(3)],
    &[s(4)],
    &[s(5)],
    &VELOCITY,
    &VELOCITY,
    &VELOCITY,
    &ATTITUDE,
    &ATTITUDE,
    &ATTITUDE,
    &ATTITUDE,
    &RATES,
    &RATES,
    &RATES,
    &[s(13), 0],
    &[s(14), 1],
    &[s(15), 2],
    &[s(16), 3],
    &GUST,
];

/// The outputs whose knowns are not all the states (the others: position, velocity and body
/// rates on their own state, the angles on the quaternion, their rates on it and the body
/// rates (theta' and psi' not on p), a thrust on its lag, command, loss and offset, the wind at the vehicle on the
/// altitude's shear, the gust and its input, the airspeed on both and the velocity; the
/// impact speed changes at events only).
pub(crate) static OUTPUT_KNOWNS: [(u32, &[u32]); 24] = [
    (V::X as u32, &[s(0)]),
    (V::Y as u32, &[s(1)]),
    (V::Z as u32, &[s(2)]),
    (V::XDot as u32, &[s(3)]),
    (V::YDot as u32, &[s(4)]),
    (V::ZDot as u32, &[s(5)]),
    (V::Phi as u32, &QUATERNION),
    (V::Theta as u32, &QUATERNION),
    (V::Psi as u32, &QUATERNION),
    (V::PhiDot as u32, &ATTITUDE),
    (V::ThetaDot as u32, &[s(6), s(7), s(8), s(9), s(11), s(12)]),
    (V::PsiDot as u32, &[s(6), s(7), s(8), s(9), s(11), s(12)]),
    (V::P as u32, &[s(10)]),
    (V::Q as u32, &[s(11)]),
    (V::R as u32, &[s(12)]),
    (V::F1 as u32, &[s(13), 0, 4, 8]),
    (V::F2 as u32, &[s(14), 1, 5, 9]),
    (V::F3 as u32, &[s(15), 2, 6, 10]),
    (V::F4 as u32, &[s(16), 3, 7, 11]),
    (V::WindAtX as u32, &[s(2), s(17), 12]),
    (V::WindAtY as u32, &[s(2), s(17), 13]),
    (V::WindAtZ as u32, &[s(17), 14]),
    (V::Airspeed as u32, &[s(2), s(3), s(4), s(5), s(17), 12, 13, 14]),
    (V::ImpactSpeed as u32, &[]),
];

impl Plant {
    /// J `seed` (fmi_core's checks done). In Co-Simulation the outputs are those of the last
    /// step, which an input set now does not change (no direct feedthrough): zero.
    pub(crate) fn partials(
        &mut self,
        io: &Store,
        interface: Interface,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
        out: &mut [f64],
    ) -> Result<(), ModelError> {
        let sim = self.sim.as_ref().ok_or("the plant was not initialized")?;
        if interface == Interface::CoSimulation {
            out.fill(0.0);
            return Ok(());
        }
        if !sim.me_rigid() {
            return Err("model = 1 (the paper's eq. 1) has no Model Exchange states".into());
        }
        let (mut dx, mut du) = (SVector::<f64, N_STATES>::zeros(), SVector::<f64, N_INPUTS>::zeros());
        for (&vr, &v) in knowns.iter().zip(seed) {
            match STATES.iter().position(|&x| x == vr) {
                Some(k) => dx[k] += v,
                None => du[vr as usize] += v, // an input (checked): its position
            }
        }
        let (jf, jy) = sim.me_jvp(&self.me, &inputs(io), &dx, &du);
        for (&vr, o) in unknowns.iter().zip(out.iter_mut()) {
            *o = match (DERIVATIVES.iter().position(|&d| d == vr), OUTPUTS.iter().position(|&y| y == vr)) {
                (Some(k), _) => jf[k],
                (None, Some(j)) => jy[j],
                // The impact speed: constant between events.
                (None, None) => 0.0,
            };
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use fmi_core::Shared;
    use rand_chacha::rand_core::SeedableRng;
    use rand_chacha::ChaCha8Rng;
    use rand_distr::{Distribution, Uniform};
    use std::sync::{Arc, Mutex};

    type Fmi2 = fmi2_cs::Instance<Plant>;

    /// Every unknown: the derivatives, then the continuous outputs.
    fn unknowns() -> Vec<u32> {
        DERIVATIVES.iter().chain(OUTPUTS.iter()).copied().collect()
    }
    /// Every known: the states, then the inputs (value references 0..15).
    fn knowns() -> Vec<u32> {
        STATES.iter().copied().chain(0..N_INPUTS as u32).collect()
    }

    /// A plant in Continuous-Time Mode with every continuous effect on (the lag braking slower,
    /// a partial fault acting, both drags, a sheared mean wind, a gust under way), and its log.
    fn model_exchange() -> (Fmi2, Arc<Mutex<Vec<String>>>) {
        model_exchange_with(0.02)
    }

    /// The same with the motors' time constant `tau` (0: no lag), braking at twice it.
    fn model_exchange_with(tau: f64) -> (Fmi2, Arc<Mutex<Vec<String>>>) {
        let lines = Arc::new(Mutex::new(Vec::<String>::new()));
        let sink = lines.clone();
        let mut i = Fmi2::instantiate_model_exchange("p", &fmi2_cs::guid_of::<Plant>(), None, true, move |m| {
            sink.lock().unwrap().push(m.message.to_string())
        })
        .unwrap();
        let set = [
            (V::Z0, 5.0),
            (V::MotorTau, tau),
            (V::MotorTauDown, 2.0 * tau),
            (V::FaultTime, 0.0),
            (V::FaultLoss, 0.4),
            (V::WindSpeed, 6.0),
            (V::WindFrom, 0.7),
            (V::GustAmplitude, 3.0),
            (V::GustLength, 20.0),
            (V::GustHold, 5.0),
            (V::GustFrom, 2.0),
            (V::GustElevation, 0.3),
            (V::RotorDragX, 0.29),
            (V::RotorDragY, 0.29),
            (V::RotorDragZ, 0.57),
            (V::ParasiticDragX, 0.009),
            (V::ParasiticDragY, 0.009),
            (V::ParasiticDragZ, 0.018),
        ];
        for (v, x) in set {
            i.set_real(&[v as u32], &[x]).unwrap();
        }
        i.set_integer(&[V::FaultRotor as u32], &[2]).unwrap();
        i.set_boolean(&[V::WindShear as u32], &[true]).unwrap();
        // An asymmetric body: (Iy - Ix) p q acts on r (zero for the default vehicle).
        let iy = crate::VARIABLES.iter().find(|v| v.name == "Iy").unwrap().vr;
        i.set_real(&[iy], &[9e-3]).unwrap();
        i.setup_experiment(None, 0.0, None).unwrap();
        i.enter_initialization_mode().unwrap();
        i.exit_initialization_mode().unwrap();
        while i.new_discrete_states().unwrap().discrete_states_need_update {}
        i.enter_continuous_time_mode().unwrap();
        (i, lines)
    }

    /// A random point away from the branches (the lag's direction, the rotor limits, the yaw's
    /// wrap, theta = +-90 degrees): states and inputs, set.
    fn random_point(i: &mut Fmi2, rng: &mut ChaCha8Rng, lag: bool) -> Vec<f64> {
        let mut r = |a: f64, b: f64| Uniform::new(a, b).unwrap().sample(&mut *rng);
        loop {
            let mut x = [0.0; N_STATES];
            for k in 0..3 {
                x[k] = r(-5.0, 5.0);
                x[3 + k] = r(-8.0, 8.0);
                x[10 + k] = r(-3.0, 3.0);
            }
            x[2] = r(1.0, 40.0);
            let q = nalgebra::UnitQuaternion::from_euler_angles(r(-1.0, 1.0), r(-1.2, 1.2), r(-3.0, 3.0));
            let n = r(0.97, 1.03);
            let c = q.coords;
            (x[6], x[7], x[8], x[9]) = (n * c[3], n * c[0], n * c[1], n * c[2]);
            x[17] = r(0.0, 60.0);
            let mut u = [0.0; N_INPUTS];
            for k in 0..4 {
                x[13 + k] = r(0.1, 3.9);
                (u[k], u[4 + k], u[8 + k]) = (r(0.1, 3.9), r(0.0, 0.5), r(0.0, 0.2));
            }
            for w in &mut u[12..] {
                *w = r(-3.0, 3.0);
            }
            // Rotor 2 carries the scheduled loss of 0.4 on top of its input.
            let eff = |k: usize| if lag { x[13 + k] } else { u[k] };
            let raw = |k: usize| (1.0 - u[4 + k]) * if k == 1 { 0.6 } else { 1.0 } * eff(k) - u[8 + k];
            if (0..4).all(|k| (u[k] - x[13 + k]).abs() > 0.05 && raw(k) > 0.02 && raw(k) < 3.9) {
                i.set_continuous_states(&x).unwrap();
                i.set_real(&(0..N_INPUTS as u32).collect::<Vec<_>>(), &u).unwrap();
                return x.iter().chain(u.iter()).copied().collect();
            }
        }
    }

    /// The unknowns' values at the point `p` (states then inputs), set.
    fn values(i: &mut Fmi2, p: &[f64]) -> Vec<f64> {
        i.set_continuous_states(&p[..N_STATES]).unwrap();
        i.set_real(&(0..N_INPUTS as u32).collect::<Vec<_>>(), &p[N_STATES..]).unwrap();
        let mut dx = [0.0; N_STATES];
        i.get_derivatives(&mut dx).unwrap();
        let mut y = [0.0; N_OUTPUTS];
        i.get_real(&OUTPUTS, &mut y).unwrap();
        dx.iter().chain(y.iter()).copied().collect()
    }

    #[test]
    fn directional_derivatives_match_central_differences_at_100_random_points() {
        let mut rng = ChaCha8Rng::seed_from_u64(2);
        let (unknowns, knowns) = (unknowns(), knowns());
        let mut seen = vec![vec![false; knowns.len()]; unknowns.len()];
        // Half with the motor lag, half without (the commands act directly).
        for case in 0..100 {
            let lag = case % 2 == 0;
            let (mut i, _) = model_exchange_with(if lag { 0.02 } else { 0.0 });
            let p = random_point(&mut i, &mut rng, lag);
            for (j, &known) in knowns.iter().enumerate() {
                let mut ad = vec![0.0; unknowns.len()];
                i.get_directional_derivative(&unknowns, &[known], &[1.0], &mut ad).unwrap();
                let h = 1e-6 * p[j].abs().max(1.0);
                let (mut up, mut down) = (p.clone(), p.clone());
                up[j] += h;
                down[j] -= h;
                let (a, b) = (values(&mut i, &up), values(&mut i, &down));
                values(&mut i, &p);
                let fd: Vec<f64> = a.iter().zip(&b).map(|(a, b)| (a - b) / (2.0 * h)).collect();
                let scale = fd.iter().fold(1.0f64, |m, v| m.max(v.abs()));
                for (k, (d, f)) in ad.iter().zip(&fd).enumerate() {
                    assert!((d - f).abs() <= 1e-6 * scale, "case {case}: d {} / d {}: {d} vs {f}", unknowns[k], known);
                    seen[k][j] |= *d != 0.0;
                }
            }
        }
        // The structure ModelStructure declares is the computed one, both ways: no entry outside
        // it, and every declared dependency non-zero somewhere (with the lag or without).
        for (k, &unknown) in unknowns.iter().enumerate() {
            let declared = match DERIVATIVES.iter().position(|&d| d == unknown) {
                Some(s) => DERIVATIVE_KNOWNS[s],
                None => OUTPUT_KNOWNS.iter().find(|(o, _)| *o == unknown).unwrap().1,
            };
            for (j, &known) in knowns.iter().enumerate() {
                assert_eq!(seen[k][j], declared.contains(&known), "d {unknown} / d {known}: declared {declared:?}");
            }
        }
    }

    #[test]
    fn the_fmi3_adjoint_is_the_transposed_directional_derivative() {
        let (mut i2, _) = model_exchange();
        let p = random_point(&mut i2, &mut ChaCha8Rng::seed_from_u64(3), true);
        let token = fmi3_cs::instantiation_token::<Plant>();
        let mut i3 =
            fmi3_cs::Instance::<Plant>::instantiate_model_exchange("p", &token, None, false, Arc::new(|_| {})).unwrap();
        let mut set = |i: &mut fmi3_cs::Instance<Plant>, vrs: &[u32]| {
            let mut v = vec![0.0; vrs.len()];
            i2.get_real(vrs, &mut v).unwrap();
            i.set_float64(vrs, &v).unwrap();
        };
        let params: Vec<u32> = crate::VARIABLES
            .iter()
            .filter(|v| v.causality == fmi_core::Causality::Parameter && matches!(v.ty, fmi_core::Type::Real { .. }))
            .map(|v| v.vr)
            .collect();
        set(&mut i3, &params);
        i3.set_int32(&[V::FaultRotor as u32], &[2]).unwrap();
        i3.set_boolean(&[V::WindShear as u32], &[true]).unwrap();
        i3.enter_initialization_mode(None, 0.0, None).unwrap();
        i3.exit_initialization_mode().unwrap();
        while i3.update_discrete_states().unwrap().discrete_states_need_update {}
        i3.enter_continuous_time_mode().unwrap();
        i3.set_continuous_states(&p[..N_STATES]).unwrap();
        i3.set_float64(&(0..N_INPUTS as u32).collect::<Vec<_>>(), &p[N_STATES..]).unwrap();
        let (unknowns, knowns) = (unknowns(), knowns());
        let w: Vec<f64> = (0..unknowns.len()).map(|k| ((k * 7919) % 13) as f64 - 6.0).collect();
        let mut adjoint = vec![0.0; knowns.len()];
        i3.partial_derivatives(true, &unknowns, &knowns, &w, &mut adjoint).unwrap();
        for (j, &known) in knowns.iter().enumerate() {
            let (mut col2, mut col3) = (vec![0.0; unknowns.len()], vec![0.0; unknowns.len()]);
            i2.get_directional_derivative(&unknowns, &[known], &[1.0], &mut col2).unwrap();
            i3.partial_derivatives(false, &unknowns, &[known], &[1.0], &mut col3).unwrap();
            assert_eq!(col2, col3, "FMI 2.0 and 3.0 agree to the bit");
            let dot: f64 = w.iter().zip(&col2).map(|(a, b)| a * b).sum();
            assert!((adjoint[j] - dot).abs() <= 1e-12 * dot.abs().max(1.0), "known {known}: {} vs {dot}", adjoint[j]);
        }
        assert!(adjoint.iter().filter(|a| **a != 0.0).count() > 20);
    }

    #[test]
    fn bad_arguments_are_errors_that_name_them() {
        let (mut i, lines) = model_exchange();
        let mut out = [0.0];
        let cases: [(&[u32], &[u32], f64, &str); 5] = [
            (&[9999], &[STATES[0]], 1.0, "unknowns[0] = 9999 is not a value reference"),
            (
                &[DERIVATIVES[3]],
                &[V::FMax as u32],
                1.0,
                "knowns[0] = 42 (F_max) is not a Real input or continuous state",
            ),
            (&[V::OnGround as u32], &[STATES[0]], 1.0, "(on_ground) is not a Real output or state derivative"),
            (&[STATES[2]], &[STATES[0]], 1.0, "(state_z) is not a Real output or state derivative"),
            (&[DERIVATIVES[3]], &[STATES[0]], f64::NAN, "seed[0] = NaN is not finite"),
        ];
        for (u, k, s, want) in cases {
            let (mut i, lines) = model_exchange();
            assert!(i.get_directional_derivative(u, k, &[s], &mut out).is_err());
            let log = lines.lock().unwrap().join("\n");
            assert!(log.contains("fmi2GetDirectionalDerivative") && log.contains(want), "{want}: {log}");
        }
        // F_max's value reference in the message above: the table's.
        assert_eq!(V::FMax as u32, 42);
        // A wrong count is an error too (the C layer passes the lengths it is given).
        assert!(i.get_directional_derivative(&[DERIVATIVES[3]], &[STATES[0], STATES[1]], &[1.0], &mut out).is_err());
        assert!(lines.lock().unwrap().join("\n").contains("the seed has 1 values, but nKnowns = 2"));
    }

    #[test]
    fn in_co_simulation_an_input_set_now_changes_no_output() {
        let mut i = Fmi2::instantiate("p", &fmi2_cs::guid_of::<Plant>(), None, true, |_| {}).unwrap();
        i.set_real(&[V::Z0 as u32, V::MotorTau as u32], &[2.0, 0.0]).unwrap();
        i.setup_experiment(None, 0.0, None).unwrap();
        i.enter_initialization_mode().unwrap();
        i.exit_initialization_mode().unwrap();
        i.set_real(&[0, 1, 2, 3], &[1.7, 1.5, 1.6, 1.4]).unwrap();
        i.do_step(0.0, 1e-3, true).unwrap();
        let inputs: Vec<u32> = (0..N_INPUTS as u32).collect();
        let mut before = [0.0; N_OUTPUTS];
        i.get_real(&OUTPUTS, &mut before).unwrap();
        let mut j = [1.0; N_OUTPUTS];
        i.get_directional_derivative(&OUTPUTS, &inputs, &[1.0; N_INPUTS], &mut j).unwrap();
        assert_eq!(j, [0.0; N_OUTPUTS]);
        // Central differences agree: the inputs act from the next step on.
        i.set_real(&inputs, &[0.5; N_INPUTS]).unwrap();
        let mut after = [0.0; N_OUTPUTS];
        i.get_real(&OUTPUTS, &mut after).unwrap();
        assert_eq!(before, after);
        // A derivative is no unknown of Co-Simulation's output function.
        assert!(i.get_directional_derivative(&[DERIVATIVES[0]], &[0], &[1.0], &mut [0.0]).is_err());
    }
}
