"""What a user's wrong wiring or first inputs look like to the controller (issue: plausibility
warnings): each cause gets one warning naming the variable, its value and the likely cause, and
the step that logged it returns fmi2Warning (FMI 2.0, section 2.1.3; every other step fmi2OK).
Also a raw reference step, typed as a user types it, raises no flag."""
import math

import pytest

from quadftc_sim.harness import Slave, fmu_path

MEAS = ["phi", "theta", "psi", "phi_dot", "theta_dot", "psi_dot", "x", "y", "z", "x_dot", "y_dot", "z_dot",
        "p", "q", "r"]
PHYSICAL = {"ftc_mode": 2, "thrust_limits": True, "F_max": 3.985}


def fly(secs, h=1e-3, wire=lambda m: m, ctrl=None, plant=None, refs=lambda t: {"z_ref": 1.0}, set_inputs=True,
        extent=None, statuses=None):
    """The pair in the physical setting from hover at 1 m, the plant's outputs passed to the
    controller through `wire` (a dict of the measurements in, the dict the controller gets
    out); returns the controller's warnings and the last failed_rotor and z. `extent`: a dict
    that gets the largest |x|, |y| and |z - 1| of the flight; `statuses`: a list that gets the
    status of each of the controller's doSteps."""
    c, p = Slave(fmu_path("quadftc")), Slave(fmu_path("quadplant"))
    try:
        for k, v in (PHYSICAL | (ctrl or {})).items():
            c.set(k, v)
        for k, v in ({"model": 2, "thrust_limits": True, "F_max": 3.985, "z0": 1.0} | (plant or {})).items():
            p.set(k, v)
        for s in (p, c):
            s.call("setupExperiment", startTime=0.0, stopTime=secs)
            s.call("enterInitializationMode")
        p.call("exitInitializationMode")

        def exchange(t):
            m = wire({n: p.get(n) for n in MEAS})
            for n, v in (m | refs(t)).items():
                c.set(n, v)

        if set_inputs:
            exchange(0.0)
        c.call("exitInitializationMode")
        n = int(round(secs / h))
        for k in range(n):
            t = k * h
            if set_inputs or k > 0:
                exchange(t)
            for i in range(1, 5):
                p.set(f"F_cmd_{i}", c.get(f"F_cmd_{i}"))
            # (fmpy's doStep drops the status; its fmi2DoStep wrapper returns it)
            status = c.fmu.fmi2DoStep(c.fmu.component, t, h, 1)
            if statuses is not None:
                statuses.append(status)
            p.call("doStep", t, h)
            if extent is not None:
                for n, v in (("x", p.get("x")), ("y", p.get("y")), ("z", p.get("z") - 1.0)):
                    extent[n] = max(extent.get(n, 0.0), abs(v))
        # (fmpy's logger proxy is one for the process: the lines may be in either list)
        warnings = [m for s in (c, p) for status, _, m in s.log if status == 1 and "quadplant" not in m]
        return warnings, c.get("failed_rotor"), p.get("z")
    finally:
        c.free()
        p.free()


def one(warnings, *words):
    hits = [w for w in warnings if all(x in w for x in words)]
    assert len(hits) == 1, f"expected one warning with {words}, got {warnings}"
    return hits[0]


def test_a_consistent_pair_warns_nothing():
    statuses = []
    warnings, failed, z = fly(3.0, statuses=statuses)
    assert warnings == [] and failed == 0 and abs(z - 1.0) < 0.01
    assert set(statuses) == {0}  # fmi2OK


def test_angles_in_degrees():
    deg = lambda m: m | {n: math.degrees(m[n]) for n in ("phi", "theta", "psi")}
    warnings, failed, _ = fly(2.0, wire=deg, refs=lambda t: {"z_ref": 1.0, "x_ref": 0.3 if t > 0.5 else 0.0})
    w = one(warnings, "phi, theta", "degrees")
    assert "fmi2DoStep" in w
    # and the diagnosis does not take what follows for a rotor failure
    assert failed == 0, warnings


@pytest.mark.parametrize("names,words", [(("phi_dot", "theta_dot", "psi_dot", "p", "q", "r"), ("phi, theta", "degrees")),
                                         (("phi_dot", "theta_dot", "psi_dot"), ("phi, theta", "degrees")),
                                         (("p", "q", "r"), ("p, q", "degrees per second"))])
def test_rates_in_degrees_per_second(names, words):
    # Euler rates in deg/s (the angles in rad) made the attitude law's rate feedback 57 times too
    # strong: a rotor was flagged 0.12 s into an x_ref step, with no warning, and p q r in deg/s
    # too crashed; p q r alone in deg/s went unnoticed. Now one warning within 0.1 s of the step
    # and no flag.
    deg = lambda m: m | {n: math.degrees(m[n]) for n in names}
    ext = {}
    warnings, failed, _ = fly(3.0, wire=deg, refs=lambda t: {"z_ref": 1.0, "x_ref": 1.0 if t >= 1.0 else 0.0},
                              extent=ext)
    w = one(warnings, *words)
    at = float(w.split(" at ")[1].split(" s after")[0])
    assert 1.0 < at < 1.1, w
    assert failed == 0 and len(warnings) == 1, warnings


