"""Runs of target/fmu/quad_system.ssp in fmpy's SSP runner and in OSP libcosim, and of the
catalogue entry the parameter set came from (ssp_NAME) through harness.CoSim."""
import numpy as np
from fmpy.ssp.ssd import read_ssv
from fmpy.ssp.simulation import simulate_ssp

from .catalog import Catalog
from .harness import FMU_DIR

SSP = FMU_DIR / "quad_system.ssp"
OSP = FMU_DIR / "OspSystemStructure.xml"
COLS = ["z", "x", "y", "F_cmd_1", "F_cmd_2", "F_cmd_3", "F_cmd_4"]


def parameter_set(name):
    return read_ssv(str(SSP), resource=f"resources/{name}.ssv")


def fmpy_ssp(name, stop):
    r = simulate_ssp(str(SSP), stop_time=stop, step_size=1e-3, parameter_set=parameter_set(name))
    comp = {c: ("quadftc" if c.startswith("F_cmd") else "quadplant") for c in COLS}
    # fmpy records the connector values after each step, against the time at the step's start
    return r["time"] + 1e-3, {c: r[f"{comp[c]}.{c}"] for c in COLS}


def libcosim(stop, osp=False):
    from libcosimpy.CosimEnums import CosimVariableType
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver

    log_output_level(CosimLogLevel.ERROR)
    ex = CosimExecution.from_osp_config_file(str(OSP)) if osp else CosimExecution.from_ssp_file(str(SSP))
    idx = {s.name.decode(): s.index for s in ex.slave_infos()}
    obs = CosimObserver.create_time_series(buffer_size=int(stop * 1000) + 10)
    ex.add_observer(obs)
    refs = {}
    for c in COLS:
        s = "quadftc" if c.startswith("F_cmd") else "quadplant"
        refs[c] = (idx[s], {v.name.decode(): v.reference for v in ex.slave_variables(idx[s])}[c])
        obs.start_time_series(refs[c][0], value_reference=refs[c][1], variable_type=CosimVariableType.REAL)
    assert ex.simulate_until(target_time=int(round(stop * 1e9)))
    out, t = {}, None
    for c, (i, vr) in refs.items():
        times, _, vals = obs.time_series_real_samples(i, value_reference=vr, from_step=0, sample_count=int(stop * 1000) + 5)
        out[c] = np.array(vals)
        t = np.array(times) * 1e-9
    return t, out


def parameters(name) -> dict:
    """A parameter set as {("ctrl" | "plant", variable): value}."""
    out = {}
    for p in parameter_set(name).parameters:
        comp, var = p.name.split(".", 1)
        out[("ctrl" if comp == "quadftc" else "plant", var)] = p.value
    return out


def catalogue_run(name, outputs_first: bool = False):
    """The catalogue entry ssp_NAME through harness.CoSim (fmpy); outputs_first: exchanged as
    SSP runners and libcosim do (harness.CoSim)."""
    tr = Catalog.load().spec(f"ssp_{name}").run(outputs_first=outputs_first)
    return tr.time, {c: tr[c] for c in COLS}
