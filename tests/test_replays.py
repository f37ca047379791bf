"""fmpy replays of the paper's experiments (Section 4) and of the same faults with physical
rotors, through harness.CoSim on fmpy's FMU2Slave. Bounds: the controller issue (paper setting)
and the physical FTC issue (physical setting)."""

import math
import subprocess

import numpy as np
import pytest

from harness import ROOT, Experiment, references, section41_offsets


def metrics(e: Experiment, tr) -> dict:
    t, z = tr.time, tr["z"]
    ref = np.array([references(e.kind, ti) for ti in t])
    after = t >= e.t_fault
    failed = tr["failed_rotor"]
    det = np.nonzero(after & (failed != 0))[0]
    sw = np.nonzero(after & (tr["ftc_active"] != 0))[0]
    horiz = np.hypot(tr["x"] - ref[:, 0], tr["y"] - ref[:, 1])
    win = after & (t <= e.t_fault + 30.0)
    last10 = t >= t[-1] - 10.0
    tilt = np.degrees(np.arccos(np.clip(np.cos(tr["phi"]) * np.cos(tr["theta"]), -1, 1)))
    cmds = np.column_stack([tr[f"F_cmd_{i}"] for i in range(1, 5)])
    return {
        "detected": int(failed[det[0]]) if len(det) else 0,
        "t_detect": t[det[0]] - e.t_fault if len(det) else math.inf,
        "t_switch": t[sw[0]] - e.t_fault if len(sw) else math.inf,
        "alt_drop": float(np.max((ref[:, 2] - z)[after])),
        "alt_err_after_1s": float(np.max(np.abs(z - ref[:, 2])[t >= e.t_fault + 1.0])),
        "tilt_max": float(np.max(tilt[t >= 8.0])),
        "horiz_rms": float(np.sqrt(np.mean(horiz[win] ** 2))),
        "horiz_max": float(np.max(horiz[win])),
        "horiz_mean_last10": float(np.mean(horiz[last10])),
        "stable": bool(np.all(np.isfinite(z)) and np.all(np.abs(z - ref[:, 2])[last10] < 0.1) and not tr["crashed"].any()),
        "lost": bool(np.any(np.abs(z - ref[:, 2])[win] > 0.5) or tr["crashed"].any()),
        "cmd_min": float(cmds.min()),
        "cmd_max": float(cmds.max()),
        "yaw_rate_last5": float(np.mean(tr["psi_dot"][t >= t[-1] - 5.0])),
        "yaw_rate_prev5": float(np.mean(tr["psi_dot"][(t >= t[-1] - 10.0) & (t < t[-1] - 5.0)])),
    }


@pytest.mark.parametrize("noise", [False, True])
def test_fault_estimation_section_4_1(noise):
    e = Experiment("fault_estimation", noise=noise)
    tr = e.run()
    t = tr.time
    o = np.array([section41_offsets(ti) for ti in t])
    m = t >= 14.5
    err = np.column_stack([tr["f_o_1"] - o[:, 0], tr["f_o_2"] - o[:, 1]])[m]
    # converged by 14.5 s (20 ms means: a noisy sample is not a tracking error), small RMS after
    k = 20 if noise else 1
    smooth = np.array([np.convolve(err[:, i], np.ones(k) / k, "valid") for i in range(2)])
    assert np.max(np.abs(smooth)) < 0.05, np.max(np.abs(smooth), axis=1)
    assert np.all(np.sqrt(np.mean(err ** 2, axis=0)) < 0.03)
    assert not tr["failed_rotor"].any(), "no flag fires in Section 4.1"
    assert max(tr["fault_level_1"].max(), tr["fault_level_2"].max()) < 0.7


