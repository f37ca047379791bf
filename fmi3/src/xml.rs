//! The FMI 3.0 modelDescription.xml, written from the same variable table as FMI 2.0's.
//!
//! Element order follows fmi3ModelDescription.xsd: CoSimulation, UnitDefinitions, LogCategories,
//! DefaultExperiment, ModelVariables, ModelStructure. Units, log categories and the attribute
//! texts are fmi2-cs's (the elements are the same in both standards). Differences from FMI 2.0:
//! `instantiationToken` for `guid`; one element per variable named by its type (Float64, Int32,
//! Boolean, String with a `<Start value=..>` child); the independent variable `time`, which
//! FMI 3.0 requires; ModelStructure `Output` / `InitialUnknown` elements that name value
//! references, and dependencies as value references. Deterministic output (no date).

use quick_xml::events::{BytesDecl, BytesEnd, BytesStart, Event};
use quick_xml::Writer;

use fmi2_cs::model::{DependencyKind, Model, Start, Variable};
use fmi2_cs::xml::{causality, g, initial, log_categories, type_attributes, unit_definitions, variability};

use crate::instance::{instantiation_token, variables_with_time, Ty};

/// The value references `deps`, ascending, and their kinds in the same order.
fn dependency_list(deps: &[u32], kinds: Option<&[DependencyKind]>) -> (String, Option<String>) {
    let mut pairs: Vec<(u32, Option<DependencyKind>)> =
        deps.iter().enumerate().map(|(k, vr)| (*vr, kinds.map(|ks| ks[k]))).collect();
    pairs.sort_by_key(|p| p.0);
    let vrs = pairs.iter().map(|p| p.0.to_string()).collect::<Vec<_>>().join(" ");
    let kinds = kinds.map(|_| pairs.iter().map(|p| p.1.expect("same length").name()).collect::<Vec<_>>().join(" "));
    (vrs, kinds)
}

/// The modelDescription.xml text (FMI 3.0) of model `M`.
pub fn model_description<M: Model>() -> String {
    // The table rules are those of FMI 2.0 (units, starts, causality/variability, dependencies).
    fmi2_cs::xml::check_table::<M>().expect("the variable table breaks an FMI rule");
    let info = M::info();
    let vars = variables_with_time::<M>();
    assert!(
        M::variables().iter().all(|v| v.name != "time" && v.causality != fmi2_cs::Causality::Independent),
        "the FMI 3.0 writer adds the independent variable `time` itself"
    );
    let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
    let ev = |w: &mut Writer<Vec<u8>>, e: Event| w.write_event(e).expect("writing to a Vec cannot fail");

    ev(&mut w, Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)));
    let token = instantiation_token::<M>();
    let root = BytesStart::new("fmiModelDescription").with_attributes([
        ("fmiVersion", "3.0"),
        ("modelName", info.model_name),
        ("instantiationToken", token.as_str()),
        ("description", info.description),
        ("author", info.author),
        ("version", info.version),
        ("generationTool", "quadftc fmi3-cs"),
        ("variableNamingConvention", "flat"),
    ]);
    ev(&mut w, Event::Start(root));

    ev(
        &mut w,
        Event::Empty(BytesStart::new("CoSimulation").with_attributes([
            ("modelIdentifier", info.model_identifier),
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
        ])),
    );

    unit_definitions(&mut w, &vars);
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
    for v in &vars {
        let mut e = BytesStart::new(Ty::of(&v.ty).name());
        e.push_attribute(("name", v.name));
        e.push_attribute(("valueReference", v.vr.to_string().as_str()));
        e.push_attribute(("description", v.description));
        e.push_attribute(("causality", causality(v.causality)));
        e.push_attribute(("variability", variability(v.variability)));
        if let Some(init) = v.initial {
            e.push_attribute(("initial", initial(init)));
        }
        type_attributes(&mut e, v);
        // A String's start value is a child element in FMI 3.0.
        if let Some(Start::String(x)) = v.start {
            ev(&mut w, Event::Start(e));
            ev(&mut w, Event::Empty(BytesStart::new("Start").with_attributes([("value", x)])));
            ev(&mut w, Event::End(BytesEnd::new("String")));
            continue;
        }
        ev(&mut w, Event::Empty(e));
    }
    ev(&mut w, Event::End(BytesEnd::new("ModelVariables")));

    // ModelStructure: every output, then the initial unknowns (outputs with initial approx or
    // calculated, and calculated parameters), in value-reference order.
    ev(&mut w, Event::Start(BytesStart::new("ModelStructure")));
    let mut table: Vec<&Variable> = M::variables().iter().collect();
    table.sort_by_key(|v| v.vr);
    for (element, outputs) in [("Output", true), ("InitialUnknown", false)] {
        for v in table.iter().filter(|v| if outputs { v.is_output() } else { v.is_initial_unknown() }) {
            let mut u = BytesStart::new(element);
            u.push_attribute(("valueReference", v.vr.to_string().as_str()));
            let (deps, kinds) = if outputs {
                // Not declared: outputs change only in fmi3DoStep, never straight from an input.
                (Some(v.dependencies.unwrap_or(&[])), v.dependencies_kind)
            } else {
                (v.initial_dependencies, v.initial_dependencies_kind)
            };
            if let Some(deps) = deps {
                let (vrs, kinds) = dependency_list(deps, kinds);
                u.push_attribute(("dependencies", vrs.as_str()));
                if let Some(k) = kinds {
                    u.push_attribute(("dependenciesKind", k.as_str()));
                }
            }
            ev(&mut w, Event::Empty(u));
        }
    }
    ev(&mut w, Event::End(BytesEnd::new("ModelStructure")));
    ev(&mut w, Event::End(BytesEnd::new("fmiModelDescription")));
    let mut s = String::from_utf8(w.into_inner()).expect("UTF-8");
    s.push('\n');
    s
}

/// documentation/index.html of the FMI 3.0 FMU: fmi2-cs's page with the instantiation token and
/// the FMI 3.0 type names (the independent variable `time` is the standard's, not listed).
pub fn documentation_html<M: Model>(extra_html: &str) -> String {
    let id = format!("instantiationToken <code>{}</code>", instantiation_token::<M>());
    fmi2_cs::xml::documentation_html_for::<M>(extra_html, "FMI 3.0", &id, |v| Ty::of(&v.ty).name().to_string())
}

/// Writes `<dir>/fmi3/<modelIdentifier>/modelDescription.xml` and `documentation/index.html`,
/// which `cargo xtask fmu` zips with the binary into the FMI 3.0 FMU.
pub fn write_stage<M: Model>(dir: &std::path::Path, extra_html: &str) -> std::io::Result<()> {
    let d = dir.join("fmi3").join(M::info().model_identifier);
    std::fs::create_dir_all(d.join("documentation"))?;
    std::fs::write(d.join("modelDescription.xml"), model_description::<M>())?;
    std::fs::write(d.join("documentation/index.html"), documentation_html::<M>(extra_html))
}
