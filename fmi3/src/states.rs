//! The FMI 3.0 Co-Simulation call-sequence state machine (section 4.3 of the standard), kept as
//! data: one mask of allowed states per function, checked by one guard at every entry.
//!
//! The FMUs of this runtime declare hasEventMode = false, no clocks, no structural parameters and
//! providesIntermediateUpdate = false, so only Instantiated, Initialization Mode, Step Mode and
//! Terminated are ever entered (plus the error state every fmi3Error leads to). The other states
//! are listed so that the table holds the standard's cells for the unsupported functions too.

use fmi_core::{Call, Named};

fmi_core::dialect! {
    Fmi3: Func,
    /// The states of a Co-Simulation instance. After a function returned fmi3Error (Error): only
    /// fmi3Get{VariableType} (for diagnostics), fmi3SetFMUState, fmi3Reset and fmi3FreeInstance
    /// (FMI 3.0, section 2.2.3). After fmi3Fatal (Fatal): only fmi3FreeInstance (never entered:
    /// the runtime returns no fmi3Fatal).
    State {
        INST Instantiated = "Instantiated", CONF ConfigurationMode = "Configuration Mode",
        INIT InitializationMode = "Initialization Mode", EVENT EventMode = "Event Mode",
        STEP StepMode = "Step Mode", INTER IntermediateUpdateMode = "Intermediate Update Mode",
        RECONF ReconfigurationMode = "Reconfiguration Mode", DISCARDED StepDiscarded = "Step Discarded",
        TERMINATED Terminated = "Terminated", ERROR Error = "error", FATAL Fatal = "fatal",
        CT ContinuousTimeMode = "Continuous-Time Mode",
    }
    entered [Instantiated, InitializationMode, StepMode, Terminated, Error, Fatal, EventMode, ContinuousTimeMode],
    "fmi3", "fmi3InstantiateCoSimulation", "FMUState", ["Float64", "Int32", "Boolean", "String"]
}

const ALL_BUT_FATAL: u16 = INST | CONF | INIT | EVENT | STEP | INTER | RECONF | DISCARDED | TERMINATED | ERROR | CT;

/// Every fmi3 function that takes an instance (grouped where the standard allows them alike).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Func {
    SetDebugLogging,
    FreeInstance,
    EnterInitializationMode,
    ExitInitializationMode,
    EnterEventMode,
    Terminate,
    Reset,
    /// fmi3Get{VariableType} (all thirteen types).
    GetVariable,
    /// fmi3Set{VariableType}.
    SetVariable,
    GetClock,
    SetClock,
    GetVariableDependencies,
    GetFMUState,
    SetFMUState,
    FreeFMUState,
    SerializedFMUStateSize,
    SerializeFMUState,
    DeserializeFMUState,
    GetDirectionalDerivative,
    EnterConfigurationMode,
    ExitConfigurationMode,
    /// fmi3Get/SetInterval*, fmi3Get/SetShift*.
    ClockProperties,
    EvaluateDiscreteStates,
    UpdateDiscreteStates,
    EnterStepMode,
    GetOutputDerivatives,
    DoStep,
    /// A Scheduled Execution function.
    OtherInterface,
    // Model Exchange (section 3.2): Event Mode is shared with Co-Simulation's event mode,
    // which these FMUs never enter there (hasEventMode = false).
    EnterContinuousTimeMode,
    CompletedIntegratorStep,
    SetTime,
    SetContinuousStates,
    /// GetContinuousStateDerivatives, GetEventIndicators, GetContinuousStates,
    /// GetNominalsOfContinuousStates.
    GetContinuous,
    /// GetNumberOfEventIndicators, GetNumberOfContinuousStates.
    GetNumbers,
}

/// The arrays of fmi3GetDirectionalDerivative and fmi3GetAdjointDerivative.
const PARTIALS: [&str; 4] = ["unknowns", "knowns", "seed", "sensitivity"];

/// The FMI 3.0 words for the calls both standards share (fmi_core::Call). A model without
/// Model Exchange refuses its functions in every state, with its reason (their cell is then the
/// other interfaces').
pub fn named(c: Call, model_exchange: bool) -> Named<Func> {
    let me = |f| if model_exchange { f } else { Func::OtherInterface };
    let (func, name, arrays): (_, _, &[&str]) = match c {
        Call::SetDebugLogging => (Func::SetDebugLogging, "fmi3SetDebugLogging", &[]),
        Call::GetFmuState => (Func::GetFMUState, "fmi3GetFMUState", &[]),
        Call::SetFmuState => (Func::SetFMUState, "fmi3SetFMUState", &[]),
        Call::FreeFmuState => (Func::FreeFMUState, "fmi3FreeFMUState", &[]),
        Call::SerializedFmuStateSize => (Func::SerializedFMUStateSize, "fmi3SerializedFMUStateSize", &[]),
        Call::SerializeFmuState => (Func::SerializeFMUState, "fmi3SerializeFMUState", &[]),
        Call::DeserializeFmuState => (Func::DeserializeFMUState, "fmi3DeserializeFMUState", &[]),
        Call::CompletedIntegratorStep => (me(Func::CompletedIntegratorStep), "fmi3CompletedIntegratorStep", &[]),
        Call::SetContinuousStates => (me(Func::SetContinuousStates), "fmi3SetContinuousStates", &["continuousStates"]),
        Call::GetDerivatives => (me(Func::GetContinuous), "fmi3GetContinuousStateDerivatives", &["derivatives"]),
        Call::GetEventIndicators => (me(Func::GetContinuous), "fmi3GetEventIndicators", &["eventIndicators"]),
        Call::GetContinuousStates => (me(Func::GetContinuous), "fmi3GetContinuousStates", &["continuousStates"]),
        Call::GetNominals => (me(Func::GetContinuous), "fmi3GetNominalsOfContinuousStates", &["nominals"]),
        Call::GetDirectionalDerivative => (Func::GetDirectionalDerivative, "fmi3GetDirectionalDerivative", &PARTIALS),
        Call::GetAdjointDerivative => (Func::GetDirectionalDerivative, "fmi3GetAdjointDerivative", &PARTIALS),
    };
    Named { func, name, arrays }
}

