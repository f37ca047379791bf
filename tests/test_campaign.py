"""Fault-injection campaigns on Dask: the case distribution; deterministic; the native and the
fmpy engine give the same rows; failures recorded; the summary agrees with the rows; a campaign
resumes where it stopped; and on a `dask scheduler` with two `dask worker` processes (on
127.0.0.1) one worker killed mid-run loses no run. Short flights (fault in [3, 5] s, 4 s after
it) keep this around a minute."""
import csv
import json
import math
import os
import shutil
import signal
import socket
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest

from quadftc_sim.campaign import (CASE_FIELDS, FIELDS, controller_defaults, draw_cases, effective_delay, scaled_vehicle,
                                  payload_files, read_rows, run_batch, run_campaign, thrust_margin, wilson)
from quadftc_sim.harness import fmu_path

KW = dict(window=(3.0, 5.0), after=4.0, progress=False)
NUMERIC = [f for f in FIELDS if f not in ("status", "error", "flight")]


def rows(path):
    with open(path / "results.csv", newline="") as f:
        return list(csv.DictReader(f))


def same_rows(a, b, tol=1e-9):
    """Rows equal field by field, numbers to tol; error texts both present or both absent."""
    assert [r["id"] for r in a] == [r["id"] for r in b]
    for x, y in zip(a, b):
        assert x["status"] == y["status"] and x["flight"] == y["flight"], (x, y)
        assert bool(x["error"]) == bool(y["error"]), (x["error"], y["error"])
        for k in NUMERIC:
            if x[k] == "" or y[k] == "":
                assert x[k] == y[k], (k, x, y)
            else:
                assert abs(float(x[k]) - float(y[k])) <= tol, (k, x[k], y[k])


@pytest.fixture(scope="module")
def twice(tmp_path_factory):
    a, b = tmp_path_factory.mktemp("a"), tmp_path_factory.mktemp("b")
    sa = run_campaign(20, 7, a, workers=2, inject_failure=[5], **KW)
    sb = run_campaign(20, 7, b, workers=2, inject_failure=[5], batch=3, **KW)
    return a, b, sa, sb


def test_the_case_distribution():
    d = controller_defaults(fmu_path("quadftc"))
    hover = d["m"] * d["g"] / 4
    c = draw_cases(4000, 1, d["m"], d["g"], tell=True)
    told = np.array([x["told"] for x in c], bool)
    tau = np.array([x["motor_tau"] for x in c])
    assert 0.45 < told.mean() < 0.55 and tau[told].max() > 0.045 and tau[~told].max() <= 0.020 and tau.min() >= 0
    for x in c:
        e = x["entry"]
        assert ("motor_tau" in e["ctrl"]) == bool(x["told"]) and e["plant"]["motor_tau"] == x["motor_tau"]
        assert e["ctrl"]["F_max"] == e["plant"]["F_max"] and 2.2 <= e["ctrl"]["F_max"] / hover <= 4.0
        assert 0.9 * d["m"] <= e["plant"]["m"] <= 1.1 * d["m"] and e["plant"]["seed"] == x["id"]
        assert 10.0 <= x["t_fault"] <= 20.0 and e["stop"] == x["t_fault"] + 20.0
        assert x["loss"] == 1.0 or 0.3 <= x["loss"] < 1.0
    assert {x["step"] for x in c} == {1e-3, 2e-3, 5e-3, 10e-3, 20e-3}
    assert {x["entry"]["reference"] for x in c} == {"takeoff", "circle", "line"}
    assert 0.45 < np.mean([x["loss"] == 1.0 for x in c]) < 0.55 and 0.45 < np.mean([x["noise"] for x in c]) < 0.55
    # switched off (FMUs without the controller's motor_tau): never told, the same draws otherwise
    off = draw_cases(4000, 1, d["m"], d["g"], tell=False)
    assert not any(x["told"] or "motor_tau" in x["entry"]["ctrl"] for x in off) and max(x["motor_tau"] for x in off) <= 0.020
    assert [x["rotor"] for x in off] == [x["rotor"] for x in c]


