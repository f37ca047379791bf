//! One FMI 2.0 instance and the safe API of the fmi2 functions.
//!
//! [`Instance`] takes slices, `&str` and handles and returns `Result<_, Error>`; the C entry
//! points in [`crate::ffi`] only convert pointers and call the same code, so tests drive the
//! very code the importer reaches, without raw pointers. Each method is one call of the core's
//! guard (the FMI 2.0 call-sequence table of [`crate::states`], catch_unwind, the error logged)
//! around the core's body ([`fmi_core::Instance`]), which does the work of both standards.

use std::ffi::{CStr, CString};

use fmi_core::instance::Body;
use fmi_core::logging::{Category, Level, LogMessage, Logger};
use fmi_core::{Call, Model};

use crate::states::{Fmi2, Func, State};

pub use fmi_core::instance::{resource_path, time_tol, Error, FmuState, MAX_STEP_SIZE, MAX_TIME, TC_REL_TOL};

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

/// The core instance under the FMI 2.0 table.
pub type Core<M> = fmi_core::Instance<M, Fmi2>;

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

/// A value or "not provided" (fmi2Discard) from the status functions.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Reply<T> {
    Value(T),
    Discard,
}

/// An instance of model `M` (behind `fmi2Component` in the C API).
pub struct Instance<M: Model> {
    pub(crate) core: Core<M>,
}

fn lengths(vrs: usize, vals: usize) -> Body<()> {
    if vrs == vals {
        Ok(())
    } else {
        Err(format!("{vrs} value references but {vals} values"))
    }
}

/// Debug logging and Model Exchange's vectors: the core's safe API of the calls both standards
/// share ([`fmi_core::Shared`]).
impl<M: Model> fmi_core::Shared<M, Fmi2> for Instance<M> {
    fn core_mut(&mut self) -> &mut Core<M> {
        &mut self.core
    }
}

impl<M: Model> Instance<M> {
    /// A new instance with start values and the given logger (no argument checks).
    pub fn new(logger: Logger) -> Result<Self, String> {
        Ok(Instance { core: Core::new(logger, None)? })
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
        let expected = crate::guid_of::<M>();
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
        inst.core.set_resource_dir(resource_location.and_then(resource_path));
        inst.core.log(
            Level::Ok,
            Category::EVENTS,
            format_args!("fmi2Instantiate: instance \"{name}\" of {} created", M::info().model_identifier),
        );
        Ok(inst)
    }

    // -----------------------------------------------------------------------------------------
    // Read access for tests and drivers

