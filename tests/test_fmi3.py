"""The FMI 3.0 FMUs (target/fmu/fmi3/*.fmu) through fmpy's FMI 3.0 API (FMU3Slave).

- fmpy.validation.validate_fmu finds no problem in either FMU;
- the FMI 3.0 call sequence: illegal calls, NULL arguments, unknown value references, unsupported
  capabilities, fmi3Reset, FMU states (get/set, serialize, restore in another instance);
- the reference flights, flown once with the FMI 3.0 pair and once with the FMI 2.0 pair by the
  same loop (`fly`), are equal bit for bit.
"""

from __future__ import annotations

import ctypes
import hashlib
import math
import shutil
import subprocess
from ctypes import byref, c_size_t, c_void_p
from pathlib import Path

import pytest
from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Slave
from fmpy.fmi3 import (
    FMU3Slave,
    fmi3Boolean,
    fmi3Float64,
    fmi3FMUState,
    fmi3IntermediateUpdateCallback,
    fmi3LogMessageCallback,
    fmi3ValueReference,
)
from fmpy.validation import validate_fmu

from quadftc_sim.catalog import REF_NAMES, Catalog
from quadftc_sim.harness import FMU_DIR

# Scenario 2's reference as the catalogue defines it (take-off, the circle from 8 s).
CIRCLE = Catalog.load().spec("scenario2_physical_mode2")

FMI3_DIR = FMU_DIR / "fmi3"
OK, WARNING, ERROR = 0, 1, 3


def fmu3_path(name: str) -> Path:
    p = FMI3_DIR / f"{name}.fmu"
    if not p.exists():
        pytest.skip(f"{p} does not exist: run `cargo xtask fmu` first")
    return p


def fmu2_path(name: str) -> Path:
    p = FMU_DIR / f"{name}.fmu"
    if not p.exists():
        pytest.skip(f"{p} does not exist: run `cargo xtask fmu` first")
    return p


class Side:
    """One instance of an FMU of FMI version 2 or 3, with the few calls a flight needs made
    through the raw C functions on preallocated arrays (the loop's cost is then the FMUs')."""

    def __init__(self, path: Path, version: int, name: str):
        self.version = version
        self.md = read_model_description(path)
        self.dir = extract(path)
        self.vars = {v.name: v for v in self.md.modelVariables}
        self.log: list[str] = []
        cls = FMU2Slave if version == 2 else FMU3Slave
        self.fmu = cls(guid=self.md.guid, unzipDirectory=self.dir,
                       modelIdentifier=self.md.coSimulation.modelIdentifier, instanceName=name)
        if version == 3:
            self.fmu.instantiate(logMessage=lambda env, status, cat, msg: self.log.append(msg.decode()))
        else:
            self.fmu.instantiate()
        self.c = self.fmu.component
        f = self.fmu._functions
        if version == 2:
            self._get, self._set, self._step = f["fmi2GetReal"], f["fmi2SetReal"], f["fmi2DoStep"]
        else:
            self._get, self._set, self._step = f["fmi3GetFloat64"], f["fmi3SetFloat64"], f["fmi3DoStep"]
            self._flags = (fmi3Boolean(), fmi3Boolean(), fmi3Boolean(), fmi3Float64())
            self._flag_refs = tuple(byref(x) for x in self._flags)

    def vrs(self, names: list[str]):
        return (fmi3ValueReference * len(names))(*[self.vars[n].valueReference for n in names])

    def set(self, name: str, value) -> None:
        v = self.vars[name]
        if v.type in ("Real", "Float64"):
            (self.fmu.setReal if self.version == 2 else self.fmu.setFloat64)([v.valueReference], [float(value)])
        elif v.type in ("Integer", "Int32"):
            (self.fmu.setInteger if self.version == 2 else self.fmu.setInt32)([v.valueReference], [int(value)])
        elif v.type == "Enumeration":  # FMI 3.0 writes an enumeration as an Int64, FMI 2.0 as an Integer
            (self.fmu.setInteger if self.version == 2 else self.fmu.setInt64)([v.valueReference], [int(value)])
        else:
            self.fmu.setBoolean([v.valueReference], [bool(value)])

    def get_reals(self, vrs, out) -> None:
        n = len(vrs)
        st = self._get(self.c, vrs, n, out) if self.version == 2 else self._get(self.c, vrs, n, out, n)
        assert st == OK, f"get returned {st}: {self.log[-3:]}"

    def set_reals(self, vrs, vals) -> None:
        n = len(vrs)
        st = self._set(self.c, vrs, n, vals) if self.version == 2 else self._set(self.c, vrs, n, vals, n)
        assert st == OK, f"set returned {st}: {self.log[-3:]}"

    def init(self, stop: float) -> None:
        if self.version == 2:
            self.fmu.setupExperiment(startTime=0.0, stopTime=stop)
            self.fmu.enterInitializationMode()
        else:
            self.fmu.enterInitializationMode(startTime=0.0, stopTime=stop)

    def step(self, t: float, h: float) -> None:
        if self.version == 2:
            st = self._step(self.c, t, h, 1)
        else:
            st = self._step(self.c, t, h, True, *self._flag_refs)
            assert not any(x.value for x in self._flags[:3]), "no event, no termination, no early return"
            assert self._flags[3].value == t + h
        assert st == OK, f"doStep returned {st} at t = {t}: {self.log[-3:]}"

    def free(self) -> None:
        self.fmu.terminate()
        self.fmu.freeInstance()
        shutil.rmtree(self.dir, ignore_errors=True)


