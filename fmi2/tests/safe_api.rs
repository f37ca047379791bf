//! The runtime through its safe API (fmi2_cs::Instance), on the test model: the same code the C
//! symbols run, without raw pointers. Statuses, values and log lines are asserted.

use std::sync::{Arc, Mutex};

use fmi2_cs::instance::{MAX_STEP_SIZE, MAX_TIME};
use fmi2_cs::states::State;
use fmi2_cs::{guid_of, Instance, Level, Reply, Shared};
use fmi_core::testmodel::{TestModel, V};

type Lines = Arc<Mutex<Vec<(Level, String)>>>;

fn instance(name: &str) -> (Instance<TestModel>, Lines) {
    let lines: Lines = Arc::default();
    let l = lines.clone();
    let inst = Instance::<TestModel>::instantiate(name, &guid_of::<TestModel>(), None, false, move |m| {
        l.lock().unwrap().push((m.level, m.message.to_string()));
    })
    .expect("instantiate");
    (inst, lines)
}

fn stepping(start: f64) -> (Instance<TestModel>, Lines) {
    let (mut i, l) = instance("t");
    i.setup_experiment(None, start, None).unwrap();
    i.enter_initialization_mode().unwrap();
    i.exit_initialization_mode().unwrap();
    (i, l)
}

fn last_error(l: &Lines) -> String {
    l.lock().unwrap().iter().rev().find(|(lv, _)| *lv == Level::Error).map(|(_, m)| m.clone()).unwrap_or_default()
}

fn real(i: &mut Instance<TestModel>, v: V) -> f64 {
    let mut x = [0.0];
    i.get_real(&[v as u32], &mut x).unwrap();
    x[0]
}

#[test]
fn a_whole_experiment_with_every_value_type() {
    let (mut i, l) = instance("t");
    i.set_debug_logging(true, &["logEvents"]).unwrap();
    assert!(i.set_debug_logging(true, &["noSuchCategory"]).unwrap_err().message.contains("noSuchCategory"));
    i.reset().unwrap();
    i.set_string(&[V::Label as u32], &["quad%s"]).unwrap();
    i.set_integer(&[V::NIn as u32], &[21]).unwrap();
    i.set_boolean(&[V::BIn as u32], &[true]).unwrap();
    i.set_real(&[V::X0 as u32], &[2.5]).unwrap();
    i.setup_experiment(Some(1e-6), 0.0, Some(10.0)).unwrap();
    i.enter_initialization_mode().unwrap();
    assert_eq!(i.get_string(&[V::LabelOut as u32]).unwrap(), ["quad%s!"]);
    let (mut n, mut b) = ([0], [true]);
    i.get_integer(&[V::NSteps as u32], &mut n).unwrap();
    i.get_boolean(&[V::BOut as u32], &mut b).unwrap();
    assert_eq!((n[0], b[0], real(&mut i, V::Y)), (42, false, 2.5));
    i.exit_initialization_mode().unwrap();
    i.set_real(&[V::U as u32, V::K as u32], &[2.0, 3.0]).unwrap();
    i.do_step(0.0, 0.5, true).unwrap();
    assert_eq!(real(&mut i, V::Y), 2.5 + 3.0 * 2.0 * 0.5);
    assert_eq!(i.get_real_status(2).unwrap(), Reply::Value(0.5));
    assert_eq!(i.get_boolean_status(3).unwrap(), Reply::Value(false));
    assert_eq!(i.get_status(0).unwrap(), Reply::Discard);
    i.terminate().unwrap();
    assert_eq!(i.state(), State::Terminated);
    assert!(l.lock().unwrap().iter().any(|(_, m)| m.contains("initialized at t = 0")));
}

