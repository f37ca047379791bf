"""The release bundle of `cargo xtask dist` (target/dist/quadftc-<version>.zip), when it was made:
every file under quadftc-<version>/, the FMUs those of target/fmu byte for byte (valid FMUs of
both FMI versions), the checksums in SHA256SUMS right, and the zip's own .sha256 right."""

from __future__ import annotations

import hashlib
import io
import re
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
VERSION = re.search(r'^version = "([^"]+)"', (ROOT / "Cargo.toml").read_text(), re.M).group(1)
BUNDLE = ROOT / "target" / "dist" / f"quadftc-{VERSION}.zip"
FILES = {
    "fmi2/quadftc.fmu": "quadftc.fmu", "fmi2/quadplant.fmu": "quadplant.fmu",
    "fmi3/quadftc.fmu": "fmi3/quadftc.fmu", "fmi3/quadplant.fmu": "fmi3/quadplant.fmu",
    "ssp/quad_system.ssp": "quad_system.ssp", "osp/OspSystemStructure.xml": "OspSystemStructure.xml",
}


def test_bundle_contents_and_checksums():
    if not BUNDLE.exists():
        pytest.skip(f"{BUNDLE} does not exist: run `cargo xtask dist` first")
    top = f"quadftc-{VERSION}/"
    with zipfile.ZipFile(BUNDLE) as z:
        entries = {n[len(top):]: z.read(n) for n in z.namelist() if n.startswith(top)}
        assert len(entries) == len(z.namelist())
    assert set(entries) == set(FILES) | {"LICENSE-MIT", "LICENSE-APACHE", "README.txt", "SHA256SUMS"}
    fmus = ROOT / "target" / "fmu"
    if all((fmus / src).exists() for src in FILES.values()):
        # The bundle of this checkout's FMUs (unless they were rebuilt since).
        if all((fmus / src).stat().st_mtime <= BUNDLE.stat().st_mtime for src in FILES.values()):
            for name, src in FILES.items():
                assert entries[name] == (fmus / src).read_bytes(), name
    for name in ("fmi2/quadftc.fmu", "fmi3/quadplant.fmu"):
        with zipfile.ZipFile(io.BytesIO(entries[name])) as f:
            md = f.read("modelDescription.xml").decode()
        assert f'fmiVersion="{name[3]}.0"' in md and f'version="{VERSION}"' in md
    assert entries["LICENSE-MIT"] == (ROOT / "LICENSE-MIT").read_bytes()
    sums = entries["SHA256SUMS"].decode().splitlines()
    assert sorted(line.split("  ", 1)[1] for line in sums) == sorted(set(entries) - {"SHA256SUMS"})
    for line in sums:
        digest, name = line.split("  ", 1)
        assert digest == hashlib.sha256(entries[name]).hexdigest(), name
    own = BUNDLE.with_name(BUNDLE.name + ".sha256").read_text()
    assert own == f"{hashlib.sha256(BUNDLE.read_bytes()).hexdigest()}  {BUNDLE.name}\n"
    assert VERSION in entries["README.txt"].decode()
