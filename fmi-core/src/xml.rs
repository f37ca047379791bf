//! What the modelDescription.xml of both standards shares, written from the model's variable
//! table with quick-xml: the skeleton (root, CoSimulation, UnitDefinitions, TypeDefinitions, LogCategories,
//! DefaultExperiment, the ModelVariables and ModelStructure elements), the attribute texts, the
//! table checks, and the documentation page. The output is deterministic (no generation date),
//! so the committed copies can be compared byte for byte.

pub use quick_xml::events::{BytesDecl, BytesEnd, BytesStart, BytesText, Event};
pub use quick_xml::Writer;

use crate::logging::STANDARD_CATEGORIES;
use crate::model::{
    Causality, DependencyKind, Enumeration, Initial, Model, ModelInfo, Start, Terminal, Type, Variability, Variable,
};
use crate::units;

/// A Real as the shortest text that reads back to the same f64.
pub fn g(x: f64) -> String {
    // Shortest text that reads back to the same f64.
    format!("{x:?}").trim_end_matches(".0").to_string()
}

/// The attribute text of a causality (the same in FMI 2.0 and 3.0).
pub fn causality(c: Causality) -> &'static str {
    match c {
        Causality::Parameter => "parameter",
        Causality::CalculatedParameter => "calculatedParameter",
        Causality::Input => "input",
        Causality::Output => "output",
        Causality::Local => "local",
        Causality::Independent => "independent",
    }
}

/// The attribute text of a variability (the same in FMI 2.0 and 3.0).
pub fn variability(v: Variability) -> &'static str {
    match v {
        Variability::Constant => "constant",
        Variability::Fixed => "fixed",
        Variability::Tunable => "tunable",
        Variability::Discrete => "discrete",
        Variability::Continuous => "continuous",
    }
}

/// The longest description (characters): a tool's dialog shows it on one line; the details
/// go to the documentation ([`Variable::details`]).
pub const MAX_DESCRIPTION: usize = 100;

/// Checks the table against the spec's legal combinations (section 2.2.7); Err names the variable.
pub fn check_table<M: Model>() -> Result<(), String> {
    let vars = M::variables();
    let mut names = std::collections::HashSet::new();
    for v in vars {
        if !names.insert(v.name) {
            return Err(format!("variable name {} is used twice", v.name));
        }
        check_description(v)?;
        check_enumeration(vars, v)?;
        check_units(v)?;
        check_start_and_kind(v)?;
        check_dependency_lists(vars, v)?;
    }
    Ok(())
}

/// A description, short enough for one line of a tool's dialog.
fn check_description(v: &Variable) -> Result<(), String> {
    if v.description.is_empty() {
        return Err(format!("variable {} has no description", v.name));
    }
    let n = v.description.chars().count();
    if n > MAX_DESCRIPTION {
        return Err(format!(
            "variable {}: its description has {n} characters, more than {MAX_DESCRIPTION} (move the rest to details)",
            v.name
        ));
    }
    Ok(())
}

/// A Real's unit is one fmi_core::units defines, and a display unit one of that unit's.
fn check_units(v: &Variable) -> Result<(), String> {
    if let Some(d) = v.display_unit {
        let unit = match v.ty {
            Type::Real { unit, .. } => unit,
            _ => return Err(format!("variable {}: a display unit, but it is not a Real", v.name)),
        };
        if !units::display_units(unit).any(|(n, _)| n == d) {
            return Err(format!("variable {}: display unit {d} is not one of unit {unit}'s", v.name));
        }
    }
    if let Type::Real { unit, .. } = v.ty {
        if units::exponents(unit).is_none() {
            return Err(format!("variable {} has unit {unit:?}, which fmi_core::units does not define", v.name));
        }
    }
    Ok(())
}

