//! What a model provides: a table of variables, start values in that table, and a step.
//!
//! The runtime owns the values (a [`Store`] indexed by value reference) and enforces who may set
//! what, when; the model reads its inputs and parameters from the store and writes its outputs
//! into it. One table therefore drives the value-reference dispatch, the checks, and the XML.

use serde::{Deserialize, Serialize};
use std::ffi::CString;

use crate::logging::Log;

/// FMI 2.0 causality (section 2.2.7).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    CalculatedParameter,
    Input,
    Output,
    Local,
    Independent,
}

/// FMI 2.0 variability (section 2.2.7).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Variability {
    Constant,
    Fixed,
    Tunable,
    Discrete,
    Continuous,
}

/// FMI 2.0 `initial` attribute.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Initial {
    Exact,
    Approx,
    Calculated,
}

/// The base type of a variable, with the attributes of its type element.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Type {
    Real { unit: &'static str, min: Option<f64>, max: Option<f64> },
    Integer { min: Option<i32>, max: Option<i32> },
    Boolean,
    String,
}

impl Type {
    /// 0 Real, 1 Integer, 2 Boolean, 3 String.
    #[inline]
    pub fn index(&self) -> u8 {
        match self {
            Type::Real { .. } => 0,
            Type::Integer { .. } => 1,
            Type::Boolean => 2,
            Type::String => 3,
        }
    }

    pub fn name(&self) -> &'static str {
        match self {
            Type::Real { .. } => "Real",
            Type::Integer { .. } => "Integer",
            Type::Boolean => "Boolean",
            Type::String => "String",
        }
    }
}

/// One item of an [`Enumeration`]: its value, its name (an identifier, as GUI tools show it) and
/// what it selects.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Item {
    pub name: &'static str,
    pub value: i32,
    pub description: &'static str,
}

/// An enumeration type (FMI 2.0 SimpleType/Enumeration, FMI 3.0 EnumerationType): an Integer
/// variable that selects a mode declares one, so tools show the items' names. The items'
/// values are consecutive and ascending ([`crate::xml::check_table`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Enumeration {
    /// The type's name in TypeDefinitions (unique among the types and the variables).
    pub name: &'static str,
    pub description: &'static str,
    pub items: &'static [Item],
}

impl Enumeration {
    /// The item of value `x`.
    pub fn item(&self, x: i32) -> Option<&'static Item> {
        self.items.iter().find(|i| i.value == x)
    }
}

/// A start value, of the variable's base type.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Start {
    Real(f64),
    Integer(i32),
    Boolean(bool),
    String(&'static str),
}

/// FMI 2.0 `dependenciesKind` (section 2.2.8): how a known enters an unknown.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DependencyKind {
    /// No particular structure: f(v).
    Dependent,
    /// A constant factor c v (Real unknown and known only).
    Constant,
    /// A factor fixed after initialization (Real only; not in InitialUnknowns).
    Fixed,
    /// A factor constant between communication points (Real only; not in InitialUnknowns).
    Tunable,
    /// A discrete factor (Real only; not in InitialUnknowns).
    Discrete,
}

impl DependencyKind {
    pub fn name(self) -> &'static str {
        match self {
            DependencyKind::Dependent => "dependent",
            DependencyKind::Constant => "constant",
            DependencyKind::Fixed => "fixed",
            DependencyKind::Tunable => "tunable",
            DependencyKind::Discrete => "discrete",
        }
    }
}

