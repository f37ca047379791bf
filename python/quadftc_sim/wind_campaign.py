"""The wind classes of the campaigns (`--wind`): a total loss of a random rotor during a cruise
in wind, turbulence and drag (docs/wind.md, "Rotor loss at cruise in wind"), and with
`--healthy --wind` the same flights without the fault, where every flag is a false alarm.

    cargo xtask campaign --wind --runs 1000 --seed 606 [--workers 1]
    cargo xtask campaign --healthy --wind --runs 500 --seed 707 [--workers 1]

The case distribution (numpy PCG64 seeded with [seed, 20], the vehicle [seed, 21]; healthy:
[seed, 30] and [seed, 31]; drawn in case order, case i uses plant seed i, which seeds both the
sensor noise and the turbulence):
- cruise: take-off to 5 m over 4 s, then a straight line at a ground speed uniform over
  [0, 12] m/s on a heading uniform over [0, 360) degrees, from 4 s, reached over
  max(3 s, speed / 2) (the velocity fed forward, as the catalogue's lines): at cruise from 10 s
- turbulence: none, light, moderate or severe (the catalogue's presets: W20 7.72, 15.43,
  23.15 m/s with the mean wind = W20 and the shear profile), equally likely; the mean wind from
  an azimuth uniform over [0, 2 pi)
- the fault: a total loss of a rotor uniform over 1..4 at a time uniform over [10, 20] s (at
  cruise; --fault-window), the run ends 20 s after it (--after); healthy: no fault, the same
  length
- a gust with probability 1/2, at the fault (healthy: at the time the fault would have come):
  the 1-cosine gust of docs/wind.md with the recommended amplitude (sigma_u of the level at 5 m,
  the light level's in still air) and length (L_w = 5 m), from an azimuth uniform over
  [0, 2 pi) at an elevation uniform over [-pi/4, pi/4]
- F_max, the motor lag (told or not), the plant mass, the communication step and the sensor
  noise as the fault campaign's (campaign.draw_cases); the spin-down lag twice the spin-up
  (docs/wind.md's recommendation) with probability 1/2
- drag: the catalogue's preset "drag" on both FMUs (told to the controller) and "cruise" (the
  controller's tilt_max 0.8 rad: level flight at 12 m/s tilts 37.5 degrees)

The summary reports survival (not lost: the metrics' `lost`, as the fault campaign's) per
speed band (0-4, 4-8, 8-12 m/s) and turbulence level with 95 % Wilson intervals, the same for the
runs whose cruise is feasible (`cruise_thrust`: the thrust the two rotors left give holds the
vehicle against the drag of the mean airspeed), how many hold the path (mean horizontal error
over the last 10 s within 1 m), false alarms and detection times.
"""

from __future__ import annotations

import math

import numpy as np

LEVELS = ["none", "light", "moderate", "severe"]
W20 = {"none": 0.0, "light": 7.72, "moderate": 15.43, "severe": 23.15}
CRUISE_Z, MAX_SPEED = 5.0, 12.0
SPEED_EDGES = [0.0, 4.0, 8.0, 12.0]
AIRSPEED_EDGES = [0.0, 4.0, 8.0, 12.0, 16.0, 20.0, 25.0, 40.0]
# The rotors' spin-down lag [s] (the campaign's: up to 2 x 50 ms), for the target class's table.
SPIN_DOWN_EDGES = [0.0, 0.02, 0.04, 0.06, 0.08, 0.1]
# The preset "drag" (experiments/catalog.toml), for the feasibility of a cruise.
ROTOR_DRAG = (0.29, 0.29, 0.57)
PARASITIC_DRAG = (0.009, 0.009, 0.018)
FT = 0.3048
Z0_SHEAR = 0.15 * FT  # the plant's default wind_z0
ON_PATH = 1.0  # m: mean horizontal error over the last 10 s within which a run holds the path