#[test]
fn model_answer_runs_before_a_getter_once_per_set_of_inputs_between_steps() {
    let (mut i, lines) = instance("t");
    i.set_debug_logging(true, &["testmodel"]).unwrap();
    let answers = |l: &Lines| l.lock().unwrap().iter().filter(|(_, m)| m.contains("answer at")).count();
    i.setup_experiment(None, 0.0, None).unwrap();
    i.enter_initialization_mode().unwrap();
    i.set_real(&[V::U as u32], &[1.0]).unwrap();
    let _ = real(&mut i, V::Y);
    i.exit_initialization_mode().unwrap();
    assert_eq!(answers(&lines), 0, "initialize() answers the inputs of Initialization Mode");
    let _ = real(&mut i, V::Y);
    i.set_real(&[V::K as u32], &[2.0]).unwrap();
    let _ = real(&mut i, V::Y);
    assert_eq!(answers(&lines), 0, "no input set, or a parameter only");
    i.set_real(&[V::U as u32], &[3.0]).unwrap();
    assert_eq!(answers(&lines), 0, "a setter does not answer: the getter does");
    let _ = real(&mut i, V::Y);
    let _ = real(&mut i, V::Y);
    assert_eq!(answers(&lines), 1, "once for the inputs set");
    i.set_real(&[V::U as u32], &[4.0]).unwrap();
    let mut b = [false];
    i.get_boolean(&[V::BOut as u32], &mut b).unwrap();
    assert_eq!(answers(&lines), 2, "again for inputs set again, from any getter");
    assert!(lines.lock().unwrap().iter().any(|(_, m)| m.contains("answer at t = 0 with u = 4")));
    i.set_real(&[V::U as u32], &[5.0]).unwrap();
    i.do_step(0.0, 0.1, true).unwrap();
    let _ = real(&mut i, V::Y);
    assert_eq!(answers(&lines), 2, "fmi2DoStep takes inputs not answered as they are");
}

#[test]
fn an_illegal_call_is_an_error_that_names_the_state_and_only_reset_recovers() {
    let (mut i, l) = instance("t");
    let e = i.do_step(0.0, 0.1, true).unwrap_err();
    assert_eq!(e.function, "fmi2DoStep");
    assert_eq!(e.message, "illegal call in state instantiated");
    assert_eq!(last_error(&l), "fmi2DoStep: illegal call in state instantiated");
    assert_eq!(i.state(), State::Error);
    assert!(i.setup_experiment(None, 0.0, None).is_err());
    i.reset().unwrap();
    assert_eq!(i.state(), State::Instantiated);
    i.setup_experiment(None, 0.0, None).unwrap();
}

#[test]
fn a_wrong_guid_or_empty_name_fails_instantiation_with_a_log_line() {
    let lines: Lines = Arc::default();
    let l = lines.clone();
    let r = Instance::<TestModel>::instantiate("t", "{nope}", None, false, move |m| {
        l.lock().unwrap().push((m.level, m.message.to_string()))
    });
    let e = r.err().expect("a wrong GUID is refused");
    assert!(e.message.contains("fmuGUID is \"{nope}\""), "{e}");
    assert!(last_error(&lines).starts_with("fmi2Instantiate: fmuGUID"));
    assert!(Instance::<TestModel>::instantiate("", &guid_of::<TestModel>(), None, false, |_| {}).is_err());
}

#[test]
fn bad_values_change_nothing_and_are_logged_with_the_variable() {
    let (mut i, l) = stepping(0.0);
    let e = i.set_real(&[V::K as u32, V::U as u32], &[5.0, f64::NAN]).unwrap_err();
    assert!(e.message.contains("variable u (value reference 0): the value NaN is not finite"), "{e}");
    assert!(last_error(&l).starts_with("fmi2SetReal: variable u"));
    i.reset().unwrap();
    assert!(i.set_real(&[V::X0 as u32], &[1e9]).unwrap_err().message.contains("outside [-1000000, 1000000]"));
    i.reset().unwrap();
    assert!(i.set_integer(&[V::NMax as u32], &[101]).unwrap_err().message.contains("outside [0, 100]"));
    i.reset().unwrap();
    let e = i.set_real(&[999], &[1.0]).unwrap_err();
    assert_eq!(e.message, "value reference 999 is unknown");
    i.reset().unwrap();
    assert!(i.set_real(&[V::Y as u32], &[1.0]).unwrap_err().message.contains("is an output"));
    i.reset().unwrap();
    assert!(i.set_real(&[V::U as u32], &[1.0, 2.0]).unwrap_err().message.contains("1 value references but 2"));
    i.reset().unwrap();
    assert!(i.set_string(&[V::Label as u32], &["a\0b"]).unwrap_err().message.contains("NUL"));
    // k was not set by the failed call above: the step integrates with k = 1.
    let (mut j, _) = stepping(0.0);
    assert!(j.set_real(&[V::K as u32, V::U as u32], &[5.0, f64::INFINITY]).is_err());
    j.reset().unwrap();
    j.setup_experiment(None, 0.0, None).unwrap();
    j.enter_initialization_mode().unwrap();
    j.exit_initialization_mode().unwrap();
    j.set_real(&[V::U as u32], &[1.0]).unwrap();
    j.do_step(0.0, 1.0, true).unwrap();
    assert_eq!(real(&mut j, V::Y), 1.0);
}