/// One `ScalarVariable`. Build with the `const fn` constructors, e.g.
/// `Variable::input("phi", V::Phi as u32, "rad", "roll angle")`.
///
/// Dependencies (ModelStructure, section 2.2.8) are value references of knowns; the XML writer
/// turns them into ScalarVariable indices. Not declared (None): for an output at communication
/// points the runtime writes `dependencies=""`, which holds for every model of this runtime
/// (outputs change only in fmi2DoStep, never when an input is set); for an initial unknown the
/// attribute is omitted (it may depend on every known).
#[derive(Clone, Copy, Debug)]
pub struct Variable {
    pub name: &'static str,
    pub vr: u32,
    pub ty: Type,
    pub causality: Causality,
    pub variability: Variability,
    pub initial: Option<Initial>,
    pub start: Option<Start>,
    pub description: &'static str,
    /// Outputs: the inputs this output depends on at communication points.
    pub dependencies: Option<&'static [u32]>,
    /// Outputs: the kind of each of `dependencies`, in the same order.
    pub dependencies_kind: Option<&'static [DependencyKind]>,
    /// Initial unknowns: the knowns (inputs, initial = exact) this value depends on in
    /// Initialization Mode.
    pub initial_dependencies: Option<&'static [u32]>,
    /// Initial unknowns: the kind of each of `initial_dependencies` (dependent or constant).
    pub initial_dependencies_kind: Option<&'static [DependencyKind]>,
    /// Integers that select a mode: the enumeration type (FMI 2.0 reads and writes them as
    /// Integer, FMI 3.0 as Int64; the store keeps them with the Integers).
    pub enumeration: Option<&'static Enumeration>,
    /// Reals: the unit tools show the value in (a DisplayUnit of the unit in
    /// [`crate::units::DISPLAY_UNITS`]); by default deg for rad and deg/s for rad/s.
    pub display_unit: Option<&'static str>,
    /// What the description (one line for a tool's dialog) leaves out: written to
    /// documentation/index.html only.
    pub details: Option<&'static str>,
}

const fn real(unit: &'static str) -> Type {
    Type::Real { unit, min: None, max: None }
}