def fly(version: int, stop: float, params: dict, script=None, h: float = 1e-3):
    """The co-simulation loop of quadftc_sim.harness (plant exits initialization first; at each
    point: scripted inputs, exchange, controller step, plant step) with the FMI `version` pair.
    Returns the SHA-256 of every exchanged value of every step and the final plant outputs."""
    d = FMU_DIR if version == 2 else FMI3_DIR
    ctrl, plant = Side(d / "quadftc.fmu", version, "quadftc"), Side(d / "quadplant.fmu", version, "quadplant")
    try:
        side = {"ctrl": ctrl, "plant": plant}
        for (s, name), value in params.items():
            side[s].set(name, value)
        p2c = [v.name for v in plant.md.modelVariables
               if v.causality == "output" and ctrl.vars.get(v.name) is not None and ctrl.vars[v.name].causality == "input"]
        c2p = [v.name for v in ctrl.md.modelVariables
               if v.causality == "output" and plant.vars.get(v.name) is not None and plant.vars[v.name].causality == "input"]
        p_out, c_in, c_out, p_in = plant.vrs(p2c), ctrl.vrs(p2c), ctrl.vrs(c2p), plant.vrs(c2p)
        p_buf, c_buf = (ctypes.c_double * len(p2c))(), (ctypes.c_double * len(c2p))()
        ref_vrs, ref_buf = ctrl.vrs(REF_NAMES), (ctypes.c_double * len(REF_NAMES))()
        digest = hashlib.sha256()
        for s in (plant, ctrl):
            s.init(stop)
        for s, name, value in (script(0.0) if script else []):
            side[s].set(name, value)
        plant.fmu.exitInitializationMode()
        plant.get_reals(p_out, p_buf)
        ctrl.set_reals(c_in, p_buf)
        ctrl.fmu.exitInitializationMode()
        n = int(math.ceil(stop / h - 1e-9))
        for k in range(n):
            t = min(k * h, stop)
            step = min((k + 1) * h, stop) - t
            if script:
                # References as one call; faults through the plant's inputs.
                for s, name, value in script(t):
                    if name in REF_NAMES:
                        ref_buf[REF_NAMES.index(name)] = value
                    else:
                        side[s].set(name, value)
                ctrl.set_reals(ref_vrs, ref_buf)
            plant.get_reals(p_out, p_buf)
            ctrl.get_reals(c_out, c_buf)
            digest.update(bytes(p_buf))
            digest.update(bytes(c_buf))
            ctrl.set_reals(c_in, p_buf)
            plant.set_reals(p_in, c_buf)
            ctrl.step(t, step)
            plant.step(t, step)
        plant.get_reals(p_out, p_buf)
        return digest.hexdigest(), dict(zip(p2c, list(p_buf)))
    finally:
        ctrl.free()
        plant.free()


def circle_script(t_fault: float, rotor: int = 2):
    """Scenario 2 (the catalogue's circle): take-off, the circle from 8 s, loss_<rotor> = 1 from t_fault."""
    def script(t: float):
        out = [i for i in CIRCLE.script(t) if i[1] in REF_NAMES]
        if t >= t_fault - 1e-9:
            out.append(("plant", f"loss_{rotor}", 1.0))
        return out
    return script


PAPER = {("ctrl", "ftc_mode"): 1, ("ctrl", "thrust_limits"): False, ("plant", "thrust_limits"): False,
         ("plant", "model"): 1}
SCENARIO1 = {("plant", "z0"): 1.0, ("ctrl", "z_ref"): 1.0, ("plant", "fault_rotor"): 2,
             ("plant", "fault_time"): 14.0, ("plant", "fault_loss"): 1.0}

