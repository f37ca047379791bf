//! One FMU instance and the safe API of the fmi2 functions.
//!
//! [`Instance`] takes slices, `&str` and handles and returns `Result<_, Error>`; the C entry
//! points in [`crate::ffi`] only convert pointers and call the same methods, so tests drive the
//! very code the importer reaches, without raw pointers. Every method runs behind one guard
//! ([`Instance::guarded`]): the call-sequence table is checked, a panic is caught, and an error
//! is logged and puts the instance in the error state.

use std::ffi::{CStr, CString};
use std::fmt::Write as _;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::PathBuf;

use serde::{Deserialize, Serialize};

use crate::logging::{Category, Level, Log, LogMessage, Logger};
use crate::model::{Causality, Initial, Model, Start, Store, Type, Variability, Variable};
use crate::states::{is_allowed, Func, State};
use crate::{guid_of, snapshot};

// The C-level functions the export macro calls, re-exported under their old path for tests and
// benchmarks that drive instances through raw pointers.
pub use crate::ffi::{
    as_component, cancel_step, deserialize_fmu_state, do_step, enter_initialization_mode, exit_initialization_mode,
    free_fmu_state, free_instance, get_boolean, get_boolean_status, get_directional_derivative, get_fmu_state,
    get_integer, get_integer_status, get_real, get_real_output_derivatives, get_real_status, get_status, get_string,
    get_string_status, instantiate, reset, serialize_fmu_state, serialized_fmu_state_size, set_boolean,
    set_debug_logging, set_fmu_state, set_integer, set_real, set_real_input_derivatives, set_string, setup_experiment,
    terminate,
};

/// The tolerance of the stopTime check: 1e-9 x max(1, |t|) (docs/design.md). The runtime's
/// own check of currentCommunicationPoint does not use it: see [`TC_REL_TOL`].
pub fn time_tol(t: f64) -> f64 {
    1e-9 * t.abs().max(1.0)
}

/// Largest |time| accepted anywhere (startTime, stopTime, currentCommunicationPoint, a restored
/// state): about 31,700 years, far beyond any experiment, and small enough that a step of a
/// second is still resolved (the spacing of f64 at 1e12 is 1.2e-4).
pub const MAX_TIME: f64 = 1e12;

/// Largest communicationStepSize the runtime accepts (about 11.6 days). Models bound their own
/// work per step further through [`Model::check_step`].
pub const MAX_STEP_SIZE: f64 = 1e6;

/// currentCommunicationPoint must equal the previous one plus its step (FMI 2.0, fmi2DoStep),
/// up to TC_REL_TOL x communicationStepSize: relative to the step, so that the check is as strict
/// at t = 1e9 as at t = 0 and a skipped or repeated step is never mistaken for rounding. A
/// thousandth of a step is far above the rounding of a master's t0 + k h (for |t| up to about
/// 1e10 s at h = 1 ms) and far below any step the master could have skipped.
pub const TC_REL_TOL: f64 = 1e-3;

/// The status of a call that did not fail.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Status {
    Ok,
    Warning,
    Discard,
    Error,
    Fatal,
    Pending,
}

impl Status {
    pub fn to_c(self) -> crate::sys::fmi2Status {
        use crate::sys::*;
        match self {
            Status::Ok => fmi2Status_fmi2OK,
            Status::Warning => fmi2Status_fmi2Warning,
            Status::Discard => fmi2Status_fmi2Discard,
            Status::Error => fmi2Status_fmi2Error,
            Status::Fatal => fmi2Status_fmi2Fatal,
            Status::Pending => fmi2Status_fmi2Pending,
        }
    }
}

/// A call that returned fmi2Error: the function and the logged reason.
#[derive(Clone, Debug, PartialEq)]
pub struct Error {
    pub function: &'static str,
    pub message: String,
}

impl std::fmt::Display for Error {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}: {}", self.function, self.message)
    }
}

impl std::error::Error for Error {}

/// A value or "not provided" (fmi2Discard) from the status functions.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Reply<T> {
    Value(T),
    Discard,
}

/// An FMU state held by an instance. It is the address handed to the importer as fmi2FMUstate,
/// but it is only ever compared with the instance's own states, never dereferenced.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct FmuState(pub(crate) std::num::NonZeroUsize);

impl FmuState {
    /// The fmi2FMUstate value of this state.
    pub fn addr(self) -> usize {
        self.0.get()
    }
    pub(crate) fn from_addr(a: usize) -> Option<Self> {
        std::num::NonZeroUsize::new(a).map(FmuState)
    }
}

/// Everything an FMU state holds: enough to continue exactly where it was saved.
#[derive(Clone, Serialize, Deserialize)]
pub struct Snapshot<M> {
    pub(crate) state: State,
    pub(crate) time: f64,
    pub(crate) start_time: f64,
    pub(crate) stop_time: Option<f64>,
    pub(crate) dirty: bool,
    pub(crate) store: Store,
    pub(crate) model: M,
}

