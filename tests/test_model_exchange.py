"""The plant as a Model Exchange FMU (FMI 2.0 and 3.0), integrated by real importers.

- fmpy's validate_fmu finds no problem in the plant's FMI 2.0 and 3.0 FMUs, which declare
  ModelExchange beside CoSimulation;
- fmpy.simulate_fmu integrates the ME plant with CVode and with Euler (FMI 2.0 and 3.0): the
  scheduled fault and the noise samples act at their time events; a hover
  at hover thrust holds z within 1 mm for 5 s, and a free fall from 1 m ends in a crash (the
  touchdown state event);
- a closed loop of the Co-Simulation controller and the ME plant integrated by fmpy's CVode
  between the 1 ms communication points (an event at every point, where the inputs jump) flies
  Scenario 1 in the physical setting within 1e-4 m of the Co-Simulation plant's RK4;
- the reference simulator fmusim (on PATH or named by QUADFTC_FMUSIM; skipped where absent)
  integrates the ME plants with CVode and Euler (the hover holds z within 1 mm for 5 s), and the
  plant answers every call fmusim makes with OK. fmusim 0.8.0 refuses every FMI 3.0 Model
  Exchange FMU right after fmi3InstantiateModelExchange returned an instance (docs/model_exchange.md,
  "fmusim and FMI 3.0"): that run is an expected failure, recognised by exactly that signature.
"""

from __future__ import annotations

import csv
import ctypes
import math
import os
import re
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi2 import FMU2Model
from fmpy.validation import validate_fmu

from quadftc_sim.catalog import Catalog
from quadftc_sim.harness import FMU_DIR, Slave, fmu_path

HOVER = 0.65 * 9.81 / 4  # the default vehicle's hover thrust per rotor [N]
CMDS = [f"F_cmd_{i}" for i in range(1, 5)]


def plant_path(version: int) -> Path:
    p = FMU_DIR / ("fmi3" if version == 3 else "") / "quadplant.fmu"
    if not p.exists():
        pytest.skip(f"{p} does not exist: run `cargo xtask fmu` first")
    return p


@pytest.mark.parametrize("version", [2, 3])
def test_the_plant_declares_both_interfaces_and_validates(version):
    path = plant_path(version)
    assert validate_fmu(str(path)) == []
    md = read_model_description(str(path))
    assert md.modelExchange is not None and md.coSimulation is not None
    assert len(md.derivatives) == 18
    states = [d.variable.derivative.name for d in md.derivatives]
    assert states[:3] == ["state_x", "state_y", "state_z"] and states[-1] == "state_gust_s"
    assert md.numberOfEventIndicators == 2


def _simulate(path, solver, start, stop=5.0, output=("z", "crashed", "on_ground")):
    return simulate_fmu(str(path), fmi_type="ModelExchange", solver=solver, step_size=1e-3 if solver == "Euler" else None,
                        output_interval=1e-2, stop_time=stop, start_values=start, output=list(output),
                        relative_tolerance=1e-8)


@pytest.mark.parametrize("version", [2, 3])
@pytest.mark.parametrize("solver", ["CVode", "Euler"])
def test_hover_holds_its_altitude(version, solver):
    start = {"z0": 1.0, **{c: HOVER for c in CMDS}}
    r = _simulate(plant_path(version), solver, start)
    assert r["time"][-1] == pytest.approx(5.0)
    assert np.abs(r["z"] - 1.0).max() < 1e-3, np.abs(r["z"] - 1.0).max()
    assert not r["crashed"].any()


@pytest.mark.parametrize("version", [2, 3])
@pytest.mark.parametrize("solver", ["CVode", "Euler"])
def test_a_free_fall_ends_in_a_crash_at_the_touchdown_event(version, solver):
    r = _simulate(plant_path(version), solver, {"z0": 1.0}, stop=1.0)
    t_hit = math.sqrt(2.0 / 9.81)  # the drag K6 changes it by far less than the output interval
    before, after = r["time"] < t_hit - 0.02, r["time"] > t_hit + 0.02
    assert not r["crashed"][before].any() and r["crashed"][after].all()
    assert (r["z"][after] == 0.0).all() and r["on_ground"][after].all()
    z_free = 1.0 - 0.5 * 9.81 * r["time"][before] ** 2
    # fmpy's Euler records each output interval one interval late.
    assert np.abs(r["z"][before] - z_free).max() < (2e-3 if solver == "CVode" else 3e-2)


class NoInput:
    """fmpy's solvers apply the inputs through this: the loop sets them itself."""

    def apply(self, t):
        pass


