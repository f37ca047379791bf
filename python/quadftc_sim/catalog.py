"""The experiment catalogue (experiments/*.toml; the format is described at the top of
experiments/catalog.toml), resolved as driver/src/catalog.rs resolves it, and run in fmpy.

    from quadftc_sim.catalog import Catalog
    spec = Catalog.load().spec("scenario1_physical_mode2")
    trace = spec.run()                       # fmpy, through harness.CoSim
"""

from __future__ import annotations

import copy
import math
import tomllib
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path

from .harness import ROOT, CoSim, Slave, Trace, fmu_path

CATALOG_DIR = ROOT / "experiments"
REF_NAMES = ["x_ref", "y_ref", "z_ref", "x_ref_dot", "y_ref_dot", "z_ref_dot", "x_ref_ddot", "y_ref_ddot", "z_ref_ddot"]
WINDOWS = ["tilt_from", "settle", "horiz_window", "final_window", "yaw_window", "recovery_band", "lost_band",
           "stable_band", "runaway"]
_REF_FIELDS = {"hover": set(), "circle": {"radius", "period", "start"},
               "line": {"speed", "heading", "start", "accel"}, "step": {"at", "dx", "dy", "dz"}}
_ENTRY_KEYS = {"name", "description", "tags", "presets", "ctrl", "plant", "reference", "faults", "step", "stop",
               "metrics", "bounds"}


def reference_at(r: dict, t: float) -> list[float]:
    """(x, y, z, x', y', z', x'', y'', z'') at t: the same expressions, in the same order, as
    Reference::at in driver/src/catalog.rs, so both give the same bits."""
    z0, takeoff = r["z"], r["takeoff"]
    if takeoff > 0.0 and t < takeoff:
        s = min(max(t / takeoff, 0.0), 1.0)
        z = z0 * (3.0 * s * s - 2.0 * s * s * s)
        dz = z0 * (6.0 * s - 6.0 * s * s) / takeoff
        ddz = z0 * (6.0 - 12.0 * s) / (takeoff * takeoff)
    else:
        z, dz, ddz = z0, 0.0, 0.0
    out = [0.0, 0.0, z, 0.0, 0.0, dz, 0.0, 0.0, ddz]
    kind = r["type"]
    if kind == "circle" and t >= r["start"]:
        rr, w = r["radius"], 2.0 * math.pi / r["period"]
        tau = t - r["start"]
        sn, cs = math.sin(w * tau), math.cos(w * tau)
        out[0], out[1] = rr * sn, rr * (1.0 - cs)
        out[3], out[4] = rr * w * cs, rr * w * sn
        out[6], out[7] = -rr * w * w * sn, rr * w * w * cs
    elif kind == "line" and t >= r["start"]:
        v, accel = r["speed"], r["accel"]
        tau = t - r["start"]
        if tau < accel:
            s = tau / accel
            d = v * accel * (s * s * s - 0.5 * s * s * s * s)
            dd = v * (3.0 * s * s - 2.0 * s * s * s)
            ddd = v * (6.0 * s - 6.0 * s * s) / accel
        else:
            d, dd, ddd = 0.5 * v * accel + v * (tau - accel), v, 0.0
        h = math.radians(r["heading"])
        hs, hc = math.sin(h), math.cos(h)
        out[0], out[1], out[3], out[4], out[6], out[7] = hc * d, hs * d, hc * dd, hs * dd, hc * ddd, hs * ddd
    elif kind == "step" and t >= r["at"]:
        out[0] += r["dx"]
        out[1] += r["dy"]
        out[2] += r["dz"]
    return out


def offsets_at(o: dict, t: float) -> tuple[float, float]:
    """Section 4.1's additive losses at the absolute time t."""
    a = o["w2"] * math.sin(2.0 * math.pi * t / o["period"])
    return o["b"] * o["w1"] * o["w1"], o["b"] * (a * a)


@dataclass
class Spec:
    """An experiment with its presets, named reference, scheduled fault and windows resolved."""
    name: str
    ctrl: dict
    plant: dict
    reference: dict
    faults: list
    step: float
    stop: float
    windows: dict
    bounds: dict = field(default_factory=dict)
    description: str = ""
    tags: list = field(default_factory=list)

    def fault_time(self) -> float | None:
        return min((f["time"] for f in self.faults), default=None)

    def rotor(self) -> int | None:
        losses = sorted((f for f in self.faults if f.get("rotor", 0) > 0), key=lambda f: f["time"])
        return losses[0]["rotor"] if losses else None

    def ctrl_flag(self, name: str) -> bool:
        return self.ctrl.get(name) in (True, 1)

    def params(self) -> dict:
        p = {("ctrl", k): v for k, v in self.ctrl.items()}
        p.update({("plant", k): v for k, v in self.plant.items()})
        return p

    def script(self, t: float) -> list:
        out = [("ctrl", n, x) for n, x in zip(REF_NAMES, reference_at(self.reference, t))]
        for f in self.faults:
            if t < f["time"] - 1e-9:
                continue
            if "offsets" in f:
                o1, o2 = offsets_at(f["offsets"], t)
                out += [("plant", "F_offset_1", o1), ("plant", "F_offset_2", o2)]
            elif f.get("via", "input") == "input":
                out.append(("plant", f"loss_{f['rotor']}", f["loss"]))
        return out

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
        return sim.run(self.stop, self.step, self.params(), self.script)


