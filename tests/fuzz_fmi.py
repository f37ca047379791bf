"""Raw ctypes access to a packaged FMU's 34 fmi2 functions, and a seeded call-sequence fuzzer.

The fuzzer keeps its own model of the FMI 2.0 co-simulation state machine (spec section 4.2.4)
and of the runtime's documented argument rules (README "FMI behaviour", fmi2/src/instance.rs:
MAX_TIME, MAX_STEP_SIZE, TC_REL_TOL), and checks every status: an illegal call or a bad
argument must give fmi2Error, a legal call with valid arguments fmi2OK (fmi2Discard for status
kinds that are not provided). It is run in subprocesses by test_fuzz_calls.py, so that a crash or
a hang fails the test instead of the test run:

    python tests/fuzz_fmi.py calls <fmu> <seed> <count>             # prints a JSON report
    python tests/fuzz_fmi.py forge <fmu> targeted|random <seed> <count>
"""

import ctypes as C
import json
import math
import random
import shutil
import struct
import sys
import tempfile
import weakref
import zipfile
import zlib
import xml.etree.ElementTree as ET
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
FMU_DIR = ROOT / "target" / "fmu"

OK, WARNING, DISCARD, ERROR, FATAL = 0, 1, 2, 3, 4
# A call succeeded: OK, or Warning when it logged a warning (FMI 2.0, section 2.1.3).
SUCCESS = (OK, WARNING)
MAX_TIME = 1e12
MAX_STEP_SIZE = 1e6
TC_REL_TOL = 1e-3

LOGGER = C.CFUNCTYPE(None, C.c_void_p, C.c_char_p, C.c_int, C.c_char_p, C.c_char_p, C.c_char_p)


class Callbacks(C.Structure):
    _fields_ = [("logger", LOGGER), ("allocateMemory", C.c_void_p), ("freeMemory", C.c_void_p),
                ("stepFinished", C.c_void_p), ("componentEnvironment", C.c_void_p)]


P = C.c_void_p
U = C.POINTER(C.c_uint)
SIGNATURES = {
    "fmi2GetTypesPlatform": (C.c_char_p, []),
    "fmi2GetVersion": (C.c_char_p, []),
    "fmi2SetDebugLogging": (C.c_int, [P, C.c_int, C.c_size_t, C.POINTER(C.c_char_p)]),
    "fmi2Instantiate": (P, [C.c_char_p, C.c_int, C.c_char_p, C.c_char_p, C.POINTER(Callbacks), C.c_int, C.c_int]),
    "fmi2FreeInstance": (None, [P]),
    "fmi2SetupExperiment": (C.c_int, [P, C.c_int, C.c_double, C.c_double, C.c_int, C.c_double]),
    "fmi2EnterInitializationMode": (C.c_int, [P]),
    "fmi2ExitInitializationMode": (C.c_int, [P]),
    "fmi2Terminate": (C.c_int, [P]),
    "fmi2Reset": (C.c_int, [P]),
    "fmi2GetReal": (C.c_int, [P, U, C.c_size_t, C.POINTER(C.c_double)]),
    "fmi2GetInteger": (C.c_int, [P, U, C.c_size_t, C.POINTER(C.c_int)]),
    "fmi2GetBoolean": (C.c_int, [P, U, C.c_size_t, C.POINTER(C.c_int)]),
    "fmi2GetString": (C.c_int, [P, U, C.c_size_t, C.POINTER(C.c_char_p)]),
    "fmi2SetReal": (C.c_int, [P, U, C.c_size_t, C.POINTER(C.c_double)]),
    "fmi2SetInteger": (C.c_int, [P, U, C.c_size_t, C.POINTER(C.c_int)]),
    "fmi2SetBoolean": (C.c_int, [P, U, C.c_size_t, C.POINTER(C.c_int)]),
    "fmi2SetString": (C.c_int, [P, U, C.c_size_t, C.POINTER(C.c_char_p)]),
    "fmi2GetFMUstate": (C.c_int, [P, C.POINTER(P)]),
    "fmi2SetFMUstate": (C.c_int, [P, P]),
    "fmi2FreeFMUstate": (C.c_int, [P, C.POINTER(P)]),
    "fmi2SerializedFMUstateSize": (C.c_int, [P, P, C.POINTER(C.c_size_t)]),
    "fmi2SerializeFMUstate": (C.c_int, [P, P, C.c_char_p, C.c_size_t]),
    "fmi2DeSerializeFMUstate": (C.c_int, [P, C.c_char_p, C.c_size_t, C.POINTER(P)]),
    "fmi2GetDirectionalDerivative": (C.c_int, [P, U, C.c_size_t, U, C.c_size_t, C.POINTER(C.c_double),
                                              C.POINTER(C.c_double)]),
    "fmi2SetRealInputDerivatives": (C.c_int, [P, U, C.c_size_t, C.POINTER(C.c_int), C.POINTER(C.c_double)]),
    "fmi2GetRealOutputDerivatives": (C.c_int, [P, U, C.c_size_t, C.POINTER(C.c_int), C.POINTER(C.c_double)]),
    "fmi2DoStep": (C.c_int, [P, C.c_double, C.c_double, C.c_int]),
    "fmi2CancelStep": (C.c_int, [P]),
    "fmi2GetStatus": (C.c_int, [P, C.c_int, C.POINTER(C.c_int)]),
    "fmi2GetRealStatus": (C.c_int, [P, C.c_int, C.POINTER(C.c_double)]),
    "fmi2GetIntegerStatus": (C.c_int, [P, C.c_int, C.POINTER(C.c_int)]),
    "fmi2GetBooleanStatus": (C.c_int, [P, C.c_int, C.POINTER(C.c_int)]),
    "fmi2GetStringStatus": (C.c_int, [P, C.c_int, C.POINTER(C.c_char_p)]),
}
assert len(SIGNATURES) == 34


