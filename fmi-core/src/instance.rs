//! One FMU instance, as both standards see it: the values and their dispatch by value
//! reference, the setter and step checks, the FMU states, and the one guard of every call.
//!
//! A standard's crate (fmi2-cs, fmi3-cs) wraps an [`Instance`] with its [`Dialect`]: each of its
//! functions is one call of [`Instance::guarded`] (its table's cell, catch_unwind, the error
//! logged as "<function>: <why>") around the bodies here, which return the reason of a refusal
//! as a String and name no function of either standard.

use std::ffi::CStr;
use std::fmt::Write as _;
use std::marker::PhantomData;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::PathBuf;

use serde::{Deserialize, Serialize};

use crate::fmt::{Num, Time};
use crate::logging::{Category, Level, Log, Logger};
use crate::model::{Causality, Initial, Model, Start, Store, Type, Variability, Variable};
use crate::snapshot;
use crate::states::{Call, Dialect, Named, State};

/// The tolerance of the stopTime check: 1e-9 x max(1, |t|). The check of
/// currentCommunicationPoint does not use it: see [`TC_REL_TOL`].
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

/// currentCommunicationPoint must equal the previous one plus its step, up to TC_REL_TOL x
/// communicationStepSize: relative to the step, so that the check is as strict at t = 1e9 as at
/// t = 0 and a skipped or repeated step is never mistaken for rounding. A thousandth of a step is
/// far above the rounding of a master's t0 + k h (for |t| up to about 1e10 s at h = 1 ms) and far
/// below any step the master could have skipped.
pub const TC_REL_TOL: f64 = 1e-3;

/// A call that returned an error: the function and the logged reason.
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

/// An FMU state held by an instance. It is the address handed to the importer, but it is only
/// ever compared with the instance's own states, never dereferenced.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct FmuState(pub(crate) std::num::NonZeroUsize);

impl FmuState {
    /// The address handed to the importer.
    pub fn addr(self) -> usize {
        self.0.get()
    }
    /// The state of an address the importer passed (None for NULL).
    pub fn from_addr(a: usize) -> Option<Self> {
        std::num::NonZeroUsize::new(a).map(FmuState)
    }
    /// The state of an address the importer passed, or the error that names the standard's
    /// handle ("FMUstate is NULL", "FMUState is NULL").
    pub fn passed<D: crate::Dialect>(a: usize) -> Result<Self, String> {
        Self::from_addr(a).ok_or_else(|| format!("{} is NULL", D::FMU_STATE))
    }
}

/// Everything an FMU state holds: enough to continue exactly where it was saved. The same
/// bytes in both standards, so a state serialized by one restores in the other.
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

/// The result of a body: Err is the reason, which the guard logs.
pub type Body<T> = Result<T, String>;

/// What the setters and getters need of a variable, dense by value reference (the table's
/// Variable is read only to word a refusal).
#[derive(Clone, Copy, Debug)]
struct Slot {
    /// 0 Real, 1 Integer, 2 Boolean, 3 String; NONE: no variable.
    ty: u8,
    /// Bit per state: settable in Instantiated (1), InitializationMode (2), StepMode and Event
    /// Mode (4), Continuous-Time Mode (8: inputs only).
    settable: u8,
    input: bool,
    min: f64,
    max: f64,
}

const NONE: u8 = u8::MAX;
const NOT_SETTABLE: Slot = Slot { ty: NONE, settable: 0, input: false, min: 0.0, max: 0.0 };
const TIME: u8 = u8::MAX - 1;

fn state_bit(s: State) -> u8 {
    match s {
        State::Instantiated => 1,
        State::InitializationMode => 2,
        State::StepMode | State::EventMode => 4,
        State::ContinuousTimeMode => 8,
        _ => 0,
    }
}