    pub fn state(&self) -> State {
        State::of_core(self.core.state())
    }
    pub fn time(&self) -> f64 {
        self.core.time()
    }
    pub fn store(&self) -> &fmi_core::Store {
        self.core.store()
    }
    pub fn model(&self) -> &M {
        self.core.model()
    }
    pub fn guid(&self) -> &str {
        self.core.guid()
    }
    pub fn resource_dir(&self) -> Option<&std::path::Path> {
        self.core.resource_dir()
    }
    /// How many FMU states the instance holds (made by it and not yet freed).
    pub fn live_fmu_states(&self) -> usize {
        self.core.live_fmu_states()
    }
    pub fn variable(&self, vr: u32) -> Option<&'static fmi_core::Variable> {
        self.core.variable(vr)
    }
    /// The core, for drivers that need more than the fmi2 functions.
    pub fn core(&self) -> &Core<M> {
        &self.core
    }

    // -----------------------------------------------------------------------------------------
    // Mode changes

    /// fmi2SetupExperiment. `tolerance` and `stop` are None when not defined.
    pub fn setup_experiment(&mut self, tolerance: Option<f64>, start: f64, stop: Option<f64>) -> Result<(), Error> {
        self.core.guarded(Func::SetupExperiment, "fmi2SetupExperiment", |c| c.setup_experiment(tolerance, start, stop))
    }

    pub fn enter_initialization_mode(&mut self) -> Result<(), Error> {
        self.core
            .guarded(Func::EnterInitializationMode, "fmi2EnterInitializationMode", |c| c.enter_initialization_mode())
    }

    pub fn exit_initialization_mode(&mut self) -> Result<(), Error> {
        let name = "fmi2ExitInitializationMode";
        self.core.guarded(Func::ExitInitializationMode, name, |c| c.exit_initialization_mode(name))
    }

    pub fn terminate(&mut self) -> Result<(), Error> {
        self.core.guarded(Func::Terminate, "fmi2Terminate", |c| c.terminate())
    }

    /// fmi2Reset: back to the state after fmi2Instantiate (FMU states the instance holds stay
    /// valid: the importer may still restore or free them).
    pub fn reset(&mut self) -> Result<(), Error> {
        self.core.guarded(Func::Reset, "fmi2Reset", |c| c.reset("fmi2Reset"))
    }

    // -----------------------------------------------------------------------------------------
    // Getters and setters

    pub fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> Result<(), Error> {
        self.core.guarded(Func::GetVariable, "fmi2GetReal", |c| {
            lengths(vrs.len(), out.len())?;
            c.get_reals(vrs, out)
        })
    }
    pub fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) -> Result<(), Error> {
        self.core.guarded(Func::GetVariable, "fmi2GetInteger", |c| {
            lengths(vrs.len(), out.len())?;
            c.get_with(vrs, 1, |k, s, vr| out[k] = s.integers[vr])
        })
    }
    pub fn get_boolean(&mut self, vrs: &[u32], out: &mut [bool]) -> Result<(), Error> {
        self.core.guarded(Func::GetVariable, "fmi2GetBoolean", |c| {
            lengths(vrs.len(), out.len())?;
            c.get_with(vrs, 2, |k, s, vr| out[k] = s.booleans[vr])
        })
    }
    /// fmi2GetString, copied out (the C API hands out pointers into the instance instead).
    pub fn get_string(&mut self, vrs: &[u32]) -> Result<Vec<String>, Error> {
        self.core.guarded(Func::GetVariable, "fmi2GetString", |c| {
            let mut out = Vec::with_capacity(vrs.len());
            c.get_with(vrs, 3, |_, s, vr| out.push(s.strings[vr].to_string_lossy().into_owned()))?;
            Ok(out)
        })
    }

    pub fn set_real(&mut self, vrs: &[u32], vals: &[f64]) -> Result<(), Error> {
        self.core.guarded(Func::SetVariable, "fmi2SetReal", |c| {
            lengths(vrs.len(), vals.len())?;
            c.set_reals(vrs, vals)
        })
    }
    pub fn set_integer(&mut self, vrs: &[u32], vals: &[i32]) -> Result<(), Error> {
        self.core.guarded(Func::SetVariable, "fmi2SetInteger", |c| {
            lengths(vrs.len(), vals.len())?;
            c.set_integers(vrs, vals)
        })
    }
    pub fn set_boolean(&mut self, vrs: &[u32], vals: &[bool]) -> Result<(), Error> {
        self.core.guarded(Func::SetVariable, "fmi2SetBoolean", |c| {
            lengths(vrs.len(), vals.len())?;
            c.set_booleans(vrs, vals)
        })
    }
    pub fn set_string(&mut self, vrs: &[u32], vals: &[&str]) -> Result<(), Error> {
        self.core.guarded(Func::SetVariable, "fmi2SetString", |c| {
            lengths(vrs.len(), vals.len())?;
            let owned: Vec<Option<CString>> = vals.iter().map(|s| CString::new(*s).ok()).collect();
            let refs: Vec<Option<&CStr>> = owned.iter().map(|c| c.as_deref()).collect();
            c.set_strings(vrs, &refs)
        })
    }

    // -----------------------------------------------------------------------------------------
    // FMU state

    /// fmi2GetFMUstate: a new state, or `into` overwritten.
    pub fn get_fmu_state(&mut self, into: Option<FmuState>) -> Result<FmuState, Error> {
        self.core.call(Call::GetFmuState, |c| c.get_fmu_state(into))
    }

    pub fn set_fmu_state(&mut self, s: FmuState) -> Result<(), Error> {
        self.core.call(Call::SetFmuState, |c| c.set_fmu_state(s))
    }

    /// fmi2FreeFMUstate; None (a NULL state) is ignored, as the standard says.
    pub fn free_fmu_state(&mut self, s: Option<FmuState>) -> Result<(), Error> {
        self.core.call(Call::FreeFmuState, |c| c.free_fmu_state(s))
    }

    pub fn serialized_fmu_state_size(&mut self, s: FmuState) -> Result<usize, Error> {
        self.core.call(Call::SerializedFmuStateSize, |c| Ok(c.serialize_fmu_state(s)?.len()))
    }

    /// fmi2SerializeFMUstate into a new vector.
    pub fn serialize_fmu_state(&mut self, s: FmuState) -> Result<Vec<u8>, Error> {
        self.core.call(Call::SerializeFmuState, |c| c.serialize_fmu_state(s))
    }

    /// fmi2DeSerializeFMUstate: a new state of this instance, checked through and through.
    pub fn deserialize_fmu_state(&mut self, bytes: &[u8]) -> Result<FmuState, Error> {
        self.core.call(Call::DeserializeFmuState, |c| c.deserialize_fmu_state(bytes))
    }

    // -----------------------------------------------------------------------------------------
    // Co-simulation

    /// fmi2DoStep. Every argument is checked before the model runs; no allocation unless it fails.
    pub fn do_step(&mut self, tc: f64, h: f64, no_set_fmu_state_prior: bool) -> Result<(), Error> {
        let _ = no_set_fmu_state_prior; // states are copies: restoring an older one is always possible
        self.core.guarded(Func::DoStep, "fmi2DoStep", |c| c.do_step(tc, h))
    }

    pub fn cancel_step(&mut self) -> Result<(), Error> {
        // Only legal in stepInProgress, which a synchronous FMU never enters: the guard rejects it.
        self.core.guarded(Func::CancelStep, "fmi2CancelStep", |_| {
            Err("not supported: fmi2DoStep never returns fmi2Pending".into())
        })
    }

    /// fmi2GetStatus: no kind is provided (there is never a pending step).
    pub fn get_status(&mut self, kind: i32) -> Result<Reply<Status>, Error> {
        self.core.guarded(Func::GetStatus, "fmi2GetStatus", |c| {
            not_provided(
                c,
                format_args!(
                    "fmi2GetStatus: status kind {kind} is not provided: fmi2DoStep is synchronous and never returns \
                     fmi2Pending"
                ),
            )
        })
    }

    /// fmi2GetRealStatus: fmi2LastSuccessfulTime (2) only.
    pub fn get_real_status(&mut self, kind: i32) -> Result<Reply<f64>, Error> {
        self.core.guarded(Func::GetStatus, "fmi2GetRealStatus", |c| {
            if kind as u32 != crate::sys::fmi2StatusKind_fmi2LastSuccessfulTime {
                return not_provided(
                    c,
                    format_args!("fmi2GetRealStatus: status kind {kind} is not provided (only fmi2LastSuccessfulTime)"),
                );
            }
            Ok(Reply::Value(c.time()))
        })
    }

    pub fn get_integer_status(&mut self, kind: i32) -> Result<Reply<i32>, Error> {
        self.core.guarded(Func::GetStatus, "fmi2GetIntegerStatus", |c| {
            not_provided(
                c,
                format_args!(
                    "fmi2GetIntegerStatus: status kind {kind} is not provided (FMI 2.0 defines no Integer status)"
                ),
            )
        })
    }

    /// fmi2GetBooleanStatus: fmi2Terminated (3) only, always false (a crash is reported through
    /// outputs; the slave never asks to end the simulation).
    pub fn get_boolean_status(&mut self, kind: i32) -> Result<Reply<bool>, Error> {
        self.core.guarded(Func::GetStatus, "fmi2GetBooleanStatus", |c| {
            if kind as u32 != crate::sys::fmi2StatusKind_fmi2Terminated {
                return not_provided(
                    c,
                    format_args!("fmi2GetBooleanStatus: status kind {kind} is not provided (only fmi2Terminated)"),
                );
            }
            Ok(Reply::Value(false))
        })
    }

    pub fn get_string_status(&mut self, kind: i32) -> Result<Reply<String>, Error> {
        self.core.guarded(Func::GetStatus, "fmi2GetStringStatus", |c| {
            not_provided(
                c,
                format_args!("fmi2GetStringStatus: status kind {kind} is not provided: there is never a pending step"),
            )
        })
    }

    // -----------------------------------------------------------------------------------------
    // Optional capabilities this runtime declares false

    pub fn get_directional_derivative(
        &mut self,
        unknowns: &[u32],
        knowns: &[u32],
        dv_known: &[f64],
        dv_unknown: &mut [f64],
    ) -> Result<(), Error> {
        self.core
            .call(Call::GetDirectionalDerivative, |c| c.directional_derivative(unknowns, knowns, dv_known, dv_unknown))
    }
    pub fn set_real_input_derivatives(&mut self) -> Result<(), Error> {
        self.core.guarded(Func::SetRealInputDerivatives, "fmi2SetRealInputDerivatives", |_| {
            Err("not supported (canInterpolateInputs = false): inputs are held over the step".into())
        })
    }
    pub fn get_real_output_derivatives(&mut self) -> Result<(), Error> {
        self.core.guarded(Func::GetRealOutputDerivatives, "fmi2GetRealOutputDerivatives", |_| {
            Err("not supported (maxOutputDerivativeOrder = 0)".into())
        })
    }
}

