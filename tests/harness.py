"""A small co-simulation harness on fmpy's FMU2Slave (the code a user copies).

- load(path) validates the FMU (fmpy.validation.validate_fmu) and instantiates it with a logger
  that keeps the FMU's log lines; an FMU error raises FMUError carrying those lines.
- CoSim connects every plant output to the controller input of the same name and back, steps
  both at a fixed communication step, applies scripted inputs, and records every output into
  numpy arrays (and CSV on request).

Stepping order (identical to the native Rust driver, quadsim): at each communication point t,
(1) the scripted inputs for t are set, (2) each FMU's connected inputs are set from the other's
outputs at t, (3) the controller then the plant step from t to t + h.
"""

from __future__ import annotations

import ctypes
import math
import os
import shutil
import tempfile
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import (
    FMU2Slave,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
    fmi2StepFinishedTYPE,
)
from fmpy.fmi1 import FMICallException
from fmpy.validation import validate_fmu

ROOT = Path(__file__).resolve().parent.parent
FMU_DIR = Path(os.environ.get("QUADFTC_FMU_DIR", ROOT / "target" / "fmu"))

_calloc = ctypes.CDLL(None).calloc
_calloc.restype = ctypes.c_void_p
_calloc.argtypes = [ctypes.c_size_t, ctypes.c_size_t]
_free = ctypes.CDLL(None).free
_free.argtypes = [ctypes.c_void_p]


class FMUError(Exception):
    """An FMU call failed; the message carries the FMU's log lines."""


def fmu_path(name: str) -> Path:
    p = FMU_DIR / f"{name}.fmu"
    if not p.exists():
        raise FileNotFoundError(f"{p} does not exist: run `cargo xtask fmu` first")
    return p


class Slave:
    """One instance of an FMU, addressed by variable name."""

    def __init__(self, path: Path, instance_name: str | None = None, validate: bool = True, guid: str | None = None,
                 logging_on: bool = True, unzip_dir: str | None = None):
        if validate:
            problems = validate_fmu(str(path))
            if problems:
                raise FMUError(f"{path} is not a valid FMU: {problems}")
        self.md = read_model_description(str(path))
        self.unzip_dir = unzip_dir or extract(str(path))
        self._own_dir = unzip_dir is None
        self.vars = {v.name: v for v in self.md.modelVariables}
        self.log: list[tuple[int, str, str]] = []

        def logger(env, name, status, category, message):
            self.log.append((status, category.decode(), message.decode(errors="replace")))

        cb = fmi2CallbackFunctions()
        cb.logger = fmi2CallbackLoggerTYPE(logger)
        cb.allocateMemory = fmi2CallbackAllocateMemoryTYPE(lambda n, s: _calloc(n, s))
        cb.freeMemory = fmi2CallbackFreeMemoryTYPE(lambda p: _free(p))
        cb.stepFinished = fmi2StepFinishedTYPE()
        cb.componentEnvironment = None
        from fmpy.logging import addLoggerProxy  # formats the varargs of the variadic logger
        addLoggerProxy(ctypes.byref(cb))
        self._callbacks = cb
        self.fmu = FMU2Slave(guid=guid or self.md.guid, unzipDirectory=self.unzip_dir,
                             modelIdentifier=self.md.coSimulation.modelIdentifier,
                             instanceName=instance_name or self.md.modelName)
        self.call("instantiate", callbacks=cb, loggingOn=logging_on)

    def log_text(self) -> str:
        return "\n".join(f"  [{c}] {m}" for _, c, m in self.log[-20:])

    def call(self, fn: str, *args, **kwargs):
        try:
            return getattr(self.fmu, fn)(*args, **kwargs)
        except (FMICallException, Exception) as e:
            raise FMUError(f"{self.md.modelName}.{fn} failed: {e}\nFMU log:\n{self.log_text()}") from e

    def set(self, name: str, value) -> None:
        v = self.vars[name]
        if v.type == "Real":
            self.call("setReal", [v.valueReference], [float(value)])
        elif v.type == "Integer":
            self.call("setInteger", [v.valueReference], [int(value)])
        elif v.type == "Boolean":
            self.call("setBoolean", [v.valueReference], [bool(value)])
        else:
            self.call("setString", [v.valueReference], [str(value)])

    def get(self, name: str):
        v = self.vars[name]
        getter = {"Real": "getReal", "Integer": "getInteger", "Boolean": "getBoolean", "String": "getString"}[v.type]
        value = self.call(getter, [v.valueReference])[0]
        if v.type == "Boolean":
            return bool(value)
        return value.decode() if isinstance(value, bytes) else value

    def outputs(self) -> list[str]:
        return [v.name for v in self.md.modelVariables if v.causality == "output"]

    def free(self) -> None:
        try:
            self.fmu.freeInstance()
        finally:
            if self._own_dir:
                shutil.rmtree(self.unzip_dir, ignore_errors=True)


