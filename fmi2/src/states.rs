//! The FMI 2.0 call-sequence state machines, kept as data: one mask of allowed states per
//! function, checked by one guard at the top of every entry point. Co-Simulation (spec section
//! 4.2.4, "Co-Simulation: allowed function calls") and Model Exchange (section 3.2.3) in one
//! table: they share instantiated, initializationMode, terminated and error, where their cells
//! agree, and the other states belong to one interface only (stepComplete .. to Co-Simulation,
//! eventMode and continuousTimeMode to Model Exchange), so one table holds both.

use fmi_core::{Call, Named};

fmi_core::dialect! {
    Fmi2: Func,
    /// The states of a co-simulation slave. stepInProgress, stepFailed and stepCanceled are
    /// listed for the table's completeness; a synchronous FMU (this runtime) never enters them.
    State {
        INST Instantiated = "instantiated", INIT InitializationMode = "initializationMode",
        COMPLETE StepComplete = "stepComplete", PROGRESS StepInProgress = "stepInProgress",
        FAILED StepFailed = "stepFailed", CANCELED StepCanceled = "stepCanceled",
        TERMINATED Terminated = "terminated", ERROR Error = "error", FATAL Fatal = "fatal",
        EVENT EventMode = "eventMode", CT ContinuousTimeMode = "continuousTimeMode",
    }
    entered [Instantiated, InitializationMode, StepComplete, Terminated, Error, Fatal, EventMode, ContinuousTimeMode],
    "fmi2", "fmi2Instantiate", "FMUstate", ["Real", "Integer", "Boolean", "String"]
}

/// Model Exchange's two modes.
const ME: u16 = EVENT | CT;
const ALL_BUT_FATAL: u16 = INST | INIT | COMPLETE | PROGRESS | FAILED | CANCELED | TERMINATED | ERROR | ME;

/// Every fmi2 function that takes a component.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Func {
    SetDebugLogging,
    FreeInstance,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    GetVariable,
    SetVariable,
    GetFMUstate,
    SetFMUstate,
    FreeFMUstate,
    SerializedFMUstateSize,
    SerializeFMUstate,
    DeSerializeFMUstate,
    GetDirectionalDerivative,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
    // Model Exchange
    EnterEventMode,
    NewDiscreteStates,
    EnterContinuousTimeMode,
    CompletedIntegratorStep,
    SetTime,
    SetContinuousStates,
    /// GetEventIndicators, GetContinuousStates, GetDerivatives (the same cells).
    GetContinuous,
    GetNominalsOfContinuousStates,
}

/// fmi2GetDirectionalDerivative's arrays.
const PARTIALS: [&str; 4] = ["vUnknown_ref", "vKnown_ref", "dvKnown", "dvUnknown"];

/// The FMI 2.0 words for the calls both standards share (fmi_core::Call). The Model Exchange
/// cells need no model check: a Co-Simulation instance never enters Event or Continuous-Time
/// Mode, where they are allowed.
pub fn named(c: Call, _model_exchange: bool) -> Named<Func> {
    let (func, name, arrays): (_, _, &[&str]) = match c {
        Call::SetDebugLogging => (Func::SetDebugLogging, "fmi2SetDebugLogging", &[]),
        Call::GetFmuState => (Func::GetFMUstate, "fmi2GetFMUstate", &[]),
        Call::SetFmuState => (Func::SetFMUstate, "fmi2SetFMUstate", &[]),
        Call::FreeFmuState => (Func::FreeFMUstate, "fmi2FreeFMUstate", &[]),
        Call::SerializedFmuStateSize => (Func::SerializedFMUstateSize, "fmi2SerializedFMUstateSize", &[]),
        Call::SerializeFmuState => (Func::SerializeFMUstate, "fmi2SerializeFMUstate", &[]),
        Call::DeserializeFmuState => (Func::DeSerializeFMUstate, "fmi2DeSerializeFMUstate", &[]),
        Call::CompletedIntegratorStep => (Func::CompletedIntegratorStep, "fmi2CompletedIntegratorStep", &[]),
        Call::SetContinuousStates => (Func::SetContinuousStates, "fmi2SetContinuousStates", &["x"]),
        Call::GetDerivatives => (Func::GetContinuous, "fmi2GetDerivatives", &["derivatives"]),
        Call::GetEventIndicators => (Func::GetContinuous, "fmi2GetEventIndicators", &["eventIndicators"]),
        Call::GetContinuousStates => (Func::GetContinuous, "fmi2GetContinuousStates", &["x"]),
        Call::GetNominals => (Func::GetNominalsOfContinuousStates, "fmi2GetNominalsOfContinuousStates", &["x_nominal"]),
        Call::GetDirectionalDerivative => (Func::GetDirectionalDerivative, "fmi2GetDirectionalDerivative", &PARTIALS),
        // FMI 2.0 has no adjoint derivative: fmi2-cs never makes this call.
        Call::GetAdjointDerivative => (Func::GetDirectionalDerivative, "fmi2GetDirectionalDerivative", &PARTIALS),
    };
    Named { func, name, arrays }
}

