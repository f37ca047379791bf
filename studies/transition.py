"""The best transition any controller could fly after a rotor loss (docs/ftc_real_motors.md,
section 8): an optimal control problem on the plant's own discrete dynamics, solved with CasADi
and IPOPT, for the campaign's lost runs.

The plant model here is quadplant's sub-step (plant/src/lib.rs, `Quad::substep`): first-order
rotor lag, effectiveness, the rigid body of eq. (1) with the rotors' gyroscopic term and the
reaction torque of their speed changes, RK4, the quaternion normalised. Its parameters are read
from the plant FMU's modelDescription (the one table they are generated from) and the case's
entry; `replay` checks it against a native trace.

The problem, from the communication point the fault enters at (the state of the native trace
there):
- the command over the first step is the controller's (the fault shows in the next sample at the
  earliest); from then on every rotor's command is free in [0, F_max], held over each
  communication step, as a controller's is (the controller never commands beyond its limits);
- the information is perfect: the fault, the plant and its mass are known at that first sample,
  with no noise, and the optimiser sees the future;
- `relaxed`: minimise the peak altitude drop over the horizon, nothing asked of the end. Every
  flight that is not lost keeps its drop under the lost band over this horizon, so a relaxed
  optimum above the band means no controller can fly the case (up to the local optimality of
  IPOPT, which starts from the controller's own flight);
- `recovered`: the same with a recovered state at the horizon (not sinking, thrust axis within
  10 degrees of vertical, roll and pitch rates within 1 rad/s): an optimum under the band shows a
  flight that survives the transition, which the controller did not find.

    .venv/bin/python studies/transition.py target/campaign/results.csv [--horizon 2.0] [--substep 0.002]
        [--min-loss 0.5] [--relaxed-only]

flies the lost runs of a campaign again natively with their traces and prints the table of
docs/ftc_real_motors.md, section 8 (a minute to half an hour per case). The rows are kept in
transition.json beside results.csv (a case solved with the same settings is not solved again),
and flyable.md beside it says what the campaign survives over the runs some controller can fly
(`cargo xtask results` carries it). Needs CasADi: `pip install -e "python[studies]"`.

A wind campaign's results.csv (campaign.json's "kind": "wind", docs/wind.md) gives its lost
cruises (wind_campaign.draw_wind_cases), `--turbulence none light` and `--feasible-only` select
classes; the model is then the plant in moving air (substep_in_air: the drag against the
airspeed, the asymmetric lag, the native trace's wind at the vehicle):

    .venv/bin/python studies/transition.py target/campaign_wind/results.csv --relaxed-only --substep 0.002
        --min-loss 0.5 --turbulence none light --feasible-only
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from quadftc_sim.harness import FMU_DIR, Trace

PARAMS = ("m", "L", "Ix", "Iy", "Iz", "b", "d", "J_m", "K1", "K2", "K3", "K4", "K5", "K6", "g")
# The plant's parameters of flight in moving air (docs/wind.md): the drag against the airspeed,
# the spin-down lag (negative: motor_tau) and the mean wind's shear profile.
AIR_PARAMS = ("motor_tau_down", "rotor_drag_x", "rotor_drag_y", "rotor_drag_z", "parasitic_drag_x",
              "parasitic_drag_y", "parasitic_drag_z", "wind_speed", "wind_from", "wind_shear", "wind_z0")
FT = 0.3048
H_MIN, H_MAX, H_REF = 3 * FT, 1000 * FT, 20 * FT  # plant/src/wind.rs: the log profile's bounds and reference
RECOVERED_TILT = math.radians(10.0)
RECOVERED_RATE = 1.0  # rad/s, roll and pitch
SUBSTEP = 1e-3  # the plant's sub-step, at most (MAX_SUBSTEP in plant/src/sim.rs; test_transition holds them equal)


def vehicle(plant_fmu: Path | None = None) -> dict[str, float]:
    """The plant's parameter defaults, from its modelDescription."""
    from fmpy import read_model_description

    md = read_model_description(str(plant_fmu or FMU_DIR / "quadplant.fmu"))
    start = {v.name: v.start for v in md.modelVariables}
    v = {n: float(start[n]) for n in PARAMS}
    v["F_max"], v["motor_tau"] = float(start["F_max"]), float(start["motor_tau"])
    for n in AIR_PARAMS:
        x = start[n]
        v[n] = float({"true": 1.0, "false": 0.0}.get(str(x).lower(), x))
    return v


def tau_down(v: dict) -> float:
    """The spin-down lag the plant uses (plant/src/sim.rs: negative is motor_tau)."""
    t = v.get("motor_tau_down", -1.0)
    return t if t >= 0 else v["motor_tau"]


def mean_wind(v: dict, z):
    """The mean wind at altitude z (plant/src/wind.rs, Wind::mean: towards the azimuth opposite
    wind_from, with the log profile if wind_shear); numbers or CasADi expressions."""
    import casadi as ca

    speed = v.get("wind_speed", 0.0)
    if speed == 0.0:
        return [0.0, 0.0, 0.0]
    if v.get("wind_shear", 0.0):
        h = ca.fmin(ca.fmax(z, H_MIN), H_MAX) if not isinstance(z, float) else min(max(z, H_MIN), H_MAX)
        log = ca.log if not isinstance(z, float) else math.log
        speed = speed * log(h / v["wind_z0"]) / math.log(H_REF / v["wind_z0"])
    return [-math.cos(v["wind_from"]) * speed, -math.sin(v["wind_from"]) * speed, 0.0]


