"""Fault-injection campaigns: N randomised rotor failures, each a co-simulation of quadftc.fmu
with quadplant.fmu, run as Dask tasks on a LocalCluster (one worker per core) or on an existing
cluster (--scheduler tcp://host:port); and healthy campaigns (--healthy): N randomised flights
without a fault, with raw reference steps and ramps, where every flag is a false alarm.

    cargo xtask campaign --runs 10000 --seed 1 [--engine native|fmpy] [--scheduler tcp://host:port] [--out DIR]
        [--raw-steps yes|no] [--vehicle-mass LO HI]
    cargo xtask campaign --healthy --runs 10000 --seed 1 [--out DIR] [--vehicle-mass LO HI]
    cargo xtask campaign [--healthy] --wind --runs 1000 --seed 606 [--workers 1]

--wind: the wind classes, a total loss of a rotor during a cruise at 0 to 12 m/s in wind,
turbulence and drag (quadftc_sim.wind_campaign, which describes them; streams of their own:
without --wind every seed draws the cases it drew before them).

Each case is an entry of the experiment catalogue (experiments/catalog.toml's format) on the
"physical" preset. The case distribution (numpy PCG64 seeded with --seed, drawn in case order,
so the same seed gives the same cases; case i uses plant noise seed i):
- failed rotor: uniform over 1..4; fault time uniform over [10, 20] s (--fault-window), the run
  ends 20 s after it (--after)
- loss of effectiveness: total (1.0) with probability 1/2, else uniform over [0.3, 1.0)
- F_max (both FMUs): uniform over [2.2, 4.0] x hover thrust (the controller's m g / 4)
- motor lag: with probability 1/2 the controller is told the plant's motor_tau (its parameter
  motor_tau), which is then uniform over [0, 50] ms; otherwise the controller is not told and the
  plant's motor_tau is uniform over [0, 20] ms. --tell-motor-tau no: never told (for FMUs
  without the controller parameter; auto: told when quadftc.fmu has it)
- plant mass: the controller's m times a factor uniform over [0.9, 1.1]
- communication step: 1, 2, 5, 10 or 20 ms; sensor noise (the catalogue's preset) with
  probability 1/2
- flight: hover at 1 m, the circle of Scenario 2, or a straight line at 3 m/s (cruise from 9 s:
  the fault comes at cruise speed), equally likely
- vehicle: the paper's; with --vehicle-mass LO HI (not part of issue 17's distribution) a vehicle
  of the paper's scaled to a mass ratio mu log-uniform over [LO, HI] on both FMUs (`scaled_vehicle`;
  drawn from its own stream, so the other draws stay those of the seed)
- raw reference steps and ramps (--raw-steps yes, the default; `fault_raw_steps`, from a stream
  of their own: with --raw-steps no a seed gives the cases of a build before them): 0 to 2 before
  the fault, 0 to 2 after it, each a raw step or ramp of x, y (up to +-2 m), z (+-1 m before the
  fault, +-0.3 m after it, never below 0.3 m) and psi (+-pi); the metrics measure against the
  raw reference (an altitude error of a raw z step counts)

The healthy campaign (`draw_healthy_cases`, streams of its own): the same flights, motor lags,
masses, ceilings, steps and vehicles, no fault, 1 to 4 raw steps or ramps per flight (also from
t = 0 in hover), noise none, the test noise or up to 3 x it, 30 s (--stop). Its summary counts the
false alarms (`false_alarms`, the rate and its 95 % Wilson interval, per class) and lists the
first of them; false_alarms.jsonl holds every flagged case's entry for `quadsim batch`.

Engines: "native" (default) sends batches of cases to `quadsim batch`, one process per Dask
worker process that keeps the FMUs loaded and resets them between runs; "fmpy" runs each case
through the fmpy harness. Both give the same rows. The FMU files, the catalogue and the driver
binary travel to the workers with the tasks. A run that raises is a failed row with its error;
a task whose worker dies is run again by Dask on another worker, so no run is lost. Rows are
appended to <out>/results.csv as tasks finish, so a campaign resumes: cases already there are
skipped, if they are of the same build (build_id: the FMUs and the catalogue; another build's
directory is refused, so that old rows never pass for new ones). At the end: results.csv in case
order, summary.md, summary.json, campaign.png (the fault campaign's).
"""

from __future__ import annotations

import argparse
import csv
import hashlib
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
import time
import traceback
from pathlib import Path

import numpy as np

from .catalog import CATALOG_DIR, Catalog
from .harness import ROOT, fmu_path
from .metrics import columns, metrics

FLIGHTS = {"hover": "takeoff", "circle": "circle", "line": "line"}
STEPS = [1e-3, 2e-3, 5e-3, 10e-3, 20e-3]
TELL_STEP = os.environ.get("QUADFTC_TELL_STEP", "1") == "1"
CASE_FIELDS = ["id", "rotor", "t_fault", "loss", "f_max", "f_max_x_hover", "motor_tau", "told", "mass_ratio",
               "noise", "step", "flight", "vehicle_mass", "raw_before", "raw_after", "raw_max"]
FIELDS = CASE_FIELDS + ["status", "detected", "t_detect", "false_alarm", "survived", "crashed", "alt_drop",
                        "horiz_max", "horiz_rms", "error"]


def controller_defaults(ctrl_fmu: Path) -> dict:
    """The controller's start values of m and g, whether it has the parameter motor_tau, and its
    vehicle (the parameters of VEHICLE_SCALING by name)."""
    from fmpy import read_model_description

    v = {x.name: x for x in read_model_description(str(ctrl_fmu)).modelVariables}
    return {"m": float(v["m"].start), "g": float(v["g"].start), "motor_tau": "motor_tau" in v,
            "vehicle": {k: float(v[k].start) for k in VEHICLE_SCALING if k in v}}


# The paper's vehicle (quadftc's defaults) and how each parameter scales with the length scale
# lam = mu^(1/3) of a vehicle of mass ratio mu: inertia m L^2; the same disk loading, so rotor
# speed ~ lam^-1/2 and b ~ lam^4; drag torque ~ thrust x rotor radius, d ~ lam^5; rotor inertia
# mass x radius^2; rotational drag ~ lam^4, which keeps the spin rate (d/b) m g / K3 of a
# rotor loss; translational drag ~ frontal area.
VEHICLE_SCALING = {"m": 3, "L": 1, "Ix": 5, "Iy": 5, "Iz": 5, "b": 4, "d": 5, "J_m": 5,
                   "K1": 4, "K2": 4, "K3": 4, "K4": 2, "K5": 2, "K6": 2}


