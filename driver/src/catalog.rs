//! The experiment catalogue (experiments/*.toml; the format is described at the top of
//! experiments/catalog.toml): presets, named references and experiments, resolved into a
//! [`Spec`] that says everything a run needs. This is the catalogue's one reader: the fmpy
//! harness (python/quadftc_sim/catalog.py) flies the concrete schedule that `quadsim schedule`
//! prints ([`Spec::schedule`]); the campaign's cases (`quadsim batch`) are entries of the same
//! format in JSON.

use std::collections::BTreeMap;
use std::path::Path;
use std::sync::OnceLock;

use serde::{Deserialize, Serialize};

use crate::{CoSim, Result, Side, Slave, Trace, Value};

/// A parameter value as written in the catalogue; the FMU's variable type decides the setter.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Param {
    Bool(bool),
    Int(i64),
    Real(f64),
}

impl Param {
    pub fn value(self) -> Value {
        match self {
            Param::Bool(b) => Value::Boolean(b),
            Param::Int(i) => Value::Integer(i as i32),
            Param::Real(x) => Value::Real(x),
        }
    }
}

/// A reference trajectory: the altitude part (a smoothstep take-off to z over `takeoff`
/// seconds, or constant z when takeoff is 0) and the horizontal manoeuvre of the type.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum Reference {
    Hover { z: f64, takeoff: f64 },
    Circle { z: f64, takeoff: f64, radius: f64, period: f64, start: f64 },
    Line { z: f64, takeoff: f64, speed: f64, heading: f64, start: f64, accel: f64 },
    Step { z: f64, takeoff: f64, at: f64, dx: f64, dy: f64, dz: f64 },
}

pub const REF_NAMES: [&str; 9] =
    ["x_ref", "y_ref", "z_ref", "x_ref_dot", "y_ref_dot", "z_ref_dot", "x_ref_ddot", "y_ref_ddot", "z_ref_ddot"];

/// The controller's yaw reference (rad): set only by experiments with a raw yaw addition, so
/// that every other flight sets exactly the inputs it always did.
pub const PSI_REF: &str = "psi_ref";

/// A raw step of the references, as a user types one: `x`, `y`, `z` (m) and `psi` (rad) added
/// from the first communication point at or after `at` on (at = 0: there from the start, in
/// initialization), without feed-forward.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RefStep {
    pub at: f64,
    #[serde(default)]
    pub x: f64,
    #[serde(default)]
    pub y: f64,
    #[serde(default)]
    pub z: f64,
    #[serde(default)]
    pub psi: f64,
}

/// A raw ramp of the references: the totals `x`, `y`, `z` (m), `psi` (rad) added linearly from
/// `start` over `duration` seconds, then held; no feed-forward (a user's slider, not a
/// trajectory).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RefRamp {
    pub start: f64,
    pub duration: f64,
    #[serde(default)]
    pub x: f64,
    #[serde(default)]
    pub y: f64,
    #[serde(default)]
    pub z: f64,
    #[serde(default)]
    pub psi: f64,
}

/// (x, y, z, psi) of the raw steps and ramps at time t.
fn raw_at(steps: &[RefStep], ramps: &[RefRamp], t: f64) -> [f64; 4] {
    let mut a = [0.0; 4];
    for s in steps.iter().filter(|s| t >= s.at - 1e-9) {
        for (a, v) in a.iter_mut().zip([s.x, s.y, s.z, s.psi]) {
            *a += v;
        }
    }
    for r in ramps.iter().filter(|r| t > r.start) {
        let f = ((t - r.start) / r.duration).min(1.0);
        for (a, v) in a.iter_mut().zip([r.x, r.y, r.z, r.psi]) {
            *a += f * v;
        }
    }
    a
}