/// The default display unit of `unit` (angles and angular rates in degrees).
const fn default_display(unit: &'static str) -> Option<&'static str> {
    let mut k = 0;
    while k < crate::units::DISPLAY_UNITS.len() {
        let (u, d, _) = crate::units::DISPLAY_UNITS[k];
        if const_str_eq(u, unit) {
            return Some(d);
        }
        k += 1;
    }
    None
}

const fn const_str_eq(a: &str, b: &str) -> bool {
    let (a, b) = (a.as_bytes(), b.as_bytes());
    if a.len() != b.len() {
        return false;
    }
    let mut i = 0;
    while i < a.len() {
        if a[i] != b[i] {
            return false;
        }
        i += 1;
    }
    true
}

impl Variable {
    /// A continuous Real input with start value 0.
    pub const fn input(name: &'static str, vr: u32, unit: &'static str, description: &'static str) -> Self {
        Self {
            name,
            vr,
            ty: real(unit),
            causality: Causality::Input,
            variability: Variability::Continuous,
            initial: None,
            start: Some(Start::Real(0.0)),
            description,
            dependencies: None,
            dependencies_kind: None,
            initial_dependencies: None,
            initial_dependencies_kind: None,
            enumeration: None,
            display_unit: default_display(unit),
            details: None,
        }
    }
    /// A continuous Real output, computed by the model (initial = calculated, no start).
    pub const fn output(name: &'static str, vr: u32, unit: &'static str, description: &'static str) -> Self {
        Self {
            name,
            vr,
            ty: real(unit),
            causality: Causality::Output,
            variability: Variability::Continuous,
            initial: None,
            start: None,
            description,
            dependencies: None,
            dependencies_kind: None,
            initial_dependencies: None,
            initial_dependencies_kind: None,
            enumeration: None,
            display_unit: default_display(unit),
            details: None,
        }
    }
    /// A discrete output of another base type (Integer, Boolean or String).
    pub const fn discrete_output(name: &'static str, vr: u32, ty: Type, description: &'static str) -> Self {
        Self {
            name,
            vr,
            ty,
            causality: Causality::Output,
            variability: Variability::Discrete,
            initial: None,
            start: None,
            description,
            dependencies: None,
            dependencies_kind: None,
            initial_dependencies: None,
            initial_dependencies_kind: None,
            enumeration: None,
            display_unit: None,
            details: None,
        }
    }
    /// A fixed Real parameter (settable before fmi2ExitInitializationMode only).
    pub const fn parameter(
        name: &'static str,
        vr: u32,
        unit: &'static str,
        start: f64,
        description: &'static str,
    ) -> Self {
        Self {
            name,
            vr,
            ty: real(unit),
            causality: Causality::Parameter,
            variability: Variability::Fixed,
            initial: None,
            start: Some(Start::Real(start)),
            description,
            dependencies: None,
            dependencies_kind: None,
            initial_dependencies: None,
            initial_dependencies_kind: None,
            enumeration: None,
            display_unit: default_display(unit),
            details: None,
        }
    }
    /// A fixed parameter of any base type.
    pub const fn typed_parameter(
        name: &'static str,
        vr: u32,
        ty: Type,
        start: Start,
        description: &'static str,
    ) -> Self {
        Self {
            name,
            vr,
            ty,
            causality: Causality::Parameter,
            variability: Variability::Fixed,
            initial: None,
            start: Some(start),
            description,
            dependencies: None,
            dependencies_kind: None,
            initial_dependencies: None,
            initial_dependencies_kind: None,
            enumeration: None,
            display_unit: None,
            details: None,
        }
    }
    /// Make a parameter tunable (settable at communication points).
    pub const fn tunable(mut self) -> Self {
        self.variability = Variability::Tunable;
        self
    }
    /// Make an input or output discrete.
    pub const fn discrete(mut self) -> Self {
        self.variability = Variability::Discrete;
        self
    }
    /// Lower bound of a Real or Integer (checked by every setter, written to the XML).
    pub const fn min(mut self, v: f64) -> Self {
        self.ty = match self.ty {
            Type::Real { unit, max, .. } => Type::Real { unit, min: Some(v), max },
            Type::Integer { max, .. } => Type::Integer { min: Some(v as i32), max },
            t => t,
        };
        self
    }
    /// Upper bound of a Real or Integer.
    pub const fn max(mut self, v: f64) -> Self {
        self.ty = match self.ty {
            Type::Real { unit, min, .. } => Type::Real { unit, min, max: Some(v) },
            Type::Integer { min, .. } => Type::Integer { min, max: Some(v as i32) },
            t => t,
        };
        self
    }

    /// Makes an Integer an enumeration of type `e`; its range is the items'.
    pub const fn enumeration(mut self, e: &'static Enumeration) -> Self {
        let (first, last) = (e.items[0].value, e.items[e.items.len() - 1].value);
        self.ty = Type::Integer { min: Some(first), max: Some(last) };
        self.enumeration = Some(e);
        self
    }
    /// The unit tools show a Real in (None: its unit).
    pub const fn display_unit(mut self, d: Option<&'static str>) -> Self {
        self.display_unit = d;
        self
    }

    /// The details of the description, for the documentation.
    pub const fn details(mut self, d: &'static str) -> Self {
        self.details = Some(d);
        self
    }

    /// Declares the inputs (value references) an output depends on at communication points.
    pub const fn depends_on(mut self, knowns: &'static [u32]) -> Self {
        self.dependencies = Some(knowns);
        self
    }
    /// The dependenciesKind of each of [`Variable::depends_on`]'s knowns, in the same order.
    pub const fn dependencies_kind(mut self, kinds: &'static [DependencyKind]) -> Self {
        self.dependencies_kind = Some(kinds);
        self
    }
    /// Declares the knowns (inputs and variables with initial = exact) an initial unknown
    /// depends on in Initialization Mode.
    pub const fn initial_depends_on(mut self, knowns: &'static [u32]) -> Self {
        self.initial_dependencies = Some(knowns);
        self
    }
    /// The dependenciesKind of each of [`Variable::initial_depends_on`]'s knowns.
    pub const fn initial_dependencies_kind(mut self, kinds: &'static [DependencyKind]) -> Self {
        self.initial_dependencies_kind = Some(kinds);
        self
    }

    /// An output (FMI 2.0: listed in ModelStructure/Outputs).
    pub fn is_output(&self) -> bool {
        self.causality == Causality::Output
    }
    /// Listed in ModelStructure/InitialUnknowns (CS: outputs with initial approx or calculated,
    /// and calculated parameters).
    pub fn is_initial_unknown(&self) -> bool {
        (self.causality == Causality::Output
            && matches!(self.effective_initial(), Some(Initial::Approx | Initial::Calculated)))
            || self.causality == Causality::CalculatedParameter
    }
    /// A known at communication points (the Outputs' dependencies may name it).
    pub fn is_output_known(&self) -> bool {
        matches!(self.causality, Causality::Input | Causality::Independent)
    }
    /// A known in Initialization Mode (the InitialUnknowns' dependencies may name it).
    pub fn is_initial_known(&self) -> bool {
        matches!(self.causality, Causality::Input | Causality::Independent)
            || self.effective_initial() == Some(Initial::Exact)
    }

    /// The effective `initial` (explicit, or the spec's default for the combination).
    pub fn effective_initial(&self) -> Option<Initial> {
        if self.initial.is_some() {
            return self.initial;
        }
        match (self.causality, self.variability) {
            (Causality::Input, _) | (Causality::Independent, _) => None,
            (_, Variability::Constant) => Some(Initial::Exact),
            (Causality::Parameter, _) => Some(Initial::Exact),
            (Causality::CalculatedParameter, _) => Some(Initial::Calculated),
            (Causality::Output, _) | (Causality::Local, _) => Some(Initial::Calculated),
        }
    }
}

/// Joins three parts of a variable table at compile time (tables are `static` arrays), so that
/// parts shared by several models are written once.
pub const fn concat3<const A: usize, const B: usize, const C: usize, const N: usize>(
    a: [Variable; A],
    b: [Variable; B],
    c: [Variable; C],
) -> [Variable; N] {
    assert!(A + B + C == N && A > 0, "the table's length is the sum of its parts");
    let mut out = [a[0]; N];
    let mut i = 0;
    while i < A {
        out[i] = a[i];
        i += 1;
    }
    let mut j = 0;
    while j < B {
        out[A + j] = b[j];
        j += 1;
    }
    let mut k = 0;
    while k < C {
        out[A + B + k] = c[k];
        k += 1;
    }
    out
}

/// The model-level facts written into modelDescription.xml.
#[derive(Clone, Copy, Debug)]
pub struct ModelInfo {
    pub model_identifier: &'static str,
    pub model_name: &'static str,
    pub description: &'static str,
    pub author: &'static str,
    pub version: &'static str,
    /// Log categories beyond the five standard ones (name, description).
    pub extra_log_categories: &'static [(&'static str, &'static str)],
    pub default_start: f64,
    pub default_stop: f64,
    pub default_step: f64,
}

/// An FMI 3.0 terminal (terminalsAndIcons.xml): variables a tool connects as one, to the
/// terminal of the same `kind` of another FMU, member by member (the member names are the
/// variable names, so a pair of FMUs whose names match connects by terminal too).
#[derive(Clone, Copy, Debug)]
pub struct Terminal {
    pub name: &'static str,
    /// terminalKind: equal on the two sides of a connection.
    pub kind: &'static str,
    /// matchingRule: "plug" (every member on both sides) or "bus" (the members both have).
    pub matching_rule: &'static str,
    pub description: &'static str,
    /// The variables, by name (variableKind signal, memberName the variable's name).
    pub members: &'static [&'static str],
}

