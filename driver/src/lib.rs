//! The native co-simulation driver: loads .fmu files through their C ABI with rust-fmi's
//! importer, connects every output to the input of the same name on the other FMU, steps both
//! at a fixed communication step and records every output.
//!
//! Stepping order (the same as the Python harness, so both give the same numbers): at each
//! communication point t, (1) the scripted inputs for t are set, (2) the connected inputs are set
//! in dependency order: the controller's from the plant's outputs at t, then the plant's from the
//! controller's outputs, read after that (they depend directly on its inputs: the command
//! answers the measurement of t), (3) the row of t is recorded (the controller's columns are the
//! command the plant holds over the step and the flags decided on the measurement of t), (4) both
//! FMUs step from t to t + h.

pub mod batch;
pub mod catalog;
pub mod experiments;
pub mod metrics;
pub mod ssp;

use std::collections::HashMap;
use std::io::Write;
use std::path::Path;
use std::sync::Mutex;

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, Instance};
use fmi::schema::fmi2::{Causality, ScalarVariableElement};
use fmi::traits::FmiImport;
use fmi::CS;

pub use fmi::schema::fmi2::Causality as VarCausality;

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
    /// An FMI 2.0 Enumeration (read and written as an Integer).
    pub enumeration: bool,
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

fn variables(import: &Fmi2Import) -> Vec<Var> {
    let mut vars = Vec::new();
    for v in import.model_description().get_model_variables() {
        let kind = match v.elem {
            ScalarVariableElement::Real(_) => Kind::Real,
            // FMI 2.0 reads and writes an enumeration as an Integer.
            ScalarVariableElement::Integer(_) | ScalarVariableElement::Enumeration => Kind::Integer,
            ScalarVariableElement::Boolean(_) => Kind::Boolean,
            _ => continue,
        };
        let enumeration = matches!(v.elem, ScalarVariableElement::Enumeration);
        let causality = v.causality.clone();
        vars.push(Var { name: v.name.clone(), vr: v.value_reference, kind, causality, enumeration });
    }
    vars
}

