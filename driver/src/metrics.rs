//! The metrics of a run, computed here and only here: for the demo table, the tests and
//! `quadsim batch`, and for the runs flown in fmpy through `quadsim metrics`
//! (python/quadftc_sim/metrics.py). Windows: experiments/catalog.toml.

use serde::Serialize;

use crate::catalog::{Bound, Spec};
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
    /// stable | unstable | lost | runs away; with land_after_fault: landed | crashed | airborne
    pub outcome: String,
}

impl Metrics {
    pub fn of_spec(spec: &Spec, tr: &Trace) -> Metrics {
        let w = &spec.windows;
        let t = &tr.time;
        let z = tr.col("z");
        let (x, y) = (tr.col("x"), tr.col("y"));
        let (phi, theta) = (tr.col("phi"), tr.col("theta"));
        let psi_dot = tr.col("psi_dot");
        let failed = tr.col("failed_rotor");
        let active = tr.col("ftc_active");
        let cmds = ["F_cmd_1", "F_cmd_2", "F_cmd_3", "F_cmd_4"].map(|c| tr.col(c));
        let levels = ["fault_level_1", "fault_level_2", "fault_level_3", "fault_level_4"].map(|c| tr.col(c));
        let tf = spec.fault_time().unwrap_or(f64::INFINITY);
        let t_settle = if tf.is_finite() { tf + w.settle } else { w.settle };
        let refs: Vec<[f64; 9]> = t.iter().map(|&ti| spec.reference_at(ti)).collect();
        let hx = |k: usize| ((x[k] - refs[k][0]).powi(2) + (y[k] - refs[k][1]).powi(2)).sqrt();
        let tilt = |k: usize| (phi[k].cos() * theta[k].cos()).clamp(-1.0, 1.0).acos().to_degrees();
        let mut m = Metrics {
            min_cmd: f64::INFINITY,
            max_cmd: f64::NEG_INFINITY,
            max_fault_level: f64::NEG_INFINITY,
            ..Default::default()
        };
        let stop = *t.last().unwrap_or(&0.0);
        let (mut n_rms, mut rms, mut n10, mut s10) = (0usize, 0.0, 0usize, 0.0);
        let mut last_bad = None;
        for k in 0..t.len() {
            for c in &cmds {
                m.min_cmd = m.min_cmd.min(c[k]);
                m.max_cmd = m.max_cmd.max(c[k]);
            }
            for l in &levels {
                m.max_fault_level = m.max_fault_level.max(l[k]);
            }
            if m.first_flag_time.is_none() && failed[k] != 0.0 {
                m.first_flag_time = Some(t[k]);
                m.first_flag_rotor = failed[k] as i32;
            }
            let zr = refs[k][2];
            if t[k] >= t_settle {
                m.max_alt_err_after_1s = m.max_alt_err_after_1s.max((z[k] - zr).abs());
            }
            if t[k] >= tf {
                if m.detection_time.is_none() && failed[k] != 0.0 {
                    m.detection_time = Some(t[k] - tf);
                    m.detected_rotor = failed[k] as i32;
                }
                if m.switch_time.is_none() && active[k] != 0.0 {
                    m.switch_time = Some(t[k] - tf);
                }
                m.max_alt_drop = m.max_alt_drop.max(zr - z[k]);
                if (z[k] - zr).abs() > w.recovery_band {
                    last_bad = Some(t[k]);
                }
                let e = hx(k);
                m.max_horiz_exc = m.max_horiz_exc.max(e);
                if t[k] <= tf + w.horiz_window {
                    rms += e * e;
                    n_rms += 1;
                    m.horiz_max_after_fault = m.horiz_max_after_fault.max(e);
                    if (z[k] - zr).abs() > w.lost_band {
                        m.lost = true;
                    }
                }
            }
            if t[k] >= w.tilt_from {
                m.max_tilt_deg = m.max_tilt_deg.max(tilt(k));
            }
            if t[k] >= stop - w.final_window {
                s10 += hx(k);
                n10 += 1;
            }
        }
        m.recovery_time = if tf.is_finite() { Some(last_bad.map_or(0.0, |tb| tb - tf)) } else { None };
        m.horiz_rms_after_fault = if n_rms > 0 { (rms / n_rms as f64).sqrt() } else { 0.0 };
        m.mean_horiz_err_last10 = if n10 > 0 { s10 / n10 as f64 } else { 0.0 };
        let mean = |a: f64, b: f64| {
            let (mut s, mut n) = (0.0, 0usize);
            for k in (0..t.len()).filter(|&k| t[k] >= a && t[k] < b) {
                s += psi_dot[k];
                n += 1;
            }
            s / n.max(1) as f64
        };
        m.final_yaw_rate = mean(stop - w.yaw_window, stop + 1.0);
        m.yaw_rate_prev = mean(stop - 2.0 * w.yaw_window, stop - w.yaw_window);
        let rotor = spec.rotor().map_or(0, |r| r as i32);
        m.detected = m.first_flag_rotor == rotor && rotor != 0 && m.first_flag_time.is_some_and(|f| f >= tf - 1e-9);
        m.false_alarm = m.first_flag_time.is_some() && !m.detected;
        let finite = tr.cols.iter().all(|c| c.iter().all(|v| v.is_finite()));
        m.crashed = tr.col("crashed").iter().any(|&c| c != 0.0);
        m.lost |= m.crashed || !finite;
        m.stable = finite
            && !m.crashed
            && (0..t.len())
                .filter(|&k| t[k] >= stop - w.final_window)
                .all(|k| (z[k] - refs[k][2]).abs() < w.stable_band);
        let last = t.len() - 1;
        m.impact_speed = tr.col("impact_speed")[last];
        m.final_tilt_deg = tilt(last);
        m.outcome = if spec.ctrl_flag("land_after_fault") {
            if m.crashed {
                "crashed"
            } else if tr.col("on_ground")[last] != 0.0 {
                "landed"
            } else {
                "airborne"
            }
        } else if m.lost {
            "lost"
        } else if m.mean_horiz_err_last10 > w.runaway {
            // DESIGN's "stable" and "lost" look at the altitude only; a vehicle that holds
            // altitude but ends far off its reference has not been held either.
            "runs away"
        } else if m.stable {
            "stable"
        } else {
            "unstable"
        }
        .into();
        m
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
