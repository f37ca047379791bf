//! What the modelDescription.xml of both standards shares, written from the model's variable
//! table with quick-xml: the skeleton (root, CoSimulation, UnitDefinitions, LogCategories,
//! DefaultExperiment, the ModelVariables and ModelStructure elements), the attribute texts, the
//! table checks, and the documentation page. The output is deterministic (no generation date),
//! so the committed copies can be compared byte for byte.

pub use quick_xml::events::{BytesDecl, BytesEnd, BytesStart, BytesText, Event};
use quick_xml::Writer;

use crate::logging::STANDARD_CATEGORIES;
use crate::model::{Causality, DependencyKind, Initial, Model, ModelInfo, Start, Type, Variability, Variable};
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

/// Checks the table against the spec's legal combinations (section 2.2.7); Err names the variable.
pub fn check_table<M: Model>() -> Result<(), String> {
    let vars = M::variables();
    let mut names = std::collections::HashSet::new();
    for v in vars {
        if !names.insert(v.name) {
            return Err(format!("variable name {} is used twice", v.name));
        }
        if v.description.is_empty() {
            return Err(format!("variable {} has no description", v.name));
        }
        if let Type::Real { unit, .. } = v.ty {
            if units::exponents(unit).is_none() {
                return Err(format!("variable {} has unit {unit:?}, which fmi_core::units does not define", v.name));
            }
        }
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
        if (v.dependencies.is_some() || v.dependencies_kind.is_some()) && !v.is_output() {
            return Err(format!("variable {}: dependencies declared, but it is not an output", v.name));
        }
        if (v.initial_dependencies.is_some() || v.initial_dependencies_kind.is_some()) && !v.is_initial_unknown() {
            return Err(format!(
                "variable {}: initial dependencies declared, but it is not an initial unknown",
                v.name
            ));
        }
        check_dependencies(vars, v, "Outputs", v.dependencies, v.dependencies_kind, Variable::is_output_known)?;
        check_dependencies(
            vars,
            v,
            "InitialUnknowns",
            v.initial_dependencies,
            v.initial_dependencies_kind,
            Variable::is_initial_known,
        )?;
    }
    Ok(())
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
    match v.ty {
        Type::Real { unit, min, max } => {
            t.push_attribute(("unit", unit));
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
    Some(me)
}

/// The writer the standards' closures write their elements with.
pub type XmlWriter = Writer<Vec<u8>>;

/// Writes one event (writing to a Vec cannot fail).
pub fn ev(w: &mut XmlWriter, e: Event) {
    w.write_event(e).expect("writing to a Vec cannot fail");
}

/// The modelDescription.xml skeleton of both standards, in their schemas' element order:
/// the root, CoSimulation, UnitDefinitions, LogCategories, DefaultExperiment, then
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

fn esc(s: &str) -> String {
    quick_xml::escape::escape(s).into_owned()
}

/// documentation/index.html: the model's description and a table of every variable, for a standard (`FMI 2.0`, `FMI 3.0`), with the FMU's
/// identity (`GUID ..`, `instantiationToken ..`, HTML) and the standard's name of each type.
pub fn documentation_html_for<M: Model>(
    extra_html: &str,
    standard: &str,
    identity: &str,
    type_name: impl Fn(&Variable) -> String,
) -> String {
    let info = M::info();
    let mut rows = String::new();
    for v in M::variables() {
        let (unit, range) = match v.ty {
            Type::Real { unit, min, max } => {
                (unit.to_string(), format!("{} .. {}", min.map(g).unwrap_or_default(), max.map(g).unwrap_or_default()))
            }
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
            Some(Start::Integer(x)) => x.to_string(),
            Some(Start::Boolean(x)) => x.to_string(),
            Some(Start::String(x)) => format!("\"{}\"", esc(x)),
            None => String::new(),
        };
        let range = if range.trim() == ".." { String::new() } else { format!(" [{range}]") };
        let cells = [
            format!("<code>{}</code>", esc(v.name)),
            v.vr.to_string(),
            type_name(v),
            causality(v.causality).to_string(),
            variability(v.variability).to_string(),
            esc(&unit),
            esc(&format!("{start}{range}")),
            esc(v.description),
        ];
        rows.push_str("<tr>");
        for c in cells {
            rows.push_str(&format!("<td>{c}</td>"));
        }
        rows.push_str("</tr>\n");
    }
    format!(
        concat!(
            "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>{id}</title>\n<style>",
            "body{{font-family:sans-serif;max-width:70em;margin:auto}}",
            "td,th{{border-bottom:1px solid #ccc;padding:2px 6px;text-align:left}}</style></head>\n",
            "<body><h1>{name}</h1>\n<p>{desc}</p>\n<p>{standard} Co-Simulation, modelIdentifier <code>{id}</code>, ",
            "{identity}. Default experiment: {start} s to {stop} s, step {step} s.</p>\n{extra}\n",
            "<h2>Variables</h2>\n<table><tr><th>name</th><th>vr</th><th>type</th><th>causality</th>",
            "<th>variability</th><th>unit</th><th>start</th><th>description</th></tr>\n{rows}</table>\n",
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
    )
}

/// Writes `<dir>/modelDescription.xml` and `<dir>/documentation/index.html`, the files
/// `cargo xtask fmu` zips next to the binary.
pub fn write_stage_files(dir: &std::path::Path, model_description: &str, html: &str) -> std::io::Result<()> {
    std::fs::create_dir_all(dir.join("documentation"))?;
    std::fs::write(dir.join("modelDescription.xml"), model_description)?;
    std::fs::write(dir.join("documentation/index.html"), html)
}
