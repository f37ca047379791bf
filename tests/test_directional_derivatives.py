"""The plant's partial derivatives through fmpy, as an importer's solver asks for them
(docs/model_exchange.md, "The Jacobian"):

- fmi2GetDirectionalDerivative and fmi3GetDirectionalDerivative of every derivative and
  continuous output along every state and input match central differences of
  fmi2GetDerivatives / fmi3GetContinuousStateDerivatives and the outputs within 1e-6 (relative
  to the column's largest entry) at 100 random states and inputs, with every continuous effect
  on (the motor lag braking slower, a partial fault, both drags, a sheared mean wind, a gust);
- every non-zero entry is among the dependencies ModelStructure declares (as fmpy reads them);
- fmi3GetAdjointDerivative is the transposed directional derivative;
- in Co-Simulation an input set at a communication point changes no output there: the
  directional derivative is zero, as central differences of the outputs are.
"""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Model, FMU2Slave
from fmpy.fmi3 import FMU3Model

from quadftc_sim.harness import FMU_DIR

PARAMS = {
    "z0": 5.0, "motor_tau": 0.02, "motor_tau_down": 0.04, "fault_rotor": 2, "fault_time": 0.0, "fault_loss": 0.4,
    "wind_speed": 6.0, "wind_from": 0.7, "wind_shear": True, "gust_amplitude": 3.0, "gust_length": 20.0,
    "gust_hold": 5.0, "gust_from": 2.0, "gust_elevation": 0.3, "rotor_drag_x": 0.29, "rotor_drag_y": 0.29,
    "rotor_drag_z": 0.57, "parasitic_drag_x": 0.009, "parasitic_drag_y": 0.009, "parasitic_drag_z": 0.018,
    "Iy": 9e-3,
}
CONTINUOUS_OUTPUTS = ["x", "y", "z", "x_dot", "y_dot", "z_dot", "phi", "theta", "psi", "phi_dot", "theta_dot",
                      "psi_dot", "p", "q", "r", "F_1", "F_2", "F_3", "F_4", "wind_at_x", "wind_at_y", "wind_at_z",
                      "airspeed"]
INPUTS = [f"F_cmd_{i}" for i in range(1, 5)] + [f"loss_{i}" for i in range(1, 5)] + \
    [f"F_offset_{i}" for i in range(1, 5)] + ["wind_x", "wind_y", "wind_z"]


def plant_path(version: int) -> Path:
    p = FMU_DIR / ("fmi3" if version == 3 else "") / "quadplant.fmu"
    if not p.exists():
        pytest.skip(f"{p} does not exist: run `cargo xtask fmu` first")
    return p


class Plant:
    """A Model Exchange instance of the plant (FMI 2.0 or 3.0) in Continuous-Time Mode."""

    def __init__(self, version: int):
        path = plant_path(version)
        self.version, self.md, self.dir = version, read_model_description(str(path)), extract(str(path))
        self.vars = {v.name: v for v in self.md.modelVariables}
        ident = self.md.modelExchange.modelIdentifier
        if version == 2:
            self.fmu = FMU2Model(guid=self.md.guid, unzipDirectory=self.dir, modelIdentifier=ident, instanceName="p")
            self.fmu.instantiate()
            self.fmu.setupExperiment(startTime=0.0)
            self.fmu.enterInitializationMode()
        else:
            self.fmu = FMU3Model(guid=self.md.guid, unzipDirectory=self.dir, modelIdentifier=ident, instanceName="p")
            self.fmu.instantiate()
        for name, value in PARAMS.items():
            self.set(name, value)
        if version == 3:
            self.fmu.enterInitializationMode(startTime=0.0)
        self.fmu.exitInitializationMode()
        while (self.fmu.newDiscreteStates()[0] if version == 2 else self.fmu.updateDiscreteStates()[0]):
            pass
        self.fmu.enterContinuousTimeMode()
        self.states = [self.vr(d.variable.derivative.name) for d in self.md.derivatives]
        self.derivatives = [d.variable.valueReference for d in self.md.derivatives]
        self.outputs = [self.vr(n) for n in CONTINUOUS_OUTPUTS]
        self.inputs = [self.vr(n) for n in INPUTS]
        self.nx = len(self.states)

    def vr(self, name):
        return self.vars[name].valueReference

    def set(self, name, value):
        v, f = self.vars[name], self.fmu
        if isinstance(value, bool):
            f.setBoolean([v.valueReference], [value])
        elif v.type in ("Integer", "Enumeration", "Int32"):
            (f.setInteger if self.version == 2 else f.setInt32)([v.valueReference], [int(value)])
        else:
            (f.setReal if self.version == 2 else f.setFloat64)([v.valueReference], [float(value)])

    def put(self, point):
        """Sets the states and inputs of `point` (states, then inputs)."""
        x = np.ascontiguousarray(point[:self.nx], dtype=float)
        self.fmu.setContinuousStates(x.ctypes.data_as(__import__("ctypes").POINTER(__import__("ctypes").c_double)),
                                     self.nx)
        (self.fmu.setReal if self.version == 2 else self.fmu.setFloat64)(self.inputs, list(point[self.nx:]))

    def values(self, point):
        """The derivatives and the continuous outputs at `point`."""
        import ctypes
        self.put(point)
        dx = (ctypes.c_double * self.nx)()
        if self.version == 2:
            self.fmu.getDerivatives(dx, self.nx)
            y = self.fmu.getReal(self.outputs)
        else:
            self.fmu.getContinuousStateDerivatives(dx, self.nx)
            y = self.fmu.getFloat64(self.outputs)
        return np.array(list(dx) + list(y))

    def column(self, known):
        """d (derivatives, outputs) / d known."""
        unknowns = self.derivatives + self.outputs
        if self.version == 2:
            return np.array(self.fmu.getDirectionalDerivative(unknowns, [known], [1.0]))
        return np.array(self.fmu.getDirectionalDerivative(unknowns, [known], [1.0], len(unknowns)))

    def free(self):
        self.fmu.terminate()
        self.fmu.freeInstance()
        shutil.rmtree(self.dir, ignore_errors=True)