def mass_ratio_draw(rng: np.random.Generator, bounds: tuple[float, float] | None) -> float:
    """A vehicle's mass ratio, log-uniform over `bounds` (1 without them). The logarithm and the
    exponential are the C library's (math), not numpy's: numpy's exp changed in its last bit
    between releases (2.4.6 draws case 25 of seed 3 one ulp from what earlier ones drew), and a
    campaign seed must draw the same cases whatever numpy is installed."""
    if not bounds:
        return 1.0
    return math.exp(rng.uniform(math.log(bounds[0]), math.log(bounds[1])))


def scaled_vehicle(paper: dict, mu: float) -> dict:
    """The paper's vehicle parameters (`paper`, by name) scaled to mass ratio mu."""
    lam = mu ** (1.0 / 3.0)
    return {k: paper[k] * lam**e for k, e in VEHICLE_SCALING.items()}


# The raw reference additions (experiments/catalog.toml: ref_steps, ref_ramps): the largest step
# of x and y (m), of z (m) and of psi (rad); the flights' altitude (every flight is at 1 m) and
# the lowest a raw z reference may take the vehicle.
RAW_XY, RAW_Z, RAW_PSI = 2.0, 1.0, math.pi
FLIGHT_Z, LOWEST_Z = 1.0, 0.3


class RawBudget:
    """What the raw z and psi additions of one flight may still add: the sums of each sign stay
    within bounds, so that no combination of them in time (ramps may overlap) takes z below
    LOWEST_Z or psi beyond +-pi."""

    def __init__(self):
        self.z, self.psi = [0.0, 0.0], [0.0, 0.0]

    @staticmethod
    def take(u: float, limit: float, lo_room: float, hi_room: float, sums: list) -> float:
        lo, hi = max(-limit, -lo_room - sums[0]), min(limit, hi_room - sums[1])
        v = lo + (hi - lo) * u
        sums[v > 0] += v
        return v


def raw_addition(rng: np.random.Generator, t_lo: float, t_hi: float, budget: RawBudget, z_max: float = RAW_Z,
                 at: float | None = None, ramp_end: float = math.inf) -> tuple[str, dict]:
    """One raw addition, ("step" | "ramp", its catalogue table): at a time uniform over
    [t_lo, t_hi] (or `at`), a ramp with probability 1/3 (over 0.1 to 3 s, ending by ramp_end),
    moving each of x, y, z, psi with probability 1/2 (at least one): x, y uniform over +-2 m,
    z over +-z_max and psi over +-pi within `budget`. Every addition takes the same number of
    draws."""
    u = rng.random(12)
    t = float(t_lo + (t_hi - t_lo) * u[0]) if at is None else at
    ramp = at is None and u[1] < 1.0 / 3.0
    moves = u[2:6] < 0.5
    if not moves.any():
        moves[int(4 * u[6])] = True
    x = float(RAW_XY * (2 * u[7] - 1)) if moves[0] else 0.0
    y = float(RAW_XY * (2 * u[8] - 1)) if moves[1] else 0.0
    z = budget.take(float(u[9]), z_max, FLIGHT_Z - LOWEST_Z, math.inf, budget.z) if moves[2] else 0.0
    psi = budget.take(float(u[10]), RAW_PSI, math.pi, math.pi, budget.psi) if moves[3] else 0.0
    v = {"x": x, "y": y, "z": z, "psi": psi}
    if ramp:
        return "ramp", {"start": t, "duration": float(min(0.1 + 2.9 * u[11], max(0.1, ramp_end - t)))} | v
    return "step", {"at": t} | v


def _raw_time(addition: tuple[str, dict]) -> float:
    return addition[1]["at"] if addition[0] == "step" else addition[1]["start"]


def raw_size(tables: list[dict]) -> float:
    """The largest position addition (m) of any raw step or ramp."""
    return max((max(abs(a["x"]), abs(a["y"]), abs(a["z"])) for a in tables), default=0.0)


def fault_raw_steps(rng: np.random.Generator, t_fault: float, after: float) -> tuple[int, int, dict]:
    """The fault campaign's raw additions of one case: 0 to 2 before the fault, from the end of
    the take-off to 5 s before it (so that a z step has settled when the fault comes: the metrics
    measure the altitude error against the raw reference), and 0 to 2 after it, from 0.5 s after
    it over half the flight after it, with z steps of 0.3 m at most together (a larger raw z step
    would be "lost", an altitude error above 0.5 m, by itself). (before, after, the entry's
    ref_steps and ref_ramps)."""
    n_before, n_after = (int(k) for k in rng.integers(0, 3, size=2))
    budget = RawBudget()
    adds = []
    lo, hi = 4.5, t_fault - 5.0
    for _ in range(n_before if hi >= lo else 0):
        adds.append(raw_addition(rng, lo, hi, budget, ramp_end=t_fault - 2.0))
    z_room = 0.3
    for _ in range(n_after):
        adds.append(raw_addition(rng, t_fault + 0.5, t_fault + 0.5 * after, budget, z_max=z_room))
        z_room = max(0.0, z_room - abs(adds[-1][1]["z"]))
    n_before = len(adds) - n_after
    adds.sort(key=_raw_time)  # in time order, for the reader
    tables = {"ref_steps": [a for k, a in adds if k == "step"], "ref_ramps": [a for k, a in adds if k == "ramp"]}
    return n_before, n_after, {k: v for k, v in tables.items() if v}


