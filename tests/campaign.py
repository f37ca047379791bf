"""Fault-injection campaigns: N randomised rotor failures, each a co-simulation of quadftc.fmu
with quadplant.fmu (the fmpy harness), run as Dask tasks on a LocalCluster (one worker per core)
or on an existing cluster (--scheduler tcp://host:port).

    cargo xtask campaign --runs 1000 --seed 1 [--scheduler tcp://host:port] [--out DIR]

The case distribution (all draws from numpy's PCG64 seeded with --seed, in case order, so the
same seed gives the same cases; run i uses plant noise seed i):
- failed rotor: uniform over 1..4
- fault time: uniform over [10, 20] s (--fault-window), the run ends 20 s after it (--after)
- loss of effectiveness: total (1.0) with probability 1/2, else uniform over [0.3, 1.0)
- F_max (both FMUs): uniform over [2.2, 4.0] x hover thrust
- sensor noise: the test noise of DESIGN.md with probability 1/2
- communication step: 1, 2 or 5 ms, equally likely
- flight: hover at 1 m, or the circle of Scenario 2, equally likely
The controller runs its defaults (ftc_mode 2, the physical FTC) on the rigid-body plant with
thrust limits (the physical setting).

Per run: detected (failed_rotor = the failed rotor), detection time, false alarm (a flag before
the fault, or on another rotor), survived (not lost: |z - z_ref| <= 0.5 m and no crash for the
whole run after the fault), max altitude drop, max horizontal excursion, horizontal tracking RMS
after the fault, crashed. The FMU files travel to the workers with the tasks; a run that raises,
or whose worker dies, is recorded as failed with its error. Results are appended to
<out>/results.csv as runs finish, so a campaign can be resumed: runs already there are skipped.
"""

from __future__ import annotations

import argparse
import csv
import hashlib
import json
import math
import os
import sys
import tempfile
import time
import traceback
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from harness import ROOT, Experiment, fmu_path, references  # noqa: E402

HOVER = 0.65 * 9.81 / 4.0
FIELDS = ["id", "status", "rotor", "t_fault", "loss", "f_max", "noise", "step", "flight", "detected", "t_detect",
          "false_alarm", "survived", "crashed", "alt_drop", "horiz_max", "horiz_rms", "error"]
RECORD = ["z", "x", "y", "failed_rotor", "crashed"]


@dataclass
class Case:
    id: int
    rotor: int
    t_fault: float
    loss: float
    f_max: float
    noise: bool
    step: float
    flight: str
    stop: float
    extra: dict = field(default_factory=dict)


def draw_cases(n: int, seed: int, window=(10.0, 20.0), after=20.0) -> list[Case]:
    rng = np.random.Generator(np.random.PCG64(seed))
    cases = []
    for i in range(n):
        rotor = int(rng.integers(1, 5))
        t_fault = float(rng.uniform(*window))
        loss = 1.0 if rng.random() < 0.5 else float(rng.uniform(0.3, 1.0))
        f_max = float(rng.uniform(2.2, 4.0)) * HOVER
        noise = bool(rng.random() < 0.5)
        step = [1e-3, 2e-3, 5e-3][int(rng.integers(0, 3))]
        flight = "circle" if rng.random() < 0.5 else "hover"
        cases.append(Case(i, rotor, t_fault, loss, f_max, noise, step, flight, t_fault + after))
    return cases


_FMU_CACHE: dict[str, Path] = {}


def _materialise(fmus: dict[str, bytes]) -> dict[str, Path]:
    """Writes the FMU bytes a task brought into a per-process temporary folder (once)."""
    out = {}
    for name, data in fmus.items():
        key = hashlib.sha256(data).hexdigest()[:16]
        if key not in _FMU_CACHE:
            d = Path(tempfile.mkdtemp(prefix=f"campaign-{name}-"))
            p = d / f"{name}.fmu"
            p.write_bytes(data)
            _FMU_CACHE[key] = p
        out[name] = _FMU_CACHE[key]
    return out


