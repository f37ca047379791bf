"""The healthy campaign (`cargo xtask campaign --healthy`) and the fault campaign's raw reference
steps: the case distributions, deterministic per seed and from streams of their own (the fault
campaign's cases of a seed without raw steps are those it always gave); a run that flags is
counted, listed and replayable; the summary agrees with the rows; the native and the fmpy engine
give the same rows; a healthy campaign resumes. Short flights (10 s) keep this to a minute."""
import csv
import json
import math

import numpy as np
import pytest

from quadftc_sim.campaign import (HEALTHY_CASE_FIELDS, HEALTHY_FIELDS, STEPS, controller_defaults, draw_cases,
                                  draw_healthy_cases, flight_references, noise_preset, run_campaign, wilson)
from quadftc_sim.catalog import Catalog
from quadftc_sim.harness import fmu_path
from quadftc_sim.native import run_batch

KW = dict(healthy=True, stop=10.0, workers=2, progress=False)


def rows(path):
    with open(path / "results.csv", newline="") as f:
        return list(csv.DictReader(f))


@pytest.fixture(scope="module")
def d():
    return controller_defaults(fmu_path("quadftc"))


@pytest.fixture(scope="module")
def healthy_cases(d):
    cat = Catalog.load()
    return draw_healthy_cases(3000, 1, d["m"], d["g"], True, noise_preset(cat), flight_references(cat))


def test_the_healthy_case_distribution(d, healthy_cases):
    c = healthy_cases
    hover = d["m"] * d["g"] / 4
    noise = noise_preset()
    assert noise["noise_angle"] > 0 and len(noise) == 4
    col = lambda k: np.array([x[k] for x in c], float)  # noqa: E731
    told, tau = col("told").astype(bool), col("motor_tau")
    assert 0.45 < told.mean() < 0.55 and tau[told].max() > 0.045 and tau[~told].max() <= 0.020 and tau.min() >= 0
    assert {x["step"] for x in c} == set(STEPS) and {x["flight"] for x in c} == {"hover", "circle", "line"}
    assert 0.15 < col("at_start").mean() < 0.25
    n = col("n_steps") + col("n_ramps")
    assert n.min() == 1 and n.max() == 4 and 0.2 < col("n_ramps").sum() / n.sum() < 0.45
    scale = col("noise")
    assert 0.3 < np.mean(scale == 0) < 0.37 and 0.3 < np.mean(scale == 1) < 0.37 and scale.max() <= 3.0
    for x in c:
        e = x["entry"]
        assert "faults" not in e and e["bounds"] == {"false_alarm": False} and e["stop"] == 30.0
        assert e["ctrl"]["F_max"] == e["plant"]["F_max"] and 2.2 <= e["ctrl"]["F_max"] / hover <= 4.0
        assert 0.9 * d["m"] <= e["plant"]["m"] <= 1.1 * d["m"] and e["plant"]["seed"] == x["id"]
        assert ("motor_tau" in e["ctrl"]) == bool(x["told"]) and e["plant"]["motor_tau"] == x["motor_tau"]
        assert e["plant"].get("noise_pos", 0.0) == x["noise"] * noise["noise_pos"]
        adds = e.get("ref_steps", []) + e.get("ref_ramps", [])
        assert len(adds) == x["n_steps"] + x["n_ramps"]
        for a in adds:
            assert abs(a["x"]) <= 2 and abs(a["y"]) <= 2 and abs(a["z"]) <= 1 and abs(a["psi"]) <= math.pi
            assert sum(v != 0 for v in (a["x"], a["y"], a["z"], a["psi"])) >= 1
        # never below 0.3 m, yaw within +-pi, whatever the ramps overlap
        zs, ps = [a["z"] for a in adds], [a["psi"] for a in adds]
        assert 1.0 + sum(v for v in zs if v < 0) >= 0.3 - 1e-12
        assert sum(v for v in ps if v < 0) >= -math.pi - 1e-12 and sum(v for v in ps if v > 0) <= math.pi + 1e-12
        times = [a.get("at", a.get("start")) for a in adds]
        if x["at_start"]:
            assert e["ref_steps"][0]["at"] == 0.0 and e["plant"]["z0"] == 1.0 and e["reference"]["takeoff"] == 0.0
            times = times[1:]
        else:
            assert isinstance(e["reference"], str) and "z0" not in e["plant"]
        assert all(4.5 <= t <= 26.0 for t in times)
        assert all(r["start"] + r["duration"] <= 29.0 + 1e-9 for r in e.get("ref_ramps", []))
    # they are catalogue entries: quadsim resolves them
    specs = Catalog.load().resolve_all([x["entry"] for x in c[:200]])
    assert all(s.reference["z"] == 1.0 for s in specs)


