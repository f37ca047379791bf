//! Mode logic: healthy -> fault reported (flag set) -> fault handled (reconfigured).
//! "Reported" and "handled" are kept apart: with ftc_mode 0 a fault is reported and never
//! handled. The switch happens on the first tick the flag is set.

use serde::{Deserialize, Serialize};

use crate::config::{Config, Gains};
use crate::design::Design;
use crate::fdi::observe::Observed;
use crate::io::Event;
use crate::state::State;

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum FtcMode {
    /// No reconfiguration (diagnosis only).
    Off,
    /// The paper's eq. (56): yaw given up, the three remaining rotors hold thrust, roll, pitch.
    Paper,
    /// Physical FTC: the opposite rotor stopped, the vehicle spins, the thrust axis is steered.
    Spin,
}

impl FtcMode {
    pub fn from_int(i: i32) -> Self {
        match i {
            1 => FtcMode::Paper,
            2 => FtcMode::Spin,
            _ => FtcMode::Off,
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Mode {
    Healthy,
    /// (rotor 0..3)
    Reported(usize),
    Handled(usize),
    /// (rotor 0..3) a partial loss handled on four rotors (ftc_mode 2): the rotor is capped at
    /// what it still gives, yaw is given up first
    Partial(usize),
}

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Supervisor {
    pub mode: Mode,
    /// time of the switch [s]
    pub t_switch: f64,
}

impl Supervisor {
    pub fn new() -> Self {
        Supervisor { mode: Mode::Healthy, t_switch: f64::NAN }
    }

    /// A rotor was flagged at time t: report it, and handle it if the FTC mode reconfigures.
    pub fn on_flag(&mut self, rotor: usize, ftc: FtcMode, t: f64) {
        if self.mode != Mode::Healthy {
            return;
        }
        self.t_switch = t;
        self.mode = match ftc {
            FtcMode::Paper | FtcMode::Spin => Mode::Handled(rotor),
            FtcMode::Off => Mode::Reported(rotor),
        };
    }

    pub fn failed_rotor(&self) -> Option<usize> {
        match self.mode {
            Mode::Healthy => None,
            Mode::Reported(j) | Mode::Handled(j) | Mode::Partial(j) => Some(j),
        }
    }

    /// A rotor flagged with ftc_mode 2 whose remaining effectiveness can still hold the
    /// vehicle on four rotors: handled by the allocation, not by the spin mode.
    pub fn on_flag_partial(&mut self, rotor: usize, t: f64) {
        if self.mode == Mode::Healthy {
            self.t_switch = t;
            self.mode = Mode::Partial(rotor);
        }
    }

    /// From four-rotor mode to the spin mode (what remains cannot hold the vehicle).
    pub fn escalate(&mut self, t: f64) {
        if let Mode::Partial(j) = self.mode {
            self.t_switch = t;
            self.mode = Mode::Handled(j);
        }
    }

    pub fn partial(&self) -> Option<usize> {
        match self.mode {
            Mode::Partial(j) => Some(j),
            _ => None,
        }
    }

    pub fn reconfigured(&self) -> Option<usize> {
        match self.mode {
            Mode::Handled(j) => Some(j),
            _ => None,
        }
    }
}

impl Default for Supervisor {
    fn default() -> Self {
        Self::new()
    }
}

/// The spin mode entered from the four-rotor mode flies the failed rotor at this share of
/// what its estimated effectiveness leaves (`State::spin_extra`).
pub const SPIN_EXTRA_SHARE: f64 = 0.8;
/// ... if that effectiveness is at least this, and the four-rotor mode has flown for this long
/// [s] (the estimate has settled: eta_filter is 0.05 s).
pub const SPIN_EXTRA_ETA_MIN: f64 = 0.1;
pub const SPIN_EXTRA_SETTLE: f64 = 0.2;
/// ... and only as much as the pair lacks for this thrust over m g.
pub const SPIN_EXTRA_MARGIN: f64 = 1.3;
/// The spin mode entered with nothing known of the failed rotor commands it `spin_probe` F_max
/// (unmatched, its torque is eta spin_probe F_max L: for a 0.9 loss a twentieth of F_max L) for
/// this long [s] after the switch, ...
pub const SPIN_PROBE_WINDOW: f64 = 0.25;
/// ... reads the body's angular momentum from this time on (the rotors' lag, the spin-down of
/// the opposite rotor) to the window's last measurement (fdi::Probe) ...
pub const SPIN_PROBE_WAIT: f64 = 0.1;
/// ... and flies what the rotor gives (spin_extra) if its effectiveness reads at least this.
pub const SPIN_PROBE_ETA_MIN: f64 = 0.02;

/// A flagged rotor commanded above this share of F_max: the flag may be a plant whose F_max is
/// lower than the controller's (the log says so).
pub const NEAR_MAX: f64 = 0.85;

/// The supervise stage: the mode after this tick's flag (`flagged`) and, in the four-rotor
/// mode, whether four rotors still hold the vehicle; returns what the log reports.
pub fn supervise(
    cfg: &Config,
    d: &Design,
    s: &mut State,
    g: &Gains,
    obs: &Observed,
    flagged: Option<usize>,
    t: f64,
) -> Event {
    let mut event = Event::None;
    let pr = &g.partial;
    // Eq. (5)'s level past d_T with the torque estimate past total_level is a total loss (the
    // step residual does not overshoot: at long steps a total loss reads 0.95).
    let total_level = if obs.long_steps { 0.95 } else { pr.total_level };
    let reads_total = |level: f64, loe: f64| level > g.rule.d_t && loe >= total_level;
    if let Some(j) = flagged {
        // Eq. (5)'s level past d_T with the torque estimate past total_level: a total loss,
        // the spin mode at once (as before). Any other flag: four rotors first, rotor j
        // capped at what the estimate says is left; the injection estimate overshoots a step
        // (up to 1.5 x within ~10 ms, settled in ~35 ms), so the spin mode waits until the
        // low-passed estimate has said for n_escalate ticks that four rotors cannot hold.
        // The step residual does not overshoot: there a total loss reads 0.95.
        let total = reads_total(s.indicators.level[j], obs.loe[j]);
        if d.regime.partial_on && !total {
            s.eta = (1.0 - obs.loe[j]).clamp(pr.eta_min.clamp(0.0, 1.0), 1.0);
            s.supervisor.on_flag_partial(j, t);
        } else {
            s.supervisor.on_flag(j, cfg.ftc, t);
            s.probe.armed = true;
        }
        let cmd = s.cmd_prev[j];
        event = Event::Detected {
            rotor: j,
            level: s.indicators.level[j],
            reconfigured: s.supervisor.reconfigured().is_some(),
            four_rotor: s.supervisor.partial().is_some(),
            near_max: (cfg.thrust_limits && cmd >= NEAR_MAX * cfg.f_max).then_some((cmd, cfg.f_max)),
        };
    }
    if let Some(j) = s.supervisor.partial() {
        let total = reads_total(s.indicators.level[j], obs.loe[j]);
        if let Some(ev) = four_rotor(cfg, d, s, g, obs.loe[j], j, total, t) {
            event = ev;
        }
    }
    event
}

/// The four-rotor mode: the effectiveness estimate low-passed, and the spin mode when four
/// rotors cannot hold the vehicle or the loss reads total (`total`).
fn four_rotor(
    cfg: &Config,
    d: &Design,
    s: &mut State,
    g: &Gains,
    loe: f64,
    j: usize,
    total: bool,
    t: f64,
) -> Option<Event> {
    let (pr, ts) = (&g.partial, cfg.ts);
    let eta = (1.0 - loe).clamp(0.0, 1.0);
    s.eta += (eta - s.eta) * (ts / pr.eta_filter.max(ts)).min(1.0);
    s.escalate_count = if State::holds(cfg, g, s.eta) { 0 } else { s.escalate_count.saturating_add(1) };
    // The rule of the flag still applies: eq. (5)'s level past d_T with the torque estimate
    // past total_level is a total loss (a flag a tick or two early reads it still rising).
    if !(total || s.escalate_count >= pr.n_escalate) {
        return None;
    }
    // What four rotors cannot hold, the spin mode flies with what is left of the
    // failed rotor (matched by its opposite, so the two give no torque about their
    // axis), a share of the estimate kept for its error; none after a total loss.
    // The estimate counts only once it has settled (a 0.93 loss escalated at once
    // read 0.84: the failed rotor then gave half what its opposite matched).
    let settled = t - s.supervisor.t_switch >= SPIN_EXTRA_SETTLE;
    s.spin_extra = if total || !settled || cfg.ftc != FtcMode::Spin || !cfg.thrust_limits || s.eta < SPIN_EXTRA_ETA_MIN
    {
        0.0
    } else {
        d.extra_thrust(cfg.f_max, s.eta)
    };
    // Nothing settled is known of the rotor (or it reads under a tenth): the spin mode
    // probes it. A settled estimate read as total later (a 0.6 loss flown 11 s on
    // four rotors read so for a tick) is not probed: that rotor gives a lot.
    s.probe.armed = !settled || s.eta < SPIN_EXTRA_ETA_MIN;
    s.supervisor.escalate(t);
    Some(Event::Escalated { rotor: j, eta: s.eta })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reports_always_handles_only_with_reconfiguration() {
        let mut s = Supervisor::new();
        s.on_flag(1, FtcMode::Off, 14.0);
        assert_eq!((s.failed_rotor(), s.reconfigured()), (Some(1), None));
        let mut s = Supervisor::new();
        s.on_flag(2, FtcMode::Paper, 14.0);
        s.on_flag(0, FtcMode::Paper, 15.0);
        assert_eq!((s.failed_rotor(), s.reconfigured(), s.t_switch), (Some(2), Some(2), 14.0));
    }

    mod stage {
        use super::super::*;
        use crate::testing;
        use nalgebra::Vector4;

        fn observed(loe: Vector4<f64>) -> Observed {
            testing::observed(loe, Vector4::repeat(1.6))
        }

        #[test]
        fn a_flag_read_as_total_switches_to_the_spin_mode_any_other_to_four_rotors() {
            let cfg = testing::config();
            let (g, d) = (testing::gains(&cfg), testing::design());
            let mut s = State::new(&cfg, &g, &testing::hover());
            s.indicators.level[2] = 0.5;
            let ev = supervise(&cfg, d, &mut s, &g, &observed(Vector4::new(0.0, 0.0, 0.4, 0.0)), Some(2), 1.0);
            assert_eq!(
                ev,
                Event::Detected { rotor: 2, level: 0.5, reconfigured: false, four_rotor: true, near_max: None }
            );
            assert_eq!(s.supervisor.partial(), Some(2));
            assert!((s.eta - 0.6).abs() < 1e-12 && !s.probe.armed);
            // eq. (5)'s level past d_T and the torque estimate past total_level: a total loss
            let mut s = State::new(&cfg, &g, &testing::hover());
            s.indicators.level[0] = 0.9;
            let ev = supervise(&cfg, d, &mut s, &g, &observed(Vector4::new(1.3, 0.0, 0.0, 0.0)), Some(0), 1.0);
            assert_eq!(
                ev,
                Event::Detected { rotor: 0, level: 0.9, reconfigured: true, four_rotor: false, near_max: None }
            );
            assert_eq!(s.supervisor.reconfigured(), Some(0));
            assert!(s.probe.armed); // a rotor commanded near F_max when flagged: the log can name an F_max mismatch
            let mut s = State::new(&cfg, &g, &testing::hover());
            (s.indicators.level[0], s.cmd_prev[0]) = (0.9, 0.9 * cfg.f_max);
            let ev = supervise(&cfg, d, &mut s, &g, &observed(Vector4::new(1.3, 0.0, 0.0, 0.0)), Some(0), 1.0);
            assert!(
                matches!(ev, Event::Detected { near_max: Some((c, f)), .. } if c == 0.9 * cfg.f_max && f == cfg.f_max)
            );
        }

        #[test]
        fn four_rotors_that_cannot_hold_escalate_after_n_escalate_ticks() {
            let cfg = testing::config();
            let (g, d) = (testing::gains(&cfg), testing::design());
            let mut s = State::new(&cfg, &g, &testing::hover());
            s.indicators.level[1] = 0.5;
            let obs = observed(Vector4::new(0.0, 0.9, 0.0, 0.0));
            supervise(&cfg, d, &mut s, &g, &obs, Some(1), 1.0);
            for k in 2..g.partial.n_escalate {
                assert_eq!(supervise(&cfg, d, &mut s, &g, &obs, None, 1.0), Event::None, "tick {k}");
            }
            let ev = supervise(&cfg, d, &mut s, &g, &obs, None, 1.0);
            assert!(matches!(ev, Event::Escalated { rotor: 1, .. }), "{ev:?}");
            // escalated at once, nothing settled is known of the rotor: no extra thrust, a probe
            assert_eq!((s.supervisor.reconfigured(), s.spin_extra, s.probe.armed), (Some(1), 0.0, true));
        }
    }
}