def enumeration_ranges(md):
    """The (min, max) of each FMI 2.0 enumeration type: its items' values."""
    out = {}
    for st in md.iter("SimpleType"):
        items = [int(i.get("value")) for i in st.iter("Item")]
        if items:
            out[st.get("name")] = (str(min(items)), str(max(items)))
    return out


class Var:
    def __init__(self, index, sv, enums=None):
        self.index = index
        self.name = sv.get("name")
        self.vr = int(sv.get("valueReference"))
        self.causality = sv.get("causality", "local")
        self.variability = sv.get("variability", "continuous")
        t = [c for c in sv if c.tag in ("Real", "Integer", "Enumeration", "Boolean", "String")][0]
        # FMI 2.0 reads and writes an enumeration as an Integer, in its type's range.
        self.type = "Integer" if t.tag == "Enumeration" else t.tag
        self.start = t.get("start")
        self.min, self.max = t.get("min"), t.get("max")
        if t.tag == "Enumeration":
            lo, hi = (enums or {})[t.get("declaredType")]
            self.min, self.max = self.min or lo, self.max or hi
        self.initial = sv.get("initial") or self.default_initial()

    def default_initial(self):
        if self.causality in ("input", "independent"):
            return None
        if self.variability == "constant" or self.causality == "parameter":
            return "exact"
        return "calculated"

    def settable(self, state):
        """The runtime's rule (instance.rs not_settable), from FMI 2.0 section 2.2.7 and 4.2.4."""
        computed = ("output", "local", "calculatedParameter", "independent")
        if self.variability == "constant" or self.causality in computed:
            return False
        inp = self.causality == "input"
        if state == "instantiated":
            return inp or self.initial in ("exact", "approx")
        if state == "init":
            return inp or self.initial == "exact"
        if state == "stepComplete":
            return inp or (self.causality == "parameter" and self.variability == "tunable")
        return False

    def start_value(self):
        if self.type == "Real":
            return float(self.start) if self.start is not None else 0.0
        if self.type == "Integer":
            return int(self.start) if self.start is not None else 0
        if self.type == "Boolean":
            return self.start == "true"
        return self.start or ""


class Fmu:
    """One extracted FMU: its library, GUID and variables."""

    def __init__(self, name):
        self.name = name
        self.dir = Path(tempfile.mkdtemp(prefix=f"fuzz-{name}-"))
        # Removed with the object or at exit (the loaded library stays mapped after its file goes).
        weakref.finalize(self, shutil.rmtree, self.dir, True)
        with zipfile.ZipFile(FMU_DIR / f"{name}.fmu") as z:
            z.extractall(self.dir)
        md = ET.parse(self.dir / "modelDescription.xml").getroot()
        self.guid = md.get("guid").encode()
        self.identifier = md.find("CoSimulation").get("modelIdentifier")
        # The plant also declares Model Exchange (docs/model_exchange.md): fmuType 0 is its.
        self.model_exchange = md.find("ModelExchange") is not None
        # The plant provides directional derivatives (docs/model_exchange.md, "The Jacobian").
        self.directional = md.find("CoSimulation").get("providesDirectionalDerivative") == "true"
        enums = enumeration_ranges(md)
        self.vars = [Var(i + 1, sv, enums) for i, sv in enumerate(md.find("ModelVariables"))]
        self.by_type = {t: [v for v in self.vars if v.type == t] for t in ("Real", "Integer", "Boolean", "String")}
        self.categories = [c.get("name") for c in md.find("LogCategories")]
        self.outputs = [v for v in self.vars if v.causality == "output"]
        self.lib = C.CDLL(str(self.dir / "binaries" / "linux64" / f"{self.identifier}.so"))
        for fn, (res, args) in SIGNATURES.items():
            f = getattr(self.lib, fn)
            f.restype = res
            f.argtypes = args
        self.log = []
        self._logger = LOGGER(self._on_log)
        self.callbacks = Callbacks(self._logger, None, None, None, None)
        self.resource = (self.dir / "resources").as_uri().encode()

    def _on_log(self, env, name, status, category, fmt, arg):
        msg = arg if fmt == b"%s" else fmt
        self.log.append((status, (category or b"").decode(), (msg or b"").decode("utf-8", "replace")))

    def f(self, name):
        return getattr(self.lib, name)

    def instantiate(self, name=b"fuzz", guid=None, fmu_type=1, logging_on=0):
        return self.f("fmi2Instantiate")(name, fmu_type, self.guid if guid is None else guid, self.resource,
                                          C.byref(self.callbacks), 0, logging_on)

    def log_tail(self, n=4):
        return [m for _, _, m in self.log[-n:]]


def vr_array(vrs):
    return (C.c_uint * len(vrs))(*vrs)


# ---------------------------------------------------------------------------------------------
# The fuzzer

