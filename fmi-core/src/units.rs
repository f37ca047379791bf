//! SI units known to the XML writer: name -> exponents of (kg, m, s, rad).
//! A unit a model uses must be listed here, so UnitDefinitions always declares it.

pub const UNITS: &[(&str, [i8; 4])] = &[
    ("1", [0, 0, 0, 0]),
    ("s", [0, 0, 1, 0]),
    ("m", [0, 1, 0, 0]),
    ("m/s", [0, 1, -1, 0]),
    ("m/s2", [0, 1, -2, 0]),
    ("m/s3", [0, 1, -3, 0]),
    ("kg", [1, 0, 0, 0]),
    ("kg.m2", [1, 2, 0, 0]),
    ("rad", [0, 0, 0, 1]),
    ("rad/s", [0, 0, -1, 1]),
    ("rad/s2", [0, 0, -2, 1]),
    ("1/s", [0, 0, -1, 0]),
    ("1/s2", [0, 0, -2, 0]),
    ("1/s3", [0, 0, -3, 0]),
    ("N", [1, 1, -2, 0]),
    ("N.m", [1, 2, -2, 0]),
    ("N/s", [1, 1, -3, 0]),
    ("N.s2", [1, 1, 0, 0]),
    ("N.m.s2", [1, 2, 0, 0]),
    ("N.m.s", [1, 2, -1, 0]),
    ("N.s/m", [1, 0, -1, 0]),
    ("N.s2/m2", [1, -1, 0, 0]),
];

/// Display units: (unit, display unit, factor), value in the display unit = factor * value
/// (FMI 2.0 and 3.0 DisplayUnit, offset 0). Angles and angular rates are computed in rad and
/// rad/s and shown in degrees, as GUI tools' users read them.
pub const DISPLAY_UNITS: &[(&str, &str, f64)] =
    &[("rad", "deg", 180.0 / std::f64::consts::PI), ("rad/s", "deg/s", 180.0 / std::f64::consts::PI)];

pub fn exponents(name: &str) -> Option<[i8; 4]> {
    UNITS.iter().find(|(n, _)| *n == name).map(|(_, e)| *e)
}

/// The display units of `unit` (name, factor).
pub fn display_units(unit: &str) -> impl Iterator<Item = (&'static str, f64)> + '_ {
    DISPLAY_UNITS.iter().filter(move |(u, _, _)| *u == unit).map(|(_, d, f)| (*d, *f))
}