impl Reference {
    /// (x, y, z, x', y', z', x'', y'', z'') at time t.
    pub fn at(&self, t: f64) -> [f64; 9] {
        let (z0, takeoff) = match *self {
            Reference::Hover { z, takeoff }
            | Reference::Circle { z, takeoff, .. }
            | Reference::Line { z, takeoff, .. }
            | Reference::Step { z, takeoff, .. } => (z, takeoff),
        };
        let (z, dz, ddz) = if takeoff > 0.0 && t < takeoff {
            let s = (t / takeoff).clamp(0.0, 1.0);
            (
                z0 * (3.0 * s * s - 2.0 * s * s * s),
                z0 * (6.0 * s - 6.0 * s * s) / takeoff,
                z0 * (6.0 - 12.0 * s) / (takeoff * takeoff),
            )
        } else {
            (z0, 0.0, 0.0)
        };
        let mut r = [0.0, 0.0, z, 0.0, 0.0, dz, 0.0, 0.0, ddz];
        match *self {
            Reference::Hover { .. } => {}
            Reference::Circle { radius: rr, period, start, .. } => {
                if t >= start {
                    let w = 2.0 * std::f64::consts::PI / period;
                    let tau = t - start;
                    let (s, c) = ((w * tau).sin(), (w * tau).cos());
                    r[0] = rr * s;
                    r[1] = rr * (1.0 - c);
                    r[3] = rr * w * c;
                    r[4] = rr * w * s;
                    r[6] = -rr * w * w * s;
                    r[7] = rr * w * w * c;
                }
            }
            Reference::Line { speed: v, heading, start, accel, .. } => {
                if t >= start {
                    let tau = t - start;
                    let (d, dd, ddd) = if tau < accel {
                        let s = tau / accel;
                        (
                            v * accel * (s * s * s - 0.5 * s * s * s * s),
                            v * (3.0 * s * s - 2.0 * s * s * s),
                            v * (6.0 * s - 6.0 * s * s) / accel,
                        )
                    } else {
                        (0.5 * v * accel + v * (tau - accel), v, 0.0)
                    };
                    let h = heading.to_radians();
                    let (hs, hc) = (h.sin(), h.cos());
                    r[0] = hc * d;
                    r[1] = hs * d;
                    r[3] = hc * dd;
                    r[4] = hs * dd;
                    r[6] = hc * ddd;
                    r[7] = hs * ddd;
                }
            }
            Reference::Step { at, dx, dy, dz, .. } => {
                if t >= at {
                    r[0] += dx;
                    r[1] += dy;
                    r[2] += dz;
                }
            }
        }
        r
    }
}

/// A reference by name (from [references]) or inline.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum RefChoice {
    Named(String),
    Inline(Reference),
}

#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Via {
    /// The plant input loss_<rotor>, set from the fault time on.
    #[default]
    Input,
    /// The plant's fault_rotor / fault_time / fault_loss parameters.
    Schedule,
}

/// Section 4.1's additive thrust losses: F_offset_1 = b w1^2, F_offset_2 = b (w2 sin(2 pi t / period))^2.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Offsets {
    pub b: f64,
    pub w1: f64,
    pub w2: f64,
    pub period: f64,
}

impl Offsets {
    pub fn at(&self, t: f64) -> (f64, f64) {
        (self.b * self.w1 * self.w1, self.b * (self.w2 * (2.0 * std::f64::consts::PI * t / self.period).sin()).powi(2))
    }
}

/// A fault event: a loss of `rotor` (1..4; 1 = total) or Section 4.1's offsets, from `time` on.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Fault {
    pub time: f64,
    #[serde(default)]
    pub rotor: usize,
    #[serde(default)]
    pub loss: f64,
    #[serde(default)]
    pub via: Via,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub offsets: Option<Offsets>,
}

/// What a test asserts about one metric (min and max inclusive).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Bound {
    Flag(bool),
    Int(i64),
    Text(String),
    Range {
        #[serde(default)]
        min: Option<f64>,
        #[serde(default)]
        max: Option<f64>,
    },
}

/// The metric windows (experiments/catalog.toml, [defaults.metrics]).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Windows {
    pub tilt_from: f64,
    pub settle: f64,
    pub horiz_window: f64,
    pub final_window: f64,
    pub yaw_window: f64,
    pub recovery_band: f64,
    pub lost_band: f64,
    pub stable_band: f64,
    pub runaway: f64,
}