GET_ALLOWED = {"init", "stepComplete", "terminated", "error"}
STATE_FNS_ALLOWED = {"instantiated", "init", "stepComplete", "terminated", "error"}
STATUS_ALLOWED = {"stepComplete", "terminated"}
GARBAGE = 0x1234560  # never one of the instance's states: it must be looked up, not dereferenced


class Tracker:
    """The expected state of one instance."""

    def __init__(self):
        self.reset()
        self.states = {}  # handle -> (state, time, stop)

    def reset(self):
        self.state = "instantiated"
        self.time = 0.0
        self.stop = None


class Fuzzer:
    def __init__(self, fmu, seed):
        self.fmu = fmu
        self.rng = random.Random(seed)
        self.seed = seed
        self.failures = []
        self.calls = 0
        self.called = set()
        self.blobs = []  # serialized states of the current instance
        self.c = None
        self.t = None

    # -- bookkeeping ---------------------------------------------------------------------------

    def check(self, what, got, expected):
        self.calls += 1
        if got not in (expected if isinstance(expected, tuple) else (expected,)):
            self.failures.append({"seed": self.seed, "call": what, "expected": expected, "got": got,
                                  "state": self.t.state if self.t else None, "log": self.fmu.log_tail()})

    def result(self, status, ok_state=None):
        """Applies a status to the tracker: fmi2Error puts the instance in the error state."""
        if status == ERROR:
            self.t.state = "error"
        elif ok_state is not None:
            self.t.state = ok_state

    def call(self, fn, what, expected, *args, ok_state=None):
        self.called.add(fn)
        status = self.fmu.f(fn)(self.c, *args)
        self.check(what, status, expected)
        # Track what the FMU did, so one mismatch does not cascade.
        self.result(status, ok_state if status in SUCCESS else None)
        return status

    def new_instance(self):
        self.c = self.fmu.instantiate()
        self.called.add("fmi2Instantiate")
        self.calls += 1
        if not self.c:
            self.failures.append({"seed": self.seed, "call": "fmi2Instantiate", "got": "NULL",
                                  "log": self.fmu.log_tail()})
        self.t = Tracker()
        self.blobs = []

    def free_instance(self):
        self.fmu.f("fmi2FreeInstance")(self.c)
        self.called.add("fmi2FreeInstance")
        self.c = None

    # -- argument generators -------------------------------------------------------------------

    def real_value(self, v, good):
        if good:
            x = v.start_value()
            if self.rng.random() < 0.5:
                x *= 1 + self.rng.uniform(-0.01, 0.01)
            if v.min is not None:
                x = max(x, float(v.min))
            if v.max is not None:
                x = min(x, float(v.max))
            return x
        bad = [math.nan, math.inf, -math.inf]
        if v.max is not None:
            bad.append(float(v.max) + 1.0 + abs(float(v.max)))
        if v.min is not None:
            bad.append(float(v.min) - 1.0 - abs(float(v.min)))
        return self.rng.choice(bad)

    def pick(self, ty, k):
        pool = self.fmu.by_type[ty]
        return [self.rng.choice(pool) for _ in range(k)] if pool else []

    def bad_vr(self, ty):
        """An unknown value reference, or one of another type."""
        others = [v for v in self.fmu.vars if v.type != ty]
        if others and self.rng.random() < 0.5:
            return self.rng.choice(others).vr
        return max(v.vr for v in self.fmu.vars) + 1 + self.rng.randrange(1000)

    # -- operations ----------------------------------------------------------------------------

    def op_setup(self):
        r = self.rng.random()
        start = self.rng.choice([0.0, 0.0, self.rng.uniform(0, 100), 1e6])
        stop_defined = self.rng.random() < 0.5
        stop = start + self.rng.uniform(0.02, 1.0)
        tol_defined, tol = 0, 0.0
        valid = True
        if r < 0.04:
            start, valid = self.rng.choice([math.nan, math.inf, -math.inf, 2 * MAX_TIME, -2e12]), False
        elif r < 0.08:
            stop_defined, stop, valid = True, self.rng.choice([math.nan, start - 1.0, 2 * MAX_TIME]), False
        elif r < 0.1:
            tol_defined, tol, valid = 1, self.rng.choice([math.nan, -1.0]), False
        legal = self.t.state == "instantiated"
        st = self.call("fmi2SetupExperiment", f"SetupExperiment({start}, {stop_defined and stop})",
                       OK if legal and valid else ERROR, tol_defined, tol, start, int(stop_defined), stop)
        if st == OK:
            self.t.time = start
            self.t.stop = stop if stop_defined else None

    def op_enter(self):
        self.call("fmi2EnterInitializationMode", "EnterInitializationMode",
                  OK if self.t.state == "instantiated" else ERROR, ok_state="init")

    def op_exit(self):
        self.call("fmi2ExitInitializationMode", "ExitInitializationMode",
                  OK if self.t.state == "init" else ERROR, ok_state="stepComplete")

    def op_terminate(self):
        self.call("fmi2Terminate", "Terminate", OK if self.t.state == "stepComplete" else ERROR, ok_state="terminated")

    def op_reset(self):
        st = self.call("fmi2Reset", "Reset", OK)
        if st == OK:
            self.t.reset()

    def op_debug_logging(self):
        r = self.rng.random()
        if r < 0.3:
            cats, n, valid = None, 0, True
        elif r < 0.8:
            names = self.rng.sample(self.fmu.categories, self.rng.randint(1, len(self.fmu.categories)))
            cats, n, valid = (C.c_char_p * len(names))(*[s.encode() for s in names]), len(names), True
        elif r < 0.9:
            cats, n, valid = (C.c_char_p * 1)(b"noSuchCategory"), 1, False
        else:
            cats, n, valid = None, 2, False  # NULL array, n > 0
        self.call("fmi2SetDebugLogging", f"SetDebugLogging(n={n})", OK if valid else ERROR,
                  self.rng.randint(0, 1), n, cats)

    def op_get(self, ty=None):
        ty = ty or self.rng.choice(["Real", "Integer", "Boolean", "String"])
        vars_ = self.pick(ty, self.rng.randint(1, 4))
        vrs = [v.vr for v in vars_] or [self.bad_vr(ty)]  # no variable of this type: always an error
        n, valid = len(vrs), True
        arr = vr_array(vrs)
        ctype = {"Real": C.c_double, "Integer": C.c_int, "Boolean": C.c_int, "String": C.c_char_p}[ty]
        out = (ctype * n)()
        r = self.rng.random()
        if r < 0.03:
            arr, valid = None, False
        elif r < 0.06:
            out, valid = None, False
        elif r < 0.1 or not vars_:
            arr, valid = vr_array(vrs[:-1] + [self.bad_vr(ty)]), False
        legal = self.t.state in GET_ALLOWED
        self.call(f"fmi2Get{ty}", f"Get{ty}({vrs})", OK if legal and valid else ERROR, arr, n, out)

    def op_set(self, ty=None):
        ty = ty or self.rng.choice(["Real", "Integer", "Boolean", "String"])
        state = self.t.state
        pool = self.fmu.by_type[ty]
        if self.rng.random() < 0.8:
            pool = [v for v in pool if v.settable(state)]
        if not pool:
            vra = vr_array([self.bad_vr(ty)])
            arr = {"Real": C.c_double, "Integer": C.c_int, "Boolean": C.c_int, "String": C.c_char_p}[ty] * 1
            self.call(f"fmi2Set{ty}", f"Set{ty}(unknown or mistyped)", ERROR, vra, 1, arr())
            return
        vars_ = [self.rng.choice(pool) for _ in range(self.rng.randint(1, 3))]
        vrs = [v.vr for v in vars_]
        n = len(vrs)
        valid = all(v.settable(state) for v in vars_) and state in ("instantiated", "init", "stepComplete")
        bad_value = self.rng.random() < 0.06
        if ty == "Real":
            vals = [self.real_value(v, True) for v in vars_]
            if bad_value:
                k = self.rng.randrange(n)
                vals[k] = self.real_value(vars_[k], False)
            arr = (C.c_double * n)(*vals)
        elif ty == "Integer":
            vals = [v.start_value() for v in vars_]
            if bad_value:
                k = self.rng.randrange(n)
                v = vars_[k]
                if v.max is not None:
                    vals[k] = int(v.max) + 1
                elif v.min is not None:
                    vals[k] = int(v.min) - 1
                else:
                    bad_value = False
            arr = (C.c_int * n)(*vals)
        elif ty == "Boolean":
            vals = [self.rng.randint(0, 1) for _ in vars_]
            if bad_value:
                vals[self.rng.randrange(n)] = self.rng.choice([2, -1, 255])
            arr = (C.c_int * n)(*vals)
        else:
            vals = [v.start_value().encode() for v in vars_]
            if bad_value:
                vals[self.rng.randrange(n)] = None
            arr = (C.c_char_p * n)(*vals)
        valid = valid and not bad_value
        vra = vr_array(vrs)
        r = self.rng.random()
        if r < 0.02:
            vra, valid = None, False
        elif r < 0.04:
            arr, valid = None, False
        elif r < 0.06:
            vra, valid = vr_array(vrs[:-1] + [self.bad_vr(ty)]), False
        self.call(f"fmi2Set{ty}", f"Set{ty}({vrs}, {vals})", OK if valid else ERROR, vra, n, arr)

    def op_step(self):
        t = self.t
        h = self.rng.choice([1e-3, 1e-3, 5e-3, self.rng.uniform(1e-4, 0.02)])
        tc = t.time
        r = self.rng.random()
        if r < 0.02:
            tc = self.rng.choice([math.nan, math.inf, -math.inf, 2e12])
        elif r < 0.04:
            h = self.rng.choice([math.nan, math.inf, 0.0, -1e-3, -0.0, 2 * MAX_STEP_SIZE])
        elif r < 0.08:
            # A skipped, repeated or half step, and either side of the tolerance (relative to h).
            tc = t.time + self.rng.choice([0.5, -1.0, 2.0, 0.5 * TC_REL_TOL, -0.5 * TC_REL_TOL, 2 * TC_REL_TOL]) * h
        valid = (math.isfinite(tc) and abs(tc) <= MAX_TIME and math.isfinite(h) and 0 < h <= MAX_STEP_SIZE
                 and abs(tc - t.time) <= TC_REL_TOL * h)
        t1 = tc + h
        if valid and t.stop is not None and t1 > t.stop + 1e-9 * max(1.0, abs(t.stop)):
            valid = False
        # (a step that logged a warning returns fmi2Warning: quadftc's first, with no input set)
        st = self.call("fmi2DoStep", f"DoStep({tc}, {h}) at t = {t.time}",
                       SUCCESS if valid and t.state == "stepComplete" else ERROR, tc, h, 1)
        if st in SUCCESS:
            t.time = t1

    def op_get_state(self):
        t = self.t
        legal = t.state in STATE_FNS_ALLOWED
        r = self.rng.random()
        if r < 0.1:
            self.call("fmi2GetFMUstate", "GetFMUstate(NULL)", ERROR, None)
            return
        if r < 0.3 and t.states:
            h = self.rng.choice(list(t.states))
            p = P(h)
            what, valid = "GetFMUstate(overwrite)", True
        elif r < 0.35:
            p = P(GARBAGE)
            what, valid = "GetFMUstate(foreign)", False
        else:
            p = P(None)
            what, valid = "GetFMUstate(new)", True
        saved = (t.state, t.time, t.stop)
        st = self.call("fmi2GetFMUstate", what, OK if legal and valid else ERROR, C.byref(p))
        if st == OK:
            t.states[p.value] = saved

    def some_state(self):
        """A live state of the instance, NULL, or a pointer the instance never made."""
        r = self.rng.random()
        if self.t.states and r < 0.8:
            return self.rng.choice(list(self.t.states)), True
        return (None if r < 0.9 else GARBAGE), False

    def op_set_state(self):
        h, valid = self.some_state()
        legal = self.t.state in STATE_FNS_ALLOWED
        saved = self.t.states.get(h)
        st = self.call("fmi2SetFMUstate", f"SetFMUstate({h})", OK if legal and valid else ERROR, P(h))
        if st == OK:
            self.t.state, self.t.time, self.t.stop = saved

    def op_free_state(self):
        h, valid = self.some_state()
        legal = self.t.state in STATE_FNS_ALLOWED
        p = P(h)
        if h is None and self.rng.random() < 0.5:
            st = self.call("fmi2FreeFMUstate", "FreeFMUstate(NULL pointer)", OK if legal else ERROR, None)
            return
        # *state == NULL is ignored (FMI 2.0): OK like a valid state.
        st = self.call("fmi2FreeFMUstate", f"FreeFMUstate({h})", OK if legal and (valid or h is None) else ERROR,
                       C.byref(p))
        if st == OK and h is not None:
            self.t.states.pop(h, None)
            if p.value is not None:
                self.failures.append({"seed": self.seed, "call": "FreeFMUstate", "got": "state not set to NULL"})

    def op_serialize(self):
        h, valid = self.some_state()
        legal = self.t.state in STATE_FNS_ALLOWED
        size = C.c_size_t()
        size_ptr = None if self.rng.random() < 0.05 else C.byref(size)
        st = self.call("fmi2SerializedFMUstateSize", f"SerializedFMUstateSize({h})",
                       OK if legal and valid and size_ptr is not None else ERROR, P(h), size_ptr)
        if st != OK:
            return
        n = size.value
        short = self.rng.random() < 0.1
        buf = C.create_string_buffer(max(n - 1, 1) if short else n)
        null_buf = self.rng.random() < 0.05
        st = self.call("fmi2SerializeFMUstate", f"SerializeFMUstate({h}, {n})",
                       OK if self.t.state in STATE_FNS_ALLOWED and not short and not null_buf else ERROR,
                       P(h), None if null_buf else buf, len(buf) if not null_buf else n)
        if st == OK:
            self.blobs.append((buf.raw[:n], self.t.states[h]))

    def op_deserialize(self):
        legal = self.t.state in STATE_FNS_ALLOWED
        blob, saved = self.rng.choice(self.blobs) if self.blobs else (b"FMI2CSST not a state", None)
        valid = bool(self.blobs)
        r = self.rng.random()
        if r < 0.15:
            k = self.rng.randrange(len(blob))
            blob = blob[:k] + bytes([blob[k] ^ (1 << self.rng.randrange(8))]) + blob[k + 1:]
            valid = False
        elif r < 0.25:
            blob, valid = blob[: self.rng.randrange(len(blob))], False
        out = P()
        null_out = self.rng.random() < 0.05
        st = self.call("fmi2DeSerializeFMUstate", f"DeSerializeFMUstate({len(blob)} bytes)",
                       OK if legal and valid and not null_out else ERROR,
                       blob, len(blob), None if null_out else C.byref(out))
        if st == OK:
            self.t.states[out.value] = saved

    UNSUPPORTED = ["fmi2GetDirectionalDerivative", "fmi2SetRealInputDerivatives", "fmi2GetRealOutputDerivatives",
                   "fmi2CancelStep"]
    STATUS = ["fmi2GetStatus", "fmi2GetRealStatus", "fmi2GetIntegerStatus", "fmi2GetBooleanStatus",
              "fmi2GetStringStatus"]

    def op_directional(self):
        """fmi2GetDirectionalDerivative of an FMU that provides it: nothing asked (OK wherever the
        table allows the call), or in Co-Simulation an output along an input at a communication
        point (OK, and 0: the inputs act from the next step on)."""
        legal = self.t.state in GET_ALLOWED
        reals = [v for v in self.fmu.outputs if v.type == "Real"]
        inputs = [v for v in self.fmu.by_type["Real"] if v.causality == "input"]
        if self.t.state in ("stepComplete", "terminated") and reals and inputs and self.rng.random() < 0.5:
            u, k = vr_array([self.rng.choice(reals).vr]), vr_array([self.rng.choice(inputs).vr])
            seed, out = (C.c_double * 1)(1.0), (C.c_double * 1)(7.0)
            st = self.call("fmi2GetDirectionalDerivative", "GetDirectionalDerivative(output, input)", OK, u, 1, k, 1,
                           seed, out)
            if st == OK and out[0] != 0.0:
                self.failures.append({"seed": self.seed, "call": "GetDirectionalDerivative", "got": out[0],
                                      "expected": 0.0})
            return
        self.call("fmi2GetDirectionalDerivative", "GetDirectionalDerivative(nothing)", OK if legal else ERROR,
                  None, 0, None, 0, None, None)

    def op_unsupported(self, fn=None):
        fn = fn or self.rng.choice(self.UNSUPPORTED)
        if fn == "fmi2GetDirectionalDerivative" and self.fmu.directional:
            return self.op_directional()
        args = {"fmi2GetDirectionalDerivative": (None, 0, None, 0, None, None),
                "fmi2SetRealInputDerivatives": (None, 0, None, None),
                "fmi2GetRealOutputDerivatives": (None, 0, None, None),
                "fmi2CancelStep": ()}[fn]
        self.call(fn, fn, ERROR, *args)

    def op_status(self, fn=None):
        fn = fn or self.rng.choice(self.STATUS)
        kind = self.rng.randrange(5)
        out = {"fmi2GetStatus": C.c_int, "fmi2GetRealStatus": C.c_double, "fmi2GetIntegerStatus": C.c_int,
               "fmi2GetBooleanStatus": C.c_int, "fmi2GetStringStatus": C.c_char_p}[fn]()
        provided = (fn, kind) in (("fmi2GetRealStatus", 2), ("fmi2GetBooleanStatus", 3))
        expected = (OK if provided else DISCARD) if self.t.state in STATUS_ALLOWED else ERROR
        st = self.call(fn, f"{fn}({kind})", expected, kind, C.byref(out))
        if st == OK and fn == "fmi2GetRealStatus" and out.value != self.t.time:
            self.failures.append({"seed": self.seed, "call": "GetRealStatus", "got": out.value,
                                  "expected": self.t.time})

    def op_null_component(self):
        fn = self.rng.choice(["fmi2DoStep", "fmi2Reset", "fmi2GetReal", "fmi2SetFMUstate", "fmi2Terminate"])
        args = {"fmi2DoStep": (0.0, 1e-3, 1), "fmi2Reset": (), "fmi2GetReal": (None, 0, None),
                "fmi2SetFMUstate": (None,), "fmi2Terminate": ()}[fn]
        self.called.add(fn)
        st = self.fmu.f(fn)(None, *args)
        self.check(f"{fn}(NULL component)", st, ERROR)  # the instance is untouched

    def op_platform(self):
        self.called.update({"fmi2GetTypesPlatform", "fmi2GetVersion"})
        self.check("GetTypesPlatform", self.fmu.f("fmi2GetTypesPlatform")(), b"default")
        self.check("GetVersion", self.fmu.f("fmi2GetVersion")(), b"2.0")

    def op_bad_instantiate(self):
        self.called.add("fmi2Instantiate")
        cases = [(dict(guid=b"{not-the-guid}"), "wrong GUID"), (dict(name=None), "NULL name"), (dict(guid=None), "")]
        if not self.fmu.model_exchange:
            cases.insert(1, (dict(fmu_type=0), "ModelExchange"))
        for args, what in cases:
            if what == "":
                c = self.fmu.f("fmi2Instantiate")(b"x", 1, None, None, C.byref(self.fmu.callbacks), 0, 0)
                what = "NULL GUID"
            else:
                c = self.fmu.instantiate(**args)
            self.check(f"Instantiate({what})", bool(c), False)
            if c:
                self.fmu.f("fmi2FreeInstance")(c)
        c = self.fmu.f("fmi2Instantiate")(b"x", 1, self.fmu.guid, None, None, 0, 0)
        self.check("Instantiate(NULL callbacks)", bool(c), False)

    def op_reinstantiate(self):
        self.free_instance()
        self.new_instance()

    def op_reset_compare(self):
        """fmi2Reset, then a short fixed experiment, equals the same on a fresh instance."""
        st = self.call("fmi2Reset", "Reset (before compare)", OK)
        if st != OK:
            return
        self.t.reset()
        fresh = self.fmu.instantiate(name=b"fresh")
        try:
            results = []
            for c in (self.c, fresh):
                f = self.fmu.f
                sts = [f("fmi2SetupExperiment")(c, 0, 0.0, 0.0, 0, 0.0), f("fmi2EnterInitializationMode")(c),
                       f("fmi2ExitInitializationMode")(c)]
                for k in range(3):
                    sts.append(f("fmi2DoStep")(c, k * 1e-3, 1e-3, 1))
                vals = []
                for ty, ct in (("Real", C.c_double), ("Integer", C.c_int), ("Boolean", C.c_int)):
                    outs = [v.vr for v in self.fmu.outputs if v.type == ty]
                    if outs:
                        buf = (ct * len(outs))()
                        sts.append(f(f"fmi2Get{ty}")(c, vr_array(outs), len(outs), buf))
                        vals += [x if not (isinstance(x, float) and math.isnan(x)) else "nan" for x in buf]
                results.append((sts, vals))
            self.calls += 1
            if results[0] != results[1] or any(s not in SUCCESS for s in results[0][0]):
                self.failures.append({"seed": self.seed, "call": "reset vs fresh instance",
                                      "got": str(results[0])[:400], "expected": str(results[1])[:400]})
            self.t.state, self.t.time = "stepComplete", 3e-3
            # The FMU's time is the sum k*h + h, exactly as the loop above computed it.
            self.t.time = 2e-3 + 1e-3
        finally:
            self.fmu.f("fmi2FreeInstance")(fresh)

    OPS = [("op_setup", 6), ("op_enter", 6), ("op_exit", 6), ("op_terminate", 2), ("op_reset", 2),
           ("op_debug_logging", 2), ("op_get", 8), ("op_set", 8), ("op_step", 12), ("op_get_state", 4),
           ("op_set_state", 3), ("op_free_state", 3), ("op_serialize", 3), ("op_deserialize", 3),
           ("op_unsupported", 1), ("op_status", 2), ("op_null_component", 1), ("op_reinstantiate", 1),
           ("op_reset_compare", 1)]

    # What an importer would mostly do next in each state, so that sequences get deep (legal
    # calls with valid arguments must return fmi2OK) instead of ending in the error state.
    LIKELY = {
        "instantiated": [("op_setup", 4), ("op_enter", 3), ("op_set", 4), ("op_get_state", 1), ("op_debug_logging", 1)],
        "init": [("op_set", 4), ("op_get", 4), ("op_exit", 4), ("op_get_state", 1), ("op_serialize", 1)],
        "stepComplete": [("op_step", 10), ("op_get", 4), ("op_set", 4), ("op_get_state", 2), ("op_set_state", 2),
                         ("op_serialize", 2), ("op_deserialize", 2), ("op_free_state", 1), ("op_status", 2),
                         ("op_terminate", 0.3)],
        "terminated": [("op_reset", 3), ("op_get", 2), ("op_status", 1), ("op_get_state", 1)],
        "error": [("op_reset", 6), ("op_set_state", 1), ("op_get", 1)],
    }

    def sequence(self, length):
        self.new_instance()
        for _ in range(length):
            table = self.OPS if self.rng.random() < 0.2 else self.LIKELY[self.t.state]
            names, weights = zip(*table)
            getattr(self, self.rng.choices(names, weights)[0])()
        self.free_instance()


