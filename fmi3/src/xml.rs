//! The FMI 3.0 modelDescription.xml, written from the same variable table as FMI 2.0's, in the
//! core's skeleton (fmi_core::xml), which writes everything the two standards share.
//!
//! What FMI 3.0 writes differently: `instantiationToken` for `guid`; one element per variable
//! named by its type (Float64, Int32, Enumeration, Boolean, String with a `<Start value=..>` child); the
//! independent variable `time`, which FMI 3.0 requires; ModelStructure `Output` /
//! `InitialUnknown` elements that name value references, and dependencies as value references.

use fmi_core::xml::{
    check_table, dependency_text, documentation_html_for, ev, model_description_skeleton, type_attributes,
    variable_attributes, BytesEnd, BytesStart, Event, Header, XmlWriter,
};
use fmi_core::xml::{
    checked_model_exchange, me_output_dependencies, partials_flag, with_partials, ModelExchangeHeader,
};
use fmi_core::{Causality, MeInfo, Model, Start, Terminal, Variable};

use crate::instance::{instantiation_token, variables_with_time, Ty};

/// The CoSimulation capability flags of every FMU of this runtime.
const CO_SIMULATION: [(&str, &str); 14] = [
    ("needsExecutionTool", "false"),
    ("canBeInstantiatedOnlyOncePerProcess", "false"),
    ("canGetAndSetFMUState", "true"),
    ("canSerializeFMUState", "true"),
    ("providesDirectionalDerivatives", "false"),
    ("providesAdjointDerivatives", "false"),
    ("providesPerElementDependencies", "false"),
    ("canHandleVariableCommunicationStepSize", "true"),
    ("maxOutputDerivativeOrder", "0"),
    ("providesIntermediateUpdate", "false"),
    ("mightReturnEarlyFromDoStep", "false"),
    ("canReturnEarlyAfterIntermediateUpdate", "false"),
    ("hasEventMode", "false"),
    ("providesEvaluateDiscreteStates", "false"),
];

/// The flags of the partial derivatives: both come from the model's directional derivative.
const PARTIALS: [&str; 2] = ["providesDirectionalDerivatives", "providesAdjointDerivatives"];

/// The modelDescription.xml text (FMI 3.0) of model `M`.
pub fn model_description<M: Model>() -> String {
    // The table rules are the core's (units, starts, causality/variability, dependencies).
    check_table::<M>().expect("the variable table breaks an FMI rule");
    assert!(
        M::variables().iter().all(|v| v.name != "time" && v.causality != Causality::Independent),
        "the FMI 3.0 writer adds the independent variable `time` itself"
    );
    let vars = variables_with_time::<M>();
    let token = instantiation_token::<M>();
    let me = checked_model_exchange::<M>();
    let co_simulation = with_partials::<M, 14>(CO_SIMULATION, &PARTIALS);
    let header = Header {
        fmi_version: "3.0",
        identity: ("instantiationToken", &token),
        generation_tool: "quadftc fmi3-cs",
        co_simulation: &co_simulation,
        model_exchange: me.map(model_exchange_header::<M>),
    };
    model_description_skeleton::<M>(&header, &vars, |w| typed_variables(w, &vars, me), |w| model_structure::<M>(w, me))
}

/// The ModelExchange capability flags (FMI 3.0 counts the event indicators from ModelStructure).
fn model_exchange_header<M: Model>(me: &MeInfo) -> ModelExchangeHeader<'static> {
    let f = |k: &'static str, v: &str| (k, v.to_string());
    ModelExchangeHeader {
        flags: vec![
            f("needsExecutionTool", "false"),
            f("canBeInstantiatedOnlyOncePerProcess", "false"),
            f("canGetAndSetFMUState", "true"),
            f("canSerializeFMUState", "true"),
            f("providesDirectionalDerivatives", partials_flag::<M>()),
            f("providesAdjointDerivatives", partials_flag::<M>()),
            f("providesPerElementDependencies", "false"),
            f("needsCompletedIntegratorStep", if me.needs_completed_integrator_step { "true" } else { "false" }),
            f("providesEvaluateDiscreteStates", "false"),
        ],
        root: vec![],
    }
}