def run_case(case: Case, fmus: dict[str, bytes]) -> dict:
    """One co-simulation; never raises: an error becomes a failed row."""
    row = {k: "" for k in FIELDS}
    row.update(id=case.id, rotor=case.rotor, t_fault=case.t_fault, loss=case.loss, f_max=case.f_max,
               noise=int(case.noise), step=case.step, flight=case.flight)
    try:
        paths = _materialise(fmus)
        kind = "scenario2" if case.flight == "circle" else "scenario1"
        extra = {("plant", "seed"): case.id}
        extra.update({tuple(k.split(".", 1)): v for k, v in case.extra.items()})
        e = Experiment(kind, setting="physical", rotor=case.rotor, t_fault=case.t_fault, loss=case.loss, noise=case.noise,
                       stop=case.stop, step=case.step, f_max=case.f_max, extra=extra)
        tr = e.run(paths["quadftc"], paths["quadplant"], record=RECORD, validate=False)
        row.update(status="ok", **metrics(e, tr))
    except Exception as err:  # recorded, never lost
        row.update(status="failed", error=f"{type(err).__name__}: {err}".replace("\n", " | ")[:2000])
    return row


def metrics(e: Experiment, tr) -> dict:
    t, z, x, y = tr.time, tr["z"], tr["x"], tr["y"]
    ref = np.array([references(e.kind, ti) for ti in t])
    after = t >= e.t_fault
    failed = tr["failed_rotor"]
    flagged = np.nonzero(failed != 0)[0]
    first = int(failed[flagged[0]]) if len(flagged) else 0
    t_first = t[flagged[0]] if len(flagged) else math.inf
    detected = first == e.rotor and t_first >= e.t_fault - 1e-9
    false_alarm = len(flagged) > 0 and (t_first < e.t_fault - 1e-9 or first != e.rotor)
    horiz = np.hypot(x - ref[:, 0], y - ref[:, 1])
    crashed = bool(tr["crashed"].any())
    lost = crashed or bool(np.any(np.abs(z - ref[:, 2])[after] > 0.5)) or not np.all(np.isfinite(z))
    return {
        "detected": int(detected),
        "t_detect": (t_first - e.t_fault) if detected else "",
        "false_alarm": int(false_alarm),
        "survived": int(not lost),
        "crashed": int(crashed),
        "alt_drop": float(np.max((ref[:, 2] - z)[after])),
        "horiz_max": float(np.max(horiz[after])),
        "horiz_rms": float(np.sqrt(np.mean(horiz[after] ** 2))),
    }


# ------------------------------------------------------------------------------ results


def read_rows(path: Path) -> list[dict]:
    if not path.exists():
        return []
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def wilson(k: int, n: int, z: float = 1.959964) -> tuple[float, float, float]:
    """Proportion and its 95 % Wilson score interval."""
    if n == 0:
        return (math.nan, math.nan, math.nan)
    p = k / n
    d = 1 + z * z / n
    c = (p + z * z / (2 * n)) / d
    h = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / d
    return (p, max(0.0, c - h), min(1.0, c + h))


def summarise(rows: list[dict]) -> dict:
    ok = [r for r in rows if r["status"] == "ok"]
    failed = [r for r in rows if r["status"] != "ok"]

    def rate(sel):
        k = sum(int(r["survived"]) for r in sel)
        p, lo, hi = wilson(k, len(sel))
        return {"n": len(sel), "survived": k, "rate": p, "ci95": [lo, hi]}

    def band(r, key, edges):
        v = float(r[key])
        for a, b in zip(edges[:-1], edges[1:]):
            if a <= v < b or (b == edges[-1] and v == b):
                return f"[{a:g}, {b:g})"
        return "other"

    fmax_edges = [2.2, 2.65, 3.1, 3.55, 4.0]
    loss_edges = [0.3, 0.6, 0.7, 1.0, 1.0000001]
    out = {
        "runs": len(rows),
        "completed": len(ok),
        "failed_runs": len(failed),
        "survival": rate(ok),
        "per_rotor": {str(k): rate([r for r in ok if int(r["rotor"]) == k]) for k in (1, 2, 3, 4)},
        "per_fmax_x_hover": {},
        "per_loss": {},
        "false_alarm_rate": (sum(int(r["false_alarm"]) for r in ok) / len(ok)) if ok else math.nan,
        "detection_rate_total_losses": None,
        "detection_time_ms": {},
    }
    for r in ok:
        out["per_fmax_x_hover"].setdefault(band({"f": float(r["f_max"]) / HOVER}, "f", fmax_edges), []).append(r)
        loss = float(r["loss"])
        key = "total (1.0)" if loss >= 1.0 else band(r, "loss", loss_edges[:-1])
        out["per_loss"].setdefault(key, []).append(r)
    out["per_fmax_x_hover"] = {k: rate(v) for k, v in sorted(out["per_fmax_x_hover"].items())}
    out["per_loss"] = {k: rate(v) for k, v in sorted(out["per_loss"].items())}
    total = [r for r in ok if float(r["loss"]) >= 1.0]
    out["detection_rate_total_losses"] = (sum(int(r["detected"]) for r in total) / len(total)) if total else math.nan
    dt = np.array([float(r["t_detect"]) * 1e3 for r in ok if r["detected"] == "1" and r["t_detect"] != ""])
    if len(dt):
        out["detection_time_ms"] = {f"p{q}": float(np.percentile(dt, q)) for q in (50, 90, 99)} | {"max": float(dt.max())}
    return out


