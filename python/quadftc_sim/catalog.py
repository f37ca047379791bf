"""The experiment catalogue (experiments/*.toml; the format is described at the top of
experiments/catalog.toml) as the native driver resolves it, run in fmpy. Nothing here interprets
an experiment: `quadsim entries` gives the entries, `quadsim schedule` an experiment's concrete
schedule (the parameters of both FMUs, step, stop, and the scripted inputs at every
communication point), and harness.CoSim flies that schedule.

    from quadftc_sim.catalog import Catalog
    spec = Catalog.load().spec("scenario1_physical_mode2")
    trace = spec.run()                       # fmpy, through harness.CoSim
"""

from __future__ import annotations

import copy
import json
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path

import numpy as np

from .harness import CoSim, Slave, Trace, fmu_path
from .native import CATALOG_DIR, call, json_lines

__all__ = ["CATALOG_DIR", "REF_NAMES", "Catalog", "Spec"]

# The controller's reference inputs (its modelDescription's names).
REF_NAMES = ["x_ref", "y_ref", "z_ref", "x_ref_dot", "y_ref_dot", "z_ref_dot", "x_ref_ddot", "y_ref_ddot", "z_ref_ddot"]


@dataclass
class Spec:
    """An experiment as `quadsim schedule` resolves it (presets, named reference, scheduled fault
    and metric windows applied); `entry` is the catalogue entry it was resolved from, which is
    what quadsim is given back (for the inputs and the metrics): change entries, not specs."""
    name: str
    ctrl: dict
    plant: dict
    reference: dict
    faults: list
    step: float
    stop: float
    windows: dict
    entry: dict
    catalog: Catalog
    bounds: dict = field(default_factory=dict)
    description: str = ""
    tags: list = field(default_factory=list)
    first_fault: float | None = None
    first_rotor: int | None = None
    _schedule: dict | None = field(default=None, repr=False)

    @classmethod
    def of(cls, j: dict, entry: dict, catalog: Catalog) -> Spec:
        return cls(name=j["name"], ctrl=j["ctrl"], plant=j["plant"], reference=j["reference"], faults=j["faults"],
                   step=j["step"], stop=j["stop"], windows=j["windows"], entry=entry, catalog=catalog,
                   bounds=j["bounds"], description=j["description"], tags=j["tags"], first_fault=j["fault_time"],
                   first_rotor=j["rotor"])

    def fault_time(self) -> float | None:
        """The time of the first fault."""
        return self.first_fault

    def rotor(self) -> int | None:
        """The rotor of the first rotor loss."""
        return self.first_rotor

    def params(self) -> dict:
        p = {("ctrl", k): v for k, v in self.ctrl.items()}
        p.update({("plant", k): v for k, v in self.plant.items()})
        return p

    def schedule(self) -> dict:
        """`quadsim schedule --inputs` of the entry: "time" (every communication point) and
        "inputs" (side, name, first point "from", and "value" or "values" from there)."""
        if self._schedule is None:
            [j] = json_lines(self.catalog.call(["schedule", "--inputs", "-"], json.dumps(self.entry)))
            j["index"] = {t: k for k, t in enumerate(j["time"])}
            j["changes"] = _changes(j["inputs"])
            self._schedule = j
        return self._schedule

    def series(self, name: str) -> np.ndarray:
        """A scripted input at every communication point (NaN before it is first set)."""
        s = self.schedule()
        [i] = [i for i in s["inputs"] if i["name"] == name]
        out = np.full(len(s["time"]), np.nan)
        out[i["from"]:] = i["values"] if "values" in i else i["value"]
        return out

    def script(self, t: float) -> tuple:
        """The scripted inputs that take a value at the communication point t: ((side, name,
        value), ...), each at its first point and then where it changes (an FMU holds an input until
        it is set again, so the flight is the same as with every input set at every point, at a
        fraction of fmpy's calls)."""
        s = self.schedule()
        return s["changes"].get(s["index"][t], ())

    def run(self, ctrl_fmu: Path | None = None, plant_fmu: Path | None = None, record: list[str] | None = None,
            validate: bool = True, outputs_first: bool = False) -> Trace:
        """One fmpy co-simulation (the FMUs loaded for this run and freed after it);
        outputs_first: see harness.CoSim."""
        ctrl = Slave(ctrl_fmu or fmu_path("quadftc"), "quadftc", validate=validate)
        plant = Slave(plant_fmu or fmu_path("quadplant"), "quadplant", validate=validate)
        try:
            return self.run_on(CoSim(ctrl, plant, record, outputs_first))
        finally:
            ctrl.free()
            plant.free()

    def run_on(self, sim: CoSim) -> Trace:
        self.schedule()
        return sim.run(self.stop, self.step, self.params(), self.script)


class Catalog:
    """The catalogue files of `directory`, through `quadsim` (`binary`: another build of it)."""

    def __init__(self, directory: Path | str | None = None, binary: Path | None = None):
        self.directory, self.binary = Path(directory or CATALOG_DIR), binary
        self.entries = json_lines(self.call(["entries"]))

    def call(self, args: list[str], stdin: str = "") -> str:
        return call(args, stdin, catalog_dir=self.directory, binary=self.binary)

    @classmethod
    def load(cls, directory: Path | str | None = None, binary: Path | None = None) -> Catalog:
        return _load(str(directory or CATALOG_DIR), binary)

    def entry(self, name: str) -> dict:
        for e in self.entries:
            if e["name"] == name:
                return copy.deepcopy(e)
        raise KeyError(f"no experiment named {name}")

    def spec(self, name: str) -> Spec:
        return self.resolve(self.entry(name))

    def specs(self, tag: str | None = None) -> list[Spec]:
        specs = self.resolve_all(self.entries)
        return [s for s in specs if tag is None or tag in s.tags]

    def resolve(self, e: dict) -> Spec:
        [s] = self.resolve_all([e])
        return s

    def resolve_all(self, entries: list[dict]) -> list[Spec]:
        """The entries resolved by `quadsim schedule` (in one call); raises ValueError with
        quadsim's message for an entry it rejects."""
        lines = "".join(json.dumps(e) + "\n" for e in entries)
        out = json_lines(self.call(["schedule", "-"], lines))
        return [Spec.of(j, copy.deepcopy(e), self) for j, e in zip(out, entries)]


@lru_cache(maxsize=8)
def _load(directory: str, binary: Path | None) -> Catalog:
    return Catalog(directory, binary)


def _changes(inputs: list) -> dict:
    """{point: ((side, name, value), ...)}: each scripted input at its first point and where its
    value changes (tuples: a caller cannot change the schedule it is handed)."""
    out: dict = {}
    for i in inputs:
        key, first = (i["side"], i["name"]), i["from"]
        if "values" not in i:
            out.setdefault(first, []).append((*key, i["value"]))
            continue
        v = np.asarray(i["values"], dtype=float)
        for j in np.concatenate(([0], np.flatnonzero(v[1:] != v[:-1]) + 1)):
            out.setdefault(first + int(j), []).append((*key, i["values"][j]))
    return {k: tuple(v) for k, v in out.items()}
