"""Every experiment of the catalogue (experiments/*.toml), natively (quadsim batch) and in fmpy
(quadftc_sim, flying the schedule `quadsim schedule` gives): the trajectories (every output of
both FMUs at every communication point) and the metrics (both computed by quadsim, of each
trajectory) agree to 1e-9, and both meet the entry's bounds. A few experiments carry checks that
are not a bound on one metric (the paper's claims about the rotor forces, the Section 4.1
estimates); they run on the fmpy trace."""
import numpy as np
import pytest

from quadftc_sim.catalog import Catalog
from quadftc_sim.metrics import agree, evaluate
from quadftc_sim.native import load_trace, run_batch

CAT = Catalog.load()
NAMES = [e["name"] for e in CAT.entries]


def mean(tr, col, a, b):
    sel = (tr.time >= a) & (tr.time <= b)
    return float(np.mean(tr[col][sel]))


def paper_reconfiguration(spec, tr, m):
    """Yaw given up, the yaw rate settles; the rotor opposite the failed one falls, its
    neighbours rise; the failed rotor gets no command."""
    assert abs(m["final_yaw_rate"] - m["yaw_rate_prev"]) < 0.02 * abs(m["yaw_rate_prev"]), m
    rotor, tf = spec.rotor(), spec.fault_time()
    opp = (rotor + 1) % 4 + 1
    before, after = (tf - 4.0, tf), (tf + 6.0, spec.stop)
    assert mean(tr, f"F_{opp}", *after) < mean(tr, f"F_{opp}", *before) - 0.5
    for n in set(range(1, 5)) - {rotor, opp}:
        assert mean(tr, f"F_{n}", *after) > mean(tr, f"F_{n}", *before) + 0.5
    assert np.max(np.abs(tr[f"F_cmd_{rotor}"][tr.time >= tf + 0.1])) < 1e-12


def circle(spec, tr, m):
    paper_reconfiguration(spec, tr, m)
    assert abs(tr["y"].max() - 2 * spec.reference["radius"]) < 0.05  # it really flies the circle


def fault_estimation(spec, tr, m):
    """Section 4.1: the estimates converge into 0.05 N by 0.5 s after the onset (the 20 ms mean
    with noise: one noisy sample is not a tracking error), RMS below 0.03 N after it."""
    f = spec.faults[0]
    t = tr.time
    o = np.column_stack([spec.series("F_offset_1"), spec.series("F_offset_2")])
    sel = t >= f["time"] + 0.5
    err = np.column_stack([tr["f_o_1"] - o[:, 0], tr["f_o_2"] - o[:, 1]])[sel]
    k = 20 if spec.plant.get("noise_angle", 0.0) > 0 else 1
    smooth = np.array([np.convolve(err[:, i], np.ones(k) / k, "valid") for i in range(2)])
    assert np.max(np.abs(smooth)) < 0.05, np.max(np.abs(smooth), axis=1)
    assert np.all(np.sqrt(np.mean(err ** 2, axis=0)) < 0.03)


def landing(spec, tr, m):
    assert tr["on_ground"][-1] == 1 and tr["z"][-1] == 0.0 and m["impact_speed"] > 0.0


EXTRA = {"scenario1_paper": paper_reconfiguration, "scenario2_paper": circle, "fault_estimation": fault_estimation,
         "fault_estimation_noise": fault_estimation, "landing_physical_mode2": landing}


def test_every_entry_has_bounds():
    for s in CAT.specs():
        assert s.bounds, s.name


@pytest.mark.parametrize("name", NAMES)
def test_natively_and_in_fmpy(name, tmp_path):
    spec = CAT.spec(name)
    [row] = run_batch([CAT.entry(name)], trace_dir=tmp_path)
    assert row["status"] == "ok", row
    native = load_trace(tmp_path / f"{name}.npy")
    tr = spec.run()
    assert len(native.time) == len(tr.time) == round(spec.stop / spec.step) + 1
    assert np.max(np.abs(native.time - tr.time)) == 0.0
    assert sorted(native.cols) == sorted(tr.cols)
    worst = max((float(np.max(np.abs(native[c] - tr[c]))), c) for c in tr.cols)
    assert worst[0] <= 1e-9, worst
    r = evaluate(spec, tr)
    m = r["metrics"]
    assert agree(m, row["metrics"]) == []
    assert r["violations"] == [] and row["violations"] == []
    EXTRA.get(name, lambda *a: None)(spec, tr, m)


def test_a_5_ms_communication_step_flies_the_same_scenario(tmp_path):
    names = ["scenario1_physical_mode2", "scenario1_physical_step5ms"]
    rows = run_batch([CAT.entry(n) for n in names], trace_dir=tmp_path)
    assert [r["status"] for r in rows] == ["ok", "ok"] and rows[1]["violations"] == []
    t1, t5 = (load_trace(tmp_path / f"{n}.npy") for n in names)
    idx = np.searchsorted(t1.time, t5.time - 1e-9)
    # Within 3 cm of each other all along (each has a horizontal RMS error of about 1 cm).
    for col in ("x", "y", "z"):
        d = np.max(np.abs(t1[col][idx] - t5[col]))
        assert d < 0.03, (col, d)


def test_a_bound_that_does_not_hold_is_reported():
    e = CAT.entry("scenario1_physical_mode2")
    e |= {"bounds": e["bounds"] | {"detection_time": {"max": 0.001}}, "stop": 15.0}
    [row] = run_batch([e])
    assert row["violations"] and "detection_time" in row["violations"][0], row
    # The flag of the sample 5 ms after the fault, in that sample's row.
    assert row["metrics"]["detection_time"] == pytest.approx(0.005)


def test_the_schedule_is_what_the_driver_flies(tmp_path):
    """The fmpy harness flies the schedule, the metrics come from the trajectory alone: a native
    trace written as CSV gives back the batch row's metrics, to the bit."""
    spec = CAT.spec("scenario1_physical_mode2")
    s = spec.schedule()
    assert len(s["time"]) == round(spec.stop / spec.step) + 1 and s["time"][-1] == spec.stop
    loss = [i for i in s["inputs"] if i["name"] == "loss_2"]
    assert loss == [{"side": "plant", "name": "loss_2", "from": 14000, "value": 1.0}], loss
    assert [n for side, n, _ in spec.script(0.0) if side == "ctrl"] == [
        "x_ref", "y_ref", "z_ref", "x_ref_dot", "y_ref_dot", "z_ref_dot", "x_ref_ddot", "y_ref_ddot", "z_ref_ddot"]
    [row] = run_batch([spec.entry], trace_dir=tmp_path)
    r = evaluate(spec, load_trace(tmp_path / f"{spec.name}.npy"))
    assert r["metrics"] == row["metrics"] and r["violations"] == row["violations"] == []
    with pytest.raises(ValueError, match="rotor 1..4"):
        CAT.resolve(spec.entry | {"faults": [{"time": 1.0, "rotor": 5, "loss": 1.0}]})
