//! One FMI 3.0 instance and the safe API of the fmi3 functions.
//!
//! Each method is one call of the core's guard (the FMI 3.0 call-sequence table of
//! [`crate::states`], catch_unwind, the error logged) around the core's body
//! ([`fmi_core::Instance`]), which owns the values, the setter and step checks and the FMU
//! states, so the FMI 2.0 and 3.0 interfaces of one model behave alike to the bit. This crate
//! adds what FMI 3.0 defines differently: its table, its type names (Float64, Int32, ...), the
//! independent variable `time`, fmi3EnterInitializationMode's arguments, nValues, and
//! fmi3DoStep's output flags.

use std::ffi::{CStr, CString};
use std::sync::Arc;

use fmi_core::instance::Body;
use fmi_core::logging::{Category, Level, LogMessage, Logger};
use fmi_core::{Call, Causality, Error, FmuState, Model, Type, Variable};

use crate::states::{Fmi3, Func, State};

/// The core instance under the FMI 3.0 table.
pub type Core<M> = fmi_core::Instance<M, Fmi3>;

/// Where an instance's messages go in the Rust API (tests, drivers).
pub type Sink = Arc<dyn Fn(&LogMessage) + Send + Sync>;

/// The FMI 3.0 base types (all thirteen of the C API; the tables use Float64, Int32, Boolean and
/// String, and Int64 to access their enumerations).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Ty {
    Float32,
    Float64,
    Int8,
    UInt8,
    Int16,
    UInt16,
    Int32,
    UInt32,
    Int64,
    UInt64,
    Boolean,
    String,
    Binary,
    Clock,
}

impl Ty {
    pub fn name(self) -> &'static str {
        match self {
            Ty::Float32 => "Float32",
            Ty::Float64 => "Float64",
            Ty::Int8 => "Int8",
            Ty::UInt8 => "UInt8",
            Ty::Int16 => "Int16",
            Ty::UInt16 => "UInt16",
            Ty::Int32 => "Int32",
            Ty::UInt32 => "UInt32",
            Ty::Int64 => "Int64",
            Ty::UInt64 => "UInt64",
            Ty::Boolean => "Boolean",
            Ty::String => "String",
            Ty::Binary => "Binary",
            Ty::Clock => "Clock",
        }
    }
    /// The FMI 3.0 access type of a table variable: an enumeration is read and written with
    /// fmi3GetInt64 and fmi3SetInt64 (FMI 3.0 section 2.4.7.4), whatever the store keeps.
    pub fn of_var(v: &Variable) -> Ty {
        if v.enumeration.is_some() {
            Ty::Int64
        } else {
            Ty::of(&v.ty)
        }
    }
    /// The FMI 3.0 element of a table variable: Enumeration, or its type's name.
    pub fn element(v: &Variable) -> &'static str {
        if v.enumeration.is_some() {
            "Enumeration"
        } else {
            Ty::of(&v.ty).name()
        }
    }
    /// The FMI 3.0 type of a base type (an Integer is an Int32).
    pub fn of(t: &Type) -> Ty {
        match t {
            Type::Real { .. } => Ty::Float64,
            Type::Integer { .. } => Ty::Int32,
            Type::Boolean => Ty::Boolean,
            Type::String => Ty::String,
        }
    }
}

/// The value reference of the independent variable `time` (FMI 3.0 requires exactly one
/// independent variable): one past the table's largest, so the table stays the model's.
pub fn time_vr<M: Model>() -> u32 {
    M::variables().iter().map(|v| v.vr + 1).max().unwrap_or(0)
}

/// The instantiationToken: the FMI 2.0 GUID of the same table, so both interfaces of a binary
/// belong to one variable table and a serialized state of one restores in the other.
pub fn instantiation_token<M: Model>() -> String {
    fmi_core::guid_of::<M>()
}

/// What fmi3DoStep reports besides its status.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepResult {
    pub event_handling_needed: bool,
    pub terminate_simulation: bool,
    pub early_return: bool,
    pub last_successful_time: f64,
}

/// An instance of model `M` (behind `fmi3Instance` in the C API).
pub struct Instance<M: Model> {
    pub(crate) core: Core<M>,
    /// The strings handed out by the last fmi3GetString (valid until the next call).
    pub(crate) strings: Vec<CString>,
}

