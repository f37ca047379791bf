//! What the two FMU crates share: [`variable_table!`], which declares each variable once (its
//! value reference, its place in the table and the table's length follow), and the vehicle
//! parameters of quad_model's descriptor table as FMU variables.
#![forbid(unsafe_code)]

use fmi_core::{Store, Terminal, Variable};
use quad_model::{Vehicle, VEHICLE_PARAMS};

/// Declares an enum of value references and the table of variables in one list:
///
/// ```text
/// variable_table! { V, OWN; Phi = Variable::input("phi", Phi, "rad", "Roll angle"), ... }
/// ```
/// Each entry's constructor receives its own value reference in place of the variant name;
/// `V::COUNT` is the number of entries.
#[macro_export]
macro_rules! variable_table {
    (
        $enum:ident, $table:ident;
        $(
            $var:ident = $ctor:ident :: $f:ident ($name:expr, $vr:ident $(, $arg:expr)*)
            $(. $m:ident ($($marg:expr),*))*
        ),+
        $(,)?
    ) => {
        /// Value references, dense, in table order.
        #[repr(u32)]
        #[derive(Clone, Copy, Debug, PartialEq, Eq)]
        pub enum $enum { $($var),+ }

        impl $enum {
            pub const COUNT: usize = [$($enum::$var),+].len();
        }

        impl From<$enum> for u32 {
            fn from(v: $enum) -> u32 {
                v as u32
            }
        }

        const $table: [::fmi_core::Variable; $enum::COUNT] = [
            $($ctor::$f($name, $enum::$vr as u32 $(, $arg)*) $(. $m($($marg),*))*),+
        ];
    };
}

/// The FMI 3.0 terminals the two FMUs connect by (the same kind and members on both sides): the
/// plant's measurements to the controller's inputs of the same names, its commands back.
pub const MEASUREMENTS: Terminal = Terminal {
    name: "measurements",
    kind: "org.quadftc.measurements",
    matching_rule: "plug",
    description: "The plant's measurements: position, velocity, Euler angles and rates, body rates",
    members: &[
        "x",
        "y",
        "z",
        "x_dot",
        "y_dot",
        "z_dot",
        "phi",
        "theta",
        "psi",
        "phi_dot",
        "theta_dot",
        "psi_dot",
        "p",
        "q",
        "r",
    ],
};

/// The rotor thrust commands, controller to plant.
pub const COMMANDS: Terminal = Terminal {
    name: "commands",
    kind: "org.quadftc.commands",
    matching_rule: "plug",
    description: "The rotor thrust commands F_cmd_1..4",
    members: &["F_cmd_1", "F_cmd_2", "F_cmd_3", "F_cmd_4"],
};

/// The vehicle parameters (quad_model::VEHICLE_PARAMS) as fixed Real parameters with value
/// references `first`.. `first + 14`: the same variables in both FMUs.
pub const fn vehicle_variables(first: u32) -> [Variable; 15] {
    let mut out = [Variable::parameter("", 0, "", 0.0, ""); 15];
    let mut k = 0;
    while k < 15 {
        let p = VEHICLE_PARAMS[k];
        out[k] = Variable::parameter(p.name, first + k as u32, p.unit, p.default, p.description).min(p.min);
        k += 1;
    }
    out
}

/// The vehicle from the parameters of `vehicle_variables(first)`.
pub fn read_vehicle(io: &Store, first: u32) -> Vehicle {
    let mut a = [0.0; 15];
    for (k, x) in a.iter_mut().enumerate() {
        *x = io.real(first + k as u32);
    }
    Vehicle::from_array(&a)
}

/// Joins a model's own table and the vehicle parameters (value references continue).
pub const fn with_vehicle<const A: usize, const N: usize>(own: [Variable; A]) -> [Variable; N] {
    fmi_core::concat3(own, vehicle_variables(A as u32), [])
}

/// Test support for the FMU crates: the committed modelDescription.xml equals the generated one
/// (with QUADFTC_UPDATE_XML=1 it is rewritten instead: `cargo xtask xml`), the table passes the
/// runtime's checks, and the GUID is in the XML.
pub fn check_committed_model_description<M: fmi_core::Model>(committed: &std::path::Path) {
    fmi_core::xml::check_table::<M>().unwrap();
    let md = fmi2_cs::xml::model_description::<M>();
    assert!(md.contains(&format!("guid=\"{}\"", fmi_core::guid_of::<M>())));
    if std::env::var_os("QUADFTC_UPDATE_XML").is_some() {
        std::fs::write(committed, &md).unwrap();
    }
    let old = std::fs::read_to_string(committed).unwrap_or_default();
    assert!(old == md, "{} differs from the generated XML: run `cargo xtask xml` and commit", committed.display());
}