/// A model error: the message becomes the log line, the call returns fmi2Error.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelError(pub String);

impl<T: Into<String>> From<T> for ModelError {
    fn from(s: T) -> Self {
        ModelError(s.into())
    }
}

/// The values of all variables, indexed by value reference (each type in its own array).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Store {
    pub reals: Vec<f64>,
    pub integers: Vec<i32>,
    pub booleans: Vec<bool>,
    pub strings: Vec<CString>,
    /// Counts the setter calls that changed a parameter (see [`Store::parameters_version`]);
    /// not part of an FMU state's bytes (a deserialized store starts again at 0).
    #[serde(skip)]
    parameters_set: u64,
    /// Counts the setter calls that set an input (see [`Store::inputs_version`]).
    #[serde(default)]
    inputs_set: u64,
    /// Which variables (by value reference) a setter has set as inputs (see
    /// [`Store::input_was_set`]).
    #[serde(default)]
    inputs_seen: Vec<bool>,
}

impl PartialEq for Store {
    /// The values only.
    fn eq(&self, o: &Self) -> bool {
        self.reals == o.reals && self.integers == o.integers && self.booleans == o.booleans && self.strings == o.strings
    }
}

impl Store {
    /// A store holding the start values of `vars` (zero, false or "" where there is none).
    pub fn from_starts(vars: &[Variable]) -> Self {
        let n = vars.iter().map(|v| v.vr as usize + 1).max().unwrap_or(0);
        let mut s = Store {
            reals: vec![0.0; n],
            integers: vec![0; n],
            booleans: vec![false; n],
            strings: vec![CString::default(); n],
            parameters_set: 0,
            inputs_set: 0,
            inputs_seen: vec![false; n],
        };
        for v in vars {
            let i = v.vr as usize;
            match v.start {
                Some(Start::Real(x)) => s.reals[i] = x,
                Some(Start::Integer(x)) => s.integers[i] = x,
                Some(Start::Boolean(x)) => s.booleans[i] = x,
                Some(Start::String(x)) => s.strings[i] = CString::new(x).unwrap_or_default(),
                None => {}
            }
        }
        s
    }
    /// Changes whenever a setter changed a parameter (tunable ones between steps), so that a
    /// model may keep what it derives from parameters until then; a model holding such a cache
    /// must leave it out of its serialized state (a deserialized store starts at 0 again).
    #[inline]
    pub fn parameters_version(&self) -> u64 {
        self.parameters_set
    }
    /// The number of setter calls that set an input since instantiation: 0 before the first
    /// step means that the master never set one (every input is its start value).
    #[inline]
    pub fn inputs_version(&self) -> u64 {
        self.inputs_set
    }
    /// Marks the inputs set (the setters do; a model's own tests may).
    pub fn inputs_changed(&mut self) {
        self.inputs_set = self.inputs_set.wrapping_add(1);
    }
    /// Whether a setter has set input `vr` since instantiation (a master that connects only
    /// some of a model's inputs leaves the others at their start values).
    #[inline]
    pub fn input_was_set(&self, vr: impl Into<u32>) -> bool {
        self.inputs_seen.get(vr.into() as usize).copied().unwrap_or(false)
    }
    /// Marks input `vr` set (the setters do).
    #[inline]
    pub fn mark_input_set(&mut self, vr: u32) {
        if let Some(seen) = self.inputs_seen.get_mut(vr as usize) {
            *seen = true;
        }
    }
    /// Marks the parameters changed (the setters do; a model's own tests may).
    pub fn parameters_changed(&mut self) {
        self.parameters_set = self.parameters_set.wrapping_add(1);
    }
    #[inline]
    pub fn real(&self, vr: impl Into<u32>) -> f64 {
        self.reals[vr.into() as usize]
    }
    #[inline]
    pub fn set_real(&mut self, vr: impl Into<u32>, x: f64) {
        self.reals[vr.into() as usize] = x;
    }
    #[inline]
    pub fn integer(&self, vr: impl Into<u32>) -> i32 {
        self.integers[vr.into() as usize]
    }
    #[inline]
    pub fn set_integer(&mut self, vr: impl Into<u32>, x: i32) {
        self.integers[vr.into() as usize] = x;
    }
    #[inline]
    pub fn boolean(&self, vr: impl Into<u32>) -> bool {
        self.booleans[vr.into() as usize]
    }
    #[inline]
    pub fn set_boolean(&mut self, vr: impl Into<u32>, x: bool) {
        self.booleans[vr.into() as usize] = x;
    }
    pub fn string(&self, vr: impl Into<u32>) -> &str {
        self.strings[vr.into() as usize].to_str().unwrap_or("")
    }
    /// Writes a string output (allocates: not for the step path).
    pub fn set_string(&mut self, vr: impl Into<u32>, x: &str) {
        self.strings[vr.into() as usize] = CString::new(x.replace('\0', "")).unwrap_or_default();
    }
}