class MePlant:
    """An FMI 2.0 Model Exchange instance of the plant, with the event iteration."""

    def __init__(self, path: Path):
        self.md = read_model_description(str(path))
        self.dir = extract(str(path))
        self.vars = {v.name: v for v in self.md.modelVariables}
        self.log = []
        self.fmu = FMU2Model(guid=self.md.guid, unzipDirectory=self.dir,
                             modelIdentifier=self.md.modelExchange.modelIdentifier, instanceName="plant")
        self.fmu.instantiate(loggingOn=False)
        self.nx, self.nz = len(self.md.derivatives), self.md.numberOfEventIndicators
        self.next_event = math.inf

    def set(self, name, value):
        v = self.vars[name]
        if v.type == "Real":
            self.fmu.setReal([v.valueReference], [float(value)])
        elif v.type in ("Integer", "Enumeration"):
            self.fmu.setInteger([v.valueReference], [int(value)])
        else:
            self.fmu.setBoolean([v.valueReference], [bool(value)])

    def event_update(self) -> bool:
        """Event Mode's iteration; True if the continuous states changed."""
        changed = False
        while True:
            need, terminate, _, values_changed, defined, t_next = self.fmu.newDiscreteStates()
            changed |= bool(values_changed)
            assert not terminate
            if not need:
                break
        self.next_event = t_next if defined else math.inf
        return changed

    def event(self):
        self.fmu.enterEventMode()
        self.event_update()
        self.fmu.enterContinuousTimeMode()

    def free(self):
        self.fmu.freeInstance()
        shutil.rmtree(self.dir, ignore_errors=True)


def _set_stop_time(solver, t):
    from fmpy.sundials.libraries import sundials_cvode
    f = sundials_cvode.CVodeSetStopTime
    f.argtypes, f.restype = [ctypes.c_void_p, ctypes.c_double], ctypes.c_int
    assert f(solver.cvode_mem, t) == 0


def me_closed_loop(spec, rtol=1e-10):
    """The CS controller and the ME plant at the spec's communication points: at each point the
    scripted inputs, the exchange in dependency order (as harness.CoSim), an event of the plant
    (its inputs jumped), the controller's step, then fmpy's CVode from the point to the next,
    stopping at the plant's time events and handling its state events."""
    from fmpy.sundials import CVodeSolver
    ctrl = Slave(fmu_path("quadftc"), "quadftc")
    plant = MePlant(fmu_path("quadplant"))
    try:
        side = {"ctrl": ctrl, "plant": plant}
        for (s, name), value in spec.params().items():
            side[s].set(name, value)
        start, stop, h = 0.0, spec.stop, spec.step
        ctrl.call("setupExperiment", startTime=start, stopTime=stop)
        ctrl.call("enterInitializationMode")
        plant.fmu.setupExperiment(startTime=start, stopTime=stop)
        plant.fmu.enterInitializationMode()
        for s, name, value in spec.script(start):
            side[s].set(name, value)
        plant.fmu.exitInitializationMode()
        p2c = [n for n in ctrl.vars if ctrl.vars[n].causality == "input" and n in plant.vars
               and plant.vars[n].causality == "output"]
        c2p = [n for n in plant.vars if plant.vars[n].causality == "input" and n in ctrl.vars
               and ctrl.vars[n].causality == "output"]
        p_out, c_in = [plant.vars[n].valueReference for n in p2c], [ctrl.vars[n].valueReference for n in p2c]
        c_out, p_in = [ctrl.vars[n].valueReference for n in c2p], [plant.vars[n].valueReference for n in c2p]
        ctrl.call("setReal", c_in, plant.fmu.getReal(p_out))
        ctrl.call("exitInitializationMode")
        plant.event_update()
        plant.fmu.enterContinuousTimeMode()
        f = plant.fmu
        solver = CVodeSolver(nx=plant.nx, nz=plant.nz, get_x=f.getContinuousStates, set_x=f.setContinuousStates,
                             get_dx=f.getDerivatives, get_z=f.getEventIndicators,
                             get_nominals=f.getNominalsOfContinuousStates, set_time=f.setTime, input=NoInput(),
                             startTime=start, maxStep=h, relativeTolerance=rtol, maxNumSteps=100000)
        pos = [plant.vars[n].valueReference for n in ("x", "y", "z")]
        n = int(math.ceil((stop - start) / h - 1e-9))
        out = np.empty((n + 1, 3))
        for k in range(n + 1):
            t = min(start + k * h, stop)
            for s, name, value in spec.script(t):
                side[s].set(name, value)
            ctrl.call("setReal", c_in, f.getReal(p_out))
            f.setReal(p_in, ctrl.call("getReal", c_out))
            out[k] = f.getReal(pos)
            if k == n:
                break
            plant.event()
            solver.reset(t)
            t1 = min(start + (k + 1) * h, stop)
            ctrl.call("doStep", t, t1 - t)
            tc = t
            while tc < t1 - 1e-12:
                # A time event within a tolerance of the point is the point's.
                te = plant.next_event if plant.next_event < t1 - 1e-9 else t1
                _set_stop_time(solver, te)
                root, _, tret = solver.step(tc, te)
                f.setTime(tret)
                enter, terminate = f.completedIntegratorStep()
                assert not terminate
                tc = tret
                if root or enter or (tc >= plant.next_event - 1e-9):
                    plant.event()
                    solver.reset(tc)
            f.setTime(t1)
        return out
    finally:
        ctrl.free()
        plant.free()