def random_point(rng):
    """States and inputs away from the branches (the lag's direction, the rotor limits, the
    yaw's wrap, theta = +-90 degrees)."""
    while True:
        pos, vel, rates = rng.uniform(-5, 5, 3), rng.uniform(-8, 8, 3), rng.uniform(-3, 3, 3)
        pos[2] = rng.uniform(1, 40)
        phi, theta, psi = rng.uniform(-1, 1), rng.uniform(-1.2, 1.2), rng.uniform(-3, 3)
        cr, sr, cp, sp, cy, sy = (np.cos(phi / 2), np.sin(phi / 2), np.cos(theta / 2), np.sin(theta / 2),
                                  np.cos(psi / 2), np.sin(psi / 2))
        q = rng.uniform(0.97, 1.03) * np.array([cr * cp * cy + sr * sp * sy, sr * cp * cy - cr * sp * sy,
                                                cr * sp * cy + sr * cp * sy, cr * cp * sy - sr * sp * cy])
        lag, cmd = rng.uniform(0.1, 3.9, 4), rng.uniform(0.1, 3.9, 4)
        loss, offset, wind = rng.uniform(0, 0.5, 4), rng.uniform(0, 0.2, 4), rng.uniform(-3, 3, 3)
        raw = (1 - loss) * np.array([1, 0.6, 1, 1]) * lag - offset
        if np.all(np.abs(cmd - lag) > 0.05) and np.all((raw > 0.02) & (raw < 3.9)):
            return np.concatenate([pos, vel, q, rates, lag, [rng.uniform(0, 60)], cmd, loss, offset, wind])


@pytest.mark.parametrize("version", [2, 3])
def test_directional_derivatives_match_central_differences_at_100_random_points(version):
    p = Plant(version)
    try:
        rng = np.random.default_rng(33)
        knowns = p.states + p.inputs
        nonzero = np.zeros((len(p.derivatives) + len(p.outputs), len(knowns)), dtype=bool)
        worst = 0.0
        for _ in range(100):
            point = random_point(rng)
            for j, known in enumerate(knowns):
                p.put(point)
                ad = p.column(known)
                h = 1e-6 * max(1.0, abs(point[j]))
                up, down = point.copy(), point.copy()
                up[j] += h
                down[j] -= h
                fd = (p.values(up) - p.values(down)) / (2 * h)
                err = np.max(np.abs(ad - fd)) / max(1.0, np.max(np.abs(fd)))
                worst = max(worst, err)
                assert err < 1e-6, f"known {known}: {ad} vs {fd}"
                nonzero[:, j] |= ad != 0.0
        assert worst < 1e-6 and nonzero.sum() > 150, (worst, nonzero.sum())
        # Every non-zero entry is a declared dependency (as fmpy reads ModelStructure).
        declared = {d.variable.valueReference: d.dependencies for d in p.md.derivatives}
        declared |= {o.variable.valueReference: o.dependencies for o in p.md.outputs}
        for k, unknown in enumerate(p.derivatives + p.outputs):
            deps = {v.valueReference for v in declared[unknown]}
            missing = [knowns[j] for j in np.flatnonzero(nonzero[k]) if knowns[j] not in deps]
            assert not missing, f"unknown {unknown} depends on {missing}, not declared"
    finally:
        p.free()


def test_the_fmi3_adjoint_derivative_is_the_transposed_directional_derivative():
    p = Plant(3)
    try:
        point = random_point(np.random.default_rng(5))
        p.put(point)
        unknowns, knowns = p.derivatives + p.outputs, p.states + p.inputs
        jac = np.column_stack([p.column(k) for k in knowns])
        w = np.random.default_rng(6).normal(size=len(unknowns))
        adjoint = np.array(p.fmu.getAdjointDerivative(unknowns, knowns, list(w), len(knowns)))
        assert np.allclose(adjoint, w @ jac, rtol=1e-12, atol=1e-12)
        assert np.count_nonzero(adjoint) > 20
    finally:
        p.free()


def test_in_co_simulation_an_input_set_now_changes_no_output():
    path = plant_path(2)
    md, d = read_model_description(str(path)), extract(str(path))
    vrs = {v.name: v.valueReference for v in md.modelVariables}
    s = FMU2Slave(guid=md.guid, unzipDirectory=d, modelIdentifier=md.coSimulation.modelIdentifier, instanceName="p")
    try:
        s.instantiate()
        s.setupExperiment(startTime=0.0)
        s.enterInitializationMode()
        s.setReal([vrs["z0"]], [2.0])
        s.exitInitializationMode()
        s.setReal([vrs[f"F_cmd_{i}"] for i in range(1, 5)], [1.7, 1.5, 1.6, 1.4])
        s.doStep(0.0, 1e-3)
        outputs, inputs = [vrs[n] for n in CONTINUOUS_OUTPUTS], [vrs[n] for n in INPUTS]
        before = s.getReal(outputs)
        assert s.getDirectionalDerivative(outputs, inputs, [1.0] * len(inputs)) == [0.0] * len(outputs)
        s.setReal(inputs, [0.5] * len(inputs))
        assert s.getReal(outputs) == before, "the inputs act from the next step on"
        s.terminate()
    finally:
        s.freeInstance()
        shutil.rmtree(d, ignore_errors=True)