/// The Real, Integer and Boolean variables of an .fmu file, in modelDescription order.
pub fn fmu_variables(path: &Path) -> Result<Vec<Var>> {
    let import: Fmi2Import = fmi::import::from_path(path).map_err(|e| format!("{}: {e}", path.display()))?;
    Ok(variables(&import))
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
        let vars = variables(&import);
        let by_name = vars.iter().enumerate().map(|(i, v)| (v.name.clone(), i)).collect();
        let inst = import
            .instantiate_cs(instance_name, false, true)
            .map_err(|e| err_with_log(format!("{}: fmi2Instantiate failed: {e}", path.display())))?;
        Ok(Slave { name: instance_name.to_string(), vars, by_name, inst, _import: import })
    }

    pub fn var(&self, name: &str) -> Result<&Var> {
        self.by_name.get(name).map(|&i| &self.vars[i]).ok_or_else(|| format!("{} has no variable {name}", self.name))
    }

    /// `what` is formatted only for an error (a step's context costs nothing when it succeeds).
    fn check<T>(&self, what: impl std::fmt::Display, r: std::result::Result<T, fmi::fmi2::Fmi2Error>) -> Result<T> {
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
        self.check(format_args!("setting {}", var.name), r)
    }

    pub fn get_vr(&mut self, var: &Var) -> Result<Value> {
        match var.kind {
            Kind::Real => {
                let mut x = [0.0];
                let r = self.inst.get_real(&[var.vr], &mut x);
                self.check(format_args!("getting {}", var.name), r)?;
                Ok(Value::Real(x[0]))
            }
            Kind::Integer => {
                let mut x = [0];
                let r = self.inst.get_integer(&[var.vr], &mut x);
                self.check(format_args!("getting {}", var.name), r)?;
                Ok(Value::Integer(x[0]))
            }
            Kind::Boolean => {
                let mut x = [0];
                let r = self.inst.get_boolean(&[var.vr], &mut x);
                self.check(format_args!("getting {}", var.name), r)?;
                Ok(Value::Boolean(x[0] != 0))
            }
        }
    }

    /// Sets several Reals in one fmi2SetReal call.
    pub fn set_reals(&mut self, vrs: &[u32], values: &[f64]) -> Result<()> {
        let r = self.inst.set_real(vrs, values);
        self.check("fmi2SetReal", r).map(|_| ())
    }

    /// Gets several Reals in one fmi2GetReal call.
    pub fn get_reals(&mut self, vrs: &[u32], values: &mut [f64]) -> Result<()> {
        let r = self.inst.get_real(vrs, values);
        self.check("fmi2GetReal", r).map(|_| ())
    }

    pub fn get_integers(&mut self, vrs: &[u32], values: &mut [i32]) -> Result<()> {
        let r = self.inst.get_integer(vrs, values);
        self.check("fmi2GetInteger", r).map(|_| ())
    }

    pub fn get_booleans(&mut self, vrs: &[u32], values: &mut [i32]) -> Result<()> {
        let r = self.inst.get_boolean(vrs, values);
        self.check("fmi2GetBoolean", r).map(|_| ())
    }

    /// Value references of the named variables (an error names the first unknown one).
    pub fn vrs(&self, names: &[&str]) -> Result<Vec<u32>> {
        names.iter().map(|n| self.var(n).map(|v| v.vr)).collect()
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

    /// fmi2SetDebugLogging for every category.
    pub fn set_debug_logging(&mut self, on: bool) -> Result<()> {
        let r = self.inst.set_debug_logging(on, &[]);
        self.check("fmi2SetDebugLogging", r).map(|_| ())
    }

    /// fmi2Reset: back to the state after instantiation, ready for another run.
    pub fn reset(&mut self) -> Result<()> {
        let r = self.inst.reset();
        self.check("fmi2Reset", r).map(|_| ())
    }

    pub fn exit_init(&mut self) -> Result<()> {
        let r = self.inst.exit_initialization_mode();
        self.check("fmi2ExitInitializationMode", r).map(|_| ())
    }

    pub fn do_step(&mut self, t: f64, h: f64) -> Result<()> {
        let r = self.inst.do_step(t, h, true);
        self.check(format_args!("fmi2DoStep at t = {t}"), r).map(|_| ())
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

    /// A trace as [`Trace::write_csv`] writes it (or numpy.savetxt with %.17g: every number
    /// parses back to the same bits).
    pub fn read_csv(path: &Path) -> Result<Trace> {
        let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
        let mut lines = text.lines();
        let header = lines.next().ok_or_else(|| format!("{}: empty", path.display()))?;
        let mut names: Vec<String> = header.split(',').map(|n| n.trim().to_string()).collect();
        if names.first().map(String::as_str) != Some("time") {
            return Err(format!("{}: the first column is not time", path.display()));
        }
        names.remove(0);
        let mut tr = Trace { cols: vec![vec![]; names.len()], names, time: vec![] };
        for (i, line) in lines.enumerate().filter(|(_, l)| !l.trim().is_empty()) {
            let mut row = line.split(',').map(|x| x.trim().parse::<f64>());
            let bad = || format!("{}: line {}: not {} numbers", path.display(), i + 2, tr.names.len() + 1);
            tr.time.push(row.next().and_then(|x| x.ok()).ok_or_else(bad)?);
            for c in tr.cols.iter_mut() {
                c.push(row.next().and_then(|x| x.ok()).ok_or_else(bad)?);
            }
            if row.next().is_some() {
                return Err(bad());
            }
        }
        if tr.time.is_empty() {
            return Err(format!("{}: no rows", path.display()));
        }
        Ok(tr)
    }

    /// The trace as a NumPy .npy file: a structured array with one float64 field per column
    /// ("time" first), which numpy.load reads without parsing.
    pub fn write_npy(&self, path: &Path, cols: Option<&[&str]>) -> std::io::Result<()> {
        let idx: Vec<usize> = match cols {
            Some(c) => c.iter().filter_map(|n| self.names.iter().position(|m| m == n)).collect(),
            None => (0..self.names.len()).collect(),
        };
        let mut descr = String::from("[('time', '<f8')");
        for &i in &idx {
            descr += &format!(", ('{}', '<f8')", self.names[i]);
        }
        descr += "]";
        let mut header = format!("{{'descr': {descr}, 'fortran_order': False, 'shape': ({},), }}", self.time.len());
        // magic (6) + version (2) + length (2) + header, padded with spaces to a multiple of 64
        let pad = 64 - (10 + header.len() + 1) % 64;
        header += &" ".repeat(pad % 64);
        header.push('\n');
        let mut f = std::io::BufWriter::new(std::fs::File::create(path)?);
        f.write_all(b"\x93NUMPY\x01\x00")?;
        f.write_all(&(header.len() as u16).to_le_bytes())?;
        f.write_all(header.as_bytes())?;
        for k in 0..self.time.len() {
            f.write_all(&self.time[k].to_le_bytes())?;
            for &i in &idx {
                f.write_all(&self.cols[i][k].to_le_bytes())?;
            }
        }
        f.flush()
    }
}

/// Real variables of one FMU read in one call (and their buffer).
struct Batch {
    vrs: Vec<u32>,
    buf: Vec<f64>,
}

/// The outputs of one FMU grouped by base type, for recording in three calls.
struct Recorder {
    reals: Vec<u32>,
    ints: Vec<u32>,
    bools: Vec<u32>,
    rbuf: Vec<f64>,
    ibuf: Vec<i32>,
}

impl Recorder {
    /// The outputs of `s` that `keep` accepts.
    fn new(s: &Slave, keep: &dyn Fn(&str) -> bool) -> (Self, Vec<String>) {
        let outs: Vec<Var> = s.outputs().into_iter().filter(|v| keep(&v.name)).collect();
        let pick = |k: Kind| outs.iter().filter(|v| v.kind == k).map(|v| (v.vr, v.name.clone())).collect::<Vec<_>>();
        let (r, i, b) = (pick(Kind::Real), pick(Kind::Integer), pick(Kind::Boolean));
        let names = r.iter().chain(i.iter()).chain(b.iter()).map(|(_, n)| n.clone()).collect();
        let n = r.len().max(i.len()).max(b.len());
        (
            Recorder {
                reals: r.iter().map(|x| x.0).collect(),
                ints: i.iter().map(|x| x.0).collect(),
                bools: b.iter().map(|x| x.0).collect(),
                rbuf: vec![0.0; n],
                ibuf: vec![0; n],
            },
            names,
        )
    }

    fn record(&mut self, s: &mut Slave, cols: &mut [Vec<f64>]) -> Result<()> {
        let mut c = 0;
        let nr = self.reals.len();
        if nr > 0 {
            s.get_reals(&self.reals, &mut self.rbuf[..nr])?;
        }
        for x in &self.rbuf[..nr] {
            cols[c].push(*x);
            c += 1;
        }
        for (vrs, boolean) in [(&self.ints, false), (&self.bools, true)] {
            let n = vrs.len();
            if n == 0 {
                continue;
            }
            if boolean {
                s.get_booleans(vrs, &mut self.ibuf[..n])?;
            } else {
                s.get_integers(vrs, &mut self.ibuf[..n])?;
            }
            for x in &self.ibuf[..n] {
                cols[c].push(if boolean { (*x != 0) as i32 as f64 } else { *x as f64 });
                c += 1;
            }
        }
        Ok(())
    }
}

/// The controller and the plant, connected by name (every connection is a Real).
pub struct CoSim {
    pub ctrl: Slave,
    pub plant: Slave,
    p2c: (Batch, Vec<u32>),
    c2p: (Batch, Vec<u32>),
    rec: (Recorder, Recorder),
    names: Vec<String>,
}

fn connections(from: &Slave, to: &Slave) -> (Batch, Vec<u32>) {
    let pairs: Vec<(u32, u32)> = from
        .outputs()
        .into_iter()
        .filter(|o| o.kind == Kind::Real)
        .filter_map(|o| {
            to.var(&o.name)
                .ok()
                .filter(|i| i.causality == Causality::Input && i.kind == Kind::Real)
                .map(|i| (o.vr, i.vr))
        })
        .collect();
    let n = pairs.len();
    (Batch { vrs: pairs.iter().map(|p| p.0).collect(), buf: vec![0.0; n] }, pairs.iter().map(|p| p.1).collect())
}

/// The index of the last communication point of a run from `start` to `stop` at step `h`.
pub fn last_point(start: f64, stop: f64, h: f64) -> usize {
    ((stop - start) / h - 1e-9).ceil() as usize
}

/// The time of communication point `k` (the last one is `stop`).
pub fn point(start: f64, stop: f64, h: f64, k: usize) -> f64 {
    (start + k as f64 * h).min(stop)
}

/// A scripted input: which FMU, which variable, which value.
pub type Scripted = (Side, &'static str, Value);

impl CoSim {
    pub fn new(ctrl: Slave, plant: Slave) -> Self {
        let p2c = connections(&plant, &ctrl);
        let c2p = connections(&ctrl, &plant);
        let (rc, nc) = Recorder::new(&ctrl, &|_| true);
        let (rp, np) = Recorder::new(&plant, &|_| true);
        let names = nc.into_iter().chain(np).collect();
        CoSim { ctrl, plant, p2c, c2p, rec: (rc, rp), names }
    }

    /// Records only the named outputs from now on (a campaign needs a few columns, not all).
    pub fn record_only(&mut self, names: &[&str]) {
        let keep = |n: &str| names.contains(&n);
        let (rc, nc) = Recorder::new(&self.ctrl, &keep);
        let (rp, np) = Recorder::new(&self.plant, &keep);
        self.names = nc.into_iter().chain(np).collect();
        self.rec = (rc, rp);
    }

    /// Resets both FMUs (fmi2Reset) for another run.
    pub fn reset(&mut self) -> Result<()> {
        self.ctrl.reset()?;
        self.plant.reset()
    }

    /// (plant -> controller, controller -> plant) connections.
    pub fn connected(&self) -> (usize, usize) {
        (self.p2c.1.len(), self.c2p.1.len())
    }

    fn plant_to_ctrl(&mut self) -> Result<()> {
        let (b, dst) = &mut self.p2c;
        self.plant.get_reals(&b.vrs, &mut b.buf)?;
        self.ctrl.set_reals(dst, &b.buf)
    }

    fn exchange(&mut self) -> Result<()> {
        self.plant_to_ctrl()?;
        let (b, dst) = &mut self.c2p;
        self.ctrl.get_reals(&b.vrs, &mut b.buf)?;
        self.plant.set_reals(dst, &b.buf)
    }

    /// Runs from `start` to `stop` at step `h`: `params` are set before initialization,
    /// `script(t, out)` pushes the scripted inputs at each communication point (also at
    /// t = start, in initialization mode) into `out`. Records every `every`-th point (0: none).
    pub fn run(
        &mut self,
        start: f64,
        stop: f64,
        h: f64,
        params: &[(Side, &str, Value)],
        script: &dyn Fn(f64, &mut Vec<Scripted>),
        every: usize,
    ) -> Result<Trace> {
        self.apply(params)?;
        self.plant.setup(start, stop)?;
        self.ctrl.setup(start, stop)?;
        let mut inputs = Vec::with_capacity(32);
        script(start, &mut inputs);
        self.apply(&inputs)?;
        // Initialization: the plant's initial outputs feed the controller's initial inputs.
        self.plant.exit_init()?;
        self.plant_to_ctrl()?;
        self.ctrl.exit_init()?;
        let mut trace = Trace { names: self.names.clone(), ..Default::default() };
        trace.cols = vec![Vec::new(); trace.names.len()];
        let n = last_point(start, stop, h);
        for k in 0..=n {
            let t = point(start, stop, h, k);
            let record = every > 0 && (k % every == 0 || k == n);
            if k == n && !record {
                break;
            }
            inputs.clear();
            script(t, &mut inputs);
            self.apply(&inputs)?;
            self.exchange()?;
            // Recorded after the exchange: a row holds the controller's answer to the measurement
            // of its point, the command the plant holds from there (its flags decided on it).
            if record {
                self.record(&mut trace, t)?;
            }
            if k == n {
                break;
            }
            let step = point(start, stop, h, k + 1) - t;
            self.ctrl.do_step(t, step)?;
            self.plant.do_step(t, step)?;
        }
        Ok(trace)
    }

    /// Sets the inputs in order; consecutive Reals of one FMU go in one fmi2SetReal call (the
    /// references and faults of every communication point: one call instead of ten).
    fn apply(&mut self, inputs: &[(Side, &str, Value)]) -> Result<()> {
        let (mut vrs, mut vals) = (Vec::with_capacity(16), Vec::with_capacity(16));
        let mut k = 0;
        while k < inputs.len() {
            let side = inputs[k].0;
            let s = match side {
                Side::Controller => &mut self.ctrl,
                Side::Plant => &mut self.plant,
            };
            vrs.clear();
            vals.clear();
            let first = k;
            while k < inputs.len() && inputs[k].0 == side {
                let var = s.var(inputs[k].1)?;
                if var.kind != Kind::Real {
                    break;
                }
                vrs.push(var.vr);
                vals.push(inputs[k].2.as_f64());
                k += 1;
            }
            if !vrs.is_empty() {
                let r = s.inst.set_real(&vrs, &vals).map(|_| ());
                if r.is_err() {
                    let names: Vec<&str> = inputs[first..k].iter().map(|i| i.1).collect();
                    s.check(format!("setting {}", names.join(", ")), r)?;
                }
                continue;
            }
            let (_, name, v) = inputs[k];
            let var = s.var(name)?;
            let r = match var.kind {
                Kind::Integer => s.inst.set_integer(&[var.vr], &[v.as_f64() as i32]).map(|_| ()),
                _ => s.inst.set_boolean(&[var.vr], &[(v.as_f64() != 0.0) as i32]).map(|_| ()),
            };
            s.check(format_args!("setting {name}"), r)?;
            k += 1;
        }
        Ok(())
    }

    fn record(&mut self, trace: &mut Trace, t: f64) -> Result<()> {
        trace.time.push(t);
        let nc = self.rec.0.reals.len() + self.rec.0.ints.len() + self.rec.0.bools.len();
        let (a, b) = trace.cols.split_at_mut(nc);
        self.rec.0.record(&mut self.ctrl, a)?;
        self.rec.1.record(&mut self.plant, b)
    }
}