def summary_markdown(s: dict) -> str:
    def fmt(r):
        return f"{100 * r['rate']:.1f} % [{100 * r['ci95'][0]:.1f}, {100 * r['ci95'][1]:.1f}] ({r['survived']}/{r['n']})" if r["n"] else "-"

    lines = [f"runs: {s['runs']} ({s['completed']} completed, {s['failed_runs']} failed to run)", "",
             "| group | survival, 95 % CI (survived/runs) |", "|---|---|", f"| all | {fmt(s['survival'])} |"]
    lines += [f"| rotor {k} | {fmt(v)} |" for k, v in s["per_rotor"].items()]
    lines += [f"| F_max {k} x hover | {fmt(v)} |" for k, v in s["per_fmax_x_hover"].items()]
    lines += [f"| loss {k} | {fmt(v)} |" for k, v in s["per_loss"].items()]
    lines += ["", f"false-alarm rate: {100 * s['false_alarm_rate']:.2f} %; detection of total losses: "
              f"{100 * s['detection_rate_total_losses']:.1f} %; detection time (ms): "
              + ", ".join(f"{k} {v:.1f}" for k, v in s["detection_time_ms"].items())]
    return "\n".join(lines) + "\n"


def figures(rows: list[dict], out: Path, window=(10.0, 20.0)) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    ok = [r for r in rows if r["status"] == "ok"]
    if not ok:
        return
    fig, ax = plt.subplots(1, 3, figsize=(15, 4))
    for a, key, scale, label, edges in ((ax[0], "t_fault", 1.0, "fault time [s]", np.linspace(window[0], window[1], 11)),
                                        (ax[1], "f_max", 1 / HOVER, "F_max [x hover thrust]", np.linspace(2.2, 4.0, 10))):
        v = np.array([float(r[key]) * scale for r in ok])
        s = np.array([int(r["survived"]) for r in ok])
        idx = np.clip(np.digitize(v, edges) - 1, 0, len(edges) - 2)
        centres, rates, lo, hi = [], [], [], []
        for b in range(len(edges) - 1):
            sel = s[idx == b]
            if len(sel):
                p, l, h = wilson(int(sel.sum()), len(sel))
                centres.append(0.5 * (edges[b] + edges[b + 1]))
                rates.append(p)
                lo.append(max(0.0, p - l))
                hi.append(max(0.0, h - p))
        a.errorbar(centres, rates, yerr=[lo, hi], fmt="o-", capsize=3)
        a.set_ylim(-0.05, 1.05)
        a.set_xlabel(label)
        a.set_ylabel("survival rate (95 % CI)")
        a.grid(alpha=0.3)
    drops = np.array([float(r["alt_drop"]) for r in ok])
    ax[2].hist(np.clip(drops, -0.1, 1.5), bins=40)
    ax[2].set_xlabel("max altitude drop after the fault [m] (clipped at 1.5)")
    ax[2].set_ylabel("runs")
    fig.tight_layout()
    fig.savefig(out / "campaign.png", dpi=90)
    plt.close(fig)


# ------------------------------------------------------------------------------ execution


