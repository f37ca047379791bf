"""The Model Exchange plant in OpenModelica's OMSimulator (docs/openmodelica.md, "The Model
Exchange plant in OMSimulator"), the doc's Lua scripts run as they stand there.

- me_scenario1.lua sets the catalogue entry ssp_scenario1_physical (checked without OMSimulator);
- where OMSimulator is present (on PATH or named by QUADFTC_OMSIMULATOR; skipped otherwise), it
  flies Scenario 1 with quadplant.fmu in Model Exchange, integrated by CVODE in a strongly coupled
  system inside the weakly coupled system with the controller: rotor 2 flagged within the
  catalogue's switch time of the loss, the altitude drop and the recovery within its bounds,
  hovering at the end, no crash, and x, y, z within 1e-5 m of the Co-Simulation plant's run in
  fmpy; what it prints is what the doc says;
- sc_zero.lua shows why the script passes the commands itself: an input connector of a strongly
  coupled system set to 0.0 reads as its initial value (OMSimulator v3.0.0). Once OMSimulator
  carries 0.0, this test fails, and the commands can go through connectors.
"""

from __future__ import annotations

import csv
import os
import re
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from quadftc_sim.catalog import Catalog
from quadftc_sim.harness import FMU_DIR

ROOT = Path(__file__).resolve().parents[1]
DOC = ROOT / "docs" / "openmodelica.md"
ENTRY = "ssp_scenario1_physical"


def lua_block(heading: str) -> str:
    """The first ```lua block under the doc's heading `heading`."""
    text = DOC.read_text()
    head = text.index(f"\n### {heading}\n")
    m = re.compile(r"^```lua\n(.*?)^```$", re.S | re.M).search(text, head)
    assert m, f"docs/openmodelica.md has no ```lua block under '{heading}'"
    return m.group(1)


def me_script() -> str:
    return lua_block("Scenario 1: `me_scenario1.lua`")


def _oms() -> str:
    exe = os.environ.get("QUADFTC_OMSIMULATOR") or shutil.which("OMSimulator")
    if exe is None:
        pytest.skip("OMSimulator is not on PATH (set QUADFTC_OMSIMULATOR to use one)")
    return exe


def run_in_checkout(tmp_path: Path, name: str, script: str) -> str:
    """The script run as the doc says (from a root with target/fmu and target/oms), in a scratch
    directory with this checkout's FMUs; OMSimulator's output (its exit status is 0 whatever
    happened, so the output must hold no error line)."""
    for f in ("quadftc.fmu", "quadplant.fmu"):
        if not (FMU_DIR / f).exists():
            pytest.skip(f"{FMU_DIR / f} does not exist: run `cargo xtask fmu` first")
    (tmp_path / "target" / "oms").mkdir(parents=True)
    (tmp_path / "target" / "fmu").symlink_to(FMU_DIR.resolve(), target_is_directory=True)
    (tmp_path / name).write_text(script)
    r = subprocess.run([_oms(), name], cwd=tmp_path, capture_output=True, text=True, timeout=600)
    out = r.stdout + r.stderr
    assert r.returncode == 0 and "error:" not in out, out
    return out


def test_the_me_script_sets_the_catalogue_entry():
    s = Catalog.load().spec(ENTRY)
    script = me_script()
    sides = {"ftc": "ctrl", "sc.plant": "plant"}
    got = {}
    for kind in ("reals", "integers", "booleans"):
        m = re.search(rf"^local {kind} = \{{(.*?)\}}$", script, re.S | re.M)
        assert m, kind
        for side, name, value in re.findall(r'\["(ftc|sc\.plant)\.(\w+)"\] = ([-\d.e]+)', m.group(1)):
            got[(sides[side], name)] = float(value)
    want = {k: float(v) for k, v in s.params().items()}
    # The references: constant from the start, so start values (z_ref; the others are 0).
    assert all(i["from"] == 0 and "value" in i for i in s.schedule()["inputs"])
    want |= {(side, n): x for side, n, x in s.script(0.0) if x != 0.0}
    assert got == want
    stop, h, tf = re.search(r"^local stop, h, fault_time = ([\d.e-]+), ([\d.e-]+), ([\d.e-]+)$", script, re.M).groups()
    assert (float(stop), float(h), float(tf)) == (s.stop, s.step, s.fault_time())