type Body<T> = Result<T, String>;

/// An instance of model `M` (behind `fmi2Component` in the C API).
pub struct Instance<M: Model> {
    pub(crate) logger: Logger,
    guid: String,
    vars: &'static [Variable],
    /// value reference -> position in `vars`
    index: Vec<u32>,
    /// The Real variables the model computes (outputs, locals, calculated parameters), checked
    /// finite after every initialize() and do_step(): no NaN or inf reaches the importer.
    computed_reals: Vec<u32>,
    state: State,
    time: f64,
    start_time: f64,
    stop_time: Option<f64>,
    /// Set by setters before ExitInitializationMode: initialize() must run before a getter.
    /// After it, set by a setter of an input: the model answers them (`Model::answer`) before a
    /// getter, and fmi2DoStep clears it.
    dirty: bool,
    store: Store,
    model: M,
    resource_dir: Option<PathBuf>,
    /// Every FMU state this instance made and the importer has not freed; dropped with it.
    states: Vec<Box<Snapshot<M>>>,
}

fn panic_text(p: &(dyn std::any::Any + Send)) -> String {
    p.downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| p.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".into())
}

/// Parses fmuResourceLocation (`file:///a/b`, `file:/a/b`, `file:////a/b`); None if absent or not a file URI.
pub fn resource_path(uri: &str) -> Option<PathBuf> {
    let fixed = if let Some(rest) = uri.strip_prefix("file:") {
        format!("file:///{}", rest.trim_start_matches('/'))
    } else {
        uri.to_string()
    };
    url::Url::parse(&fixed).ok()?.to_file_path().ok()
}

impl<M: Model> Instance<M> {
    /// A new instance with start values and the given logger (no argument checks).
    pub fn new(logger: Logger) -> Result<Self, String> {
        let vars = M::variables();
        let n = vars.iter().map(|v| v.vr as usize + 1).max().unwrap_or(0);
        let mut index = vec![u32::MAX; n];
        for (i, v) in vars.iter().enumerate() {
            if index[v.vr as usize] != u32::MAX {
                return Err(format!("value reference {} is used twice (variable {})", v.vr, v.name));
            }
            index[v.vr as usize] = i as u32;
        }
        Ok(Instance {
            logger,
            guid: guid_of::<M>(),
            vars,
            index,
            computed_reals: vars
                .iter()
                .filter(|v| matches!(v.ty, Type::Real { .. }))
                .filter(|v| {
                    matches!(v.causality, Causality::Output | Causality::Local | Causality::CalculatedParameter)
                })
                .map(|v| v.vr)
                .collect(),
            state: State::Instantiated,
            time: 0.0,
            start_time: 0.0,
            stop_time: None,
            dirty: true,
            store: Store::from_starts(vars),
            model: M::new(),
            resource_dir: None,
            states: Vec::new(),
        })
    }

    /// fmi2Instantiate (Co-Simulation) with a Rust logger: every message the FMU passes to the
    /// importer's logger is passed to `logger` instead. An error is also passed to `logger`.
    pub fn instantiate(
        instance_name: &str,
        guid: &str,
        resource_location: Option<&str>,
        logging_on: bool,
        logger: impl FnMut(&LogMessage) + Send + 'static,
    ) -> Result<Self, Error> {
        let name = if instance_name.is_empty() { "?" } else { instance_name };
        let l = Logger::with_closure(name, M::info().extra_log_categories, logging_on, logger);
        Self::instantiate_with(l, instance_name, Some(guid), resource_location)
    }

    /// The checks of fmi2Instantiate after the C arguments were converted.
    pub(crate) fn instantiate_with(
        mut logger: Logger,
        name: &str,
        guid: Option<&str>,
        resource_location: Option<&str>,
    ) -> Result<Self, Error> {
        let fail = |logger: &mut Logger, message: String| {
            logger.log(Level::Error, Category::ERROR, format_args!("fmi2Instantiate: {message}"));
            Error { function: "fmi2Instantiate", message }
        };
        if name.is_empty() {
            return Err(fail(&mut logger, "instanceName is NULL or empty".into()));
        }
        let expected = guid_of::<M>();
        if guid != Some(expected.as_str()) {
            let g = guid.unwrap_or("NULL");
            return Err(fail(
                &mut logger,
                format!(
                    "fmuGUID is \"{g}\", expected \"{expected}\": the modelDescription.xml does not belong to \
                     this binary"
                ),
            ));
        }
        let mut inst = match Self::new(logger) {
            Ok(i) => i,
            Err(e) => {
                // The logger moved into the failed construction: report through a fresh one.
                let mut l = Logger::silent(&[]);
                return Err(fail(&mut l, e));
            }
        };
        inst.resource_dir = resource_location.and_then(resource_path);
        inst.log(
            Level::Ok,
            Category::EVENTS,
            format_args!("fmi2Instantiate: instance \"{name}\" of {} created", M::info().model_identifier),
        );
        Ok(inst)
    }

