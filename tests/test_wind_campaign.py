"""The cruise-in-wind experiments and campaign classes (docs/wind.md, "Rotor loss at cruise in
wind"): the catalogue's wind entries resolve and fly natively within their bounds; the wind
classes' case distribution; a tiny --wind campaign (and --healthy --wind) gives the table per
speed band and turbulence level; the cases of the campaigns without --wind are those they drew
before the wind classes existed (golden digests); the cruise thrust against docs/wind.md's
table; the demo's wind figure."""
import csv
import hashlib
import json
import math

import numpy as np
import pytest

from quadftc_sim import figures
from quadftc_sim.campaign import (controller_defaults, draw_cases, draw_healthy_cases, flight_references, noise_preset,
                                  run_campaign)
from quadftc_sim.catalog import Catalog
from quadftc_sim.harness import fmu_path
from quadftc_sim.native import load_trace, run_batch
from quadftc_sim.wind_campaign import (LEVELS, W20, WIND_FIELDS, cruise_airspeed, cruise_thrust, draw_wind_cases,
                                       gust_amplitude, shear_factor)

CAT = Catalog.load()
D = controller_defaults(fmu_path("quadftc"))
WIND = [e["name"] for e in CAT.entries if "wind" in e.get("tags", [])]


def digest(cases):
    return hashlib.sha256(json.dumps(cases, sort_keys=True).encode()).hexdigest()


def test_the_campaigns_without_wind_draw_the_cases_they_drew_before():
    # Digests of the first 50 cases recorded before the wind classes were added.
    assert digest(draw_cases(50, 1, D["m"], D["g"], True)) == \
        "0570284f72bb8798b6dd92b18c7c1c20abb80921be37bcdece522ab544dec903"
    assert digest(draw_cases(50, 3, D["m"], D["g"], True, vehicle_mass=(0.5, 3.0), vehicle=D["vehicle"],
                             raw_steps=False)) == "0d1d5707e82a3b95f95b92c19c95b25c2bfed56c342d7b44d5eae32802393dd0"
    assert digest(draw_healthy_cases(50, 2, D["m"], D["g"], True, noise_preset(), flight_references())) == \
        "63c8c3fda14edfc5dcd0a616b1302106a3b7e37afd1864b4cf3b1f2682c4e13b"


def test_the_wind_entries_cover_the_classes_and_fly_within_their_bounds(tmp_path):
    specs = {n: CAT.spec(n) for n in WIND}
    levels = {next((lv for lv in LEVELS if lv in CAT.entry(n)["presets"]), "none") for n in WIND}
    assert levels == set(LEVELS), levels
    assert any(s.plant.get("gust_amplitude", 0) > 0 and s.plant["gust_start"] == s.fault_time() for s in specs.values())
    assert any(s.plant.get("motor_tau_down", -1) == 2 * s.plant.get("motor_tau", 0) > 0 for s in specs.values())
    for s in specs.values():  # the drag on the plant and told to the controller
        assert s.plant["rotor_drag_x"] == s.ctrl["rotor_drag_x"] == 0.29, s.name
        assert s.plant["parasitic_drag_z"] == s.ctrl["parasitic_drag_z"] == 0.018, s.name
        assert s.fault_time() is None or s.fault_time() >= 4.0 + s.reference["accel"], s.name  # at cruise
    rows = run_batch([CAT.entry(n) for n in WIND], trace_dir=tmp_path)
    for n, r in zip(WIND, rows):
        assert r["status"] == "ok" and r["violations"] == [], (n, r)
    calm = load_trace(tmp_path / "cruise_8ms_calm.npy")
    sel = (calm.time > 11.0) & (calm.time < 13.9)  # at cruise, before the fault: still air
    assert np.all(np.abs(calm["airspeed"][sel] - 8.0) < 0.2)
    assert np.all(calm["wind_at_x"] == 0.0)
    light = load_trace(tmp_path / "cruise_8ms_light.npy")
    w = np.hypot(light["wind_at_x"], light["wind_at_y"])[light.time > 5.0]
    assert abs(w.mean() - W20["light"] * shear_factor(5.0)) < 2.0 and w.std() > 0.5


def test_the_wind_case_distribution():
    c = draw_wind_cases(4000, 1, D["m"], D["g"], True)
    speed = np.array([x["speed"] for x in c])
    assert speed.min() >= 0.0 and speed.max() <= 12.0 and abs(speed.mean() - 6.0) < 0.2
    heading = np.array([x["heading"] for x in c])
    assert heading.min() >= 0.0 and heading.max() < 360.0 and abs(heading.mean() - 180.0) < 6.0
    for lv in LEVELS:
        assert abs(np.mean([x["turbulence"] == lv for x in c]) - 0.25) < 0.03, lv
    assert abs(np.mean([x["gust"] for x in c]) - 0.5) < 0.03
    assert abs(np.mean([x["motor_tau_down"] > x["motor_tau"] for x in c]) - 0.5) < 0.03
    assert sorted({x["rotor"] for x in c}) == [1, 2, 3, 4]
    k = np.array([x["f_max_x_hover"] for x in c])
    assert k.min() >= 2.2 and k.max() <= 4.0
    for x in c[:200]:
        e = x["entry"]
        assert e["faults"] == [{"time": x["t_fault"], "rotor": x["rotor"], "loss": 1.0}]
        assert 10.0 <= x["t_fault"] <= 20.0 and 4.0 + e["reference"]["accel"] <= 10.0  # cruise reached by 10 s
        assert e["stop"] == x["t_fault"] + 20.0 and e["reference"]["speed"] == x["speed"]
        assert {"physical", "drag", "cruise"} <= set(e["presets"])
        assert (x["turbulence"] in e["presets"]) == (x["turbulence"] != "none")
        if x["gust"]:
            assert e["plant"]["gust_start"] == x["t_fault"]
            assert e["plant"]["gust_amplitude"] == gust_amplitude(x["turbulence"])
        assert x["airspeed"] == cruise_airspeed(x["speed"], x["heading"], x["turbulence"], x["wind_from"])
    h = draw_wind_cases(50, 1, D["m"], D["g"], True, healthy=True)
    assert all("faults" not in x["entry"] and x["entry"]["bounds"] == {"false_alarm": False} for x in h)
    assert digest(h) != digest(c[:50])  # a stream of its own
    assert digest(draw_wind_cases(50, 1, D["m"], D["g"], True)) == digest(c[:50])  # reproducible


