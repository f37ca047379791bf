"""Paper-style figures from the CSV files that `quadsim` writes (cargo xtask demo); fault times,
references and Section 4.1's offsets come from the experiment catalogue.

Every experiment gets its attitude and altitude, rotor forces, rates and an x-y ground track; a
fault experiment also a zoom on the 2 s after the fault; a wind experiment (wind, turbulence, a
gust or drag beyond the paper's on the plant, docs/wind.md) also the wind at the vehicle and the
airspeed. Every plot has a legend that tells the
reference (dashed) from the response (solid).

Usage: python -m quadftc_sim.figures target/demo
"""

import math
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from .catalog import Catalog  # noqa: E402

DPI = 150
# How much of the time after the fault the zoom shows, and of the time before it.
ZOOM_AFTER, ZOOM_BEFORE = 2.0, 0.25
DEG = 180 / math.pi


def load(path: Path):
    return np.genfromtxt(path, delimiter=",", names=True)


def spec_of(name):
    try:
        return Catalog.load().spec(name)
    except KeyError:  # a CSV that is not a catalogue experiment
        return None


def t_fault_of(name):
    s = spec_of(name)
    return s.fault_time() if s else None


def mark_fault(ax, t_fault):
    if t_fault is not None:
        ax.axvline(t_fault, color="k", ls=":", lw=1, label=f"fault at {t_fault:g} s")


def references(name, t):
    """The commanded position (x, y, z) at the times t, or None without a catalogue entry."""
    s = spec_of(name)
    if s is None:
        return None
    return tuple(scheduled(s, n, t) for n in ("x_ref", "y_ref", "z_ref"))


def scheduled(s, name, t):
    """A scripted input as quadsim schedules it, at the times t (0 before it is first set)."""
    times = np.asarray(s.schedule()["time"])
    return np.interp(t, times, np.nan_to_num(s.series(name)))


def save(fig, path: Path):
    fig.tight_layout()
    fig.savefig(path, dpi=DPI)
    plt.close(fig)


def finish(a, loc="best"):
    a.grid(alpha=0.3)
    a.legend(loc=loc, fontsize=7)


def attitude_panels(ax, d, name, sel=slice(None)):
    """Roll, pitch, yaw and altitude into four axes: response solid, reference dashed."""
    t = d["time"][sel]
    ref = references(name, d["time"])
    z_ref = ref[2][sel] if ref else None
    panels = [("phi", "roll $\\phi$", "deg", DEG, d["phi_ref"][sel] * DEG),
              ("theta", "pitch $\\theta$", "deg", DEG, d["theta_ref"][sel] * DEG),
              ("psi", "yaw $\\psi$", "rad", 1.0, None),
              ("z", "altitude z", "m", 1.0, z_ref)]
    for a, (col, label, unit, scale, reference) in zip(ax, panels):
        a.plot(t, d[col][sel] * scale, lw=1, label=f"response {col}")
        if reference is not None:
            a.plot(t, reference, lw=0.9, ls="--", color="C1", label=f"reference {col}")
        a.set_ylabel(f"{label} [{unit}]")
        mark_fault(a, t_fault_of(name))


def attitude_altitude(d, name, out):
    """Fig. 3 / 5 / 8 / 11: attitude and altitude."""
    fig, ax = plt.subplots(2, 2, figsize=(10, 6), sharex=True)
    attitude_panels(ax.flat, d, name)
    for a in ax.flat:
        finish(a)
    for a in ax[1]:
        a.set_xlabel("time [s]")
    fig.suptitle(f"{name}: attitude and altitude")
    save(fig, out / f"{name}_attitude.png")


def forces(d, name, out):
    """Fig. 7 / 10 / 13: rotor forces and fault indicators; Fig. 6: virtual controls."""
    t = d["time"]
    fig, ax = plt.subplots(3, 1, figsize=(10, 8), sharex=True)
    for i in range(1, 5):
        ax[0].plot(t, d[f"F_{i}"], lw=1, label=f"F{i} (response)")
        ax[1].plot(t, d[f"fault_level_{i}"], lw=1, label=f"rotor {i}")
    ax[1].axhline(0.7, color="r", ls="--", lw=0.8, label="$d_T$ = 0.7")
    ax[1].set_ylim(-0.5, 1.5)
    for c in ("U_phi", "U_theta", "U_psi"):
        ax[2].plot(t, d[c], lw=1, label=c)
    ax[0].set_ylabel("rotor thrust [N]")
    ax[1].set_ylabel("est. loss of effectiveness [1]")
    ax[2].set_ylabel("virtual torques [N m]")
    ax[2].set_xlabel("time [s]")
    for a in ax:
        mark_fault(a, t_fault_of(name))
        a.grid(alpha=0.3)
        a.legend(loc="upper right", fontsize=7, ncol=6)
    fig.suptitle(f"{name}: rotor forces, fault indicators, virtual controls")
    save(fig, out / f"{name}_forces.png")