def test_cvode_closed_loop_flies_scenario_1_as_the_rk4_plant():
    spec = Catalog.load().spec("scenario1_physical_mode2")
    reference = spec.run(record=["x", "y", "z"])
    rk4 = np.column_stack([reference["x"], reference["y"], reference["z"]])
    me = me_closed_loop(spec)
    err = np.abs(me - rk4).max(axis=0)
    print(f"max abs(ME - RK4) in x, y, z: {err}")
    assert (rk4[:, 2].max() > 0.9), "it took off"
    assert err.max() < 1e-4, f"max |ME - RK4| in x, y, z: {err}"


def _fmusim() -> str | None:
    return os.environ.get("QUADFTC_FMUSIM") or shutil.which("fmusim")


def _fmusim_refused_the_instance(log: str, stderr: str) -> bool:
    """fmusim 0.8.0's failure on any FMI 3.0 Model Exchange FMU: one call logged,
    fmi3InstantiateModelExchange returning a non-NULL instance, then "FMI call failed" without
    another call into the FMU (the same with a one-state FMU that does nothing else)."""
    calls = [line for line in log.splitlines() if line.startswith("[FMI] ")]
    instance = r"\[FMI\] fmi3InstantiateModelExchange\(.*\) -> 0x0*[1-9a-f][0-9a-f]*$"
    return len(calls) == 1 and re.match(instance, calls[0]) is not None and stderr.strip() == "error: FMI call failed"


@pytest.mark.parametrize("version", [2, 3])
@pytest.mark.parametrize("solver", ["cvode", "euler"])
def test_fmusim_integrates_the_me_plant(version, solver, tmp_path):
    exe = _fmusim()
    if exe is None:
        pytest.skip("fmusim is not on PATH (set QUADFTC_FMUSIM to use one)")
    out, log = tmp_path / "out.csv", tmp_path / "calls.log"
    starts = ["z0=1"] + [f"{c}={HOVER!r}" for c in CMDS]
    args = [exe, "simulate", "--interface-type", "me", "--solver", solver, "--stop-time", "5",
            "--output-interval", "0.01", "--output-file", str(out), "--log-fmi-calls", "--log-file", str(log)]
    for s in starts:
        args += ["--start-value", s]
    r = subprocess.run(args + [str(plant_path(version))], capture_output=True, text=True, timeout=300)
    calls = log.read_text() if log.exists() else ""
    if r.returncode != 0 and version == 3 and _fmusim_refused_the_instance(calls, r.stderr):
        version_line = subprocess.run([exe, "--version"], capture_output=True, text=True).stdout.strip()
        pytest.xfail(f"{version_line} refuses the instance fmi3InstantiateModelExchange returned "
                     "(docs/model_exchange.md, fmusim and FMI 3.0)")
    assert r.returncode == 0, r.stdout + r.stderr + calls[-2000:]
    with open(out) as fh:
        rows = list(csv.DictReader(fh))
    z = np.array([float(row["z"]) for row in rows])
    t = np.array([float(row["time"]) for row in rows])
    assert t[-1] == pytest.approx(5.0) and np.abs(z - 1.0).max() < 1e-3
    # Every call the plant answered: OK (the instance's address aside, and fmi*FreeInstance, void).
    statuses = re.findall(r"-> (fmi[23][A-Za-z]+)$", calls, re.M)
    assert len(statuses) > 1000 and set(statuses) == {f"fmi{version}OK"}, set(statuses)


