"""Pair quadftc.fmu with a plant FMU in fmpy: a fixed-step co-simulation loop to copy.

    python examples/cosim_fmpy.py [quadftc.fmu] [plant.fmu]

Every plant output is connected to the controller input of the same name and back, so a plant
of your own needs outputs named phi theta psi phi_dot theta_dot psi_dot x y z x_dot y_dot z_dot
(and p q r for the physical FTC, or set body_rates_source = 1) and inputs F_cmd_1..F_cmd_4.
"""
import sys

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

CTRL = sys.argv[1] if len(sys.argv) > 1 else "target/fmu/quadftc.fmu"
PLANT = sys.argv[2] if len(sys.argv) > 2 else "target/fmu/quadplant.fmu"
H, STOP, T_FAULT = 1e-3, 20.0, 10.0  # the controller ticks every 1 ms; use a multiple of it


def load(path, name):
    md = read_model_description(path)
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=extract(path), modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
    fmu.instantiate()
    vr = {v.name: v.valueReference for v in md.modelVariables}
    outputs = [v.name for v in md.modelVariables if v.causality == "output" and v.type == "Real"]
    inputs = {v.name for v in md.modelVariables if v.causality == "input"}
    return fmu, vr, outputs, inputs


ctrl, cvr, c_out, c_in = load(CTRL, "controller")
plant, pvr, p_out, p_in = load(PLANT, "plant")
p2c = [n for n in p_out if n in c_in]  # plant -> controller, by name
c2p = [n for n in c_out if n in p_in]  # controller -> plant
for fmu in (plant, ctrl):
    fmu.setupExperiment(startTime=0.0, stopTime=STOP)
    fmu.enterInitializationMode()
plant.setReal([pvr["z0"]], [1.0])  # start hovering at 1 m (a parameter of our plant)
ctrl.setReal([cvr["z_ref"]], [1.0])
plant.exitInitializationMode()
ctrl.setReal([cvr[n] for n in p2c], plant.getReal([pvr[n] for n in p2c]))
ctrl.exitInitializationMode()

t, detected = 0.0, None
for k in range(round(STOP / H)):
    t = k * H
    if t >= T_FAULT:
        plant.setReal([pvr["loss_2"]], [1.0])  # total loss of rotor 2
    ctrl.setReal([cvr[n] for n in p2c], plant.getReal([pvr[n] for n in p2c]))
    plant.setReal([pvr[n] for n in c2p], ctrl.getReal([cvr[n] for n in c2p]))
    ctrl.doStep(t, H)
    plant.doStep(t, H)
    if detected is None and ctrl.getInteger([cvr["failed_rotor"]])[0]:
        detected = t + H
x, y, z = plant.getReal([pvr["x"], pvr["y"], pvr["z"]])
print(f"fault at {T_FAULT} s detected at {detected:.3f} s; at t = {STOP} s: x = {x:.3f} y = {y:.3f} z = {z:.3f} m")
for fmu in (ctrl, plant):
    fmu.terminate()
    fmu.freeInstance()