/// One catalogue entry, as written (TOML [[experiment]] or one JSON line of `quadsim batch`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Entry {
    pub name: String,
    #[serde(default)]
    pub description: String,
    #[serde(default)]
    pub tags: Vec<String>,
    #[serde(default)]
    pub presets: Vec<String>,
    #[serde(default)]
    pub ctrl: BTreeMap<String, Param>,
    #[serde(default)]
    pub plant: BTreeMap<String, Param>,
    pub reference: RefChoice,
    /// Raw steps and ramps added to the reference (whatever its type).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub ref_steps: Vec<RefStep>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub ref_ramps: Vec<RefRamp>,
    #[serde(default)]
    pub faults: Vec<Fault>,
    #[serde(default)]
    pub step: Option<f64>,
    pub stop: f64,
    #[serde(default)]
    pub metrics: BTreeMap<String, f64>,
    #[serde(default)]
    pub bounds: BTreeMap<String, Bound>,
}

#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct Preset {
    #[serde(default)]
    ctrl: BTreeMap<String, Param>,
    #[serde(default)]
    plant: BTreeMap<String, Param>,
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Defaults {
    step: f64,
    metrics: BTreeMap<String, f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct File {
    defaults: Option<Defaults>,
    #[serde(default)]
    presets: BTreeMap<String, Preset>,
    #[serde(default)]
    references: BTreeMap<String, Reference>,
    #[serde(default)]
    experiment: Vec<Entry>,
}

/// An experiment with its presets, named reference, scheduled fault and metric windows resolved.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Spec {
    pub name: String,
    pub description: String,
    pub tags: Vec<String>,
    pub ctrl: BTreeMap<String, Param>,
    pub plant: BTreeMap<String, Param>,
    pub reference: Reference,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub ref_steps: Vec<RefStep>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub ref_ramps: Vec<RefRamp>,
    pub faults: Vec<Fault>,
    pub step: f64,
    pub stop: f64,
    pub windows: Windows,
    pub bounds: BTreeMap<String, Bound>,
}

#[derive(Clone, Debug)]
pub struct Catalog {
    defaults: Defaults,
    presets: BTreeMap<String, Preset>,
    references: BTreeMap<String, Reference>,
    pub entries: Vec<Entry>,
}

const BUILTIN: &str = include_str!("../../experiments/catalog.toml");

impl Catalog {
    /// Parses catalogue files (each one TOML text); they share one namespace.
    pub fn parse(files: &[(String, String)]) -> Result<Catalog> {
        let mut defaults = None;
        let mut cat = Catalog {
            defaults: Defaults { step: 0.0, metrics: BTreeMap::new() },
            presets: BTreeMap::new(),
            references: BTreeMap::new(),
            entries: vec![],
        };
        for (name, text) in files {
            let f: File = toml::from_str(text).map_err(|e| format!("{name}: {e}"))?;
            if let Some(d) = f.defaults {
                if defaults.replace(d).is_some() {
                    return Err(format!("{name}: [defaults] given twice"));
                }
            }
            for (k, p) in f.presets {
                if cat.presets.insert(k.clone(), p).is_some() {
                    return Err(format!("{name}: preset {k} defined twice"));
                }
            }
            for (k, r) in f.references {
                if cat.references.insert(k.clone(), r).is_some() {
                    return Err(format!("{name}: reference {k} defined twice"));
                }
            }
            cat.entries.extend(f.experiment);
        }
        cat.defaults = defaults.ok_or("the catalogue has no [defaults]")?;
        let mut seen = std::collections::HashSet::new();
        for e in &cat.entries {
            if !seen.insert(e.name.as_str()) {
                return Err(format!("experiment {} defined twice", e.name));
            }
            cat.resolve(e)?;
        }
        Ok(cat)
    }

    /// Every *.toml in `dir`, in file-name order.
    pub fn load(dir: &Path) -> Result<Catalog> {
        let mut paths: Vec<_> = std::fs::read_dir(dir)
            .map_err(|e| format!("{}: {e}", dir.display()))?
            .flatten()
            .map(|e| e.path())
            .filter(|p| p.extension().is_some_and(|x| x == "toml"))
            .collect();
        paths.sort();
        let files = paths
            .iter()
            .map(|p| {
                Ok((p.display().to_string(), std::fs::read_to_string(p).map_err(|e| format!("{}: {e}", p.display()))?))
            })
            .collect::<Result<Vec<_>>>()?;
        Catalog::parse(&files)
    }

