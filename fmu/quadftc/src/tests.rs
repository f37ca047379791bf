//! The binding: its table and XML, and that every output is written.

use super::*;

/// GUI tools show a variable's description on one line of a dialog: every one (the vehicle's
/// too) is at most fmi_core::xml::MAX_DESCRIPTION characters, the rest in its details.
#[test]
fn descriptions_fit_a_dialog() {
    let long: Vec<String> = VARIABLES
        .iter()
        .filter(|v| v.description.chars().count() > fmi_core::xml::MAX_DESCRIPTION)
        .map(|v| format!("{} ({})", v.name, v.description.chars().count()))
        .collect();
    assert!(long.is_empty(), "descriptions too long: {long:?}");
    assert!(VARIABLES.iter().all(|v| !v.description.contains("  ")), "a line break left two spaces");
}

#[test]
fn committed_model_description() {
    let md = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("modelDescription.xml");
    quad_fmu_common::check_committed_model_description::<QuadFtc>(&md);
}

#[test]
fn committed_model_description_fmi3() {
    let md = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("fmi3/modelDescription.xml");
    quad_fmu_common::check_committed_fmi3_model_description::<QuadFtc>(&md);
}

#[test]
fn every_output_is_written() {
    quad_fmu_common::check_every_output_written::<QuadFtc>(|io| {
        io.set_real(V::Z, 1.0);
        io.set_real(V::ZRef, 1.0);
    });
}

#[test]
fn the_vehicle_parameters_come_from_the_model_table() {
    let names: Vec<_> = VARIABLES[V::COUNT..].iter().map(|v| v.name).collect();
    assert_eq!(names, quad_model::VEHICLE_PARAMS.map(|p| p.name));
    assert!(VARIABLES.iter().enumerate().all(|(k, v)| v.vr == k as u32), "value references are dense");
}

/// A controller after a detected total loss of rotor 2 (the spin mode with its tables).
fn flown() -> (QuadFtc, Store) {
    use fmi_core::logging::Logger;
    let mut io = Store::from_starts(&VARIABLES);
    io.set_real(V::Z, 1.0);
    io.set_real(V::ZRef, 1.0);
    let mut logger = Logger::silent(&[]);
    let mut m = QuadFtc::new();
    m.initialize(&mut io, 0.0, &mut Log::new(&mut logger)).unwrap();
    m.do_step(&mut io, 0.0, 0.5, &mut Log::new(&mut logger)).unwrap();
    (m, io)
}

#[test]
fn a_forged_state_is_refused_or_steps_normally_never_hangs() {
    quad_testkit::release_only!();
    use fmi_core::logging::Logger;
    let (m, io) = flown();
    m.validate().unwrap();
    let bytes = postcard::to_allocvec(&m).unwrap();
    let (mut refused, mut stepped) = (0, 0);
    // Every decoded state rebuilds its design (the LQR tables): every 11th offset (release only).
    let stride = 11;
    for off in (0..bytes.len().saturating_sub(8)).step_by(stride) {
        for x in [f64::NAN, -1e300, 1e300] {
            let mut b = bytes.clone();
            b[off..off + 8].copy_from_slice(&x.to_le_bytes());
            let Ok(forged) = postcard::from_bytes::<QuadFtc>(&b) else {
                refused += 1;
                continue;
            };
            if forged.validate().is_err() {
                refused += 1;
                continue;
            }
            // Accepted: it must step within the bound of max_step_ticks, with finite outputs.
            let (mut f, mut io) = (forged, io.clone());
            let mut logger = Logger::silent(&[]);
            let t = std::time::Instant::now();
            let r = f.do_step(&mut io, 0.5, 0.01, &mut Log::new(&mut logger));
            assert!(t.elapsed().as_secs_f64() < 1.0, "offset {off}, {x}: a step took {:?}", t.elapsed());
            if r.is_ok() {
                assert!(VARIABLES.iter().all(|v| !matches!(v.ty, Type::Real { .. }) || io.real(v.vr).is_finite()));
            }
            stepped += 1;
        }
    }
    // (the state holds no tables since the design is rebuilt from the configuration: about a
    // sixth of the forged values land where validation refuses them)
    assert!(refused * 10 >= refused + stepped && stepped > 0, "refused {refused}, stepped {stepped}");
}