fn slot_of(v: &Variable) -> Slot {
    let fixed_kind = matches!(
        (v.causality, v.variability),
        (_, Variability::Constant)
            | (Causality::Output | Causality::Local | Causality::CalculatedParameter | Causality::Independent, _)
    );
    let input = v.causality == Causality::Input;
    let mut settable = 0;
    if !fixed_kind {
        let exact_or_approx = matches!(v.effective_initial(), Some(Initial::Exact | Initial::Approx));
        if input || exact_or_approx {
            settable |= 1;
        }
        if input || v.effective_initial() == Some(Initial::Exact) {
            settable |= 2;
        }
        if input || (v.causality == Causality::Parameter && v.variability == Variability::Tunable) {
            settable |= 4;
        }
        if input {
            settable |= 8;
        }
    }
    let (min, max) = match v.ty {
        Type::Real { min, max, .. } => (min.unwrap_or(f64::NEG_INFINITY), max.unwrap_or(f64::INFINITY)),
        Type::Integer { min, max } => {
            (min.map(f64::from).unwrap_or(f64::NEG_INFINITY), max.map(f64::from).unwrap_or(f64::INFINITY))
        }
        _ => (f64::NEG_INFINITY, f64::INFINITY),
    };
    Slot { ty: v.ty.index(), settable, input, min, max }
}

fn panic_text(p: &(dyn std::any::Any + Send)) -> String {
    p.downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| p.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".into())
}

/// Parses fmuResourceLocation (`file:///a/b`, `file:/a/b`, `file:////a/b`, `file://localhost/a/b`,
/// percent-encoded; on Windows `file:///C:/a/b` and `file://host/share/b`); None if absent or not a
/// file URI. RFC 8089 by hand over percent-encoding: the full `url` crate brought IDNA and its
/// Unicode tables into every FMU binary for a host name the FMU never resolves.
pub fn resource_path(uri: &str) -> Option<PathBuf> {
    let rest = uri.strip_prefix("file:").or_else(|| uri.strip_prefix("FILE:"))?;
    let rest = rest.split(['?', '#']).next().unwrap_or("");
    // file://host/path: the authority is what lies between "//" and the next "/".
    let (host, path) = match rest.strip_prefix("//") {
        Some(a) if !a.starts_with('/') => a.split_at(a.find('/').unwrap_or(a.len())),
        _ => ("", rest),
    };
    let path = format!("/{}", path.trim_start_matches('/'));
    let decoded = percent_encoding::percent_decode_str(&path).decode_utf8().ok()?;
    file_path(host, &decoded)
}

#[cfg(windows)]
fn file_path(host: &str, path: &str) -> Option<PathBuf> {
    let p = path.replace('/', "\\");
    match host {
        // "\\C:\\a" -> "C:\\a"; a path without a drive keeps its root
        "" | "localhost" => {
            let drive = p.as_bytes().get(2) == Some(&b':') && p.as_bytes()[1].is_ascii_alphabetic();
            Some(PathBuf::from(if drive { &p[1..] } else { &p[..] }))
        }
        h => Some(PathBuf::from(format!("\\\\{h}{p}"))),
    }
}

#[cfg(not(windows))]
fn file_path(host: &str, path: &str) -> Option<PathBuf> {
    matches!(host, "" | "localhost").then(|| PathBuf::from(path))
}

/// An instance of model `M` under standard `D`.
pub struct Instance<M: Model, D: Dialect> {
    pub logger: Logger,
    guid: String,
    vars: &'static [Variable],
    /// value reference -> position in `vars`
    index: Vec<u32>,
    /// value reference -> what the setters and getters check (the independent variable too)
    slots: Vec<Slot>,
    /// The value reference of the independent variable, if the standard has one in the table
    /// (FMI 3.0: one past the model's largest); it reads as the instance's time.
    time_vr: Option<u32>,
    /// The Real variables the model computes (outputs, locals, calculated parameters), checked
    /// finite after every initialize() and do_step(): no NaN or inf reaches the importer.
    computed_reals: Vec<u32>,
    state: State,
    time: f64,
    start_time: f64,
    stop_time: Option<f64>,
    /// Set by setters before ExitInitializationMode: initialize() must run before a getter.
    /// After it, set by a setter of an input: the model answers them (`Model::answer`) before a
    /// getter, and DoStep clears it.
    dirty: bool,
    store: Store,
    model: M,
    resource_dir: Option<PathBuf>,
    /// Every FMU state this instance made and the importer has not freed; dropped with it.
    states: Vec<Box<Snapshot<M>>>,
    /// Co-Simulation or Model Exchange (crate::me), chosen at instantiation.
    interface: crate::me::Interface,
    dialect: PhantomData<D>,
}