/// The states in which `f` may be called. "Debug only" cells of the spec (getters in
/// stepFailed, stepCanceled and error) are allowed: they return values, they never crash.
pub const fn allowed(f: Func) -> u16 {
    match f {
        Func::SetDebugLogging => ALL_BUT_FATAL,
        Func::FreeInstance => INST | INIT | COMPLETE | FAILED | CANCELED | TERMINATED | ERROR | ME,
        Func::SetupExperiment | Func::EnterInitializationMode => INST,
        Func::ExitInitializationMode => INIT,
        Func::Terminate => COMPLETE | FAILED | ME,
        Func::Reset => INST | INIT | COMPLETE | FAILED | CANCELED | TERMINATED | ERROR | ME,
        Func::GetVariable => INIT | COMPLETE | FAILED | CANCELED | TERMINATED | ERROR | ME,
        // In continuousTimeMode only inputs (the setters' check).
        Func::SetVariable => INST | INIT | COMPLETE | ME,
        Func::GetFMUstate => INST | INIT | COMPLETE | FAILED | CANCELED | TERMINATED | ERROR | ME,
        Func::SetFMUstate
        | Func::FreeFMUstate
        | Func::SerializedFMUstateSize
        | Func::SerializeFMUstate
        | Func::DeSerializeFMUstate => INST | INIT | COMPLETE | FAILED | CANCELED | TERMINATED | ERROR | ME,
        Func::GetDirectionalDerivative => INIT | COMPLETE | FAILED | CANCELED | TERMINATED | ERROR | ME,
        Func::SetRealInputDerivatives => INST | INIT | COMPLETE,
        Func::GetRealOutputDerivatives => COMPLETE | FAILED | CANCELED | TERMINATED | ERROR,
        Func::DoStep => COMPLETE,
        Func::CancelStep => PROGRESS,
        Func::GetStatus => COMPLETE | PROGRESS | FAILED | TERMINATED,
        Func::EnterEventMode => ME,
        Func::NewDiscreteStates | Func::EnterContinuousTimeMode => EVENT,
        Func::CompletedIntegratorStep | Func::SetContinuousStates => CT,
        Func::SetTime => ME,
        Func::GetContinuous => INIT | ME | TERMINATED | ERROR,
        Func::GetNominalsOfContinuousStates => INST | ME | TERMINATED | ERROR,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fatal_allows_nothing_and_do_step_only_step_complete() {
        for f in [Func::DoStep, Func::Reset, Func::SetVariable, Func::GetVariable, Func::FreeInstance] {
            assert!(!is_allowed(f, State::Fatal), "{f:?}");
        }
        assert!(is_allowed(Func::DoStep, State::StepComplete));
        assert!(!is_allowed(Func::DoStep, State::InitializationMode));
        assert!(is_allowed(Func::Reset, State::Error));
        assert!(!is_allowed(Func::Terminate, State::Error));
        assert!(!is_allowed(Func::FreeInstance, State::StepInProgress));
    }

    #[test]
    fn the_model_exchange_cells() {
        assert!(is_allowed(Func::NewDiscreteStates, State::EventMode));
        assert!(!is_allowed(Func::NewDiscreteStates, State::ContinuousTimeMode));
        assert!(is_allowed(Func::SetContinuousStates, State::ContinuousTimeMode));
        assert!(!is_allowed(Func::SetContinuousStates, State::EventMode));
        assert!(!is_allowed(Func::SetTime, State::InitializationMode));
        assert!(is_allowed(Func::GetContinuous, State::InitializationMode));
        assert!(!is_allowed(Func::GetContinuous, State::Instantiated));
        assert!(is_allowed(Func::GetNominalsOfContinuousStates, State::Instantiated));
        assert!(!is_allowed(Func::DoStep, State::EventMode) && !is_allowed(Func::DoStep, State::ContinuousTimeMode));
        assert!(is_allowed(Func::Terminate, State::ContinuousTimeMode));
        for f in [Func::EnterEventMode, Func::CompletedIntegratorStep, Func::SetTime, Func::GetContinuous] {
            assert!(!is_allowed(f, State::StepComplete) && !is_allowed(f, State::Fatal), "{f:?}");
        }
    }
}