/// Variability against type and causality, and a start value where (and of the type) the
/// combination requires one.
fn check_start_and_kind(v: &Variable) -> Result<(), String> {
    if v.variability == Variability::Continuous && !matches!(v.ty, Type::Real { .. }) {
        return Err(format!("variable {} is continuous but not Real", v.name));
    }
    let needs_start =
        matches!(v.effective_initial(), Some(Initial::Exact | Initial::Approx)) || v.causality == Causality::Input;
    if needs_start != v.start.is_some() {
        return Err(format!(
            "variable {}: start value {} (causality {:?}, initial {:?})",
            v.name,
            if needs_start { "required" } else { "forbidden" },
            v.causality,
            v.effective_initial()
        ));
    }
    let ok = match v.causality {
        Causality::Parameter => matches!(v.variability, Variability::Fixed | Variability::Tunable),
        Causality::Input | Causality::Output => {
            matches!(v.variability, Variability::Discrete | Variability::Continuous)
                || (v.causality == Causality::Output && v.variability == Variability::Constant)
        }
        _ => true,
    };
    if !ok {
        return Err(format!(
            "variable {}: causality {:?} with variability {:?} is not allowed",
            v.name, v.causality, v.variability
        ));
    }
    let start_ty_ok = matches!(
        (v.start, v.ty),
        (None, _)
            | (Some(Start::Real(_)), Type::Real { .. })
            | (Some(Start::Integer(_)), Type::Integer { .. })
            | (Some(Start::Boolean(_)), Type::Boolean)
            | (Some(Start::String(_)), Type::String)
    );
    if !start_ty_ok {
        return Err(format!("variable {}: start value of the wrong type", v.name));
    }
    Ok(())
}

/// Dependencies only on an output, initial dependencies only on an initial unknown, each
/// naming variables the list may hold.
fn check_dependency_lists(vars: &[Variable], v: &Variable) -> Result<(), String> {
    if (v.dependencies.is_some() || v.dependencies_kind.is_some()) && !v.is_output() {
        return Err(format!("variable {}: dependencies declared, but it is not an output", v.name));
    }
    if (v.initial_dependencies.is_some() || v.initial_dependencies_kind.is_some()) && !v.is_initial_unknown() {
        return Err(format!("variable {}: initial dependencies declared, but it is not an initial unknown", v.name));
    }
    check_dependencies(vars, v, "Outputs", v.dependencies, v.dependencies_kind, Variable::is_output_known)?;
    check_dependencies(
        vars,
        v,
        "InitialUnknowns",
        v.initial_dependencies,
        v.initial_dependencies_kind,
        Variable::is_initial_known,
    )
}

/// An enumeration's rules: on an Integer with the items' range, items consecutive from the first
/// with unique names, the start an item, the type's name not a variable's and one definition
/// per name.
fn check_enumeration(vars: &[Variable], v: &Variable) -> Result<(), String> {
    let Some(e) = v.enumeration else { return Ok(()) };
    let err = |m: String| Err(format!("variable {}, enumeration {}: {m}", v.name, e.name));
    if e.items.is_empty() {
        return err("no items".into());
    }
    for (k, item) in e.items.iter().enumerate() {
        if item.value != e.items[0].value + k as i32 {
            return err(format!("item {} has value {}; the values must be consecutive", item.name, item.value));
        }
        if e.items[..k].iter().any(|i| i.name == item.name) || item.name.is_empty() || item.description.is_empty() {
            return err(format!("item {:?}: names unique and not empty, each with a description", item.name));
        }
    }
    let (first, last) = (e.items[0].value, e.items[e.items.len() - 1].value);
    if v.ty != (Type::Integer { min: Some(first), max: Some(last) }) {
        return err("not an Integer with the items' range (use Variable::enumeration)".into());
    }
    if let Some(Start::Integer(x)) = v.start {
        if e.item(x).is_none() {
            return err(format!("the start value {x} is no item"));
        }
    }
    if vars.iter().any(|u| u.name == e.name) {
        return err("a variable has the type's name".into());
    }
    if vars.iter().any(|u| u.enumeration.is_some_and(|f| f.name == e.name && f != e)) {
        return err("two different types of this name".into());
    }
    Ok(())
}