impl<M: Model, D: Dialect> Instance<M, D> {
    /// A new instance with start values and the given logger (no argument checks); `time_vr`:
    /// the value reference of the independent variable, if the standard lists one.
    pub fn new(logger: Logger, time_vr: Option<u32>) -> Result<Self, String> {
        let vars = M::variables();
        let n = vars.iter().map(|v| v.vr as usize + 1).max().unwrap_or(0);
        let mut index = vec![u32::MAX; n];
        let mut slots = vec![NOT_SETTABLE; n.max(time_vr.map_or(0, |t| t as usize + 1))];
        for (i, v) in vars.iter().enumerate() {
            if index[v.vr as usize] != u32::MAX {
                return Err(format!("value reference {} is used twice (variable {})", v.vr, v.name));
            }
            index[v.vr as usize] = i as u32;
            slots[v.vr as usize] = slot_of(v);
        }
        if let Some(t) = time_vr {
            if slots[t as usize].ty != NONE {
                return Err(format!("value reference {t} of the independent variable is a variable of the table"));
            }
            slots[t as usize] = Slot { ty: TIME, ..NOT_SETTABLE };
        }
        Ok(Instance {
            logger,
            guid: crate::guid_of::<M>(),
            vars,
            index,
            slots,
            time_vr,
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
            interface: crate::me::Interface::CoSimulation,
            dialect: PhantomData,
        })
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
    pub fn set_resource_dir(&mut self, dir: Option<PathBuf>) {
        self.resource_dir = dir;
    }
    /// How many FMU states the instance holds (made by it and not yet freed).
    pub fn live_fmu_states(&self) -> usize {
        self.states.len()
    }
    pub fn variable(&self, vr: u32) -> Option<&'static Variable> {
        self.index.get(vr as usize).filter(|&&i| i != u32::MAX).map(|&i| &self.vars[i as usize])
    }
    /// The value reference of the independent variable, if the standard lists one.
    pub fn time_vr(&self) -> Option<u32> {
        self.time_vr
    }
    /// The interface the instance was made for.
    pub fn interface(&self) -> crate::me::Interface {
        self.interface
    }
    /// Chooses the interface (at instantiation, before any other call).
    pub fn set_interface(&mut self, i: crate::me::Interface) {
        self.interface = i;
    }
    pub fn start_time(&self) -> f64 {
        self.start_time
    }
    pub(crate) fn model_mut(&mut self) -> &mut M {
        &mut self.model
    }
    pub(crate) fn set_state(&mut self, s: State) {
        self.state = s;
    }
    pub(crate) fn set_time_value(&mut self, t: f64) {
        self.time = t;
    }
    /// The values, the model and the logger, borrowed at once.
    pub(crate) fn parts(&mut self) -> (&mut Store, &mut M, &mut Logger) {
        (&mut self.store, &mut self.model, &mut self.logger)
    }
    /// The states, time or inputs changed: the next getter refreshes the outputs first.
    pub(crate) fn mark_dirty(&mut self) {
        self.dirty = true;
    }
    pub(crate) fn clear_dirty(&mut self) {
        self.dirty = false;
    }
    pub(crate) fn check_computed_reals(&self) -> Result<(), String> {
        self.check_computed()
    }
    pub(crate) fn ensure_initialized_pub(&mut self) -> Result<(), String> {
        self.ensure_initialized()
    }

    pub fn log(&mut self, level: Level, cat: Category, args: std::fmt::Arguments) {
        self.logger.log(level, cat, args);
    }

    // -----------------------------------------------------------------------------------------
    // The guard

    /// The standard's words for the shared call `c` ([`Dialect::call`]).
    pub fn named(&self, c: Call) -> Named<D::Func> {
        D::call(c, M::model_exchange().is_some())
    }