def draw_cases(n: int, seed: int, m: float, g: float, tell: bool, window=(10.0, 20.0), after=20.0,
               vehicle_mass=None, vehicle: dict | None = None, raw_steps: bool = True) -> list[dict]:
    """The case table: one dict per case (CASE_FIELDS and the catalogue entry under "entry").
    `vehicle_mass` (lo, hi): the vehicle scaled from `vehicle` (the controller's parameters by
    name) to a mass ratio log-uniform over [lo, hi], the same on both FMUs. `raw_steps`: raw
    reference steps and ramps before and after the fault (fault_raw_steps), drawn from their own
    stream: the other draws are those of the seed without them."""
    rng = np.random.Generator(np.random.PCG64(seed))
    rng_vehicle = np.random.Generator(np.random.PCG64([seed, 1]))
    rng_raw = np.random.Generator(np.random.PCG64([seed, 2]))
    hover = m * g / 4.0
    cases = []
    for i in range(n):
        rotor = int(rng.integers(1, 5))
        t_fault = float(rng.uniform(*window))
        loss = 1.0 if rng.random() < 0.5 else float(rng.uniform(0.3, 1.0))
        k = float(rng.uniform(2.2, 4.0))
        told = bool(rng.random() < 0.5) and tell
        tau = float(rng.uniform(0.0, 0.050 if told else 0.020))
        mass_ratio = float(rng.uniform(0.9, 1.1))
        step = STEPS[int(rng.integers(0, len(STEPS)))]
        noise = bool(rng.random() < 0.5)
        flight = list(FLIGHTS)[int(rng.integers(0, len(FLIGHTS)))]
        mu = mass_ratio_draw(rng_vehicle, vehicle_mass)
        f_max = k * hover * mu
        entry = {
            "name": f"case-{i}",
            "presets": ["physical"] + (["noise"] if noise else []),
            # The master's step is known to whoever sets up the co-simulation: the controller is
            # told it (comm_step) when it is longer than the controller's Ts.
            "ctrl": {"F_max": f_max} | ({"motor_tau": tau} if told else {}) | ({"comm_step": step} if step > 1e-3 and TELL_STEP else {}),
            "plant": {"F_max": f_max, "motor_tau": tau, "m": m * mass_ratio, "seed": i},
            "reference": FLIGHTS[flight],
            "faults": [{"time": t_fault, "rotor": rotor, "loss": loss}],
            "step": step,
            "stop": t_fault + after,
        }
        if vehicle_mass:
            veh = scaled_vehicle(vehicle, mu)
            entry["ctrl"] |= veh
            entry["plant"] |= veh | {"m": veh["m"] * mass_ratio}
        before, after_n, raw = fault_raw_steps(rng_raw, t_fault, after) if raw_steps else (0, 0, {})
        entry |= raw
        cases.append({"id": i, "rotor": rotor, "t_fault": t_fault, "loss": loss, "f_max": f_max, "f_max_x_hover": k,
                      "motor_tau": tau, "told": int(told), "mass_ratio": mass_ratio, "noise": int(noise),
                      "step": step, "flight": flight, "vehicle_mass": mu, "raw_before": before, "raw_after": after_n,
                      "raw_max": raw_size(raw.get("ref_steps", []) + raw.get("ref_ramps", [])), "entry": entry})
    return cases


# ------------------------------------------------------------------------------ healthy flights

HEALTHY_CASE_FIELDS = ["id", "flight", "at_start", "n_steps", "n_ramps", "raw_max", "psi_max", "f_max",
                       "f_max_x_hover", "motor_tau", "told", "mass_ratio", "noise", "step", "vehicle_mass"]
HEALTHY_FIELDS = HEALTHY_CASE_FIELDS + ["status", "false_alarm", "t_flag", "flag_rotor", "max_fault_level",
                                        "crashed", "max_tilt", "error"]
HEALTHY_STOP = 30.0


def noise_preset(catalog: Catalog | None = None) -> dict:
    """The catalogue's test noise (the plant parameters of the preset "noise")."""
    cat = catalog or Catalog.load()
    return cat.resolve({"name": "noise", "presets": ["noise"], "reference": "hold", "stop": 1.0}).plant


def flight_references(catalog: Catalog | None = None) -> dict:
    """The flights' references (FLIGHTS) as the catalogue resolves them (tables)."""
    cat = catalog or Catalog.load()
    return {f: cat.resolve({"name": f, "reference": r, "stop": 1.0}).reference for f, r in FLIGHTS.items()}


def draw_healthy_cases(n: int, seed: int, m: float, g: float, tell: bool, noise: dict, references: dict,
                       vehicle_mass=None, vehicle: dict | None = None, stop: float = HEALTHY_STOP) -> list[dict]:
    """The healthy campaign's cases (no fault; HEALTHY_CASE_FIELDS and the entry under "entry"),
    from streams of their own (numpy PCG64 seeded with [seed, 10] and, for the vehicle,
    [seed, 11]), in case order; case i uses plant noise seed i:
    - flight: hover, circle or line (the fault campaign's), equally likely; with probability 1/5
      the vehicle starts hovering at 1 m (plant z0, the flight's reference without take-off) and
      the first raw step is there from t = 0
    - 1 to 4 raw steps or ramps (raw_addition) from the end of the take-off to 4 s before the end
      (`stop`, 30 s): before and during the circle and the line
    - F_max (both FMUs) uniform over [2.2, 4.0] x hover; the motor lag, the plant mass, the
      communication step and the vehicle (`vehicle_mass`) as the fault campaign's
    - sensor noise: none, the test noise, or the test noise times a factor uniform over [1, 3],
      equally likely
    Every entry has the bound false_alarm = false: `quadsim batch` on it says whether it flags."""
    rng = np.random.Generator(np.random.PCG64([seed, 10]))
    rng_vehicle = np.random.Generator(np.random.PCG64([seed, 11]))
    hover = m * g / 4.0
    cases = []
    for i in range(n):
        flight = list(FLIGHTS)[int(rng.integers(0, len(FLIGHTS)))]
        at_start = bool(rng.random() < 0.2)
        count = int(rng.integers(1, 5))
        budget = RawBudget()
        adds = [raw_addition(rng, 4.5, stop - 4.0, budget, at=0.0 if at_start and j == 0 else None,
                             ramp_end=stop - 1.0) for j in range(count)]
        adds.sort(key=_raw_time)  # in time order, for the reader
        k = float(rng.uniform(2.2, 4.0))
        told = bool(rng.random() < 0.5) and tell
        tau = float(rng.uniform(0.0, 0.050 if told else 0.020))
        mass_ratio = float(rng.uniform(0.9, 1.1))
        step = STEPS[int(rng.integers(0, len(STEPS)))]
        noise_class, u = int(rng.integers(0, 3)), float(rng.uniform(1.0, 3.0))
        scale = (0.0, 1.0, u)[noise_class]
        mu = mass_ratio_draw(rng_vehicle, vehicle_mass)
        f_max = k * hover * mu
        steps = [a for kind, a in adds if kind == "step"]
        ramps = [a for kind, a in adds if kind == "ramp"]
        reference = (references[flight] | {"takeoff": 0.0}) if at_start else FLIGHTS[flight]
        entry = {
            "name": f"healthy-{i}",
            "presets": ["physical"],
            "ctrl": {"F_max": f_max} | ({"motor_tau": tau} if told else {}) | ({"comm_step": step} if step > 1e-3 and TELL_STEP else {}),
            "plant": {"F_max": f_max, "motor_tau": tau, "m": m * mass_ratio, "seed": i}
                     | ({"z0": FLIGHT_Z} if at_start else {}) | {name: v * scale for name, v in noise.items() if scale > 0},
            "reference": reference,
            "step": step,
            "stop": stop,
            "bounds": {"false_alarm": False},
        } | ({"ref_steps": steps} if steps else {}) | ({"ref_ramps": ramps} if ramps else {})
        if vehicle_mass:
            veh = scaled_vehicle(vehicle, mu)
            entry["ctrl"] |= veh
            entry["plant"] |= veh | {"m": veh["m"] * mass_ratio}
        cases.append({"kind": "healthy", "id": i, "flight": flight, "at_start": int(at_start), "n_steps": len(steps),
                      "n_ramps": len(ramps), "raw_max": raw_size(steps + ramps),
                      "psi_max": max(abs(a["psi"]) for a in steps + ramps), "f_max": f_max, "f_max_x_hover": k,
                      "motor_tau": tau, "told": int(told), "mass_ratio": mass_ratio, "noise": scale, "step": step,
                      "vehicle_mass": mu, "entry": entry})
    return cases