def in_air(v: dict) -> bool:
    """Whether the case's plant flies the model of docs/wind.md beyond the hover one: drag
    against the airspeed, a spin-down lag of its own or a wind (the hover model keeps its bits)."""
    return (any(v.get(n, 0.0) != 0.0 for n in AIR_PARAMS[1:7]) or tau_down(v) != v["motor_tau"]
            or v.get("wind_speed", 0.0) != 0.0)


@dataclass
class Problem:
    name: str
    v: dict             # vehicle parameters, the case's plant values applied
    eff: np.ndarray     # rotor effectiveness after the fault
    h: float            # communication step
    n_sub: int          # model sub-steps per step
    x0: np.ndarray      # p, v, q (w, x, y, z), body rates, lagged thrusts at the fault's point
    held: np.ndarray    # the controller's commands, one row per step (what the plant held)
    z_trace: np.ndarray  # the plant's altitude at each point of the native flight
    failed: int
    loss: float
    # The flight in moving air (in_air), else None: the wind at the vehicle at the start of each
    # model sub-step, less the mean wind at the native altitude there (one row a sub-step; the
    # model adds the mean wind at its own altitude)
    wind: np.ndarray | None = None
    n_lag: int = 1      # in moving air: plant sub-steps per model sub-step (substep_in_air)

    @property
    def steps(self) -> int:
        return len(self.held)

    @property
    def margin(self) -> float:
        """Thrust at zero roll/pitch torque over the weight (campaign.thrust_margin)."""
        return 2 * self.v["F_max"] * (2 - self.loss) / (self.v["m"] * self.v["g"])


def quat_from_euler(phi: float, theta: float, psi: float) -> list[float]:
    """ZYX Euler angles to (w, x, y, z), as nalgebra's from_euler_angles."""
    cr, sr = math.cos(phi / 2), math.sin(phi / 2)
    cp, sp = math.cos(theta / 2), math.sin(theta / 2)
    cy, sy = math.cos(psi / 2), math.sin(psi / 2)
    return [cr * cp * cy + sr * sp * sy, sr * cp * cy - cr * sp * sy,
            cr * sp * cy + sr * cp * sy, cr * cp * sy - sr * sp * cy]


def problem(spec, trace: Trace, v: dict, horizon: float, substep_max: float = SUBSTEP,
            wind_held: bool = False) -> Problem:
    """The case (a resolved catalogue entry, catalog.Spec) from the communication point its
    single fault enters at.

    In moving air (in_air) the wind at the vehicle is the native trace's (wind_at_x/y/z, the
    wind the plant's next sub-step flies in), interpolated linearly between the communication
    points to the model's sub-steps (`wind_held`: held over each step), with the mean wind's
    share moved to the model's altitude (the shear profile). The rest (turbulence, gust) is
    taken where the native vehicle was: the optimiser's vehicle deviates from it by metres over
    the horizon, against turbulence scale lengths of 5 m (vertical) and 37 m (horizontal) at
    5 m, and the field's advection at the native vehicle's speed is kept."""
    pl = spec.plant
    if (int(pl.get("model", 2)), bool(pl.get("thrust_limits", True)), bool(pl.get("rotor_reaction", True))) != (2, True, True):
        raise ValueError(f"{spec.name}: the model is of the rigid body with rotor limits and reaction torque")
    if len(spec.faults) != 1 or spec.faults[0].get("via", "input") != "input":
        raise ValueError(f"{spec.name}: one rotor loss through the plant's input")
    v = dict(v)
    for k, x in pl.items():
        if k in v:
            v[k] = float(x)
    (f,) = spec.faults
    h = float(spec.step)
    eff = np.ones(4)
    eff[f["rotor"] - 1] = 1.0 - f["loss"]
    t = trace.time
    j0 = int(np.searchsorted(t, f["time"] - 1e-9))
    steps = int(round(horizon / h))
    if j0 + steps >= len(t):
        raise ValueError(f"{spec.name}: the trace ends before the horizon")
    c = lambda n, j: float(trace[n][j])  # noqa: E731
    # The row of the point the fault enters at shows the thrusts produced before it, which are
    # the lagged states (nothing failed before).
    lag = [c(f"F_{i}", j0) for i in range(1, 5)]
    x0 = np.array([c("x", j0), c("y", j0), c("z", j0), c("x_dot", j0), c("y_dot", j0), c("z_dot", j0),
                   *quat_from_euler(c("phi", j0), c("theta", j0), c("psi", j0)),
                   c("p", j0), c("q", j0), c("r", j0), *lag])
    held = np.array([[c(f"F_cmd_{i}", j0 + j) for i in range(1, 5)] for j in range(steps)])
    n_sub, n_lag = max(1, math.ceil(h / substep_max - 1e-9)), 1
    wind = None
    if in_air(v):
        # (a model sub-step of a whole number of the plant's, substep_in_air)
        n_plant = max(1, math.ceil(h / SUBSTEP - 1e-9))
        n_sub = min(k for k in range(1, n_plant + 1) if n_plant % k == 0 and h / k <= substep_max * (1 + 1e-9))
        n_lag = n_plant // n_sub
        if "wind_at_x" not in trace.cols:
            raise ValueError(f"{spec.name}: the trace has no wind_at_x/y/z")
        w = np.array([trace[f"wind_at_{a}"][j0:j0 + steps + 1] for a in "xyz"], dtype=float).T
        z = np.asarray(trace["z"][j0:j0 + steps + 1], dtype=float)
        frac = np.zeros(n_sub) if wind_held else np.arange(n_sub) / n_sub
        ws = (w[:-1, None, :] + frac[None, :, None] * (w[1:] - w[:-1])[:, None, :]).reshape(-1, 3)
        zs = (z[:-1, None] + frac[None, :] * (z[1:] - z[:-1])[:, None]).reshape(-1)
        wind = ws - np.array([mean_wind(v, float(zk)) for zk in zs])
    return Problem(spec.name, v, eff, h, n_sub, x0, held,
                   np.asarray(trace["z"][j0:j0 + steps + 1], dtype=float), f["rotor"] - 1, float(f["loss"]), wind, n_lag)