// ---------------------------------------------------------------------------------------------
// Model Exchange (the core's bodies, fmi_core::me, under the FMI 2.0 table)

/// fmi2EventInfo, as the safe API returns it.
pub type EventInfo = fmi_core::EventUpdate;

impl<M: Model> Instance<M> {
    /// fmi2Instantiate for Model Exchange with a Rust logger (see [`Instance::instantiate`]).
    pub fn instantiate_model_exchange(
        instance_name: &str,
        guid: &str,
        resource_location: Option<&str>,
        logging_on: bool,
        logger: impl FnMut(&LogMessage) + Send + 'static,
    ) -> Result<Self, Error> {
        let mut inst = Self::instantiate(instance_name, guid, resource_location, logging_on, logger)?;
        inst.core.set_interface(fmi_core::Interface::ModelExchange);
        Ok(inst)
    }

    pub fn enter_event_mode(&mut self) -> Result<(), Error> {
        self.core.guarded(Func::EnterEventMode, "fmi2EnterEventMode", |c| c.enter_event_mode())
    }
    pub fn new_discrete_states(&mut self) -> Result<EventInfo, Error> {
        self.core.guarded(Func::NewDiscreteStates, "fmi2NewDiscreteStates", |c| c.update_discrete_states())
    }
    pub fn enter_continuous_time_mode(&mut self) -> Result<(), Error> {
        self.core
            .guarded(Func::EnterContinuousTimeMode, "fmi2EnterContinuousTimeMode", |c| c.enter_continuous_time_mode())
    }
    pub fn set_time(&mut self, t: f64) -> Result<(), Error> {
        self.core.guarded(Func::SetTime, "fmi2SetTime", |c| c.set_time(t))
    }
}

fn not_provided<M: Model, T>(c: &mut Core<M>, args: std::fmt::Arguments) -> Body<Reply<T>> {
    c.log(Level::Warning, Category::WARNING, args);
    Ok(Reply::Discard)
}