def healthy_row_of(case: dict, m: dict | None = None, error: str | None = None) -> dict:
    """A healthy run's row: the case and whether (when, which rotor) it flagged."""
    row = {k: case[k] for k in HEALTHY_CASE_FIELDS} | {k: "" for k in HEALTHY_FIELDS if k not in HEALTHY_CASE_FIELDS}
    if m is None:
        return row | {"status": "failed", "error": (error or "")[:2000].replace("\n", " | ")}
    flagged = m["first_flag_time"] is not None
    return row | {"status": "ok", "false_alarm": int(m["false_alarm"]),
                  "t_flag": m["first_flag_time"] if flagged else "", "flag_rotor": m["first_flag_rotor"] if flagged else "",
                  "max_fault_level": m["max_fault_level"], "crashed": int(m["crashed"]), "max_tilt": m["max_tilt_deg"]}


def row_of(case: dict, m: dict | None = None, error: str | None = None) -> dict:
    """A result row: the case and what the run gave (or its error)."""
    if case.get("kind") == "healthy":
        return healthy_row_of(case, m, error)
    if case.get("kind") in ("wind", "healthy_wind"):
        from .wind_campaign import wind_row_of
        return wind_row_of(case, m, error)
    row = {k: case[k] for k in CASE_FIELDS} | {k: "" for k in FIELDS if k not in CASE_FIELDS}
    if m is None:
        return row | {"status": "failed", "error": (error or "")[:2000].replace("\n", " | ")}
    return row | {"status": "ok", "detected": int(m["detected"]),
                  "t_detect": m["detection_time"] if m["detected"] else "", "false_alarm": int(m["false_alarm"]),
                  "survived": int(not m["lost"]), "crashed": int(m["crashed"]), "alt_drop": m["max_alt_drop"],
                  "horiz_max": m["max_horiz_exc"], "horiz_rms": m["horiz_rms_after_fault"]}


# ------------------------------------------------------------------------------ on the workers

_FILES: dict[str, Path] = {}
_DRIVER: dict[Path, subprocess.Popen] = {}


# A payload's folder not used for this long is removed when another is written: every task
# touches its folder, so no campaign still running has one this old (a build's FMUs and driver
# are about 33 MB; each rebuild left one more).
STALE_AFTER = 86400.0  # s


def _materialise(payload: dict[str, bytes]) -> Path:
    """Writes the files a task brought (FMUs, catalogue, driver) into one folder per payload on
    this machine, shared by its worker processes: named after the payload's hash, written under a
    temporary name and renamed into place, so that a campaign's tasks (and later campaigns of the
    same FMUs) reuse it instead of leaving a copy per process in the temporary directory."""
    key = hashlib.sha256(b"".join(n.encode() + hashlib.sha256(d).digest() for n, d in sorted(payload.items())))
    key = key.hexdigest()[:16]
    if key in _FILES:
        try:
            os.utime(_FILES[key] / ".complete")
        except OSError:  # removed by someone else: written again below
            del _FILES[key]
    if key not in _FILES:
        d = Path(tempfile.gettempdir()) / f"quadftc-campaign-{key}"
        if not (d / ".complete").exists():
            tmp = Path(tempfile.mkdtemp(prefix=f"quadftc-campaign-{key}-"))
            for name, data in payload.items():
                (tmp / name).write_bytes(data)
            if (tmp / "quadsim").exists():
                (tmp / "quadsim").chmod(0o755)
            (tmp / ".complete").write_text("")
            try:
                tmp.rename(d)
            except OSError:  # another process of this machine got there first: use its copy
                shutil.rmtree(tmp, ignore_errors=True)
        else:
            os.utime(d / ".complete")
        _FILES[key] = d
        _prune(d)
    return _FILES[key]


def _prune(keep: Path) -> None:
    """Removes the payload folders (and half-written ones) of this machine's temporary directory
    that no task has used for STALE_AFTER."""
    now = time.time()
    for d in keep.parent.glob("quadftc-campaign-*"):
        if d == keep or not d.is_dir():
            continue
        try:
            used = (d / ".complete").stat().st_mtime if (d / ".complete").exists() else d.stat().st_mtime
        except OSError:
            continue
        if now - used > STALE_AFTER:
            shutil.rmtree(d, ignore_errors=True)


def _driver(d: Path) -> subprocess.Popen:
    """This worker process's `quadsim batch`: started once, the FMUs stay loaded in it."""
    p = _DRIVER.get(d)
    if p is None or p.poll() is not None:
        log = tempfile.TemporaryFile()  # a file, not a pipe: a full pipe would block the driver
        p = subprocess.Popen([str(d / "quadsim"), "batch", "--catalog", str(d), "--fmu-dir", str(d)],
                             stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=log, text=True, bufsize=1)
        p.log = log
        _DRIVER[d] = p
    return p


def _native(cases: list[dict], payload: dict) -> list[dict]:
    d = _materialise(payload)
    rows = []
    todo = list(cases)
    while todo:
        p = _driver(d)
        try:
            for c in todo:
                p.stdin.write(json.dumps(c["entry"]) + "\n")
            p.stdin.flush()
        except BrokenPipeError:
            pass
        while todo:
            line = p.stdout.readline()
            if not line:  # the driver died: the case it was running fails, the rest go on
                p.wait()
                p.log.seek(0)
                err = p.log.read().decode(errors="replace")[-1000:]
                rows.append(row_of(todo.pop(0), error=f"quadsim exited with {p.returncode}: {err}"))
                break
            r = json.loads(line)
            c = todo.pop(0)
            assert r["name"] == c["entry"]["name"], (r["name"], c["entry"]["name"])
            rows.append(row_of(c, r["metrics"]) if r["status"] == "ok" else row_of(c, error=r["error"]))
    return rows


def _fmpy(cases: list[dict], payload: dict) -> list[dict]:
    d = _materialise(payload)
    cat = Catalog.load(d, d / "quadsim")
    rows = []
    for c in cases:
        try:
            spec = cat.resolve(c["entry"])
            tr = spec.run(d / "quadftc.fmu", d / "quadplant.fmu", record=list(columns(cat)), validate=False)
            rows.append(row_of(c, metrics(spec, tr)))
        except Exception as err:  # recorded, never lost
            rows.append(row_of(c, error=f"{type(err).__name__}: {err}"))
    return rows


def run_batch(cases: list[dict], payload: dict, engine: str) -> list[dict]:
    """A Dask task: the cases' rows, in order; never raises for a failed run."""
    try:
        return (_native if engine == "native" else _fmpy)(cases, payload)
    except Exception:
        return [row_of(c, error=traceback.format_exc()) for c in cases]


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