def substep(P: Problem):
    """One plant sub-step as a CasADi function (x, u) -> x; in moving air (P.wind set)
    (x, u, w) -> x with w the sub-step's row of P.wind (substep_in_air)."""
    import casadi as ca

    if P.wind is not None:
        return substep_in_air(P)

    v, hs = P.v, P.h / P.n_sub
    inertia = ca.DM([v["Ix"], v["Iy"], v["Iz"]])
    k_rot = ca.DM([v["K1"], v["K2"], v["K3"]])
    k_tr = ca.DM([v["K4"], v["K5"], v["K6"]])
    x, u = ca.SX.sym("x", 17), ca.SX.sym("u", 4)
    a = 1.0 - math.exp(-hs / v["motor_tau"]) if v["motor_tau"] > 0 else 1.0
    lag0 = x[13:17]
    lag1 = lag0 + (u - lag0) * a
    f0, f1 = P.eff * lag0, P.eff * lag1

    def omega_r(f):  # w2 + w4 - w1 - w3; smoothed at zero speed (the derivative of sqrt), which
        # leaves each speed 1 rad/s low of the plant's at speed (of 200 to 360): J_m Omega within 0.5 %
        w = [ca.sqrt(ca.fmax(f[i], 0) / v["b"] + 1.0) - 1.0 for i in range(4)]
        return w[1] + w[3] - w[0] - w[2]

    om = omega_r(f1)
    tau_z = -v["J_m"] * (om - omega_r(f0)) / hs  # the reaction of the rotors' speed change
    thrust = ca.sum1(f1)
    kd = v["d"] / v["b"]
    torque = ca.vertcat(v["L"] * (f1[3] - f1[1]), v["L"] * (f1[2] - f1[0]),
                        kd * (f1[0] - f1[1] + f1[2] - f1[3]) + tau_z)

    def rhs(s):
        q = s[6:10] / ca.norm_2(s[6:10])
        ez = ca.vertcat(2 * (q[1] * q[3] + q[0] * q[2]), 2 * (q[2] * q[3] - q[0] * q[1]), 1 - 2 * (q[1] ** 2 + q[2] ** 2))
        acc = ez * (thrust / v["m"]) - k_tr * s[3:6] / v["m"] - ca.vertcat(0, 0, v["g"])
        return ca.vertcat(s[3:6], acc, rotation_rhs(v, s, torque, om, inertia, k_rot))

    return ca.Function("substep", [x, u], [ca.vertcat(rk4(rhs, x[0:13], hs), lag1)])


def rotation_rhs(v: dict, s, torque, om, inertia, k_rot):
    """The quaternion's and the body rates' derivatives of the rigid body (eq. 1 with the rotors'
    gyroscopic term, quad_model::dynamics) at state `s`."""
    import casadi as ca

    w = s[10:13]
    mom = inertia * w + ca.vertcat(0, 0, v["J_m"] * om)
    dw = (torque - ca.cross(w, mom) - k_rot * w) / inertia
    p = s[6:10]
    dq = 0.5 * ca.vertcat(-p[1] * w[0] - p[2] * w[1] - p[3] * w[2], p[0] * w[0] + p[2] * w[2] - p[3] * w[1],
                          p[0] * w[1] - p[1] * w[2] + p[3] * w[0], p[0] * w[2] + p[1] * w[1] - p[2] * w[0])
    return ca.vertcat(dq, dw)


def rk4(rhs, s, hs):
    """One RK4 step of `hs` from `s`, the quaternion normalised after it (as the plant does)."""
    import casadi as ca

    k1 = rhs(s)
    k2 = rhs(s + hs / 2 * k1)
    k3 = rhs(s + hs / 2 * k2)
    k4 = rhs(s + hs * k3)
    sn = s + hs / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    return ca.vertcat(sn[0:6], sn[6:10] / ca.norm_2(sn[6:10]), sn[10:13])