def test_vehicles_scaled_from_the_papers():
    # --vehicle-mass: the same draws otherwise, the vehicle on both FMUs scaled to mu, F_max with
    # the hover thrust; the paper's vehicle at mu = 1 (scaled_vehicle is the identity there)
    d = controller_defaults(fmu_path("quadftc"))
    base = draw_cases(500, 1, d["m"], d["g"], tell=True)
    c = draw_cases(500, 1, d["m"], d["g"], tell=True, vehicle_mass=(0.25, 4.0), vehicle=d["vehicle"])
    mu = np.array([x["vehicle_mass"] for x in c])
    assert mu.min() >= 0.25 and mu.max() <= 4.0 and mu.min() < 0.3 and mu.max() > 3.5
    assert 0.4 < np.mean(mu < 1.0) < 0.6  # log-uniform: half below the paper's
    assert all(x["vehicle_mass"] == 1.0 for x in base)
    for x, y in zip(c, base):
        assert {k: x[k] for k in ("rotor", "loss", "step", "flight", "told")} == {k: y[k] for k in ("rotor", "loss", "step", "flight", "told")}
        e, m = x["entry"], x["vehicle_mass"]
        assert e["ctrl"]["m"] == pytest.approx(d["m"] * m) and e["plant"]["m"] == pytest.approx(d["m"] * m * x["mass_ratio"])
        assert e["ctrl"]["Ix"] == e["plant"]["Ix"] == pytest.approx(d["vehicle"]["Ix"] * m ** (5 / 3))
        assert e["ctrl"]["F_max"] == pytest.approx(y["entry"]["ctrl"]["F_max"] * m)
        # the spin rate of a rotor loss, (d/b) m g / K3, is kept
        spin = lambda v: v["d"] / v["b"] * v["m"] / v["K3"]
        assert spin(e["ctrl"]) == pytest.approx(spin(d["vehicle"]))
    assert scaled_vehicle(d["vehicle"], 1.0) == d["vehicle"]


def test_same_seed_same_cases_same_results(twice):
    a, b, sa, sb = twice
    assert rows(a) == rows(b)  # also with another batch size
    assert sa == sb


def test_the_native_and_the_fmpy_engine_give_the_same_rows(twice, tmp_path):
    a = twice[0]
    run_campaign(20, 7, tmp_path, workers=2, inject_failure=[5], engine="fmpy", **KW)
    same_rows(rows(a), rows(tmp_path))
    assert sum(int(r["detected"] or 0) for r in rows(a)) >= 5  # the runs are real: faults are detected


def test_a_run_forced_to_fail_is_reported_and_the_rest_complete(twice):
    a, _, s, _ = twice
    r = rows(a)
    assert len(r) == 20 and [int(x["id"]) for x in r] == list(range(20))
    bad = [x for x in r if x["status"] != "ok"]
    assert [int(x["id"]) for x in bad] == [5]
    assert "setting" in bad[0]["error"] and " m" in bad[0]["error"], bad[0]["error"]
    assert s["completed"] == 19 and s["failed_runs"] == 1


def test_the_summary_matches_the_rows(twice):
    a, _, s, _ = twice
    ok = [x for x in rows(a) if x["status"] == "ok"]
    k = sum(int(x["survived"]) for x in ok)
    assert s["survival"]["n"] == len(ok) and s["survival"]["survived"] == k
    assert s["survival"]["rate"] == pytest.approx(k / len(ok))
    assert tuple(s["survival"]["ci95"]) == pytest.approx(wilson(k, len(ok))[1:])
    for name, g in s["groups"].items():
        assert sum(v["n"] for v in g.values()) == len(ok), name
        assert sum(v["survived"] for v in g.values()) == k, name
    assert s["false_alarm_rate"] == pytest.approx(sum(int(x["false_alarm"]) for x in ok) / len(ok))
    assert s["false_alarms"] == sum(int(x["false_alarm"]) for x in ok)
    assert s["lost_after_false_alarm"] == sum(x["false_alarm"] == "1" and x["survived"] == "0" for x in ok)
    dt = sorted(float(x["t_detect"]) * 1e3 for x in ok if x["detected"] == "1")
    assert s["detection_time_ms"]["max"] == pytest.approx(dt[-1])
    md = (a / "summary.md").read_text()
    assert md.startswith("runs: 20") and "| step 20 ms |" in md and "flight line" in md
    assert (a / "campaign.png").stat().st_size > 10_000