    /// experiments/catalog.toml as compiled into the driver.
    pub fn builtin() -> &'static Catalog {
        static CAT: OnceLock<Catalog> = OnceLock::new();
        CAT.get_or_init(|| {
            Catalog::parse(&[("experiments/catalog.toml".into(), BUILTIN.into())]).expect("the built-in catalogue")
        })
    }

    pub fn reference(&self, name: &str) -> Result<&Reference> {
        self.references.get(name).ok_or_else(|| format!("no reference named {name}"))
    }

    pub fn entry(&self, name: &str) -> Result<&Entry> {
        self.entries.iter().find(|e| e.name == name).ok_or_else(|| format!("no experiment named {name}"))
    }

    pub fn spec(&self, name: &str) -> Result<Spec> {
        self.resolve(self.entry(name)?)
    }

    pub fn specs(&self) -> Result<Vec<Spec>> {
        self.entries.iter().map(|e| self.resolve(e)).collect()
    }

    /// Presets in order, then the entry's own parameters; the scheduled fault as plant
    /// parameters; the metric windows over the defaults.
    pub fn resolve(&self, e: &Entry) -> Result<Spec> {
        let n = &e.name;
        let (mut ctrl, mut plant) = (BTreeMap::new(), BTreeMap::new());
        for p in &e.presets {
            let p = self.presets.get(p).ok_or_else(|| format!("{n}: no preset named {p}"))?;
            ctrl.extend(p.ctrl.iter().map(|(k, v)| (k.clone(), *v)));
            plant.extend(p.plant.iter().map(|(k, v)| (k.clone(), *v)));
        }
        ctrl.extend(e.ctrl.iter().map(|(k, v)| (k.clone(), *v)));
        plant.extend(e.plant.iter().map(|(k, v)| (k.clone(), *v)));
        let reference = match &e.reference {
            RefChoice::Named(r) => self.reference(r).map_err(|err| format!("{n}: {err}"))?.clone(),
            RefChoice::Inline(r) => r.clone(),
        };
        let finite = |v: [f64; 4]| v.iter().all(|x| x.is_finite());
        for r in &e.ref_steps {
            if !(r.at >= 0.0 && r.at.is_finite() && finite([r.x, r.y, r.z, r.psi])) {
                return Err(format!("{n}: a reference step needs a finite at >= 0 and finite values: {r:?}"));
            }
        }
        for r in &e.ref_ramps {
            let ok = r.start >= 0.0 && r.start.is_finite() && r.duration > 0.0 && r.duration.is_finite();
            if !(ok && finite([r.x, r.y, r.z, r.psi])) {
                return Err(format!("{n}: a reference ramp needs start >= 0, duration > 0 and finite values: {r:?}"));
            }
        }
        let mut scheduled = 0;
        for f in &e.faults {
            match (f.offsets, f.rotor) {
                (Some(_), 0) => {}
                (None, 1..=4) if f.loss > 0.0 && f.loss <= 1.0 => {}
                _ => return Err(format!("{n}: a fault is a loss of rotor 1..4 in (0, 1] or offsets: {f:?}")),
            }
            if f.via == Via::Schedule {
                if f.offsets.is_some() || scheduled > 0 {
                    return Err(format!("{n}: the plant schedules one rotor loss only"));
                }
                scheduled += 1;
                plant.insert("fault_rotor".into(), Param::Int(f.rotor as i64));
                plant.insert("fault_time".into(), Param::Real(f.time));
                plant.insert("fault_loss".into(), Param::Real(f.loss));
            }
        }
        let mut w = self.defaults.metrics.clone();
        for (k, v) in &e.metrics {
            if w.insert(k.clone(), *v).is_none() {
                return Err(format!("{n}: unknown metric window {k}"));
            }
        }
        let windows: Windows = serde_json::to_value(&w)
            .and_then(serde_json::from_value)
            .map_err(|err| format!("{n}: metric windows: {err}"))?;
        let step = e.step.unwrap_or(self.defaults.step);
        if !(step > 0.0 && e.stop > 0.0) {
            return Err(format!("{n}: step and stop must be positive"));
        }
        Ok(Spec {
            name: e.name.clone(),
            description: e.description.clone(),
            tags: e.tags.clone(),
            ctrl,
            plant,
            reference,
            ref_steps: e.ref_steps.clone(),
            ref_ramps: e.ref_ramps.clone(),
            faults: e.faults.clone(),
            step,
            stop: e.stop,
            windows,
            bounds: e.bounds.clone(),
        })
    }
}