WIND_CASE_FIELDS = ["id", "rotor", "t_fault", "speed", "heading", "turbulence", "wind_from", "airspeed", "gust",
                    "f_max", "f_max_x_hover", "thrust_needed", "feasible", "motor_tau", "motor_tau_down", "told",
                    "mass_ratio", "noise", "step", "vehicle_mass"]
WIND_FIELDS = WIND_CASE_FIELDS + ["status", "detected", "t_detect", "false_alarm", "t_flag", "flag_rotor", "survived",
                                  "crashed", "alt_drop", "horiz_max", "horiz_last10", "outcome", "max_tilt", "error"]


def shear_factor(h: float) -> float:
    """The mean wind at altitude h over the wind at 20 ft (MIL-F-8785C's log profile)."""
    h = min(max(h, 3 * FT), 1000 * FT)
    return math.log(h / Z0_SHEAR) / math.log(20 * FT / Z0_SHEAR)


def sigma_u(w20: float, h: float) -> float:
    """The Dryden longitudinal intensity at altitude h (m) for W20 (docs/wind.md)."""
    h_ft = min(max(h / FT, 3.0), 1000.0)
    return 0.1 * w20 / (0.177 + 0.000823 * h_ft) ** 0.4


def gust_amplitude(level: str, h: float = CRUISE_Z) -> float:
    """docs/wind.md's recommended gust peak: sigma_u of the level (still air: the light one's)."""
    return sigma_u(W20["light" if level == "none" else level], h)


def cruise_airspeed(speed: float, heading_deg: float, level: str, wind_from: float, h: float = CRUISE_Z) -> float:
    """The mean airspeed of a cruise at `speed` on `heading` in the level's mean wind at h."""
    w = W20[level] * shear_factor(h)
    hd = math.radians(heading_deg)
    # The wind blows from wind_from: towards wind_from + pi.
    return math.hypot(speed * math.cos(hd) + w * math.cos(wind_from), speed * math.sin(hd) + w * math.sin(wind_from))


def cruise_thrust(v: float, m: float, g: float, k_lin: float, rotor=ROTOR_DRAG, parasitic=PARASITIC_DRAG) -> float:
    """The thrust (N) of straight level flight at airspeed v in the drag of docs/wind.md
    (m a = R e3 T - K v_air - R diag(d) R^T v_air - R |v_b| diag(c) v_b - m g e3), the body
    pitched about the axis across the airspeed: a fixed point of the pitch."""
    dx, _, dz = rotor
    cx, _, cz = parasitic
    th = 0.0
    for _ in range(200):
        c, s = math.cos(th), math.sin(th)
        vb = (c * v, s * v)  # R^T v_air in the pitch plane (body x, body z)
        nb = math.hypot(*vb)
        fb = (dx * vb[0] + cx * nb * vb[0], dz * vb[1] + cz * nb * vb[1])  # the body-frame drag (negated)
        drag = (k_lin * v + c * fb[0] + s * fb[1], -s * fb[0] + c * fb[1])  # in the world (x, z), negated
        req = (drag[0], m * g + drag[1])  # the force the thrust must give
        new = math.atan2(req[0], req[1])
        if abs(new - th) < 1e-13:
            break
        th = new
    return math.hypot(*req)