/// nValues must equal the number of value references (every variable is a scalar).
fn n_values(vrs: &[u32], n: usize) -> Body<()> {
    if n == vrs.len() {
        return Ok(());
    }
    let k = vrs.len();
    Err(format!("nValues = {n}, but the {k} value references are scalars and need {k} values"))
}

/// Debug logging and Model Exchange's vectors: the core's safe API of the calls both standards
/// share ([`fmi_core::Shared`]).
impl<M: Model> fmi_core::Shared<M, Fmi3> for Instance<M> {
    fn core_mut(&mut self) -> &mut Core<M> {
        &mut self.core
    }
}

impl<M: Model> Instance<M> {
    /// fmi3InstantiateCoSimulation with a Rust sink for the messages. Errors are passed to the
    /// sink as well.
    pub fn instantiate(
        instance_name: &str,
        token_given: &str,
        resource_path: Option<&str>,
        logging_on: bool,
        event_mode_used: bool,
        required_intermediate_variables: &[u32],
        sink: Sink,
    ) -> Result<Self, Error> {
        let name = if instance_name.is_empty() { "?" } else { instance_name };
        let extra = M::info().extra_log_categories;
        let logger = Logger::with_closure(name, extra, logging_on, move |m: &LogMessage| sink(m));
        Self::instantiate_with(
            logger,
            instance_name,
            token_given,
            resource_path,
            event_mode_used,
            required_intermediate_variables,
        )
    }

    /// The checks of fmi3InstantiateCoSimulation after the C arguments were converted.
    pub(crate) fn instantiate_with(
        logger: Logger,
        instance_name: &str,
        token_given: &str,
        resource_path: Option<&str>,
        event_mode_used: bool,
        required_intermediate_variables: &[u32],
    ) -> Result<Self, Error> {
        let (i, t, r) = (instance_name, token_given, resource_path);
        let req = required_intermediate_variables;
        Self::instantiate_for(logger, "fmi3InstantiateCoSimulation", i, t, r, event_mode_used, req)
    }

    /// The checks of fmi3InstantiateModelExchange after the C arguments were converted.
    pub(crate) fn instantiate_model_exchange_with(
        logger: Logger,
        instance_name: &str,
        token_given: &str,
        resource_path: Option<&str>,
    ) -> Result<Self, Error> {
        let name = "fmi3InstantiateModelExchange";
        let mut inst = Self::instantiate_for(logger, name, instance_name, token_given, resource_path, false, &[])?;
        inst.core.set_interface(fmi_core::Interface::ModelExchange);
        Ok(inst)
    }

    /// fmi3InstantiateModelExchange with a Rust sink for the messages.
    pub fn instantiate_model_exchange(
        instance_name: &str,
        token_given: &str,
        resource_path: Option<&str>,
        logging_on: bool,
        sink: Sink,
    ) -> Result<Self, Error> {
        let name = if instance_name.is_empty() { "?" } else { instance_name };
        let extra = M::info().extra_log_categories;
        let logger = Logger::with_closure(name, extra, logging_on, move |m: &LogMessage| sink(m));
        Self::instantiate_model_exchange_with(logger, instance_name, token_given, resource_path)
    }

    fn instantiate_for(
        mut logger: Logger,
        function: &'static str,
        instance_name: &str,
        token_given: &str,
        resource_path: Option<&str>,
        event_mode_used: bool,
        required_intermediate_variables: &[u32],
    ) -> Result<Self, Error> {
        let fail = |logger: &mut Logger, message: String| {
            logger.log(Level::Error, Category::ERROR, format_args!("{function}: {message}"));
            Error { function, message }
        };
        if instance_name.trim().is_empty() {
            return Err(fail(&mut logger, "instanceName is NULL or empty".into()));
        }
        let token = instantiation_token::<M>();
        if token_given != token {
            return Err(fail(
                &mut logger,
                format!(
                    "instantiationToken is \"{token_given}\", expected \"{token}\": the modelDescription.xml \
                     does not belong to this binary"
                ),
            ));
        }
        if event_mode_used {
            return Err(fail(&mut logger, "eventModeUsed = true, but the FMU declares hasEventMode = false".into()));
        }
        if let Some(vr) = required_intermediate_variables.first() {
            return Err(fail(
                &mut logger,
                format!(
                    "requiredIntermediateVariables names value reference {vr}, but the FMU declares \
                     providesIntermediateUpdate = false (no variable can be accessed in Intermediate Update Mode)"
                ),
            ));
        }
        // earlyReturnAllowed needs nothing: the FMU never returns early (mightReturnEarlyFromDoStep
        // = false), which the importer must accept either way.
        let mut core = match Core::<M>::new(logger, Some(time_vr::<M>())) {
            Ok(c) => c,
            Err(e) => return Err(fail(&mut Logger::silent(&[]), e)),
        };
        core.set_resource_dir(resource_path.filter(|p| !p.is_empty()).map(std::path::PathBuf::from));
        core.log(
            Level::Ok,
            Category::EVENTS,
            format_args!("{function}: instance \"{instance_name}\" of {} created", M::info().model_identifier),
        );
        Ok(Instance { core, strings: Vec::new() })
    }

