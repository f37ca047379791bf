//! The diagnose stage: which rotor a tick flags, by eq. (5)'s indicators or by the partial-loss
//! rule on the torque estimate.

use super::observe::Observed;
use super::IndicatorRule;
use crate::config::{Gains, PartialRule, PARTIAL_CONFIRM_STEPS};
use crate::design::Design;
use crate::io::Event;
use crate::state::State;

/// Beyond these a reading is not a rotor's loss, which is at most its whole thrust (1), plus
/// the estimates' transient overshoot: at real total losses eq. (5)'s level reads up to 1.15 at
/// the flag and the torque estimate up to 1.65 (2 ms steps; 300 campaign flights of seeds 3
/// and 4). A wiring or model error reads so (angles fed in degrees: 1275).
pub const LEVEL_PLAUSIBLE: f64 = 1.8;
pub const LOE_PLAUSIBLE: f64 = 2.5;
/// After an implausible reading no rotor is flagged for this long [s]: the transient that
/// gave it passes through the thresholds on its way up and down.
pub const IMPLAUSIBLE_HOLD: f64 = 0.2;
/// Near the ground (observe::GROUND_BAND) a rotor is flagged only once its reading has lasted
/// this long [s]: a contact's transient is shorter, a loss lasts.
pub const GROUND_CONFIRM: f64 = 0.05;

/// The rotor flagged at this tick, if any (`fresh`: a new measurement, `t` the time since the
/// start), and the first implausible reading of the run (Event::Inconsistent).
pub fn diagnose(
    cfg: &crate::Config,
    d: &Design,
    s: &mut State,
    g: &Gains,
    obs: &Observed,
    fresh: bool,
    t: f64,
) -> (Option<usize>, Event) {
    // Resting on the ground the readings are the ground's reaction (observe::REST_RATE): neither
    // a loss nor a wiring error.
    let judged = fresh && s.indicators.failed.is_none() && !obs.resting;
    // Near the ground a reading beyond a rotor's loss is the contact's reaction, not the model's
    // or the wiring's: it is neither reported nor holds every flag (a rotor lost on the ground
    // tips the vehicle over its legs: the hold let it roll over before the flag); only the
    // rotor that reads it is set aside (flag).
    let event = if judged && !obs.near_ground { implausible(s, g, obs, t) } else { Event::None };
    // Inputs in the wrong units or frame (plausibility) make every reading meaningless: no flag.
    let miswired = s.plausibility.raised & crate::plausibility::MISWIRED != 0;
    let held = miswired || obs.resting || s.implausible_at.is_some_and(|t0| t - t0 < IMPLAUSIBLE_HOLD);
    (if held { hold(s, g, obs, fresh) } else { flag(cfg, d, s, g, obs, fresh) }, event)
}

/// Records a reading beyond LEVEL_PLAUSIBLE or LOE_PLAUSIBLE at a fresh measurement (between
/// two the estimates run on a held one: at long steps eq. 5's level swings past 1.8 within a
/// healthy step, so there only the torque estimate, from the step residual, is judged); the
/// run's first is reported.
fn implausible(s: &mut State, g: &Gains, obs: &Observed, t: f64) -> Event {
    let Some(j) = (0..4).find(|&i| beyond(g, obs, i)) else {
        return Event::None;
    };
    let level = |i: usize| obs.f_o[i] / obs.f_prod[i].max(g.rule.cmd_floor);
    let first = s.implausible_at.is_none();
    s.implausible_at = Some(t);
    if first {
        Event::Inconsistent { rotor: j, level: level(j), loe: obs.loe[j] }
    } else {
        Event::None
    }
}

/// Whether rotor `i` reads beyond what a rotor can lose (LEVEL_PLAUSIBLE, LOE_PLAUSIBLE).
fn beyond(g: &Gains, obs: &Observed, i: usize) -> bool {
    let level = obs.f_o[i] / obs.f_prod[i].max(g.rule.cmd_floor);
    (!obs.long_steps && level > LEVEL_PLAUSIBLE) || obs.loe[i] > LOE_PLAUSIBLE
}