/// A co-simulation model. The runtime calls these, never with raw pointers.
pub trait Model: Clone + Send + Serialize + for<'de> Deserialize<'de> + 'static {
    fn info() -> &'static ModelInfo;
    fn variables() -> &'static [Variable];
    /// The FMI 3.0 terminals (none by default: no terminalsAndIcons.xml).
    fn terminals() -> &'static [Terminal] {
        &[]
    }
    /// A model as after fmi2Instantiate (fmi2Reset builds a new one).
    fn new() -> Self;
    /// Computes everything derived from parameters and the current inputs, including the initial
    /// outputs. Called by fmi2ExitInitializationMode and, during initialization mode, before a
    /// getter reads values that a setter may have changed. Must be idempotent.
    /// `t` is the start time of fmi2SetupExperiment.
    fn initialize(&mut self, io: &mut Store, t: f64, log: &mut Log) -> Result<(), ModelError>;
    /// Advances from `t` to `t + h`. Inputs and tunable parameters are read from `io`; outputs
    /// are written to it. Must not allocate.
    fn do_step(&mut self, io: &mut Store, t: f64, h: f64, log: &mut Log) -> Result<(), ModelError>;
    /// Direct feedthrough: called before a getter reads values when an input was set since the
    /// last step (or the last answer) at communication point `t`, so that outputs which depend
    /// on the inputs answer them. The default does nothing (outputs depend on the state only).
    /// Must not allocate.
    fn answer(&mut self, io: &mut Store, t: f64, log: &mut Log) -> Result<(), ModelError> {
        let _ = (io, t, log);
        Ok(())
    }
    /// Checks a restored model (fmi2SetFMUstate, fmi2DeSerializeFMUstate) for consistency; the
    /// runtime has already checked the bytes and its own part of the state. An Err refuses it.
    fn validate(&self) -> Result<(), ModelError> {
        Ok(())
    }
    /// Called by fmi2DoStep after the runtime's own checks of `t` and `h` and before
    /// [`Model::do_step`]: the place to refuse a step the model cannot take in bounded time
    /// (e.g. more internal ticks than it allows). An Err is logged and returned as fmi2Error,
    /// with nothing changed. Must not allocate unless it fails.
    fn check_step(&self, io: &Store, t: f64, h: f64) -> Result<(), ModelError> {
        let _ = (io, t, h);
        Ok(())
    }
    /// The continuous states and event indicators of a model with a Model Exchange interface
    /// (crate::me); None (the default): Co-Simulation only.
    fn model_exchange() -> Option<&'static crate::me::MeInfo> {
        None
    }
    /// The model's continuous part (Some whenever [`Model::model_exchange`] is).
    fn continuous(&mut self) -> Option<&mut dyn crate::me::Continuous> {
        None
    }
    /// Whether [`Model::directional_derivative`] is provided (providesDirectionalDerivative(s)
    /// and providesAdjointDerivatives: crate::jacobian).
    fn provides_directional_derivatives() -> bool {
        false
    }
    /// The directional derivative `out` = J `seed` at the current time, states and inputs, J
    /// the partial derivatives of the `unknowns` (value references of Real outputs and, in Model
    /// Exchange, derivatives) with respect to the `knowns` (Real inputs and, in Model Exchange,
    /// continuous states), in the `interface` of the instance. The runtime has checked the value
    /// references, the lengths and that the seed is finite. Must not allocate unless it fails.
    fn directional_derivative(
        &mut self,
        io: &Store,
        interface: crate::me::Interface,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
        out: &mut [f64],
    ) -> Result<(), ModelError> {
        let _ = (io, interface, unknowns, knowns, seed, out);
        Err("not provided".into())
    }
}