@pytest.mark.parametrize("kind", ["scenario1", "scenario2"])
def test_paper_scenarios_with_the_papers_reconfiguration(kind):
    e = Experiment(kind, setting="paper")
    tr = e.run()
    m = metrics(e, tr)
    assert m["detected"] == 2 and m["t_detect"] <= 0.020 and m["t_switch"] <= 0.020, m
    assert m["alt_drop"] < 0.03 and m["alt_err_after_1s"] < 0.02, m
    assert m["tilt_max"] < 5.0 and m["stable"], m
    # the paper's claims: yaw given up, the yaw rate settles; F4 falls, F1 and F3 rise
    assert abs(m["yaw_rate_last5"] - m["yaw_rate_prev5"]) < 0.02 * abs(m["yaw_rate_prev5"]) and m["yaw_rate_last5"] > 5, m
    before, after = (tr.time > 10) & (tr.time < 14), tr.time > 20
    assert tr["F_4"][after].mean() < tr["F_4"][before].mean() - 0.5
    assert tr["F_1"][after].mean() > tr["F_1"][before].mean() + 0.5 and tr["F_3"][after].mean() > tr["F_3"][before].mean() + 0.5
    if kind == "scenario2":
        assert m["horiz_rms"] < 0.02, m


@pytest.mark.parametrize("kind", ["scenario1", "scenario2"])
def test_physical_scenarios_with_the_physical_ftc(kind):
    e = Experiment(kind, setting="physical", noise=True)
    tr = e.run()
    m = metrics(e, tr)
    assert m["detected"] == 2 and m["t_detect"] <= 0.020 and m["t_switch"] <= 0.020, m
    assert m["alt_drop"] < 0.10 and m["stable"] and not m["lost"], m
    assert 0.0 <= m["cmd_min"] and m["cmd_max"] <= e.f_max, m
    if kind == "scenario1":
        assert m["horiz_max"] < 0.3 and m["horiz_mean_last10"] < 0.05, m
    else:
        assert m["horiz_rms"] < 0.05 and m["horiz_max"] < 0.2, m


def test_the_papers_reconfiguration_fails_with_physical_rotors():
    e = Experiment("scenario1", setting="physical", ftc_mode=1)
    m = metrics(e, e.run())
    assert m["horiz_max"] > 1.0 and m["horiz_mean_last10"] > 1.0 and m["tilt_max"] > 30.0, m  # runs away
    e = Experiment("scenario1", setting="physical", ftc_mode=1, extra={("ctrl", "filter_wn"): 60.0})
    assert metrics(e, e.run())["lost"]


def test_native_driver_and_fmpy_give_the_same_trajectories(tmp_path):
    quadsim = ROOT / "target" / "release" / "quadsim"
    subprocess.run([str(quadsim), "--fmu-dir", str(ROOT / "target" / "fmu"), "--out", str(tmp_path), "scenario1_physical_mode2_noise"],
                   check=True, capture_output=True)
    native = np.genfromtxt(tmp_path / "scenario1_physical_mode2_noise.csv", delimiter=",", names=True)
    tr = Experiment("scenario1", setting="physical", noise=True).run()
    assert len(native["time"]) == len(tr.time)
    for col in ("x", "y", "z", "phi", "theta", "psi", "F_cmd_1", "F_cmd_3", "f_o_2", "failed_rotor"):
        assert np.max(np.abs(native[col] - tr[col])) <= 1e-9, col


def test_a_5_ms_communication_step_flies_the_same_scenario():
    e1 = Experiment("scenario1", setting="physical")
    e5 = Experiment("scenario1", setting="physical", step=5e-3)
    t1, t5 = e1.run(), e5.run()
    for e, tr in ((e1, t1), (e5, t5)):
        m = metrics(e, tr)
        assert m["detected"] == 2 and m["t_switch"] <= 0.020 and m["alt_drop"] < 0.10 and m["stable"], (e.step, m)
    # compare at the 5 ms points
    idx = np.searchsorted(t1.time, t5.time - 1e-9)
    for col in ("x", "y", "z"):
        d = np.max(np.abs(t1[col][idx] - t5[col]))
        assert d < 0.02, (col, d)