def draw_wind_cases(n: int, seed: int, m: float, g: float, tell: bool, healthy: bool = False, window=(10.0, 20.0),
                    after: float = 20.0, vehicle_mass=None, vehicle: dict | None = None, k_lin: float = 0.01) -> list[dict]:
    """The wind classes' cases (WIND_CASE_FIELDS and the catalogue entry under "entry"): see the
    module's text. Every case takes the same draws, fault or healthy."""
    from .campaign import STEPS, TELL_STEP, mass_ratio_draw, scaled_vehicle

    base = 30 if healthy else 20
    rng = np.random.Generator(np.random.PCG64([seed, base]))
    rng_vehicle = np.random.Generator(np.random.PCG64([seed, base + 1]))
    hover = m * g / 4.0
    cases = []
    for i in range(n):
        speed = float(rng.uniform(0.0, MAX_SPEED))
        heading = float(rng.uniform(0.0, 360.0))
        level = LEVELS[int(rng.integers(0, len(LEVELS)))]
        wind_from = float(rng.uniform(0.0, 2 * math.pi))
        gust = bool(rng.random() < 0.5)
        gust_from, gust_elevation = float(rng.uniform(0.0, 2 * math.pi)), float(rng.uniform(-math.pi / 4, math.pi / 4))
        rotor = int(rng.integers(1, 5))
        t_fault = float(rng.uniform(*window))
        k = float(rng.uniform(2.2, 4.0))
        told = bool(rng.random() < 0.5) and tell
        tau = float(rng.uniform(0.0, 0.050 if told else 0.020))
        asym = bool(rng.random() < 0.5)
        mass_ratio = float(rng.uniform(0.9, 1.1))
        step = STEPS[int(rng.integers(0, len(STEPS)))]
        noise = bool(rng.random() < 0.5)
        mu = mass_ratio_draw(rng_vehicle, vehicle_mass)
        f_max = k * hover * mu
        plant = {"F_max": f_max, "motor_tau": tau, "m": m * mass_ratio, "seed": i}
        if asym:
            plant["motor_tau_down"] = 2.0 * tau
        if level != "none":
            plant["wind_from"] = wind_from
        if gust:
            plant |= {"gust_amplitude": gust_amplitude(level), "gust_length": CRUISE_Z, "gust_from": gust_from,
                      "gust_elevation": gust_elevation, "gust_start": t_fault}
        entry = {
            "name": f"{'healthy-wind' if healthy else 'wind'}-{i}",
            "presets": ["physical", "drag", "cruise"] + (["noise"] if noise else []) + ([level] if level != "none" else []),
            "ctrl": {"F_max": f_max} | ({"motor_tau": tau} if told else {}) | ({"comm_step": step} if step > 1e-3 and TELL_STEP else {}),
            "plant": plant,
            "reference": {"type": "line", "z": CRUISE_Z, "takeoff": 4.0, "speed": speed, "heading": heading,
                          "start": 4.0, "accel": max(3.0, speed / 2.0)},
            "step": step,
            "stop": t_fault + after,
        }
        if healthy:
            entry["bounds"] = {"false_alarm": False}
        else:
            entry["faults"] = [{"time": t_fault, "rotor": rotor, "loss": 1.0}]
        if vehicle_mass:
            veh = scaled_vehicle(vehicle, mu)
            entry["ctrl"] |= veh
            entry["plant"] |= veh | {"m": veh["m"] * mass_ratio}
        air = cruise_airspeed(speed, heading, level, wind_from)
        # The thrust the cruise needs against what is left: two rotors at F_max after a total
        # loss (campaign.thrust_margin), four healthy. The drag does not scale with the vehicle.
        need = cruise_thrust(air, m * mass_ratio * mu, g, k_lin * mu ** (2.0 / 3.0))
        left = (4.0 if healthy else 2.0) * f_max
        cases.append({"kind": "healthy_wind" if healthy else "wind", "id": i, "rotor": 0 if healthy else rotor,
                      "t_fault": t_fault, "speed": speed, "heading": heading, "turbulence": level,
                      "wind_from": wind_from if level != "none" else 0.0, "airspeed": air, "gust": int(gust),
                      "f_max": f_max, "f_max_x_hover": k, "thrust_needed": need, "feasible": int(need <= left),
                      "motor_tau": tau, "motor_tau_down": 2.0 * tau if asym else tau, "told": int(told),
                      "mass_ratio": mass_ratio, "noise": int(noise), "step": step, "vehicle_mass": mu, "entry": entry})
    return cases