#[test]
fn a_panic_in_the_model_is_caught_and_logged() {
    let (mut i, l) = instance("t");
    i.set_real(&[V::PanicAt as u32], &[0.3]).unwrap();
    i.setup_experiment(None, 0.0, None).unwrap();
    i.enter_initialization_mode().unwrap();
    i.exit_initialization_mode().unwrap();
    i.do_step(0.0, 0.2, true).unwrap();
    let e = i.do_step(0.2, 0.2, true).unwrap_err();
    assert!(e.message.contains("caught panic: test model asked to panic"), "{e}");
    assert!(last_error(&l).contains("caught panic"));
    assert_eq!(i.state(), State::Error);
    i.reset().unwrap();
}

#[test]
fn setup_experiment_refuses_non_finite_and_absurd_times_before_any_change() {
    let (mut i, l) = instance("t");
    for (tol, start, stop, what) in [
        (None, f64::NAN, None, "startTime = NaN"),
        (None, f64::INFINITY, None, "startTime = inf"),
        (None, 2.0 * MAX_TIME, None, "startTime = 2e12"),
        (None, 0.0, Some(f64::NAN), "stopTime = NaN"),
        (None, 0.0, Some(-1.0), "stopTime = -1"),
        (None, 0.0, Some(1e13), "stopTime = 1e13"),
        (Some(f64::NAN), 0.0, None, "tolerance = NaN"),
        (Some(-1.0), 0.0, None, "tolerance = -1"),
    ] {
        let e = i.setup_experiment(tol, start, stop).unwrap_err();
        assert!(e.message.starts_with(what), "{what}: {e}");
        assert!(last_error(&l).starts_with(&format!("fmi2SetupExperiment: {what}")));
        assert_eq!(i.time(), 0.0, "nothing changed");
        i.reset().unwrap();
    }
    i.setup_experiment(None, -MAX_TIME, Some(MAX_TIME)).unwrap();
}

#[test]
fn do_step_refuses_bad_arguments_before_any_work() {
    let cases: [(f64, f64, &str); 9] = [
        (f64::NAN, 0.1, "currentCommunicationPoint = NaN"),
        (f64::INFINITY, 0.1, "currentCommunicationPoint = inf"),
        (2e12, 0.1, "currentCommunicationPoint = 2e12 is not"),
        (0.0, f64::NAN, "communicationStepSize = NaN"),
        (0.0, 0.0, "communicationStepSize = 0 must be finite and > 0"),
        (0.0, -0.1, "communicationStepSize = -0.1"),
        (0.0, f64::INFINITY, "communicationStepSize = inf"),
        (0.0, 2.0 * MAX_STEP_SIZE, "communicationStepSize = 2000000 exceeds"),
        (0.5, 0.1, "currentCommunicationPoint = 0.5, but the FMU is at t = 0"),
    ];
    for (tc, h, what) in cases {
        let (mut i, l) = stepping(0.0);
        i.set_real(&[V::U as u32], &[1.0]).unwrap();
        let e = i.do_step(tc, h, true).unwrap_err();
        assert!(e.message.starts_with(what), "{what}: {e}");
        assert!(last_error(&l).starts_with(&format!("fmi2DoStep: {what}")));
        // Nothing ran: the model's step counter is untouched, and time stays.
        assert_eq!(i.time(), 0.0);
        assert_eq!(i.store().integer(V::NSteps), 0);
    }
}

#[test]
fn the_communication_point_tolerance_is_relative_to_the_step_not_to_the_time() {
    for start in [0.0, 1e6, -3e5, 1e9] {
        let (mut i, _) = stepping(start);
        let h = 1e-3;
        // A tc off by half a step is refused at every start time (1e-9 |t| would accept it at 1e9).
        assert!(i.do_step(start + 0.5 * h, h, true).is_err(), "start {start}");
        let (mut i, _) = stepping(start);
        // The master's tc = t0 + k h differs from t0 + h + h + ... by rounding only: accepted.
        let mut t = start;
        for k in 0..100 {
            i.do_step(t, h, true).unwrap_or_else(|e| panic!("start {start}, step {k}: {e}"));
            t = start + (k + 1) as f64 * h;
        }
        assert_eq!(i.store().integer(V::NSteps), 100);
        assert!((i.time() - (start + 0.1)).abs() <= 1e-6 * h + 1e-16 * start.abs());
    }
    // tc + h not resolved by f64 at this time: refused rather than a step that does not advance.
    let (mut i, _) = stepping(MAX_TIME);
    assert!(i.do_step(MAX_TIME, 1e-6, true).unwrap_err().message.contains("not resolved"));
}