# (name, stop, params, script): the whole 44 s at 1 ms for each (the raw-call loop flies one in
# about a second; scenario 2 a little more for its per-step references).
FLIGHTS = [
    ("scenario1_physical", 44.0, SCENARIO1, None),
    ("scenario1_paper", 44.0, {**SCENARIO1, **PAPER}, None),
    ("scenario2_physical", 44.0, {}, circle_script(14.0)),
    ("scenario2_paper", 44.0, PAPER, circle_script(14.0)),
]


@pytest.mark.parametrize("name,stop,params,script", FLIGHTS, ids=[f[0] for f in FLIGHTS])
def test_fmi3_flight_equals_fmi2_bit_for_bit(name, stop, params, script):
    fmu2_path("quadftc"), fmu3_path("quadftc")
    d2, end2 = fly(2, stop, params, script)
    d3, end3 = fly(3, stop, params, script)
    assert d3 == d2, f"{name}: the FMI 3.0 flight differs from the FMI 2.0 one"
    assert end3 == end2
    assert all(math.isfinite(x) for x in end3.values())
    # A sanity check of the flight itself: after the total loss of rotor 2 the vehicle spins
    # about its thrust axis (yaw given up) and still holds 1 m.
    assert abs(end3["z"] - 1.0) < 0.1 and abs(end3["r"]) > 5.0, end3


# --- conformance of the FMI 3.0 interface --------------------------------------------------------


@pytest.mark.parametrize("name", ["quadftc", "quadplant", "fmi2testmodel"])
def test_validate_fmu_is_clean(name):
    problems = validate_fmu(str(fmu3_path(name)))
    assert problems == [], problems


@pytest.fixture
def testmodel():
    path = fmu3_path("fmi2testmodel")
    s = Side(path, 3, "t")
    yield s
    s.fmu.freeInstance()
    shutil.rmtree(s.dir, ignore_errors=True)


def status_of(call) -> int:
    try:
        call()
        return OK
    except FMICallException as e:
        return e.status


def test_a_step_that_logs_a_warning_returns_fmi3_warning():
    # quadftc with no input ever set: its first step warns of it (logged or not: logging is off
    # here) and returns fmi3Warning (FMI 3.0, section 2.2.3); the steps after it return fmi3OK
    s = Side(fmu3_path("quadftc"), 3, "c")
    try:
        s.init(1.0)
        s.fmu.exitInitializationMode()
        statuses = [s._step(s.c, k * 1e-3, 1e-3, True, *s._flag_refs) for k in range(3)]
        assert statuses == [WARNING, OK, OK], s.log
    finally:
        s.free()


def test_illegal_calls_are_errors_and_reset_recovers(testmodel):
    s, vr = testmodel, [testmodel.vars["y"].valueReference]
    assert status_of(lambda: s.fmu.getFloat64(vr)) == ERROR
    assert s.log[-1] == "fmi3GetFloat64: illegal call in state Instantiated"
    assert status_of(lambda: s.fmu.exitInitializationMode()) == ERROR, "in the error state"
    assert status_of(s.fmu.reset) == OK
    assert status_of(lambda: s.fmu.doStep(0.0, 0.1)) == ERROR
    assert s.log[-1] == "fmi3DoStep: illegal call in state Instantiated"
    s.fmu.reset()
    s.fmu.enterInitializationMode(startTime=0.0)
    assert status_of(s.fmu.terminate) == ERROR
    s.fmu.reset()
    s.fmu.enterInitializationMode(startTime=0.0)
    s.fmu.exitInitializationMode()
    s.fmu.setFloat64([s.vars["u"].valueReference], [2.0])
    assert s.fmu.doStep(0.0, 0.5) == (False, False, False, 0.5)
    assert s.fmu.getFloat64(vr) == [1.0]
    assert s.fmu.getFloat64([s.vars["time"].valueReference]) == [0.5]
    assert status_of(lambda: s.fmu.doStep(0.25, 0.5)) == ERROR, "currentCommunicationPoint is not 0.5"
    s.fmu.reset()
    assert status_of(lambda: s.fmu.setFloat64([10_000], [1.0])) == ERROR
    assert s.log[-1] == "fmi3SetFloat64: value reference 10000 is unknown"
    s.fmu.reset()
    assert status_of(lambda: s.fmu.setInt32([s.vars["u"].valueReference], [1])) == ERROR
    assert s.log[-1].endswith("is a Float64, not a Int32")
    s.fmu.reset()
    assert status_of(lambda: s.fmu.setFloat32([s.vars["u"].valueReference], [1.0])) == ERROR
    s.fmu.reset()
    assert status_of(lambda: s.fmu.setFloat64([s.vars["x0"].valueReference], [float("nan")])) == ERROR
    s.fmu.reset()