def substep_in_air(P: Problem):
    """The plant's sub-step in moving air (Quad::substep with rigid_body_rhs_in_air) as a CasADi
    function (x, u, w) -> x: the drag K4..K6 and Aero::force (the rotor drag
    R diag(dx, dy, dz) R^T v_air and the parasitic R |v_b| diag(cx, cy, cz) v_b) against the
    airspeed v - wind, the wind w + the mean wind at the sub-step's starting altitude, held over
    the sub-step as the plant holds it; each rotor's lag with motor_tau while its command is at
    or above its lagged command and motor_tau_down below (motor::lag_towards_asymmetric, without
    its snap of 1e-12 N). A model sub-step of P.n_lag plant sub-steps (problem() picks a whole
    number) advances the lag over each of them and flies the mean of their thrusts, torques and
    rotor speeds: the plant's impulses over the sub-step (its reaction torque exactly), where
    substep's coarser sub-step applies the lagged thrust of the sub-step's end throughout."""
    import casadi as ca

    v, hs = P.v, P.h / P.n_sub
    inertia = ca.DM([v["Ix"], v["Iy"], v["Iz"]])
    k_rot = ca.DM([v["K1"], v["K2"], v["K3"]])
    k_tr = ca.DM([v["K4"], v["K5"], v["K6"]])
    d_rot = ca.DM([v["rotor_drag_x"], v["rotor_drag_y"], v["rotor_drag_z"]])
    c_par = ca.DM([v["parasitic_drag_x"], v["parasitic_drag_y"], v["parasitic_drag_z"]])
    x, u, wr = ca.SX.sym("x", 17), ca.SX.sym("u", 4), ca.SX.sym("w", 3)
    a_of = lambda tau: 1.0 - math.exp(-hs / P.n_lag / tau) if tau > 0 else 1.0  # noqa: E731
    a_up, a_dn = a_of(v["motor_tau"]), a_of(tau_down(v))
    lag0 = lag1 = x[13:17]
    fs = []
    for _ in range(P.n_lag):
        lag1 = ca.vertcat(*[lag1[i] + (u[i] - lag1[i]) * ca.if_else(u[i] < lag1[i], a_dn, a_up) for i in range(4)])
        fs.append(P.eff * lag1)
    f0, f1 = P.eff * lag0, sum(fs) / P.n_lag

    def omega_r(f):  # as substep's smoothed at zero speed, less its offset at speed: each speed
        # within 2e-3 rad/s of the plant's at 200 rad/s and more (substep's is 1 rad/s low, which
        # precesses a cruise's spin by millimetres of altitude over 2 s)
        w = [ca.sqrt(ca.fmax(f[i], 0) / v["b"] + 1.0) for i in range(4)]
        w = [wi - 1.0 / wi for wi in w]
        return w[1] + w[3] - w[0] - w[2]

    om = sum(omega_r(f) for f in fs) / P.n_lag
    tau_z = -v["J_m"] * (omega_r(fs[-1]) - omega_r(f0)) / hs
    thrust = ca.sum1(f1)
    kd = v["d"] / v["b"]
    torque = ca.vertcat(v["L"] * (f1[3] - f1[1]), v["L"] * (f1[2] - f1[0]),
                        kd * (f1[0] - f1[1] + f1[2] - f1[3]) + tau_z)
    wind = wr + ca.vertcat(*mean_wind(v, x[2]))  # at the sub-step's start, held over it

    def rhs(s):
        q = s[6:10] / ca.norm_2(s[6:10])
        R = ca.vertcat(
            ca.horzcat(1 - 2 * (q[2] ** 2 + q[3] ** 2), 2 * (q[1] * q[2] - q[0] * q[3]), 2 * (q[1] * q[3] + q[0] * q[2])),
            ca.horzcat(2 * (q[1] * q[2] + q[0] * q[3]), 1 - 2 * (q[1] ** 2 + q[3] ** 2), 2 * (q[2] * q[3] - q[0] * q[1])),
            ca.horzcat(2 * (q[1] * q[3] - q[0] * q[2]), 2 * (q[2] * q[3] + q[0] * q[1]), 1 - 2 * (q[1] ** 2 + q[2] ** 2)))
        v_air = s[3:6] - wind
        vb = R.T @ v_air
        # |v_b| smoothed at zero airspeed by 1e-6 m/s (the plant's norm is 0 there)
        aero = R @ (-(d_rot + c_par * ca.sqrt(ca.sumsqr(vb) + 1e-12)) * vb)
        acc = R[:, 2] * (thrust / v["m"]) - k_tr * v_air / v["m"] + aero / v["m"] - ca.vertcat(0, 0, v["g"])
        return ca.vertcat(s[3:6], acc, rotation_rhs(v, s, torque, om, inertia, k_rot))

    return ca.Function("substep_in_air", [x, u, wr], [ca.vertcat(rk4(rhs, x[0:13], hs), lag1)])


def fly(P: Problem, phi, commands: np.ndarray) -> np.ndarray:
    """The model's states at every sub-step under commands held over each step."""
    x = np.asarray(P.x0, dtype=float)
    out = [x]
    k = 0
    for u in np.clip(commands, 0.0, P.v["F_max"]):
        for _ in range(P.n_sub):
            x = np.asarray(phi(x, u) if P.wind is None else phi(x, u, P.wind[k])).ravel()
            out.append(x)
            k += 1
    return np.array(out)


def replay(P: Problem, phi=None) -> float:
    """The largest altitude difference between the model under the controller's commands and the
    native flight, at the communication points until the native vehicle comes within 5 cm of the
    ground (the model has none)."""
    X = fly(P, phi or substep(P), P.held)
    air = np.cumprod(P.z_trace > 0.05).astype(bool)
    return float(np.max(np.abs(X[:: P.n_sub, 2] - P.z_trace)[air]))


def tilt(X: np.ndarray) -> np.ndarray:
    return np.degrees(np.arccos(np.clip(1 - 2 * (X[:, 7] ** 2 + X[:, 8] ** 2), -1, 1)))


