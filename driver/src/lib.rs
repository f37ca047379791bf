//! The native co-simulation driver: loads .fmu files through their C ABI with rust-fmi's
//! importer, connects every output to the input of the same name on the other FMU, steps both
//! at a fixed communication step and records every output.
//!
//! Stepping order (the same as the Python harness, so both give the same numbers): at each
//! communication point t, (1) the scripted inputs for t are set, (2) each FMU's connected
//! inputs are set from the other's outputs at t, (3) both FMUs step from t to t + h (Jacobi).

pub mod experiments;

use std::collections::HashMap;
use std::io::Write;
use std::path::Path;
use std::sync::Mutex;

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, Instance};
use fmi::CS;
use fmi::schema::fmi2::{Causality, ScalarVariableElement};
use fmi::traits::FmiImport;

pub type Result<T> = std::result::Result<T, String>;

static LOG: Mutex<Vec<String>> = Mutex::new(Vec::new());

struct Capture;
impl log::Log for Capture {
    fn enabled(&self, _: &log::Metadata) -> bool {
        true
    }
    fn log(&self, r: &log::Record) {
        if r.module_path() == Some("logger") {
            let mut l = LOG.lock().unwrap_or_else(|e| e.into_inner());
            if l.len() > 1000 {
                l.drain(..500);
            }
            l.push(format!("[{}] {}", r.target(), r.args()));
        }
    }
    fn flush(&self) {}
}
static CAPTURE: Capture = Capture;

/// The FMUs' log lines seen so far (this process), oldest first; clears the buffer.
pub fn take_log() -> Vec<String> {
    std::mem::take(&mut *LOG.lock().unwrap_or_else(|e| e.into_inner()))
}