#[test]
fn a_step_past_stop_time_is_refused_but_a_rounded_last_step_lands() {
    let (mut i, _) = instance("t");
    i.setup_experiment(None, 0.0, Some(1.0)).unwrap();
    i.enter_initialization_mode().unwrap();
    i.exit_initialization_mode().unwrap();
    let mut t = 0.0;
    for _ in 0..10 {
        i.do_step(t, 0.1, true).unwrap();
        t += 0.1;
    }
    assert!(i.do_step(t, 0.1, true).unwrap_err().message.contains("ends after stopTime = 1"));
}

#[test]
fn fmu_states_are_tracked_restored_and_freed() {
    let (mut i, l) = stepping(0.0);
    i.set_real(&[V::U as u32], &[1.0]).unwrap();
    i.do_step(0.0, 0.1, true).unwrap();
    let s = i.get_fmu_state(None).unwrap();
    let s2 = i.get_fmu_state(None).unwrap();
    assert_ne!(s, s2);
    assert_eq!(i.live_fmu_states(), 2);
    i.do_step(0.1, 0.1, true).unwrap();
    let y2 = real(&mut i, V::Y);
    i.set_fmu_state(s).unwrap();
    assert_eq!(i.time(), 0.1);
    i.do_step(0.1, 0.1, true).unwrap();
    assert_eq!(real(&mut i, V::Y), y2, "the restored state steps to the same value");
    // Overwrite s2 in place, then free both; a second free of the same state is an error.
    assert_eq!(i.get_fmu_state(Some(s2)).unwrap(), s2);
    i.free_fmu_state(Some(s)).unwrap();
    i.free_fmu_state(None).unwrap();
    assert_eq!(i.live_fmu_states(), 1);
    let e = i.free_fmu_state(Some(s)).unwrap_err();
    assert!(e.message.contains("was not made by this instance (or was freed)"), "{e}");
    assert!(last_error(&l).starts_with("fmi2FreeFMUstate: FMUstate"));
    i.reset().unwrap();
    // A state survives fmi2Reset and restores the stepping instance.
    i.set_fmu_state(s2).unwrap();
    assert_eq!((i.state(), i.time()), (State::StepComplete, 0.2));
    // A state of another instance is refused, not dereferenced.
    let (mut j, _) = stepping(0.0);
    assert!(j.set_fmu_state(s2).is_err());
    // s2 is still held: dropping the instance frees it (the valgrind test checks for leaks).
    assert_eq!(i.live_fmu_states(), 1);
}

#[test]
fn serialized_states_restore_in_another_instance() {
    let (mut a, _) = stepping(0.0);
    a.set_real(&[V::U as u32, V::K as u32], &[2.0, 0.5]).unwrap();
    a.do_step(0.0, 0.25, true).unwrap();
    let s = a.get_fmu_state(None).unwrap();
    let bytes = a.serialize_fmu_state(s).unwrap();
    assert_eq!(a.serialized_fmu_state_size(s).unwrap(), bytes.len());
    a.do_step(0.25, 0.25, true).unwrap();
    let (mut b, _) = instance("b");
    let sb = b.deserialize_fmu_state(&bytes).unwrap();
    b.set_fmu_state(sb).unwrap();
    b.do_step(0.25, 0.25, true).unwrap();
    assert_eq!(real(&mut b, V::Y), real(&mut a, V::Y));
    assert_eq!(b.store().integer(V::NSteps), 2);
}

/// The payload of a serialized state, re-signed after `edit` the way snapshot.rs computes it.
fn forge(bytes: &[u8], edit: impl FnOnce(&mut Vec<u8>)) -> Vec<u8> {
    let glen = u16::from_le_bytes([bytes[10], bytes[11]]) as usize;
    let head = 12 + glen;
    let mut payload = bytes[head + 12..].to_vec();
    edit(&mut payload);
    let mut out = bytes[..head].to_vec();
    out.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    out.extend_from_slice(&crc32fast::hash(&payload).to_le_bytes());
    out.extend_from_slice(&payload);
    out
}

