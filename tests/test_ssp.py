"""quad_system.ssp in SSP and OSP tools: the .ssd and parameter sets validate against the SSP 1.0
schemas fmpy ships; hover and Scenario 1 (physical setting, fault from the plant's schedule,
references from start values) meet the physical FTC bounds in fmpy's SSP runner and in OSP
libcosim (from the .ssd and from OspSystemStructure.xml); and they agree with the harness.

Stepping order: libcosim, like the harness, feeds the controller the plant's initial outputs
after initialization: the trajectories agree to a micrometre. fmpy's SSP runner starts every
connector at 0, so on the first step the controller sees z = 0 and asks for F_max for 1 ms:
its trajectories differ from the harness by a fraction of a millimetre."""
import numpy as np
import pytest
from fmpy.ssp.ssd import read_ssd, read_ssv

from ssp_runs import SSP, fmpy_ssp, harness, libcosim

F_MAX = 3.985


@pytest.fixture(scope="module")
def reference():
    return harness("scenario1_physical", 44.0)


def check_physical(t, v, fault=True):
    z, x, y = v["z"], v["x"], v["y"]
    cmds = np.column_stack([v[f"F_cmd_{i}"] for i in range(1, 5)])
    assert cmds.min() >= 0.0 and cmds.max() <= F_MAX
    if not fault:
        assert np.max(np.abs(z[t >= 1.0] - 1.0)) < 0.01
        return
    after = t >= 14.0
    # the reconfiguration stops the failed rotor's command: within 20 ms of the fault
    stopped = t[after & (np.abs(v["F_cmd_2"]) == 0.0)]
    assert len(stopped) and stopped[0] - 14.0 <= 0.020, stopped[:3]
    assert np.max(1.0 - z[after]) < 0.10
    late = np.nonzero(after & (np.abs(z - 1.0) > 0.05))[0]
    assert len(late) == 0 or t[late[-1]] - 14.0 <= 1.5
    h = np.hypot(x, y)
    assert np.max(h[after]) < 0.3 and np.mean(h[t >= t[-1] - 10.0]) < 0.05
    assert np.all(np.abs(z[t >= t[-1] - 10.0] - 1.0) < 0.1)


def test_the_ssd_and_the_parameter_sets_validate():
    ssd = read_ssd(str(SSP), validate=True)
    assert ssd.name == "quad_system"
    for name in ("scenario1_physical", "hover_physical", "scenario1_paper", "hover_paper"):
        ps = read_ssv(str(SSP), resource=f"resources/{name}.ssv", validate=True)
        assert any(p.name == "quadftc.z_ref" for p in ps.parameters)


def test_fmpy_ssp_hover_and_scenario1(reference):
    t, v = fmpy_ssp("hover_physical", 20.0)
    check_physical(t, v, fault=False)
    t, v = fmpy_ssp("scenario1_physical", 44.0)
    check_physical(t, v)
    th, h = reference
    for c in ("z", "x", "y"):
        assert np.max(np.abs(np.interp(th[5:], t, v[c]) - h[c][5:])) < 1e-3, c


@pytest.mark.parametrize("osp", [False, True], ids=["from_ssp_file", "from_osp_config_file"])
def test_libcosim_scenario1(reference, osp):
    t, v = libcosim(44.0, osp=osp)
    check_physical(t, v)
    th, h = reference
    for c in ("z", "x", "y"):
        assert np.max(np.abs(np.interp(th[5:], t, v[c]) - h[c][5:])) < 1e-5, c