pub const LOSS: [&str; 4] = ["loss_1", "loss_2", "loss_3", "loss_4"];

impl Spec {
    /// The time of the first fault.
    pub fn fault_time(&self) -> Option<f64> {
        self.faults.iter().map(|f| f.time).reduce(f64::min)
    }

    /// The rotor of the first rotor loss.
    pub fn rotor(&self) -> Option<usize> {
        let mut f: Vec<&Fault> = self.faults.iter().filter(|f| f.rotor > 0).collect();
        f.sort_by(|a, b| a.time.total_cmp(&b.time));
        f.first().map(|f| f.rotor)
    }

    pub fn has_tag(&self, tag: &str) -> bool {
        self.tags.iter().any(|t| t == tag)
    }

    /// A Boolean controller parameter (false when not set).
    pub fn ctrl_flag(&self, name: &str) -> bool {
        matches!(self.ctrl.get(name), Some(Param::Bool(true)) | Some(Param::Int(1)))
    }

    pub fn params(&self) -> Vec<(Side, &str, Value)> {
        let c = self.ctrl.iter().map(|(k, v)| (Side::Controller, k.as_str(), v.value()));
        c.chain(self.plant.iter().map(|(k, v)| (Side::Plant, k.as_str(), v.value()))).collect()
    }

    /// Whether the experiment has raw reference steps or ramps.
    pub fn has_raw_refs(&self) -> bool {
        !self.ref_steps.is_empty() || !self.ref_ramps.is_empty()
    }

    /// Whether the controller's psi_ref is scripted (a raw addition moves it).
    pub fn sets_psi(&self) -> bool {
        self.ref_steps.iter().any(|s| s.psi != 0.0) || self.ref_ramps.iter().any(|r| r.psi != 0.0)
    }

    /// The reference the controller is given at time t: the reference's (x, y, z, x', y', z',
    /// x'', y'', z'') with the raw steps and ramps added to the positions (their derivatives
    /// are not given: a user's raw input has no feed-forward).
    pub fn reference_at(&self, t: f64) -> [f64; 9] {
        let mut r = self.reference.at(t);
        if self.has_raw_refs() {
            let a = raw_at(&self.ref_steps, &self.ref_ramps, t);
            for i in 0..3 {
                r[i] += a[i];
            }
        }
        r
    }

    /// The yaw reference at time t (rad): the raw additions' (0 without them).
    pub fn psi_ref_at(&self, t: f64) -> f64 {
        raw_at(&self.ref_steps, &self.ref_ramps, t)[3]
    }