def optimise(P: Problem, phi, start: np.ndarray, recovered: bool, max_iter: int = 1000, exact: bool = False) -> dict:
    """Least peak altitude drop from the commands `start` (multiple shooting, one node a sub-step;
    IPOPT with a limited-memory Hessian, or the exact one)."""
    import casadi as ca

    M, ns, fmax = P.steps, P.n_sub, P.v["F_max"]
    N = M * ns
    o = ca.Opti()
    X, U, s = o.variable(17, N + 1), o.variable(4, M), o.variable()
    o.subject_to(X[:, 0] == P.x0)
    o.subject_to(o.bounded(0, ca.vec(X[13:17, 1:]), fmax))
    o.subject_to(U[:, 0] == P.held[0])  # decided before the fault shows
    o.subject_to(o.bounded(0, ca.vec(U[:, 1:]), fmax))
    held = ca.horzcat(*[U[:, j] for j in range(M) for _ in range(ns)])
    air = [] if P.wind is None else [ca.DM(P.wind[:N].T)]
    o.subject_to(X[:, 1:] == phi.map(N)(X[:, :-1], held, *air))
    z0 = P.x0[2]
    o.subject_to(z0 - X[2, :] <= s)
    if recovered:
        q = X[6:10, N]
        o.subject_to(X[5, N] >= 0)
        o.subject_to(1 - 2 * (q[1] ** 2 + q[2] ** 2) >= math.cos(RECOVERED_TILT))
        o.subject_to(o.bounded(-RECOVERED_RATE, X[10:12, N], RECOVERED_RATE))
    # A small penalty on the command's changes: a unique, smooth optimum (it moves the drop by
    # far less than a millimetre).
    o.minimize(s + 1e-4 * ca.sumsqr(U[:, 1:] - U[:, :-1]) / fmax ** 2)
    X0 = fly(P, phi, start)
    o.set_initial(X, X0.T)
    o.set_initial(U, np.clip(start, 0, fmax).T)
    o.set_initial(s, float(np.max(z0 - X0[:, 2])))
    o.solver("ipopt", {"print_time": False}, {"max_iter": max_iter, "print_level": 0, "tol": 1e-6, "sb": "yes",
                                              "mu_strategy": "adaptive",
                                              "hessian_approximation": "exact" if exact else "limited-memory"})
    try:
        sol, ok = o.solve(), True
    except RuntimeError:
        sol, ok = o.debug, False
    Uo = np.clip(np.array(sol.value(U)).reshape(4, M).T, 0.0, fmax)  # IPOPT may overstep a bound by its tolerance
    Xo = fly(P, phi, Uo)  # the answer flown again on the model, not read off the solver
    ends = bool(Xo[-1, 5] >= -1e-3 and tilt(Xo[-1:])[0] <= math.degrees(RECOVERED_TILT) + 0.01
                and np.all(np.abs(Xo[-1, 10:12]) <= RECOVERED_RATE + 1e-3))
    return {"converged": bool(ok and (ends or not recovered)), "ends_recovered": ends, "status": o.return_status(),
            "drop": float(np.max(z0 - Xo[:, 2])), "commands": Uo, "states": Xo}


def study(P: Problem, save: Path | None = None, relaxed_only: bool = False) -> dict:
    """The relaxed and the recovered optimum from the controller's flight (polished with the exact
    Hessian where the limited-memory one did not converge); the relaxed one again from the
    recovered answer if that is lower (a recovered flight is a relaxed one too). With `save`, the
    flights are written to save/<case>.npz (`save_flights`). `relaxed_only` skips the recovered
    problem: enough to show that a case cannot be flown, never that it can."""
    phi = substep(P)
    t0 = time.time()
    on_model = fly(P, phi, P.held)
    out = {"name": P.name, "margin": P.margin, "loss": P.loss, "step": P.h, "motor_tau": P.v["motor_tau"],
           "model_error": replay(P, phi), "controller_drop": float(np.max(P.z_trace[0] - P.z_trace)),
           "controller_model_drop": float(np.max(P.x0[2] - on_model[:, 2]))}
    if P.wind is not None:
        out["motor_tau_down"] = tau_down(P.v)

    def best(start, recovered):
        r = optimise(P, phi, start, recovered)
        if r["converged"] and (recovered or r["drop"] <= out["controller_model_drop"] + 1e-3):
            return r
        # (not converged, or ended above the flight it started from: polished with the exact
        # Hessian, from its answer or, if that is worse than the start, from the start)
        worse = r["drop"] > out["controller_model_drop"] + 1e-3 and not recovered
        again = optimise(P, phi, start if worse else r["commands"], recovered, max_iter=300, exact=True)
        better = again["converged"] and (not r["converged"] or again["drop"] <= r["drop"])
        return again if better else r

    kinds = ("relaxed",) if relaxed_only else ("relaxed", "recovered")
    res = {kind: best(P.held, kind == "recovered") for kind in kinds}
    rec, rel = res.get("recovered"), res["relaxed"]
    if rec is not None and rec["converged"] and (not rel["converged"] or rec["drop"] < rel["drop"]):
        again = best(rec["commands"], False)
        if again["converged"] and again["drop"] <= rec["drop"]:
            res["relaxed"] = again
        elif not rel["converged"] or rec["drop"] < rel["drop"]:
            # A recovered flight is a relaxed one, but not a relaxed optimum: no lower bound.
            res["relaxed"] = dict(rec, converged=False)
    for kind, r in res.items():
        opp = (P.failed + 2) % 4
        out[kind] = {"converged": r["converged"], "ends_recovered": r["ends_recovered"], "status": r["status"],
                     "drop": r["drop"],
                     "opposite_mean": float(np.mean(r["commands"][1:, opp]) / P.v["F_max"]),
                     "max_tilt": float(np.max(tilt(r["states"])))}
    if relaxed_only:
        out["recovered"] = {"converged": False, "ends_recovered": False, "status": "not solved", "drop": math.nan}
    out["seconds"] = round(time.time() - t0, 1)
    if save is not None:
        save_flights(save / f"{P.name}.npz", P, fly(P, phi, P.held), res)
    return out