class LoggedMePlant(MePlant):
    """MePlant with the FMU's log lines kept (errors are always passed on)."""

    def __init__(self, path: Path, **starts):
        from fmpy.fmi2 import (fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE, fmi2CallbackFunctions,
                               fmi2CallbackLoggerTYPE, fmi2StepFinishedTYPE)
        from fmpy.logging import addLoggerProxy
        self.md = read_model_description(str(path))
        self.dir = extract(str(path))
        self.vars = {v.name: v for v in self.md.modelVariables}
        self.log = []
        cb = fmi2CallbackFunctions()
        cb.logger = fmi2CallbackLoggerTYPE(lambda env, name, status, cat, msg: self.log.append(msg.decode()))
        libc = ctypes.CDLL(None)
        libc.calloc.restype, libc.calloc.argtypes = ctypes.c_void_p, [ctypes.c_size_t, ctypes.c_size_t]
        libc.free.argtypes = [ctypes.c_void_p]
        cb.allocateMemory = fmi2CallbackAllocateMemoryTYPE(lambda n, s: libc.calloc(n, s))
        cb.freeMemory = fmi2CallbackFreeMemoryTYPE(lambda p: libc.free(p))
        cb.stepFinished = fmi2StepFinishedTYPE()
        cb.componentEnvironment = None
        addLoggerProxy(ctypes.byref(cb))
        self._cb = cb
        self.fmu = FMU2Model(guid=self.md.guid, unzipDirectory=self.dir,
                             modelIdentifier=self.md.modelExchange.modelIdentifier, instanceName="plant")
        self.fmu.instantiate(callbacks=cb, loggingOn=False)
        self.nx, self.nz = len(self.md.derivatives), self.md.numberOfEventIndicators
        self.next_event = math.inf
        for name, value in starts.items():
            self.set(name, value)
        self.fmu.setupExperiment(startTime=0.0)
        self.fmu.enterInitializationMode()
        self.fmu.exitInitializationMode()

    def fails(self, call) -> str:
        """The log line of a call that must fail."""
        n = len(self.log)
        with pytest.raises(Exception):
            call()
        assert len(self.log) > n, "an error has a log line"
        return self.log[-1]


def test_model_exchange_errors_name_the_function_the_variable_and_the_value():
    p = LoggedMePlant(plant_path(2), z0=1.0)
    try:
        x = (ctypes.c_double * p.nx)()
        p.fmu.getContinuousStates(x, p.nx)
        assert x[2] == 1.0 and x[6] == 1.0  # z0, and the unit quaternion
        # Event Mode after initialization: the solver's calls belong to Continuous-Time Mode.
        line = p.fails(lambda: p.fmu.setContinuousStates(x, p.nx))
        assert line == "fmi2SetContinuousStates: illegal call in state eventMode"
        p.fmu.reset()
        p.fmu.setupExperiment(startTime=0.0)
        p.fmu.enterInitializationMode()
        p.fmu.exitInitializationMode()
        p.event_update()
        p.fmu.enterContinuousTimeMode()
        line = p.fails(lambda: p.fmu.getDerivatives((ctypes.c_double * 3)(), 3))
        assert line == "fmi2GetDerivatives: nx = 3, but quadplant has 18"
        p.fmu.reset()
        p.fmu.setupExperiment(startTime=0.0)
        p.fmu.enterInitializationMode()
        p.fmu.exitInitializationMode()
        p.event_update()
        p.fmu.enterContinuousTimeMode()
        x[2] = float("nan")
        line = p.fails(lambda: p.fmu.setContinuousStates(x, p.nx))
        vr = p.vars["state_z"].valueReference
        assert line == f"fmi2SetContinuousStates: x[2] (state state_z, value reference {vr}) = NaN is not finite; " \
                       "nothing was set"
        p.fmu.reset()
        line = p.fails(lambda: p.fmu.setTime(1.0))
        assert line == "fmi2SetTime: illegal call in state instantiated"
    finally:
        p.free()


def test_the_co_simulation_only_settings_are_refused_in_model_exchange():
    for starts, why in [({"model": 1}, "model = 1"), ({"turbulence_w20": 7.72}, "turbulence_w20 > 0")]:
        p = LoggedMePlant(plant_path(2), z0=1.0, **starts)
        try:
            line = p.fails(lambda: p.fmu.newDiscreteStates())
            assert line.startswith("fmi2NewDiscreteStates: ") and why in line, line
        finally:
            p.free()


@pytest.mark.parametrize("version", [2, 3])
def test_the_fault_and_the_noise_samples_are_time_events(version):
    start = {"z0": 1.0, "fault_rotor": 2, "fault_time": 0.5, "noise_pos": 1e-3, **{c: HOVER for c in CMDS}}
    r = _simulate(plant_path(version), "CVode", start, stop=1.0, output=("F_2", "x", "state_x"))
    before, after = r["time"] < 0.5 - 1e-9, r["time"] >= 0.5 + 1e-9
    assert (r["F_2"][before] == HOVER).all() and (r["F_2"][after] == 0.0).all()
    noise = r["x"] - r["state_x"]  # the held sample of the position noise
    assert 3e-4 < noise[before].std() < 3e-3 and len(set(noise)) > 50