def test_the_cruise_thrust_is_docs_winds_table():
    w = D["m"] * D["g"]
    for v, ratio in ((4.0, 1.06), (8.0, 1.29), (12.0, 1.71)):
        assert abs(cruise_thrust(v, D["m"], D["g"], 0.01) / w - ratio) < 0.006, v
    assert cruise_thrust(0.0, D["m"], D["g"], 0.01) == pytest.approx(w, abs=1e-12)
    assert gust_amplitude("moderate") == pytest.approx(3.0, abs=0.01)
    assert shear_factor(5.0) == pytest.approx(0.96, abs=0.005)


@pytest.mark.parametrize("healthy", [False, True])
def test_a_tiny_wind_campaign_gives_the_table_per_speed_band_and_turbulence_level(tmp_path, healthy):
    s = run_campaign(8, 11, tmp_path, workers=1, progress=False, wind=True, healthy=healthy)
    with open(tmp_path / "results.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    assert [int(r["id"]) for r in rows] == list(range(8)) and list(rows[0]) == WIND_FIELDS
    assert all(r["status"] == "ok" for r in rows), rows
    t = s["survival_table"]
    assert list(t) == ["[0, 4) m/s", "[4, 8) m/s", "[8, 12) m/s"] and all(list(v) == LEVELS for v in t.values())
    assert sum(c["n"] for v in t.values() for c in v.values()) == 8
    for b, v in t.items():  # each cell counts its rows
        for lv, cell in v.items():
            sel = [r for r in rows if r["turbulence"] == lv and f"[{int(float(r['speed'])) // 4 * 4}," in b]
            assert cell["n"] == len(sel) and cell["k"] == sum(int(r["survived"]) for r in sel), (b, lv)
    assert s["false_alarms"] == sum(int(r["false_alarm"]) for r in rows)
    # the target class per spin-down lag: every feasible still-air or light cruise below 8 m/s once
    target = [r for r in rows if r["feasible"] == "1" and r["turbulence"] in ("none", "light") and float(r["speed"]) < 8]
    by = s["target_by_spin_down"]
    assert list(by)[0] == "[0, 20) ms" and sum(c["n"] for c in by.values()) == len(target)
    key = "false_alarm" if healthy else "survived"
    assert sum(c["k"] for c in by.values()) == sum(int(r[key]) for r in target)
    md = (tmp_path / "summary.md").read_text()
    assert "| speed | none | light | moderate | severe |" in md and "| [8, 12) m/s |" in md
    assert json.loads((tmp_path / "summary.json").read_text())["kind"] == ("healthy_wind" if healthy else "wind")
    assert (tmp_path / "campaign.png").stat().st_size > 10_000
    if not healthy:
        assert s["detection_rate"]["n"] == 8 and all(r["rotor"] in "1234" for r in rows)
        assert all(math.isfinite(v) for v in s["detection_time_ms"].values())


def test_the_demo_plots_the_wind_and_the_airspeed_of_a_wind_experiment(tmp_path, monkeypatch):
    name = "cruise_8ms_gust"
    [row] = run_batch([CAT.entry(name)], trace_dir=tmp_path)
    tr = load_trace(tmp_path / f"{name}.npy")
    cols = ["time"] + sorted(tr.cols)
    np.savetxt(tmp_path / f"{name}.csv", np.column_stack([tr.time] + [tr[c] for c in cols[1:]]), delimiter=",",
               header=",".join(cols), comments="")
    saved = {}
    real_save = figures.save

    def save(fig, path):
        saved[path.name] = fig
        real_save(fig, path)

    monkeypatch.setattr(figures, "save", save)
    monkeypatch.setattr("sys.argv", ["figures", str(tmp_path)])
    figures.main()
    fig = saved[f"{name}_wind.png"]
    labels = [[line.get_label() for line in a.get_lines()] for a in fig.axes]
    assert "airspeed |v - wind|" in labels[1] and "wind at the vehicle, x (world)" in labels[0]
    magnitude = next(line for line in fig.axes[0].get_lines() if line.get_label() == "its magnitude")
    assert max(magnitude.get_ydata()) == pytest.approx(3.0, abs=0.05)  # the gust's peak
    assert not figures.is_wind(CAT.spec("scenario1_physical_mode2"))