/// The enumeration types `vars` use, once each, in the order of their first use.
pub fn enumerations(vars: &[Variable]) -> Vec<&'static Enumeration> {
    let mut out: Vec<&'static Enumeration> = vec![];
    for e in vars.iter().filter_map(|v| v.enumeration) {
        if !out.iter().any(|f| f.name == e.name) {
            out.push(e);
        }
    }
    out
}

/// TypeDefinitions with the enumeration types of `vars` (none: no element): FMI 2.0 as
/// SimpleType/Enumeration, FMI 3.0 (`fmi3`) as EnumerationType, with the same Items.
pub fn type_definitions(w: &mut XmlWriter, vars: &[Variable], fmi3: bool) {
    let types = enumerations(vars);
    if types.is_empty() {
        return;
    }
    ev(w, Event::Start(BytesStart::new("TypeDefinitions")));
    for e in types {
        let attrs = [("name", e.name), ("description", e.description)];
        let outer = if fmi3 { "EnumerationType" } else { "SimpleType" };
        ev(w, Event::Start(BytesStart::new(outer).with_attributes(attrs)));
        if !fmi3 {
            ev(w, Event::Start(BytesStart::new("Enumeration")));
        }
        for i in e.items {
            let value = i.value.to_string();
            let item = [("name", i.name), ("value", value.as_str()), ("description", i.description)];
            ev(w, Event::Empty(BytesStart::new("Item").with_attributes(item)));
        }
        if !fmi3 {
            ev(w, Event::End(BytesEnd::new("Enumeration")));
        }
        ev(w, Event::End(BytesEnd::new(outer)));
    }
    ev(w, Event::End(BytesEnd::new("TypeDefinitions")));
}

/// The dependencies attribute texts: the knowns `deps` as the standard names them (`key`:
/// FMI 2.0 the 1-based index, FMI 3.0 the value reference), ascending as both standards require,
/// and their kinds in the same order.
pub fn dependency_text(
    deps: &[u32],
    kinds: Option<&[DependencyKind]>,
    key: impl Fn(u32) -> usize,
) -> (String, Option<String>) {
    let mut pairs: Vec<(usize, Option<DependencyKind>)> =
        deps.iter().enumerate().map(|(k, vr)| (key(*vr), kinds.map(|ks| ks[k]))).collect();
    pairs.sort_by_key(|p| p.0);
    let keys = pairs.iter().map(|p| p.0.to_string()).collect::<Vec<_>>().join(" ");
    let kinds = kinds.map(|_| pairs.iter().map(|p| p.1.expect("same length").name()).collect::<Vec<_>>().join(" "));
    (keys, kinds)
}

/// Checks one declared dependency list (section 2.2.8); Err names the variable.
fn check_dependencies(
    vars: &[Variable],
    v: &Variable,
    list: &str,
    deps: Option<&[u32]>,
    kinds: Option<&[DependencyKind]>,
    is_known: fn(&Variable) -> bool,
) -> Result<(), String> {
    let Some(deps) = deps else {
        return match kinds {
            Some(_) => Err(format!("variable {}: {list} dependenciesKind without dependencies", v.name)),
            None => Ok(()),
        };
    };
    if let Some(k) = kinds {
        if k.len() != deps.len() {
            return Err(format!(
                "variable {}: {list} declares {} dependencies but {} dependenciesKind",
                v.name,
                deps.len(),
                k.len()
            ));
        }
    }
    for (n, vr) in deps.iter().enumerate() {
        let Some(d) = vars.iter().find(|x| x.vr == *vr) else {
            return Err(format!("variable {}: {list} dependency on value reference {vr}, which is unknown", v.name));
        };
        if !is_known(d) {
            return Err(format!(
                "variable {}: {list} dependency on {} (causality {:?}, initial {:?}), which is not a known there",
                v.name,
                d.name,
                d.causality,
                d.effective_initial()
            ));
        }
        if deps[..n].contains(vr) {
            return Err(format!("variable {}: {list} dependency on {} is listed twice", v.name, d.name));
        }
        let kind = kinds.map(|k| k[n]).unwrap_or(DependencyKind::Dependent);
        let real = matches!(v.ty, Type::Real { .. }) && matches!(d.ty, Type::Real { .. });
        if kind != DependencyKind::Dependent && !real {
            return Err(format!(
                "variable {}: dependenciesKind {} on {} needs a Real unknown and a Real known",
                v.name,
                kind.name(),
                d.name
            ));
        }
        if list == "InitialUnknowns" && !matches!(kind, DependencyKind::Dependent | DependencyKind::Constant) {
            return Err(format!(
                "variable {}: dependenciesKind {} is not allowed in InitialUnknowns (only dependent, constant)",
                v.name,
                kind.name()
            ));
        }
    }
    Ok(())
}