def wind_row_of(case: dict, m: dict | None = None, error: str | None = None) -> dict:
    row = {k: case[k] for k in WIND_CASE_FIELDS} | {k: "" for k in WIND_FIELDS if k not in WIND_CASE_FIELDS}
    if m is None:
        return row | {"status": "failed", "error": (error or "")[:2000].replace("\n", " | ")}
    flagged = m["first_flag_time"] is not None
    return row | {"status": "ok", "detected": int(m["detected"]), "t_detect": m["detection_time"] if m["detected"] else "",
                  "false_alarm": int(m["false_alarm"]), "t_flag": m["first_flag_time"] if flagged else "",
                  "flag_rotor": m["first_flag_rotor"] if flagged else "", "survived": int(not m["lost"]),
                  "crashed": int(m["crashed"]), "alt_drop": m["max_alt_drop"], "horiz_max": m["max_horiz_exc"],
                  "horiz_last10": m["mean_horiz_err_last10"], "outcome": m["outcome"], "max_tilt": m["max_tilt_deg"]}


# ------------------------------------------------------------------------------ summary


def _band(v: float, edges: list[float]) -> str:
    from .campaign import band

    return band(v, edges)[1]


def speed_band(r) -> str:
    return _band(float(r["speed"]), SPEED_EDGES) + " m/s"


def _on_path(r) -> int:
    return int(r["survived"] == "1" and float(r["horiz_last10"]) <= ON_PATH)


def _rate(sel, key) -> dict:
    from .campaign import wilson

    k = sum(key(r) for r in sel)
    p, lo, hi = wilson(k, len(sel))
    return {"n": len(sel), "k": k, "rate": p, "ci95": [lo, hi]}


def _table(ok, key, rows=None) -> dict:
    """{speed band: {level: rate}} of key over the rows (`rows`: a filter)."""
    sel = [r for r in ok if rows is None or rows(r)]
    bands = [f"[{a:g}, {b:g}) m/s" for a, b in zip(SPEED_EDGES[:-1], SPEED_EDGES[1:])]
    return {b: {lv: _rate([r for r in sel if speed_band(r) == b and r["turbulence"] == lv], key) for lv in LEVELS}
            for b in bands}


