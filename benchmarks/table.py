"""Prints the median of every criterion benchmark as a markdown table (cargo xtask bench)."""
import json
import platform
import sys
from pathlib import Path

root = Path(sys.argv[1] if len(sys.argv) > 1 else "target/criterion")
TARGETS = {"controller_tick": 1e-6, "plant_step_1ms": 1e-6, "scenario1_native": 0.2,
           # a planned tick of the transition (control::plan) has to fit in the tick period Ts
           "controller_tick/mode2_spin_planned": 1e-3}
rows = []
for est in sorted(root.glob("*/*/new/estimates.json")):
    group, name = est.parts[-4], est.parts[-3]
    rows.append((group, name, json.loads(est.read_text())["median"]["point_estimate"] * 1e-9))
floor = next((t for g, n, t in rows if g == "fmi2DoStep_abi" and n == "fmi2testmodel"), None)
cpu = next((l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")), platform.processor())
print(f"CPU: {cpu}\n")
print("| benchmark | median | target | ratio to the FMI floor |")
print("|---|---|---|---|")
for g, n, t in rows:
    unit = f"{t * 1e3:.1f} ms" if t > 1e-3 else f"{t * 1e6:.0f} us" if t > 1e-5 else f"{t * 1e9:.0f} ns"
    target = TARGETS.get(f"{g}/{n}", TARGETS.get(g))
    tgt = "-" if target is None else (f"<= {target * 1e3:.0f} ms" if target >= 1e-3 else f"<= {target * 1e9:.0f} ns") + (" met" if t <= target else " **missed**")
    ratio = f"{t / floor:.1f}x" if floor and g == "fmi2DoStep_abi" else "-"
    print(f"| {g}/{n} | {unit} | {tgt} | {ratio} |")