    /// [`Instance::instantiate`] with a closure sink.
    pub fn with_logger(
        instance_name: &str,
        instantiation_token: &str,
        logging_on: bool,
        sink: impl Fn(&LogMessage) + Send + Sync + 'static,
    ) -> Result<Self, Error> {
        Self::instantiate(instance_name, instantiation_token, None, logging_on, false, &[], Arc::new(sink))
    }

    // -----------------------------------------------------------------------------------------
    // Read access

    pub fn state(&self) -> State {
        State::of_core(self.core.state())
    }
    pub fn time(&self) -> f64 {
        self.core.time()
    }
    pub fn core(&self) -> &Core<M> {
        &self.core
    }
    pub fn resource_dir(&self) -> Option<&std::path::Path> {
        self.core.resource_dir()
    }
    pub fn live_fmu_states(&self) -> usize {
        self.core.live_fmu_states()
    }

    // -----------------------------------------------------------------------------------------
    // Mode changes

    /// fmi3EnterInitializationMode (with the experiment of FMI 2.0's fmi2SetupExperiment).
    pub fn enter_initialization_mode(
        &mut self,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> Result<(), Error> {
        self.core.guarded(Func::EnterInitializationMode, "fmi3EnterInitializationMode", |c| {
            c.setup_experiment(tolerance, start, stop)?;
            c.enter_initialization_mode()
        })
    }

    pub fn exit_initialization_mode(&mut self) -> Result<(), Error> {
        // hasEventMode = false: the FMU goes straight to Step Mode.
        let name = "fmi3ExitInitializationMode";
        self.core.guarded(Func::ExitInitializationMode, name, |c| c.exit_initialization_mode(name))
    }

    // -----------------------------------------------------------------------------------------
    // Getters and setters

    /// A getter or setter of a type no variable has: Ok for no value references, else the
    /// error naming the first one.
    pub(crate) fn no_such_type(
        &mut self,
        name: &'static str,
        set: bool,
        vrs: &[u32],
        n: usize,
        ty: Ty,
    ) -> Result<(), Error> {
        let f = if set { Func::SetVariable } else { Func::GetVariable };
        self.core.guarded(f, name, |c| {
            if let Some(&vr) = vrs.first() {
                let t = c.variable(vr).map(|v| (v.name, Ty::of_var(v)));
                let t = t.or((Some(vr) == c.time_vr()).then_some(("time", Ty::Float64)));
                return Err(match t {
                    None => format!("value reference {vr} is unknown"),
                    Some((name, t)) => format!("value reference {vr} ({name}) is a {}, not a {}", t.name(), ty.name()),
                });
            }
            n_values(vrs, n)
        })
    }

    pub fn get_float64(&mut self, vrs: &[u32], out: &mut [f64]) -> Result<(), Error> {
        self.core.guarded(Func::GetVariable, "fmi3GetFloat64", |c| {
            c.lookup(vrs, 0)?;
            n_values(vrs, out.len())?;
            c.get_reals(vrs, out)
        })
    }
    pub fn get_int32(&mut self, vrs: &[u32], out: &mut [i32]) -> Result<(), Error> {
        self.core.guarded(Func::GetVariable, "fmi3GetInt32", |c| {
            lookup_integers(c, vrs, Ty::Int32)?;
            n_values(vrs, out.len())?;
            c.get_looked_up(vrs, |k, s, vr| out[k] = s.integers[vr])
        })
    }
    /// fmi3GetInt64: the enumerations (no variable is an Int64).
    pub fn get_int64(&mut self, vrs: &[u32], out: &mut [i64]) -> Result<(), Error> {
        self.core.guarded(Func::GetVariable, "fmi3GetInt64", |c| {
            lookup_integers(c, vrs, Ty::Int64)?;
            n_values(vrs, out.len())?;
            c.get_looked_up(vrs, |k, s, vr| out[k] = i64::from(s.integers[vr]))
        })
    }
    pub fn get_boolean(&mut self, vrs: &[u32], out: &mut [bool]) -> Result<(), Error> {
        self.core.guarded(Func::GetVariable, "fmi3GetBoolean", |c| {
            c.lookup(vrs, 2)?;
            n_values(vrs, out.len())?;
            c.get_looked_up(vrs, |k, s, vr| out[k] = s.booleans[vr])
        })
    }
    pub fn get_string(&mut self, vrs: &[u32]) -> Result<Vec<String>, Error> {
        let n = vrs.len();
        Ok(self.get_string_c(vrs, n)?.iter().map(|s| s.to_string_lossy().into_owned()).collect())
    }
    /// fmi3GetString for the C API: the strings are kept in the instance until the next call.
    pub(crate) fn get_string_c(&mut self, vrs: &[u32], n: usize) -> Result<&[CString], Error> {
        let mut strings = std::mem::take(&mut self.strings);
        strings.clear();
        let r = self.core.guarded(Func::GetVariable, "fmi3GetString", |c| {
            c.lookup(vrs, 3)?;
            n_values(vrs, n)?;
            c.get_looked_up(vrs, |_, s, vr| strings.push(s.strings[vr].clone()))
        });
        self.strings = strings;
        r.map(|()| &self.strings[..])
    }

    pub fn set_float64(&mut self, vrs: &[u32], vals: &[f64]) -> Result<(), Error> {
        self.core.guarded(Func::SetVariable, "fmi3SetFloat64", |c| {
            c.lookup(vrs, 0)?;
            n_values(vrs, vals.len())?;
            c.set_reals(vrs, vals)
        })
    }
    pub fn set_int32(&mut self, vrs: &[u32], vals: &[i32]) -> Result<(), Error> {
        self.core.guarded(Func::SetVariable, "fmi3SetInt32", |c| {
            lookup_integers(c, vrs, Ty::Int32)?;
            n_values(vrs, vals.len())?;
            c.set_integers(vrs, vals)
        })
    }
    /// fmi3SetInt64: the enumerations; a value beyond i32 is outside every item's range and
    /// refused as the core refuses one outside [min, max].
    pub fn set_int64(&mut self, vrs: &[u32], vals: &[i64]) -> Result<(), Error> {
        self.core.guarded(Func::SetVariable, "fmi3SetInt64", |c| {
            lookup_integers(c, vrs, Ty::Int64)?;
            n_values(vrs, vals.len())?;
            let mut narrow = Vec::with_capacity(vals.len());
            for (k, &x) in vals.iter().enumerate() {
                let v = c.variable(vrs[k]).expect("looked up");
                narrow.push(i32::try_from(x).map_err(|_| {
                    format!("variable {} (value reference {}): the value {x} is outside its items", v.name, v.vr)
                })?);
            }
            c.set_integers(vrs, &narrow)
        })
    }
    pub fn set_boolean(&mut self, vrs: &[u32], vals: &[bool]) -> Result<(), Error> {
        self.core.guarded(Func::SetVariable, "fmi3SetBoolean", |c| {
            c.lookup(vrs, 2)?;
            n_values(vrs, vals.len())?;
            c.set_booleans(vrs, vals)
        })
    }
    /// fmi3SetBoolean with the bytes of the C bools: anything but 0 and 1 is refused (a C
    /// importer may pass any byte).
    pub(crate) fn set_boolean_bytes(&mut self, vrs: &[u32], vals: &[u8]) -> Result<(), Error> {
        self.core.guarded(Func::SetVariable, "fmi3SetBoolean", |c| {
            c.lookup(vrs, 2)?;
            n_values(vrs, vals.len())?;
            c.set_booleans_c(vrs, vals, "fmi3True (1) nor fmi3False (0)")
        })
    }
    /// fmi3SetString; None is a NULL (or not UTF-8) string of the C API.
    pub fn set_string(&mut self, vrs: &[u32], vals: &[Option<&str>]) -> Result<(), Error> {
        self.core.guarded(Func::SetVariable, "fmi3SetString", |c| {
            c.lookup(vrs, 3)?;
            n_values(vrs, vals.len())?;
            let owned: Vec<Option<CString>> = vals.iter().map(|s| s.and_then(|s| CString::new(s).ok())).collect();
            let refs: Vec<Option<&CStr>> = owned.iter().map(|c| c.as_deref()).collect();
            c.set_strings(vrs, &refs)
        })
    }

    // -----------------------------------------------------------------------------------------
    // FMU state: fmi3FMUState is the address of a state the core holds, looked up, never
    // dereferenced.

    /// fmi3GetFMUState: a new state (`into` = None, a NULL *FMUState) or `into` overwritten.
    pub fn get_fmu_state(&mut self, into: Option<usize>) -> Result<usize, Error> {
        self.core.call(Call::GetFmuState, |c| {
            let into = into.map(FmuState::passed::<Fmi3>).transpose()?;
            Ok(c.get_fmu_state(into)?.addr())
        })
    }

    /// fmi3SetFMUState; it also recovers an instance from the error state.
    pub fn set_fmu_state(&mut self, addr: usize) -> Result<(), Error> {
        self.core.call(Call::SetFmuState, |c| c.set_fmu_state(FmuState::passed::<Fmi3>(addr)?))
    }

    /// fmi3FreeFMUState; None (NULL) is ignored.
    pub fn free_fmu_state(&mut self, addr: Option<usize>) -> Result<(), Error> {
        self.core.call(Call::FreeFmuState, |c| c.free_fmu_state(addr.and_then(FmuState::from_addr)))
    }

    pub fn serialized_fmu_state_size(&mut self, addr: usize) -> Result<usize, Error> {
        self.core
            .call(Call::SerializedFmuStateSize, |c| Ok(c.serialize_fmu_state(FmuState::passed::<Fmi3>(addr)?)?.len()))
    }

    pub fn serialize_fmu_state(&mut self, addr: usize) -> Result<Vec<u8>, Error> {
        self.core.call(Call::SerializeFmuState, |c| c.serialize_fmu_state(FmuState::passed::<Fmi3>(addr)?))
    }

    /// fmi3DeserializeFMUState: a new state of this instance, checked by the core.
    pub fn deserialize_fmu_state(&mut self, bytes: &[u8]) -> Result<usize, Error> {
        self.core.call(Call::DeserializeFmuState, |c| Ok(c.deserialize_fmu_state(bytes)?.addr()))
    }

    // -----------------------------------------------------------------------------------------
    // Co-simulation

    /// fmi3DoStep. The checks of the arguments are the core's (FMI 2.0 and 3.0 alike: finite,
    /// h > 0, tc the previous point plus its step); no allocation unless it fails. The FMU never
    /// returns early, never needs event handling and never asks to terminate.
    pub fn do_step(&mut self, tc: f64, h: f64, no_set_fmu_state_prior: bool) -> Result<StepResult, Error> {
        let _ = no_set_fmu_state_prior; // states are copies: restoring an older one is always possible
        self.core.guarded(Func::DoStep, "fmi3DoStep", |c| {
            c.do_step(tc, h)?;
            Ok(StepResult {
                event_handling_needed: false,
                terminate_simulation: false,
                early_return: false,
                last_successful_time: c.time(),
            })
        })
    }

    pub fn terminate(&mut self) -> Result<(), Error> {
        self.core.guarded(Func::Terminate, "fmi3Terminate", |c| c.terminate())
    }

    /// fmi3Reset: back to the state after instantiation (FMU states stay valid).
    pub fn reset(&mut self) -> Result<(), Error> {
        self.core.guarded(Func::Reset, "fmi3Reset", |c| c.reset("fmi3Reset"))
    }

    /// A function of a capability the FMU declares absent: the reason is logged, fmi3Error.
    pub fn unsupported(&mut self, func: Func, name: &'static str, why: &'static str) -> Result<(), Error> {
        self.core.guarded(func, name, |_| Err(format!("not supported: {why}")))
    }

    /// The check of a C argument the body cannot take (a NULL pointer), as an fmi3Error of `name`.
    pub(crate) fn refuse(&mut self, func: Func, name: &'static str, why: String) -> Result<(), Error> {
        self.core.guarded(func, name, |_| Err(why))
    }
}

/// The core's lookup of Integer slots, and each an Int32 (`ty`) or an enumeration (Int64) as the
/// function asks: the store keeps both with the Integers, FMI 3.0 reads them with two functions.
fn lookup_integers<M: Model>(c: &Core<M>, vrs: &[u32], ty: Ty) -> Result<(), String> {
    for &vr in vrs {
        if let Some(v) = c.variable(vr) {
            let t = Ty::of_var(v);
            if t != ty {
                return Err(format!("value reference {vr} ({}) is a {}, not a {}", v.name, Ty::element(v), ty.name()));
            }
        }
    }
    c.lookup(vrs, 1)
}

/// The variables of the FMI 3.0 interface: the table, then the independent variable.
pub fn variables_with_time<M: Model>() -> Vec<Variable> {
    let mut v = M::variables().to_vec();
    let mut t = Variable::output("time", time_vr::<M>(), "s", "Simulation time (the independent variable)");
    t.causality = Causality::Independent;
    t.start = None;
    v.push(t);
    v
}

// ---------------------------------------------------------------------------------------------
// Model Exchange (the core's bodies, fmi_core::me, under the FMI 3.0 table)

const NO_EVENTS: &str = "not supported: hasEventMode = false: the FMU has no Event Mode";

/// A Model Exchange function's cell: a model without Model Exchange refuses them in every state
/// with its reason (its table row is the other interfaces').
fn me_func<M: Model>(f: Func) -> Func {
    if M::model_exchange().is_some() {
        f
    } else {
        Func::OtherInterface
    }
}

impl<M: Model> Instance<M> {
    fn me(&self) -> bool {
        self.core.interface() == fmi_core::Interface::ModelExchange
    }
    /// fmi3EnterEventMode (Model Exchange; a Co-Simulation instance has no Event Mode).
    pub fn enter_event_mode(&mut self) -> Result<(), Error> {
        let me = self.me();
        self.core.guarded(Func::EnterEventMode, "fmi3EnterEventMode", |c| {
            if !me {
                return Err(NO_EVENTS.into());
            }
            c.enter_event_mode()
        })
    }
    /// fmi3UpdateDiscreteStates.
    pub fn update_discrete_states(&mut self) -> Result<fmi_core::EventUpdate, Error> {
        let me = self.me();
        self.core.guarded(Func::UpdateDiscreteStates, "fmi3UpdateDiscreteStates", |c| {
            if !me {
                return Err(NO_EVENTS.into());
            }
            c.update_discrete_states()
        })
    }
    pub fn enter_continuous_time_mode(&mut self) -> Result<(), Error> {
        self.core.guarded(me_func::<M>(Func::EnterContinuousTimeMode), "fmi3EnterContinuousTimeMode", |c| {
            c.enter_continuous_time_mode()
        })
    }
    pub fn set_time(&mut self, t: f64) -> Result<(), Error> {
        self.core.guarded(me_func::<M>(Func::SetTime), "fmi3SetTime", |c| c.set_time(t))
    }
    /// fmi3GetDirectionalDerivative (`adjoint` false: sensitivity = J seed) or
    /// fmi3GetAdjointDerivative (true: sensitivity = J^T seed), fmi_core::jacobian.
    pub fn partial_derivatives(
        &mut self,
        adjoint: bool,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
        sensitivity: &mut [f64],
    ) -> Result<(), Error> {
        let call = if adjoint { Call::GetAdjointDerivative } else { Call::GetDirectionalDerivative };
        self.core.call(call, |c| {
            if adjoint {
                c.adjoint_derivative(unknowns, knowns, seed, sensitivity)
            } else {
                c.directional_derivative(unknowns, knowns, seed, sensitivity)
            }
        })
    }
    /// fmi3GetNumberOfContinuousStates (`states`) or fmi3GetNumberOfEventIndicators.
    pub fn get_number_of(&mut self, states: bool) -> Result<usize, Error> {
        let name = if states { "fmi3GetNumberOfContinuousStates" } else { "fmi3GetNumberOfEventIndicators" };
        let me = self.me();
        self.core.guarded(me_func::<M>(Func::GetNumbers), name, |_| {
            let info = M::model_exchange()
                .filter(|_| me)
                .ok_or_else(|| "this instance was made for Co-Simulation, not Model Exchange".to_string())?;
            Ok(if states { info.n_states() } else { info.n_event_indicators() })
        })
    }
}
