"""What GUI tools read from the four FMUs (target/fmu/*.fmu, FMI 2.0, and target/fmu/fmi3/*.fmu):

- fmpy.validation.validate_fmu finds no problem in any of them;
- the integers that select a mode are enumerations with named, described items (FMI 2.0
  TypeDefinitions/SimpleType, FMI 3.0 EnumerationType), and FMI 3.0 reads them as Int64;
- angles and angular rates have the display units deg and deg/s, thrusts the unit N;
- every description fits a dialog line (at most 100 characters);
- model.png in every FMU; in FMI 3.0 terminalsAndIcons/icon.png and terminalsAndIcons.xml, valid
  against the standard's schema (fmpy's copy), whose terminals name existing variables and
  connect the pair (measurements and commands: the same kind and members, output to input);
- documentation/index.html has the connect-and-run section, its figure, the enumerations' items;
- quadftc.fmu stays under 1.5 MB.
"""

from __future__ import annotations

import io
import math
import shutil
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path

import fmpy
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi3 import FMU3Slave
from fmpy.validation import validate_fmu

from quadftc_sim.harness import FMU_DIR

NAMES = ("quadftc", "quadplant")
# The mode integers and their types' items (names as the tables declare them).
ENUMS = {
    "quadftc": {"ftc_mode": ("FtcMode", ["off", "paper_eq56", "physical"], 0),
                "body_rates_source": ("BodyRatesSource", ["inputs", "euler"], 0),
                "ftc_state": ("FtcState", ["healthy", "four_rotors", "reconfigured"], 0)},
    "quadplant": {"model": ("PlantModel", ["paper_eq1", "rigid_body"], 1)},
}
ANGLES = ["phi", "theta", "psi"]
RATES = ["phi_dot", "theta_dot", "psi_dot", "p", "q", "r"]


def path(name: str, version: int) -> Path:
    p = FMU_DIR / f"{name}.fmu" if version == 2 else FMU_DIR / "fmi3" / f"{name}.fmu"
    if not p.exists():
        pytest.skip(f"{p} does not exist: run `cargo xtask fmu` first")
    return p


def files(p: Path) -> dict[str, bytes]:
    with zipfile.ZipFile(p) as z:
        return {n: z.read(n) for n in z.namelist()}


def variables(root: ET.Element, version: int) -> dict[str, tuple[ET.Element, ET.Element]]:
    """name -> (the variable's element, its type element: FMI 2.0 the child, FMI 3.0 itself)."""
    out = {}
    for sv in root.find("ModelVariables"):
        out[sv.get("name")] = (sv, sv[0] if version == 2 else sv)
    return out


@pytest.mark.parametrize("version", [2, 3])
@pytest.mark.parametrize("name", NAMES)
def test_fmpy_validates(name, version):
    assert validate_fmu(str(path(name, version))) == []


@pytest.mark.parametrize("version", [2, 3])
@pytest.mark.parametrize("name", NAMES)
def test_enumerations_display_units_and_descriptions(name, version):
    fs = files(path(name, version))
    root = ET.fromstring(fs["modelDescription.xml"])
    vs = variables(root, version)
    # The enumeration types and their items.
    types = {}
    if version == 2:
        for st in root.find("TypeDefinitions").iter("SimpleType"):
            types[st.get("name")] = (st, list(st.find("Enumeration").iter("Item")))
    else:
        for et in root.find("TypeDefinitions").iter("EnumerationType"):
            types[et.get("name")] = (et, list(et.iter("Item")))
    assert set(types) == {t for t, _, _ in ENUMS[name].values()}
    for var, (tname, items, first) in ENUMS[name].items():
        sv, ty = vs[var]
        assert ty.tag == "Enumeration" and ty.get("declaredType") == tname, var
        el, its = types[tname]
        assert el.get("description")
        assert [i.get("name") for i in its] == items
        assert [int(i.get("value")) for i in its] == list(range(first, first + len(items)))
        assert all(i.get("description") for i in its)
        if ty.get("start") is not None:
            assert first <= int(ty.get("start")) < first + len(items)
    # Every other Integer stays an Integer (Int32).
    for var, (sv, ty) in vs.items():
        if var not in ENUMS[name]:
            assert ty.tag != "Enumeration", var
    # Display units: declared on the units, named by the angles and rates.
    units = {u.get("name"): u for u in root.find("UnitDefinitions")}
    deg = {d.get("name"): float(d.get("factor")) for u in units.values() for d in u.iter("DisplayUnit")}
    assert deg == {"deg": pytest.approx(180 / math.pi, rel=1e-15), "deg/s": pytest.approx(180 / math.pi, rel=1e-15)}
    assert [d.get("name") for d in units["rad"].iter("DisplayUnit")] == ["deg"]
    for var in ANGLES + RATES:
        _, ty = vs[var]
        want = ("rad", "deg") if var in ANGLES else ("rad/s", "deg/s")
        assert (ty.get("unit"), ty.get("displayUnit")) == want, var
    for var in vs:
        if var.startswith("F_cmd_") or var.startswith("F_offset_"):
            assert vs[var][1].get("unit") == "N", var
    # One line of a dialog each.
    long = {v: len(sv.get("description")) for v, (sv, _) in vs.items() if len(sv.get("description") or "") > 100}
    assert not long