/// UnitDefinitions: the units `vars` use, in the order of [`units::UNITS`] (the same elements in
/// FMI 2.0 and 3.0).
pub fn unit_definitions(w: &mut Writer<Vec<u8>>, vars: &[Variable]) {
    let used: Vec<&(&str, [i8; 4])> = units::UNITS
        .iter()
        .filter(|(n, _)| vars.iter().any(|v| matches!(v.ty, Type::Real { unit, .. } if unit == *n)))
        .collect();
    if !used.is_empty() {
        ev(w, Event::Start(BytesStart::new("UnitDefinitions")));
        for (name, e) in used {
            ev(w, Event::Start(BytesStart::new("Unit").with_attributes([("name", *name)])));
            let mut base = BytesStart::new("BaseUnit");
            for (k, x) in ["kg", "m", "s", "rad"].iter().zip(e) {
                if *x != 0 {
                    base.push_attribute((*k, x.to_string().as_str()));
                }
            }
            ev(w, Event::Empty(base));
            // The display units a variable of this unit names.
            for (d, factor) in units::display_units(name) {
                if vars
                    .iter()
                    .any(|v| matches!(v.ty, Type::Real { unit, .. } if unit == *name) && v.display_unit == Some(d))
                {
                    let f = g(factor);
                    ev(w, Event::Empty(BytesStart::new("DisplayUnit").with_attributes([("name", d), ("factor", &f)])));
                }
            }
            ev(w, Event::End(BytesEnd::new("Unit")));
        }
        ev(w, Event::End(BytesEnd::new("UnitDefinitions")));
    }
}

/// LogCategories: the five standard categories, then the model's (FMI 2.0 and 3.0 alike).
pub fn log_categories(w: &mut Writer<Vec<u8>>, info: &ModelInfo) {
    ev(w, Event::Start(BytesStart::new("LogCategories")));
    for (name, desc) in STANDARD_CATEGORIES.iter().chain(info.extra_log_categories) {
        ev(w, Event::Empty(BytesStart::new("Category").with_attributes([("name", *name), ("description", *desc)])));
    }
    ev(w, Event::End(BytesEnd::new("LogCategories")));
}

/// The text of an `initial` attribute.
pub fn initial(i: Initial) -> &'static str {
    match i {
        Initial::Exact => "exact",
        Initial::Approx => "approx",
        Initial::Calculated => "calculated",
    }
}

/// The attributes every variable element has in both standards, in their order: name,
/// valueReference, description, causality, variability, initial (if declared).
pub fn variable_attributes(e: &mut BytesStart, v: &Variable) {
    e.push_attribute(("name", v.name));
    e.push_attribute(("valueReference", v.vr.to_string().as_str()));
    e.push_attribute(("description", v.description));
    e.push_attribute(("causality", causality(v.causality)));
    e.push_attribute(("variability", variability(v.variability)));
    if let Some(init) = v.initial {
        e.push_attribute(("initial", initial(init)));
    }
}

