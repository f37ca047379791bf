//! The closed loop as one SSP 1.0 system (SystemStructure.ssd + parameter sets) and an
//! OspSystemStructure.xml for libcosim (`quadsim ssp <stage-dir> <osp-xml>`). The connectors
//! come from the two FMUs' model descriptions, the parameter sets from the catalogue entries
//! tagged "ssp" (ssp_NAME gives resources/NAME.ssv; the first one is also the .ssd's binding).
use std::path::Path;

use quick_xml::events::{BytesDecl, BytesEnd, BytesStart, BytesText, Event};
use quick_xml::Writer;

use crate::catalog::{Catalog, Reference, Spec};
use crate::{Kind, Result, Value, Var, VarCausality};

type W = Writer<Vec<u8>>;

fn ev(w: &mut W, e: Event) {
    w.write_event(e).expect("writing to a Vec cannot fail");
}
fn start(w: &mut W, name: &str, attrs: &[(&str, &str)]) {
    ev(w, Event::Start(BytesStart::new(name).with_attributes(attrs.iter().copied())));
}
fn empty(w: &mut W, name: &str, attrs: &[(&str, &str)]) {
    ev(w, Event::Empty(BytesStart::new(name).with_attributes(attrs.iter().copied())));
}
fn end(w: &mut W, name: &str) {
    ev(w, Event::End(BytesEnd::new(name)));
}
fn text(w: &mut W, name: &str, t: &str) {
    start(w, name, &[]);
    ev(w, Event::Text(BytesText::new(t)));
    end(w, name);
}
fn finish(w: W) -> String {
    String::from_utf8(w.into_inner()).expect("UTF-8") + "\n"
}
fn writer() -> W {
    let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
    ev(&mut w, Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)));
    w
}

const NS: [(&str, &str); 5] = [
    ("xmlns:ssd", "http://ssp-standard.org/SSP1/SystemStructureDescription"),
    ("xmlns:ssc", "http://ssp-standard.org/SSP1/SystemStructureCommon"),
    ("xmlns:ssv", "http://ssp-standard.org/SSP1/SystemStructureParameterValues"),
    ("xmlns:osp", "https://opensimulationplatform.com/xsd/OspSystemStructure"),
    ("xmlns:oms", "https://raw.githubusercontent.com/OpenModelica/OMSimulator/master/schema/oms.xsd"),
];

const STEP: &str = "0.001";

/// The two FMUs' variables.
pub struct System {
    ctrl: Vec<Var>,
    plant: Vec<Var>,
}

/// (from component, variable, to component): plant outputs to the controller inputs of the same
/// name, then the rotor commands back.
type Conn = (&'static str, String, &'static str);

