//! The FMI 3.0 runtime through its safe API on the test model: the call sequence, bad input,
//! FMU states, the equality of the FMI 2.0 and 3.0 interfaces, and the FMI 3.0 XML.

use std::sync::{Arc, Mutex};

use fmi3_cs::{instantiation_token, time_vr, Instance, Shared, State};
use fmi_core::testmodel::{TestModel, V};

type Log = Arc<Mutex<Vec<String>>>;

fn instance() -> (Instance<TestModel>, Log) {
    let log: Log = Arc::default();
    let l = log.clone();
    let inst = Instance::<TestModel>::with_logger("t", &instantiation_token::<TestModel>(), false, move |m| {
        l.lock().unwrap().push(m.message.to_string())
    })
    .unwrap();
    (inst, log)
}

fn last(log: &Log) -> String {
    log.lock().unwrap().last().cloned().unwrap_or_default()
}

#[test]
fn the_life_cycle_and_illegal_calls() {
    let (mut i, log) = instance();
    assert_eq!(i.state(), State::Instantiated);
    // Getters are not allowed before Initialization Mode in FMI 3.0.
    let mut y = [0.0];
    assert!(i.get_float64(&[V::Y as u32], &mut y).is_err());
    assert_eq!(last(&log), "fmi3GetFloat64: illegal call in state Instantiated");
    assert_eq!(i.state(), State::Error);
    i.reset().unwrap();
    assert_eq!(i.state(), State::Instantiated);
    i.set_float64(&[V::X0 as u32], &[2.0]).unwrap();
    i.enter_initialization_mode(None, 1.0, Some(3.0)).unwrap();
    assert_eq!(i.state(), State::InitializationMode);
    i.get_float64(&[V::Y as u32, time_vr::<TestModel>()], &mut [0.0; 2]).unwrap();
    assert!(i.do_step(1.0, 0.5, true).is_err(), "DoStep in Initialization Mode");
    assert_eq!(i.state(), State::Error);
    i.reset().unwrap();
    i.set_float64(&[V::X0 as u32], &[2.0]).unwrap();
    i.enter_initialization_mode(None, 1.0, Some(3.0)).unwrap();
    i.exit_initialization_mode().unwrap();
    assert_eq!(i.state(), State::StepMode);
    i.set_float64(&[V::U as u32], &[4.0]).unwrap();
    let r = i.do_step(1.0, 0.5, true).unwrap();
    assert_eq!((r.event_handling_needed, r.terminate_simulation, r.early_return), (false, false, false));
    assert_eq!(r.last_successful_time, 1.5);
    let mut v = [0.0; 2];
    i.get_float64(&[V::Y as u32, time_vr::<TestModel>()], &mut v).unwrap();
    assert_eq!(v, [4.0, 1.5]);
    // A fixed parameter after initialization, the independent variable, a wrong type.
    assert!(i.set_float64(&[V::X0 as u32], &[1.0]).is_err());
    assert!(
        last(&log).starts_with("fmi3SetFloat64: variable x0 (value reference 2) is a fixed parameter"),
        "{}",
        last(&log)
    );
    i.reset().unwrap();
    assert!(i.set_float64(&[time_vr::<TestModel>()], &[1.0]).is_err());
    assert!(last(&log).contains("independent variable"));
    i.reset().unwrap();
    assert!(i.set_int32(&[V::U as u32], &[1]).is_err());
    assert_eq!(last(&log), "fmi3SetInt32: value reference 0 (u) is a Float64, not a Int32");
    i.reset().unwrap();
    assert!(i.set_float64(&[99], &[1.0]).is_err());
    assert_eq!(last(&log), "fmi3SetFloat64: value reference 99 is unknown");
    i.reset().unwrap();
    assert!(i.set_float64(&[V::U as u32, V::K as u32], &[1.0]).is_err(), "nValues != nValueReferences");
    i.reset().unwrap();
    // Terminate: only from Step Mode; then getters, no more steps.
    i.enter_initialization_mode(None, 0.0, None).unwrap();
    assert!(i.terminate().is_err());
    i.reset().unwrap();
    i.enter_initialization_mode(None, 0.0, None).unwrap();
    i.exit_initialization_mode().unwrap();
    i.do_step(0.0, 0.1, true).unwrap();
    i.terminate().unwrap();
    assert_eq!(i.state(), State::Terminated);
    i.get_int32(&[V::NSteps as u32], &mut [0]).unwrap();
    assert!(i.do_step(0.1, 0.1, true).is_err());
}