def save_flights(path: Path, P: Problem, controller: np.ndarray, res: dict) -> None:
    """The controller's commands and the optimum's, one row per communication step, and their
    flights on the model, one row per sub-step (columns as Problem.x0: position, velocity,
    quaternion w x y z, body rates, lagged thrusts), for comparing the transitions step by step."""
    np.savez(path, step=P.h, n_sub=P.n_sub, failed=P.failed, f_max=P.v["F_max"], motor_tau=P.v["motor_tau"],
             controller_commands=P.held, controller_states=controller,
             **{f"{k}_{w}": r[w] for k, r in res.items() for w in ("commands", "states")})


def tilted_spin(v: dict, rho: float, m: float | None = None) -> dict:
    """The spinning hover after a total loss with the opposite rotor at rho times the pair's
    thrust (Mueller and D'Andrea's relaxed hover with rho > 0): body rates w n, with n the body
    direction of the vertical, constant; the opposite rotor's torque about the failed rotor's
    axis held by w x (I w + J_m Omega e3); the pair at equal thrust f, (2 + rho) f n_z = m g.
    Rotor 2 failed (the others alike by symmetry). Returns the pair's thrust f, the spin rate and
    the tilt of the spin axis in the body."""
    import casadi as ca

    m = v["m"] if m is None else m
    inertia = ca.DM([v["Ix"], v["Iy"], v["Iz"]])
    k_rot = ca.DM([v["K1"], v["K2"], v["K3"]])
    x = ca.SX.sym("x", 5)  # spin rate, n, f
    w, n, f = x[0], x[1:4], x[4]
    f4 = rho * f
    torque = ca.vertcat(v["L"] * f4, 0, v["d"] / v["b"] * (2 * f - f4))
    om = ca.sqrt(f4 / v["b"]) - 2 * ca.sqrt(f / v["b"])
    wv = w * n
    g = ca.vertcat(ca.cross(wv, inertia * wv + ca.vertcat(0, 0, v["J_m"] * om)) + k_rot * wv - torque,
                   (2 + rho) * f * n[2] - m * v["g"], ca.sumsqr(n) - 1)
    solver = ca.nlpsol("spin", "ipopt", {"x": x, "f": f, "g": g}, {"ipopt.print_level": 0, "print_time": 0, "ipopt.sb": "yes"})
    r = solver(x0=[10, 0, 0, 1, m * v["g"] / 2], lbg=0, ubg=0, lbx=[0.1, -1, -1, 0, 1e-3], ubx=[100, 1, 1, 1, 100])
    if not solver.stats()["success"]:
        raise RuntimeError(f"no spinning hover at rho = {rho}")
    xs = np.array(r["x"]).ravel()
    return {"rho": rho, "pair_thrust": float(xs[4]), "spin_rate": float(xs[0]), "axis_tilt": math.degrees(math.acos(xs[3])),
            "n": xs[1:4].tolist()}


def campaign_meta(results: Path) -> dict:
    return json.loads((results.parent / "campaign.json").read_text()) if (results.parent / "campaign.json").exists() else {}


def lost_entries(results: Path, seed: int, select=None) -> list[dict]:
    """The catalogue entries of a campaign's lost runs (drawn again from its seed; a wind
    campaign's, "kind": "wind", with wind_campaign.draw_wind_cases), those whose results row
    `select` takes if given."""
    from quadftc_sim.campaign import controller_defaults, draw_cases, fmu_path

    rows = list(csv.DictReader(open(results)))
    meta = campaign_meta(results)
    d = controller_defaults(fmu_path("quadftc"))
    runs, seed = meta.get("runs", max(int(r["id"]) for r in rows) + 1), meta.get("seed", seed)
    if meta.get("kind") == "wind":
        from quadftc_sim.wind_campaign import draw_wind_cases

        # (as campaign.run_campaign draws them)
        cases = draw_wind_cases(runs, seed, d["m"], d["g"], meta.get("tell_motor_tau", True), False,
                                tuple(meta.get("window", (10.0, 20.0))), meta.get("after", 20.0),
                                meta.get("vehicle_mass"), d["vehicle"], d["vehicle"].get("K4", 0.01))
    elif meta.get("kind", "fault") != "fault":
        raise ValueError(f"{results}: a campaign of kind {meta['kind']} has no losses to study")
    else:
        cases = draw_cases(runs, seed, d["m"], d["g"], meta.get("tell_motor_tau", True),
                           tuple(meta.get("window", (10.0, 20.0))), meta.get("after", 20.0), meta.get("vehicle_mass"),
                           d["vehicle"], meta.get("raw_steps", False))
    return [cases[int(r["id"])]["entry"] for r in rows if r.get("status") == "ok" and r["survived"] == "0"
            and (select is None or select(r))]


def case_name(results: Path, row: dict) -> str:
    """The catalogue name of a results row's case."""
    return f"{'wind' if campaign_meta(results).get('kind') == 'wind' else 'case'}-{row['id']}"


VERDICTS = {"unflyable": "cannot be flown", "flyable": "can be flown", "open": "open",
            "solver": "open (the solver's answer is above the controller's)"}