def test_a_heading_in_degrees():
    # psi in degrees (the rest in rad): a turn reads 57 times its rate's integral; it was not
    # checked (only roll and pitch were). The yaw loop, 57 times too strong, turns slowly: a
    # window sees a turn of 0.1 (degrees) 0.43 s after the step.
    deg = lambda m: m | {"psi": math.degrees(m["psi"])}
    warnings, failed, _ = fly(3.0, wire=deg, refs=lambda t: {"z_ref": 1.0, "psi_ref": 0.5 if t >= 1.0 else 0.0})
    w = one(warnings, "phi, theta, psi", "degrees")
    assert 1.0 < float(w.split(" at ")[1].split(" s after")[0]) < 1.5, w
    assert failed == 0, warnings


def test_a_heading_wrapped_at_pi_flies_as_the_continuous_one():
    # Most simulators wrap yaw into (-pi, pi]: the controller reads a jump of 2 pi at each wrap.
    # Held at psi_ref = pi with sensor noise the heading wraps back and forth: that flight is the
    # one with a continuous heading (to rounding), with no warning.
    wrap = lambda a: (a + math.pi) % (2 * math.pi) - math.pi
    noise = {"noise_angle": 2e-4, "noise_rate": 2e-3, "noise_pos": 1e-3, "noise_vel": 2e-3, "seed": 3}
    runs = {}
    for name, wire in (("continuous", lambda m: m), ("wrapped", lambda m: m | {"psi": wrap(m["psi"])})):
        ext, seen = {}, []
        tap = lambda m, wire=wire, seen=seen: (seen.append(m["psi"]), wire(m))[1]
        warnings, failed, z = fly(8.0, wire=tap, plant=noise, extent=ext,
                                  refs=lambda t: {"z_ref": 1.0, "psi_ref": math.pi if t >= 0.5 else 0.0})
        runs[name] = (warnings, failed, ext, seen)
    (w_c, f_c, ext_c, psi_c), (w_w, f_w, ext_w, psi_w) = runs["continuous"], runs["wrapped"]
    assert w_c == w_w == [] and f_c == f_w == 0, (w_c, w_w)
    # (the plant's own heading crossed pi: the wrapped wiring did wrap)
    assert max(psi_c) > math.pi > min(psi_c[-500:]), max(psi_c)
    assert all(abs(ext_w[k] - ext_c[k]) < 1e-6 for k in ext_c), (ext_c, ext_w)
    assert abs(psi_w[-1] - psi_c[-1]) < 1e-6


def test_a_heading_is_turned_the_short_way():
    # psi_ref = 3 pi / 2 typed from 0 is a turn of -pi / 2, not of 3 pi / 2
    seen = []
    tap = lambda m: (seen.append(m["psi"]), m)[1]
    warnings, failed, _ = fly(6.0, wire=tap, refs=lambda t: {"z_ref": 1.0, "psi_ref": 1.5 * math.pi if t >= 0.5 else 0.0})
    assert warnings == [] and failed == 0
    assert abs(seen[-1] + 0.5 * math.pi) < 0.01 and max(seen) < 0.01, (seen[-1], max(seen))


def test_altitude_positive_down():
    down = lambda m: m | {"z": -m["z"], "z_dot": -m["z_dot"]}
    warnings, _, _ = fly(2.0, wire=down)
    one(warnings, "z, z_dot", "positive down")


def test_body_rates_left_unconnected():
    unconnected = lambda m: m | {"p": 0.0, "q": 0.0, "r": 0.0}
    warnings, _, _ = fly(2.0, wire=unconnected, refs=lambda t: {"z_ref": 1.0, "x_ref": 0.5 if t > 0.2 else 0.0})
    one(warnings, "p, q, r", "connected")


def test_inputs_never_set_before_the_first_step():
    statuses = []
    warnings, _, _ = fly(0.01, set_inputs=False, statuses=statuses)
    one(warnings, "no input was set before the first step")
    # the step that warned returns fmi2Warning (1), the others fmi2OK
    assert statuses == [1] + [0] * 9


def test_inputs_left_unconnected_are_named():
    # a partial connection (the angles forgotten) flew on zeros with no warning: now one, naming
    # them, on the first step (which returns fmi2Warning)
    statuses = []
    partial = lambda m: {k: v for k, v in m.items() if k not in ("phi", "theta", "psi")}
    warnings, _, _ = fly(0.01, wire=partial, statuses=statuses)
    w = one(warnings, "phi, theta, psi were never set before the first step")
    assert "fmi2DoStep" in w and statuses == [1] + [0] * 9, (w, statuses)
    # p q r unconnected where the controller derives them (body_rates_source = euler): nothing
    no_rates = lambda m: {k: v for k, v in m.items() if k not in ("p", "q", "r")}
    warnings, _, _ = fly(0.01, wire=no_rates, ctrl={"body_rates_source": 1})
    assert warnings == [], warnings
    one(fly(0.01, wire=no_rates)[0], "p, q, r were never set")


