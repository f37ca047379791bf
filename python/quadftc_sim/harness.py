"""A small co-simulation harness on fmpy's FMU2Slave (examples/cosim_fmpy.py is the short version).

- load(path) validates the FMU (fmpy.validation.validate_fmu) and instantiates it with a logger
  that keeps the FMU's log lines; an FMU error raises FMUError carrying those lines.
- CoSim connects every plant output to the controller input of the same name and back, steps
  both at a fixed communication step, applies scripted inputs, and records every output into
  numpy arrays (and CSV on request).

Stepping order (identical to the native Rust driver, quadsim): at each communication point t,
(1) the scripted inputs for t are set, (2) each FMU's connected inputs are set from the other's
outputs at t (the controller's first: its outputs answer them), (3) the row of t is recorded (the
controller's columns are the command the plant holds over the step), (4) the controller then the
plant step from t to t + h.
"""

from __future__ import annotations

import ctypes
import math
import os
import shutil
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

# The repository (the package is installed editable from python/).
ROOT = Path(__file__).resolve().parents[2]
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
        elif v.type in ("Integer", "Enumeration"):  # FMI 2.0: an enumeration is an Integer
            self.call("setInteger", [v.valueReference], [int(value)])
        elif v.type == "Boolean":
            self.call("setBoolean", [v.valueReference], [bool(value)])
        else:
            self.call("setString", [v.valueReference], [str(value)])

    def get(self, name: str):
        v = self.vars[name]
        getter = {"Real": "getReal", "Integer": "getInteger", "Enumeration": "getInteger", "Boolean": "getBoolean",
                  "String": "getString"}[v.type]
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

    def __init__(self, ctrl: Slave, plant: Slave, record: list[str] | None = None, outputs_first: bool = False):
        """record: the output names to record (default: every output of both FMUs).
        outputs_first: exchange as a master that ignores the declared dependencies does (every
        output read, then every input set): the controller's command is then its last tick's."""
        self.ctrl, self.plant = ctrl, plant
        self.outputs_first = outputs_first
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
            for typs, getter in ((("Real",), "getReal"), (("Integer", "Enumeration"), "getInteger"),
                                 (("Boolean",), "getBoolean")):
                names = [n for s2, n in self.rec if s2 is slave and slave.vars[n].type in typs]
                if names:
                    self._rec_calls.append((slave, getter, [slave.vars[n].valueReference for n in names], names))
        self._rec_order = [n for _, _, _, names in self._rec_calls for n in names]

    def _exchange(self) -> None:
        # In dependency order: the controller's outputs depend directly on its inputs, so they
        # are read after those are set (the command answers the measurement of this point).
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
        def record(k: int, t: float) -> None:
            time[k] = t
            row = []
            for slave, getter, vrs, _ in self._rec_calls:
                row.extend(slave.call(getter, vrs))
            data[k] = row

        for k in range(n + 1):
            t = min(start + k * h, stop)
            # A row holds what the plant holds from its point: in dependency order the
            # controller's answer (recorded after the exchange); outputs first, what was read
            # (recorded before any input is set: a read after the set would be a read of the
            # answer, which the controller would take for the command the plant holds).
            read = [(dst, self._vr[sd][1], src.call("getReal", self._vr[sd][0]))
                    for src, dst, sd in ((self.plant, self.ctrl, "p"), (self.ctrl, self.plant, "c"))] \
                if self.outputs_first else None
            if read is not None:
                record(k, t)
            for s, name, value in script(t):
                side[s].set(name, value)
            if read is None:
                self._exchange()
                record(k, t)
            else:
                for dst, vr, x in read:
                    dst.call("setReal", vr, x)
            if k == n:
                break
            step = min(start + (k + 1) * h, stop) - t
            self.ctrl.call("doStep", t, step)
            self.plant.call("doStep", t, step)
        return Trace(time, {name: data[:, i] for i, name in enumerate(self._rec_order)})