def band(v: float, edges: list[float], scale: float = 1.0) -> tuple[float, str]:
    """(the band's lower edge, "[a, b)") of the band of `edges` that holds v (the last is closed)."""
    for a, b in zip(edges[:-1], edges[1:]):
        if a <= v < b or (b == edges[-1] and v == b):
            return a, f"[{a * scale:g}, {b * scale:g})"
    return math.inf, "other"


FMAX_EDGES = [2.2, 2.65, 3.1, 3.55, 4.0]
LOSS_EDGES = [0.3, 0.6, 0.7, 1.0]
TAU_EDGES = [0.0, 0.005, 0.010, 0.020, 0.035, 0.050]
MARGIN_EDGES = [1.0, 1.1, 1.2, 1.5, 4.5]


def thrust_margin(r) -> float:
    """The thrust the rotors can give at zero roll and pitch torque over the plant's weight: the
    failed rotor's remaining (1 - loss) F_max, its opposite matched to it, the other two at F_max,
    2 F_max (2 - loss) / (m_plant g) = k (2 - loss) / (2 mass_ratio) with F_max = k m g / 4. After a
    total loss it is what the two remaining rotors can lift; near 1 nothing is left to arrest the
    fall of the transition."""
    return float(r["f_max_x_hover"]) * (2.0 - float(r["loss"])) / (2.0 * float(r["mass_ratio"]))


DELAY_EDGES = [0.0, 0.020, 0.040, 0.060]


def effective_delay(r) -> float:
    """How late a command acts: half a step of hold, 0.5 h (the command answers the measurement
    of its own communication point: the driver sets the controller's inputs before it reads its
    outputs), and the plant's motor lag."""
    return 0.5 * float(r["step"]) + float(r["motor_tau"])


def _delay(r):
    a, b = band(effective_delay(r), DELAY_EDGES, 1e3)
    return a, f"0.5 step + motor_tau {b} ms"


def _margin(r):
    a, b = band(thrust_margin(r), MARGIN_EDGES)
    return a, f"thrust margin {b}"


def _loss(r):
    loss = float(r["loss"])
    if loss >= 1.0:
        return 1.0, "loss total (1.0)"
    a, b = band(loss, LOSS_EDGES)
    return a, f"loss {b}"


def _tau(r):
    a, b = band(float(r["motor_tau"]), TAU_EDGES, 1e3)
    told = int(r["told"])
    return (told, a), f"motor_tau {b} ms, " + ("controller told" if told else "not told")


# Each group maps a row to (sort key, label).
GROUPS = {
    "rotor": lambda r: (int(r["rotor"]), f"rotor {r['rotor']}"),
    "F_max": lambda r: (lambda a, b: (a, f"F_max {b} x hover"))(*band(float(r["f_max_x_hover"]), FMAX_EDGES)),
    "loss": _loss,
    "motor lag": _tau,
    "communication step": lambda r: (float(r["step"]), f"step {1e3 * float(r['step']):g} ms"),
    "flight": lambda r: (list(FLIGHTS).index(r["flight"]), f"flight {r['flight']}"),
    "thrust margin": _margin,
    "effective delay": _delay,
    "vehicle": lambda r: (lambda a, b: (a, f"vehicle mass {b} x the paper's"))(
        *band(float(r.get("vehicle_mass") or 1.0), VEHICLE_EDGES)),
    "raw steps": lambda r: (lambda b, a: ((b, a), f"raw steps and ramps: {b} before, {a} after the fault"))(
        int(r.get("raw_before") or 0), int(r.get("raw_after") or 0)),
}
VEHICLE_EDGES = [0.0, 0.5, 1.0, 2.0, 3.0, math.inf]


def summarise(rows: list[dict]) -> dict:
    ok = [r for r in rows if r["status"] == "ok"]

    def rate(sel):
        k = sum(int(r["survived"]) for r in sel)
        p, lo, hi = wilson(k, len(sel))
        return {"n": len(sel), "survived": k, "rate": p, "ci95": [lo, hi]}

    out = {"runs": len(rows), "completed": len(ok), "failed_runs": len(rows) - len(ok), "survival": rate(ok),
           "groups": {}}
    for g, key in GROUPS.items():
        if g == "vehicle" and all(float(r.get("vehicle_mass") or 1.0) == 1.0 for r in ok):
            continue  # the paper's vehicle only
        if g == "raw steps" and not any(int(r.get("raw_before") or 0) + int(r.get("raw_after") or 0) for r in ok):
            continue  # --raw-steps no
        by = {}
        for r in ok:
            by.setdefault(key(r), []).append(r)
        out["groups"][g] = {label: rate(v) for (_, label), v in sorted(by.items())}
    out["false_alarm_rate"] = (sum(int(r["false_alarm"]) for r in ok) / len(ok)) if ok else math.nan
    out["false_alarms"] = sum(int(r["false_alarm"]) for r in ok)
    out["lost_after_false_alarm"] = sum(int(r["false_alarm"]) and not int(r["survived"]) for r in ok)
    total = [r for r in ok if float(r["loss"]) >= 1.0]
    out["detection_rate_total_losses"] = (sum(int(r["detected"]) for r in total) / len(total)) if total else math.nan
    dt = np.array([float(r["t_detect"]) * 1e3 for r in ok if r["detected"] == "1" and r["t_detect"] != ""])
    out["detection_time_ms"] = ({f"p{q}": float(np.percentile(dt, q)) for q in (50, 90, 99)} | {"max": float(dt.max())}
                                if len(dt) else {})
    return out


def summary_markdown(s: dict) -> str:
    def fmt(r):
        return (f"{100 * r['rate']:.1f} % [{100 * r['ci95'][0]:.1f}, {100 * r['ci95'][1]:.1f}] ({r['survived']}/{r['n']})"
                if r["n"] else "-")

    lines = [f"runs: {s['runs']} ({s['completed']} completed, {s['failed_runs']} failed to run)", "",
             "| group | survival, 95 % CI (survived/runs) |", "|---|---|", f"| all | {fmt(s['survival'])} |"]
    for g in s["groups"].values():
        lines += [f"| {k} | {fmt(v)} |" for k, v in g.items()]
    lines += ["", f"false alarms: {s['false_alarms']} ({100 * s['false_alarm_rate']:.2f} %), "
              f"{s['lost_after_false_alarm']} of them lost; detection of total losses: "
              f"{100 * s['detection_rate_total_losses']:.1f} %; detection time (ms): "
              + (", ".join(f"{k} {v:.1f}" for k, v in s["detection_time_ms"].items()) or "-")]
    return "\n".join(lines) + "\n"