#[test]
fn instantiation_checks_the_token_and_the_capabilities() {
    let sink = || Arc::new(|_: &fmi_core::LogMessage| {});
    let token = instantiation_token::<TestModel>();
    assert!(Instance::<TestModel>::instantiate("t", "{bad}", None, false, false, &[], sink()).is_err());
    assert!(Instance::<TestModel>::instantiate("", &token, None, false, false, &[], sink()).is_err());
    let e = Instance::<TestModel>::instantiate("t", &token, None, false, true, &[], sink()).err().unwrap();
    assert!(e.message.contains("hasEventMode = false"));
    assert!(Instance::<TestModel>::instantiate("t", &token, None, false, false, &[3], sink()).is_err());
    assert!(Instance::<TestModel>::instantiate("t", &token, Some("/r/"), false, false, &[], sink()).is_ok());
}

#[test]
fn a_failed_step_and_a_panic_are_errors_and_a_state_recovers() {
    let (mut i, log) = instance();
    i.set_float64(&[V::PanicAt as u32], &[0.25]).unwrap();
    i.enter_initialization_mode(None, 0.0, None).unwrap();
    i.exit_initialization_mode().unwrap();
    i.set_float64(&[V::U as u32], &[1.0]).unwrap();
    let s = i.get_fmu_state(None).unwrap();
    i.do_step(0.0, 0.1, false).unwrap();
    assert!(i.do_step(0.1, 0.2, false).is_err());
    assert!(last(&log).starts_with("fmi3DoStep: internal error (caught panic"), "{}", last(&log));
    assert_eq!(i.state(), State::Error);
    assert!(i.get_fmu_state(None).is_err(), "no FMU state of an instance in error");
    i.set_fmu_state(s).unwrap();
    assert_eq!(i.state(), State::StepMode);
    assert_eq!(i.time(), 0.0);
    i.do_step(0.0, 0.1, false).unwrap();
    i.free_fmu_state(Some(s)).unwrap();
    assert!(i.set_fmu_state(s).is_err(), "a freed state");
    assert!(i.set_fmu_state(0).is_err());
    assert_eq!(last(&log), "fmi3SetFMUState: FMUState is NULL");
}

#[test]
fn serialized_states_round_trip_and_restore_in_another_instance() {
    let (mut a, _) = instance();
    a.enter_initialization_mode(None, 0.0, None).unwrap();
    a.exit_initialization_mode().unwrap();
    a.set_float64(&[V::U as u32], &[3.0]).unwrap();
    a.do_step(0.0, 0.5, false).unwrap();
    let s = a.get_fmu_state(None).unwrap();
    let bytes = a.serialize_fmu_state(s).unwrap();
    assert_eq!(a.serialized_fmu_state_size(s).unwrap(), bytes.len());
    a.do_step(0.5, 0.5, false).unwrap();
    let mut y_a = [0.0];
    a.get_float64(&[V::Y as u32], &mut y_a).unwrap();

    let (mut b, _) = instance();
    let t = b.deserialize_fmu_state(&bytes).unwrap();
    b.set_fmu_state(t).unwrap();
    assert_eq!(b.state(), State::StepMode);
    b.do_step(0.5, 0.5, false).unwrap();
    let mut y_b = [0.0];
    b.get_float64(&[V::Y as u32], &mut y_b).unwrap();
    assert_eq!(y_a[0].to_bits(), y_b[0].to_bits());
    let mut bad = bytes.clone();
    *bad.last_mut().unwrap() ^= 1;
    assert!(b.deserialize_fmu_state(&bad).is_err(), "corrupted bytes");
    b.reset().unwrap();
    assert!(b.deserialize_fmu_state(&bytes[..bytes.len() - 1]).is_err(), "truncated bytes");
}

#[test]
fn debug_logging_and_model_messages() {
    let (mut i, log) = instance();
    assert!(i.set_debug_logging(true, &["nope"]).is_err());
    assert!(last(&log).starts_with("fmi3SetDebugLogging: unknown log category \"nope\""), "{}", last(&log));
    i.reset().unwrap();
    i.set_debug_logging(true, &["testmodel"]).unwrap();
    i.enter_initialization_mode(None, 0.0, None).unwrap();
    i.exit_initialization_mode().unwrap();
    i.do_step(0.0, 0.5, true).unwrap();
    assert_eq!(last(&log), "step 1 to t = 0.5 (100% done of this step)");
    assert_eq!(i.get_string(&[V::LabelOut as u32]).unwrap(), ["hello!"]);
}