def run_calls(name, seed, count):
    fmu = Fmu(name)
    calls, failures, called = 0, [], set()
    for k in range(count):
        fz = Fuzzer(fmu, seed * 1_000_003 + k)
        if k == 0:
            # A tour through every function first, so that each batch reaches all 34.
            fz.new_instance()
            fz.op_platform()
            fz.op_bad_instantiate()
            for op in ["op_debug_logging", "op_setup", "op_enter", "op_set", "op_get", "op_exit", "op_step",
                       "op_get_state", "op_serialize", "op_deserialize", "op_set_state", "op_free_state"]:
                getattr(fz, op)()
            for ty in ["Real", "Integer", "Boolean", "String"]:
                fz.op_get(ty)
                fz.op_set(ty)
            for fn in fz.UNSUPPORTED + fz.STATUS:
                (fz.op_unsupported if fn in fz.UNSUPPORTED else fz.op_status)(fn)
            fz.op_null_component()
            fz.op_terminate()
            fz.op_reset()
            fz.free_instance()
        fz.sequence(fz.rng.randint(10, 60))
        calls += fz.calls
        failures += fz.failures
        called |= fz.called
        fmu.log.clear()
    return {"fmu": name, "seed": seed, "sequences": count, "calls": calls, "called": sorted(called),
            "failures": failures[:20], "n_failures": len(failures)}