/// While an implausible reading is recent: the levels are updated, but nothing is counted.
fn hold(s: &mut State, g: &Gains, obs: &Observed, fresh: bool) -> Option<usize> {
    s.indicators.update(&g.rule, &obs.f_o, &obs.f_prod, &[false; 4], fresh, &[false; 4]);
    s.indicators.count = [0; 4];
    s.indicators.fresh = [0; 4];
    s.partial_count = [0; 4];
    None
}

/// The rotor flagged at this tick by eq. (5) or the partial-loss rule.
fn flag(cfg: &crate::Config, d: &Design, s: &mut State, g: &Gains, obs: &Observed, fresh: bool) -> Option<usize> {
    let at_max: [bool; 4] =
        if cfg.thrust_limits { s.cmd_prev.map(|f| f >= d.regime.at_max).into() } else { [false; 4] };
    let pr = &g.partial;
    let partial_on = d.regime.partial_on;
    // At long communication steps eq. (5)'s levels swing with a manoeuvre (the observer
    // corrects with held measurements), and with a lag the model lacks they swing at any
    // step: in the physical FTC a flag needs the same rotor's torque estimate above the
    // partial-loss level.
    let mut allow: [bool; 4] =
        if obs.long_steps || partial_on { obs.loe.map(|l| l > pr.level).into() } else { [true; 4] };
    // Near the ground a rotor reading beyond its loss reads the contact (diagnose): not it.
    let aside: [bool; 4] = std::array::from_fn(|i| obs.near_ground && beyond(g, obs, i));
    for i in 0..4 {
        allow[i] &= !aside[i];
    }
    // Near the ground a contact's reaction reads as a loss for a few ticks (GROUND_BAND): a
    // flag there needs the reading to last GROUND_CONFIRM.
    let ground_ticks = if obs.near_ground { (GROUND_CONFIRM / cfg.ts).ceil() as u32 } else { 0 };
    let rule = IndicatorRule { n_trigger: g.rule.n_trigger.max(ground_ticks), ..g.rule };
    let mut flagged = s.indicators.update(&rule, &obs.f_o, &obs.f_prod, &at_max, fresh, &allow);
    if partial_on && flagged.is_none() && s.indicators.failed.is_none() {
        if let Some(j) = partial_rule(s, pr, obs, fresh, ground_ticks, &aside) {
            s.indicators.force_flag(j);
            flagged = Some(j);
        }
    }
    flagged
}