def test_null_arguments(testmodel):
    s = testmodel
    f = s.fmu._functions
    vr = (fmi3ValueReference * 1)(s.vars["u"].valueReference)
    vals = (ctypes.c_double * 1)()
    assert f["fmi3SetFloat64"](s.c, None, 1, vals, 1) == ERROR
    assert "valueReferences is NULL" in s.log[-1]
    s.fmu.reset()
    assert f["fmi3SetFloat64"](s.c, vr, 1, None, 1) == ERROR
    s.fmu.reset()
    assert f["fmi3SetFloat64"](None, vr, 1, vals, 1) == ERROR, "NULL instance"
    assert f["fmi3GetFMUState"](s.c, None) == ERROR
    s.fmu.reset()
    assert f["fmi3SetFMUState"](s.c, None) == ERROR
    s.fmu.reset()
    assert f["fmi3SetFMUState"](s.c, c_void_p(0x1234)) == ERROR, "a state not made by this instance"
    s.fmu.reset()
    assert f["fmi3FreeFMUState"](s.c, byref(fmi3FMUState())) == OK, "freeing NULL is a no-op"
    assert f["fmi3DeserializeFMUState"](s.c, None, 16, byref(fmi3FMUState())) == ERROR
    s.fmu.reset()
    size = c_size_t()
    assert f["fmi3SerializedFMUStateSize"](s.c, None, byref(size)) == ERROR
    s.fmu.reset()
    s.fmu.enterInitializationMode(startTime=0.0)
    s.fmu.exitInitializationMode()
    assert f["fmi3DoStep"](s.c, 0.0, 0.1, True, None, None, None, None) == ERROR
    f["fmi3FreeInstance"](None)  # ignored


def test_unsupported_capabilities_are_errors_with_a_reason(testmodel):
    s = testmodel
    s.fmu.enterInitializationMode(startTime=0.0)
    s.fmu.exitInitializationMode()
    assert status_of(lambda: s.fmu.enterEventMode()) == ERROR
    assert s.log[-1] == "fmi3EnterEventMode: not supported: hasEventMode = false: the FMU has no Event Mode"
    s.fmu.reset()
    f = s.fmu._functions
    assert f["fmi3EnterConfigurationMode"](s.c) == ERROR
    assert "structural parameters" in s.log[-1]
    s.fmu.reset()
    assert f["fmi3SetTime"](s.c, 0.0) == ERROR
    assert "Co-Simulation FMU only" in s.log[-1]


def test_instantiation_refuses_event_mode_and_a_foreign_token():
    path = fmu3_path("fmi2testmodel")
    md, d = read_model_description(path), extract(path)
    try:
        log = []
        fmu = FMU3Slave(guid=md.guid, unzipDirectory=d, modelIdentifier="fmi2testmodel", instanceName="t")
        with pytest.raises(Exception, match="Failed to instantiate"):
            fmu.instantiate(eventModeUsed=True, logMessage=lambda e, s, c, m: log.append(m.decode()))
        assert "hasEventMode = false" in log[-1]
        fmu = FMU3Slave(guid="{0}", unzipDirectory=d, modelIdentifier="fmi2testmodel", instanceName="t")
        with pytest.raises(Exception, match="Failed to instantiate"):
            fmu.instantiate(logMessage=lambda e, s, c, m: log.append(m.decode()))
        assert "instantiationToken is \"{0}\"" in log[-1]
        # requiredIntermediateVariables NULL with a length: NULL, with the reason.
        fmu = FMU3Slave(guid=md.guid, unzipDirectory=d, modelIdentifier="fmi2testmodel", instanceName="t")
        cb = fmi3LogMessageCallback(lambda e, s, c, m: log.append(m.decode()))
        inst = fmu._functions["fmi3InstantiateCoSimulation"](
            b"t", md.guid.encode(), b"", False, False, False, False, None, 1, None, cb, fmi3IntermediateUpdateCallback())
        assert not inst
        assert log[-1] == "fmi3InstantiateCoSimulation: requiredIntermediateVariables is NULL but nvr = 1"
    finally:
        shutil.rmtree(d, ignore_errors=True)