def rates(d, name, out):
    """Fig. 9 / 12: angular rates and velocities."""
    t = d["time"]
    fig, ax = plt.subplots(2, 1, figsize=(10, 6), sharex=True)
    for c in ("phi_dot", "theta_dot", "psi_dot"):
        ax[0].plot(t, d[c], lw=1, label=c)
    for c in ("x_dot", "y_dot", "z_dot"):
        ax[1].plot(t, d[c], lw=1, label=c)
    ax[0].set_ylabel("angle rates [rad/s]")
    ax[1].set_ylabel("velocities [m/s]")
    ax[1].set_xlabel("time [s]")
    for a in ax:
        mark_fault(a, t_fault_of(name))
        finish(a)
    fig.suptitle(f"{name}: angular rates and velocities")
    save(fig, out / f"{name}_rates.png")


def ground_track(d, name, out):
    """The x-y path flown against the reference path, with the start, the fault and the end."""
    fig, a = plt.subplots(figsize=(6.5, 6))
    ref = references(name, d["time"])
    if ref:
        a.plot(ref[0], ref[1], "--", color="C1", lw=1, label="reference path")
    a.plot(d["x"], d["y"], lw=1, color="C0", label="flown path (response)")
    a.plot(d["x"][0], d["y"][0], "o", color="g", label=f"start, t = {d['time'][0]:g} s")
    t_fault = t_fault_of(name)
    if t_fault is not None:
        k = min(int(np.searchsorted(d["time"], t_fault)), len(d["time"]) - 1)
        a.plot(d["x"][k], d["y"][k], "X", color="r", ms=9, label=f"fault, t = {t_fault:g} s")
    a.plot(d["x"][-1], d["y"][-1], "s", color="k", label=f"end, t = {d['time'][-1]:g} s")
    a.set_xlabel("x [m]")
    a.set_ylabel("y [m]")
    a.set_aspect("equal", adjustable="datalim")
    finish(a)
    a.set_title(f"{name}: ground track")
    save(fig, out / f"{name}_ground_track.png")


def fault_zoom(d, name, out):
    """The 2 s after the fault (and a little before): attitude, altitude, rotor thrusts (response
    against the controller's command) and the fault indicators."""
    t_fault = t_fault_of(name)
    if t_fault is None:
        return
    t = d["time"]
    sel = (t >= t_fault - ZOOM_BEFORE) & (t <= t_fault + ZOOM_AFTER)
    fig, ax = plt.subplots(3, 2, figsize=(11, 9), sharex=True)
    attitude_panels(ax.flat[:4], d, name, sel)
    for i in range(1, 5):
        line = ax[2, 0].plot(t[sel], d[f"F_{i}"][sel], lw=1, label=f"F{i} (response)")[0]
        ax[2, 0].plot(t[sel], d[f"F_cmd_{i}"][sel], lw=0.8, ls="--", color=line.get_color(),
                      label=f"F{i} command (reference)")
        ax[2, 1].plot(t[sel], d[f"fault_level_{i}"][sel], lw=1, label=f"rotor {i}")
    ax[2, 1].axhline(0.7, color="r", ls="--", lw=0.8, label="$d_T$ = 0.7")
    ax[2, 1].set_ylim(-0.5, 1.5)
    ax[2, 0].set_ylabel("rotor thrust [N]")
    ax[2, 1].set_ylabel("est. loss of effectiveness [1]")
    mark_fault(ax[2, 0], t_fault)
    mark_fault(ax[2, 1], t_fault)
    for a in ax.flat:
        finish(a)
    ax[2, 0].legend(fontsize=6, ncol=2)
    for a in ax[2]:
        a.set_xlabel("time [s]")
    fig.suptitle(f"{name}: the {ZOOM_AFTER:g} s after the fault")
    save(fig, out / f"{name}_fault_zoom.png")


# The plant parameters that make an experiment a wind experiment when any is not 0.
WIND_PARAMS = ["wind_speed", "turbulence_w20", "gust_amplitude"] + [
    f"{k}_{a}" for k in ("rotor_drag", "parasitic_drag") for a in "xyz"]


def is_wind(s) -> bool:
    return s is not None and any(float(s.plant.get(k, 0.0)) != 0.0 for k in WIND_PARAMS)