# ---------------------------------------------------------------------------------------------
# Forged FMU states

NAN_BYTES = [struct.pack("<d", x) for x in (math.nan, -1e300, 1e300)]


def split_blob(blob):
    """(header up to the GUID, payload), per the layout in fmi-core/src/snapshot.rs."""
    assert blob[:8] == b"FMI2CSST", blob[:8]
    glen = struct.unpack_from("<H", blob, 10)[0]
    head = blob[: 12 + glen]
    plen, crc = struct.unpack_from("<QI", blob, 12 + glen)
    payload = blob[12 + glen + 12:]
    assert len(payload) == plen and zlib.crc32(payload) == crc, "the CRC is computed as snapshot.rs does"
    return head, payload


def sign(head, payload):
    """A blob with a valid length and CRC-32 (crc32fast = zlib's CRC-32) for `payload`."""
    return head + struct.pack("<QI", len(payload), zlib.crc32(payload)) + payload


def varint(b, k):
    """A postcard (LEB128) unsigned varint at b[k]: (value, next offset)."""
    v = shift = 0
    while True:
        x = b[k]
        v |= (x & 0x7F) << shift
        k += 1
        if x < 0x80:
            return v, k
        shift += 7


def f64_offsets(payload):
    """Offsets of the runtime's own f64 fields: time, start_time, stop_time, every store real.
    Snapshot = (state: varint, time: f64, start_time: f64, stop_time: Option<f64>, dirty: bool,
    store: Store { reals: Vec<f64>, .. }, model)."""
    _, k = varint(payload, 0)
    times = [k, k + 8]
    k += 16
    if payload[k] == 1:
        times.append(k + 1)
        k += 9
    else:
        k += 1
    k += 1  # dirty
    n, k = varint(payload, k)
    return times, [k + 8 * i for i in range(n)], k + 8 * n