def verdict_of(r: dict, band: float) -> str:
    """`unflyable`: the relaxed optimum (a least peak drop) is above the lost band by more than
    the model's error against the native flight, and no worse than the controller's own commands
    on the model (an answer above a flight the model already has is not an optimum); `flyable`: a
    recovered flight within the band by that error, its commands flown again on the model; else
    `open`, or `solver` where IPOPT ended above the controller's flight. The band is the
    reference's, the drops are from the altitude at the fault's point: `ref_offset` (that
    altitude above the reference, the wind campaign's rows) widens the band for `unflyable` where
    positive and narrows it for `flyable` where negative."""
    rel, rec = r["relaxed"], r["recovered"]
    off = r.get("ref_offset", 0.0)
    # (rows written before the controller's flight on the model was kept: the native flight and
    # the model's largest difference from it)
    on_model = r.get("controller_model_drop", r["controller_drop"] + r["model_error"])
    err = r["model_error"]
    if rel["converged"] and rel["drop"] > band + err + max(off, 0.0):
        return "unflyable" if rel["drop"] <= on_model + 1e-3 else "solver"
    if rec.get("ends_recovered", rec["converged"]) and rec["drop"] <= band - err + min(off, 0.0):
        return "flyable"
    return "open"


def flyable_markdown(results: Path, rows: list[dict], band: float, command: str) -> str:
    """What the campaign survives over the runs some controller can fly: its lost runs that the
    study shows no controller can fly counted apart, every other run (studied or not) counted."""
    from quadftc_sim.campaign import wilson

    ran = [r for r in csv.DictReader(open(results)) if r.get("status") == "ok"]
    lost = {case_name(results, r) for r in ran if r["survived"] == "0"}
    verdicts = {r["name"]: verdict_of(r, band) for r in rows if r["name"] in lost}
    unflyable = sum(v == "unflyable" for v in verdicts.values())
    survived = len(ran) - len(lost)
    p, lo, hi = wilson(survived, len(ran) - unflyable)
    count = {k: sum(v == k for v in verdicts.values()) for k in VERDICTS}
    return "\n".join([
        f"`{command}`", "",
        f"Lost: {len(lost)} of {len(ran)} runs. The optimal transition (docs/ftc_real_motors.md, section 8) "
        f"on {len(verdicts)} of them: {count['unflyable']} cannot be flown by any controller, "
        f"{count['flyable']} can, {count['open'] + count['solver']} open; {len(lost) - len(verdicts)} not studied "
        "(counted as flyable).", "",
        f"Survival over what can be flown: {100 * p:.2f} % [{100 * lo:.2f}, {100 * hi:.2f}] "
        f"({survived}/{len(ran) - unflyable})", "",
        markdown([r for r in rows if r["name"] in lost], band, wind_classes(results)), ""])


def wind_classes(results: Path) -> dict | None:
    """A wind campaign's case classes by case name (its results rows), else None."""
    if campaign_meta(results).get("kind") != "wind":
        return None
    return {case_name(results, r): r for r in csv.DictReader(open(results)) if r.get("status") == "ok"}