#[test]
fn model_description_xml() {
    let xml = fmi3_cs::xml::model_description::<TestModel>();
    let token = instantiation_token::<TestModel>();
    assert!(xml.contains(&format!("fmiVersion=\"3.0\" modelName=\"fmi2testmodel\" instantiationToken=\"{token}\"")));
    for attr in [
        "canHandleVariableCommunicationStepSize=\"true\"",
        "canGetAndSetFMUState=\"true\"",
        "canSerializeFMUState=\"true\"",
        "hasEventMode=\"false\"",
        "providesIntermediateUpdate=\"false\"",
        "canReturnEarlyAfterIntermediateUpdate=\"false\"",
    ] {
        assert!(xml.contains(attr), "{attr}");
    }
    assert!(
        xml.contains(
            "<Float64 name=\"u\" valueReference=\"0\" description=\"Real input, integrated into y\" \
        causality=\"input\" variability=\"continuous\" unit=\"1\" start=\"0\"/>"
        ),
        "{xml}"
    );
    assert!(xml.contains("<Int32 name=\"n_max\" valueReference=\"6\""));
    assert!(xml.contains("<Boolean name=\"b_in\" valueReference=\"7\""));
    assert!(
        xml.contains(
            "<String name=\"label\" valueReference=\"9\" description=\"A String parameter\" \
        causality=\"parameter\" variability=\"fixed\">\n      <Start value=\"hello\"/>\n    </String>"
        ),
        "{xml}"
    );
    assert!(xml.contains(&format!("<Float64 name=\"time\" valueReference=\"{}\"", time_vr::<TestModel>())));
    assert!(xml.contains("causality=\"independent\" variability=\"continuous\" unit=\"s\"/>"));
    // ModelStructure by value reference, dependencies as value references.
    assert!(xml.contains("<Output valueReference=\"3\" dependencies=\"\"/>"));
    assert!(xml.contains("<InitialUnknown valueReference=\"3\" dependencies=\"2\" dependenciesKind=\"constant\"/>"));
    assert!(xml.contains("<InitialUnknown valueReference=\"5\" dependencies=\"4\"/>"));
    assert!(xml.contains("<InitialUnknown valueReference=\"13\" dependencies=\"\"/>"));
    assert!(!xml.contains("ScalarVariable") && !xml.contains("guid="));
}

#[test]
fn the_documentation_page_is_that_of_fmi_3() {
    // The same table as FMI 2.0's page, with the FMI 3.0 identity and type names.
    let page = fmi3_cs::xml::documentation_html::<TestModel>("<p>extra</p>");
    let token = instantiation_token::<TestModel>();
    assert!(page.contains(&format!("FMI 3.0 Co-Simulation, modelIdentifier <code>fmi2testmodel</code>, instantiationToken <code>{token}</code>")), "{page}");
    assert!(page.contains("<p>extra</p>") && page.contains("<td>Float64</td>") && !page.contains("<td>Real</td>"));
    assert_eq!(page.matches("<tr>").count(), 1 + fmi_core::testmodel::TABLE.len());
}

#[test]
fn step_mode_getters_answer_the_inputs_set_since_the_step() {
    // Direct feedthrough through the FMI 3.0 interface: the core's Model::answer, once per set.
    let (mut i, log) = instance();
    i.set_debug_logging(true, &["testmodel"]).unwrap();
    i.enter_initialization_mode(None, 1.0, None).unwrap();
    i.exit_initialization_mode().unwrap();
    i.do_step(1.0, 0.5, true).unwrap();
    i.set_float64(&[V::U as u32], &[4.0]).unwrap();
    let mut y = [0.0];
    i.get_float64(&[V::Y as u32], &mut y).unwrap();
    i.get_float64(&[V::Y as u32], &mut y).unwrap();
    let answers: Vec<String> = log.lock().unwrap().iter().filter(|m| m.contains("answer at")).cloned().collect();
    assert_eq!(answers, ["answer at t = 1.5 with u = 4"]);
}