def good_state(fmu):
    """An instance stepped to t = 0.05 with its start values, and the state's serialized bytes."""
    f = fmu.f
    c = fmu.instantiate(name=b"forge")
    for st in (f("fmi2SetupExperiment")(c, 0, 0.0, 0.0, 0, 0.0), f("fmi2EnterInitializationMode")(c),
               f("fmi2ExitInitializationMode")(c)):
        assert st == OK, fmu.log_tail()
    t = 0.0
    for _ in range(50):
        assert f("fmi2DoStep")(c, t, 1e-3, 1) in SUCCESS, fmu.log_tail()
        t += 1e-3
    s = P()
    assert f("fmi2GetFMUstate")(c, C.byref(s)) == OK
    n = C.c_size_t()
    assert f("fmi2SerializedFMUstateSize")(c, s, C.byref(n)) == OK
    buf = C.create_string_buffer(n.value)
    assert f("fmi2SerializeFMUstate")(c, s, buf, n.value) == OK
    return c, s, buf.raw


def try_forged(fmu, c, good, blob, what, report, must_refuse=False):
    """Deserialize, set and step a forged state: fmi2Error, or normal steps."""
    f = fmu.f
    print(what, file=sys.stderr, flush=True)  # the last line names the case if this process hangs
    out = P()
    n_log = len(fmu.log)
    st = f("fmi2DeSerializeFMUstate")(c, blob, len(blob), C.byref(out))
    report["cases"] += 1
    if st == ERROR:
        report["refused"] += 1
        if not any("fmi2DeSerializeFMUstate" in m for _, _, m in fmu.log[n_log:]):
            report["failures"].append(f"{what}: refused without a log line")
    elif st != OK:
        report["failures"].append(f"{what}: DeSerialize returned {st}")
    elif must_refuse:
        report["failures"].append(f"{what}: accepted, but the runtime must refuse it")
        f("fmi2FreeFMUstate")(c, C.byref(out))
    else:
        st = f("fmi2SetFMUstate")(c, out)
        if st == OK:
            t = C.c_double()
            if f("fmi2GetRealStatus")(c, 2, C.byref(t)) == OK:
                tc = t.value
                for _ in range(5):
                    st = f("fmi2DoStep")(c, tc, 1e-3, 1)
                    if st not in SUCCESS:
                        break
                    tc += 1e-3
                if st not in (*SUCCESS, ERROR):
                    report["failures"].append(f"{what}: DoStep returned {st}")
                if st in SUCCESS:
                    report["stepped"] += 1
                    reals = [v.vr for v in fmu.outputs if v.type == "Real"]
                    vals = (C.c_double * len(reals))()
                    f("fmi2GetReal")(c, vr_array(reals), len(reals), vals)
                    bad = [v.name for v, x in zip([v for v in fmu.outputs if v.type == "Real"], vals)
                           if not math.isfinite(x)]
                    if bad:
                        report["failures"].append(f"{what}: steps returned OK with non-finite outputs {bad[:5]}")
        elif st != ERROR:
            report["failures"].append(f"{what}: SetFMUstate returned {st}")
        f("fmi2FreeFMUstate")(c, C.byref(out))
    # Back to the good state (legal in every state but fatal).
    if f("fmi2SetFMUstate")(c, good) != OK:
        report["failures"].append(f"{what}: the good state no longer restores: {fmu.log_tail()}")