def test_fmu_states_round_trip_across_instances():
    """The plant after its fault (FMI 3.0): a state saved at 15 s, serialized, restored in a
    second instance, steps to the same bits as the first."""
    path = fmu3_path("quadplant")
    a, b = Side(path, 3, "a"), Side(path, 3, "b")
    try:
        for k, v in {"z0": 1.0, "fault_rotor": 2, "fault_time": 0.5, "fault_loss": 0.5}.items():
            a.set(k, v)
        a.init(10.0)
        a.fmu.exitInitializationMode()
        hover = [a.vars[f"F_cmd_{i}"].valueReference for i in range(1, 5)]
        a.fmu.setFloat64(hover, [0.3] * 4)
        outs = [v.valueReference for v in a.md.modelVariables if v.causality == "output" and v.type == "Float64"]
        for k in range(600):
            a.fmu.doStep(k * 1e-3, 1e-3)
        state = a.fmu.getFMUState()
        data = a.fmu.serializeFMUState(state)
        for k in range(600, 900):
            a.fmu.doStep(k * 1e-3, 1e-3)
        want = a.fmu.getFloat64(outs)
        a.fmu.setFMUState(state)
        for k in range(600, 900):
            a.fmu.doStep(k * 1e-3, 1e-3)
        assert a.fmu.getFloat64(outs) == want, "set state in the same instance"
        a.fmu.freeFMUState(state)
        s2 = b.fmu.deserializeFMUState(data)
        b.fmu.setFMUState(s2)
        for k in range(600, 900):
            b.fmu.doStep(k * 1e-3, 1e-3)
        assert b.fmu.getFloat64(outs) == want, "restored in another instance"
        bad = bytearray(data)
        bad[-1] ^= 1
        assert status_of(lambda: b.fmu.deserializeFMUState(bytes(bad))) == ERROR
        assert "corrupted" in b.log[-1]
        b.fmu.freeFMUState(s2)
    finally:
        a.free()
        b.fmu.reset()
        b.fmu.freeInstance()
        shutil.rmtree(b.dir, ignore_errors=True)


def test_fmi3_fmu_layout():
    import zipfile
    for name in ("quadftc", "quadplant"):
        with zipfile.ZipFile(fmu3_path(name)) as z:
            # x86-64 Linux always; Windows unless packaged with --platform linux64 or linux, aarch64
            # Linux unless with linux64 (so wherever Windows is; tests/test_platforms.py checks it).
            with zipfile.ZipFile(fmu2_path(name)) as z2:
                win = f"binaries/win64/{name}.dll" in z2.namelist()
                arm = f"binaries/aarch64-linux/{name}.so" in z.namelist()
                assert sorted(z.namelist()) == ([f"binaries/aarch64-linux/{name}.so"] if arm else []) + [
                    f"binaries/x86_64-linux/{name}.so"] + (
                    [f"binaries/x86_64-windows/{name}.dll"] if win else []) + [
                    "documentation/index.html", "documentation/quickstart.png", "licenses/LICENSE-APACHE",
                    "licenses/LICENSE-MIT", "licenses/license.txt", "model.png", "modelDescription.xml",
                    "terminalsAndIcons/icon.png", "terminalsAndIcons/terminalsAndIcons.xml"]
                doc = z.read("documentation/index.html").decode()
                assert "FMI 3.0 Co-Simulation" in doc and "<td>Float64</td>" in doc
                assert doc.count("<tr>") == z2.read("documentation/index.html").decode().count("<tr>")
                assert z.read(f"binaries/x86_64-linux/{name}.so") == z2.read(f"binaries/linux64/{name}.so")
                if win:
                    assert z.read(f"binaries/x86_64-windows/{name}.dll") == z2.read(f"binaries/win64/{name}.dll")
        md = read_model_description(str(fmu3_path(name)))
        assert md.fmiVersion == "3.0" and md.guid == read_model_description(str(fmu2_path(name))).guid
        # One library, both standards: the 34 fmi2 (Co-Simulation) and all 75 fmi3 functions.
        d = extract(fmu3_path(name))
        try:
            out = subprocess.run(["nm", "-D", "--defined-only", f"{d}/binaries/x86_64-linux/{name}.so"],
                                 capture_output=True, text=True, check=True).stdout
        finally:
            shutil.rmtree(d, ignore_errors=True)
        funcs = [ln.split()[2] for ln in out.splitlines() if len(ln.split()) == 3 and ln.split()[1] == "T"]
        # The plant adds the ten FMI 2.0 Model Exchange functions (docs/model_exchange.md).
        n2 = 44 if name == "quadplant" else 34
        assert (sum(f.startswith("fmi2") for f in funcs), sum(f.startswith("fmi3") for f in funcs)) == (n2, 75)