def test_the_draws_are_deterministic_per_seed_and_their_own(d, healthy_cases):
    cat = Catalog.load()
    args = (d["m"], d["g"], True, noise_preset(cat), flight_references(cat))
    again = draw_healthy_cases(50, 1, *args)
    assert [x["entry"] for x in again] == [x["entry"] for x in healthy_cases[:50]]
    assert [x["entry"]["ref_steps"] if "ref_steps" in x["entry"] else None for x in draw_healthy_cases(50, 2, *args)] \
        != [x["entry"].get("ref_steps") for x in again]
    # The fault campaign: without raw steps a seed gives the cases it gave before them (seed 1's
    # first two, as recorded before); with them, the same cases plus the raw steps.
    off = draw_cases(300, 1, d["m"], d["g"], True, raw_steps=False)
    on = draw_cases(300, 1, d["m"], d["g"], True)
    assert (off[0]["rotor"], off[0]["t_fault"], off[0]["loss"], off[0]["motor_tau"]) == (
        2, 19.50463696325935, 1.0, 0.021166322448628785)
    assert (off[1]["rotor"], off[1]["t_fault"], off[1]["step"], off[1]["flight"]) == (3, 10.275591132430684, 0.02, "hover")
    assert not any("ref_steps" in x["entry"] or "ref_ramps" in x["entry"] for x in off)
    for x, y in zip(off, on):
        assert {k: v for k, v in y["entry"].items() if k not in ("ref_steps", "ref_ramps")} == x["entry"]
    assert [x["entry"] for x in draw_cases(300, 1, d["m"], d["g"], True, raw_steps=True)] == [y["entry"] for y in on]


def test_the_fault_campaigns_raw_steps(d):
    on = draw_cases(2000, 3, d["m"], d["g"], True, raw_steps=True)
    before, after = np.array([x["raw_before"] for x in on]), np.array([x["raw_after"] for x in on])
    assert set(before) == {0, 1, 2} and set(after) == {0, 1, 2}
    for x in on:
        e, tf = x["entry"], x["t_fault"]
        adds = e.get("ref_steps", []) + e.get("ref_ramps", [])
        assert len(adds) == x["raw_before"] + x["raw_after"]
        pre = [a for a in adds if a.get("at", a.get("start")) < tf]
        post = [a for a in adds if a.get("at", a.get("start")) > tf]
        assert len(pre) == x["raw_before"] and len(post) == x["raw_after"]
        # settled before the fault; after it, no raw z step the metrics would count as lost by itself
        assert all(a.get("at", a.get("start", 0)) + a.get("duration", 0.0) <= tf - 2.0 + 1e-9 for a in pre)
        assert sum(abs(a["z"]) for a in post) <= 0.3 + 1e-12 and 1.0 + sum(min(a["z"], 0.0) for a in adds) >= 0.3 - 1e-12