    /// `body` under the guard of the standard's function for the shared call `c`.
    pub fn call<T>(&mut self, c: Call, body: impl FnOnce(&mut Self) -> Body<T>) -> Result<T, Error> {
        let n = self.named(c);
        self.guarded(n.func, n.name, body)
    }

    /// The one guard of every function with an instance: the standard's call-sequence table,
    /// then `body` under catch_unwind. An error (returned or a caught panic) is logged as
    /// "<name>: <why>", puts the instance in the error state and is returned.
    pub fn guarded<T>(
        &mut self,
        func: D::Func,
        name: &'static str,
        body: impl FnOnce(&mut Self) -> Body<T>,
    ) -> Result<T, Error> {
        if !D::allowed(func, self.state) {
            let s = self.state;
            let message = format!("illegal call in state {}", D::state_name(s));
            self.log(Level::Error, Category::ERROR, format_args!("{name}: {message}"));
            if s != State::Fatal {
                self.state = State::Error;
            }
            return Err(Error { function: name, message });
        }
        self.logger.call = name;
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
    // Mode changes (the bodies; the standard's crate names and guards them)

    /// The experiment (FMI 2.0 SetupExperiment, FMI 3.0 EnterInitializationMode's arguments):
    /// every argument is checked before anything is changed.
    pub fn setup_experiment(&mut self, tolerance: Option<f64>, start: f64, stop: Option<f64>) -> Body<()> {
        if let Some(tol) = tolerance {
            if !(tol.is_finite() && tol >= 0.0) {
                return Err(format!("tolerance = {} is not a finite, non-negative number", Num(tol)));
            }
        }
        if !(start.is_finite() && start.abs() <= MAX_TIME) {
            return Err(format!("startTime = {} is not a finite time within +-{MAX_TIME:e} s", Num(start)));
        }
        if let Some(stop) = stop {
            if !(stop.is_finite() && stop.abs() <= MAX_TIME && stop >= start) {
                return Err(format!(
                    "stopTime = {} is not a finite time within +-{MAX_TIME:e} s at or after startTime = {}",
                    Num(stop),
                    Num(start)
                ));
            }
        }
        self.start_time = start;
        self.time = start;
        self.stop_time = stop;
        Ok(())
    }

    pub fn enter_initialization_mode(&mut self) -> Body<()> {
        self.state = State::InitializationMode;
        self.dirty = true;
        Ok(())
    }

    /// Initializes the model and enters Step Mode (Co-Simulation) or Event Mode (Model
    /// Exchange), with a log line.
    pub fn exit_initialization_mode(&mut self, name: &str) -> Body<()> {
        self.dirty = true;
        self.ensure_initialized()?;
        self.state = match self.interface {
            crate::me::Interface::CoSimulation => State::StepMode,
            crate::me::Interface::ModelExchange => State::EventMode,
        };
        let t = self.time;
        self.log(Level::Ok, Category::EVENTS, format_args!("{name}: initialized at t = {}", Time(t)));
        Ok(())
    }

    pub fn terminate(&mut self) -> Body<()> {
        self.state = State::Terminated;
        Ok(())
    }

    /// Back to the state after instantiation (FMU states the instance holds stay valid: the
    /// importer may still restore or free them), with a log line.
    pub fn reset(&mut self, name: &str) -> Body<()> {
        self.state = State::Instantiated;
        self.time = 0.0;
        self.start_time = 0.0;
        self.stop_time = None;
        self.dirty = true;
        self.store = Store::from_starts(self.vars);
        self.model = M::new();
        self.log(Level::Ok, Category::EVENTS, format_args!("{name}: back to the state after {}", D::INSTANTIATE));
        Ok(())
    }

    /// Runs initialize() if a setter changed something since it last ran; between steps,
    /// Model::answer if an input was set since the last step or answer (direct feedthrough).
    fn ensure_initialized(&mut self) -> Result<(), String> {
        let me = matches!(self.state, State::EventMode | State::ContinuousTimeMode);
        if self.dirty && (me || matches!(self.state, State::InitializationMode | State::StepMode)) {
            let mut log = Log::new(&mut self.logger);
            if self.state == State::InitializationMode {
                self.model.initialize(&mut self.store, self.start_time, &mut log).map_err(|e| e.0)?;
            } else if me {
                // Model Exchange: the outputs of the states, time and inputs now.
                let t = self.time;
                let c = self.model.continuous().ok_or("the model has no continuous part")?;
                c.refresh(&mut self.store, t).map_err(|e| e.0)?;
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

    /// Looks up every value reference of a call as a variable of base type `ty` (0..3; the
    /// independent variable is a Real).
    pub fn lookup(&self, vrs: &[u32], ty: u8) -> Body<()> {
        for &vr in vrs {
            let found = self.slots.get(vr as usize).map_or(NONE, |s| s.ty);
            if found == ty || (found == TIME && ty == 0) {
                continue;
            }
            return Err(match found {
                NONE => format!("value reference {vr} is unknown"),
                TIME => format!(
                    "value reference {vr} (time) is a {}, not a {}",
                    D::TYPE_NAMES[0],
                    D::TYPE_NAMES[ty as usize]
                ),
                t => format!(
                    "value reference {vr} ({}) is a {}, not a {}",
                    self.variable(vr).map_or("?", |v| v.name),
                    D::TYPE_NAMES[t as usize],
                    D::TYPE_NAMES[ty as usize]
                ),
            });
        }
        Ok(())
    }

    /// The body of every getter after [`Instance::lookup`]: initialize() if needed, then `read`
    /// for each value (the independent variable reads as the time, `read` is not called).
    pub fn get_looked_up(&mut self, vrs: &[u32], mut read: impl FnMut(usize, &Store, usize)) -> Body<()> {
        self.ensure_initialized()?;
        for (k, &vr) in vrs.iter().enumerate() {
            read(k, &self.store, vr as usize);
        }
        Ok(())
    }

    /// The Reals of `vrs` into `out` (the same length), the independent variable as the time.
    pub fn get_reals(&mut self, vrs: &[u32], out: &mut [f64]) -> Body<()> {
        self.lookup(vrs, 0)?;
        self.ensure_initialized()?;
        let time = self.time_vr.unwrap_or(u32::MAX);
        for (o, &vr) in out.iter_mut().zip(vrs) {
            *o = if vr == time { self.time } else { self.store.reals[vr as usize] };
        }
        Ok(())
    }

    /// Lookup, then [`Instance::get_looked_up`].
    pub fn get_with(&mut self, vrs: &[u32], ty: u8, read: impl FnMut(usize, &Store, usize)) -> Body<()> {
        self.lookup(vrs, ty)?;
        self.get_looked_up(vrs, read)
    }

    pub fn string_value(&self, vr: u32) -> &CStr {
        &self.store.strings[vr as usize]
    }

    /// Why the variable of `vr` cannot be set now (spec conditions on causality, variability,
    /// initial and the state).
    fn not_settable(&self, vr: u32) -> String {
        if self.slots[vr as usize].ty == TIME {
            return "is the independent variable and cannot be set".into();
        }
        let Some(v) = self.variable(vr) else { return "is unknown".into() };
        let what = match (v.causality, v.variability) {
            (_, Variability::Constant) => Some("a constant"),
            (Causality::Output, _) => Some("an output"),
            (Causality::Local, _) => Some("a local variable"),
            (Causality::CalculatedParameter, _) => Some("a calculated parameter"),
            (Causality::Independent, _) => Some("the independent variable"),
            _ => None,
        };
        if let Some(w) = what {
            format!("is {w} and cannot be set")
        } else if v.variability == Variability::Fixed {
            format!(
                "is a fixed parameter and can only be set before {}ExitInitializationMode (the instance is in \
                 state {})",
                D::PREFIX,
                D::state_name(self.state)
            )
        } else {
            format!("cannot be set in state {}", D::state_name(self.state))
        }
    }

    fn var_name(&self, vr: u32) -> &'static str {
        if Some(vr) == self.time_vr {
            "time"
        } else {
            self.variable(vr).map_or("?", |v| v.name)
        }
    }

    /// The body of every setter: every (vr, value) is checked (a variable of base type `ty`,
    /// settable now, within its range, else `valid` words why) before any is applied, so an
    /// error changes nothing. One pass over the dense slots; the table is read only to word a
    /// refusal.
    pub fn set_with<T: Copy>(
        &mut self,
        vrs: &[u32],
        vals: &[T],
        ty: u8,
        valid: impl Fn(&Variable, T) -> Result<(), String>,
        range: impl Fn(T) -> f64,
        mut apply: impl FnMut(&mut Store, usize, T),
    ) -> Body<()> {
        let bit = state_bit(self.state);
        let (mut input, mut parameter) = (false, false);
        for (&vr, &x) in vrs.iter().zip(vals) {
            let s = self.slots.get(vr as usize).copied().unwrap_or(NOT_SETTABLE);
            if s.ty != ty && !(s.ty == TIME && ty == 0) {
                self.lookup(&[vr], ty)?;
            }
            if s.settable & bit == 0 {
                return Err(format!("variable {} (value reference {vr}) {}", self.var_name(vr), self.not_settable(vr)));
            }
            input |= s.input;
            parameter |= !s.input;
            let y = range(x);
            // NaN fails both comparisons: `valid` words it.
            if !(y >= s.min && y <= s.max) {
                let v = self.variable(vr).expect("a settable variable is in the table");
                let e = valid(v, x).err().unwrap_or_else(|| format!("the value {y:?} is out of range"));
                return Err(format!("variable {} (value reference {vr}): {e}; nothing was set", v.name));
            }
        }
        for (&vr, &x) in vrs.iter().zip(vals) {
            apply(&mut self.store, vr as usize, x);
            if self.slots[vr as usize].input {
                self.store.mark_input_set(vr);
            }
        }
        if parameter {
            self.store.parameters_changed();
        }
        if input {
            self.store.inputs_changed();
        }
        if matches!(self.state, State::Instantiated | State::InitializationMode) || input {
            self.dirty = true;
        }
        Ok(())
    }

    /// Why a Real cannot be set to `x` (not finite, outside its range).
    pub fn valid_real(v: &Variable, x: f64) -> Result<(), String> {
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

    /// Why an Integer cannot be set to `x` (outside its range).
    pub fn valid_integer(v: &Variable, x: i32) -> Result<(), String> {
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

    /// Sets Reals.
    pub fn set_reals(&mut self, vrs: &[u32], vals: &[f64]) -> Body<()> {
        // A non-finite value is out of every range (NaN compares false, inf is beyond it).
        let range = |x: f64| if x.is_finite() { x } else { f64::NAN };
        self.set_with(vrs, vals, 0, Self::valid_real, range, |s, vr, x| s.reals[vr] = x)
    }
    /// Sets Integers.
    pub fn set_integers(&mut self, vrs: &[u32], vals: &[i32]) -> Body<()> {
        self.set_with(vrs, vals, 1, Self::valid_integer, f64::from, |s, vr, x| s.integers[vr] = x)
    }
    /// Sets Booleans given as integers (C bools): anything but 1 and 0 is refused, naming
    /// `true_false` ("fmi2True (1) nor fmi2False (0)").
    pub fn set_booleans_c<T: Copy + Into<i64>>(&mut self, vrs: &[u32], vals: &[T], true_false: &str) -> Body<()> {
        let valid = |_: &Variable, x: T| Err(format!("the value {} is neither {true_false}", x.into()));
        let range = |x: T| if matches!(x.into(), 0 | 1) { 0.0 } else { f64::NAN };
        self.set_with(vrs, vals, 2, valid, range, |s, vr, x| s.booleans[vr] = x.into() != 0)
    }
    /// Sets Booleans.
    pub fn set_booleans(&mut self, vrs: &[u32], vals: &[bool]) -> Body<()> {
        self.set_with(vrs, vals, 2, |_, _| Ok(()), |_| 0.0, |s, vr, x| s.booleans[vr] = x)
    }
    /// Sets Strings; None is a NULL string (or one with a NUL inside).
    pub fn set_strings(&mut self, vrs: &[u32], vals: &[Option<&CStr>]) -> Body<()> {
        let valid = |_: &Variable, _: Option<&CStr>| {
            Err("the value is a NULL string (or contains a NUL character)".to_string())
        };
        let range = |p: Option<&CStr>| if p.is_some() { 0.0 } else { f64::NAN };
        // The importer's strings are valid only during the call: copy them.
        self.set_with(vrs, vals, 3, valid, range, |s, vr, p| s.strings[vr] = p.map(CStr::to_owned).unwrap_or_default())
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
            .ok_or_else(|| format!("{} {:#x} was not made by this instance (or was freed)", D::FMU_STATE, s.addr()))
    }

    /// GetFMUstate: a new state, or `into` overwritten.
    pub fn get_fmu_state(&mut self, into: Option<FmuState>) -> Body<FmuState> {
        let snap = self.snapshot();
        match into {
            None => {
                let b = Box::new(snap);
                let h = Self::handle(&b);
                self.states.push(b);
                Ok(h)
            }
            Some(s) => {
                let k = self.position(s)?;
                *self.states[k] = snap;
                Ok(s)
            }
        }
    }

    /// Checks a snapshot (deserialized, or held in memory) against this model's table and the
    /// model's own invariants before it may replace the instance's state.
    fn check_snapshot(&self, s: &Snapshot<M>) -> Result<(), String> {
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
            return Err(format!("the state was saved in state {}, which cannot be restored", D::state_name(s.state)));
        }
        let me_state = matches!(s.state, State::EventMode | State::ContinuousTimeMode);
        let cs_state = s.state == State::StepMode;
        let me = self.interface == crate::me::Interface::ModelExchange;
        if (me_state && !me) || (cs_state && me) {
            return Err(format!(
                "the state was saved in state {} by an instance of the other interface",
                D::state_name(s.state)
            ));
        }
        let time_ok = |t: f64| t.is_finite() && t.abs() <= MAX_TIME;
        if !time_ok(s.time) || !time_ok(s.start_time) || s.time < s.start_time {
            return Err(format!(
                "the state's time {} (start {}) is not a finite time within +-{MAX_TIME:e} s at or after its start",
                Num(s.time),
                Num(s.start_time)
            ));
        }
        if let Some(stop) = s.stop_time {
            if !time_ok(stop) || stop < s.start_time {
                return Err(format!("the state's stopTime {} is not a finite time after its start", Num(stop)));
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

    /// SetFMUstate; it also recovers an instance from the error state.
    pub fn set_fmu_state(&mut self, s: FmuState) -> Body<()> {
        let k = self.position(s)?;
        self.check_snapshot(&self.states[k]).map_err(|e| format!("the {} is inconsistent: {e}", D::FMU_STATE))?;
        let snap = &self.states[k];
        self.state = snap.state;
        self.time = snap.time;
        self.start_time = snap.start_time;
        self.stop_time = snap.stop_time;
        self.dirty = snap.dirty;
        self.store.clone_from(&snap.store);
        self.model.clone_from(&snap.model);
        Ok(())
    }

    /// FreeFMUstate; None (a NULL state) is ignored, as both standards say.
    pub fn free_fmu_state(&mut self, s: Option<FmuState>) -> Body<()> {
        if let Some(s) = s {
            let k = self.position(s)?;
            self.states.swap_remove(k);
        }
        Ok(())
    }

    /// The serialized bytes of `s`.
    pub fn serialize_fmu_state(&self, s: FmuState) -> Body<Vec<u8>> {
        let k = self.position(s)?;
        snapshot::encode(&self.guid, &*self.states[k])
    }

    /// SerializeFMUstate into the importer's buffer of `size` bytes (None: NULL).
    pub fn serialize_into(&self, s: FmuState, buf: Option<&mut [u8]>, size: usize) -> Body<()> {
        let bytes = self.serialize_fmu_state(s)?;
        if size < bytes.len() {
            return Err(format!(
                "the buffer has {size} bytes, the state needs {} (ask {}Serialized{}Size)",
                bytes.len(),
                D::PREFIX,
                D::FMU_STATE
            ));
        }
        let out = buf.ok_or("serializedState is NULL")?;
        out[..bytes.len()].copy_from_slice(&bytes);
        Ok(())
    }

    /// DeSerializeFMUstate: a new state of this instance, checked through and through.
    pub fn deserialize_fmu_state(&mut self, bytes: &[u8]) -> Body<FmuState> {
        let snap: Snapshot<M> = snapshot::decode(&self.guid, bytes)?;
        self.check_snapshot(&snap).map_err(|e| format!("the serialized state is inconsistent: {e}"))?;
        let b = Box::new(snap);
        let h = Self::handle(&b);
        self.states.push(b);
        Ok(h)
    }

    // -----------------------------------------------------------------------------------------
    // Co-simulation

    /// DoStep. Every argument is checked before the model runs; no allocation unless it fails.
    pub fn do_step(&mut self, tc: f64, h: f64) -> Body<()> {
        if !tc.is_finite() || tc.abs() > MAX_TIME {
            return Err(format!(
                "currentCommunicationPoint = {} is not a finite time within +-{MAX_TIME:e} s",
                Num(tc)
            ));
        }
        if !h.is_finite() || h <= 0.0 {
            return Err(format!("communicationStepSize = {} must be finite and > 0", Num(h)));
        }
        if h > MAX_STEP_SIZE {
            return Err(format!(
                "communicationStepSize = {} exceeds the runtime's limit of {MAX_STEP_SIZE:e} s",
                Num(h)
            ));
        }
        let t = self.time;
        if (tc - t).abs() > TC_REL_TOL * h {
            return Err(format!(
                "currentCommunicationPoint = {}, but the FMU is at t = {} (off by {}: the previous point plus its \
                 step; tolerance {TC_REL_TOL:e} x communicationStepSize = {})",
                Num(tc),
                Num(t),
                Num(tc - t),
                Num(h)
            ));
        }
        let t1 = tc + h;
        if t1.abs() > MAX_TIME || ((t1 - tc) - h).abs() > TC_REL_TOL * h {
            return Err(format!(
                "communicationStepSize = {} from currentCommunicationPoint = {} ends at {}, which is beyond \
                 +-{MAX_TIME:e} s or not resolved by f64 at this time",
                Num(h),
                Num(tc),
                Num(t1)
            ));
        }
        if let Some(stop) = self.stop_time {
            if t1 > stop + time_tol(stop) {
                return Err(format!("the step from {} by {} ends after stopTime = {}", Num(tc), Num(h), Num(stop)));
            }
        }
        self.model.check_step(&self.store, tc, h).map_err(|e| e.0)?;
        let mut log = Log::new(&mut self.logger);
        self.model.do_step(&mut self.store, tc, h, &mut log).map_err(|e| e.0)?;
        self.dirty = false;
        self.check_computed()?;
        // The importer's point plus the step: no drift between the two clocks.
        self.time = t1;
        Ok(())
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

#[cfg(test)]
mod tests {
    use super::resource_path;
    use std::path::PathBuf;

    #[cfg(not(windows))]
    #[test]
    fn resource_locations_as_importers_write_them() {
        let p = |s: &str| resource_path(s).map(|p| p.to_string_lossy().into_owned());
        for uri in ["file:///a/b", "file:/a/b", "file:////a/b", "file://localhost/a/b", "file:///a/b?x#y"] {
            assert_eq!(p(uri).as_deref(), Some("/a/b"), "{uri}");
        }
        assert_eq!(resource_path("file:///tmp/my%20fmu/r%C3%A9s"), Some(PathBuf::from("/tmp/my fmu/rés")));
        assert_eq!(p("file:///"), Some("/".into()));
        for bad in ["", "/a/b", "http://a/b", "file://server/a/b", "file:///a/%FF"] {
            assert_eq!(resource_path(bad), None, "{bad}");
        }
    }
}