/// Partial losses: the rotor whose torque estimate has been above its level for n_ticks (the
/// largest estimate of those).
fn partial_rule(
    s: &mut State,
    pr: &PartialRule,
    obs: &Observed,
    fresh: bool,
    ground_ticks: u32,
    aside: &[bool; 4],
) -> Option<usize> {
    let (loe, long_steps) = (&obs.loe, obs.long_steps);
    let mut best: Option<usize> = None;
    // At long steps the estimate changes only with a fresh measurement, one residual per
    // step: the count is of consecutive fresh measurements above the level, at least two
    // (a failure persists; one step's residual of a manoeuvre does not).
    let need =
        if long_steps { pr.n_ticks.div_ceil(s.last_step_ticks.max(1)).max(PARTIAL_CONFIRM_STEPS) } else { pr.n_ticks };
    let need = need.max(ground_ticks.div_ceil(if long_steps { s.last_step_ticks.max(1) } else { 1 }));
    for i in 0..4 {
        if !long_steps || fresh {
            s.partial_count[i] = if loe[i] > pr.level && !aside[i] { s.partial_count[i].saturating_add(1) } else { 0 };
        }
        if s.partial_count[i] >= need && best.is_none_or(|b| loe[i] > loe[b]) {
            best = Some(i);
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing;
    use crate::Config;
    use nalgebra::Vector4;

    fn observed(loe: Vector4<f64>, f_prod: Vector4<f64>) -> Observed {
        testing::observed(loe, f_prod)
    }

    #[test]
    fn a_torque_estimate_above_the_partial_level_for_n_ticks_flags_its_rotor() {
        let cfg = testing::config();
        let (g, d) = (testing::gains(&cfg), testing::design());
        let mut s = State::new(&cfg, &g, &testing::hover());
        let obs = observed(Vector4::new(0.0, 0.5, 0.0, 0.0), s.f_prod);
        for k in 1..g.partial.n_ticks {
            assert_eq!(diagnose(&cfg, d, &mut s, &g, &obs, true, 0.0).0, None, "tick {k}");
        }
        // a tick below the level starts the count again
        let low = observed(Vector4::new(0.0, 0.2, 0.0, 0.0), s.f_prod);
        assert_eq!(diagnose(&cfg, d, &mut s, &g, &low, true, 0.0).0, None);
        for _ in 1..g.partial.n_ticks {
            assert_eq!(diagnose(&cfg, d, &mut s, &g, &obs, true, 0.0).0, None);
        }
        assert_eq!(diagnose(&cfg, d, &mut s, &g, &obs, true, 0.0).0, Some(1));
        assert_eq!((s.indicators.failed, s.indicators.flag), (Some(1), [false, true, false, false]));
    }

    #[test]
    fn near_the_ground_a_reading_flags_only_once_it_lasts_ground_confirm() {
        let cfg = testing::config();
        let (g, d) = (testing::gains(&cfg), testing::design());
        let n = (GROUND_CONFIRM / cfg.ts).ceil() as usize;
        assert!(n > g.rule.n_trigger as usize && n > g.partial.n_ticks as usize);
        let mut s = State::new(&cfg, &g, &testing::hover());
        let mut lost = observed(Vector4::new(0.0, 0.0, 0.9, 0.0), s.f_prod);
        lost.f_o[2] = 0.9 * s.f_prod[2];
        // in the air the same reading flags within n_trigger ticks
        let mut air = State::new(&cfg, &g, &testing::hover());
        assert_eq!((0..n).find_map(|_| diagnose(&cfg, d, &mut air, &g, &lost, true, 0.0).0), Some(2));
        // at the ground a contact's transient, n - 1 ticks long, flags nothing
        let (mut ground, calm) = (lost, observed(Vector4::zeros(), s.f_prod));
        ground.near_ground = true;
        let calm_ground = Observed { near_ground: true, ..calm };
        for _ in 0..3 {
            for k in 1..n {
                assert_eq!(diagnose(&cfg, d, &mut s, &g, &ground, true, 0.0).0, None, "tick {k}");
            }
            assert_eq!(diagnose(&cfg, d, &mut s, &g, &calm_ground, true, 0.0).0, None);
        }
        // a loss lasts: its n-th tick flags it
        for _ in 1..n {
            assert_eq!(diagnose(&cfg, d, &mut s, &g, &ground, true, 0.0).0, None);
        }
        assert_eq!(diagnose(&cfg, d, &mut s, &g, &ground, true, 0.0).0, Some(2));
    }

    #[test]
    fn resting_on_the_ground_no_reading_flags_or_is_reported_however_long_it_lasts() {
        let cfg = testing::config();
        let (g, d) = (testing::gains(&cfg), testing::design());
        let mut s = State::new(&cfg, &g, &testing::hover());
        // a contact's reading, past d_T and past the plausibility bound, for a second
        let mut contact = observed(Vector4::new(0.0, 0.0, 0.9, 0.0), s.f_prod);
        contact.f_o[2] = 2.5 * s.f_prod[2];
        let resting = Observed { near_ground: true, resting: true, ..contact };
        for k in 0..1000 {
            assert_eq!(diagnose(&cfg, d, &mut s, &g, &resting, true, k as f64 * 1e-3), (None, Event::None), "tick {k}");
        }
        assert_eq!((s.implausible_at, s.indicators.count), (None, [0; 4]));
        // free of the ground the same (plausible) loss flags as in the air
        let mut lost = resting;
        lost.f_o[2] = 0.9 * s.f_prod[2];
        let free = Observed { near_ground: false, resting: false, ..lost };
        assert_eq!(diagnose(&cfg, d, &mut s, &g, &free, true, 1.0).0, Some(2));
    }

    #[test]
    fn near_the_ground_a_reading_beyond_a_loss_sets_its_rotor_aside_and_holds_no_other() {
        // a rotor lost before take-off tips the vehicle over its legs: the opposite rotor's
        // torque estimate reads the contact (3.75), the lost rotor its loss
        let cfg = testing::config();
        let (g, d) = (testing::gains(&cfg), testing::design());
        let n = (GROUND_CONFIRM / cfg.ts).ceil() as usize;
        let mut s = State::new(&cfg, &g, &testing::hover());
        let mut tipping = observed(Vector4::new(0.0, 1.0, 0.0, 3.75), s.f_prod);
        tipping.f_o[1] = 0.95 * s.f_prod[1];
        tipping.near_ground = true;
        let flags: Vec<_> = (0..n).map(|k| diagnose(&cfg, d, &mut s, &g, &tipping, true, k as f64 * 1e-3)).collect();
        assert!(flags.iter().all(|&(_, ev)| ev == Event::None), "not reported: {flags:?}");
        assert_eq!(s.implausible_at, None);
        assert_eq!(flags.iter().find_map(|&(f, _)| f), Some(1), "the lost rotor, once it lasted GROUND_CONFIRM");
        // in the air the same reading is an inconsistency that holds every flag
        let mut air = State::new(&cfg, &g, &testing::hover());
        let free = Observed { near_ground: false, ..tipping };
        let (flag, ev) = diagnose(&cfg, d, &mut air, &g, &free, true, 0.0);
        assert!(flag.is_none() && matches!(ev, Event::Inconsistent { rotor: 3, .. }), "{ev:?}");
    }

    #[test]
    fn without_partial_losses_only_eq_5_flags() {
        let cfg = Config { partial_losses: false, ..testing::config() };
        let g = testing::gains(&cfg);
        // (partial_losses only sets the regime)
        let mut d = testing::design().clone();
        d.regime.partial_on = false;
        let mut s = State::new(&cfg, &g, &testing::hover());
        let obs = observed(Vector4::new(0.0, 0.5, 0.0, 0.0), s.f_prod);
        for _ in 0..2 * g.partial.n_ticks {
            assert_eq!(diagnose(&cfg, &d, &mut s, &g, &obs, true, 0.0).0, None);
        }
        // eq. (5): the lost thrust over the modelled one past d_T
        let mut lost = obs;
        lost.f_o[2] = 0.9 * s.f_prod[2];
        assert_eq!(diagnose(&cfg, &d, &mut s, &g, &lost, true, 0.0).0, Some(2));
    }

    #[test]
    fn a_reading_beyond_what_a_rotor_can_lose_is_an_inconsistency_not_a_flag() {
        let cfg = testing::config();
        let (g, d) = (testing::gains(&cfg), testing::design());
        let mut s = State::new(&cfg, &g, &testing::hover());
        // eq. (5)'s level 2.05 on rotor 2 (a raw reference step read so before shaping)
        let mut obs = observed(Vector4::new(0.0, 0.9, 0.0, 0.0), s.f_prod);
        obs.f_o[1] = 2.05 * s.f_prod[1];
        let (flag, ev) = diagnose(&cfg, d, &mut s, &g, &obs, true, 1.0);
        assert_eq!(flag, None);
        assert!(matches!(ev, Event::Inconsistent { rotor: 1, level, .. } if (level - 2.05).abs() < 1e-9), "{ev:?}");
        // reported once; for IMPLAUSIBLE_HOLD no rotor is flagged, even by a plausible reading
        let plausible = observed(Vector4::new(0.0, 0.9, 0.0, 0.0), s.f_prod);
        let mut lost = plausible;
        lost.f_o[1] = 0.9 * s.f_prod[1];
        assert_eq!(diagnose(&cfg, d, &mut s, &g, &obs, true, 1.001), (None, Event::None));
        for k in 0..190 {
            let t = 1.01 + k as f64 * 1e-3;
            assert_eq!(diagnose(&cfg, d, &mut s, &g, &lost, true, t), (None, Event::None), "t = {t}");
        }
        // after it, a reading within bounds flags as before
        let mut flagged = None;
        for k in 0..20 {
            flagged = flagged.or(diagnose(&cfg, d, &mut s, &g, &lost, true, 1.21 + k as f64 * 1e-3).0);
        }
        assert_eq!(flagged, Some(1));
        // the torque estimate's bound
        let mut s = State::new(&cfg, &g, &testing::hover());
        let big = observed(Vector4::new(0.0, 0.0, 3.0, 0.0), s.f_prod);
        assert!(matches!(diagnose(&cfg, d, &mut s, &g, &big, true, 0.5).1, Event::Inconsistent { rotor: 2, .. }));
    }
}