def test_a_campaign_resumes_without_rerunning(twice):
    a, _, _, _ = twice
    first = rows(a)
    s = run_campaign(24, 7, a, workers=2, inject_failure=[5], **KW)
    r = rows(a)
    assert len(r) == 24 and r[:20] == first
    assert s["runs"] == 24


def test_a_campaign_of_other_fmus_is_not_resumed(twice, tmp_path):
    # Rows of another build must not be mixed with (or pass for) this build's.
    a, _, _, _ = twice
    out = tmp_path / "other"
    shutil.copytree(a, out)
    meta = json.loads((out / "campaign.json").read_text())
    assert len(meta["build"]) == 16
    meta["build"] = "0" * 16
    (out / "campaign.json").write_text(json.dumps(meta))
    with pytest.raises(SystemExit, match="other FMUs"):
        run_campaign(24, 7, out, workers=2, **KW)
    assert rows(out) == rows(a)


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_on_a_scheduler_with_two_workers_a_killed_worker_loses_no_run(tmp_path):
    dask = str(Path(sys.executable).parent / "dask")
    addr = f"tcp://127.0.0.1:{free_port()}"
    procs = [subprocess.Popen([dask, "scheduler", "--host", "127.0.0.1", "--port", addr.rsplit(":", 1)[1],
                               "--no-dashboard"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)]
    try:
        from dask.distributed import Client
        time.sleep(1.0)
        workers = [subprocess.Popen([dask, "worker", addr, "--nthreads", "1", "--no-nanny", "--host", "127.0.0.1",
                                     "--no-dashboard"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
                   for _ in range(2)]
        procs += workers
        with Client(addr, timeout=30) as c:
            c.wait_for_workers(2, timeout=60)
        out = tmp_path / "campaign"
        kw = dict(window=(3.0, 5.0), after=10.0, progress=False)
        seen = {}

        def kill_one_when_runs_finish():
            t0 = time.time()
            while time.time() - t0 < 120:
                n = len(read_rows(out / "results.csv"))
                if n >= 4:
                    seen["rows_at_kill"] = n
                    workers[0].send_signal(signal.SIGKILL)
                    return
                time.sleep(0.02)

        killer = threading.Thread(target=kill_one_when_runs_finish)
        killer.start()
        s = run_campaign(40, 11, out, scheduler=addr, batch=2, **kw)
        killer.join()
        assert workers[0].wait(timeout=10) == -signal.SIGKILL and 4 <= seen["rows_at_kill"] < 40
        r = rows(out)
        assert [int(x["id"]) for x in r] == list(range(40)) and all(x["status"] == "ok" for x in r), r
        assert s["completed"] == 40
        # the same rows as the same cases run here, in this process
        d = controller_defaults(fmu_path("quadftc"))
        cases = draw_cases(40, 11, d["m"], d["g"], d["motor_tau"], (3.0, 5.0), 10.0)
        here = run_batch(cases, payload_files("native"), "native")
        same_rows(r, [{k: ("" if v is None else str(v)) for k, v in x.items()} for x in here], tol=0.0)
    finally:
        for p in procs:
            if p.poll() is None:
                p.kill()
            p.wait()


def test_the_thrust_margin():
    # A total loss at 2.2 x the controller's hover thrust on a plant 10 % heavier: the two rotors
    # left lift exactly its weight. A 0.5 loss at 4 x on the nominal mass: 3 x its weight.
    row = {"f_max_x_hover": "2.2", "loss": "1.0", "mass_ratio": "1.1"}
    assert thrust_margin(row) == pytest.approx(1.0)
    assert thrust_margin({"f_max_x_hover": "4", "loss": "0.5", "mass_ratio": "1"}) == pytest.approx(3.0)
    assert effective_delay({"step": "0.02", "motor_tau": "0.05"}) == pytest.approx(0.06)


def test_wilson_interval():
    p, lo, hi = wilson(95, 100)
    assert p == 0.95 and 0.888 < lo < 0.889 and 0.978 < hi < 0.979  # the textbook interval [0.888, 0.978]
    assert all(math.isnan(x) for x in wilson(0, 0))
    assert CASE_FIELDS[0] == "id"


def test_payload_folders_are_shared_and_stale_ones_removed(tmp_path, monkeypatch):
    # each build's FMUs and driver (about 33 MB) went to the temporary directory and stayed there
    from quadftc_sim import campaign

    monkeypatch.setattr(campaign.tempfile, "tempdir", str(tmp_path))
    monkeypatch.setattr(campaign, "_FILES", {})
    old = time.time() - 2 * campaign.STALE_AFTER
    stale, half, recent = (tmp_path / n for n in ("quadftc-campaign-0123", "quadftc-campaign-4567-x", "quadftc-campaign-89ab"))
    for d in (stale, half, recent):
        d.mkdir()
    (stale / ".complete").write_text("")
    (recent / ".complete").write_text("")
    os.utime(stale / ".complete", (old, old))
    os.utime(half, (old, old))
    other = tmp_path / "someone-else"
    other.mkdir()
    os.utime(other, (old, old))
    d = campaign._materialise({"catalog.toml": b"x = 1\n"})
    assert (d / "catalog.toml").read_bytes() == b"x = 1\n" and (d / ".complete").exists()
    assert not stale.exists() and not half.exists(), "stale payload folders are removed"
    assert recent.exists() and other.exists(), "a folder in use, or not the campaign's, stays"
    # the same payload again: the same folder, its use recorded
    os.utime(d / ".complete", (old, old))
    assert campaign._materialise({"catalog.toml": b"x = 1\n"}) == d
    assert time.time() - (d / ".complete").stat().st_mtime < 60


def test_a_campaign_run_from_the_command_line_keeps_one_driver_per_worker(tmp_path):
    # run as `python -m quadftc_sim.campaign` (what cargo xtask campaign does), every task started
    # a quadsim driver of its own and left it waiting on its input until the worker ended
    cmd = [sys.executable, "-m", "quadftc_sim.campaign", "--runs", "40", "--seed", "3", "--workers", "1",
           "--batch", "4", "--fault-window", "3", "4", "--after", "2", "--out", str(tmp_path / "c")]
    p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    drivers = set()
    while p.poll() is None:
        ps = [line.split(None, 2) for line in subprocess.run(["ps", "-eo", "pid,ppid,args"], capture_output=True,
                                                              text=True).stdout.splitlines()[1:]]
        parent = {int(pid): int(ppid) for pid, ppid, *_ in ps}

        def ours(pid):  # a descendant of this campaign (other campaigns may run on the machine)
            while pid > 1:
                pid = parent.get(pid, 0)
                if pid == p.pid:
                    return True
            return False

        drivers |= {int(r[0]) for r in ps if len(r) == 3 and "quadsim batch" in r[2] and ours(int(r[0]))}
        time.sleep(0.05)
    assert p.returncode == 0, p.stderr.read()[-2000:]
    assert len(rows(tmp_path / "c")) == 40
    assert 1 <= len(drivers) <= 2, f"{len(drivers)} drivers for 10 tasks on one worker"