/// The states in which `f` may be called.
pub const fn allowed(f: Func) -> u16 {
    match f {
        Func::SetDebugLogging | Func::Reset => ALL_BUT_FATAL,
        // Not enforced by fmi3FreeInstance, which frees any instance the FMU made.
        Func::FreeInstance => ALL_BUT_FATAL | FATAL,
        Func::EnterInitializationMode => INST,
        Func::ExitInitializationMode => INIT,
        Func::EnterEventMode => STEP | CT,
        Func::Terminate => EVENT | STEP | DISCARDED | CT,
        // The getters in the error state are the standard's "for diagnostics".
        Func::GetVariable => INIT | CONF | RECONF | EVENT | STEP | INTER | DISCARDED | TERMINATED | ERROR | CT,
        // In Continuous-Time Mode only inputs (the setters' check).
        Func::SetVariable => INST | INIT | CONF | RECONF | EVENT | STEP | INTER | CT,
        Func::GetClock | Func::SetClock | Func::UpdateDiscreteStates | Func::EnterStepMode => EVENT,
        Func::GetVariableDependencies => INST | INIT | EVENT | STEP | DISCARDED | TERMINATED,
        Func::GetFMUState | Func::SerializedFMUStateSize | Func::SerializeFMUState => {
            INST | INIT | EVENT | STEP | DISCARDED | TERMINATED | CT
        }
        Func::SetFMUState | Func::FreeFMUState | Func::DeserializeFMUState => {
            INST | INIT | EVENT | STEP | DISCARDED | TERMINATED | ERROR | CT
        }
        Func::GetDirectionalDerivative => INIT | EVENT | STEP | DISCARDED | TERMINATED | CT,
        Func::EnterConfigurationMode => INST | STEP,
        Func::ExitConfigurationMode => CONF | RECONF,
        Func::ClockProperties => INIT | EVENT | STEP | INTER,
        Func::EvaluateDiscreteStates => INIT | EVENT | STEP,
        Func::GetOutputDerivatives => STEP | DISCARDED | TERMINATED,
        Func::DoStep => STEP,
        Func::OtherInterface => ALL_BUT_FATAL,
        Func::EnterContinuousTimeMode => EVENT,
        Func::CompletedIntegratorStep | Func::SetContinuousStates => CT,
        Func::SetTime => EVENT | CT,
        Func::GetContinuous => INIT | EVENT | CT | TERMINATED | ERROR,
        Func::GetNumbers => INST | INIT | EVENT | CT | TERMINATED | ERROR,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_table_follows_the_co_simulation_state_machine() {
        // fatal: only fmi3FreeInstance.
        assert!(is_allowed(Func::FreeInstance, State::Fatal));
        let continuing = [Func::DoStep, Func::Reset, Func::SetVariable, Func::GetVariable, Func::SetFMUState];
        assert!(continuing.iter().all(|&f| !is_allowed(f, State::Fatal)));
        // error: diagnostics getters, restore, reset; nothing that continues the simulation.
        for f in [Func::GetVariable, Func::SetFMUState, Func::Reset, Func::FreeFMUState] {
            assert!(is_allowed(f, State::Error), "{f:?}");
        }
        for f in [Func::DoStep, Func::SetVariable, Func::Terminate, Func::GetFMUState, Func::ExitInitializationMode] {
            assert!(!is_allowed(f, State::Error), "{f:?}");
        }
        // the life cycle without event mode.
        assert!(is_allowed(Func::EnterInitializationMode, State::Instantiated));
        assert!(!is_allowed(Func::EnterInitializationMode, State::StepMode));
        assert!(!is_allowed(Func::GetVariable, State::Instantiated));
        assert!(is_allowed(Func::SetVariable, State::Instantiated));
        assert!(is_allowed(Func::ExitInitializationMode, State::InitializationMode));
        assert!(is_allowed(Func::DoStep, State::StepMode));
        assert!(!is_allowed(Func::DoStep, State::InitializationMode));
        assert!(!is_allowed(Func::DoStep, State::Terminated));
        assert!(is_allowed(Func::Terminate, State::StepMode));
        assert!(!is_allowed(Func::Terminate, State::InitializationMode));
        assert!(is_allowed(Func::GetVariable, State::Terminated));
        assert!(!is_allowed(Func::SetVariable, State::Terminated));
        // event mode is never entered, so its functions are refused in every state entered.
        for s in [State::Instantiated, State::InitializationMode, State::Terminated] {
            assert!(!is_allowed(Func::EnterStepMode, s) && !is_allowed(Func::UpdateDiscreteStates, s), "{s:?}");
        }
    }

    #[test]
    fn the_core_states_map_on_the_states_entered() {
        use fmi_core::State as C;
        assert_eq!(State::of_core(C::StepMode), State::StepMode);
        assert_eq!(State::of_core(C::Error), State::Error);
        assert_eq!(State::of_core(C::Terminated), State::Terminated);
    }
}