@pytest.mark.parametrize("version", [2, 3])
@pytest.mark.parametrize("name", NAMES)
def test_icon_and_documentation(name, version):
    fs = files(path(name, version))
    icon = fs["model.png"]
    assert icon.startswith(b"\x89PNG\r\n\x1a\n") and len(icon) < 8000
    width, height = int.from_bytes(icon[16:20], "big"), int.from_bytes(icon[20:24], "big")
    assert width >= 100 and height >= 100  # FMI 3.0's recommendation
    if version == 3:
        assert fs["terminalsAndIcons/icon.png"] == icon
    html = fs["documentation/index.html"].decode()
    assert "<h2>Connect and run</h2>" in html and 'src="quickstart.png"' in html
    assert fs["documentation/quickstart.png"].startswith(b"\x89PNG")
    assert "<h2>Terminals</h2>" in html and "<h2>Enumerations</h2>" in html
    for tname, items, _ in ENUMS[name].values():
        assert f'id="{tname}"' in html
        assert all(f"<code>{i}</code>" in html for i in items)
    if name == "quadftc":
        assert len(fs["documentation/index.html"]) > 1000
        # FMI 2.0: linux64 and win64 under 1.5 MB; FMI 3.0 carries aarch64-linux too
        assert path(name, version).stat().st_size < (1_500_000 if version == 2 else 2_000_000)


def terminals(name: str):
    """The FMI 3.0 FMU's terminalsAndIcons.xml, checked against fmpy's copy of the schema, and
    its terminals as {name: (kind, rule, [members])}."""
    from lxml import etree

    text = files(path(name, 3))["terminalsAndIcons/terminalsAndIcons.xml"]
    schema = Path(fmpy.__file__).parent / "schema" / "fmi3" / "fmi3TerminalsAndIcons.xsd"
    xsd = etree.XMLSchema(etree.parse(str(schema)))
    doc = etree.parse(io.BytesIO(text))
    assert xsd.validate(doc), xsd.error_log
    out = {}
    for t in doc.getroot().iter("Terminal"):
        members = [m.get("variableName") for m in t.iter("TerminalMemberVariable")]
        assert all(m.get("variableKind") == "signal" for m in t.iter("TerminalMemberVariable"))
        assert [m.get("memberName") for m in t.iter("TerminalMemberVariable")] == members
        out[t.get("name")] = (t.get("terminalKind"), t.get("matchingRule"), members)
    return out


def test_terminals_connect_the_pair():
    ctrl, plant = terminals("quadftc"), terminals("quadplant")
    assert set(ctrl) == {"measurements", "commands", "references"}
    assert set(plant) == {"measurements", "commands", "faults"}
    cv = {v.name: v for v in read_model_description(path("quadftc", 3)).modelVariables}
    pv = {v.name: v for v in read_model_description(path("quadplant", 3)).modelVariables}
    for t, src, dst in (("measurements", pv, cv), ("commands", cv, pv)):
        assert ctrl[t] == plant[t], t  # the same kind, rule and members: a tool connects them
        assert ctrl[t][1] == "plug"
        for m in ctrl[t][2]:
            assert (src[m].causality, dst[m].causality) == ("output", "input"), m
    # Every plant output the controller reads is in the measurements terminal.
    reads = {n for n, v in pv.items() if v.causality == "output" and n in cv and cv[n].causality == "input"}
    assert reads == set(plant["measurements"][2])
    assert ctrl["references"][2][:4] == ["x_ref", "y_ref", "z_ref", "psi_ref"]
    assert all(cv[m].causality == "input" for m in ctrl["references"][2])
    assert {m for m in plant["faults"][2]} == {f"loss_{i}" for i in range(1, 5)} | {f"F_offset_{i}" for i in range(1, 5)}
    assert all(pv[m].causality == "input" for m in plant["faults"][2])


def test_fmi3_enumerations_are_int64():
    p = path("quadftc", 3)
    md = read_model_description(p)
    vs = {v.name: v for v in md.modelVariables}
    assert vs["ftc_mode"].type == "Enumeration" and vs["ftc_mode"].declaredType.name == "FtcMode"
    d = extract(p)
    try:
        fmu = FMU3Slave(guid=md.guid, unzipDirectory=d, modelIdentifier="quadftc", instanceName="c")
        fmu.instantiate()
        fmu.enterInitializationMode()
        mode = [vs["ftc_mode"].valueReference]
        assert fmu.getInt64(mode) == [2]
        fmu.setInt64(mode, [1])
        assert fmu.getInt64(mode) == [1]
        assert fmu.getInt32([vs["failed_rotor"].valueReference]) == [0]
        fmu.exitInitializationMode()
        assert fmu.getInt64([vs["ftc_state"].valueReference]) == [0]
        fmu.terminate()
        fmu.freeInstance()
    finally:
        shutil.rmtree(d, ignore_errors=True)
