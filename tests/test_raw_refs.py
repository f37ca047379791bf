"""Raw reference steps and ramps (experiments/catalog.toml: ref_steps, ref_ramps), as a user types
them: they reach the controller at their time (the command of that communication point answers
them, the points before are those of the flight without them, to the bit), in each of x, y, z
and psi, also from t = 0; both engines (quadsim batch and fmpy flying `quadsim schedule`) fly
them alike; and the catalogue's entries tagged "issue31" (a raw step a user types first, and a
total loss after one), which raise no flag in healthy flight and fly the loss."""
import math

import numpy as np
import pytest

from quadftc_sim.catalog import Catalog
from quadftc_sim.metrics import agree, evaluate
from quadftc_sim.native import load_trace, run_batch

CAT = Catalog.load()
ISSUE31 = [e["name"] for e in CAT.entries if "issue31" in e.get("tags", [])]
# The controller's outputs a reference reaches within its own tick: the attitude set-points and
# the commands.
ANSWER = ["phi_ref", "theta_ref", "U_T", "U_psi", "F_cmd_1", "F_cmd_2", "F_cmd_3", "F_cmd_4"]


def hover(name, step=1e-3, stop=2.5, **kw):
    """Hover at 1 m in the physical setting with the plant's 10 ms motor lag, not told."""
    return {"name": name, "presets": ["physical", "in_hover"], "plant": {"motor_tau": 0.01}, "reference": "hold",
            "step": step, "stop": stop, "bounds": {}} | kw


def flown(entries, tmp_path):
    rows = run_batch(entries, trace_dir=tmp_path)
    assert [r["status"] for r in rows] == ["ok"] * len(entries), rows
    return [load_trace(tmp_path / f"{e['name']}.npy") for e in entries]


def first_difference(a, b):
    """The first row at which any column of two traces differs (None: none does)."""
    rows = [int(np.argmax(a[c] != b[c])) for c in a.cols if np.any(a[c] != b[c])]
    return min(rows) if rows else None


@pytest.mark.parametrize("step", [1e-3, 2e-3, 5e-3])
@pytest.mark.parametrize("axis,value", [("x", 1.0), ("y", -1.0), ("z", -0.5), ("z", 0.5), ("psi", math.pi / 2)])
def test_a_raw_step_reaches_the_controller_at_its_time(axis, value, step, tmp_path):
    at = 1.0
    base, stepped = flown([hover("base", step), hover("stepped", step, ref_steps=[{"at": at, axis: value}])], tmp_path)
    k = int(np.searchsorted(base.time, at - 1e-9))
    assert base.time[k] == pytest.approx(at)
    assert first_difference(base, stepped) == k  # the points before are those without it, to the bit
    assert any(stepped[c][k] != base[c][k] for c in ANSWER)  # the command of its point answers it
    # the schedule holds the raw value from that point on (psi_ref only when a step moves it)
    spec = CAT.resolve(hover("stepped", step, ref_steps=[{"at": at, axis: value}]))
    name = f"{axis}_ref"
    series = spec.series(name)
    base_value = 1.0 if axis == "z" else 0.0
    assert np.all(series[:k] == base_value) and np.all(series[k:] == base_value + value)
    assert ("psi_ref" in [i["name"] for i in spec.schedule()["inputs"]]) == (axis == "psi")


def test_a_raw_step_at_zero_is_there_from_the_start_and_a_ramp_rises_linearly(tmp_path):
    steps = [{"at": 0.0, "x": 1.0}]
    ramps = [{"start": 0.5, "duration": 1.0, "y": 0.5, "psi": 0.3}]
    base, at0, ramp = flown([hover("base"), hover("at0", ref_steps=steps), hover("ramp", ref_ramps=ramps)], tmp_path)
    assert first_difference(base, at0) == 0  # the first command already answers it
    spec = CAT.resolve(hover("ramp", ref_ramps=ramps))
    t, y, psi = np.array(spec.schedule()["time"]), spec.series("y_ref"), spec.series("psi_ref")
    expect = 0.5 * np.clip((t - 0.5) / 1.0, 0.0, 1.0)
    assert np.max(np.abs(y - expect)) < 1e-15 and psi[-1] == 0.3 and y[-1] == 0.5
    assert np.all(spec.series("y_ref_dot") == 0.0)  # no feed-forward
    k = int(np.searchsorted(t, 0.5 + 1e-9))  # the first point after the ramp's start
    assert first_difference(base, ramp) == k


def test_both_engines_fly_raw_steps_and_ramps_alike(tmp_path):
    """Every output at every point within 1e-9, and the same metrics (measured against the raw
    reference): steps from t = 0 and later in all four references, a ramp, during the circle,
    at 2 ms, with noise and a total loss after the steps."""
    e = {"name": "raw_agree", "presets": ["physical", "noise"], "reference": "circle", "step": 2e-3, "stop": 14.0,
         "ref_steps": [{"at": 0.0, "psi": 0.2}, {"at": 6.0, "x": 0.3, "z": 0.2}, {"at": 9.0, "psi": -0.5, "y": 0.2}],
         "ref_ramps": [{"start": 8.5, "duration": 1.5, "x": -0.4, "z": -0.1}],
         "faults": [{"time": 12.0, "rotor": 4, "loss": 1.0}], "plant": {"motor_tau": 0.005}, "bounds": {}}
    [native] = flown([e], tmp_path)
    [row] = run_batch([e])
    spec = CAT.resolve(e)
    tr = spec.run()
    assert np.max(np.abs(native.time - tr.time)) == 0.0 and sorted(native.cols) == sorted(tr.cols)
    worst = max((float(np.max(np.abs(native[c] - tr[c]))), c) for c in tr.cols)
    assert worst[0] <= 1e-9, worst
    assert agree(evaluate(spec, tr)["metrics"], row["metrics"]) == []
    # the metrics measure against the raw reference: the horizontal error of the raw x step
    assert row["metrics"]["max_horiz_exc"] > 0.0


def test_the_acceptance_entries_are_the_issues_cases():
    assert {"raw_x_step_1ms", "raw_x_step_2ms", "raw_x_at_start", "raw_psi_step", "raw_x_step_then_loss"} <= set(ISSUE31)
    for name in ISSUE31:
        s = CAT.spec(name)
        assert "raw" in s.tags and s.bounds.get("false_alarm") is False and s.entry.get("ref_steps"), name
        assert s.plant["F_max"] == s.ctrl["F_max"] and s.plant["z0"] == 1.0, name


@pytest.mark.parametrize("name", ISSUE31)
def test_issue31_acceptance(name):
    [row] = run_batch([CAT.entry(name)])
    assert row["status"] == "ok", row
    assert row["violations"] == [], row["violations"]


@pytest.mark.parametrize("name", [n for n in ISSUE31 if not CAT.spec(n).faults])
def test_shaped_steps_keep_the_rotors_off_their_limits_raw_ones_saturate_them(name):
    # what the shaping does for these entries: fed raw (shape_references = false) the step
    # drives rotors to 0 or F_max, the transient the diagnosis once read as a lost rotor
    e = CAT.entry(name)
    f_max = CAT.spec(name).ctrl["F_max"]
    [shaped] = run_batch([e])
    e["ctrl"] = dict(e.get("ctrl", {})) | {"shape_references": False}
    [raw] = run_batch([e])
    assert shaped["status"] == raw["status"] == "ok"
    m, r = shaped["metrics"], raw["metrics"]
    assert 0.0 < m["min_cmd"] and m["max_cmd"] < f_max, m
    assert r["min_cmd"] == 0.0 or r["max_cmd"] >= f_max, r