#[test]
fn declared_dependencies_hold() {
    quad_testkit::release_only!();
    // Every output depends on every input between steps (direct feedthrough, Model::answer);
    // initial unknowns on every known. The checker has nothing left to perturb: the behaviour is
    // tested in tests/feedthrough.rs.
    let r = fmi2_cs::check::dependencies::<QuadFtc>().unwrap();
    assert!(r.output_pairs == 0 && r.skipped.is_empty(), "{r:?}");
    let md = fmi2_cs::xml::model_description::<QuadFtc>();
    assert!(md.contains("<InitialUnknowns>") && !md.contains("dependencies=\"\""), "ModelStructure declares them");
    let inputs: Vec<String> = VARIABLES
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == fmi_core::Causality::Input)
        .map(|(k, _)| (k + 1).to_string())
        .collect();
    let all = format!("dependencies=\"{}\"", inputs.join(" "));
    let outputs = VARIABLES.iter().filter(|v| v.causality == fmi_core::Causality::Output).count();
    assert_eq!(md.matches(all.as_str()).count(), outputs, "each output lists every input");
}

#[test]
fn at_long_steps_the_rbf_adaptation_keeps_the_damping_the_switching_term_gives_it() {
    // delayed_gains on the default gains: near the sliding surface the RBF adaptation and the
    // switching term make s'' + (Gamma / phi) s' + alpha2 |D|^2 s = 0; where the delay caps Gamma
    // below gamma0, alpha2 goes with the square of the cap (the damping ratio at gamma0 kept).
    let gains_at = |comm_step: f64, motor_tau: f64| {
        let mut io = Store::from_starts(&VARIABLES);
        io.set_real(V::CommStep, comm_step);
        io.set_real(V::MotorTau, motor_tau);
        let cfg = config(&io);
        let g = gains(&io, &cfg);
        assert!(cfg.delayed_attitude());
        (g.att[0], quad_control::delayed_gains(&g.att[0], &cfg, false))
    };
    // A 50 ms lag told at 1 ms steps, or 5 ms steps told no lag: Gamma keeps room above gamma0,
    // the adaptation is the configured one.
    for (h, tau) in [(0.001, 0.05), (0.005, 0.0)] {
        let (k, d) = gains_at(h, tau);
        assert!(d.gamma_max >= k.gamma0 && d.alpha2 == k.alpha2, "{h} s, {tau} s: {d:?}");
    }
    // 10 ms steps: Gamma capped below gamma0, alpha2 scaled by the square of the cap.
    let (k, d) = gains_at(0.01, 0.0);
    assert!(d.gamma_max > 0.0 && d.gamma_max < k.gamma0, "{d:?}");
    let zeta = |g: &AsmcGains, gamma: f64| gamma / g.phi / (2.0 * g.alpha2.sqrt());
    assert!((zeta(&d, d.gamma_max) - zeta(&k, k.gamma0)).abs() < 1e-9 * zeta(&k, k.gamma0), "{d:?}");
    // 20 ms steps: c takes the whole delay margin, no switching term is left, and no adaptation.
    let (_, d) = gains_at(0.02, 0.0);
    assert!(d.gamma_max == 0.0 && d.alpha2 == 0.0, "{d:?}");
}