/// The type attributes of `v` (unit, min, max) and its start value unless a String (FMI 2.0
/// writes it as an attribute, FMI 3.0 as a child element), in this order.
pub fn type_attributes(t: &mut BytesStart, v: &Variable) {
    if let Some(e) = v.enumeration {
        // The range is the type's.
        t.push_attribute(("declaredType", e.name));
    }
    match v.ty {
        Type::Integer { .. } if v.enumeration.is_some() => {}
        Type::Real { unit, min, max } => {
            t.push_attribute(("unit", unit));
            if let Some(d) = v.display_unit {
                t.push_attribute(("displayUnit", d));
            }
            if let Some(m) = min {
                t.push_attribute(("min", g(m).as_str()));
            }
            if let Some(m) = max {
                t.push_attribute(("max", g(m).as_str()));
            }
        }
        Type::Integer { min, max } => {
            if let Some(m) = min {
                t.push_attribute(("min", m.to_string().as_str()));
            }
            if let Some(m) = max {
                t.push_attribute(("max", m.to_string().as_str()));
            }
        }
        _ => {}
    }
    match v.start {
        Some(Start::Real(x)) => t.push_attribute(("start", g(x).as_str())),
        Some(Start::Integer(x)) => t.push_attribute(("start", x.to_string().as_str())),
        Some(Start::Boolean(x)) => t.push_attribute(("start", if x { "true" } else { "false" })),
        Some(Start::String(_)) | None => {}
    }
}

/// The parts of modelDescription.xml that differ between the standards' headers.
pub struct Header<'a> {
    /// "2.0" or "3.0"
    pub fmi_version: &'a str,
    /// The identity attribute: ("guid", ..) or ("instantiationToken", ..).
    pub identity: (&'a str, &'a str),
    pub generation_tool: &'a str,
    /// The CoSimulation element's capability flags, after modelIdentifier.
    pub co_simulation: &'a [(&'a str, &'a str)],
    /// The ModelExchange element's capability flags (None: Co-Simulation only), and attributes
    /// of the root after variableNamingConvention (FMI 2.0: numberOfEventIndicators).
    pub model_exchange: Option<ModelExchangeHeader<'a>>,
}

/// What a model with a Model Exchange interface adds to the header.
pub struct ModelExchangeHeader<'a> {
    pub flags: Vec<(&'a str, String)>,
    pub root: Vec<(&'a str, String)>,
}

/// The ModelExchange element (before CoSimulation, as both schemas order them).
pub fn model_exchange_element(w: &mut XmlWriter, info: &ModelInfo, me: &ModelExchangeHeader) {
    let mut e = BytesStart::new("ModelExchange").with_attributes([("modelIdentifier", info.model_identifier)]);
    e.extend_attributes(me.flags.iter().map(|(k, v)| (*k, v.as_str())));
    ev(w, Event::Empty(e));
}

/// The Model Exchange description of `M`, if it has one, after checking it against the table:
/// states and derivatives are continuous Real locals or outputs, each named once, and the
/// event indicators are Real variables.
pub fn checked_model_exchange<M: Model>() -> Option<&'static crate::me::MeInfo> {
    let me = M::model_exchange()?;
    let vars = M::variables();
    let var = |vr: u32| vars.iter().find(|v| v.vr == vr);
    let mut seen = std::collections::HashSet::new();
    assert_eq!(me.states.len(), me.derivatives.len(), "one derivative per state");
    for &x in me.states {
        for vr in [x, me.derivatives[me.states.iter().position(|&s| s == x).expect("a state")]] {
            let v = var(vr).unwrap_or_else(|| panic!("state or derivative value reference {vr} is not in the table"));
            assert!(
                matches!(v.ty, Type::Real { .. }) && v.variability == Variability::Continuous,
                "{} must be a continuous Real to be a state or derivative",
                v.name
            );
            assert!(seen.insert(vr), "{} is named twice among the states and derivatives", v.name);
        }
    }
    for &vr in me.event_indicators {
        let v = var(vr).unwrap_or_else(|| panic!("event indicator value reference {vr} is not in the table"));
        assert!(matches!(v.ty, Type::Real { .. }), "event indicator {} must be a Real", v.name);
    }
    // Declared dependencies: on states and inputs, each once.
    let knowns = |of: &str, deps: &[u32]| {
        for (n, &d) in deps.iter().enumerate() {
            let input = var(d).is_some_and(|v| v.causality == crate::Causality::Input);
            assert!(input || me.states.contains(&d), "{of}: dependency on {d}, which is neither a state nor an input");
            assert!(!deps[..n].contains(&d), "{of}: dependency on {d} is listed twice");
        }
    };
    if let Some(dd) = me.derivative_dependencies {
        assert_eq!(dd.len(), me.states.len(), "one dependency list per derivative");
        for (k, deps) in dd.iter().enumerate() {
            knowns(var(me.derivatives[k]).map_or("?", |v| v.name), deps);
        }
    }
    for (o, deps) in me.output_dependencies {
        let v = var(*o).unwrap_or_else(|| panic!("output value reference {o} is not in the table"));
        assert!(v.is_output() && v.dependencies.is_none(), "{}: not an output without declared dependencies", v.name);
        knowns(v.name, deps);
    }
    Some(me)
}