def test_a_communication_step_beyond_the_tested_range():
    statuses = []
    warnings, _, _ = fly(0.2, h=0.05, statuses=statuses)
    assert statuses == [1, 0, 0, 0]
    w = one(warnings, "communication step h = 0.05 s", "beyond the tested range")
    assert "0.02" in w


@pytest.mark.parametrize("name,value,unit,of,h", [("x_ref_dot", 50.0, "m/s", "x_ref", 1e-3),
                                                  ("y_ref_dot", -3.0, "m/s", "y_ref", 20e-3),
                                                  ("z_ref_ddot", 5.0, "m/s2", "z_ref_dot", 1e-3)])
def test_a_feed_forward_its_reference_does_not_follow(name, value, unit, of, h):
    # typed as if it were a command of its own, the reference held: the vehicle ran away (x_ref_dot
    # = 50 m/s flew it 800 m in 30 s, z_ref_ddot = 5 m/s2 climbed it to 1270 m); now, after 0.25 s,
    # it is not flown, with one warning, and the vehicle comes back to its reference
    ext = {}
    warnings, failed, z = fly(6.0, h=h, refs=lambda t: {"z_ref": 1.0} | ({name: value} if t >= 1.0 else {}),
                              extent=ext)
    w = one(warnings, f"{name} = {value:g} {unit}", f"{of} has not moved for 0.25 s", "not flown")
    assert "  " not in w, w
    assert "fmi2DoStep" in w or "fmi2GetReal" in w, w
    assert f"(the vehicle holds {name[0]}_ref)" in w, w
    # (flown for 0.25 s, as a generator's held outputs need; then the vehicle comes back)
    assert failed == 0 and max(ext.values()) < 0.5, (ext, warnings)


@pytest.mark.parametrize("name,axis,most", [("z_ref_ddot", "z", 5.0), ("x_ref_ddot", "x", 10.0)])
def test_an_acceleration_beyond_the_rotors_reach_typed_alone(name, axis, most):
    # 10 g typed with the reference held: flown for 0.25 s at the most the rotors give, then not
    # at all (z_ref_ddot = 100 climbed 160 m before it came back, when it was flown as typed)
    ext = {}
    warnings, failed, z = fly(12.0, refs=lambda t: {"z_ref": 1.0} | ({name: 100.0} if t >= 1.0 else {}), extent=ext)
    one(warnings, f"{name} = 100 m/s2", "not flown")
    assert failed == 0 and ext[axis] < most, (ext, warnings)
    assert abs(z - 1.0) < 0.05, z


def test_f_max_below_hover_thrust_is_an_error_at_initialization():
    c = Slave(fmu_path("quadftc"))
    try:
        c.set("F_max", 1.0)
        c.call("setupExperiment", startTime=0.0, stopTime=1.0)
        c.call("enterInitializationMode")
        with pytest.raises(Exception):
            c.call("exitInitializationMode")
        assert any("F_max = 1.0000 N is not above the hover thrust" in m for _, _, m in c.log), c.log
    finally:
        c.free()


@pytest.mark.parametrize("name,value", [("x_ref", 1.0), ("x_ref", -2.0), ("y_ref", 1.0), ("z_ref", 2.0),
                                        ("z_ref", 0.5), ("psi_ref", math.pi / 2), ("psi_ref", -math.pi)])
@pytest.mark.parametrize("h,lag", [(1e-3, 0.01), (2e-3, 0.0), (20e-3, 0.02)])
def test_a_raw_step_of_a_reference_raises_no_flag(name, value, h, lag):
    refs = lambda t: {"z_ref": 1.0} | ({name: value} if t >= 1.0 else {})
    warnings, failed, z = fly(5.0, h=h, plant={"motor_tau": lag}, refs=refs)
    assert failed == 0, warnings
    assert 0.3 < z < 2.5


def test_a_step_present_at_the_start_raises_no_flag():
    warnings, failed, _ = fly(3.0, ctrl={"motor_tau": 0.01}, plant={"motor_tau": 0.01},
                              refs=lambda t: {"z_ref": 1.0, "x_ref": 1.0})
    assert failed == 0, warnings


def test_inputs_never_set_give_no_full_thrust_as_the_first_command():
    c = Slave(fmu_path("quadftc"))
    try:
        for k, v in PHYSICAL.items():
            c.set(k, v)
        c.call("setupExperiment", startTime=0.0, stopTime=1.0)
        c.call("enterInitializationMode")
        c.call("exitInitializationMode")
        hover = 0.65 * 9.81 / 4
        for k in range(2):
            f = [c.get(f"F_cmd_{i}") for i in range(1, 5)]
            assert max(f) <= 1.01 * hover, f
            c.call("doStep", k * 0.001, 0.001)
    finally:
        c.free()
