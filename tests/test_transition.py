"""The optimal-transition study (studies/transition.py, docs/ftc_real_motors.md section 8): its
model is the plant (a native flight re-flown on it, to the millimetre), and its optimiser
improves on the controller's own transition, which it starts from. Skipped without CasADi (the
package's optional `studies` extra)."""
import math
import sys

import numpy as np
import pytest

from quadftc_sim.catalog import Catalog
from quadftc_sim.harness import ROOT
from quadftc_sim.native import load_trace, run_batch

pytest.importorskip("casadi", reason="the transition study needs CasADi: pip install -e 'python[studies]'")
sys.path.insert(0, str(ROOT / "studies"))
from transition import fly, optimise, problem, replay, save_flights, substep, tilt, vehicle  # noqa: E402

HOVER = 0.65 * 9.81 / 4


def entry(name, step, tau, loss, f_max=2.5 * HOVER, m=0.65, reference="takeoff"):
    return {"name": name, "presets": ["physical"], "ctrl": {"F_max": f_max, "motor_tau": tau, "comm_step": step},
            "plant": {"F_max": f_max, "motor_tau": tau, "m": m}, "reference": reference,
            "faults": [{"time": 10.0071, "rotor": 2, "loss": loss}], "step": step, "stop": 14.0}


CASES = [entry("long_steps_total", 0.02, 0.03, 1.0), entry("short_steps_partial", 0.002, 0.045, 0.9, m=0.7),
         entry("circle_total", 0.005, 0.02, 1.0, f_max=2.3 * HOVER, reference="circle")]


@pytest.fixture(scope="module")
def flown(tmp_path_factory):
    d = tmp_path_factory.mktemp("traces")
    rows = run_batch(CASES, trace_dir=d)
    assert [r["status"] for r in rows] == ["ok"] * len(CASES)
    cat, v = Catalog.load(), vehicle()
    return {e["name"]: (cat.resolve(e), load_trace(d / f"{e['name']}.npy"), v) for e in CASES}


@pytest.mark.parametrize("name", [e["name"] for e in CASES])
def test_the_model_is_the_plant(flown, name):
    spec, trace, v = flown[name]
    P = problem(spec, trace, v, horizon=1.5)
    assert P.x0[2] == pytest.approx(1.0, abs=0.01), "from hover at 1 m"
    assert replay(P) < 1e-3, "the controller's commands flown on the model give the native altitude"


def test_the_optimum_beats_the_transition_it_starts_from(flown, tmp_path):
    spec, trace, v = flown["long_steps_total"]
    # 0.5 s holds the controller's whole drop (19 mm; 10 mm at 0.4 s) at a third of 0.6 s's solve
    P = problem(spec, trace, v, horizon=0.5)
    phi = substep(P)
    flight = fly(P, phi, P.held)
    ctrl = float(np.max(P.x0[2] - flight[:, 2]))
    r = optimise(P, phi, P.held, recovered=False, exact=True)
    assert r["converged"], r["status"]
    assert r["drop"] < ctrl - 1e-3, (r["drop"], ctrl)
    assert np.all(r["commands"] >= -1e-9) and np.all(r["commands"] <= P.v["F_max"] + 1e-9)
    assert np.array_equal(r["commands"][0], P.held[0]), "the first step's command is decided before the fault shows"
    assert np.max(P.x0[2] - r["states"][:, 2]) == pytest.approx(r["drop"], abs=1e-12)
    # What --save writes: both transitions, step by step, as flown.
    save_flights(tmp_path / "f.npz", P, flight, {"relaxed": r})
    f = np.load(tmp_path / "f.npz")
    assert f["controller_states"].shape == (P.steps * P.n_sub + 1, 17) and float(f["step"]) == P.h
    assert np.array_equal(f["controller_commands"], P.held) and np.array_equal(f["relaxed_commands"], r["commands"])
    assert np.max(P.x0[2] - f["relaxed_states"][:, 2]) == pytest.approx(r["drop"], abs=1e-12)


def test_a_recovered_optimum_ends_recovered(flown):
    spec, trace, v = flown["long_steps_total"]
    # recovered by 0.7 s after the fault (a fifth of the solve of 1 s, which ends recovered too)
    P = problem(spec, trace, v, horizon=0.7)
    r = optimise(P, substep(P), P.held, recovered=True, exact=True)
    assert r["converged"], r["status"]
    end = r["states"][-1]
    assert end[5] >= -1e-6 and tilt(r["states"][-1:])[0] <= 10.0 + 1e-6 and np.all(np.abs(end[10:12]) <= 1 + 1e-6)
    assert r["drop"] < 0.1, "at 2.5 x hover a total loss costs centimetres"


def test_the_tilted_spin_is_a_hover_of_the_plant_and_its_family_starts_at_the_papers():
    from transition import Problem, tilted_spin

    v = vehicle()
    two = tilted_spin(v, 0.0)
    assert two["pair_thrust"] == pytest.approx(v["m"] * v["g"] / 2, rel=1e-6) and two["axis_tilt"] < 1e-3
    assert two["spin_rate"] == pytest.approx(v["d"] / v["b"] * v["m"] * v["g"] / v["K3"], rel=1e-6), "12.73 rad/s"
    e = tilted_spin(v, 0.15)
    assert e["pair_thrust"] < 0.97 * two["pair_thrust"], "the opposite rotor's share lifts more than it tilts away"
    # Held on the plant's own model: body rates w n and the attitude that puts n vertical stay put.
    n = np.array(e["n"])
    axis = np.cross(n, [0, 0, 1.0])
    ang = math.acos(n[2])
    q = np.r_[math.cos(ang / 2), axis / np.linalg.norm(axis) * math.sin(ang / 2)]
    f = e["pair_thrust"]
    thrusts = np.array([f, 0.0, f, 0.15 * f])
    x0 = np.r_[0, 0, 1, 0, 0, 0, q, e["spin_rate"] * n, thrusts]
    P = Problem("spin", dict(v, F_max=10.0), np.array([1.0, 0.0, 1.0, 1.0]), 1e-3, 1, x0, np.tile(thrusts, (1, 1)),
                np.zeros(2), 1, 1.0)
    x1 = fly(P, substep(P), P.held)[-1]
    # Off the equilibrium the opposite rotor's torque alone would change the rates by 0.01 rad/s
    # in this millisecond; the model's smoothed rotor speeds (1 rad/s low) leave 2e-5.
    assert np.allclose(x1[10:13], x0[10:13], atol=1e-4), (x1[10:13], x0[10:13])
    assert abs(x1[5]) < 1e-6, "no vertical acceleration"