@dataclass
class Trace:
    time: np.ndarray
    cols: dict[str, np.ndarray] = field(default_factory=dict)

    def __getitem__(self, name: str) -> np.ndarray:
        return self.time if name == "time" else self.cols[name]

    def write_csv(self, path: Path) -> None:
        names = list(self.cols)
        data = np.column_stack([self.time] + [self.cols[n] for n in names])
        np.savetxt(path, data, delimiter=",", header="time," + ",".join(names), comments="", fmt="%.17g")


class CoSim:
    """The controller and the plant, connected by name."""

    def __init__(self, ctrl: Slave, plant: Slave, record: list[str] | None = None):
        """record: the output names to record (default: every output of both FMUs)."""
        self.ctrl, self.plant = ctrl, plant
        self.p2c = [n for n in plant.outputs() if n in ctrl.vars and ctrl.vars[n].causality == "input"]
        self.c2p = [n for n in ctrl.outputs() if n in plant.vars and plant.vars[n].causality == "input"]
        self._vr = {}
        for side, names in (("p", self.p2c), ("c", self.c2p)):
            src, dst = (plant, ctrl) if side == "p" else (ctrl, plant)
            self._vr[side] = ([src.vars[n].valueReference for n in names], [dst.vars[n].valueReference for n in names])
        self.rec = [(ctrl, n) for n in ctrl.outputs()] + [(plant, n) for n in plant.outputs()]
        if record is not None:
            unknown = set(record) - {n for _, n in self.rec}
            if unknown:
                raise KeyError(f"not outputs of either FMU: {sorted(unknown)}")
            self.rec = [(s, n) for s, n in self.rec if n in record]
        # Recording: one getter call per FMU and base type.
        self._rec_calls = []
        for slave in (ctrl, plant):
            for typ, getter in (("Real", "getReal"), ("Integer", "getInteger"), ("Boolean", "getBoolean")):
                names = [n for s2, n in self.rec if s2 is slave and slave.vars[n].type == typ]
                if names:
                    self._rec_calls.append((slave, getter, [slave.vars[n].valueReference for n in names], names))
        self._rec_order = [n for _, _, _, names in self._rec_calls for n in names]

    def _exchange(self) -> None:
        for (src, dst, side) in ((self.plant, self.ctrl, "p"), (self.ctrl, self.plant, "c")):
            s_vr, d_vr = self._vr[side]
            dst.call("setReal", d_vr, src.call("getReal", s_vr))

    def run(self, stop: float, h: float = 1e-3, params: dict | None = None, script=None, start: float = 0.0) -> Trace:
        """params: {("ctrl"|"plant", name): value} set before initialization; script(t) returns
        a list of ("ctrl"|"plant", name, value) applied at each communication point."""
        side = {"ctrl": self.ctrl, "plant": self.plant}
        for (s, name), value in (params or {}).items():
            side[s].set(name, value)
        for s in (self.plant, self.ctrl):
            s.call("setupExperiment", startTime=start, stopTime=stop)
            s.call("enterInitializationMode")
        script = script or (lambda t: [])
        for s, name, value in script(start):
            side[s].set(name, value)
        self.plant.call("exitInitializationMode")
        s_vr, d_vr = self._vr["p"]
        self.ctrl.call("setReal", d_vr, self.plant.call("getReal", s_vr))
        self.ctrl.call("exitInitializationMode")
        n = int(math.ceil((stop - start) / h - 1e-9))
        time = np.empty(n + 1)
        data = np.empty((n + 1, len(self._rec_order)))
        for k in range(n + 1):
            t = min(start + k * h, stop)
            time[k] = t
            row = []
            for slave, getter, vrs, _ in self._rec_calls:
                row.extend(slave.call(getter, vrs))
            data[k] = row
            if k == n:
                break
            step = min(start + (k + 1) * h, stop) - t
            for s, name, value in script(t):
                side[s].set(name, value)
            self._exchange()
            self.ctrl.call("doStep", t, step)
            self.plant.call("doStep", t, step)
        return Trace(time, {name: data[:, i] for i, name in enumerate(self._rec_order)})