fn typed_variables(w: &mut XmlWriter, vars: &[Variable], me: Option<&MeInfo>) {
    for v in vars {
        let mut e = BytesStart::new(Ty::element(v));
        variable_attributes(&mut e, v);
        type_attributes(&mut e, v);
        // A derivative names its state (Model Exchange).
        if let Some(x) = me.and_then(|m| m.state_of(v.vr)) {
            e.push_attribute(("derivative", x.to_string().as_str()));
        }
        // A String's start value is a child element in FMI 3.0.
        if let Some(Start::String(x)) = v.start {
            ev(w, Event::Start(e));
            ev(w, Event::Empty(BytesStart::new("Start").with_attributes([("value", x)])));
            ev(w, Event::End(BytesEnd::new("String")));
            continue;
        }
        ev(w, Event::Empty(e));
    }
}

/// ModelStructure: every output, then the initial unknowns (outputs with initial approx or
/// calculated, and calculated parameters), in value-reference order.
fn model_structure<M: Model>(w: &mut XmlWriter, me: Option<&MeInfo>) {
    let mut table: Vec<&Variable> = M::variables().iter().collect();
    table.sort_by_key(|v| v.vr);
    let derivative = |v: &Variable| me.is_some_and(|m| m.state_of(v.vr).is_some());
    let initial = |v: &Variable| v.is_initial_unknown() || me.is_some_and(|m| m.is_state_or_derivative(v.vr));
    // The schema's order: Output, ContinuousStateDerivative, (ClockedState,) InitialUnknown,
    // EventIndicator.
    for (element, kind) in
        [("Output", 0), ("ContinuousStateDerivative", 1), ("InitialUnknown", 2), ("EventIndicator", 3)]
    {
        let outputs = kind == 0;
        for v in table.iter().filter(|v| match kind {
            0 => v.is_output(),
            1 => derivative(v),
            2 => initial(v),
            _ => me.is_some_and(|m| m.event_indicators.contains(&v.vr)),
        }) {
            let mut u = BytesStart::new(element);
            u.push_attribute(("valueReference", v.vr.to_string().as_str()));
            // A derivative's declared dependencies (none listed: every known).
            if kind == 1 {
                if let Some(deps) = me.and_then(|m| m.derivative_knowns(v.vr)) {
                    u.push_attribute(("dependencies", dependency_text(deps, None, |vr| vr as usize).0.as_str()));
                }
                ev(w, Event::Empty(u));
                continue;
            }
            // Event indicators and the states among the initial unknowns: none listed.
            if kind == 3 || (kind == 2 && !v.is_initial_unknown()) {
                ev(w, Event::Empty(u));
                continue;
            }
            if let (Some(deps), kinds) = me_output_dependencies(v, outputs, me) {
                let (vrs, kinds) = dependency_text(deps, kinds, |vr| vr as usize);
                u.push_attribute(("dependencies", vrs.as_str()));
                if let Some(k) = kinds {
                    u.push_attribute(("dependenciesKind", k.as_str()));
                }
            }
            ev(w, Event::Empty(u));
        }
    }
}

/// documentation/index.html of the FMI 3.0 FMU: the core's page with the instantiation token and
/// the FMI 3.0 type names (the independent variable `time` is the standard's, not listed).
pub fn documentation_html<M: Model>(extra_html: &str) -> String {
    let id = format!("instantiationToken <code>{}</code>", instantiation_token::<M>());
    documentation_html_for::<M>(extra_html, "FMI 3.0", &id, |v| Ty::element(v).to_string())
}