fn replace_f64(p: &mut [u8], old: f64, new: f64, last: bool) {
    let o = old.to_le_bytes();
    let hits: Vec<usize> = (0..p.len() - 7).filter(|&k| p[k..k + 8] == o).collect();
    let k = if last { *hits.last().expect("found") } else { hits[0] };
    p[k..k + 8].copy_from_slice(&new.to_le_bytes());
}

#[test]
fn forged_states_are_refused_with_the_reason() {
    let marker = 1234.5678;
    let (mut a, _) = instance("a");
    a.set_real(&[V::X0 as u32], &[marker]).unwrap();
    a.setup_experiment(None, 0.0, None).unwrap();
    a.enter_initialization_mode().unwrap();
    a.exit_initialization_mode().unwrap();
    let s = a.get_fmu_state(None).unwrap();
    let bytes = a.serialize_fmu_state(s).unwrap();
    // The untouched bytes re-signed are fine (the forging itself is right).
    let same = forge(&bytes, |_| {});
    assert_eq!(same, bytes);
    let cases: [(f64, bool, &str); 4] = [
        (f64::NAN, false, "variable x0 (value reference 2): the value NaN is not finite"),
        (1e300, false, "variable x0 (value reference 2): the value 1e300 is outside"),
        (-1e300, false, "variable x0 (value reference 2): the value -1e300 is outside"),
        // The last copy of x0 is the model's y (initialized from x0): Model::validate refuses it.
        (f64::NAN, true, "the model part is invalid: y = NaN"),
    ];
    for (x, last, why) in cases {
        let (mut b, l) = instance("b");
        let e = b.deserialize_fmu_state(&forge(&bytes, |p| replace_f64(p, marker, x, last))).unwrap_err();
        assert!(e.message.contains(why), "{why}: {e}");
        assert!(last_error(&l).starts_with("fmi2DeSerializeFMUstate: the serialized state is inconsistent"));
        assert_eq!(b.live_fmu_states(), 0);
    }
    // The state's time: NaN and beyond MAX_TIME are refused. time, start_time follow the enum tag.
    for t in [f64::NAN, 1e300, -1e300] {
        let (mut b, _) = instance("b");
        let forged = forge(&bytes, |p| {
            let k = 1; // after the one-byte state tag (postcard varint)
            p[k..k + 8].copy_from_slice(&t.to_le_bytes());
        });
        let e = b.deserialize_fmu_state(&forged).unwrap_err();
        assert!(e.message.contains("the state's time"), "{t}: {e}");
    }
    // An invalid state tag.
    let (mut b, _) = instance("b");
    assert!(b.deserialize_fmu_state(&forge(&bytes, |p| p[0] = 200)).is_err());
}

#[test]
fn a_non_finite_computed_value_is_an_error_and_a_state_holding_it_is_not_restored() {
    // u and k are finite, but y overflows to inf in the step: fmi2Error, never inf on an output.
    let (mut i, l) = stepping(0.0);
    i.set_real(&[V::U as u32, V::K as u32], &[1e300, 1e300]).unwrap();
    let e = i.do_step(0.0, 1.0, true).unwrap_err();
    assert_eq!(e.message, "the model computed y (value reference 3) = inf, which is not finite");
    assert_eq!((i.state(), i.time()), (State::Error, 0.0));
    // The error state may still save a state (for debugging), but it does not restore.
    let s = i.get_fmu_state(None).unwrap();
    let e = i.set_fmu_state(s).unwrap_err();
    assert!(e.message.contains("variable y (value reference 3): the value inf is not finite"), "{e}");
    assert!(last_error(&l).starts_with("fmi2SetFMUstate: the FMUstate is inconsistent"));
}

#[test]
fn instances_can_move_between_threads() {
    fn send<T: Send>(_: &T) {}
    let (i, _) = stepping(0.0);
    send(&i);
    let t = std::thread::spawn(move || {
        let mut i = i;
        i.do_step(0.0, 0.5, true).map(|_| i.time())
    });
    assert_eq!(t.join().unwrap().unwrap(), 0.5);
}
