"""The Linux binaries as `cargo xtask fmu` packages them (target/fmu/*.fmu, target/fmu/fmi3/*.fmu).

- every shipped .so needs at most GLIBC_2.17 (the highest version in its .gnu.version_r, read
  here from the ELF file and, where binutils is installed, checked against `objdump -T`), so it
  loads on Ubuntu 20.04, Debian 11, RHEL 8 and anything manylinux2014 runs on;
- each .so is built for the machine its folder names (x86_64 in linux64 and x86_64-linux,
  aarch64 in aarch64-linux);
- the FMI 3.0 FMUs carry binaries/aarch64-linux wherever they carry binaries/x86_64-windows
  (a build for all platforms; `--platform linux64` builds neither).
The aarch64 libraries fly Scenario 1 under qemu in `cargo xtask aarch64test` (part of
`cargo xtask test`).
"""

from __future__ import annotations

import re
import shutil
import struct
import subprocess
import zipfile
from pathlib import Path

import pytest

from quadftc_sim.harness import FMU_DIR

IDS = ["quadftc", "quadplant", "fmi2testmodel"]
GLIBC_FLOOR = (2, 17)
SHT_GNU_VERNEED = 0x6FFFFFFE
EM_X86_64, EM_AARCH64 = 62, 183
MACHINE = {"linux64": EM_X86_64, "x86_64-linux": EM_X86_64, "aarch64-linux": EM_AARCH64}


def fmu_path(rel: str) -> Path:
    p = FMU_DIR / rel
    if not p.exists():
        pytest.skip(f"{p} does not exist: run `cargo xtask fmu` first")
    return p


def libraries(fmu: Path) -> dict[str, bytes]:
    """binaries/<platform>/<id>.so -> its bytes."""
    with zipfile.ZipFile(fmu) as z:
        return {n: z.read(n) for n in z.namelist() if n.startswith("binaries/") and n.endswith(".so")}


def elf_machine(elf: bytes) -> int:
    assert elf[:4] == b"\x7fELF" and elf[4] == 2 and elf[5] == 1, "not a 64-bit little-endian ELF file"
    return struct.unpack_from("<H", elf, 18)[0]


def version_needs(elf: bytes) -> dict[str, set[str]]:
    """The versions a library needs, by library (.gnu.version_r: Elf64_Verneed, Elf64_Vernaux)."""
    shoff, = struct.unpack_from("<Q", elf, 0x28)
    shentsize, shnum = struct.unpack_from("<HH", elf, 0x3A)
    sections = [struct.unpack_from("<IIQQQQIIQQ", elf, shoff + i * shentsize) for i in range(shnum)]
    needs: dict[str, set[str]] = {}
    for _name, sh_type, _f, _a, off, _size, link, info, _al, _es in sections:
        if sh_type != SHT_GNU_VERNEED:
            continue
        stroff = sections[link][4]

        def string(i: int) -> str:
            return elf[stroff + i : elf.index(b"\0", stroff + i)].decode()

        vn = off
        for _ in range(info):  # sh_info: the number of Verneed entries
            _ver, cnt, file, aux, nxt = struct.unpack_from("<HHIII", elf, vn)
            names = needs.setdefault(string(file), set())
            va = vn + aux
            for _ in range(cnt):
                _hash, _flags, _other, name, vnext = struct.unpack_from("<IHHII", elf, va)
                names.add(string(name))
                va += vnext
            vn += nxt
    return needs


def glibc_versions(needs: dict[str, set[str]]) -> list[tuple[int, ...]]:
    glibc = [v[6:] for vs in needs.values() for v in vs if re.fullmatch(r"GLIBC_[0-9.]+", v)]
    return sorted(tuple(int(x) for x in v.split(".")) for v in glibc)