/// "true" if model `M` provides directional (and adjoint) derivatives, else "false".
pub fn partials_flag<M: Model>() -> &'static str {
    if M::provides_directional_derivatives() {
        "true"
    } else {
        "false"
    }
}

/// The capability flags `flags` with those named in `keys` (the standard's names of the partial
/// derivatives' flags) set to what model `M` provides.
pub fn with_partials<M: Model, const N: usize>(
    flags: [(&'static str, &'static str); N],
    keys: &[&str],
) -> [(&'static str, &'static str); N] {
    flags.map(|(k, v)| (k, if keys.contains(&k) { partials_flag::<M>() } else { v }))
}

/// The writer the standards' closures write their elements with.
pub type XmlWriter = Writer<Vec<u8>>;

/// Writes one event (writing to a Vec cannot fail).
pub fn ev(w: &mut XmlWriter, e: Event) {
    w.write_event(e).expect("writing to a Vec cannot fail");
}

/// The modelDescription.xml skeleton of both standards, in their schemas' element order:
/// the root, CoSimulation, UnitDefinitions, TypeDefinitions, LogCategories, DefaultExperiment, then
/// ModelVariables and ModelStructure with the standard's elements (`variables`, `structure`).
/// `vars` are the variables the file lists (for the units). Deterministic (no date).
pub fn model_description_skeleton<M: Model>(
    h: &Header,
    vars: &[Variable],
    variables: impl FnOnce(&mut XmlWriter),
    structure: impl FnOnce(&mut XmlWriter),
) -> String {
    let info = M::info();
    let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
    ev(&mut w, Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)));
    let root = BytesStart::new("fmiModelDescription").with_attributes([
        ("fmiVersion", h.fmi_version),
        ("modelName", info.model_name),
        h.identity,
        ("description", info.description),
        ("author", info.author),
        ("version", info.version),
        ("generationTool", h.generation_tool),
        ("variableNamingConvention", "flat"),
    ]);
    let mut root = root;
    if let Some(me) = &h.model_exchange {
        root.extend_attributes(me.root.iter().map(|(k, v)| (*k, v.as_str())));
    }
    ev(&mut w, Event::Start(root));
    if let Some(me) = &h.model_exchange {
        model_exchange_element(&mut w, info, me);
    }
    let mut cs = BytesStart::new("CoSimulation").with_attributes([("modelIdentifier", info.model_identifier)]);
    cs.extend_attributes(h.co_simulation.iter().copied());
    ev(&mut w, Event::Empty(cs));
    unit_definitions(&mut w, vars);
    type_definitions(&mut w, vars, h.fmi_version != "2.0");
    log_categories(&mut w, info);
    ev(
        &mut w,
        Event::Empty(BytesStart::new("DefaultExperiment").with_attributes([
            ("startTime", g(info.default_start).as_str()),
            ("stopTime", g(info.default_stop).as_str()),
            ("stepSize", g(info.default_step).as_str()),
        ])),
    );
    ev(&mut w, Event::Start(BytesStart::new("ModelVariables")));
    variables(&mut w);
    ev(&mut w, Event::End(BytesEnd::new("ModelVariables")));
    ev(&mut w, Event::Start(BytesStart::new("ModelStructure")));
    structure(&mut w);
    ev(&mut w, Event::End(BytesEnd::new("ModelStructure")));
    ev(&mut w, Event::End(BytesEnd::new("fmiModelDescription")));
    let mut s = String::from_utf8(w.into_inner()).expect("UTF-8");
    s.push('\n');
    s
}