RAW_EDGES = [0.0, 0.2, 0.5, 1.0, 2.0]
PSI_EDGES = [0.0, 0.5, 1.5, math.pi]


def _noise(r):
    x = float(r["noise"])
    if x in (0.0, 1.0):
        return x, "no noise" if x == 0.0 else "the test noise"
    a, b = band(x, [1.0, 2.0, 3.0])
    return a + 0.5, f"the test noise x {b}"


HEALTHY_GROUPS = {
    "step size": lambda r: (lambda a, b: (a, f"largest raw x/y/z addition {b} m"))(*band(float(r["raw_max"]), RAW_EDGES)),
    "yaw step": lambda r: (lambda a, b: (a, f"largest raw psi addition {b} rad"))(*band(float(r["psi_max"]), PSI_EDGES)),
    "step count": lambda r: ((int(r["n_steps"]), int(r["n_ramps"])), f"{r['n_steps']} steps, {r['n_ramps']} ramps"),
    "start": lambda r: (int(r["at_start"]), "a raw step from t = 0 (in hover at 1 m)" if int(r["at_start"])
                        else "take-off, then the raw additions"),
    "motor lag": _tau,
    "communication step": lambda r: (float(r["step"]), f"step {1e3 * float(r['step']):g} ms"),
    "flight": lambda r: (list(FLIGHTS).index(r["flight"]), f"flight {r['flight']}"),
    "noise": _noise,
    "F_max": lambda r: (lambda a, b: (a, f"F_max {b} x hover"))(*band(float(r["f_max_x_hover"]), FMAX_EDGES)),
    "vehicle": GROUPS["vehicle"],
}
FIRST_FALSE_ALARMS = 10


def summarise_healthy(rows: list[dict], cases: list[dict] | None = None) -> dict:
    """The false alarms of a healthy campaign: their count, the rate with its 95 % Wilson
    interval (its upper end: what the runs exclude), per class, and the first
    FIRST_FALSE_ALARMS of them with their parameters and (given `cases`) their entries."""
    ok = [r for r in rows if r["status"] == "ok"]

    def rate(sel):
        k = sum(int(r["false_alarm"]) for r in sel)
        p, lo, hi = wilson(k, len(sel))
        return {"n": len(sel), "false_alarms": k, "rate": p, "ci95": [lo, hi]}

    all_ = rate(ok)
    out = {"kind": "healthy", "runs": len(rows), "completed": len(ok), "failed_runs": len(rows) - len(ok),
           "false_alarms": all_["false_alarms"], "false_alarm_rate": all_["rate"], "false_alarm_ci95": all_["ci95"],
           "false_alarm_upper95": all_["ci95"][1], "crashes": sum(int(r["crashed"]) for r in ok), "groups": {}}
    for g, key in HEALTHY_GROUPS.items():
        if g == "vehicle" and all(float(r.get("vehicle_mass") or 1.0) == 1.0 for r in ok):
            continue
        by = {}
        for r in ok:
            by.setdefault(key(r), []).append(r)
        out["groups"][g] = {label: rate(v) for (_, label), v in sorted(by.items())}
    by_id = {c["id"]: c for c in cases or []}
    first = []
    for r in [r for r in ok if r["false_alarm"] == "1"][:FIRST_FALSE_ALARMS]:
        c = {k: r[k] for k in HEALTHY_CASE_FIELDS + ["t_flag", "flag_rotor", "max_fault_level"]}
        if int(r["id"]) in by_id:
            c["entry"] = by_id[int(r["id"])]["entry"]
        first.append(c)
    out["first_false_alarms"] = first
    return out


def _pct(p: float) -> str:
    return "-" if math.isnan(p) else f"{100 * p:.3g} %"


def healthy_markdown(s: dict) -> str:
    def fmt(r):
        return f"{r['false_alarms']}/{r['n']}, {_pct(r['rate'])}, 95 % upper bound {_pct(r['ci95'][1])}" if r["n"] else "-"

    lines = [f"healthy runs: {s['runs']} ({s['completed']} completed, {s['failed_runs']} failed to run)", "",
             f"false alarms: {s['false_alarms']} of {s['completed']} ({_pct(s['false_alarm_rate'])}; 95 % Wilson "
             f"interval [{_pct(s['false_alarm_ci95'][0])}, {_pct(s['false_alarm_ci95'][1])}]); crashes: {s['crashes']}",
             "", "| class | false alarms/runs, rate, 95 % upper bound |", "|---|---|"]
    for g in s["groups"].values():
        lines += [f"| {k} | {fmt(v)} |" for k, v in g.items()]
    if s["first_false_alarms"]:
        lines += ["", f"The first {len(s['first_false_alarms'])} false alarms (each case's entry is a line of "
                  "false_alarms.jsonl, and in summary.json; replay: `quadsim batch --trace-dir DIR false_alarms.jsonl`):",
                  "", "| case | flight | raw additions | lag | step | noise | flag |", "|---|---|---|---|---|---|---|"]
        for c in s["first_false_alarms"]:
            e = c.get("entry", {})
            raw = "; ".join([f"step at {a['at']:.3f} s: " + _raw(a) for a in e.get("ref_steps", [])]
                            + [f"ramp {a['start']:.3f} s + {a['duration']:.2f} s: " + _raw(a) for a in e.get("ref_ramps", [])])
            lag = f"{1e3 * float(c['motor_tau']):.1f} ms " + ("told" if c["told"] == "1" else "not told")
            lines.append(f"| {c['id']} | {c['flight']}{' from hover' if c['at_start'] == '1' else ''} | {raw} | {lag} | "
                         f"{1e3 * float(c['step']):g} ms | x {float(c['noise']):.2f} | rotor {c['flag_rotor']} at "
                         f"{float(c['t_flag']):.3f} s |")
    return "\n".join(lines) + "\n"


def _raw(a: dict) -> str:
    return ", ".join(f"{k} {a[k]:+.3f}" for k in ("x", "y", "z", "psi") if a[k] != 0.0)


def _survival(a, v, s, edges, label, cap=math.inf):
    """Survival per band of v with 95 % Wilson intervals."""
    idx = np.clip(np.digitize(v, edges) - 1, 0, len(edges) - 2)
    centres, rates, lo, hi = [], [], [], []
    for b in range(len(edges) - 1):
        sel = s[idx == b]
        if len(sel):
            p, l, h = wilson(int(sel.sum()), len(sel))
            centres.append(0.5 * (edges[b] + min(edges[b + 1], cap)))
            rates.append(p)
            lo.append(max(0.0, p - l))
            hi.append(max(0.0, h - p))
    a.errorbar(centres, rates, yerr=[lo, hi], fmt="o-", capsize=3)
    a.set_ylim(-0.05, 1.05)
    a.set_xlabel(label)
    a.set_ylabel("survival rate (95 % CI)")
    a.grid(alpha=0.3)