/// Test support: the committed FMI 3.0 `fmu/<id>/fmi3/modelDescription.xml` equals the generated
/// one (`cargo xtask xml` rewrites it with the FMI 2.0 copy: the test names share the filter).
pub fn check_committed_fmi3_model_description<M: fmi_core::Model>(committed: &std::path::Path) {
    let md = fmi3_cs::xml::model_description::<M>();
    assert!(md.contains(&format!("instantiationToken=\"{}\"", fmi3_cs::instantiation_token::<M>())));
    if std::env::var_os("QUADFTC_UPDATE_XML").is_some() {
        std::fs::create_dir_all(committed.parent().unwrap()).unwrap();
        std::fs::write(committed, &md).unwrap();
    }
    let old = std::fs::read_to_string(committed).unwrap_or_default();
    assert!(old == md, "{} differs from the generated XML: run `cargo xtask xml` and commit", committed.display());
}

/// Test support: every output is written by `initialize` and by a step (an output that nothing
/// writes keeps the NaN it was seeded with). `setup` sets parameters and inputs.
pub fn check_every_output_written<M: fmi_core::Model>(setup: impl Fn(&mut Store)) {
    use fmi_core::{logging::Logger, Causality, Log, Type};
    let vars = M::variables();
    let mut io = Store::from_starts(vars);
    setup(&mut io);
    let outputs: Vec<_> = vars.iter().filter(|v| v.causality == Causality::Output).collect();
    let mut logger = Logger::silent(&[]);
    let mut m = M::new();
    for round in 0..2 {
        for v in &outputs {
            match v.ty {
                Type::Real { .. } => io.set_real(v.vr, f64::NAN),
                Type::Integer { .. } => io.set_integer(v.vr, i32::MIN),
                Type::Boolean => io.set_boolean(v.vr, true),
                Type::String => io.set_string(v.vr, "unwritten"),
            }
        }
        let r = if round == 0 {
            m.initialize(&mut io, 0.0, &mut Log::new(&mut logger))
        } else {
            m.do_step(&mut io, 0.0, 1e-3, &mut Log::new(&mut logger))
        };
        r.unwrap();
        for v in &outputs {
            let written = match v.ty {
                Type::Real { .. } => !io.real(v.vr).is_nan(),
                Type::Integer { .. } => io.integer(v.vr) != i32::MIN,
                // A Boolean seeded true must read false in this quiet flight (no flags, no crash).
                Type::Boolean => !io.boolean(v.vr),
                Type::String => io.string(v.vr) != "unwritten",
            };
            assert!(written, "output {} is not written ({})", v.name, ["initialize", "do_step"][round]);
        }
    }
}

/// How many knowns of Initialization Mode the table has (inputs and parameters, FMI 2.0
/// section 2.2.8).
pub const fn count_knowns(t: &[Variable]) -> usize {
    let (mut n, mut k) = (0, 0);
    while k < t.len() {
        if is_known(&t[k]) {
            n += 1;
        }
        k += 1;
    }
    n
}

const fn is_known(v: &Variable) -> bool {
    matches!(v.causality, fmi_core::Causality::Input | fmi_core::Causality::Parameter)
}

/// The value references of those knowns.
pub const fn knowns<const K: usize>(t: &[Variable]) -> [u32; K] {
    let mut out = [0; K];
    let (mut n, mut k) = (0, 0);
    while k < t.len() {
        if is_known(&t[k]) {
            out[n] = t[k].vr;
            n += 1;
        }
        k += 1;
    }
    out
}

/// How many inputs a variable table has.
pub const fn count_inputs(t: &[Variable]) -> usize {
    let (mut n, mut k) = (0, 0);
    while k < t.len() {
        if matches!(t[k].causality, fmi_core::Causality::Input) {
            n += 1;
        }
        k += 1;
    }
    n
}

/// The value references of its inputs.
pub const fn inputs_of<const K: usize>(t: &[Variable]) -> [u32; K] {
    let mut out = [0; K];
    let (mut n, mut k) = (0, 0);
    while k < t.len() {
        if matches!(t[k].causality, fmi_core::Causality::Input) {
            out[n] = t[k].vr;
            n += 1;
        }
        k += 1;
    }
    out
}

/// Declares that every output depends directly on `deps` between steps (direct feedthrough:
/// an output read after inputs are set answers them, `Model::answer`).
pub const fn outputs_depend_on<const N: usize>(mut t: [Variable; N], deps: &'static [u32]) -> [Variable; N] {
    let mut k = 0;
    while k < N {
        if matches!(t[k].causality, fmi_core::Causality::Output) {
            t[k] = t[k].depends_on(deps);
        }
        k += 1;
    }
    t
}

/// Declares that every output's initial value depends on `deps` (an explicit form of "on
/// everything", for a model whose initial outputs come from a full control tick).
pub const fn initial_outputs_depend_on<const N: usize>(mut t: [Variable; N], deps: &'static [u32]) -> [Variable; N] {
    let mut k = 0;
    while k < N {
        if matches!(t[k].causality, fmi_core::Causality::Output) {
            t[k] = t[k].initial_depends_on(deps);
        }
        k += 1;
    }
    t
}