/// The dependencies of an unknown as listed in ModelStructure: an output's at communication
/// points (not declared: none, since outputs change only in a step, never straight from an
/// input), an initial unknown's in Initialization Mode (not declared: attribute omitted).
pub fn declared_dependencies(
    v: &Variable,
    output: bool,
) -> (Option<&'static [u32]>, Option<&'static [DependencyKind]>) {
    if output {
        (Some(v.dependencies.unwrap_or(&[])), v.dependencies_kind)
    } else {
        (v.initial_dependencies, v.initial_dependencies_kind)
    }
}

/// An output's dependencies as ModelStructure lists them: with Model Exchange, an output that
/// declares none depends on the continuous states and the inputs of MeInfo::output_knowns (the
/// knowns the model computes it from; in Co-Simulation, where an output changes only with a
/// step, a superset), else as declared (declared_dependencies).
pub fn me_output_dependencies(
    v: &Variable,
    output: bool,
    me: Option<&crate::MeInfo>,
) -> (Option<&'static [u32]>, Option<&'static [DependencyKind]>) {
    match me {
        Some(m) if output && v.dependencies.is_none() => (Some(m.output_knowns(v.vr)), None),
        _ => declared_dependencies(v, output),
    }
}

fn esc(s: &str) -> String {
    quick_xml::escape::escape(s).into_owned()
}

/// documentation/index.html: the model's description, `extra_html` (how to connect and run it),
/// a table of every variable (its details below its description) and the enumeration types with
/// their items, for a standard (`FMI 2.0`, `FMI 3.0`), with the FMU's identity (`GUID ..`,
/// `instantiationToken ..`, HTML) and the standard's name of each type.
pub fn documentation_html_for<M: Model>(
    extra_html: &str,
    standard: &str,
    identity: &str,
    type_name: impl Fn(&Variable) -> String,
) -> String {
    let info = M::info();
    let rows: String = M::variables().iter().map(|v| variable_row(v, &type_name)).collect();
    let types = enumerations_html(M::variables());
    let terminals = terminals_html(M::terminals());
    format!(
        concat!(
            "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>{id}</title>\n<style>",
            "body{{font-family:sans-serif;max-width:70em;margin:auto}}",
            "td,th{{border-bottom:1px solid #ccc;padding:2px 6px;text-align:left;vertical-align:top}}</style></head>\n",
            "<body><h1>{name}</h1>\n<p>{desc}</p>\n<p>{standard} Co-Simulation, modelIdentifier <code>{id}</code>, ",
            "{identity}. Default experiment: {start} s to {stop} s, step {step} s.</p>\n{extra}\n{terminals}",
            "<h2>Variables</h2>\n<table><tr><th>name</th><th>vr</th><th>type</th><th>causality</th>",
            "<th>variability</th><th>unit</th><th>start</th><th>description</th></tr>\n{rows}</table>\n{types}",
            "</body></html>\n"
        ),
        id = esc(info.model_identifier),
        name = esc(info.model_name),
        desc = esc(info.description),
        standard = esc(standard),
        identity = identity,
        start = g(info.default_start),
        stop = g(info.default_stop),
        step = g(info.default_step),
        extra = extra_html,
        rows = rows,
        types = types,
        terminals = terminals,
    )
}