def markdown(rows: list[dict], band: float, wind: dict | None = None) -> str:
    """The table of the study; with `wind` (wind_classes) a wind campaign's, with each case's
    class: ground speed, turbulence, gust, feasibility, F_max x hover and both lags."""
    def cell(r):
        if r["status"] == "not solved":
            return "-"
        return f"{100 * r['drop']:.0f}" + ("" if r["converged"] else " (not converged)")

    if wind is not None:
        lines = ["| case | speed (m/s) | turbulence | gust | feasible | F_max x hover | lag up / down (ms) | "
                 "step (ms) | at the fault, above the reference (cm) | controller (cm) | relaxed optimum (cm) | "
                 "recovered optimum (cm) | verdict |", "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
        for r in sorted(rows, key=lambda r: (wind[r["name"]]["turbulence"] != "none", r["margin"])):
            c = wind[r["name"]]
            lines.append(f"| {r['name']} | {float(c['speed']):.1f} | {c['turbulence']} | {'yes' if c['gust'] == '1' else 'no'} | "
                         f"{'yes' if c['feasible'] == '1' else 'no'} | {float(c['f_max_x_hover']):.2f} | "
                         f"{1e3 * float(c['motor_tau']):.0f} / {1e3 * float(c['motor_tau_down']):.0f} | "
                         f"{1e3 * r['step']:g} | {100 * r.get('ref_offset', math.nan):.1f} | "
                         f"{100 * min(r['controller_drop'], 9.99):.0f} | {cell(r['relaxed'])} | "
                         f"{cell(r['recovered'])} | {VERDICTS[verdict_of(r, band)]} |")
        return "\n".join(lines)

    lines = [f"| case | loss | margin | step (ms) | lag (ms) | controller (cm) | relaxed optimum (cm) | "
             f"recovered optimum (cm) | verdict |", "|---|---|---|---|---|---|---|---|---|"]
    for r in sorted(rows, key=lambda r: r["margin"]):
        rel, rec = r["relaxed"], r["recovered"]
        verdict = VERDICTS[verdict_of(r, band)]
        lines.append(f"| {r['name']} | {r['loss']:.2f} | {r['margin']:.3f} | {1e3 * r['step']:g} | "
                     f"{1e3 * r['motor_tau']:.0f} | {100 * min(r['controller_drop'], 9.99):.0f} | {cell(rel)} | "
                     f"{cell(rec)} | {verdict} |")
    return "\n".join(lines)


def main(argv=None) -> int:
    from quadftc_sim.catalog import Catalog
    from quadftc_sim.native import load_trace, run_batch

    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("results", type=Path, nargs="?", help="a campaign's results.csv (its campaign.json beside it)")
    ap.add_argument("--seed", type=int, default=1, help="the campaign's seed, if campaign.json is missing")
    ap.add_argument("--horizon", type=float, default=2.0, help="seconds after the fault")
    ap.add_argument("--min-loss", type=float, default=0.85, help="only losses from this on (the transition)")
    ap.add_argument("--only", nargs="*", help="case names")
    ap.add_argument("--substep", type=float, default=SUBSTEP,
                    help="the model's sub-step at most (s; the plant's by default, 2e-3 halves the work)")
    ap.add_argument("--json", type=Path, help="the rows, kept and resumed (default: transition.json beside results)")
    ap.add_argument("--save", type=Path, help="write each case's flights (controller and optima) to DIR/<case>.npz")
    ap.add_argument("--relaxed-only", action="store_true",
                    help="solve the relaxed problem only: shows what cannot be flown, in half the time")
    ap.add_argument("--turbulence", nargs="*", choices=["none", "light", "moderate", "severe"],
                    help="a wind campaign: only these turbulence levels")
    ap.add_argument("--feasible-only", action="store_true",
                    help="a wind campaign: only the cruises the two rotors left can hold (its column feasible)")
    ap.add_argument("--tilted-spin", action="store_true",
                    help="print the spinning hover's pair thrust against the opposite rotor's share, and stop")
    a = ap.parse_args(argv)
    if a.tilted_spin:
        v, mass = vehicle(), None
        base = tilted_spin(v, 0.0, mass)["pair_thrust"]
        print("| opposite rotor / pair | pair's thrust (N) | margin gained | spin (rad/s) | spin axis tilt (deg) |")
        print("|---|---|---|---|---|")
        for rho in (0.0, 0.05, 0.1, 0.15, 0.2, 0.3):
            e = tilted_spin(v, rho, mass)
            print(f"| {rho:.2f} | {e['pair_thrust']:.3f} | {100 * (base / e['pair_thrust'] - 1):+.1f} % | "
                  f"{e['spin_rate']:.2f} | {e['axis_tilt']:.1f} |")
        return 0
    # The rows are kept beside the campaign, each with its settings. Every lost run is flown
    # again natively: a row is used only for the same flight (the same controller drop: a
    # campaign run again with another controller gets its changed runs solved again), and a
    # case already solved with the same settings is not solved again.
    out = a.json or a.results.parent / "transition.json"
    settings = {"horizon": a.horizon, "substep": a.substep}
    kept = {r["name"]: r for r in (json.loads(out.read_text()) if out.exists() else [])
            if all(r.get(k) == x for k, x in settings.items())
            and (a.relaxed_only or r["recovered"]["status"] != "not solved")}
    def select(r):
        return ((not a.turbulence or r.get("turbulence") in a.turbulence)
                and (not a.feasible_only or r.get("feasible") == "1"))

    if (a.turbulence or a.feasible_only) and campaign_meta(a.results).get("kind") != "wind":
        ap.error("--turbulence and --feasible-only select a wind campaign's classes")
    lost = [e for e in lost_entries(a.results, a.seed, select) if e["faults"][0]["loss"] >= a.min_loss]
    v, cat = vehicle(), Catalog.load()
    band = float(cat.resolve(lost[0]).windows["lost_band"]) if lost else 0.5
    rows = []
    with tempfile.TemporaryDirectory() as d:
        if lost:
            run_batch(lost, trace_dir=Path(d))
        for e in lost:
            P = problem(cat.resolve(e), load_trace(Path(d) / f"{e['name']}.npy"), v, a.horizon, a.substep)
            # (a cruise's altitude at the fault against its reference's: the band is about the latter)
            ref = e.get("reference")
            offset = {"ref_offset": float(P.x0[2] - ref["z"])} if isinstance(ref, dict) and ref.get("type") == "line" else {}
            old = kept.get(e["name"])
            if old is not None and abs(old["controller_drop"] - float(np.max(P.z_trace[0] - P.z_trace))) < 1e-9:
                rows.append(old | offset)
                continue
            if a.only and e["name"] not in a.only:
                continue
            if a.save:
                a.save.mkdir(parents=True, exist_ok=True)
            r = study(P, a.save, a.relaxed_only) | settings | offset
            print(json.dumps(r), file=sys.stderr, flush=True)
            rows.append(r)
            # (after each case, with the rows not yet reached: a study resumes)
            later = [x for n, x in kept.items() if n not in {y["name"] for y in rows}]
            out.write_text(json.dumps(rows + later, indent=1))
    # (the rows of the lost runs a class selection left out are kept)
    names = {e["name"] for e in lost}
    others = ({e["name"] for e in lost_entries(a.results, a.seed) if e["faults"][0]["loss"] >= a.min_loss} - names
              if a.turbulence or a.feasible_only else set())
    rows += [x for n, x in kept.items() if n in others]
    out.write_text(json.dumps(rows, indent=1))
    command = " ".join([".venv/bin/python studies/transition.py", *(argv if argv is not None else sys.argv[1:])])
    text = flyable_markdown(a.results, rows, band, command)
    (a.results.parent / "flyable.md").write_text(text)
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