def figures(rows: list[dict], out: Path) -> None:
    """Survival against F_max, the loss and the communication step (95 % Wilson intervals), and
    where the failures lie in (F_max, loss) by communication step."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    ok = [r for r in rows if r["status"] == "ok"]
    if not ok:
        return
    col = lambda key: np.array([float(r[key]) for r in ok])  # noqa: E731
    s, k, loss, step = col("survived").astype(int), col("f_max_x_hover"), col("loss"), col("step") * 1e3
    fig, ax = plt.subplots(2, 2, figsize=(12, 8.5))
    fig.suptitle(f"{len(ok)} runs: survival (points: the rate per band, bars: its 95 % Wilson interval)")
    _survival(ax[0, 0], k, s, np.linspace(2.2, 4.0, 10), "F_max [x hover thrust]")
    _survival(ax[0, 1], loss, s, np.array([0.3, 0.4, 0.5, 0.6, 0.65, 0.7, 0.8, 0.9, 1.0, 1.0001]),
              "loss of effectiveness (1 = total)", cap=1.0)
    steps = sorted(set(step))
    _survival(ax[1, 0], np.array([steps.index(x) for x in step]), s, np.arange(len(steps) + 1) - 0.5,
              "communication step [ms]")
    ax[1, 0].set_xticks(range(len(steps)), [f"{x:g}" for x in steps])
    for a in (ax[0, 0], ax[0, 1], ax[1, 0]):
        a.containers[-1].set_label("survival rate per band, 95 % interval")
        a.axhline(1.0, color="k", ls="--", lw=0.8, label="every run survives")
        a.legend(loc="lower right", fontsize=7)
    a = ax[1, 1]
    a.scatter(k[s == 1], loss[s == 1], s=3, c="0.75", label="survived")
    for x in steps:
        sel = (s == 0) & (step == x)
        if sel.any():
            a.scatter(k[sel], loss[sel], s=18, marker="x", label=f"lost, {x:g} ms step")
    a.set_xlabel("F_max [x hover thrust]")
    a.set_ylabel("loss of effectiveness")
    a.set_title("where the failures lie")
    a.legend(loc="lower right", fontsize=7)
    a.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(out / "campaign.png", dpi=150)
    plt.close(fig)


# ------------------------------------------------------------------------------ execution


def payload_files(engine: str) -> dict[str, bytes]:
    files = {n: fmu_path(n.removesuffix(".fmu")).read_bytes() for n in ("quadftc.fmu", "quadplant.fmu")}
    files |= {p.name: p.read_bytes() for p in CATALOG_DIR.glob("*.toml")}
    # Both engines need the driver: it runs the native cases, and it reads the catalogue and
    # computes the metrics for the fmpy ones.
    from .native import quadsim
    files["quadsim"] = quadsim().read_bytes()
    return files


def build_id() -> str:
    """A hash of the FMU files (zipped with fixed timestamps, so a rebuild of the same code gives
    the same bytes) and the catalogue: a campaign resumes only over rows of the same build."""
    h = hashlib.sha256()
    for name, data in sorted(payload_files("fmpy").items()):
        if name != "quadsim":  # not part of the FMUs' build: a rebuilt driver resumes
            h.update(name.encode() + data)
    return h.hexdigest()[:16]


def run_campaign(runs: int, seed: int, out: Path, scheduler: str | None = None, workers: int | None = None,
                 window=(10.0, 20.0), after: float = 20.0, engine: str = "native", tell_motor_tau: str = "auto",
                 batch: int | None = None, inject_failure: list[int] = (), progress: bool = True,
                 vehicle_mass=None, raw_steps: bool = True, healthy: bool = False, stop: float = HEALTHY_STOP,
                 overrides: dict | None = None, wind: bool = False) -> dict:
    """The fault campaign, or with `healthy` the healthy one (draw_healthy_cases: `stop` is its
    flights' length; window, after and raw_steps are the fault campaign's); with `wind` their
    wind classes (wind_campaign.draw_wind_cases: window and after for both, no raw steps).
    `overrides`: {"ctrl": {..}, "plant": {..}}, parameters set in every run (a testing aid: a
    mismatch that flags)."""
    from . import wind_campaign

    out.mkdir(parents=True, exist_ok=True)
    results = out / "results.csv"
    d = controller_defaults(fmu_path("quadftc"))
    tell = d["motor_tau"] if tell_motor_tau == "auto" else tell_motor_tau == "yes"
    raw_steps = raw_steps and not wind
    meta = {"runs": runs, "seed": seed, "tell_motor_tau": tell, "build": build_id()}
    if wind:
        meta |= {"kind": "healthy_wind" if healthy else "wind", "window": list(window), "after": after}
    else:
        meta |= {"kind": "healthy", "stop": stop} if healthy else {"window": list(window), "after": after}
    # (without raw steps a fault campaign's directory is the one a build before them wrote)
    meta |= ({"vehicle_mass": list(vehicle_mass)} if vehicle_mass else {}) | (
        {"raw_steps": True} if raw_steps and not healthy else {}) | ({"overrides": overrides} if overrides else {})
    _claim(out, meta, results.exists())
    if wind:
        cases = wind_campaign.draw_wind_cases(runs, seed, d["m"], d["g"], tell, healthy, window, after, vehicle_mass,
                                              d["vehicle"], d["vehicle"].get("K4", 0.01))
    elif healthy:
        cat = Catalog.load()
        cases = draw_healthy_cases(runs, seed, d["m"], d["g"], tell, noise_preset(cat), flight_references(cat),
                                   vehicle_mass, d["vehicle"], stop)
    else:
        cases = draw_cases(runs, seed, d["m"], d["g"], tell, window, after, vehicle_mass, d["vehicle"], raw_steps)
    fields = wind_campaign.WIND_FIELDS if wind else HEALTHY_FIELDS if healthy else FIELDS
    for c in cases:
        for side, params in (overrides or {}).items():
            c["entry"][side] |= params
    for i in inject_failure:  # a testing aid: a mass below the FMU's minimum, which it must reject
        cases[i]["entry"]["plant"]["m"] = 0.0
    done = {int(r["id"]) for r in read_rows(results)}
    todo = [c for c in cases if c["id"] not in done]
    if todo:
        _fly(todo, results, fields, engine, seed, batch, scheduler, workers, progress)
    rows = sorted(read_rows(results), key=lambda r: int(r["id"]))
    with open(results, "w", newline="") as f:  # in case order, for comparison
        w = csv.DictWriter(f, fieldnames=fields)
        w.writeheader()
        w.writerows(rows)
    return _report(rows, cases, out, wind, healthy)


def _claim(out: Path, meta: dict, resuming: bool):
    """Writes the campaign's settings to out/campaign.json; a directory that holds results of
    other settings or FMUs is refused (the same ones resume)."""
    meta_path = out / "campaign.json"
    if meta_path.exists() and resuming:
        old = json.loads(meta_path.read_text())
        keys = ("kind", "seed", "window", "after", "stop", "tell_motor_tau", "build", "vehicle_mass", "raw_steps",
                "overrides")
        if {k: old.get(k) for k in keys} != {k: meta.get(k) for k in keys}:
            raise SystemExit(f"{out} holds a campaign with other settings or of other FMUs ({old}, now {meta}); "
                             "use another --out or remove it")
    meta_path.write_text(json.dumps(meta))


def _fly(todo: list, results: Path, fields: list, engine: str, seed: int, batch: int | None, scheduler: str | None,
         workers: int | None, progress: bool):
    """Flies the cases `todo` as Dask tasks of `batch` cases, appending each task's rows to
    `results` as it completes (a killed campaign resumes from there)."""
    from dask.distributed import Client, LocalCluster, as_completed

    cluster = None
    if scheduler:
        client = Client(scheduler)
    else:
        # On the loopback interface only; the scheduler's HTTP server on a free port (8787 may be taken).
        cluster = LocalCluster(n_workers=workers or os.cpu_count() or 1, threads_per_worker=1, processes=True,
                               host="127.0.0.1", dashboard_address=":0")
        client = Client(cluster)
    try:
        n_workers = max(1, len(client.scheduler_info()["workers"]))
        size = batch or (1 if engine == "fmpy" else max(1, min(16, len(todo) // (4 * n_workers))))
        payload = client.scatter(payload_files(engine), broadcast=True)
        # The task by its module's name: run as `python -m quadftc_sim.campaign` this file is
        # __main__, whose functions Dask pickles by value, each task with fresh globals, so
        # every task started a driver of its own and left it waiting (625 per 10,000 runs).
        from quadftc_sim.campaign import run_batch as task
        futures = {}
        for b in range(0, len(todo), size):
            chunk = todo[b:b + size]
            key = f"cases-{seed}-{engine}-{chunk[0]['id']}-{chunk[-1]['id']}"
            futures[client.submit(task, chunk, payload, engine, key=key, pure=False)] = chunk
        new_file = not results.exists()
        with open(results, "a", newline="") as f:
            w = csv.DictWriter(f, fieldnames=fields)
            if new_file:
                w.writeheader()
            bar = None
            if progress:
                from tqdm import tqdm
                bar = tqdm(total=len(todo), desc="campaign", unit="run", file=sys.stderr, smoothing=0.05)
            for fut in as_completed(futures):
                try:
                    rows = fut.result()
                except Exception as err:  # the task could not run at all (its workers kept dying)
                    rows = [row_of(c, error=f"{type(err).__name__}: {err}") for c in futures[fut]]
                w.writerows(rows)
                f.flush()
                if bar:
                    bar.update(len(rows))
            if bar:
                bar.close()
    finally:
        client.close()
        if cluster:
            cluster.close()


def _report(rows: list, cases: list, out: Path, wind: bool, healthy: bool) -> dict:
    """summary.json, summary.md, the figures and (healthy or wind) false_alarms.jsonl in out;
    returns the summary."""
    from . import wind_campaign

    if wind or healthy:
        flagged = {int(r["id"]) for r in rows if r["status"] == "ok" and r["false_alarm"] == "1"}
        with open(out / "false_alarms.jsonl", "w") as f:  # each a case for `quadsim batch`
            f.writelines(json.dumps(c["entry"]) + "\n" for c in cases if c["id"] in flagged)
    if wind:
        s = wind_campaign.summarise_wind(rows, healthy)
        markdown = wind_campaign.wind_markdown(s)
    elif healthy:
        s = summarise_healthy(rows, cases)
        markdown = healthy_markdown(s)
    else:
        s = summarise(rows)
        markdown = summary_markdown(s)
    (out / "summary.json").write_text(json.dumps(s, indent=2))
    (out / "summary.md").write_text(markdown)
    if wind:
        wind_campaign.wind_figures(rows, out, healthy)
    elif not healthy:
        figures(rows, out)
    return s


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--runs", type=int, default=100)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--engine", choices=["native", "fmpy"], default="native")
    ap.add_argument("--scheduler", help="address of an existing Dask scheduler (default: a LocalCluster)")
    ap.add_argument("--workers", type=int, help="LocalCluster workers (default: one per core)")
    ap.add_argument("--batch", type=int, help="cases per Dask task (default: up to 16 native, 1 fmpy)")
    ap.add_argument("--out", type=Path, help="default: target/campaign (--healthy: target/healthy)")
    ap.add_argument("--fault-window", type=float, nargs=2, default=(10.0, 20.0))
    ap.add_argument("--after", type=float, default=20.0, help="seconds flown after the fault")
    ap.add_argument("--tell-motor-tau", choices=["auto", "yes", "no"], default="auto",
                    help="tell the controller the plant's motor lag in half the runs (auto: if quadftc.fmu has motor_tau)")
    ap.add_argument("--vehicle-mass", type=float, nargs=2, metavar=("LO", "HI"),
                    help="fly vehicles scaled from the paper's to a mass ratio log-uniform over [LO, HI]")
    ap.add_argument("--raw-steps", choices=["yes", "no"], default="yes",
                    help="raw reference steps and ramps before and after the fault (no: the cases of a build "
                    "before them, seed for seed)")
    ap.add_argument("--healthy", action="store_true",
                    help="the healthy campaign: no fault, raw reference steps and ramps; counts every flag")
    ap.add_argument("--wind", action="store_true",
                    help="the wind classes: a total loss of a rotor at cruise (0-12 m/s) in wind, turbulence and drag")
    ap.add_argument("--stop", type=float, default=HEALTHY_STOP, help="--healthy: each flight's length (s)")
    ap.add_argument("--inject-failure", type=int, nargs="*", default=[], help="case ids to corrupt (testing aid)")
    a = ap.parse_args(argv)
    out = a.out or ROOT / "target" / (("healthy" if a.healthy else "campaign") + ("_wind" if a.wind else ""))
    t0 = time.time()
    s = run_campaign(a.runs, a.seed, out, a.scheduler, a.workers, tuple(a.fault_window), a.after, a.engine,
                     a.tell_motor_tau, a.batch, a.inject_failure, vehicle_mass=a.vehicle_mass,
                     raw_steps=a.raw_steps == "yes", healthy=a.healthy, stop=a.stop, wind=a.wind)
    if a.wind:
        from .wind_campaign import wind_markdown
        print(wind_markdown(s))
    else:
        print(healthy_markdown(s) if a.healthy else summary_markdown(s))
    print(f"{s['runs']} runs in {out} ({time.time() - t0:.0f} s wall clock)")


if __name__ == "__main__":
    main()