/// The mode parameters are enumerations: FMI 3.0 reads and writes them with fmi3GetInt64 and
/// fmi3SetInt64 (and refuses fmi3GetInt32), FMI 2.0 with fmi2GetInteger; a value outside the
/// items is refused in both (each refusal on an instance of its own: an error ends one).
#[test]
fn enumerations_are_int64_in_fmi3_and_integer_in_fmi2() {
    let token = fmi3_cs::instance::instantiation_token::<QuadFtc>();
    let fresh3 = || {
        let mut i = fmi3_cs::Instance::<QuadFtc>::with_logger("c", &token, false, |_| {}).unwrap();
        i.enter_initialization_mode(None, 0.0, None).unwrap();
        i
    };
    let (mode, rotor) = ([V::FtcModeP as u32], [V::FailedRotor as u32]);
    let mut i3 = fresh3();
    let mut x = [0i64];
    i3.get_int64(&mode, &mut x).unwrap();
    assert_eq!(x, [2]);
    i3.set_int64(&mode, &[1]).unwrap();
    i3.get_int64(&mode, &mut x).unwrap();
    assert_eq!(x, [1]);
    // An Integer that is no enumeration stays an Int32.
    i3.get_int32(&rotor, &mut [0]).unwrap();
    i3.exit_initialization_mode().unwrap();
    i3.get_int64(&[V::FtcState as u32], &mut x).unwrap();
    assert_eq!(x, [0]);
    assert!(fresh3().get_int32(&mode, &mut [0]).is_err());
    assert!(fresh3().set_int32(&mode, &[1]).is_err());
    assert!(fresh3().set_int64(&mode, &[3]).is_err());
    assert!(fresh3().set_int64(&mode, &[i64::from(i32::MAX) + 1]).is_err());
    assert!(fresh3().get_int64(&rotor, &mut x).is_err());

    let guid = fmi2_cs::guid_of::<QuadFtc>();
    let fresh2 = || {
        let mut i = fmi2_cs::Instance::<QuadFtc>::instantiate("c", &guid, None, false, |_| {}).unwrap();
        i.setup_experiment(None, 0.0, None).unwrap();
        i.enter_initialization_mode().unwrap();
        i
    };
    let mut y = [0i32];
    fresh2().get_integer(&mode, &mut y).unwrap();
    assert_eq!(y, [2]);
    fresh2().set_integer(&mode, &[0]).unwrap();
    assert!(fresh2().set_integer(&mode, &[3]).is_err());
}

#[test]
fn the_papers_law_with_physical_rotors_is_warned_of_once() {
    let warnings = |mode: i32, limits: bool| {
        let lines = std::sync::Arc::new(std::sync::Mutex::new(Vec::<String>::new()));
        let sink = lines.clone();
        let mut i =
            fmi2_cs::Instance::<QuadFtc>::instantiate("c", &fmi2_cs::guid_of::<QuadFtc>(), None, true, move |m| {
                if m.level == fmi_core::logging::Level::Warning {
                    sink.lock().unwrap().push(m.message.to_string())
                }
            })
            .unwrap();
        i.setup_experiment(None, 0.0, None).unwrap();
        i.enter_initialization_mode().unwrap();
        i.set_integer(&[V::FtcModeP as u32], &[mode]).unwrap();
        i.set_boolean(&[V::ThrustLimits as u32], &[limits]).unwrap();
        // initialize runs again for each getter after a setter
        for z in [0.5, 1.0] {
            i.set_real(&[V::Z as u32], &[z]).unwrap();
            i.get_real(&[V::FCmd1 as u32], &mut [0.0]).unwrap();
        }
        i.exit_initialization_mode().unwrap();
        let w = lines.lock().unwrap().clone();
        w
    };
    let w = warnings(1, true);
    assert_eq!(w.len(), 1, "{w:?}");
    assert!(w[0].contains("fmi2ExitInitializationMode") || w[0].contains("fmi2GetReal"), "{w:?}");
    assert!(w[0].contains("ftc_mode = 1") && w[0].contains("thrust_limits = false"), "{w:?}");
    // The paper's setting, and the physical law with physical rotors, say nothing.
    assert!(warnings(1, false).is_empty());
    assert!(warnings(2, true).is_empty());
}
