"""Every experiment of the catalogue (experiments/*.toml), natively (quadsim batch) and in fmpy
(quadftc_sim): the trajectories (every output of both FMUs at every communication point) and
the metrics agree to 1e-9, and both meet the entry's bounds. A few experiments carry checks that
are not a bound on one metric (the paper's claims about the rotor forces, the Section 4.1
estimates); they run on the fmpy trace."""
import numpy as np
import pytest

from quadftc_sim.catalog import Catalog, offsets_at
from quadftc_sim.metrics import agree, metrics, violations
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
    o = np.array([offsets_at(f["offsets"], ti) for ti in t])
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
    m = metrics(spec, tr)
    assert agree(m, row["metrics"]) == []
    assert violations(spec, m) == [] and row["violations"] == []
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
    spec = CAT.spec("scenario1_physical_mode2")
    spec.bounds["detection_time"] = {"max": 0.001}
    e = CAT.entry("scenario1_physical_mode2") | {"bounds": spec.bounds, "stop": 15.0}
    [row] = run_batch([e])
    assert row["violations"] and "detection_time" in row["violations"][0], row
    m = dict(row["metrics"])
    # The flag of the sample 5 ms after the fault, in that sample's row.
    assert violations(spec, m) and m["detection_time"] == pytest.approx(0.005)
