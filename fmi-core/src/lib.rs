//! The version-neutral core of the FMI 2.0 and FMI 3.0 Co-Simulation export runtimes (fmi2-cs,
//! fmi3-cs), which hold only their C types, entry points and XML dialect.
//!
//! Here: the [`Model`] trait and its variable tables, the value [`Store`] and the dispatch by
//! value reference, the [`Instance`] with its one guard over a standard's call-sequence table
//! ([`Dialect`]), the checks of setters, steps and restored FMU states, the serialized state
//! format, logging, the number format of log lines ([`fmt`]), and the modelDescription.xml
//! skeleton, the C-boundary plumbing both standards' ffi modules use ([`ffi`], the core's only
//! unsafe code), and the calls both standards share ([`Call`]), whose C boundary ([`ffi`]) and
//! safe API ([`Shared`]) are written once.
//!
//! Argument rules of every standard (each refusal is an error with a log line "<function>:
//! <argument> = <value> ...", checked before anything changes):
//! - times (startTime, stopTime, currentCommunicationPoint, a restored state's time) must be
//!   finite and within +-[`instance::MAX_TIME`] = 1e12 s; stopTime >= startTime;
//! - communicationStepSize must be finite, > 0 and at most [`instance::MAX_STEP_SIZE`] = 1e6 s;
//!   [`Model::check_step`] may refuse more;
//! - currentCommunicationPoint must equal the previous point plus its step within
//!   [`instance::TC_REL_TOL`] x h (relative to the step, never to the absolute time); the instance
//!   then continues from the importer's tc, so the two clocks never drift apart;
//! - after initialize() and do_step() every Real the model computes must be finite (no NaN or
//!   inf ever reaches the importer; the call is an error naming the variable).
//!
//! FMU states belong to the instance that made them: the handle is the address of one of its
//! states, looked up and never dereferenced, so a freed or foreign state is an error; the states
//! the importer does not free are freed with the instance. A restored state is validated first:
//! its times, the call-sequence state, every Real finite, settable values within their ranges,
//! and [`Model::validate`].
#![deny(unsafe_op_in_unsafe_fn)]

// All unsafe code is in `ffi`; every other module is checked free of it.
pub mod ffi;
#[deny(unsafe_code)]
pub mod fmt;
#[deny(unsafe_code)]
pub mod instance;
#[deny(unsafe_code)]
pub mod jacobian;
#[deny(unsafe_code)]
pub mod logging;
#[deny(unsafe_code)]
pub mod me;
#[deny(unsafe_code)]
pub mod model;
#[deny(unsafe_code)]
pub mod shared;
#[deny(unsafe_code)]
pub mod snapshot;
#[deny(unsafe_code)]
pub mod states;
#[cfg(feature = "testmodel")]
#[deny(unsafe_code)]
pub mod testmodel;
#[deny(unsafe_code)]
pub mod units;
#[deny(unsafe_code)]
pub mod xml;

pub use instance::{Body, Error, FmuState, Instance};
pub use logging::{Category, Level, Log, LogMessage};
pub use me::{Continuous, EventUpdate, Interface, MeInfo, StepEnd};
pub use model::{
    concat3, Causality, DependencyKind, Enumeration, Initial, Item, Model, ModelError, ModelInfo, Start, Store,
    Terminal, Type, Variability, Variable,
};
pub use shared::Shared;
pub use states::{Call, Dialect, Named, State};

/// The GUID (FMI 2.0) and instantiationToken (FMI 3.0): a UUID (v5) of the model identifier and
/// the whole variable table (names, value references, types, causality, variability, start
/// values), so it changes with the interface, and both interfaces of a binary share it.
pub fn guid_of<M: Model>() -> String {
    // The enumeration types too: FMI 3.0 reads their variables with another function (Int64).
    let enums: String = M::variables()
        .iter()
        .filter_map(|v| v.enumeration.map(|e| format!("{} enumeration {}\n", v.vr, e.name)))
        .collect();
    let text = format!("{}\n{}{enums}", M::info().model_identifier, instance::describe(M::variables()));
    let ns = uuid::Uuid::from_bytes(*b"quadftc-fmi2-cs!");
    format!("{{{}}}", uuid::Uuid::new_v5(&ns, text.as_bytes()).hyphenated())
}