def wind(d, name, out):
    """The wind at the vehicle (the plant's wind_at_x/y/z, world frame) and the airspeed
    against the ground speed, with the gust's start and the fault."""
    s = spec_of(name)
    t = d["time"]
    fig, ax = plt.subplots(2, 1, figsize=(10, 6), sharex=True)
    for c in "xyz":
        ax[0].plot(t, d[f"wind_at_{c}"], lw=0.8, label=f"wind at the vehicle, {c} (world)")
    ax[0].plot(t, np.sqrt(d["wind_at_x"] ** 2 + d["wind_at_y"] ** 2 + d["wind_at_z"] ** 2), lw=1, color="k",
               label="its magnitude")
    ax[1].plot(t, d["airspeed"], lw=1, label="airspeed |v - wind|")
    ax[1].plot(t, np.sqrt(d["x_dot"] ** 2 + d["y_dot"] ** 2 + d["z_dot"] ** 2), lw=1, ls="--",
               label="ground speed |v|")
    ax[0].set_ylabel("wind [m/s]")
    ax[1].set_ylabel("speed [m/s]")
    ax[1].set_xlabel("time [s]")
    gust = float(s.plant.get("gust_amplitude", 0.0)) if s else 0.0
    for a in ax:
        if gust:
            a.axvline(float(s.plant.get("gust_start", 0.0)), color="C3", ls="-.", lw=1,
                      label=f"gust of {gust:g} m/s starts")
        mark_fault(a, t_fault_of(name))
        finish(a, loc="upper left")
    w20 = float(s.plant.get("turbulence_w20", 0.0)) if s else 0.0
    fig.suptitle(f"{name}: the wind at the vehicle and the airspeed"
                 + (f" (turbulence W20 = {w20:g} m/s)" if w20 else ""))
    save(fig, out / f"{name}_wind.png")


def fault_estimation(d, name, out):
    """Fig. 4: estimated lost thrust against the true offsets."""
    t = d["time"]
    s = Catalog.load().spec(name)
    f = next(f for f in s.faults if "offsets" in f)
    o1, o2 = scheduled(s, "F_offset_1", t), scheduled(s, "F_offset_2", t)
    fig, ax = plt.subplots(2, 1, figsize=(10, 6), sharex=True)
    for a, est, true, i in ((ax[0], d["f_o_1"], o1, 1), (ax[1], d["f_o_2"], o2, 2)):
        a.plot(t, true, "k--", lw=1.2, label=f"true lost thrust, rotor {i} (reference)")
        a.plot(t, est, lw=1, label=f"estimate $f_{{o{i}}}$ (response)")
        a.set_ylabel("lost thrust [N]")
        mark_fault(a, f["time"])
        finish(a)
    ax[1].set_xlabel("time [s]")
    fig.suptitle(f"{name}: fault estimation (Section 4.1)")
    save(fig, out / f"{name}_estimates.png")


def comparison(out):
    """Paper FTC against the same fault with physical rotor limits (the figure the paper lacks)."""
    runs = [(n, out / f"{n}.csv") for n in ("scenario1_paper", "scenario1_physical_mode1", "scenario1_physical_mode2")]
    runs = [(n, p) for n, p in runs if p.exists()]
    if len(runs) < 2:
        return
    fig, ax = plt.subplots(2, 1, figsize=(10, 6), sharex=True)
    for n, p in runs:
        d = load(p)
        ax[0].plot(d["time"], d["z"], lw=1, label=n)
        ax[1].plot(d["time"], np.hypot(d["x"], d["y"]), lw=1, label=n)
    ax[0].set_ylabel("altitude z [m]")
    ax[1].set_ylabel("horizontal distance [m]")
    ax[1].set_xlabel("time [s]")
    for a in ax:
        mark_fault(a, t_fault_of(runs[0][0]))
        finish(a)
    s = Catalog.load().spec(runs[0][0])
    fig.suptitle(f"Total loss of rotor {s.rotor()} at {s.fault_time():g} s: the paper's setting against physical rotors "
                 "(0 <= F <= F_max)")
    save(fig, out / "comparison_paper_vs_physical.png")


def main():
    out = Path(sys.argv[1] if len(sys.argv) > 1 else "target/demo")
    made = 0
    for csv in sorted(out.glob("*.csv")):
        d = load(csv)
        name = csv.stem
        attitude_altitude(d, name, out)
        forces(d, name, out)
        rates(d, name, out)
        ground_track(d, name, out)
        fault_zoom(d, name, out)
        s = spec_of(name)
        if s is not None and s.fault_time() is not None and any("offsets" in f for f in s.faults):
            fault_estimation(d, name, out)
        if is_wind(s) and "wind_at_x" in d.dtype.names:
            wind(d, name, out)
        made += 1
    comparison(out)
    print(f"figures for {made} experiments in {out}")


if __name__ == "__main__":
    main()