@pytest.fixture(scope="module")
def campaigns(tmp_path_factory, d):
    """Six healthy runs as drawn, and the same six with a rotor the campaign does not know lost
    (the plant's scheduled fault: a total loss of rotor 2 at 5 s), which every run flags. (A
    controller told a higher F_max than the plant's is no longer a way to force a flag: its
    readings beyond what a rotor can lose are reported as an inconsistency, not flagged.)"""
    a, b = tmp_path_factory.mktemp("healthy"), tmp_path_factory.mktemp("mismatch")
    sa = run_campaign(6, 7, a, **KW)
    sb = run_campaign(6, 7, b, overrides={"plant": {"fault_rotor": 2, "fault_time": 5.0, "fault_loss": 1.0}}, **KW)
    return a, b, sa, sb


def check_summary(path, s):
    r = rows(path)
    assert [int(x["id"]) for x in r] == list(range(len(r))) and list(r[0]) == HEALTHY_FIELDS
    ok = [x for x in r if x["status"] == "ok"]
    k = sum(int(x["false_alarm"]) for x in ok)
    assert s["runs"] == len(r) and s["completed"] == len(ok) and s["false_alarms"] == k
    assert s["false_alarm_rate"] == pytest.approx(k / len(ok))
    assert s["false_alarm_ci95"] == pytest.approx(list(wilson(k, len(ok))[1:]))
    assert s["false_alarm_upper95"] == s["false_alarm_ci95"][1]
    for name in ("step size", "step count", "motor lag", "communication step", "flight", "noise"):
        g = s["groups"][name]
        assert sum(v["n"] for v in g.values()) == len(ok) and sum(v["false_alarms"] for v in g.values()) == k, name
    flagged = [x for x in ok if x["false_alarm"] == "1"]
    assert [c["id"] for c in s["first_false_alarms"]] == [x["id"] for x in flagged][:10]
    assert all(x["t_flag"] != "" and 1 <= int(x["flag_rotor"]) <= 4 for x in flagged)
    lines = (path / "false_alarms.jsonl").read_text().splitlines()
    assert len(lines) == k
    assert json.loads((path / "summary.json").read_text()) == json.loads(json.dumps(s))
    md = (path / "summary.md").read_text()
    assert md.startswith(f"healthy runs: {len(r)}") and f"false alarms: {k} of {len(ok)}" in md
    return flagged, lines


def test_a_run_that_flags_is_counted_listed_and_replayable(campaigns):
    _, b, _, sb = campaigns
    flagged, lines = check_summary(b, sb)
    assert sb["false_alarms"] == 6, sb
    assert "The first" in (b / "summary.md").read_text()
    # the listed case replays: quadsim batch on its entry flags it again
    [row] = run_batch([json.loads(lines[0])])
    assert row["metrics"]["false_alarm"] and row["violations"] and "false_alarm" in row["violations"][0]
    assert row["metrics"]["first_flag_time"] == pytest.approx(float(flagged[0]["t_flag"]))
    assert sb["first_false_alarms"][0]["entry"] == json.loads(lines[0])


def test_the_healthy_summary_matches_the_rows(campaigns):
    a, _, sa, _ = campaigns
    check_summary(a, sa)
    assert all(x["status"] == "ok" for x in rows(a))


def test_the_native_and_the_fmpy_engine_give_the_same_healthy_rows(campaigns, tmp_path):
    a = campaigns[0]
    run_campaign(3, 7, tmp_path, engine="fmpy", **KW)
    for x, y in zip(rows(a)[:3], rows(tmp_path)):
        for k in HEALTHY_FIELDS:
            if k in HEALTHY_CASE_FIELDS or x[k] in ("", "ok") or k == "error":
                assert x[k] == y[k], (k, x, y)
            else:
                assert abs(float(x[k]) - float(y[k])) <= 1e-9, (k, x[k], y[k])


def test_a_healthy_campaign_resumes_without_rerunning(campaigns):
    a = campaigns[0]
    first = rows(a)
    s = run_campaign(8, 7, a, **KW)
    assert rows(a)[:6] == first and s["runs"] == 8
    with pytest.raises(SystemExit, match="other settings"):
        run_campaign(8, 7, a, **(KW | {"stop": 12.0}))