    // -----------------------------------------------------------------------------------------
    // Read access for tests and drivers

    pub fn state(&self) -> State {
        self.state
    }
    pub fn time(&self) -> f64 {
        self.time
    }
    pub fn store(&self) -> &Store {
        &self.store
    }
    pub fn model(&self) -> &M {
        &self.model
    }
    pub fn guid(&self) -> &str {
        &self.guid
    }
    pub fn resource_dir(&self) -> Option<&std::path::Path> {
        self.resource_dir.as_deref()
    }
    /// How many FMU states the instance holds (made by it and not yet freed).
    pub fn live_fmu_states(&self) -> usize {
        self.states.len()
    }
    pub fn variable(&self, vr: u32) -> Option<&'static Variable> {
        self.index.get(vr as usize).filter(|&&i| i != u32::MAX).map(|&i| &self.vars[i as usize])
    }

    fn log(&mut self, level: Level, cat: Category, args: std::fmt::Arguments) {
        self.logger.log(level, cat, args);
    }

    // -----------------------------------------------------------------------------------------
    // The guard

    /// The one guard of every function with a component: the call-sequence table, then `body`
    /// under catch_unwind. An error (returned or a caught panic) is logged as "<name>: <why>",
    /// puts the instance in the error state and is returned.
    pub(crate) fn guarded<T>(
        &mut self,
        func: Func,
        name: &'static str,
        body: impl FnOnce(&mut Self) -> Body<T>,
    ) -> Result<T, Error> {
        if !is_allowed(func, self.state) {
            let s = self.state;
            let message = format!("illegal call in state {}", s.name());
            self.log(Level::Error, Category::ERROR, format_args!("{name}: {message}"));
            if s != State::Fatal {
                self.state = State::Error;
            }
            return Err(Error { function: name, message });
        }
        let message = match catch_unwind(AssertUnwindSafe(|| body(&mut *self))) {
            Ok(Ok(v)) => return Ok(v),
            Ok(Err(msg)) => msg,
            Err(p) => format!("internal error (caught panic: {}); reset the instance", panic_text(&*p)),
        };
        self.log(Level::Error, Category::ERROR, format_args!("{name}: {message}"));
        self.state = State::Error;
        Err(Error { function: name, message })
    }

    // -----------------------------------------------------------------------------------------
    // Mode changes

    /// fmi2SetDebugLogging: `categories` empty means every category.
    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Result<(), Error> {
        self.guarded(Func::SetDebugLogging, "fmi2SetDebugLogging", |i| i.logger.set_debug_logging(on, categories))
    }

    /// fmi2SetupExperiment. `tolerance` and `stop` are None when not defined.
    pub fn setup_experiment(&mut self, tolerance: Option<f64>, start: f64, stop: Option<f64>) -> Result<(), Error> {
        self.guarded(Func::SetupExperiment, "fmi2SetupExperiment", |inst| {
            // Every argument is checked before anything is changed.
            if let Some(tol) = tolerance {
                if !(tol.is_finite() && tol >= 0.0) {
                    return Err(format!("tolerance = {tol} is not a finite, non-negative number"));
                }
            }
            if !(start.is_finite() && start.abs() <= MAX_TIME) {
                return Err(format!("startTime = {start} is not a finite time within +-{MAX_TIME:e} s"));
            }
            if let Some(stop) = stop {
                if !(stop.is_finite() && stop.abs() <= MAX_TIME && stop >= start) {
                    return Err(format!(
                        "stopTime = {stop} is not a finite time within +-{MAX_TIME:e} s at or after startTime = {start}"
                    ));
                }
            }
            inst.start_time = start;
            inst.time = start;
            inst.stop_time = stop;
            Ok(())
        })
    }

    pub fn enter_initialization_mode(&mut self) -> Result<(), Error> {
        self.guarded(Func::EnterInitializationMode, "fmi2EnterInitializationMode", |inst| {
            inst.state = State::InitializationMode;
            inst.dirty = true;
            Ok(())
        })
    }

    pub fn exit_initialization_mode(&mut self) -> Result<(), Error> {
        self.guarded(Func::ExitInitializationMode, "fmi2ExitInitializationMode", |inst| {
            inst.dirty = true;
            inst.ensure_initialized()?;
            inst.state = State::StepComplete;
            let t = inst.time;
            inst.log(Level::Ok, Category::EVENTS, format_args!("fmi2ExitInitializationMode: initialized at t = {t}"));
            Ok(())
        })
    }

    pub fn terminate(&mut self) -> Result<(), Error> {
        self.guarded(Func::Terminate, "fmi2Terminate", |inst| {
            inst.state = State::Terminated;
            Ok(())
        })
    }

    /// fmi2Reset: back to the state after fmi2Instantiate (FMU states the instance holds stay
    /// valid: the importer may still restore or free them).
    pub fn reset(&mut self) -> Result<(), Error> {
        self.guarded(Func::Reset, "fmi2Reset", |inst| {
            inst.state = State::Instantiated;
            inst.time = 0.0;
            inst.start_time = 0.0;
            inst.stop_time = None;
            inst.dirty = true;
            inst.store = Store::from_starts(inst.vars);
            inst.model = M::new();
            inst.log(Level::Ok, Category::EVENTS, format_args!("fmi2Reset: back to the state after fmi2Instantiate"));
            Ok(())
        })
    }

    /// Runs initialize() if a setter changed something since it last ran; between steps,
    /// Model::answer if an input was set since the last step or answer (direct feedthrough).
    fn ensure_initialized(&mut self) -> Result<(), String> {
        if self.dirty && matches!(self.state, State::InitializationMode | State::StepComplete) {
            let mut log = Log::new(&mut self.logger);
            if self.state == State::InitializationMode {
                self.model.initialize(&mut self.store, self.start_time, &mut log).map_err(|e| e.0)?;
            } else {
                self.model.answer(&mut self.store, self.time, &mut log).map_err(|e| e.0)?;
            }
            self.check_computed()?;
            self.dirty = false;
        }
        Ok(())
    }

    /// Err naming the first computed Real that is not finite (no allocation unless one is).
    fn check_computed(&self) -> Result<(), String> {
        match self.computed_reals.iter().find(|&&vr| !self.store.reals[vr as usize].is_finite()) {
            None => Ok(()),
            Some(&vr) => {
                let name = self.variable(vr).map(|v| v.name).unwrap_or("?");
                let x = self.store.reals[vr as usize];
                Err(format!("the model computed {name} (value reference {vr}) = {x:?}, which is not finite"))
            }
        }
    }

    // -----------------------------------------------------------------------------------------
    // Getters and setters

    /// Looks up every value reference of a call as a variable of base type `ty` (0..3).
    fn lookup(&self, vrs: &[u32], ty: u8) -> Result<(), String> {
        const NAMES: [&str; 4] = ["Real", "Integer", "Boolean", "String"];
        for &vr in vrs {
            match self.variable(vr) {
                None => return Err(format!("value reference {vr} is unknown")),
                Some(v) if v.ty.index() != ty => {
                    return Err(format!(
                        "value reference {vr} ({}) is a {}, not a {}",
                        v.name,
                        v.ty.name(),
                        NAMES[ty as usize]
                    ))
                }
                Some(_) => {}
            }
        }
        Ok(())
    }

    fn lengths(vrs: usize, vals: usize) -> Body<()> {
        if vrs == vals {
            Ok(())
        } else {
            Err(format!("{vrs} value references but {vals} values"))
        }
    }

    /// The body of every getter: checks, initialize() if needed, then `read` for each value.
    pub(crate) fn get_with(&mut self, vrs: &[u32], ty: u8, mut read: impl FnMut(usize, &Store, usize)) -> Body<()> {
        self.lookup(vrs, ty)?;
        self.ensure_initialized()?;
        for (k, &vr) in vrs.iter().enumerate() {
            read(k, &self.store, vr as usize);
        }
        Ok(())
    }

    pub fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> Result<(), Error> {
        self.guarded(Func::GetVariable, "fmi2GetReal", |i| {
            Self::lengths(vrs.len(), out.len())?;
            i.get_with(vrs, 0, |k, s, vr| out[k] = s.reals[vr])
        })
    }
    pub fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) -> Result<(), Error> {
        self.guarded(Func::GetVariable, "fmi2GetInteger", |i| {
            Self::lengths(vrs.len(), out.len())?;
            i.get_with(vrs, 1, |k, s, vr| out[k] = s.integers[vr])
        })
    }
    pub fn get_boolean(&mut self, vrs: &[u32], out: &mut [bool]) -> Result<(), Error> {
        self.guarded(Func::GetVariable, "fmi2GetBoolean", |i| {
            Self::lengths(vrs.len(), out.len())?;
            i.get_with(vrs, 2, |k, s, vr| out[k] = s.booleans[vr])
        })
    }
    /// fmi2GetString, copied out (the C API hands out pointers into the instance instead).
    pub fn get_string(&mut self, vrs: &[u32]) -> Result<Vec<String>, Error> {
        self.guarded(Func::GetVariable, "fmi2GetString", |i| {
            let mut out = Vec::with_capacity(vrs.len());
            i.get_with(vrs, 3, |_, s, vr| out.push(s.strings[vr].to_string_lossy().into_owned()))?;
            Ok(out)
        })
    }
    pub(crate) fn string_value(&self, vr: u32) -> &CStr {
        &self.store.strings[vr as usize]
    }

    /// Why `v` cannot be set now, or None if it can (spec 4.2.4 conditions and section 2.2.7).
    fn not_settable(&self, v: &Variable) -> Option<String> {
        let what = match (v.causality, v.variability) {
            (_, Variability::Constant) => Some("a constant"),
            (Causality::Output, _) => Some("an output"),
            (Causality::Local, _) => Some("a local variable"),
            (Causality::CalculatedParameter, _) => Some("a calculated parameter"),
            (Causality::Independent, _) => Some("the independent variable"),
            _ => None,
        };
        if let Some(w) = what {
            return Some(format!("is {w} and cannot be set"));
        }
        let input = v.causality == Causality::Input;
        let exact = matches!(v.effective_initial(), Some(Initial::Exact | Initial::Approx));
        let ok = match self.state {
            State::Instantiated => input || exact,
            State::InitializationMode => input || v.effective_initial() == Some(Initial::Exact),
            State::StepComplete => {
                input || (v.causality == Causality::Parameter && v.variability == Variability::Tunable)
            }
            _ => false,
        };
        if ok {
            None
        } else if v.variability == Variability::Fixed {
            Some(format!(
                "is a fixed parameter and can only be set before fmi2ExitInitializationMode (the instance is in \
                 state {})",
                self.state.name()
            ))
        } else {
            Some(format!("cannot be set in state {}", self.state.name()))
        }
    }

    /// The body of every setter: every (vr, value) is checked before any is applied, so an
    /// error changes nothing.
    pub(crate) fn set_with<T: Copy>(
        &mut self,
        vrs: &[u32],
        vals: &[T],
        ty: u8,
        valid: impl Fn(&Variable, T) -> Result<(), String>,
        mut apply: impl FnMut(&mut Store, usize, T),
    ) -> Body<()> {
        Self::lengths(vrs.len(), vals.len())?;
        self.lookup(vrs, ty)?;
        for (&vr, &x) in vrs.iter().zip(vals) {
            let v = self.variable(vr).expect("looked up");
            if let Some(why) = self.not_settable(v) {
                return Err(format!("variable {} (value reference {vr}) {why}", v.name));
            }
            valid(v, x).map_err(|e| format!("variable {} (value reference {vr}): {e}; nothing was set", v.name))?;
        }
        for (&vr, &x) in vrs.iter().zip(vals) {
            apply(&mut self.store, vr as usize, x);
        }
        if matches!(self.state, State::Instantiated | State::InitializationMode)
            || (self.state == State::StepComplete
                && vrs.iter().any(|&vr| self.variable(vr).is_some_and(|v| v.causality == Causality::Input)))
        {
            self.dirty = true;
        }
        Ok(())
    }

    pub(crate) fn valid_real(v: &Variable, x: f64) -> Result<(), String> {
        if !x.is_finite() {
            return Err(format!("the value {x:?} is not finite"));
        }
        if let Type::Real { min, max, .. } = v.ty {
            if min.is_some_and(|m| x < m) || max.is_some_and(|m| x > m) {
                return Err(format!(
                    "the value {x:?} is outside [{}, {}]",
                    min.unwrap_or(f64::NEG_INFINITY),
                    max.unwrap_or(f64::INFINITY)
                ));
            }
        }
        Ok(())
    }

    pub(crate) fn valid_integer(v: &Variable, x: i32) -> Result<(), String> {
        if let Type::Integer { min, max } = v.ty {
            if min.is_some_and(|m| x < m) || max.is_some_and(|m| x > m) {
                return Err(format!(
                    "the value {x} is outside [{}, {}]",
                    min.unwrap_or(i32::MIN),
                    max.unwrap_or(i32::MAX)
                ));
            }
        }
        Ok(())
    }

    pub fn set_real(&mut self, vrs: &[u32], vals: &[f64]) -> Result<(), Error> {
        self.guarded(Func::SetVariable, "fmi2SetReal", |i| {
            i.set_with(vrs, vals, 0, Self::valid_real, |s, vr, x| s.reals[vr] = x)
        })
    }
    pub fn set_integer(&mut self, vrs: &[u32], vals: &[i32]) -> Result<(), Error> {
        self.guarded(Func::SetVariable, "fmi2SetInteger", |i| {
            i.set_with(vrs, vals, 1, Self::valid_integer, |s, vr, x| s.integers[vr] = x)
        })
    }
    pub fn set_boolean(&mut self, vrs: &[u32], vals: &[bool]) -> Result<(), Error> {
        self.guarded(Func::SetVariable, "fmi2SetBoolean", |i| {
            i.set_with(vrs, vals, 2, |_, _| Ok(()), |s, vr, x| s.booleans[vr] = x)
        })
    }
    /// fmi2SetBoolean with C values: anything but fmi2True (1) and fmi2False (0) is refused.
    pub(crate) fn set_boolean_c(&mut self, vrs: &[u32], vals: &[i32]) -> Body<()> {
        let valid = |_: &Variable, x: i32| {
            if x == 0 || x == 1 {
                Ok(())
            } else {
                Err(format!("the value {x} is neither fmi2True (1) nor fmi2False (0)"))
            }
        };
        self.set_with(vrs, vals, 2, valid, |s, vr, x| s.booleans[vr] = x != 0)
    }
    pub fn set_string(&mut self, vrs: &[u32], vals: &[&str]) -> Result<(), Error> {
        self.guarded(Func::SetVariable, "fmi2SetString", |i| {
            let owned: Vec<Option<CString>> = vals.iter().map(|s| CString::new(*s).ok()).collect();
            let refs: Vec<Option<&CStr>> = owned.iter().map(|c| c.as_deref()).collect();
            i.set_string_c(vrs, &refs)
        })
    }
    /// fmi2SetString with the importer's strings (None: NULL, or a NUL inside a Rust string).
    pub(crate) fn set_string_c(&mut self, vrs: &[u32], vals: &[Option<&CStr>]) -> Body<()> {
        let valid = |_: &Variable, p: Option<&CStr>| match p {
            Some(_) => Ok(()),
            None => Err("the value is a NULL string (or contains a NUL character)".to_string()),
        };
        // The importer's strings are valid only during the call: copy them.
        self.set_with(vrs, vals, 3, valid, |s, vr, p| s.strings[vr] = p.map(CStr::to_owned).unwrap_or_default())
    }

    // -----------------------------------------------------------------------------------------
    // FMU state

    fn snapshot(&self) -> Snapshot<M> {
        Snapshot {
            state: self.state,
            time: self.time,
            start_time: self.start_time,
            stop_time: self.stop_time,
            dirty: self.dirty,
            store: self.store.clone(),
            model: self.model.clone(),
        }
    }

    fn handle(b: &Snapshot<M>) -> FmuState {
        FmuState::from_addr(b as *const Snapshot<M> as usize).expect("a reference is never NULL")
    }

    /// The position of `s` among this instance's live states.
    fn position(&self, s: FmuState) -> Body<usize> {
        self.states
            .iter()
            .position(|b| Self::handle(b) == s)
            .ok_or_else(|| format!("FMUstate {:#x} was not made by this instance (or was freed)", s.addr()))
    }

    /// fmi2GetFMUstate: a new state, or `into` overwritten.
    pub fn get_fmu_state(&mut self, into: Option<FmuState>) -> Result<FmuState, Error> {
        self.guarded(Func::GetFMUstate, "fmi2GetFMUstate", |inst| {
            let snap = inst.snapshot();
            match into {
                None => {
                    let b = Box::new(snap);
                    let h = Self::handle(&b);
                    inst.states.push(b);
                    Ok(h)
                }
                Some(s) => {
                    let k = inst.position(s)?;
                    *inst.states[k] = snap;
                    Ok(s)
                }
            }
        })
    }

    /// Checks a snapshot (deserialized, or held in memory) against this model's table and the
    /// model's own invariants before it may replace the instance's state.
    pub(crate) fn check_snapshot(&self, s: &Snapshot<M>) -> Result<(), String> {
        let n = self.index.len();
        let st = &s.store;
        if st.reals.len() != n || st.integers.len() != n || st.booleans.len() != n || st.strings.len() != n {
            return Err(format!(
                "the state's value arrays have {}/{}/{}/{} entries, the model has {n}",
                st.reals.len(),
                st.integers.len(),
                st.booleans.len(),
                st.strings.len()
            ));
        }
        if !s.state.restorable() {
            return Err(format!("the state was saved in state {}, which cannot be restored", s.state.name()));
        }
        let time_ok = |t: f64| t.is_finite() && t.abs() <= MAX_TIME;
        if !time_ok(s.time) || !time_ok(s.start_time) || s.time < s.start_time {
            return Err(format!(
                "the state's time {} (start {}) is not a finite time within +-{MAX_TIME:e} s at or after its start",
                s.time, s.start_time
            ));
        }
        if let Some(stop) = s.stop_time {
            if !time_ok(stop) || stop < s.start_time {
                return Err(format!("the state's stopTime {stop} is not a finite time after its start"));
            }
        }
        for v in self.vars {
            let i = v.vr as usize;
            // Computed values are whatever the model produced; values the importer can set must
            // satisfy what the setters enforce.
            let settable = matches!(v.causality, Causality::Parameter | Causality::Input);
            let r = match v.ty {
                Type::Real { .. } if !st.reals[i].is_finite() => {
                    Err(format!("the value {:?} is not finite", st.reals[i]))
                }
                Type::Real { .. } if settable => Self::valid_real(v, st.reals[i]),
                Type::Integer { .. } if settable => Self::valid_integer(v, st.integers[i]),
                _ => Ok(()),
            };
            r.map_err(|e| format!("variable {} (value reference {}): {e}", v.name, v.vr))?;
        }
        s.model.validate().map_err(|e| format!("the model part is invalid: {}", e.0))
    }

    pub fn set_fmu_state(&mut self, s: FmuState) -> Result<(), Error> {
        self.guarded(Func::SetFMUstate, "fmi2SetFMUstate", |inst| {
            let k = inst.position(s)?;
            inst.check_snapshot(&inst.states[k]).map_err(|e| format!("the FMUstate is inconsistent: {e}"))?;
            let snap = &inst.states[k];
            inst.state = snap.state;
            inst.time = snap.time;
            inst.start_time = snap.start_time;
            inst.stop_time = snap.stop_time;
            inst.dirty = snap.dirty;
            inst.store.clone_from(&snap.store);
            inst.model.clone_from(&snap.model);
            Ok(())
        })
    }

    /// fmi2FreeFMUstate; None (a NULL state) is ignored, as the standard says.
    pub fn free_fmu_state(&mut self, s: Option<FmuState>) -> Result<(), Error> {
        self.guarded(Func::FreeFMUstate, "fmi2FreeFMUstate", |inst| {
            if let Some(s) = s {
                let k = inst.position(s)?;
                inst.states.swap_remove(k);
            }
            Ok(())
        })
    }

    fn encode(&self, s: FmuState) -> Body<Vec<u8>> {
        let k = self.position(s)?;
        snapshot::encode(&self.guid, &*self.states[k])
    }

    pub fn serialized_fmu_state_size(&mut self, s: FmuState) -> Result<usize, Error> {
        self.guarded(Func::SerializedFMUstateSize, "fmi2SerializedFMUstateSize", |i| Ok(i.encode(s)?.len()))
    }

    /// fmi2SerializeFMUstate into a new vector.
    pub fn serialize_fmu_state(&mut self, s: FmuState) -> Result<Vec<u8>, Error> {
        self.guarded(Func::SerializeFMUstate, "fmi2SerializeFMUstate", |i| i.encode(s))
    }

    /// fmi2SerializeFMUstate into the importer's buffer of `buf.len()` bytes.
    pub(crate) fn serialize_into(&mut self, s: FmuState, buf: Option<&mut [u8]>, size: usize) -> Result<(), Error> {
        self.guarded(Func::SerializeFMUstate, "fmi2SerializeFMUstate", |i| {
            let bytes = i.encode(s)?;
            if size < bytes.len() {
                return Err(format!(
                    "the buffer has {size} bytes, the state needs {} (ask fmi2SerializedFMUstateSize)",
                    bytes.len()
                ));
            }
            let out = buf.ok_or("serializedState is NULL")?;
            out[..bytes.len()].copy_from_slice(&bytes);
            Ok(())
        })
    }

    /// fmi2DeSerializeFMUstate: a new state of this instance, checked through and through.
    pub fn deserialize_fmu_state(&mut self, bytes: &[u8]) -> Result<FmuState, Error> {
        self.guarded(Func::DeSerializeFMUstate, "fmi2DeSerializeFMUstate", |inst| {
            let snap: Snapshot<M> = snapshot::decode(&inst.guid, bytes)?;
            inst.check_snapshot(&snap).map_err(|e| format!("the serialized state is inconsistent: {e}"))?;
            let b = Box::new(snap);
            let h = Self::handle(&b);
            inst.states.push(b);
            Ok(h)
        })
    }

    // -----------------------------------------------------------------------------------------
    // Co-simulation

    /// fmi2DoStep. Every argument is checked before the model runs; no allocation unless it fails.
    pub fn do_step(&mut self, tc: f64, h: f64, no_set_fmu_state_prior: bool) -> Result<(), Error> {
        let _ = no_set_fmu_state_prior; // states are copies: restoring an older one is always possible
        self.guarded(Func::DoStep, "fmi2DoStep", |inst| {
            if !tc.is_finite() || tc.abs() > MAX_TIME {
                return Err(format!("currentCommunicationPoint = {tc} is not a finite time within +-{MAX_TIME:e} s"));
            }
            if !h.is_finite() || h <= 0.0 {
                return Err(format!("communicationStepSize = {h} must be finite and > 0"));
            }
            if h > MAX_STEP_SIZE {
                return Err(format!("communicationStepSize = {h} exceeds the runtime's limit of {MAX_STEP_SIZE:e} s"));
            }
            let t = inst.time;
            if (tc - t).abs() > TC_REL_TOL * h {
                return Err(format!(
                    "currentCommunicationPoint = {tc}, but the FMU is at t = {t} (the previous point plus its step; \
                     tolerance {TC_REL_TOL:e} x communicationStepSize = {h})"
                ));
            }
            let t1 = tc + h;
            if t1.abs() > MAX_TIME || ((t1 - tc) - h).abs() > TC_REL_TOL * h {
                return Err(format!(
                    "communicationStepSize = {h} from currentCommunicationPoint = {tc} ends at {t1}, which is beyond \
                     +-{MAX_TIME:e} s or not resolved by f64 at this time"
                ));
            }
            if let Some(stop) = inst.stop_time {
                if t1 > stop + time_tol(stop) {
                    return Err(format!("the step from {tc} by {h} ends after stopTime = {stop}"));
                }
            }
            inst.model.check_step(&inst.store, tc, h).map_err(|e| e.0)?;
            let mut log = Log::new(&mut inst.logger);
            inst.model.do_step(&mut inst.store, tc, h, &mut log).map_err(|e| e.0)?;
            inst.dirty = false;
            inst.check_computed()?;
            // The importer's point plus the step: no drift between the two clocks.
            inst.time = t1;
            Ok(())
        })
    }

    pub fn cancel_step(&mut self) -> Result<(), Error> {
        // Only legal in stepInProgress, which a synchronous FMU never enters: the guard rejects it.
        self.guarded(Func::CancelStep, "fmi2CancelStep", |_| {
            Err("not supported: fmi2DoStep never returns fmi2Pending".into())
        })
    }

    fn not_provided<T>(&mut self, args: std::fmt::Arguments) -> Body<Reply<T>> {
        self.log(Level::Warning, Category::WARNING, args);
        Ok(Reply::Discard)
    }

    /// fmi2GetStatus: no kind is provided (there is never a pending step).
    pub fn get_status(&mut self, kind: i32) -> Result<Reply<Status>, Error> {
        self.guarded(Func::GetStatus, "fmi2GetStatus", |i| {
            i.not_provided(format_args!(
                "fmi2GetStatus: status kind {kind} is not provided: fmi2DoStep is synchronous and never returns \
                 fmi2Pending"
            ))
        })
    }

    /// fmi2GetRealStatus: fmi2LastSuccessfulTime (2) only.
    pub fn get_real_status(&mut self, kind: i32) -> Result<Reply<f64>, Error> {
        self.guarded(Func::GetStatus, "fmi2GetRealStatus", |i| {
            if kind as u32 != crate::sys::fmi2StatusKind_fmi2LastSuccessfulTime {
                return i.not_provided(format_args!(
                    "fmi2GetRealStatus: status kind {kind} is not provided (only fmi2LastSuccessfulTime)"
                ));
            }
            Ok(Reply::Value(i.time))
        })
    }

    pub fn get_integer_status(&mut self, kind: i32) -> Result<Reply<i32>, Error> {
        self.guarded(Func::GetStatus, "fmi2GetIntegerStatus", |i| {
            i.not_provided(format_args!(
                "fmi2GetIntegerStatus: status kind {kind} is not provided (FMI 2.0 defines no Integer status)"
            ))
        })
    }

    /// fmi2GetBooleanStatus: fmi2Terminated (3) only, always false (a crash is reported through
    /// outputs; the slave never asks to end the simulation).
    pub fn get_boolean_status(&mut self, kind: i32) -> Result<Reply<bool>, Error> {
        self.guarded(Func::GetStatus, "fmi2GetBooleanStatus", |i| {
            if kind as u32 != crate::sys::fmi2StatusKind_fmi2Terminated {
                return i.not_provided(format_args!(
                    "fmi2GetBooleanStatus: status kind {kind} is not provided (only fmi2Terminated)"
                ));
            }
            Ok(Reply::Value(false))
        })
    }

    pub fn get_string_status(&mut self, kind: i32) -> Result<Reply<String>, Error> {
        self.guarded(Func::GetStatus, "fmi2GetStringStatus", |i| {
            i.not_provided(format_args!(
                "fmi2GetStringStatus: status kind {kind} is not provided: there is never a pending step"
            ))
        })
    }

    // -----------------------------------------------------------------------------------------
    // Optional capabilities this runtime declares false

    pub fn get_directional_derivative(&mut self) -> Result<(), Error> {
        self.guarded(Func::GetDirectionalDerivative, "fmi2GetDirectionalDerivative", |_| {
            Err("not supported (providesDirectionalDerivative = false)".into())
        })
    }
    pub fn set_real_input_derivatives(&mut self) -> Result<(), Error> {
        self.guarded(Func::SetRealInputDerivatives, "fmi2SetRealInputDerivatives", |_| {
            Err("not supported (canInterpolateInputs = false): inputs are held over the step".into())
        })
    }
    pub fn get_real_output_derivatives(&mut self) -> Result<(), Error> {
        self.guarded(Func::GetRealOutputDerivatives, "fmi2GetRealOutputDerivatives", |_| {
            Err("not supported (maxOutputDerivativeOrder = 0)".into())
        })
    }
}

/// Formats the names and value references of a variable list (for the GUID and diagnostics).
pub fn describe(vars: &[Variable]) -> String {
    let mut s = String::new();
    for v in vars {
        let start = match v.start {
            Some(Start::Real(x)) => format!("{x:?}"),
            Some(Start::Integer(x)) => x.to_string(),
            Some(Start::Boolean(x)) => x.to_string(),
            Some(Start::String(x)) => format!("{x:?}"),
            None => "-".into(),
        };
        let _ = writeln!(s, "{} {} {:?} {:?} {:?} {}", v.vr, v.name, v.ty, v.causality, v.variability, start);
    }
    s
}
