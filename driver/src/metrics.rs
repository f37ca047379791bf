//! The metrics of a run, computed here and only here: for the demo table, the tests and
//! `quadsim batch`, and for the runs flown in fmpy through `quadsim metrics`
//! (python/quadftc_sim/metrics.py). Windows: experiments/catalog.toml.

use serde::Serialize;

use crate::catalog::{Bound, Spec, Windows};
use crate::Trace;

/// The outputs the metrics read (`quadsim metrics --columns`).
pub const COLUMNS: [&str; 19] = [
    "z",
    "x",
    "y",
    "phi",
    "theta",
    "psi_dot",
    "failed_rotor",
    "ftc_active",
    "F_cmd_1",
    "F_cmd_2",
    "F_cmd_3",
    "F_cmd_4",
    "fault_level_1",
    "fault_level_2",
    "fault_level_3",
    "fault_level_4",
    "crashed",
    "impact_speed",
    "on_ground",
];

/// The numbers a user looks at first. Times are seconds after the fault; None: it never happened.
#[derive(Clone, Debug, Default, Serialize)]
pub struct Metrics {
    /// the first flag at or after the fault, and its rotor (0: none)
    pub detection_time: Option<f64>,
    pub detected_rotor: i32,
    pub switch_time: Option<f64>,
    /// the first flag of the run (absolute time) and its rotor
    pub first_flag_time: Option<f64>,
    pub first_flag_rotor: i32,
    /// the first flag is the failed rotor, at or after the fault
    pub detected: bool,
    /// a flag before the fault, on another rotor, or without a rotor loss
    pub false_alarm: bool,
    pub max_alt_drop: f64,
    /// from `settle` after the fault (after the start when there is none)
    pub max_alt_err_after_1s: f64,
    pub recovery_time: Option<f64>,
    pub max_tilt_deg: f64,
    pub final_tilt_deg: f64,
    pub max_horiz_exc: f64,
    pub mean_horiz_err_last10: f64,
    pub horiz_rms_after_fault: f64,
    pub horiz_max_after_fault: f64,
    pub final_yaw_rate: f64,
    pub yaw_rate_prev: f64,
    pub max_fault_level: f64,
    pub stable: bool,
    pub lost: bool,
    pub crashed: bool,
    pub impact_speed: f64,
    pub min_cmd: f64,
    pub max_cmd: f64,
    /// stable | unstable | lost | runs away; with land_after_fault, or a reference that ends at
    /// the ground (a landing asked for): landed | crashed | airborne
    pub outcome: String,
}