    /// The scripted inputs at time t: the references, then each fault from its time on.
    pub fn script(&self, t: f64, v: &mut Vec<(Side, &'static str, Value)>) {
        for (name, x) in REF_NAMES.iter().zip(self.reference_at(t)) {
            v.push((Side::Controller, name, Value::Real(x)));
        }
        if self.sets_psi() {
            v.push((Side::Controller, PSI_REF, Value::Real(self.psi_ref_at(t))));
        }
        for f in &self.faults {
            if t < f.time - 1e-9 {
                continue;
            }
            if let Some(o) = f.offsets {
                let (o1, o2) = o.at(t);
                v.push((Side::Plant, "F_offset_1", Value::Real(o1)));
                v.push((Side::Plant, "F_offset_2", Value::Real(o2)));
            } else if f.via == Via::Input {
                v.push((Side::Plant, LOSS[f.rotor - 1], Value::Real(f.loss)));
            }
        }
    }

    /// The concrete schedule of a run, for a master that does not read the catalogue (the fmpy
    /// harness, `quadsim schedule`): this spec as JSON, with "fault_time" and "rotor", and with
    /// `inputs` also "time" (every communication point) and "inputs": per scripted input, its
    /// side ("ctrl" | "plant"), name, the index "from" of the first point it is set at, and its
    /// "value" there on (when it is constant) or its "values" at every point from there.
    pub fn schedule(&self, inputs: bool) -> Result<serde_json::Value> {
        let mut j = serde_json::to_value(self).map_err(|e| format!("{}: {e}", self.name))?;
        j["fault_time"] = serde_json::json!(self.fault_time());
        j["rotor"] = serde_json::json!(self.rotor());
        if !inputs {
            return Ok(j);
        }
        let n = crate::last_point(0.0, self.stop, self.step);
        let time: Vec<f64> = (0..=n).map(|k| crate::point(0.0, self.stop, self.step, k)).collect();
        // (side, name) -> (first point, values from there); within a point the last value
        // pushed for a name is the one the FMU holds.
        let mut series: Vec<((Side, &'static str), usize, Vec<f64>)> = vec![];
        let mut v = vec![];
        for (k, &t) in time.iter().enumerate() {
            v.clear();
            self.script(t, &mut v);
            for &(side, name, x) in &v {
                let x = x.as_f64();
                match series.iter_mut().find(|s| s.0 == (side, name)) {
                    Some(s) if s.1 + s.2.len() == k + 1 => *s.2.last_mut().expect("one value") = x,
                    Some(s) => s.2.push(x),
                    None => series.push(((side, name), k, vec![x])),
                }
            }
            if let Some(s) = series.iter().find(|s| s.1 + s.2.len() != k + 1) {
                return Err(format!("{}: the input {} stops being set at {t}", self.name, (s.0).1));
            }
        }
        let side = |s: Side| if s == Side::Controller { "ctrl" } else { "plant" };
        let inputs: Vec<serde_json::Value> = series
            .into_iter()
            .map(|((s, name), from, values)| {
                let mut o = serde_json::json!({ "side": side(s), "name": name, "from": from });
                if values.iter().all(|x| x.to_bits() == values[0].to_bits()) {
                    o["value"] = serde_json::json!(values[0]);
                } else {
                    o["values"] = serde_json::json!(values);
                }
                o
            })
            .collect();
        j["time"] = serde_json::json!(time);
        j["inputs"] = serde_json::json!(inputs);
        Ok(j)
    }

    /// Runs on an already loaded co-simulation (reset first when it has run before); records
    /// every `every`-th point (0: nothing).
    pub fn run_on(&self, sim: &mut CoSim, every: usize) -> Result<Trace> {
        let params = self.params();
        sim.run(0.0, self.stop, self.step, &params, &|t, out| self.script(t, out), every)
    }

    /// Loads the two FMUs from `fmu_dir` and runs, recording every point.
    pub fn run(&self, fmu_dir: &Path) -> Result<Trace> {
        let mut sim = cosim(fmu_dir)?;
        self.run_on(&mut sim, 1)
    }
}

/// quadftc.fmu and quadplant.fmu from `fmu_dir`, loaded and connected.
pub fn cosim(fmu_dir: &Path) -> Result<CoSim> {
    let ctrl = Slave::load(&fmu_dir.join("quadftc.fmu"), "quadftc")?;
    let plant = Slave::load(&fmu_dir.join("quadplant.fmu"), "quadplant")?;
    Ok(CoSim::new(ctrl, plant))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_builtin_catalogue_resolves() {
        let c = Catalog::builtin();
        let s = c.spec("scenario2_physical_mode2").unwrap();
        assert_eq!(s.ctrl["ftc_mode"], Param::Int(2));
        assert_eq!(s.plant["F_max"], Param::Real(3.985));
        assert_eq!(s.fault_time(), Some(14.0));
        assert_eq!(s.rotor(), Some(2));
        let r = s.reference.at(8.0 + 5.0);
        assert!((r[1] - 0.5).abs() < 1e-12 && (r[0] - 0.5).abs() < 1e-12, "{r:?}");
        let s = c.spec("ssp_scenario1_physical").unwrap();
        assert_eq!(s.plant["fault_rotor"], Param::Int(2));
        assert_eq!(s.plant["z0"], Param::Real(1.0));
    }

    #[test]
    fn references_are_continuous() {
        let c = Catalog::builtin();
        // Positions everywhere; velocities too, except at the circle's start (a velocity step).
        for (name, n) in [("takeoff", 6), ("circle", 3), ("line", 6)] {
            let r = c.reference(name).unwrap();
            for t0 in [4.0, 6.0, 8.0, 9.0] {
                let (a, b) = (r.at(t0 - 1e-7), r.at(t0 + 1e-7));
                for i in 0..n {
                    assert!((a[i] - b[i]).abs() < 1e-5, "{name} at {t0}: {i} {} {}", a[i], b[i]);
                }
            }
        }
        let l = c.reference("line").unwrap().at(20.0);
        assert_eq!(l[3], 3.0);
        assert!((l[0] - (4.5 + 3.0 * 11.0)).abs() < 1e-12);
    }

    #[test]
    fn a_json_case_resolves_like_toml() {
        let c = Catalog::builtin();
        let e: Entry = serde_json::from_str(
            r#"{"name":"x","presets":["physical"],"reference":"takeoff","stop":5.0,
                "faults":[{"time":3.0,"rotor":1,"loss":0.5}],"plant":{"seed":3,"F_max":3.0}}"#,
        )
        .unwrap();
        let s = c.resolve(&e).unwrap();
        assert_eq!(s.plant["seed"], Param::Int(3));
        assert_eq!(s.plant["F_max"], Param::Real(3.0));
        assert!(c.resolve(&Entry { faults: vec![Fault { rotor: 5, ..e.faults[0] }], ..e.clone() }).is_err());
    }

    #[test]
    fn raw_steps_and_ramps_add_to_any_reference() {
        let c = Catalog::builtin();
        let e: Entry = serde_json::from_str(
            r#"{"name":"raw","presets":["physical"],"reference":"circle","stop":20.0,
                "ref_steps":[{"at":0.0,"x":1.0},{"at":2.0,"y":-0.5,"psi":1.5}],
                "ref_ramps":[{"start":10.0,"duration":2.0,"z":-0.4,"x":2.0}]}"#,
        )
        .unwrap();
        let s = c.resolve(&e).unwrap();
        let base = s.reference.at(11.0);
        let r = s.reference_at(11.0);
        assert_eq!((r[0], r[1], r[2]), (base[0] + 1.0 + 1.0, base[1] - 0.5, base[2] - 0.2));
        assert_eq!(r[3..], base[3..], "no feed-forward");
        assert_eq!(s.reference_at(0.0)[0], 1.0, "at = 0: there from the start");
        assert_eq!(s.reference_at(2.0 - 1e-3)[1], 0.0);
        assert_eq!((s.reference_at(2.0)[1], s.psi_ref_at(2.0), s.psi_ref_at(1.999)), (-0.5, 1.5, 0.0));
        assert_eq!(s.reference_at(30.0)[2], 1.0 - 0.4);
        let mut v = vec![];
        s.script(2.0, &mut v);
        assert!(v.iter().any(|&(side, n, x)| side == Side::Controller && n == PSI_REF && x == Value::Real(1.5)));
        // psi_ref is scripted only when a raw addition moves it; none of the catalogue's own
        // entries without raw additions changes its inputs
        let plain = c.spec("scenario2_physical_mode2").unwrap();
        v.clear();
        plain.script(20.0, &mut v);
        assert!(!plain.sets_psi() && v.iter().all(|&(_, n, _)| n != PSI_REF));
        assert_eq!(plain.reference_at(20.0), plain.reference.at(20.0));
        let j = s.schedule(true).unwrap();
        let psi = j["inputs"].as_array().unwrap().iter().find(|i| i["name"] == PSI_REF).unwrap().clone();
        assert_eq!(psi["values"][2000], 1.5);
        assert!(plain.schedule(false).unwrap().get("ref_steps").is_none());
        for bad in [
            r#""ref_ramps":[{"start":1.0,"duration":0.0,"x":1.0}]"#,
            r#""ref_steps":[{"at":-1.0,"x":1.0}]"#,
            r#""ref_steps":[{"at":1.0,"w":1.0}]"#,
        ] {
            let text = format!(r#"{{"name":"bad","reference":"hold","stop":5.0,{bad}}}"#);
            let r = serde_json::from_str::<Entry>(&text).map_err(|e| e.to_string()).and_then(|e| c.resolve(&e));
            assert!(r.is_err(), "{bad}");
        }
    }
}