def shipped() -> list[tuple[str, str, bytes]]:
    """(fmu, binaries/..., bytes) of every .so in the FMI 2.0 and FMI 3.0 FMUs."""
    out = []
    for rel in [f"{i}.fmu" for i in IDS] + [f"fmi3/{i}.fmu" for i in IDS]:
        out += [(rel, name, data) for name, data in libraries(fmu_path(rel)).items()]
    return out


def test_every_shipped_library_needs_at_most_glibc_2_17(tmp_path: Path):
    libs = shipped()
    assert len(libs) >= 6, [n for _, n, _ in libs]
    objdump = shutil.which("objdump")
    for fmu, name, data in libs:
        versions = glibc_versions(version_needs(data))
        # libc.so.6 is always needed (GLIBC_2.2.5 on x86_64, GLIBC_2.17 on aarch64): an empty
        # list would mean the section was not found, not that the floor holds.
        assert versions, f"{fmu}: {name}: no GLIBC_ version needed"
        assert versions[-1] <= GLIBC_FLOOR, f"{fmu}: {name} needs GLIBC_{'.'.join(map(str, versions[-1]))}"
        if objdump:
            so = tmp_path / "lib.so"
            so.write_bytes(data)
            text = subprocess.run([objdump, "-T", str(so)], capture_output=True, text=True).stdout
            seen = sorted({tuple(int(x) for x in v.split(".")) for v in re.findall(r"GLIBC_([0-9.]+)\)?\s", text)})
            if seen:  # an x86_64 objdump may not read an aarch64 file's symbols
                assert seen[-1] == versions[-1], f"{fmu}: {name}: objdump -T says {seen[-1]}, the parser {versions[-1]}"


def test_each_library_is_built_for_its_platform_folder():
    for fmu, name, data in shipped():
        platform = name.split("/")[1]
        assert elf_machine(data) == MACHINE[platform], f"{fmu}: {name} is built for machine {elf_machine(data)}"


def test_fmi3_fmus_carry_aarch64_linux_in_a_build_for_all_platforms():
    for i in IDS:
        names = set(libraries(fmu_path(f"fmi3/{i}.fmu")))
        with zipfile.ZipFile(fmu_path(f"fmi3/{i}.fmu")) as z:
            windows = f"binaries/x86_64-windows/{i}.dll" in z.namelist()
        assert f"binaries/x86_64-linux/{i}.so" in names
        if windows:
            assert f"binaries/aarch64-linux/{i}.so" in names, f"fmi3/{i}.fmu: {sorted(names)}"
        # FMI 2.0 has no name for aarch64: the FMI 2.0 FMUs carry only x86_64 Linux binaries.
        assert set(libraries(fmu_path(f"{i}.fmu"))) == {f"binaries/linux64/{i}.so"}


PE_TIMESTAMP = 315_532_800  # xtask/src/win64.rs: 1980-01-01, the zip entries' time


def test_windows_libraries_carry_a_fixed_time_stamp():
    """mingw's strip stamped each DLL with the time it ran: every rebuild of the same code gave
    an FMU of other bytes (and a campaign a new build id). The PE header's TimeDateStamp is fixed."""
    dlls = []
    for rel in [f"{i}.fmu" for i in IDS] + [f"fmi3/{i}.fmu" for i in IDS]:
        with zipfile.ZipFile(fmu_path(rel)) as z:
            dlls += [(rel, n, z.read(n)) for n in z.namelist() if n.endswith(".dll")]
    if not dlls:
        pytest.skip("no win64 binaries: built with --platform linux64")
    for fmu, name, pe in dlls:
        assert pe[:2] == b"MZ", f"{fmu}: {name} is not a PE file"
        header, = struct.unpack_from("<I", pe, 0x3C)
        assert pe[header:header + 4] == b"PE\0\0", f"{fmu}: {name}: no PE header"
        stamp, = struct.unpack_from("<I", pe, header + 8)
        assert stamp == PE_TIMESTAMP, f"{fmu}: {name} is stamped {stamp}"