/// Checks the model's terminals: names unique, a known matching rule, members that are inputs,
/// outputs or parameters of the table (the standard's rule for signals), each once.
pub fn check_terminals<M: Model>() -> Result<(), String> {
    let terminals = M::terminals();
    for (k, t) in terminals.iter().enumerate() {
        if terminals[..k].iter().any(|u| u.name == t.name) {
            return Err(format!("terminal {} is declared twice", t.name));
        }
        if !matches!(t.matching_rule, "plug" | "bus" | "sequence") || t.members.is_empty() {
            return Err(format!(
                "terminal {}: matching rule {:?}, {} members",
                t.name,
                t.matching_rule,
                t.members.len()
            ));
        }
        for (j, m) in t.members.iter().enumerate() {
            let Some(v) = M::variables().iter().find(|v| v.name == *m) else {
                return Err(format!("terminal {}: no variable {m}", t.name));
            };
            let signal = matches!(
                v.causality,
                Causality::Input | Causality::Output | Causality::Parameter | Causality::CalculatedParameter
            );
            if !signal || t.members[..j].contains(m) {
                return Err(format!("terminal {}: {m} is listed twice or is no input, output or parameter", t.name));
            }
        }
    }
    Ok(())
}

/// terminalsAndIcons/terminalsAndIcons.xml (FMI 3.0 section 2.4.9): the icon's place and the
/// model's terminals, each member a signal named as its variable.
pub fn terminals_and_icons<M: Model>() -> String {
    check_terminals::<M>().expect("a terminal breaks an FMI 3.0 rule");
    let mut w = fmi_core::xml::Writer::new_with_indent(Vec::new(), b' ', 2);
    ev(&mut w, Event::Decl(fmi_core::xml::BytesDecl::new("1.0", Some("UTF-8"), None)));
    ev(&mut w, Event::Start(BytesStart::new("fmiTerminalsAndIcons").with_attributes([("fmiVersion", "3.0")])));
    // The default coordinate system; the icon (icon.png beside this file) fills it.
    ev(&mut w, Event::Start(BytesStart::new("GraphicalRepresentation")));
    let corners = [("x1", "-100"), ("y1", "-100"), ("x2", "100"), ("y2", "100")];
    let mut cs = BytesStart::new("CoordinateSystem").with_attributes(corners);
    cs.push_attribute(("suggestedScalingFactorTo_mm", "0.1"));
    ev(&mut w, Event::Empty(cs));
    ev(&mut w, Event::Empty(BytesStart::new("Icon").with_attributes(corners)));
    ev(&mut w, Event::End(BytesEnd::new("GraphicalRepresentation")));
    ev(&mut w, Event::Start(BytesStart::new("Terminals")));
    for t in M::terminals() {
        terminal(&mut w, t);
    }
    ev(&mut w, Event::End(BytesEnd::new("Terminals")));
    ev(&mut w, Event::End(BytesEnd::new("fmiTerminalsAndIcons")));
    let mut s = String::from_utf8(w.into_inner()).expect("UTF-8");
    s.push('\n');
    s
}

fn terminal(w: &mut XmlWriter, t: &Terminal) {
    let attrs =
        [("name", t.name), ("matchingRule", t.matching_rule), ("terminalKind", t.kind), ("description", t.description)];
    ev(w, Event::Start(BytesStart::new("Terminal").with_attributes(attrs)));
    for m in t.members {
        let member = [("variableKind", "signal"), ("memberName", *m), ("variableName", *m)];
        ev(w, Event::Empty(BytesStart::new("TerminalMemberVariable").with_attributes(member)));
    }
    ev(w, Event::End(BytesEnd::new("Terminal")));
}

/// Writes `<dir>/fmi3/<modelIdentifier>/modelDescription.xml`, `documentation/index.html` and,
/// for a model with terminals, `terminalsAndIcons/terminalsAndIcons.xml`, which `cargo xtask
/// fmu` zips with the binary into the FMI 3.0 FMU.
pub fn write_stage<M: Model>(dir: &std::path::Path, extra_html: &str) -> std::io::Result<()> {
    let d = dir.join("fmi3").join(M::info().model_identifier);
    fmi_core::xml::write_stage_files(&d, &model_description::<M>(), &documentation_html::<M>(extra_html))?;
    if M::terminals().is_empty() {
        return Ok(());
    }
    std::fs::create_dir_all(d.join("terminalsAndIcons"))?;
    std::fs::write(d.join("terminalsAndIcons/terminalsAndIcons.xml"), terminals_and_icons::<M>())
}