# --- the reference experiments of DESIGN.md (the same as driver/src/experiments.rs)

B = 3.13e-5
CIRCLE_R, CIRCLE_W, CIRCLE_T0 = 0.5, 2 * math.pi / 20.0, 8.0
NOISE = {"noise_angle": 2e-4, "noise_rate": 2e-3, "noise_pos": 1e-3, "noise_vel": 2e-3}


def references(kind: str, t: float) -> list[float]:
    """(x, y, z, x', y', z', x'', y'', z'') at t: smoothstep take-off to 1 m over 4 s; for
    scenario2 the circle from 8 s with tau = t - 8 (no jump at 8 s)."""
    s = min(max(t / 4.0, 0.0), 1.0)
    if t < 4.0:
        z, dz, ddz = 3 * s * s - 2 * s ** 3, (6 * s - 6 * s * s) / 4.0, (6 - 12 * s) / 16.0
    else:
        z, dz, ddz = 1.0, 0.0, 0.0
    r = [0.0, 0.0, z, 0.0, 0.0, dz, 0.0, 0.0, ddz]
    if kind == "scenario2" and t >= CIRCLE_T0:
        tau = t - CIRCLE_T0
        sn, cs = math.sin(CIRCLE_W * tau), math.cos(CIRCLE_W * tau)
        rr, w = CIRCLE_R, CIRCLE_W
        r[0], r[1] = rr * sn, rr * (1 - cs)
        r[3], r[4] = rr * w * cs, rr * w * sn
        r[6], r[7] = -rr * w * w * sn, rr * w * w * cs
    return r


REF_NAMES = ["x_ref", "y_ref", "z_ref", "x_ref_dot", "y_ref_dot", "z_ref_dot", "x_ref_ddot", "y_ref_ddot", "z_ref_ddot"]


def section41_offsets(t: float) -> tuple[float, float]:
    return B * 150.0 ** 2, B * (170.0 * math.sin(2 * math.pi * t / 25.0)) ** 2


@dataclass
class Experiment:
    kind: str  # hover | fault_estimation | scenario1 | scenario2
    setting: str = "paper"  # paper | physical
    rotor: int = 2
    t_fault: float = 14.0
    loss: float = 1.0
    ftc_mode: int | None = None
    noise: bool = False
    stop: float | None = None
    step: float = 1e-3
    f_max: float = 3.985
    extra: dict = field(default_factory=dict)

    def params(self) -> dict:
        mode = self.ftc_mode if self.ftc_mode is not None else (1 if self.setting == "paper" else 2)
        p = {("ctrl", "ftc_mode"): mode}
        if self.setting == "paper":
            p.update({("plant", "model"): 1, ("plant", "thrust_limits"): False, ("ctrl", "thrust_limits"): False})
        else:
            p.update({("plant", "model"): 2, ("plant", "thrust_limits"): True, ("ctrl", "thrust_limits"): True,
                      ("plant", "F_max"): self.f_max, ("ctrl", "F_max"): self.f_max})
        if self.noise:
            p.update({("plant", k): v for k, v in NOISE.items()})
        p.update(self.extra)
        return p

    def script(self, t: float):
        out = [("ctrl", n, x) for n, x in zip(REF_NAMES, references(self.kind, t))]
        if self.kind == "fault_estimation" and t >= 14.0 - 1e-9:
            o1, o2 = section41_offsets(t)
            out += [("plant", "F_offset_1", o1), ("plant", "F_offset_2", o2)]
        elif self.kind in ("scenario1", "scenario2") and t >= self.t_fault - 1e-9:
            out.append(("plant", f"loss_{self.rotor}", self.loss))
        return out

    def run(self, ctrl_fmu: Path | None = None, plant_fmu: Path | None = None, record: list[str] | None = None,
            validate: bool = True) -> Trace:
        stop = self.stop or (40.0 if self.kind == "fault_estimation" else 44.0)
        ctrl = Slave(ctrl_fmu or fmu_path("quadftc"), "quadftc", validate=validate)
        plant = Slave(plant_fmu or fmu_path("quadplant"), "quadplant", validate=validate)
        try:
            return CoSim(ctrl, plant, record).run(stop, self.step, self.params(), self.script)
        finally:
            ctrl.free()
            plant.free()