def _read(path: Path) -> dict:
    """The result file, one row per time (the last OMSimulator wrote for it: its rows repeat the
    times of the step's exchanges)."""
    with open(path) as fh:
        rows = list(csv.reader(fh))
    names = [n.strip() for n in rows[0]]
    data = np.array([[float(x) for x in row] for row in rows[1:]])
    t = data[:, 0]
    last = np.nonzero(np.append(np.diff(t) > 0, True))[0]
    out = {n.split(".")[-1]: data[last, i] for i, n in enumerate(names)}
    assert np.all(np.diff(out["time"]) > 0)
    return out


def test_omsimulator_flies_scenario_1_with_the_me_plant(tmp_path):
    out = run_in_checkout(tmp_path, "me_scenario1.lua", me_script())
    [printed] = [line for line in out.splitlines() if line.startswith("rotor ")]
    assert f"    {printed}\n" in DOC.read_text(), printed
    v = _read(tmp_path / "target" / "oms" / "me_scenario1.csv")
    s = Catalog.load().spec(ENTRY)
    t, z, tf, rotor = v["time"], v["z"], s.fault_time(), s.rotor()
    assert t[0] == 0.0 and t[-1] == pytest.approx(s.stop) and len(t) == round(s.stop / s.step) + 1
    # The fault: detected on the right rotor, not before it, within the switch time.
    flagged = np.nonzero(v["failed_rotor"] > 0)[0]
    assert len(flagged) and set(v["failed_rotor"][flagged]) == {rotor}, set(v["failed_rotor"][flagged])
    assert 0.0 < t[flagged[0]] - tf <= s.bounds["switch_time"]["max"] + 1e-9, t[flagged[0]]
    # Altitude: the drop and the recovery within the catalogue's bounds, hovering at the end.
    after = t >= tf
    assert np.max(1.0 - z[after]) <= s.bounds["max_alt_drop"]["max"]
    late = np.nonzero(after & (np.abs(z - 1.0) > s.windows["recovery_band"]))[0]
    assert len(late) == 0 or t[late[-1]] - tf <= s.bounds["recovery_time"]["max"]
    last = t >= t[-1] - s.windows["final_window"]
    assert np.all(np.abs(z[last] - 1.0) < s.windows["stable_band"])
    assert not v["crashed"].any()
    h = np.hypot(v["x"], v["y"])
    assert np.max(h[after]) <= s.bounds["max_horiz_exc"]["max"]
    assert np.mean(h[last]) <= s.bounds["mean_horiz_err_last10"]["max"]
    # The same flight as the Co-Simulation plant's (RK4) in fmpy, and what the script printed.
    cs = s.run(record=["x", "y", "z", "failed_rotor"])
    assert np.allclose(cs.time, t, rtol=0.0, atol=1e-9), "one row per communication point"
    for c in ("x", "y", "z"):
        err = np.abs(v[c] - cs[c]).max()
        assert err < 1e-5, (c, err)
    drop = np.max(1.0 - z[after])
    assert abs(drop - np.max(1.0 - cs["z"][cs.time >= tf])) < 1e-5
    t_cs = cs.time[np.argmax(cs["failed_rotor"] > 0)]
    assert t[flagged[0]] == pytest.approx(t_cs, abs=1e-9)
    assert printed == (f"rotor {rotor} flagged at t = {t_cs:.3f} s; lowest z after the fault {1.0 - drop:.6f} m; "
                       f"at {s.stop:g} s z = {z[-1]:.6f} m, crashed = 0")


def test_an_sc_input_connector_set_to_zero_reads_as_its_initial_value(tmp_path):
    out = run_in_checkout(tmp_path, "sc_zero.lua", lua_block("Why the commands pass by script: `sc_zero.lua`"))
    rows = [line for line in out.splitlines() if not line.startswith(("info:", " "))]
    assert rows == ["0.5\t0.5\t0.5", "0.0\t1.5\t1.5", "1e-300\t1e-300\t1e-300"], rows
    text = DOC.read_text()
    assert all(f"    {row}\n" in text for row in rows)