WIND_GROUPS = {
    "turbulence": lambda r: (LEVELS.index(r["turbulence"]), f"turbulence {r['turbulence']}"),
    "speed": lambda r: (float(r["speed"]) // 4, f"ground speed {speed_band(r)}"),
    "airspeed": lambda r: (lambda a: (AIRSPEED_EDGES.index(float(a.split(',')[0][1:])) if a != "other" else 99,
                                      f"mean airspeed {a} m/s"))(_band(float(r["airspeed"]), AIRSPEED_EDGES)),
    "feasible": lambda r: (int(r["feasible"]), "the cruise is feasible" if r["feasible"] == "1"
                           else "infeasible: the thrust left cannot hold the vehicle against the drag"),
    "gust": lambda r: (int(r["gust"]), "a gust at the fault" if r["gust"] == "1" else "no gust"),
    "lag": lambda r: (int(float(r["motor_tau_down"]) > float(r["motor_tau"])),
                      "spin-down 2 x spin-up" if float(r["motor_tau_down"]) > float(r["motor_tau"]) else "symmetric lag"),
    "rotor": lambda r: (int(r["rotor"]), f"rotor {r['rotor']}"),
}


def summarise_wind(rows: list[dict], healthy: bool = False) -> dict:
    """The wind campaign's summary: survival (and, healthy, false alarms) per speed band x
    turbulence level, the feasible runs' survival, the runs that hold the path, the classes
    of WIND_GROUPS, false alarms and detection times."""
    from .campaign import FMAX_EDGES, band

    ok = [r for r in rows if r["status"] == "ok"]
    surv = lambda r: int(r["survived"])  # noqa: E731
    fa = lambda r: int(r["false_alarm"])  # noqa: E731
    feas = lambda r: r["feasible"] == "1"  # noqa: E731
    out = {"kind": "healthy_wind" if healthy else "wind", "runs": len(rows), "completed": len(ok),
           "failed_runs": len(rows) - len(ok), "survival": _rate(ok, surv), "survival_table": _table(ok, surv),
           "feasible_survival_table": _table(ok, surv, feas), "feasible_table": _table(ok, lambda r: int(feas(r))),
           "on_path_table": _table(ok, _on_path), "false_alarm_table": _table(ok, fa),
           "false_alarms": sum(fa(r) for r in ok), "crashes": sum(int(r["crashed"]) for r in ok), "groups": {}}
    out["false_alarm_rate"] = _rate(ok, fa)
    out["target_by_spin_down"] = _target_by_spin_down(ok, fa if healthy else surv)
    groups = dict(WIND_GROUPS)
    groups["F_max"] = lambda r: (lambda a, b: (a, f"F_max {b} x hover"))(*band(float(r["f_max_x_hover"]), FMAX_EDGES))
    if healthy:  # no fault: the gust comes at the time the fault would have, four rotors fly
        groups.pop("rotor")
        groups["gust"] = lambda r: (int(r["gust"]), "a gust" if r["gust"] == "1" else "no gust")
        groups["feasible"] = lambda r: (int(r["feasible"]), "the cruise is feasible" if r["feasible"] == "1"
                                        else "infeasible: the four rotors cannot hold the vehicle against the drag")
    for g, key in groups.items():
        by = {}
        for r in ok:
            by.setdefault(key(r), []).append(r)
        out["groups"][g] = {label: {"survival": _rate(v, surv), "false_alarms": _rate(v, fa)}
                            for (_, label), v in sorted(by.items())}
    if not healthy:
        out["lost_after_false_alarm"] = sum(fa(r) and not surv(r) for r in ok)
        out["detection_rate"] = _rate(ok, lambda r: int(r["detected"]))
        dt = np.array([float(r["t_detect"]) * 1e3 for r in ok if r["detected"] == "1" and r["t_detect"] != ""])
        out["detection_time_ms"] = ({f"p{q}": float(np.percentile(dt, q)) for q in (50, 90, 99)} | {"max": float(dt.max())}
                                    if len(dt) else {})
    return out


def _fmt(r: dict) -> str:
    if not r["n"]:
        return "-"
    return f"{100 * r['rate']:.1f} % [{100 * r['ci95'][0]:.1f}, {100 * r['ci95'][1]:.1f}] ({r['k']}/{r['n']})"


def in_target_class(r) -> bool:
    """The issue's headline class: a feasible cruise below 8 m/s in still air or light turbulence."""
    return r["feasible"] == "1" and r["turbulence"] in ("none", "light") and float(r["speed"]) < 8.0


def _target_by_spin_down(ok: list[dict], key) -> dict:
    """{spin-down band in ms: rate of key} over the runs of the target class."""
    from .campaign import band

    by = {f"{b} ms": [] for b in (band(a, SPIN_DOWN_EDGES, 1e3)[1] for a in SPIN_DOWN_EDGES[:-1])}
    for r in ok:
        if in_target_class(r):
            by.setdefault(band(float(r["motor_tau_down"]), SPIN_DOWN_EDGES, 1e3)[1] + " ms", []).append(r)
    return {b: _rate(v, key) for b, v in by.items()}


def _grid(title: str, t: dict) -> list[str]:
    lines = ["", title, "", "| speed | " + " | ".join(LEVELS) + " |", "|---|" + "---|" * len(LEVELS)]
    return lines + [f"| {b} | " + " | ".join(_fmt(t[b][lv]) for lv in LEVELS) + " |" for b in t]


def wind_markdown(s: dict) -> str:
    healthy = s["kind"] == "healthy_wind"
    lines = [f"{'healthy ' if healthy else ''}wind runs: {s['runs']} ({s['completed']} completed, "
             f"{s['failed_runs']} failed to run); survival (not lost) {_fmt(s['survival'])}; "
             f"false alarms {_fmt(s['false_alarm_rate'])}; crashes {s['crashes']}"]
    if healthy:
        lines += _grid("False alarms per speed band and turbulence level, 95 % Wilson interval (flagged/runs):",
                       s["false_alarm_table"])
    lines += _grid("Survival (not lost) per speed band and turbulence level, 95 % Wilson interval (survived/runs):",
                   s["survival_table"])
    lines += _grid(f"Feasible cruises (the thrust {'of the four rotors' if healthy else 'left'} holds the vehicle "
                   "against the drag of the mean airspeed), share of the runs:", s["feasible_table"])
    lines += _grid("Survival of the feasible cruises:", s["feasible_survival_table"])
    lines += _grid(f"Holding the path (survived, mean horizontal error over the last 10 s within {ON_PATH:g} m):",
                   s["on_path_table"])
    what = "false alarms (flagged/runs)" if healthy else "survival (survived/runs)"
    lines += ["", f"Feasible cruises below 8 m/s in still air and light turbulence, {what}, per spin-down lag:", "",
              "| spin-down lag | " + ("false alarms" if healthy else "survival") + " |", "|---|---|"]
    lines += [f"| {b} | {_fmt(v)} |" for b, v in s["target_by_spin_down"].items()]
    lines += ["", "| class | survival, 95 % CI (survived/runs) | false alarms (flagged/runs) |", "|---|---|---|"]
    for g in s["groups"].values():
        lines += [f"| {k} | {_fmt(v['survival'])} | {v['false_alarms']['k']}/{v['false_alarms']['n']} |"
                  for k, v in g.items()]
    if not healthy:
        lines += ["", f"false alarms: {s['false_alarms']}, {s['lost_after_false_alarm']} of them lost; detection: "
                  f"{_fmt(s['detection_rate'])}; detection time (ms): "
                  + (", ".join(f"{k} {v:.1f}" for k, v in s["detection_time_ms"].items()) or "-")]
    return "\n".join(lines) + "\n"


def wind_figures(rows: list[dict], out, healthy: bool = False) -> None:
    """campaign.png: survival (healthy: also the false-alarm rate) per speed band for each
    turbulence level, and survival per mean-airspeed band, with 95 % Wilson intervals."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from .campaign import wilson

    ok = [r for r in rows if r["status"] == "ok"]
    if not ok:
        return
    panels = [("survived", "speed", SPEED_EDGES, "ground speed [m/s]"),
              ("survived", "airspeed", AIRSPEED_EDGES, "mean airspeed at cruise [m/s]")]
    if healthy:
        panels.insert(0, ("false_alarm", "speed", SPEED_EDGES, "ground speed [m/s]"))
    fig, ax = plt.subplots(1, len(panels), figsize=(6.5 * len(panels), 5))
    kind = "healthy flights" if healthy else "a total loss of a rotor at cruise"
    fig.suptitle(f"{len(ok)} runs, {kind} (points: the rate per band, bars: its 95 % Wilson interval)")
    for a, (col, x, edges, label) in zip(ax, panels):
        for j, lv in enumerate(LEVELS):
            sel = [r for r in ok if r["turbulence"] == lv]
            xs, ps, lo, hi = [], [], [], []
            for b0, b1 in zip(edges[:-1], edges[1:]):
                band = [r for r in sel if b0 <= float(r[x]) < b1 or (b1 == edges[-1] and float(r[x]) == b1)]
                if band:
                    p, l, h = wilson(sum(int(r[col]) for r in band), len(band))
                    xs.append(0.5 * (b0 + b1) + (j - 1.5) * 0.12 * (b1 - b0))
                    ps.append(p)
                    lo.append(max(0.0, p - l))
                    hi.append(max(0.0, h - p))
            if xs:
                a.errorbar(xs, ps, yerr=[lo, hi], fmt="o-", capsize=3, label=f"turbulence {lv}")
        a.axhline(0.0 if col == "false_alarm" else 1.0, color="k", ls="--", lw=0.8,
                  label="no false alarm" if col == "false_alarm" else "every run survives")
        a.set_xticks(edges)
        a.set_ylim(-0.05, 1.05)
        a.set_xlabel(label)
        a.set_ylabel(("false-alarm" if col == "false_alarm" else "survival") + " rate (95 % CI)")
        a.grid(alpha=0.3)
        a.legend(loc="best", fontsize=7)
    fig.tight_layout()
    fig.savefig(out / "campaign.png", dpi=150)
    plt.close(fig)
