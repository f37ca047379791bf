#!/usr/bin/env python3
"""Checks that a refactor leaves the flights unchanged to the bit.

    python3 scripts/same_flights.py record DIR      # this checkout's flights into DIR
    python3 scripts/same_flights.py compare A B     # two recordings, bit for bit
    python3 scripts/same_flights.py check REV       # REV's flights against this checkout's

A recording holds every demo experiment's trajectory CSV (`quadsim --out`, every column at every
communication point) and the first 1,000 rows of the fault campaign `--runs 1000 --seed 1`
(results.csv, rows sorted by case id). `compare A B` requires every column of A's trajectories
to be in B with the same digits at every point (columns only B has, new outputs, are listed and
not compared) and the campaign rows identical in every field of A's (fields only B has are
listed); it prints the first difference and exits 1. The campaign is recorded without its raw
reference steps (`--raw-steps no`) where the checkout has them.
`check REV` builds REV in a git worktree under target/same-flights/ and records both.

Recording needs the FMUs and the native driver built (`cargo xtask fmu --platform linux64`,
`cargo build --release -p quadsim`) and the project's venv (.venv, made by `cargo xtask demo`).
"""

import csv
import hashlib
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
RUNS = 1000


def sh(cmd, cwd, env=None):
    print("same_flights:", " ".join(map(str, cmd)), f"(in {cwd})", file=sys.stderr)
    subprocess.run(cmd, cwd=cwd, check=True, env=env)


def build(root: Path):
    sh(["cargo", "xtask", "fmu", "--platform", "linux64"], root)
    sh(["cargo", "build", "--quiet", "--release", "-p", "quadsim"], root)


def record(root: Path, out: Path):
    out.mkdir(parents=True, exist_ok=True)
    sh([root / "target/release/quadsim", "--fmu-dir", "target/fmu", "--out", out / "demo"], root)
    py = ROOT / ".venv/bin/python"
    camp = out / "campaign"
    if (camp / "results.csv").exists():
        (camp / "results.csv").unlink()
        (camp / "campaign.json").unlink(missing_ok=True)
    # The checkout's own Python package (the venv's editable install points at this one).
    env = dict(os.environ, PYTHONPATH=str(root / "python"))
    # The campaign's flights as they were before its raw reference steps (issue 31), where the
    # checkout has them: the recordings of builds on either side of them compare.
    raw = (root / "python/quadftc_sim/campaign.py").read_text()
    off = ["--raw-steps", "no"] if "--raw-steps" in raw else []
    sh([py, "-m", "quadftc_sim.campaign", "--runs", str(RUNS), "--seed", "1", "--out", camp, *off], root, env)


def campaign_rows(d: Path):
    with open(d / "campaign/results.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    return sorted(rows, key=lambda r: int(r["id"]))[:RUNS]


def digest(p: Path) -> str:
    return hashlib.sha256(p.read_bytes()).hexdigest()


def csv_difference(pa: Path, pb: Path, added: set) -> str | None:
    """None if the two trajectories agree in every column of the first (to the character);
    columns only the second has (new outputs) are collected in `added`, not compared."""
    with open(pa, newline="") as fa, open(pb, newline="") as fb:
        ra, rb = csv.reader(fa), csv.reader(fb)
        ha, hb = next(ra), next(rb)
        missing = [c for c in ha if c not in hb]
        if missing:
            return f"columns missing: {', '.join(missing)}"
        added.update(c for c in hb if c not in ha)
        idx = [hb.index(c) for c in ha]
        for n, (x, y) in enumerate(zip(ra, rb), start=2):
            y = [y[i] for i in idx]
            if x != y:
                k = next(i for i in range(len(x)) if x[i] != y[i])
                return f"differs at line {n}, column {ha[k]}: {x[k]} != {y[k]}"
        if next(ra, None) is not None or next(rb, None) is not None:
            return "different lengths"
    return None


def compare(a: Path, b: Path) -> int:
    bad = 0
    da, db = sorted((a / "demo").glob("*.csv")), sorted((b / "demo").glob("*.csv"))
    if [p.name for p in da] != [p.name for p in db]:
        print("demo experiments differ:", [p.name for p in da], [p.name for p in db])
        return 1
    added = set()
    for pa, pb in zip(da, db):
        if digest(pa) != digest(pb):
            why = csv_difference(pa, pb, added)
            if why:
                print(f"{pa.name}: {why}")
                bad += 1
    if added:
        print(f"outputs only in {b}, not compared: {', '.join(sorted(added))}")
    ra, rb = campaign_rows(a), campaign_rows(b)
    if len(ra) != len(rb):
        print(f"campaign: {len(ra)} rows against {len(rb)}")
        bad += 1
    # Every field of the first recording's rows; fields only the second has are listed.
    new_fields = sorted(set(rb[0]) - set(ra[0])) if ra and rb else []
    if new_fields:
        print(f"campaign fields only in {b}, not compared: {', '.join(new_fields)}")
    for x, y in zip(ra, rb):
        keys = [k for k in x if x.get(k) != y.get(k)]
        if keys:
            print(f"campaign case {x['id']}: {', '.join(f'{k} {x.get(k)!r} != {y.get(k)!r}' for k in keys)}")
            bad += 1
    n = len(da)
    print(f"{n} demo trajectories and {len(ra)} campaign rows compared: "
          + ("identical" if not bad else f"{bad} differences"))
    return 1 if bad else 0


def main(argv):
    if len(argv) == 2 and argv[0] == "record":
        record(ROOT, Path(argv[1]).resolve())
        return 0
    if len(argv) == 3 and argv[0] == "compare":
        return compare(Path(argv[1]), Path(argv[2]))
    if len(argv) == 2 and argv[0] == "check":
        base = ROOT / "target/same-flights/base"
        if base.exists():
            sh(["git", "worktree", "remove", "--force", base], ROOT)
        sh(["git", "worktree", "add", "--detach", base, argv[1]], ROOT)
        build(base)
        record(base, ROOT / "target/same-flights/before")
        build(ROOT)
        record(ROOT, ROOT / "target/same-flights/after")
        return compare(ROOT / "target/same-flights/before", ROOT / "target/same-flights/after")
    print(__doc__)
    return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