def run_campaign(runs: int, seed: int, out: Path, scheduler: str | None = None, workers: int | None = None,
                 window=(10.0, 20.0), after: float = 20.0, inject_failure: list[int] = (), progress: bool = True) -> dict:
    from dask.distributed import Client, LocalCluster, as_completed

    out.mkdir(parents=True, exist_ok=True)
    results = out / "results.csv"
    meta = {"runs": runs, "seed": seed, "window": list(window), "after": after}
    meta_path = out / "campaign.json"
    if meta_path.exists() and results.exists():
        old = json.loads(meta_path.read_text())
        if {k: old.get(k) for k in ("seed", "window", "after")} != {k: meta[k] for k in ("seed", "window", "after")}:
            raise SystemExit(f"{out} holds a campaign with other settings ({old}); use another --out")
    meta_path.write_text(json.dumps(meta))
    cases = draw_cases(runs, seed, window, after)
    for i in inject_failure:  # a testing aid: a corrupted parameter that the FMU must reject
        cases[i].extra["plant.m"] = float("nan")
    done = {int(r["id"]) for r in read_rows(results)}
    todo = [c for c in cases if c.id not in done]
    fmus = {n: fmu_path(n).read_bytes() for n in ("quadftc", "quadplant")}
    cluster = None
    if scheduler:
        client = Client(scheduler)
    else:
        cluster = LocalCluster(n_workers=workers or os.cpu_count() or 1, threads_per_worker=1, processes=True,
                               dashboard_address=None)
        client = Client(cluster)
    try:
        if todo:
            payload = client.scatter(fmus, broadcast=True)
            futures = {client.submit(run_case, c, payload, key=f"case-{seed}-{c.id}", pure=False): c for c in todo}
            new_file = not results.exists()
            with open(results, "a", newline="") as f:
                w = csv.DictWriter(f, fieldnames=FIELDS)
                if new_file:
                    w.writeheader()
                bar = None
                if progress:
                    from tqdm import tqdm
                    bar = tqdm(total=len(todo), desc="campaign", unit="run", file=sys.stderr)
                for fut in as_completed(futures):
                    c = futures[fut]
                    try:
                        row = fut.result()
                    except Exception as err:  # the worker died, or the task could not run
                        row = {k: "" for k in FIELDS} | {"id": c.id, "status": "failed", "rotor": c.rotor, "t_fault": c.t_fault,
                                                         "loss": c.loss, "f_max": c.f_max, "noise": int(c.noise), "step": c.step,
                                                         "flight": c.flight, "error": f"{type(err).__name__}: {err}"[:2000]}
                    w.writerow(row)
                    f.flush()
                    if bar:
                        bar.update(1)
                if bar:
                    bar.close()
    finally:
        client.close()
        if cluster:
            cluster.close()
    rows = sorted(read_rows(results), key=lambda r: int(r["id"]))
    with open(results, "w", newline="") as f:  # in case order, for comparison
        w = csv.DictWriter(f, fieldnames=FIELDS)
        w.writeheader()
        w.writerows(rows)
    s = summarise(rows)
    (out / "summary.json").write_text(json.dumps(s, indent=2))
    (out / "summary.md").write_text(summary_markdown(s))
    figures(rows, out, window)
    return s


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--runs", type=int, default=100)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--scheduler", help="address of an existing Dask scheduler (default: a LocalCluster)")
    ap.add_argument("--workers", type=int, help="LocalCluster workers (default: one per core)")
    ap.add_argument("--out", type=Path, default=ROOT / "target" / "campaign")
    ap.add_argument("--fault-window", type=float, nargs=2, default=(10.0, 20.0))
    ap.add_argument("--after", type=float, default=20.0, help="seconds flown after the fault")
    ap.add_argument("--inject-failure", type=int, nargs="*", default=[], help="case ids to corrupt (testing aid)")
    a = ap.parse_args(argv)
    t0 = time.time()
    s = run_campaign(a.runs, a.seed, a.out, a.scheduler, a.workers, tuple(a.fault_window), a.after, a.inject_failure)
    print(summary_markdown(s))
    print(f"{s['runs']} runs in {a.out} ({time.time() - t0:.0f} s wall clock)")


if __name__ == "__main__":
    main()
