//! The states a co-simulation instance of this runtime enters, and what a standard supplies to
//! the one guard: its call-sequence table (as data, over these states) and its words.
//!
//! Both standards' state machines have more states (FMI 2.0: stepInProgress, stepFailed,
//! stepCanceled; FMI 3.0: Configuration, Event, Intermediate Update Mode, ...); a synchronous
//! FMU without event mode, clocks or structural parameters never enters them. Each standard's
//! crate keeps its whole table and maps these states onto its own.

use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// The states entered (FMI 2.0 names in brackets where they differ).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum State {
    Instantiated,
    InitializationMode,
    /// Step Mode (stepComplete): between steps.
    StepMode,
    Terminated,
    /// After a call returned an error.
    Error,
    /// Never entered: the runtime returns no Fatal.
    Fatal,
    /// Model Exchange: Event Mode (after initialization and at events).
    EventMode,
    /// Model Exchange: Continuous-Time Mode (the importer's solver integrates).
    ContinuousTimeMode,
}

impl State {
    /// The code in a serialized FMU state: the index of the FMI 2.0 state machine's enum it was
    /// first written with, so states serialized before keep their bytes.
    fn code(self) -> u8 {
        match self {
            State::Instantiated => 0,
            State::InitializationMode => 1,
            State::StepMode => 2,
            State::Terminated => 6,
            State::Error => 7,
            State::Fatal => 8,
            State::EventMode => 9,
            State::ContinuousTimeMode => 10,
        }
    }
    fn from_code(c: u8) -> Option<State> {
        Some(match c {
            0 => State::Instantiated,
            1 => State::InitializationMode,
            2 => State::StepMode,
            6 => State::Terminated,
            7 => State::Error,
            8 => State::Fatal,
            9 => State::EventMode,
            10 => State::ContinuousTimeMode,
            _ => return None,
        })
    }
    /// The position of the state in this enum (the index of a standard's ENTERED table).
    pub fn index(self) -> usize {
        self as usize
    }
    /// The states a saved FMU state may hold (those GetFMUstate is called in).
    pub fn restorable(self) -> bool {
        self != State::Fatal
    }
}

impl Serialize for State {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_u8(self.code())
    }
}

impl<'de> Deserialize<'de> for State {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let c = u8::deserialize(d)?;
        State::from_code(c).ok_or_else(|| serde::de::Error::custom(format!("state code {c} is not a state entered")))
    }
}

/// The calls both standards have with one meaning and one C shape but for their types: their
/// C-boundary functions are written once ([`crate::ffi`]), and each standard's [`Dialect`] names
/// them ([`Named`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Call {
    SetDebugLogging,
    GetFmuState,
    SetFmuState,
    FreeFmuState,
    SerializedFmuStateSize,
    SerializeFmuState,
    DeserializeFmuState,
    CompletedIntegratorStep,
    SetContinuousStates,
    GetDerivatives,
    GetEventIndicators,
    GetContinuousStates,
    GetNominals,
    GetDirectionalDerivative,
    GetAdjointDerivative,
}

/// A standard's words for a [`Call`]: its table's cell, its function's name, and the names its
/// signature gives the array arguments (a Model Exchange vector; the partial derivatives' four).
#[derive(Clone, Copy, Debug)]
pub struct Named<F> {
    pub func: F,
    pub name: &'static str,
    pub arrays: &'static [&'static str],
}

/// What a standard (FMI 2.0 or 3.0) gives the core: its call-sequence table and its words.
pub trait Dialect: Send + 'static {
    /// The standard's functions, as its table groups them.
    type Func: Copy + std::fmt::Debug;
    /// Whether `f` may be called in `s` (the table's cell).
    fn allowed(f: Self::Func, s: State) -> bool;
    /// The standard's name of `s`, for "illegal call in state ...".
    fn state_name(s: State) -> &'static str;
    /// The function prefix: "fmi2" or "fmi3".
    const PREFIX: &'static str;
    /// The standard's function that makes a co-simulation instance.
    const INSTANTIATE: &'static str;
    /// The standard's spelling of an FMU state: "FMUstate" or "FMUState".
    const FMU_STATE: &'static str;
    /// The standard's names of the base types Real, Integer, Boolean, String.
    const TYPE_NAMES: [&'static str; 4];
    /// The standard's words for the shared call `c`, for a model with (`model_exchange`) or
    /// without a Model Exchange interface.
    fn call(c: Call, model_exchange: bool) -> Named<Self::Func>;
}

/// Declares a standard's [`Dialect`] `$d` from its data: its function type; its state enum
/// `$state` from one list of `BIT Variant = "name"` (so a state, its name and the bit its table
/// cells are written in cannot drift apart): the enum, `$state::name` and `const BIT: u16` (bit
/// k for the k-th state); the state of it the core's each state is (in the order of [`State`]);
/// its words; and `is_allowed(f, s)`, a cell of its table. The caller has `allowed(Func) -> u16`
/// (the table: the bits of the states `f` may be called in) and `named(Call, bool) ->
/// Named<Func>` (its words for the shared calls, [`Dialect::call`]) in scope.
#[macro_export]
macro_rules! dialect {
    (
        $d:ident: $func:ty,
        $(#[$smeta:meta])* $state:ident { $($bit:ident $variant:ident = $name:literal),* $(,)? }
        entered [$($entered:ident),* $(,)?],
        $prefix:literal, $instantiate:literal, $fmu_state:literal, $types:expr $(,)?
    ) => {
        $(#[$smeta])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq)]
        #[repr(u16)]
        pub enum $state {
            $($variant),*
        }

        // A state no cell names (fatal, in a table that allows nothing there) leaves its bit unused.
        $(#[allow(dead_code)] const $bit: u16 = 1 << $state::$variant as u16;)*

        impl $state {
            /// The standard's name of the state (in log lines).
            pub fn name(self) -> &'static str {
                const NAMES: &[&str] = &[$($name),*];
                NAMES[self as usize]
            }
        }

        /// The standard's words and table for the core's guard.
        pub struct $d;

        /// Whether `f` may be called in state `s` (the table's cell).
        pub fn is_allowed(f: $func, s: $state) -> bool {
            allowed(f) & (1 << s as u16) != 0
        }

        impl $d {
            /// The standard's state of each state the core enters, in the order of fmi_core::State.
            pub const ENTERED: [$state; 8] = [$($state::$entered),*];
        }

        impl $state {
            /// The standard's state of the core's state (one to one on the states entered).
            pub fn of_core(s: $crate::State) -> $state {
                $d::ENTERED[s.index()]
            }
        }

        impl $crate::Dialect for $d {
            type Func = $func;
            fn allowed(f: $func, s: $crate::State) -> bool {
                is_allowed(f, Self::ENTERED[s.index()])
            }
            fn state_name(s: $crate::State) -> &'static str {
                Self::ENTERED[s.index()].name()
            }
            const PREFIX: &'static str = $prefix;
            const INSTANTIATE: &'static str = $instantiate;
            const FMU_STATE: &'static str = $fmu_state;
            const TYPE_NAMES: [&'static str; 4] = $types;
            fn call(c: $crate::states::Call, model_exchange: bool) -> $crate::states::Named<$func> {
                named(c, model_exchange)
            }
        }
    };
}