/// The columns and the reference of one run, and the windows' times (absolute).
struct Run<'a> {
    t: &'a [f64],
    z: &'a [f64],
    x: &'a [f64],
    y: &'a [f64],
    phi: &'a [f64],
    theta: &'a [f64],
    failed: &'a [f64],
    active: &'a [f64],
    cmds: [&'a [f64]; 4],
    levels: [&'a [f64]; 4],
    refs: Vec<[f64; 9]>,
    /// the fault's time (infinite without one), the start of the settled window, the last time
    tf: f64,
    t_settle: f64,
    stop: f64,
    /// from this time to the end the reference's altitude is at or below the ground: a landing
    /// asked for (infinite without one)
    t_land: f64,
}

impl<'a> Run<'a> {
    fn new(spec: &Spec, tr: &'a Trace) -> Run<'a> {
        let t = tr.time.as_slice();
        let tf = spec.fault_time().unwrap_or(f64::INFINITY);
        let settle = spec.windows.settle;
        let refs: Vec<[f64; 9]> = t.iter().map(|&ti| spec.reference_at(ti)).collect();
        let grounded = refs.iter().rev().take_while(|r| r[2] <= 0.0).count();
        let t_land = if grounded > 0 { t[t.len() - grounded] } else { f64::INFINITY };
        Run {
            t,
            z: tr.col("z"),
            x: tr.col("x"),
            y: tr.col("y"),
            phi: tr.col("phi"),
            theta: tr.col("theta"),
            failed: tr.col("failed_rotor"),
            active: tr.col("ftc_active"),
            cmds: ["F_cmd_1", "F_cmd_2", "F_cmd_3", "F_cmd_4"].map(|c| tr.col(c)),
            levels: ["fault_level_1", "fault_level_2", "fault_level_3", "fault_level_4"].map(|c| tr.col(c)),
            refs,
            tf,
            t_settle: if tf.is_finite() { tf + settle } else { settle },
            stop: *t.last().unwrap_or(&0.0),
            t_land,
        }
    }

    /// The horizontal distance from the reference at sample k.
    fn horiz(&self, k: usize) -> f64 {
        ((self.x[k] - self.refs[k][0]).powi(2) + (self.y[k] - self.refs[k][1]).powi(2)).sqrt()
    }

    /// The tilt of the thrust axis from the vertical at sample k (degrees).
    fn tilt(&self, k: usize) -> f64 {
        (self.phi[k].cos() * self.theta[k].cos()).clamp(-1.0, 1.0).acos().to_degrees()
    }

    /// The altitude error at sample k.
    fn alt_err(&self, k: usize) -> f64 {
        self.z[k] - self.refs[k][2]
    }
}

/// The sums one pass over the samples leaves for the means (horizontal RMS over the window
/// after the fault, mean horizontal error over the final window) and the last time the altitude
/// left the recovery band.
#[derive(Default)]
struct Sums {
    n_rms: usize,
    rms: f64,
    n_final: usize,
    final_err: f64,
    last_bad: Option<f64>,
}

impl Metrics {
    pub fn of_spec(spec: &Spec, tr: &Trace) -> Metrics {
        let run = Run::new(spec, tr);
        let mut m = Metrics {
            min_cmd: f64::INFINITY,
            max_cmd: f64::NEG_INFINITY,
            max_fault_level: f64::NEG_INFINITY,
            ..Default::default()
        };
        let mut sums = Sums::default();
        for k in 0..run.t.len() {
            m.sample(&run, &spec.windows, k, &mut sums);
        }
        m.summarize(spec, tr, &run, &sums);
        m
    }

    /// What sample k adds to the extremes, the first events and the sums.
    fn sample(&mut self, r: &Run, w: &Windows, k: usize, sums: &mut Sums) {
        let (t, failed) = (r.t[k], r.failed[k]);
        for c in &r.cmds {
            self.min_cmd = self.min_cmd.min(c[k]);
            self.max_cmd = self.max_cmd.max(c[k]);
        }
        for l in &r.levels {
            self.max_fault_level = self.max_fault_level.max(l[k]);
        }
        if self.first_flag_time.is_none() && failed != 0.0 {
            self.first_flag_time = Some(t);
            self.first_flag_rotor = failed as i32;
        }
        if t >= r.t_settle {
            self.max_alt_err_after_1s = self.max_alt_err_after_1s.max(r.alt_err(k).abs());
        }
        if t >= r.tf {
            self.after_fault(r, w, k, sums);
        }
        if t >= w.tilt_from {
            self.max_tilt_deg = self.max_tilt_deg.max(r.tilt(k));
        }
        if t >= r.stop - w.final_window {
            sums.final_err += r.horiz(k);
            sums.n_final += 1;
        }
    }

    /// What sample k, at or after the fault, adds.
    fn after_fault(&mut self, r: &Run, w: &Windows, k: usize, sums: &mut Sums) {
        let (t, tf) = (r.t[k], r.tf);
        if self.detection_time.is_none() && r.failed[k] != 0.0 {
            self.detection_time = Some(t - tf);
            self.detected_rotor = r.failed[k] as i32;
        }
        if self.switch_time.is_none() && r.active[k] != 0.0 {
            self.switch_time = Some(t - tf);
        }
        self.max_alt_drop = self.max_alt_drop.max(r.refs[k][2] - r.z[k]);
        if r.alt_err(k).abs() > w.recovery_band {
            sums.last_bad = Some(t);
        }
        let e = r.horiz(k);
        self.max_horiz_exc = self.max_horiz_exc.max(e);
        if t <= tf + w.horiz_window {
            sums.rms += e * e;
            sums.n_rms += 1;
            self.horiz_max_after_fault = self.horiz_max_after_fault.max(e);
            // A landing asked for is flown down at the shaper's sink rate, not at once: from
            // then on its altitude error is the descent still to come, and a landing is judged
            // by its touchdown (crashed) and where it ends (outcome).
            if t < r.t_land && r.alt_err(k).abs() > w.lost_band {
                self.lost = true;
            }
        }
    }

    /// The means, the detection, the run's end and its outcome, after the pass.
    fn summarize(&mut self, spec: &Spec, tr: &Trace, r: &Run, sums: &Sums) {
        let (w, t, tf, stop) = (&spec.windows, r.t, r.tf, r.stop);
        self.recovery_time = if tf.is_finite() { Some(sums.last_bad.map_or(0.0, |tb| tb - tf)) } else { None };
        self.horiz_rms_after_fault = if sums.n_rms > 0 { (sums.rms / sums.n_rms as f64).sqrt() } else { 0.0 };
        self.mean_horiz_err_last10 = if sums.n_final > 0 { sums.final_err / sums.n_final as f64 } else { 0.0 };
        let psi_dot = tr.col("psi_dot");
        let mean = |a: f64, b: f64| {
            let (mut s, mut n) = (0.0, 0usize);
            for k in (0..t.len()).filter(|&k| t[k] >= a && t[k] < b) {
                s += psi_dot[k];
                n += 1;
            }
            s / n.max(1) as f64
        };
        self.final_yaw_rate = mean(stop - w.yaw_window, stop + 1.0);
        self.yaw_rate_prev = mean(stop - 2.0 * w.yaw_window, stop - w.yaw_window);
        let rotor = spec.rotor().map_or(0, |r| r as i32);
        self.detected =
            self.first_flag_rotor == rotor && rotor != 0 && self.first_flag_time.is_some_and(|f| f >= tf - 1e-9);
        self.false_alarm = self.first_flag_time.is_some() && !self.detected;
        let finite = tr.cols.iter().all(|c| c.iter().all(|v| v.is_finite()));
        self.crashed = tr.col("crashed").iter().any(|&c| c != 0.0);
        self.lost |= self.crashed || !finite;
        self.stable = finite
            && !self.crashed
            && (0..t.len()).filter(|&k| t[k] >= stop - w.final_window).all(|k| r.alt_err(k).abs() < w.stable_band);
        let last = t.len() - 1;
        self.impact_speed = tr.col("impact_speed")[last];
        self.final_tilt_deg = r.tilt(last);
        // At the ground: resting on it, or within the stable band of it (a vehicle whose rotors
        // still turn after a landing asked for touches it and lifts by millimetres).
        let grounded = tr.col("on_ground")[last] != 0.0 || r.z[last] < w.stable_band;
        self.outcome = self.outcome_of(spec, r.t_land.is_finite(), grounded).into();
    }

    fn outcome_of(&self, spec: &Spec, landing: bool, grounded: bool) -> &'static str {
        if spec.ctrl_flag("land_after_fault") || landing {
            if self.crashed {
                "crashed"
            } else if grounded {
                "landed"
            } else {
                "airborne"
            }
        } else if self.lost {
            "lost"
        } else if self.mean_horiz_err_last10 > spec.windows.runaway {
            // DESIGN's "stable" and "lost" look at the altitude only; a vehicle that holds
            // altitude but ends far off its reference has not been held either.
            "runs away"
        } else if self.stable {
            "stable"
        } else {
            "unstable"
        }
    }

    /// The metrics as JSON (None and non-finite numbers become null).
    pub fn to_json(&self) -> serde_json::Value {
        serde_json::to_value(self).expect("metrics serialize")
    }
}

/// The bounds of `spec` that `m` violates, one message each (empty: all hold).
pub fn violations(spec: &Spec, m: &Metrics) -> Vec<String> {
    let j = m.to_json();
    let mut out = vec![];
    for (name, b) in &spec.bounds {
        let Some(v) = j.get(name) else {
            out.push(format!("{}: no metric {name}", spec.name));
            continue;
        };
        let ok = match b {
            Bound::Flag(f) => v.as_bool() == Some(*f),
            Bound::Int(i) => v.as_f64() == Some(*i as f64),
            Bound::Text(s) => v.as_str() == Some(s.as_str()),
            Bound::Range { min, max } => {
                v.as_f64().is_some_and(|x| min.is_none_or(|a| x >= a) && max.is_none_or(|b| x <= b))
            }
        };
        if !ok {
            out.push(format!("{}: {name} = {v}, bound {b:?}", spec.name));
        }
    }
    out
}