/// One variable's row of the documentation's table.
fn variable_row(v: &Variable, type_name: &impl Fn(&Variable) -> String) -> String {
    let (unit, range) = match v.ty {
        Type::Real { unit, min, max } => {
            let shown = v.display_unit.map(|d| format!("{unit} (shown in {d})")).unwrap_or(unit.to_string());
            (shown, format!("{} .. {}", min.map(g).unwrap_or_default(), max.map(g).unwrap_or_default()))
        }
        Type::Integer { .. } if v.enumeration.is_some() => (String::new(), String::new()),
        Type::Integer { min, max } => (
            String::new(),
            format!(
                "{} .. {}",
                min.map(|m| m.to_string()).unwrap_or_default(),
                max.map(|m| m.to_string()).unwrap_or_default()
            ),
        ),
        _ => (String::new(), String::new()),
    };
    let start = match v.start {
        Some(Start::Real(x)) => g(x),
        Some(Start::Integer(x)) => match v.enumeration.and_then(|e| e.item(x)) {
            Some(i) => format!("{x} ({})", i.name),
            None => x.to_string(),
        },
        Some(Start::Boolean(x)) => x.to_string(),
        Some(Start::String(x)) => format!("\"{}\"", esc(x)),
        None => String::new(),
    };
    let range = if range.trim() == ".." { String::new() } else { format!(" [{range}]") };
    let ty = match v.enumeration {
        Some(e) => format!("{} <a href=\"#{n}\">{n}</a>", esc(&type_name(v)), n = esc(e.name)),
        None => esc(&type_name(v)),
    };
    let desc = match v.details {
        Some(d) => format!("{}<br><small>{}</small>", esc(v.description), esc(d)),
        None => esc(v.description),
    };
    let cells = [
        format!("<code>{}</code>", esc(v.name)),
        v.vr.to_string(),
        ty,
        causality(v.causality).to_string(),
        variability(v.variability).to_string(),
        esc(&unit),
        esc(&format!("{start}{range}")),
        desc,
    ];
    let mut row = String::from("<tr>");
    for c in cells {
        row.push_str(&format!("<td>{c}</td>"));
    }
    row.push_str("</tr>\n");
    row
}

/// The documentation's section on the table's enumerations (empty without one).
fn enumerations_html(vars: &[Variable]) -> String {
    let mut types = String::new();
    for e in enumerations(vars) {
        types.push_str(&format!(
            "<h3 id=\"{n}\">{n}</h3>\n<p>{}</p>\n<table><tr><th>value</th><th>item</th>",
            esc(e.description),
            n = esc(e.name)
        ));
        types.push_str("<th>description</th></tr>\n");
        for i in e.items {
            types.push_str(&format!(
                "<tr><td>{}</td><td><code>{}</code></td><td>{}</td></tr>\n",
                i.value,
                esc(i.name),
                esc(i.description)
            ));
        }
        types.push_str("</table>\n");
    }
    if types.is_empty() {
        types
    } else {
        format!("<h2>Enumerations</h2>\n{types}")
    }
}

/// The documentation's section on the terminals (empty without one).
fn terminals_html(list: &[Terminal]) -> String {
    let mut terminals = String::new();
    for t in list {
        let members = t.members.iter().map(|m| format!("<code>{}</code>", esc(m))).collect::<Vec<_>>().join(" ");
        terminals.push_str(&format!(
            "<tr><td><code>{}</code></td><td>{}</td><td>{}</td><td>{members}</td></tr>\n",
            esc(t.name),
            esc(t.kind),
            esc(t.description)
        ));
    }
    if terminals.is_empty() {
        return terminals;
    }
    format!(
        "<h2>Terminals</h2>\n<p>The groups a tool connects as one (FMI 3.0: terminalsAndIcons.xml): to the \
         terminal of the same kind of another FMU, member by member.</p>\n<table><tr><th>terminal</th>\
         <th>kind</th><th>description</th><th>members</th></tr>\n{terminals}</table>\n"
    )
}

/// Writes `<dir>/modelDescription.xml` and `<dir>/documentation/index.html`, the files
/// `cargo xtask fmu` zips next to the binary.
pub fn write_stage_files(dir: &std::path::Path, model_description: &str, html: &str) -> std::io::Result<()> {
    std::fs::create_dir_all(dir.join("documentation"))?;
    std::fs::write(dir.join("modelDescription.xml"), model_description)?;
    std::fs::write(dir.join("documentation/index.html"), html)
}