def run_forge(name, mode, seed, count):
    fmu = Fmu(name)
    rng = random.Random(seed)
    c, good, blob = good_state(fmu)
    head, payload = split_blob(blob)
    report = {"fmu": name, "mode": mode, "cases": 0, "refused": 0, "stepped": 0, "failures": []}
    times, reals, model_start = f64_offsets(payload)
    if mode == "targeted":
        # The runtime's f64 fields, then offsets in the model's part (its f64 fields lie among them).
        model = list(range(model_start, len(payload) - 7))
        # Every vr has a slot in each value array; only the Real variables' slots are values.
        real_vars = {reals[v.vr] for v in fmu.by_type["Real"]}
        targets = times + rng.sample(sorted(real_vars), min(len(real_vars), count // 2))
        targets += rng.sample(model, min(len(model), count))
        for k in targets:
            for x in NAN_BYTES:
                forged = payload[:k] + x + payload[k + 8:]
                # time and startTime out of +-1e12 s or NaN, and a NaN value: the runtime's own checks.
                must = k in times[:2] or (k in real_vars and x == NAN_BYTES[0])
                try_forged(fmu, c, good, sign(head, forged), f"f64 at {k} = {struct.unpack('<d', x)[0]}", report,
                           must_refuse=must)
    else:
        for i in range(count):
            p = bytearray(payload)
            for _ in range(rng.randint(1, 8)):
                p[rng.randrange(len(p))] = rng.randrange(256)
            if rng.random() < 0.1:
                tail = bytes(rng.randrange(256) for _ in range(8))
                p = p[: rng.randrange(len(p))] if rng.random() < 0.5 else p + tail
            try_forged(fmu, c, good, sign(head, bytes(p)), f"random case {i}", report)
    fmu.f("fmi2FreeInstance")(c)
    return report


if __name__ == "__main__":
    if sys.argv[1] == "calls":
        print(json.dumps(run_calls(sys.argv[2], int(sys.argv[3]), int(sys.argv[4]))))
    elif sys.argv[1] == "forge":
        print(json.dumps(run_forge(sys.argv[2], sys.argv[3], int(sys.argv[4]), int(sys.argv[5]))))