/// One parameter: (component, variable, value as the variable's type).
type P = (&'static str, String, Value);

impl System {
    pub fn load(fmu_dir: &Path) -> Result<System> {
        Ok(System {
            ctrl: crate::fmu_variables(&fmu_dir.join("quadftc.fmu"))?,
            plant: crate::fmu_variables(&fmu_dir.join("quadplant.fmu"))?,
        })
    }

    pub fn connections(&self) -> Vec<Conn> {
        let mut c = vec![];
        for v in self.plant.iter().filter(|v| v.causality == VarCausality::Output && v.kind == Kind::Real) {
            if self.ctrl.iter().any(|u| u.name == v.name && u.causality == VarCausality::Input) {
                c.push(("quadplant", v.name.clone(), "quadftc"));
            }
        }
        for v in self.ctrl.iter().filter(|v| v.causality == VarCausality::Output && v.name.starts_with("F_cmd_")) {
            c.push(("quadftc", v.name.clone(), "quadplant"));
        }
        c
    }

    fn typed(&self, comp: &'static str, name: &str, v: Value) -> Result<P> {
        let vars = if comp == "quadftc" { &self.ctrl } else { &self.plant };
        let var = vars.iter().find(|u| u.name == name).ok_or_else(|| format!("{comp} has no variable {name}"))?;
        let v = match var.kind {
            Kind::Real => Value::Real(v.as_f64()),
            Kind::Integer => Value::Integer(v.as_f64() as i32),
            Kind::Boolean => Value::Boolean(v.as_f64() != 0.0),
        };
        Ok((comp, name.to_string(), v))
    }

    /// An SSP parameter set: the entry's parameters and its constant references as start values.
    pub fn parameters(&self, s: &Spec) -> Result<Vec<P>> {
        if !matches!(s.reference, Reference::Hover { takeoff, .. } if takeoff == 0.0) || s.has_raw_refs() {
            return Err(format!("{}: an SSP parameter set needs a constant reference", s.name));
        }
        if s.faults.iter().any(|f| f.via != crate::catalog::Via::Schedule) {
            return Err(format!("{}: an SSP parameter set needs scheduled faults", s.name));
        }
        let mut p = vec![];
        for (side, name, v) in s.params() {
            let comp = if side == crate::Side::Controller { "quadftc" } else { "quadplant" };
            p.push(self.typed(comp, name, v)?);
        }
        for (name, x) in crate::catalog::REF_NAMES.iter().zip(s.reference.at(0.0)) {
            if x != 0.0 {
                p.push(self.typed("quadftc", name, Value::Real(x))?);
            }
        }
        Ok(p)
    }
}

fn value(w: &mut W, v: Value, prefix: &str) {
    let (tag, t) = match v {
        Value::Real(x) => ("Real", format!("{x:?}")),
        Value::Integer(i) => ("Integer", i.to_string()),
        Value::Boolean(b) => ("Boolean", b.to_string()),
    };
    empty(w, &format!("{prefix}{tag}"), &[("value", &t)]);
}

fn ssv(name: &str, params: &[P], prefix: bool, w: &mut W) {
    let mut attrs: Vec<(&str, &str)> = vec![("version", "1.0"), ("name", name)];
    if prefix {
        attrs.extend([NS[2], NS[1]]);
    }
    start(w, "ssv:ParameterSet", &attrs);
    start(w, "ssv:Parameters", &[]);
    for (comp, var, v) in params {
        let n = if prefix { format!("{comp}.{var}") } else { var.clone() };
        start(w, "ssv:Parameter", &[("name", &n)]);
        value(w, *v, "ssv:");
        end(w, "ssv:Parameter");
    }
    end(w, "ssv:Parameters");
    end(w, "ssv:ParameterSet");
}

fn ssd(conns: &[Conn], default: (&str, &[P]), stop: f64) -> String {
    let mut w = writer();
    let mut root: Vec<(&str, &str)> = vec![("version", "1.0"), ("name", "quad_system")];
    root.extend(NS);
    start(&mut w, "ssd:SystemStructureDescription", &root);
    let desc = format!("quadftc flying quadplant; the default parameters are the catalogue's ssp_{}", default.0);
    start(&mut w, "ssd:System", &[("name", "quad"), ("description", &desc)]);
    start(&mut w, "ssd:Elements", &[]);
    for comp in ["quadftc", "quadplant"] {
        component(&mut w, comp, conns, default);
    }
    end(&mut w, "ssd:Elements");
    start(&mut w, "ssd:Connections", &[]);
    for (from, var, to) in conns {
        empty(
            &mut w,
            "ssd:Connection",
            &[("startElement", from), ("startConnector", var), ("endElement", to), ("endConnector", var)],
        );
    }
    end(&mut w, "ssd:Connections");
    oms_master(&mut w);
    end(&mut w, "ssd:System");
    start(&mut w, "ssd:DefaultExperiment", &[("startTime", "0"), ("stopTime", &format!("{stop:?}"))]);
    start(&mut w, "ssd:Annotations", &[]);
    start(&mut w, "ssc:Annotation", &[("type", "com.opensimulationplatform")]);
    start(&mut w, "osp:Algorithm", &[]);
    empty(&mut w, "osp:FixedStepAlgorithm", &[("baseStepSize", STEP)]);
    end(&mut w, "osp:Algorithm");
    end(&mut w, "ssc:Annotation");
    end(&mut w, "ssd:Annotations");
    end(&mut w, "ssd:DefaultExperiment");
    end(&mut w, "ssd:SystemStructureDescription");
    finish(w)
}

/// One FMU of the system: its connected variables as connectors and its default parameters.
fn component(w: &mut W, comp: &str, conns: &[Conn], default: (&str, &[P])) {
    let source = format!("resources/{comp}.fmu");
    start(w, "ssd:Component", &[("name", comp), ("source", &source), ("type", "application/x-fmu-sharedlibrary")]);
    start(w, "ssd:Connectors", &[]);
    // Only connected variables are connectors: fmpy's SSP runner sets every input connector
    // on every step (to 0 when unconnected).
    for (from, var, to) in conns {
        let kind = if *from == comp {
            "output"
        } else if *to == comp {
            "input"
        } else {
            continue;
        };
        start(w, "ssd:Connector", &[("name", var), ("kind", kind)]);
        empty(w, "ssc:Real", &[]);
        end(w, "ssd:Connector");
    }
    end(w, "ssd:Connectors");
    start(w, "ssd:ParameterBindings", &[]);
    start(w, "ssd:ParameterBinding", &[]);
    start(w, "ssd:ParameterValues", &[]);
    let own: Vec<P> = default.1.iter().filter(|(c, _, _)| *c == comp).cloned().collect();
    ssv(default.0, &own, false, w);
    end(w, "ssd:ParameterValues");
    end(w, "ssd:ParameterBinding");
    end(w, "ssd:ParameterBindings");
    end(w, "ssd:Component");
}

/// The system's OMSimulator annotation: its fixed-step master.
fn oms_master(w: &mut W) {
    // OMSimulator reads the system type and its master algorithm from here; without it
    // it stops with "[NewSystem] internal error".
    start(w, "ssd:Annotations", &[]);
    start(w, "ssc:Annotation", &[("type", "org.openmodelica")]);
    start(w, "oms:Annotations", &[]);
    start(w, "oms:SimulationInformation", &[]);
    empty(
        w,
        "oms:FixedStepMaster",
        &[
            ("description", "oms-ma"),
            ("stepSize", STEP),
            ("absoluteTolerance", "0.0001"),
            ("relativeTolerance", "0.0001"),
        ],
    );
    end(w, "oms:SimulationInformation");
    end(w, "oms:Annotations");
    end(w, "ssc:Annotation");
    end(w, "ssd:Annotations");
}

/// OspSystemStructure.xml for libcosim: the same system, sources beside the file.
/// libcosim ignores enumeration variables (its issue 246: it reads FMUs as if they had none) and
/// refuses an initial value for one, so those of `default` are left out: they keep their start
/// values, the physical setting's (ftc_mode = physical, model = rigid_body), as the libcosim
/// flights of tests/test_ssp.py check.
fn osp(conns: &[Conn], default: &[P], enumeration: impl Fn(&str, &str) -> bool) -> String {
    let mut w = writer();
    start(
        &mut w,
        "OspSystemStructure",
        &[("xmlns", "http://opensimulationplatform.com/MSMI/OSPSystemStructure"), ("version", "0.1")],
    );
    text(&mut w, "StartTime", "0.0");
    text(&mut w, "BaseStepSize", STEP);
    text(&mut w, "Algorithm", "fixedStep");
    start(&mut w, "Simulators", &[]);
    for comp in ["quadftc", "quadplant"] {
        start(&mut w, "Simulator", &[("name", comp), ("source", &format!("{comp}.fmu")), ("stepSize", STEP)]);
        start(&mut w, "InitialValues", &[]);
        for (_, var, v) in default.iter().filter(|(c, var, _)| *c == comp && !enumeration(c, var)) {
            start(&mut w, "InitialValue", &[("variable", var)]);
            value(&mut w, *v, "");
            end(&mut w, "InitialValue");
        }
        end(&mut w, "InitialValues");
        end(&mut w, "Simulator");
    }
    end(&mut w, "Simulators");
    start(&mut w, "Connections", &[]);
    for (from, var, to) in conns {
        start(&mut w, "VariableConnection", &[]);
        empty(&mut w, "Variable", &[("simulator", from), ("name", var)]);
        empty(&mut w, "Variable", &[("simulator", to), ("name", var)]);
        end(&mut w, "VariableConnection");
    }
    end(&mut w, "Connections");
    end(&mut w, "OspSystemStructure");
    finish(w)
}

/// Writes <dir>/SystemStructure.ssd, <dir>/resources/*.ssv and `osp_path`.
pub fn write(cat: &Catalog, fmu_dir: &Path, dir: &Path, osp_path: &Path) -> Result<()> {
    let sys = System::load(fmu_dir)?;
    let conns = sys.connections();
    let mut sets = vec![];
    for s in cat.specs()?.into_iter().filter(|s| s.has_tag("ssp")) {
        let name = s.name.strip_prefix("ssp_").ok_or_else(|| format!("{}: an ssp entry is named ssp_NAME", s.name))?;
        sets.push((name.to_string(), sys.parameters(&s)?, s.stop));
    }
    let (name, default, stop) = sets.first().ok_or("the catalogue has no entry tagged ssp")?;
    let io = |e: std::io::Error| format!("{}: {e}", dir.display());
    std::fs::create_dir_all(dir.join("resources")).map_err(io)?;
    std::fs::write(dir.join("SystemStructure.ssd"), ssd(&conns, (name, default), *stop)).map_err(io)?;
    for (name, params, _) in &sets {
        let mut w = writer();
        ssv(name, params, true, &mut w);
        std::fs::write(dir.join("resources").join(format!("{name}.ssv")), finish(w)).map_err(io)?;
    }
    let enumeration = |comp: &str, var: &str| {
        let vars = if comp == "quadftc" { &sys.ctrl } else { &sys.plant };
        vars.iter().any(|v| v.name == var && v.enumeration)
    };
    std::fs::write(osp_path, osp(&conns, default, enumeration)).map_err(|e| format!("{}: {e}", osp_path.display()))
}