def test_what_can_be_flown_counts_apart_only_what_the_study_shows_unflyable(tmp_path):
    # 1000 runs, 3 lost: one shown unflyable, one flyable, one not studied (counted as flyable);
    # a relaxed "optimum" above the controller's own flight on the model is no proof
    from transition import flyable_markdown, verdict_of

    def row(name, rel, rec, on_model, rec_ok=True):
        return {"name": name, "margin": 1.02, "loss": 1.0, "step": 0.01, "motor_tau": 0.04, "model_error": 0.01,
                "controller_drop": on_model, "controller_model_drop": on_model,
                "relaxed": {"converged": True, "drop": rel, "status": "Solve_Succeeded"},
                "recovered": {"converged": rec_ok, "ends_recovered": rec_ok, "drop": rec, "status": "Solve_Succeeded"}}

    unflyable, flyable, solver = row("case-1", 0.62, 0.7, 0.9, False), row("case-2", 0.3, 0.31, 0.6), row("case-3", 1.05, 1.7, 0.74, False)
    assert [verdict_of(r, 0.5) for r in (unflyable, flyable, solver)] == ["unflyable", "flyable", "solver"]
    results = tmp_path / "results.csv"
    with open(results, "w") as f:
        f.write("id,status,survived\n" + "".join(f"{i},ok,{0 if i in (1, 2, 3) else 1}\n" for i in range(1000)))
    text = flyable_markdown(results, [unflyable, flyable], 0.5, "cmd")
    assert "Lost: 3 of 1000 runs" in text and "1 cannot be flown by any controller, 1 can, 0 open; 1 not studied" in text
    assert "Survival over what can be flown: 99.80 %" in text and "(997/999)" in text, text
    assert "| case-1 |" in text and text.count("cannot be flown") == 2, text


# Two lost cruises of the wind campaign (seed 606, docs/wind.md), rebuilt with draw_wind_cases
# and ended 3 s after the loss: wind-807 in still air (9.2 m/s, a 43 ms spin-up and 86 ms
# spin-down lag, 5 ms steps), wind-441 in light turbulence (1.4 m/s against a 7 m/s mean
# airspeed, 33 / 67 ms, 1 ms steps); neither with sensor noise.
WIND_CASES = {"wind-807": "none", "wind-441": "light"}


@pytest.fixture(scope="module")
def flown_in_wind(tmp_path_factory):
    from quadftc_sim.campaign import controller_defaults, fmu_path
    from quadftc_sim.wind_campaign import draw_wind_cases

    d = controller_defaults(fmu_path("quadftc"))
    cases = draw_wind_cases(1000, 606, d["m"], d["g"], True)
    entries = []
    for name, level in WIND_CASES.items():
        c = cases[int(name.split("-")[1])]
        assert c["turbulence"] == level and c["feasible"] == 1 and c["noise"] == 0
        entries.append(c["entry"] | {"stop": c["t_fault"] + 3.0})
    tmp = tmp_path_factory.mktemp("wind_traces")
    rows = run_batch(entries, trace_dir=tmp)
    assert [r["status"] for r in rows] == ["ok"] * len(entries)
    cat, v = Catalog.load(), vehicle()
    return {e["name"]: (cat.resolve(e), load_trace(tmp / f"{e['name']}.npy"), v) for e in entries}


@pytest.mark.parametrize("name", list(WIND_CASES))
def test_the_model_is_the_plant_in_wind(flown_in_wind, name):
    spec, trace, v = flown_in_wind[name]
    P = problem(spec, trace, v, horizon=1.5)
    assert P.wind is not None and P.v["motor_tau_down"] > P.v["motor_tau"] > 0
    assert P.x0[2] == pytest.approx(5.0, abs=0.1), "at cruise altitude"
    # still air: the plant's model (drag against the airspeed, the asymmetric lag) to the
    # millimetre, as in hover; light turbulence: the wind sampled at the communication points
    assert replay(P) < 1e-3


def test_a_cruise_above_its_reference_at_the_fault_may_drop_that_much_more():
    from transition import verdict_of

    row = {"name": "wind-1", "model_error": 0.01, "controller_drop": 0.9, "controller_model_drop": 0.9,
           "relaxed": {"converged": True, "drop": 0.53, "status": "Solve_Succeeded"},
           "recovered": {"converged": True, "ends_recovered": True, "drop": 0.6, "status": "Solve_Succeeded"}}
    assert verdict_of(row, 0.5) == "unflyable" and verdict_of(row | {"ref_offset": -0.02}, 0.5) == "unflyable"
    assert verdict_of(row | {"ref_offset": 0.03}, 0.5) == "open", "0.53 m from 3 cm above the reference is within 0.5 m of it"
    row["relaxed"]["drop"], row["recovered"]["drop"] = 0.3, 0.47
    assert verdict_of(row, 0.5) == "flyable" and verdict_of(row | {"ref_offset": -0.03}, 0.5) == "open"