fn err_with_log(what: String) -> String {
    let lines = take_log();
    if lines.is_empty() {
        what
    } else {
        format!("{what}\nFMU log:\n  {}", lines.join("\n  "))
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Kind {
    Real,
    Integer,
    Boolean,
}

#[derive(Clone, Debug)]
pub struct Var {
    pub name: String,
    pub vr: u32,
    pub kind: Kind,
    pub causality: Causality,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Value {
    Real(f64),
    Integer(i32),
    Boolean(bool),
}

impl Value {
    pub fn as_f64(self) -> f64 {
        match self {
            Value::Real(x) => x,
            Value::Integer(i) => i as f64,
            Value::Boolean(b) => b as i32 as f64,
        }
    }
}

/// One co-simulation slave.
pub struct Slave {
    pub name: String,
    pub vars: Vec<Var>,
    by_name: HashMap<String, usize>,
    inst: Instance<CS>,
    _import: Fmi2Import,
}

impl Slave {
    pub fn load(path: &Path, instance_name: &str) -> Result<Self> {
        let _ = log::set_logger(&CAPTURE).map(|_| log::set_max_level(log::LevelFilter::Trace));
        let import: Fmi2Import = fmi::import::from_path(path).map_err(|e| format!("{}: {e}", path.display()))?;
        let mut vars = Vec::new();
        for v in import.model_description().get_model_variables() {
            let kind = match v.elem {
                ScalarVariableElement::Real(_) => Kind::Real,
                ScalarVariableElement::Integer(_) => Kind::Integer,
                ScalarVariableElement::Boolean(_) => Kind::Boolean,
                _ => continue,
            };
            vars.push(Var { name: v.name.clone(), vr: v.value_reference, kind, causality: v.causality.clone() });
        }
        let by_name = vars.iter().enumerate().map(|(i, v)| (v.name.clone(), i)).collect();
        let inst = import.instantiate_cs(instance_name, false, true).map_err(|e| err_with_log(format!("{}: fmi2Instantiate failed: {e}", path.display())))?;
        Ok(Slave { name: instance_name.to_string(), vars, by_name, inst, _import: import })
    }

    pub fn var(&self, name: &str) -> Result<&Var> {
        self.by_name.get(name).map(|&i| &self.vars[i]).ok_or_else(|| format!("{} has no variable {name}", self.name))
    }

    fn check<T>(&self, what: &str, r: std::result::Result<T, fmi::fmi2::Fmi2Error>) -> Result<T> {
        r.map_err(|e| err_with_log(format!("{}: {what}: {e}", self.name)))
    }

    pub fn set(&mut self, name: &str, v: Value) -> Result<()> {
        let var = self.var(name)?.clone();
        self.set_vr(&var, v)
    }

    pub fn set_vr(&mut self, var: &Var, v: Value) -> Result<()> {
        let r = match (var.kind, v) {
            (Kind::Real, x) => self.inst.set_real(&[var.vr], &[x.as_f64()]).map(|_| ()),
            (Kind::Integer, x) => self.inst.set_integer(&[var.vr], &[x.as_f64() as i32]).map(|_| ()),
            (Kind::Boolean, x) => self.inst.set_boolean(&[var.vr], &[(x.as_f64() != 0.0) as i32]).map(|_| ()),
        };
        self.check(&format!("setting {}", var.name), r)
    }

    pub fn get_vr(&mut self, var: &Var) -> Result<Value> {
        match var.kind {
            Kind::Real => {
                let mut x = [0.0];
                let r = self.inst.get_real(&[var.vr], &mut x);
                self.check(&format!("getting {}", var.name), r)?;
                Ok(Value::Real(x[0]))
            }
            Kind::Integer => {
                let mut x = [0];
                let r = self.inst.get_integer(&[var.vr], &mut x);
                self.check(&format!("getting {}", var.name), r)?;
                Ok(Value::Integer(x[0]))
            }
            Kind::Boolean => {
                let mut x = [0];
                let r = self.inst.get_boolean(&[var.vr], &mut x);
                self.check(&format!("getting {}", var.name), r)?;
                Ok(Value::Boolean(x[0] != 0))
            }
        }
    }

    pub fn get(&mut self, name: &str) -> Result<Value> {
        let var = self.var(name)?.clone();
        self.get_vr(&var)
    }

    pub fn setup(&mut self, start: f64, stop: f64) -> Result<()> {
        let r = self.inst.setup_experiment(None, start, Some(stop));
        self.check("fmi2SetupExperiment", r)?;
        let r = self.inst.enter_initialization_mode();
        self.check("fmi2EnterInitializationMode", r).map(|_| ())
    }

    pub fn exit_init(&mut self) -> Result<()> {
        let r = self.inst.exit_initialization_mode();
        self.check("fmi2ExitInitializationMode", r).map(|_| ())
    }

    pub fn do_step(&mut self, t: f64, h: f64) -> Result<()> {
        let r = self.inst.do_step(t, h, true);
        self.check(&format!("fmi2DoStep at t = {t}"), r).map(|_| ())
    }

    pub fn outputs(&self) -> Vec<Var> {
        self.vars.iter().filter(|v| v.causality == Causality::Output).cloned().collect()
    }
}

/// Which side of the loop a scripted input goes to.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Side {
    Controller,
    Plant,
}

/// A recorded run: one column per output of each FMU ("ctrl." / "plant." prefixes are not
/// needed: the two FMUs' output names are disjoint, except where noted by the caller).
#[derive(Clone, Debug, Default)]
pub struct Trace {
    pub names: Vec<String>,
    pub time: Vec<f64>,
    pub cols: Vec<Vec<f64>>,
}

impl Trace {
    pub fn col(&self, name: &str) -> &[f64] {
        let i = self.names.iter().position(|n| n == name).unwrap_or_else(|| panic!("no column {name}"));
        &self.cols[i]
    }

    pub fn write_csv(&self, path: &Path) -> std::io::Result<()> {
        let mut f = std::io::BufWriter::new(std::fs::File::create(path)?);
        writeln!(f, "time,{}", self.names.join(","))?;
        for k in 0..self.time.len() {
            write!(f, "{:?}", self.time[k])?;
            for c in &self.cols {
                write!(f, ",{:?}", c[k])?;
            }
            writeln!(f)?;
        }
        f.flush()
    }
}

/// The controller and the plant, connected by name.
pub struct CoSim {
    pub ctrl: Slave,
    pub plant: Slave,
    /// (source var on plant, destination var on controller) and back
    p2c: Vec<(Var, Var)>,
    c2p: Vec<(Var, Var)>,
    rec_ctrl: Vec<Var>,
    rec_plant: Vec<Var>,
}

fn connections(from: &Slave, to: &Slave) -> Vec<(Var, Var)> {
    from.outputs()
        .into_iter()
        .filter_map(|o| to.var(&o.name).ok().filter(|i| i.causality == Causality::Input).map(|i| (o.clone(), i.clone())))
        .collect()
}

impl CoSim {
    pub fn new(ctrl: Slave, plant: Slave) -> Self {
        let p2c = connections(&plant, &ctrl);
        let c2p = connections(&ctrl, &plant);
        let rec_ctrl = ctrl.outputs();
        let rec_plant = plant.outputs();
        CoSim { ctrl, plant, p2c, c2p, rec_ctrl, rec_plant }
    }

    pub fn connected(&self) -> (usize, usize) {
        (self.p2c.len(), self.c2p.len())
    }

    fn exchange(&mut self) -> Result<()> {
        for (o, i) in self.p2c.clone() {
            let v = self.plant.get_vr(&o)?;
            self.ctrl.set_vr(&i, v)?;
        }
        for (o, i) in self.c2p.clone() {
            let v = self.ctrl.get_vr(&o)?;
            self.plant.set_vr(&i, v)?;
        }
        Ok(())
    }

    /// Runs from `start` to `stop` at step `h`: `params` are set before initialization,
    /// `script(t)` gives the scripted inputs at each communication point (also at t = start,
    /// in initialization mode). Records every `every`-th point.
    pub fn run(&mut self, start: f64, stop: f64, h: f64, params: &[(Side, &str, Value)], script: &dyn Fn(f64) -> Vec<(Side, &'static str, Value)>, every: usize) -> Result<Trace> {
        for (side, name, v) in params {
            match side {
                Side::Controller => self.ctrl.set(name, *v)?,
                Side::Plant => self.plant.set(name, *v)?,
            }
        }
        self.plant.setup(start, stop)?;
        self.ctrl.setup(start, stop)?;
        self.apply(script(start))?;
        // Initialization: the plant's initial outputs feed the controller's initial inputs.
        self.plant.exit_init()?;
        for (o, i) in self.p2c.clone() {
            let v = self.plant.get_vr(&o)?;
            self.ctrl.set_vr(&i, v)?;
        }
        self.ctrl.exit_init()?;
        let mut trace = Trace {
            names: self.rec_ctrl.iter().chain(self.rec_plant.iter()).map(|v| v.name.clone()).collect(),
            ..Default::default()
        };
        trace.cols = vec![Vec::new(); trace.names.len()];
        let n = ((stop - start) / h - 1e-9).ceil() as usize;
        for k in 0..=n {
            let t = (start + k as f64 * h).min(stop);
            if k % every == 0 || k == n {
                self.record(&mut trace, t)?;
            }
            if k == n {
                break;
            }
            let step = (start + (k + 1) as f64 * h).min(stop) - t;
            self.apply(script(t))?;
            self.exchange()?;
            self.ctrl.do_step(t, step)?;
            self.plant.do_step(t, step)?;
        }
        Ok(trace)
    }

    fn apply(&mut self, inputs: Vec<(Side, &'static str, Value)>) -> Result<()> {
        for (side, name, v) in inputs {
            match side {
                Side::Controller => self.ctrl.set(name, v)?,
                Side::Plant => self.plant.set(name, v)?,
            }
        }
        Ok(())
    }

    fn record(&mut self, trace: &mut Trace, t: f64) -> Result<()> {
        trace.time.push(t);
        let mut c = 0;
        for v in self.rec_ctrl.clone() {
            trace.cols[c].push(self.ctrl.get_vr(&v)?.as_f64());
            c += 1;
        }
        for v in self.rec_plant.clone() {
            trace.cols[c].push(self.plant.get_vr(&v)?.as_f64());
            c += 1;
        }
        Ok(())
    }
}
