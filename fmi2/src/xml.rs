//! The FMI 2.0 modelDescription.xml: ScalarVariable elements (with an index comment each) and
//! ModelStructure Outputs / InitialUnknowns naming 1-based indices, in the core's skeleton
//! (fmi_core::xml), which writes everything the two standards share.

pub use fmi_core::xml::{
    causality, check_table, documentation_html_for, g, initial, log_categories, type_attributes, unit_definitions,
    variability,
};
use fmi_core::xml::{checked_model_exchange, partials_flag, with_partials, ModelExchangeHeader};
use fmi_core::xml::{
    dependency_text, ev, me_output_dependencies, model_description_skeleton, variable_attributes, BytesEnd, BytesStart,
    BytesText, Event, Header, XmlWriter,
};
use fmi_core::{MeInfo, Model, Start, Variable};

/// The CoSimulation capability flags of every FMU of this runtime.
const CO_SIMULATION: [(&str, &str); 10] = [
    ("needsExecutionTool", "false"),
    ("canHandleVariableCommunicationStepSize", "true"),
    ("canInterpolateInputs", "false"),
    ("maxOutputDerivativeOrder", "0"),
    ("canRunAsynchronuously", "false"),
    ("canBeInstantiatedOnlyOncePerProcess", "false"),
    ("canNotUseMemoryManagementFunctions", "true"),
    ("canGetAndSetFMUstate", "true"),
    ("canSerializeFMUstate", "true"),
    ("providesDirectionalDerivative", "false"),
];

/// The modelDescription.xml text of model `M`.
pub fn model_description<M: Model>() -> String {
    check_table::<M>().expect("the variable table breaks an FMI 2.0 rule");
    let vars = M::variables();
    let guid = crate::guid_of::<M>();
    let me = checked_model_exchange::<M>();
    let co_simulation = with_partials::<M, 10>(CO_SIMULATION, &["providesDirectionalDerivative"]);
    let header = Header {
        fmi_version: "2.0",
        identity: ("guid", &guid),
        generation_tool: "quadftc fmi2-cs",
        co_simulation: &co_simulation,
        model_exchange: me.map(model_exchange_header::<M>),
    };
    model_description_skeleton::<M>(&header, vars, |w| scalar_variables(w, vars, me), |w| model_structure(w, vars, me))
}

/// The ModelExchange capability flags and the root's numberOfEventIndicators.
fn model_exchange_header<M: Model>(me: &MeInfo) -> ModelExchangeHeader<'static> {
    let f = |k: &'static str, v: &str| (k, v.to_string());
    ModelExchangeHeader {
        flags: vec![
            f("needsExecutionTool", "false"),
            f("completedIntegratorStepNotNeeded", if me.needs_completed_integrator_step { "false" } else { "true" }),
            f("canBeInstantiatedOnlyOncePerProcess", "false"),
            f("canNotUseMemoryManagementFunctions", "true"),
            f("canGetAndSetFMUstate", "true"),
            f("canSerializeFMUstate", "true"),
            f("providesDirectionalDerivative", partials_flag::<M>()),
        ],
        root: vec![("numberOfEventIndicators", me.n_event_indicators().to_string())],
    }
}

fn scalar_variables(w: &mut XmlWriter, vars: &[Variable], me: Option<&MeInfo>) {
    let index = |vr: u32| vars.iter().position(|v| v.vr == vr).expect("checked") + 1;
    for (i, v) in vars.iter().enumerate() {
        ev(w, Event::Comment(BytesText::from_escaped(format!(" index {} ", i + 1))));
        let mut sv = BytesStart::new("ScalarVariable");
        variable_attributes(&mut sv, v);
        ev(w, Event::Start(sv));
        let mut t = BytesStart::new(type_name(v));
        type_attributes(&mut t, v);
        // A derivative names its state (Model Exchange).
        if let Some(x) = me.and_then(|m| m.state_of(v.vr)) {
            t.push_attribute(("derivative", index(x).to_string().as_str()));
        }
        if let Some(Start::String(x)) = v.start {
            t.push_attribute(("start", x));
        }
        ev(w, Event::Empty(t));
        ev(w, Event::End(BytesEnd::new("ScalarVariable")));
    }
}

/// The FMI 2.0 type element of `v`: Enumeration for an enumeration (read and written as an
/// Integer), else its base type's.
pub fn type_name(v: &Variable) -> &'static str {
    if v.enumeration.is_some() {
        "Enumeration"
    } else {
        v.ty.name()
    }
}

/// ModelStructure: every output, the Derivatives (Model Exchange), then the InitialUnknowns
/// (outputs with initial approx or calculated, calculated parameters, and with Model Exchange
/// the states and derivatives), in index order.
fn model_structure(w: &mut XmlWriter, vars: &[Variable], me: Option<&MeInfo>) {
    let index = |vr: u32| vars.iter().position(|v| v.vr == vr).expect("checked by check_table") + 1;
    let derivative = |v: &Variable| me.is_some_and(|m| m.state_of(v.vr).is_some());
    let initial = |v: &Variable| v.is_initial_unknown() || me.is_some_and(|m| m.is_state_or_derivative(v.vr));
    for (list, kind) in [("Outputs", 0), ("Derivatives", 1), ("InitialUnknowns", 2)] {
        let members: Vec<(usize, &Variable)> = vars
            .iter()
            .enumerate()
            .filter(|(_, v)| match kind {
                0 => v.is_output(),
                1 => derivative(v),
                _ => initial(v),
            })
            .collect();
        if members.is_empty() {
            continue;
        }
        let outputs = kind == 0;
        ev(w, Event::Start(BytesStart::new(list)));
        for (i, v) in members {
            let mut u = BytesStart::new("Unknown");
            u.push_attribute(("index", (i + 1).to_string().as_str()));
            // A derivative's declared dependencies (none listed: every known).
            if kind == 1 {
                if let Some(deps) = me.and_then(|m| m.derivative_knowns(v.vr)) {
                    u.push_attribute(("dependencies", dependency_text(deps, None, index).0.as_str()));
                }
                ev(w, Event::Empty(u));
                continue;
            }
            // The states among the initial unknowns: none listed.
            if kind == 2 && !v.is_initial_unknown() {
                ev(w, Event::Empty(u));
                continue;
            }
            if let (Some(deps), kinds) = me_output_dependencies(v, outputs, me) {
                let (idx, kinds) = dependency_text(deps, kinds, index);
                u.push_attribute(("dependencies", idx.as_str()));
                if let Some(k) = kinds {
                    u.push_attribute(("dependenciesKind", k.as_str()));
                }
            }
            ev(w, Event::Empty(u));
        }
        ev(w, Event::End(BytesEnd::new(list)));
    }
}

/// documentation/index.html: the model's description and a table of every variable.
pub fn documentation_html<M: Model>(extra_html: &str) -> String {
    let id = format!("GUID <code>{}</code>", crate::guid_of::<M>());
    documentation_html_for::<M>(extra_html, "FMI 2.0", &id, |v| type_name(v).to_string())
}

/// Writes `<dir>/<modelIdentifier>/modelDescription.xml` and `documentation/index.html`, the
/// files `cargo xtask fmu` zips next to the binary.
pub fn write_stage<M: Model>(dir: &std::path::Path, extra_html: &str) -> std::io::Result<()> {
    let d = dir.join(M::info().model_identifier);
    fmi_core::xml::write_stage_files(&d, &model_description::<M>(), &documentation_html::<M>(extra_html))
}