class Catalog:
    def __init__(self, texts: list[tuple[str, str]]):
        self.defaults, self.presets, self.references, self.entries = None, {}, {}, []
        for name, text in texts:
            d = tomllib.loads(text)
            unknown = set(d) - {"defaults", "presets", "references", "experiment"}
            if unknown:
                raise ValueError(f"{name}: unknown tables {sorted(unknown)}")
            if "defaults" in d:
                if self.defaults is not None:
                    raise ValueError(f"{name}: [defaults] given twice")
                self.defaults = d["defaults"]
            for table, into in (("presets", self.presets), ("references", self.references)):
                for k, v in d.get(table, {}).items():
                    if k in into:
                        raise ValueError(f"{name}: {table} {k} defined twice")
                    into[k] = v
            self.entries += d.get("experiment", [])
        if self.defaults is None:
            raise ValueError("the catalogue has no [defaults]")
        names = [e["name"] for e in self.entries]
        if len(set(names)) != len(names):
            raise ValueError("an experiment is defined twice")
        for e in self.entries:
            self.resolve(e)

    @classmethod
    def load(cls, directory: Path | str | None = None) -> Catalog:
        return _load(str(directory or CATALOG_DIR))

    def entry(self, name: str) -> dict:
        for e in self.entries:
            if e["name"] == name:
                return copy.deepcopy(e)
        raise KeyError(f"no experiment named {name}")

    def spec(self, name: str) -> Spec:
        return self.resolve(self.entry(name))

    def specs(self, tag: str | None = None) -> list[Spec]:
        return [s for s in map(self.resolve, self.entries) if tag is None or tag in s.tags]

    def resolve(self, e: dict) -> Spec:
        """Presets in order, then the entry's own parameters; the scheduled fault as plant
        parameters; the metric windows over the defaults (as Catalog::resolve in Rust)."""
        n = e.get("name", "?")
        if set(e) - _ENTRY_KEYS:
            raise ValueError(f"{n}: unknown keys {sorted(set(e) - _ENTRY_KEYS)}")
        ctrl, plant = {}, {}
        for p in e.get("presets", []):
            if p not in self.presets:
                raise ValueError(f"{n}: no preset named {p}")
            ctrl.update(self.presets[p].get("ctrl", {}))
            plant.update(self.presets[p].get("plant", {}))
        ctrl.update(e.get("ctrl", {}))
        plant.update(e.get("plant", {}))
        ref = e["reference"]
        if isinstance(ref, str):
            if ref not in self.references:
                raise ValueError(f"{n}: no reference named {ref}")
            ref = self.references[ref]
        ref = dict(ref)
        if set(ref) != {"type", "z", "takeoff"} | _REF_FIELDS.get(ref.get("type"), {"?"}):
            raise ValueError(f"{n}: a reference of type {ref.get('type')} has other fields: {ref}")
        faults = [dict(f) for f in e.get("faults", [])]
        scheduled = 0
        for f in faults:
            offsets = "offsets" in f
            if not (offsets and f.get("rotor", 0) == 0 or not offsets and f.get("rotor") in (1, 2, 3, 4)
                    and 0.0 < f.get("loss", 0.0) <= 1.0):
                raise ValueError(f"{n}: a fault is a loss of rotor 1..4 in (0, 1] or offsets: {f}")
            if f.get("via", "input") == "schedule":
                if offsets or scheduled:
                    raise ValueError(f"{n}: the plant schedules one rotor loss only")
                scheduled += 1
                plant.update(fault_rotor=int(f["rotor"]), fault_time=float(f["time"]), fault_loss=float(f["loss"]))
        windows = dict(self.defaults["metrics"])
        for k, v in e.get("metrics", {}).items():
            if k not in windows:
                raise ValueError(f"{n}: unknown metric window {k}")
            windows[k] = v
        if sorted(windows) != sorted(WINDOWS):
            raise ValueError(f"the metric windows are {WINDOWS}")
        step = e.get("step", self.defaults["step"])
        if not (step > 0 and e["stop"] > 0):
            raise ValueError(f"{n}: step and stop must be positive")
        return Spec(name=n, ctrl=ctrl, plant=plant, reference=ref, faults=faults, step=float(step),
                    stop=float(e["stop"]), windows=windows, bounds=dict(e.get("bounds", {})),
                    description=e.get("description", ""), tags=list(e.get("tags", [])))


@lru_cache(maxsize=8)
def _load(directory: str) -> Catalog:
    paths = sorted(Path(directory).glob("*.toml"))
    return Catalog([(str(p), p.read_text()) for p in paths])
