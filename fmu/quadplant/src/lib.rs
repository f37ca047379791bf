//! The plant FMU "quadplant": its variable table and its binding to the fmi2-cs runtime. The
//! physics is the quad-plant crate; this file only wires the FMU's variables to it.
#![forbid(unsafe_code)]

use fmi_core::fmt::{Num, Time};
use fmi_core::{
    Category, Enumeration, Item, Log, Model, ModelError, ModelInfo, Start, Store, Terminal, Type, Variable,
};
use fmi_core::{Continuous, EventUpdate, Interface, MeInfo};
use nalgebra::{Vector3, Vector4};
use quad_fmu_common::{read_vehicle, variable_table, with_vehicle};
use quad_plant::sim::me::{self, Inputs, MeState};
use quad_plant::sim::{Environment, Measurement, Sim, SimConfig, SimEvent};
use quad_plant::ModelKind;
use serde::{Deserialize, Serialize};

mod jacobian;
#[cfg(test)]
mod tests;

/// The FMI 3.0 terminals: the measurements out, the commands in (the controller's terminals of
/// the same kinds), and the fault inputs.
pub static TERMINALS: [Terminal; 3] = [
    quad_fmu_common::MEASUREMENTS,
    quad_fmu_common::COMMANDS,
    Terminal {
        name: "faults",
        kind: "org.quadftc.faults",
        matching_rule: "bus",
        description: "The fault inputs: loss of effectiveness and additive thrust loss of each rotor",
        members: &["loss_1", "loss_2", "loss_3", "loss_4", "F_offset_1", "F_offset_2", "F_offset_3", "F_offset_4"],
    },
];

/// model's items (the equations of motion quad_plant::ModelKind names).
pub const MODEL: Enumeration = Enumeration {
    name: "PlantModel",
    description: "The equations of motion",
    items: &[
        Item { name: "paper_eq1", value: 1, description: "The paper's eq. (1)" },
        Item { name: "rigid_body", value: 2, description: "Rigid body (the default)" },
    ],
};

/// F_max default: 2.5 x the hover thrust of the default vehicle (docs/design.md); it does not
/// follow m.
pub const F_MAX_DEFAULT: f64 = 3.985;

/// The largest wind input component [m/s]: beyond any wind a quadrotor flies in (severe
/// turbulence is 23 m/s at 20 ft), so a larger value is a wiring error, refused when set.
pub const WIND_INPUT_MAX: f64 = 100.0;

/// wind_z0's default: the plant's (0.15 ft, MIL-F-8785C's terminal flight phase).
const WIND_Z0_DEFAULT: f64 = 0.15 * quad_plant::wind::FT;

// The wind and the airspeed at initialization: the settings of the wind, the place and the
// seed (the turbulence starts in a state drawn from it); the vehicle is at rest and the wind
// input acts from the first step on.
const WIND_KNOWNS: &[u32] = &[
    V::Model as u32,
    V::X0 as u32,
    V::Y0 as u32,
    V::Z0 as u32,
    V::Ground as u32,
    V::Seed as u32,
    V::WindSpeed as u32,
    V::WindFrom as u32,
    V::WindShear as u32,
    V::WindZ0 as u32,
    V::TurbulenceW20 as u32,
    V::AdvectionMinSpeed as u32,
    V::GustAmplitude as u32,
    V::GustLength as u32,
    V::GustHold as u32,
    V::GustFrom as u32,
    V::GustElevation as u32,
    V::GustStart as u32,
];

// The initial unknowns depend on the parameters that place the vehicle and on the noise (its
// draws follow the order of the outputs, so each noisy output also depends on the levels of the
// outputs before it); never on the inputs: the commands act from the first step on, which
// breaks the algebraic loop a master would otherwise see at initialization.
variable_table! { V, OWN;
    FCmd1 = Variable::input("F_cmd_1", FCmd1, "N", "Thrust command of rotor 1 (+x)"),
    FCmd2 = Variable::input("F_cmd_2", FCmd2, "N", "Thrust command of rotor 2 (-y)"),
    FCmd3 = Variable::input("F_cmd_3", FCmd3, "N", "Thrust command of rotor 3 (-x)"),
    FCmd4 = Variable::input("F_cmd_4", FCmd4, "N", "Thrust command of rotor 4 (+y)"),
    Loss1 = Variable::input(
        "loss_1",
        Loss1,
        "1",
        "Loss of effectiveness of rotor 1 (0 healthy, 1 total loss)"
    ).min(0.0).max(1.0),
    Loss2 = Variable::input(
        "loss_2",
        Loss2,
        "1",
        "Loss of effectiveness of rotor 2 (0 healthy, 1 total loss)"
    ).min(0.0).max(1.0),
    Loss3 = Variable::input(
        "loss_3",
        Loss3,
        "1",
        "Loss of effectiveness of rotor 3 (0 healthy, 1 total loss)"
    ).min(0.0).max(1.0),
    Loss4 = Variable::input(
        "loss_4",
        Loss4,
        "1",
        "Loss of effectiveness of rotor 4 (0 healthy, 1 total loss)"
    ).min(0.0).max(1.0),
    // A loss, not a gain: a rotor giving more than commanded reads to eq. (5) as a loss of the
    // opposite rotor (docs/equations.md, eq. 5), a fault the paper's diagnosis does not cover.
    FOffset1 = Variable::input("F_offset_1", FOffset1, "N", "Additive thrust loss of rotor 1 (Section 4.1 test)")
        .min(0.0),
    FOffset2 = Variable::input("F_offset_2", FOffset2, "N", "Additive thrust loss of rotor 2 (Section 4.1 test)")
        .min(0.0),
    FOffset3 = Variable::input("F_offset_3", FOffset3, "N", "Additive thrust loss of rotor 3")
        .min(0.0),
    FOffset4 = Variable::input("F_offset_4", FOffset4, "N", "Additive thrust loss of rotor 4")
        .min(0.0),
    WindX = Variable::input("wind_x", WindX, "m/s", "Wind input x (world, z up), added to the plant's wind from the next step on")
        .min(-WIND_INPUT_MAX).max(WIND_INPUT_MAX),
    WindY = Variable::input("wind_y", WindY, "m/s", "Wind input y (world, z up), added to the plant's wind from the next step on")
        .min(-WIND_INPUT_MAX).max(WIND_INPUT_MAX),
    WindZ = Variable::input("wind_z", WindZ, "m/s", "Wind input z (world, z up), added to the plant's wind from the next step on")
        .min(-WIND_INPUT_MAX).max(WIND_INPUT_MAX),
    X = Variable::output("x", X, "m", "Position x (world, z up)")
        .initial_depends_on(&[V::X0 as u32, V::NoisePos as u32, V::Seed as u32]),
    Y = Variable::output("y", Y, "m", "Position y")
        .initial_depends_on(&[V::Y0 as u32, V::NoisePos as u32, V::Seed as u32]),
    Z = Variable::output("z", Z, "m", "Altitude z")
        .initial_depends_on(&[V::Z0 as u32, V::Ground as u32, V::NoisePos as u32, V::Seed as u32]),
    XDot = Variable::output("x_dot", XDot, "m/s", "Velocity x")
        .initial_depends_on(&[V::NoisePos as u32, V::NoiseVel as u32, V::Seed as u32]),
    YDot = Variable::output("y_dot", YDot, "m/s", "Velocity y")
        .initial_depends_on(&[V::NoisePos as u32, V::NoiseVel as u32, V::Seed as u32]),
    ZDot = Variable::output("z_dot", ZDot, "m/s", "Velocity z")
        .initial_depends_on(&[V::NoisePos as u32, V::NoiseVel as u32, V::Seed as u32]),
    Phi = Variable::output("phi", Phi, "rad", "Roll angle (ZYX Euler)")
        .initial_depends_on(&[V::NoisePos as u32, V::NoiseVel as u32, V::NoiseAngle as u32, V::Seed as u32]),
    Theta = Variable::output("theta", Theta, "rad", "Pitch angle (ZYX Euler)")
        .initial_depends_on(&[V::NoisePos as u32, V::NoiseVel as u32, V::NoiseAngle as u32, V::Seed as u32]),
    Psi = Variable::output("psi", Psi, "rad", "Yaw angle (ZYX Euler), continuous: not wrapped to (-pi, pi]")
        .initial_depends_on(&[
            V::Psi0 as u32, V::NoisePos as u32, V::NoiseVel as u32, V::NoiseAngle as u32, V::Seed as u32,
        ]),
    PhiDot = Variable::output("phi_dot", PhiDot, "rad/s", "Roll angle rate")
        .initial_depends_on(&[
            V::NoisePos as u32, V::NoiseVel as u32, V::NoiseAngle as u32, V::NoiseRate as u32, V::Seed as u32,
        ]),
    ThetaDot = Variable::output("theta_dot", ThetaDot, "rad/s", "Pitch angle rate")
        .initial_depends_on(&[
            V::NoisePos as u32, V::NoiseVel as u32, V::NoiseAngle as u32, V::NoiseRate as u32, V::Seed as u32,
        ]),
    PsiDot = Variable::output("psi_dot", PsiDot, "rad/s", "Yaw angle rate")
        .initial_depends_on(&[
            V::NoisePos as u32, V::NoiseVel as u32, V::NoiseAngle as u32, V::NoiseRate as u32, V::Seed as u32,
        ]),
    P = Variable::output("p", P, "rad/s", "Body rate about body x")
        .initial_depends_on(&[
            V::NoisePos as u32, V::NoiseVel as u32, V::NoiseAngle as u32, V::NoiseRate as u32, V::Seed as u32,
        ]),
    Q = Variable::output("q", Q, "rad/s", "Body rate about body y")
        .initial_depends_on(&[
            V::NoisePos as u32, V::NoiseVel as u32, V::NoiseAngle as u32, V::NoiseRate as u32, V::Seed as u32,
        ]),
    R = Variable::output("r", R, "rad/s", "Body rate about body z")
        .initial_depends_on(&[
            V::NoisePos as u32, V::NoiseVel as u32, V::NoiseAngle as u32, V::NoiseRate as u32, V::Seed as u32,
        ]),
    F1 = Variable::output("F_1", F1, "N", "Thrust produced by rotor 1")
        .initial_depends_on(&start_thrust_knowns(V::FCmd1, V::Loss1, V::FOffset1)),
    F2 = Variable::output("F_2", F2, "N", "Thrust produced by rotor 2")
        .initial_depends_on(&start_thrust_knowns(V::FCmd2, V::Loss2, V::FOffset2)),
    F3 = Variable::output("F_3", F3, "N", "Thrust produced by rotor 3")
        .initial_depends_on(&start_thrust_knowns(V::FCmd3, V::Loss3, V::FOffset3)),
    F4 = Variable::output("F_4", F4, "N", "Thrust produced by rotor 4")
        .initial_depends_on(&start_thrust_knowns(V::FCmd4, V::Loss4, V::FOffset4)),
    OnGround = Variable::discrete_output("on_ground", OnGround, Type::Boolean, "The vehicle rests on the ground (z = \
        0)")
        .initial_depends_on(&[V::Z0 as u32, V::Ground as u32]),
    ImpactSpeed = Variable::output("impact_speed", ImpactSpeed, "m/s", "Vertical speed at the last touchdown")
        .initial_depends_on(&[]),
    Crashed = Variable::discrete_output("crashed", Crashed, Type::Boolean, "A crash: a touchdown faster than \
        crash_speed or tilted more than 60 degrees (latched)")
        .details("A touchdown faster than crash_speed or tilted more than 60 degrees happened (latched; the flight \
        ends: rotors stop, the vehicle stays down)")
        .initial_depends_on(&[]),
    WindAtX = Variable::output("wind_at_x", WindAtX, "m/s", "Wind at the vehicle, x (world; the wind input of the last step included)")
        .initial_depends_on(WIND_KNOWNS),
    WindAtY = Variable::output("wind_at_y", WindAtY, "m/s", "Wind at the vehicle, y (world; the wind input of the last step included)")
        .initial_depends_on(WIND_KNOWNS),
    WindAtZ = Variable::output("wind_at_z", WindAtZ, "m/s", "Wind at the vehicle, z (world; the wind input of the last step included)")
        .initial_depends_on(WIND_KNOWNS),
    Airspeed = Variable::output("airspeed", Airspeed, "m/s", "Airspeed |v - wind| (no noise)")
        .initial_depends_on(WIND_KNOWNS),
    Model = Variable::typed_parameter(
        "model",
        Model,
        Type::Integer { min: Some(1), max: Some(2) },
        Start::Integer(2),
        "Equations of motion: the paper's eq. (1) or rigid body (default)"
    ).enumeration(&MODEL),
    FMax = Variable::parameter(
        "F_max",
        FMax,
        "N",
        F_MAX_DEFAULT,
        "Thrust ceiling per rotor (with thrust_limits)"
    ).min(0.0),
    ThrustLimits = Variable::typed_parameter(
        "thrust_limits",
        ThrustLimits,
        Type::Boolean,
        Start::Boolean(true),
        "true: 0 <= F_i <= F_max (physical); false: unbounded, the paper's idealisation"
    )
    .details("true: 0 <= F_i <= F_max (physical); false: unbounded, thrust may be negative (the paper's idealisation)"),
    MotorTau = Variable::parameter(
        "motor_tau",
        MotorTau,
        "s",
        0.0,
        "Time constant of a first-order motor lag (0: none)"
    ).min(0.0),
    RotorReaction = Variable::typed_parameter(
        "rotor_reaction",
        RotorReaction,
        Type::Boolean,
        Start::Boolean(true),
        "The rotors' reaction torque -J_m dOmega/dt acts on the body about z (false: the paper's eq. 1)"
    )
    .details("The reaction torque -J_m dOmega/dt of the rotors' speed changes acts on the body about z (with \
         motor_tau = 0 the speeds change within a sub-step and exchange the same momentum); false: the paper's \
         eq. 1, without it"),
    FaultRotor = Variable::typed_parameter(
        "fault_rotor",
        FaultRotor,
        Type::Integer { min: Some(0), max: Some(4) },
        Start::Integer(0),
        "Scheduled fault: rotor 1..4 (0: none)"
    ),
    FaultTime = Variable::parameter(
        "fault_time",
        FaultTime,
        "s",
        0.0,
        "Scheduled fault: from the first sub-step starting at or after this time"
    ),
    FaultLoss = Variable::parameter(
        "fault_loss",
        FaultLoss,
        "1",
        1.0,
        "Scheduled fault: loss of effectiveness (1 = total loss)"
    ) .min(0.0) .max(1.0),
    X0 = Variable::parameter("x0", X0, "m", 0.0, "Initial x"),
    Y0 = Variable::parameter("y0", Y0, "m", 0.0, "Initial y"),
    Z0 = Variable::parameter("z0", Z0, "m", 0.0, "Initial altitude (0: on the ground)"),
    Psi0 = Variable::parameter("psi0", Psi0, "rad", 0.0, "Initial yaw"),
    Ground = Variable::typed_parameter(
        "ground",
        Ground,
        Type::Boolean,
        Start::Boolean(true),
        "Ground contact at z = 0"
    ),
    CrashSpeed = Variable::parameter(
        "crash_speed",
        CrashSpeed,
        "m/s",
        1.0,
        "A touchdown faster than this is a crash"
    ).min(0.0),
    NoiseAngle = Variable::parameter(
        "noise_angle",
        NoiseAngle,
        "rad",
        0.0,
        "Sensor noise standard deviation on phi, theta, psi"
    ).min(0.0),
    NoiseRate = Variable::parameter(
        "noise_rate",
        NoiseRate,
        "rad/s",
        0.0,
        "Sensor noise standard deviation on the Euler-angle rates and p, q, r"
    ) .min(0.0),
    NoisePos = Variable::parameter(
        "noise_pos",
        NoisePos,
        "m",
        0.0,
        "Sensor noise standard deviation on x, y, z"
    ).min(0.0),
    NoiseVel = Variable::parameter(
        "noise_vel",
        NoiseVel,
        "m/s",
        0.0,
        "Sensor noise standard deviation on the velocities"
    ).min(0.0),
    Seed = Variable::typed_parameter(
        "seed",
        Seed,
        Type::Integer { min: Some(0), max: None },
        Start::Integer(1),
        "Seed of the sensor noise (same seed, same noise)"
    ),
    MaxSubsteps = Variable::typed_parameter(
        "max_substeps",
        MaxSubsteps,
        Type::Integer { min: Some(1), max: None },
        Start::Integer(3_600_000),
        "Most RK4 sub-steps one fmi2DoStep may take; a longer step is refused"
    )
    .details("Most RK4 sub-steps one fmi2DoStep may take (default: 1 hour of 1 ms sub-steps); a longer step is refused \
         with fmi2Error before any work"),
    WindSpeed = Variable::parameter("wind_speed", WindSpeed, "m/s", 0.0, "Mean wind speed (at 20 ft with wind_shear)").min(0.0),
    WindFrom = Variable::parameter("wind_from", WindFrom, "rad", 0.0, "Azimuth the mean wind blows from, about +z from +x"),
    WindShear = Variable::typed_parameter(
        "wind_shear",
        WindShear,
        Type::Boolean,
        Start::Boolean(false),
        "The mean wind follows the MIL-F-8785C log profile with altitude"
    ),
    WindZ0 = Variable::parameter("wind_z0", WindZ0, "m", WIND_Z0_DEFAULT, "Surface roughness z0 of the shear profile (0.15 ft)").min(0.0).max(0.9),
    TurbulenceW20 = Variable::parameter("turbulence_w20", TurbulenceW20, "m/s", 0.0, "Dryden turbulence: wind at 20 ft W20 (0 off; light 7.72, moderate 15.43)").min(0.0),
    AdvectionMinSpeed = Variable::parameter("advection_min_speed", AdvectionMinSpeed, "m/s", 1.0, "Least speed at which the vehicle crosses the turbulence and gust").min(0.0),
    GustAmplitude = Variable::parameter("gust_amplitude", GustAmplitude, "m/s", 0.0, "1-cosine gust: peak speed (0: no gust)"),
    GustLength = Variable::parameter("gust_length", GustLength, "m", 5.0, "1-cosine gust: build-up distance d_m").min(0.0),
    GustHold = Variable::parameter("gust_hold", GustHold, "m", 0.0, "1-cosine gust: distance the peak holds (negative: for ever)"),
    GustFrom = Variable::parameter("gust_from", GustFrom, "rad", 0.0, "1-cosine gust: azimuth it blows from"),
    GustElevation = Variable::parameter("gust_elevation", GustElevation, "rad", 0.0, "1-cosine gust: angle above the horizontal (pi/2: updraft)"),
    GustStart = Variable::parameter("gust_start", GustStart, "s", 0.0, "1-cosine gust: start time (a time of the simulation, like fault_time)"),
    RotorDragX = Variable::parameter("rotor_drag_x", RotorDragX, "N.s/m", 0.0, "Rotor drag dx along body x (linear in the airspeed)").min(0.0),
    RotorDragY = Variable::parameter("rotor_drag_y", RotorDragY, "N.s/m", 0.0, "Rotor drag dy along body y").min(0.0),
    RotorDragZ = Variable::parameter("rotor_drag_z", RotorDragZ, "N.s/m", 0.0, "Rotor drag dz along body z").min(0.0),
    ParasiticDragX = Variable::parameter("parasitic_drag_x", ParasiticDragX, "N.s2/m2", 0.0, "Parasitic drag cx along body x (quadratic in the airspeed)").min(0.0),
    ParasiticDragY = Variable::parameter("parasitic_drag_y", ParasiticDragY, "N.s2/m2", 0.0, "Parasitic drag cy along body y").min(0.0),
    ParasiticDragZ = Variable::parameter("parasitic_drag_z", ParasiticDragZ, "N.s2/m2", 0.0, "Parasitic drag cz along body z").min(0.0),
    MotorTauDown = Variable::parameter("motor_tau_down", MotorTauDown, "s", -1.0, "Motor time constant while braking (negative: motor_tau)"),
    StateX = L::local("state_x", StateX, "m", "Model Exchange state: position x (world)"),
    StateY = L::local("state_y", StateY, "m", "Model Exchange state: position y"),
    StateZ = L::local("state_z", StateZ, "m", "Model Exchange state: altitude z"),
    StateVx = L::local("state_vx", StateVx, "m/s", "Model Exchange state: velocity x (world)"),
    StateVy = L::local("state_vy", StateVy, "m/s", "Model Exchange state: velocity y"),
    StateVz = L::local("state_vz", StateVz, "m/s", "Model Exchange state: velocity z"),
    StateQw = L::local("state_qw", StateQw, "1", "Model Exchange state: attitude quaternion w (body to world; renormalised at events)"),
    StateQx = L::local("state_qx", StateQx, "1", "Model Exchange state: attitude quaternion x"),
    StateQy = L::local("state_qy", StateQy, "1", "Model Exchange state: attitude quaternion y"),
    StateQz = L::local("state_qz", StateQz, "1", "Model Exchange state: attitude quaternion z"),
    StateP = L::local("state_p", StateP, "rad/s", "Model Exchange state: body rate p"),
    StateQ = L::local("state_q", StateQ, "rad/s", "Model Exchange state: body rate q"),
    StateR = L::local("state_r", StateR, "rad/s", "Model Exchange state: body rate r"),
    StateFLag1 = L::local("state_F_lag_1", StateFLag1, "N", "Model Exchange state: lagged thrust command of rotor 1 (motor lag)"),
    StateFLag2 = L::local("state_F_lag_2", StateFLag2, "N", "Model Exchange state: lagged thrust command of rotor 2"),
    StateFLag3 = L::local("state_F_lag_3", StateFLag3, "N", "Model Exchange state: lagged thrust command of rotor 3"),
    StateFLag4 = L::local("state_F_lag_4", StateFLag4, "N", "Model Exchange state: lagged thrust command of rotor 4"),
    StateGust = L::local("state_gust_s", StateGust, "m", "Model Exchange state: distance the gust has travelled past the vehicle"),
    DerStateX = L::local("der(state_x)", DerStateX, "m/s", "Derivative of state_x (Model Exchange; in Co-Simulation at the last communication point)"),
    DerStateY = L::local("der(state_y)", DerStateY, "m/s", "Derivative of state_y (Model Exchange; in Co-Simulation at the last communication point)"),
    DerStateZ = L::local("der(state_z)", DerStateZ, "m/s", "Derivative of state_z (Model Exchange; in Co-Simulation at the last communication point)"),
    DerStateVx = L::local("der(state_vx)", DerStateVx, "m/s2", "Derivative of state_vx (Model Exchange; in Co-Simulation at the last communication point)"),
    DerStateVy = L::local("der(state_vy)", DerStateVy, "m/s2", "Derivative of state_vy (Model Exchange; in Co-Simulation at the last communication point)"),
    DerStateVz = L::local("der(state_vz)", DerStateVz, "m/s2", "Derivative of state_vz (Model Exchange; in Co-Simulation at the last communication point)"),
    DerStateQw = L::local("der(state_qw)", DerStateQw, "1/s", "Derivative of state_qw (Model Exchange; in Co-Simulation at the last communication point)"),
    DerStateQx = L::local("der(state_qx)", DerStateQx, "1/s", "Derivative of state_qx (Model Exchange; in Co-Simulation at the last communication point)"),
    DerStateQy = L::local("der(state_qy)", DerStateQy, "1/s", "Derivative of state_qy (Model Exchange; in Co-Simulation at the last communication point)"),
    DerStateQz = L::local("der(state_qz)", DerStateQz, "1/s", "Derivative of state_qz (Model Exchange; in Co-Simulation at the last communication point)"),
    DerStateP = L::local("der(state_p)", DerStateP, "rad/s2", "Derivative of state_p (Model Exchange; in Co-Simulation at the last communication point)"),
    DerStateQ = L::local("der(state_q)", DerStateQ, "rad/s2", "Derivative of state_q (Model Exchange; in Co-Simulation at the last communication point)"),
    DerStateR = L::local("der(state_r)", DerStateR, "rad/s2", "Derivative of state_r (Model Exchange; in Co-Simulation at the last communication point)"),
    DerStateFLag1 = L::local("der(state_F_lag_1)", DerStateFLag1, "N/s", "Derivative of state_F_lag_1 (Model Exchange; in Co-Simulation at the last communication point)"),
    DerStateFLag2 = L::local("der(state_F_lag_2)", DerStateFLag2, "N/s", "Derivative of state_F_lag_2 (Model Exchange; in Co-Simulation at the last communication point)"),
    DerStateFLag3 = L::local("der(state_F_lag_3)", DerStateFLag3, "N/s", "Derivative of state_F_lag_3 (Model Exchange; in Co-Simulation at the last communication point)"),
    DerStateFLag4 = L::local("der(state_F_lag_4)", DerStateFLag4, "N/s", "Derivative of state_F_lag_4 (Model Exchange; in Co-Simulation at the last communication point)"),
    DerStateGust = L::local("der(state_gust_s)", DerStateGust, "m/s", "Derivative of state_gust_s (Model Exchange; in Co-Simulation at the last communication point)"),
    EventZ = L::local("event_touchdown", EventZ, "m", "Event indicator: the altitude, a touchdown where it falls through 0 (1 when not in use)"),
    EventLift = L::local("event_liftoff", EventLift, "N", "Event indicator: on the ground, lift minus weight (lift-off where it rises through 0; 1 in the air)"),
    NoisePeriod = Variable::parameter("noise_period", NoisePeriod, "s", 1e-3, "Model Exchange: period of the sensor-noise samples (time events)").details("Model Exchange: period of the sensor-noise samples (time events; Co-Simulation draws one per communication point)").min(1e-6),
}

/// Continuous Real locals (the Model Exchange states, derivatives and event indicators).
struct L;
impl L {
    const fn local(name: &'static str, vr: u32, unit: &'static str, description: &'static str) -> Variable {
        let mut v = Variable::output(name, vr, unit, description);
        v.causality = fmi_core::Causality::Local;
        v
    }
}

/// What a rotor's thrust at the start depends on (Sim::set_start_thrust): its inputs, where the
/// vehicle starts (hover trim in the air), its limits and lag, and the hover thrust m g / 4.
const fn start_thrust_knowns(cmd: V, loss: V, offset: V) -> [u32; 11] {
    [
        cmd as u32,
        loss as u32,
        offset as u32,
        V::Z0 as u32,
        V::Ground as u32,
        V::FMax as u32,
        V::ThrustLimits as u32,
        V::MotorTau as u32,
        V::MotorTauDown as u32,
        VEHICLE,
        VEHICLE + 14,
    ]
}

/// The table: the plant's own variables, then the vehicle (value references from V::COUNT).
pub static VARIABLES: [Variable; V::COUNT + 15] = with_vehicle(OWN);
const VEHICLE: u32 = V::COUNT as u32;

static INFO: ModelInfo = ModelInfo {
    model_identifier: "quadplant",
    model_name: "quadplant",
    description: "Quadcopter plant: the paper's model (Nguyen & Hong 2019, eq. 1) or a rigid-body model, rotor \
        limits, injectable faults, sensor noise, ground contact",
    author: "quadftc developers",
    version: env!("CARGO_PKG_VERSION"),
    extra_log_categories: &[
        ("fdi", "Fault diagnosis"),
        ("ftc", "Fault-tolerant control"),
        (
            "plant",
            "Plant events: \
        scheduled faults, touchdowns, crashes",
        ),
    ],
    default_start: 0.0,
    default_stop: 44.0,
    default_step: 1e-3,
};

const LOG_PLANT: Category = Category::model(2);

/// The documentation's "connect and run" section and the models (the core adds the terminals,
/// the variables and the enumerations from the tables); quickstart.png is packaged beside
/// index.html.
pub const DOC_HTML: &str = "<h2>Connect and run</h2>
<p><img src=\"quickstart.png\" width=\"640\" alt=\"Position and rotor thrusts: rotor 2 lost at 10 s in hover\"><br>
<small>Hover at 1 m with the controller quadftc.fmu, a total loss of rotor 2 at 10 s (position above, rotor \
thrusts below).</small></p>
<ol><li>Connect every output here (x .. r: the terminal <code>measurements</code>) to the controller's input of \
the same name, and the controller's F_cmd_1..F_cmd_4 to the inputs of the same names (the terminal \
<code>commands</code>).</li>
<li>Place the vehicle: z0 (x0, y0, psi0; 0 is on the ground). The vehicle parameters m .. g and F_max, \
thrust_limits, motor_tau must equal the controller's.</li>
<li>Step 1 ms (any step works: fixed-step RK4 with sub-steps of at most 1 ms).</li>
<li>Inject a fault: the inputs loss_1..4 (0 healthy, 1 total loss; the terminal <code>faults</code>) at any \
communication point, or the parameters fault_rotor, fault_time, fault_loss for tools without scripting.</li></ol>
<h2>Models</h2><p><b>model = rigid_body</b> (2, default): rigid body with a unit quaternion and \
body rates, I w' = tau - w x (I w + J_m Omega e3) - K_rot w. <b>model = paper_eq1</b> (1): the paper's eq. (1) with \
restored signs, which treats Euler-angle rates as body rates (valid near hover only). Produced thrust F_i = \
clamp((1 - loss_i) F_cmd_i - F_offset_i, 0, F_max) with thrust_limits = true. Fixed-step RK4, sub-steps of at most \
1 ms landing exactly on tc + h.</p>";

/// The wind, drag and spin-down settings, read with [`config`]; `t0` is the start time (the gust
/// starts at a time of the simulation, counted by the plant from the start, like the fault).
pub fn environment(io: &Store, t0: f64) -> Environment {
    let v3 = |v: [V; 3]| Vector3::new(io.real(v[0]), io.real(v[1]), io.real(v[2]));
    Environment {
        wind_speed: io.real(V::WindSpeed),
        wind_from: io.real(V::WindFrom),
        wind_shear: io.boolean(V::WindShear),
        wind_z0: io.real(V::WindZ0),
        turbulence_w20: io.real(V::TurbulenceW20),
        advection_min_speed: io.real(V::AdvectionMinSpeed),
        gust_amplitude: io.real(V::GustAmplitude),
        gust_length: io.real(V::GustLength),
        gust_hold: io.real(V::GustHold),
        gust_from: io.real(V::GustFrom),
        gust_elevation: io.real(V::GustElevation),
        gust_start: io.real(V::GustStart) - t0,
        rotor_drag: v3([V::RotorDragX, V::RotorDragY, V::RotorDragZ]),
        parasitic_drag: v3([V::ParasiticDragX, V::ParasiticDragY, V::ParasiticDragZ]),
        motor_tau_down: io.real(V::MotorTauDown),
    }
}

/// The plant as the runtime sees it.
#[derive(Clone, Serialize, Deserialize)]
pub struct Plant {
    sim: Option<Sim>,
    /// the start time (for the log only)
    t0: f64,
    /// What Model Exchange keeps beside the plant (the held noise, the rotors' last speeds).
    me: MeState,
    /// The F_max warning was logged (initialize runs again after each setter in Initialization
    /// Mode: one line, not one per run). Not serialized: a log-only flag.
    #[serde(skip)]
    warned_f_max: bool,
}

/// The Model Exchange states, in the order of the state vector (quad_plant::sim::me).
const STATES: [u32; me::N_STATES] = [
    V::StateX as u32,
    V::StateY as u32,
    V::StateZ as u32,
    V::StateVx as u32,
    V::StateVy as u32,
    V::StateVz as u32,
    V::StateQw as u32,
    V::StateQx as u32,
    V::StateQy as u32,
    V::StateQz as u32,
    V::StateP as u32,
    V::StateQ as u32,
    V::StateR as u32,
    V::StateFLag1 as u32,
    V::StateFLag2 as u32,
    V::StateFLag3 as u32,
    V::StateFLag4 as u32,
    V::StateGust as u32,
];
const DERIVATIVES: [u32; me::N_STATES] = [
    V::DerStateX as u32,
    V::DerStateY as u32,
    V::DerStateZ as u32,
    V::DerStateVx as u32,
    V::DerStateVy as u32,
    V::DerStateVz as u32,
    V::DerStateQw as u32,
    V::DerStateQx as u32,
    V::DerStateQy as u32,
    V::DerStateQz as u32,
    V::DerStateP as u32,
    V::DerStateQ as u32,
    V::DerStateR as u32,
    V::DerStateFLag1 as u32,
    V::DerStateFLag2 as u32,
    V::DerStateFLag3 as u32,
    V::DerStateFLag4 as u32,
    V::DerStateGust as u32,
];
const INDICATORS: [u32; me::N_INDICATORS] = [V::EventZ as u32, V::EventLift as u32];

static ME_INFO: MeInfo = MeInfo {
    states: &STATES,
    derivatives: &DERIVATIVES,
    event_indicators: &INDICATORS,
    needs_completed_integrator_step: true,
    derivative_dependencies: Some(&jacobian::DERIVATIVE_KNOWNS),
    output_dependencies: &jacobian::OUTPUT_KNOWNS,
};

fn inputs(io: &Store) -> Inputs {
    Inputs {
        cmd: vec4(io, [V::FCmd1, V::FCmd2, V::FCmd3, V::FCmd4]),
        loss: vec4(io, [V::Loss1, V::Loss2, V::Loss3, V::Loss4]),
        offset: vec4(io, [V::FOffset1, V::FOffset2, V::FOffset3, V::FOffset4]),
        wind: Vector3::new(io.real(V::WindX), io.real(V::WindY), io.real(V::WindZ)),
    }
}

/// One log line per plant event, times to the millisecond.
fn log_event(log: &mut Log, f: &str, t0: f64, ev: SimEvent) {
    match ev {
        SimEvent::FaultActive { rotor, loss, at } => log.info(
            LOG_PLANT,
            format_args!(
                "{f}: scheduled fault: rotor {rotor} loses {}% of its thrust from t = {}",
                Num((100.0 * loss).round()),
                Time(t0 + at)
            ),
        ),
        SimEvent::Touchdown { speed, crashed: true, at } => log.warning(format_args!(
            "{f}: the vehicle crashed at t = {} (touchdown at {} m/s)",
            Time(t0 + at),
            Num(speed)
        )),
        SimEvent::Touchdown { speed, at, .. } => {
            log.info(LOG_PLANT, format_args!("{f}: touchdown at t = {} at {} m/s", Time(t0 + at), Num(speed)))
        }
    }
}

fn vec4(io: &Store, v: [V; 4]) -> Vector4<f64> {
    Vector4::new(io.real(v[0]), io.real(v[1]), io.real(v[2]), io.real(v[3]))
}

/// The configuration, read once in fmi2ExitInitializationMode; `t0` is the start time (the
/// fault time is a time of the simulation, counted by the plant from the start).
pub fn config(io: &Store, t0: f64) -> SimConfig {
    SimConfig {
        vehicle: read_vehicle(io, VEHICLE),
        kind: if io.integer(V::Model) == 1 { ModelKind::Paper } else { ModelKind::RigidBody },
        f_max: io.real(V::FMax),
        thrust_limits: io.boolean(V::ThrustLimits),
        motor_tau: io.real(V::MotorTau),
        rotor_reaction: io.boolean(V::RotorReaction),
        pos0: Vector3::new(io.real(V::X0), io.real(V::Y0), io.real(V::Z0)),
        psi0: io.real(V::Psi0),
        ground: io.boolean(V::Ground),
        crash_speed: io.real(V::CrashSpeed),
        fault: (io.integer(V::FaultRotor) as usize, io.real(V::FaultTime) - t0, io.real(V::FaultLoss)),
        noise: [io.real(V::NoiseAngle), io.real(V::NoiseRate), io.real(V::NoisePos), io.real(V::NoiseVel)],
        seed: io.integer(V::Seed) as u64,
        max_substeps: io.integer(V::MaxSubsteps).max(1) as u64,
    }
}

impl Plant {
    pub fn sim(&self) -> Option<&Sim> {
        self.sim.as_ref()
    }

    /// Writes the outputs, with sensor noise drawn once for this communication point.
    fn write_outputs(&mut self, io: &mut Store) {
        let Some(sim) = self.sim.as_mut() else { return };
        let m = sim.measure();
        write_measurement(io, &m);
        write_states(sim, &self.me, io);
    }
}

/// The states and their derivatives (with the inputs now) into their variables; nothing for the
/// paper's model, which has no Model Exchange states.
fn write_states(sim: &Sim, me: &MeState, io: &mut Store) {
    if !sim.me_rigid() {
        return;
    }
    let (mut x, mut dx) = ([0.0; me::N_STATES], [0.0; me::N_STATES]);
    sim.me_states(&mut x);
    sim.me_derivatives(me, &inputs(io), sim.elapsed, &mut dx);
    // Absurd inputs (1e308 N) may overflow the derivatives: they keep their last values then
    // (GetDerivatives reports it; no variable ever holds an inf).
    let finite = dx.iter().all(|d| d.is_finite());
    for k in 0..me::N_STATES {
        io.reals[STATES[k] as usize] = x[k];
        if finite {
            io.reals[DERIVATIVES[k] as usize] = dx[k];
        }
    }
    let mut z = [0.0; me::N_INDICATORS];
    sim.me_indicators(&inputs(io), &mut z);
    for k in 0..me::N_INDICATORS {
        if z[k].is_finite() {
            io.reals[INDICATORS[k] as usize] = z[k];
        }
    }
}

/// The outputs of a measurement.
fn write_measurement(io: &mut Store, m: &Measurement) {
    {
        let groups = [
            ([V::X, V::Y, V::Z], m.pos),
            ([V::XDot, V::YDot, V::ZDot], m.vel),
            ([V::Phi, V::Theta, V::Psi], m.euler),
            ([V::PhiDot, V::ThetaDot, V::PsiDot], m.euler_rates),
            ([V::P, V::Q, V::R], m.body_rates),
        ];
        for (vrs, x) in groups {
            for (vr, xi) in vrs.into_iter().zip(x.iter()) {
                io.set_real(vr, *xi);
            }
        }
        for (k, vr) in [V::F1, V::F2, V::F3, V::F4].into_iter().enumerate() {
            io.set_real(vr, m.produced[k]);
        }
        io.set_boolean(V::OnGround, m.ground.on_ground);
        io.set_real(V::ImpactSpeed, m.ground.impact_speed);
        io.set_boolean(V::Crashed, m.ground.crashed);
        for (vr, w) in [V::WindAtX, V::WindAtY, V::WindAtZ].into_iter().zip(m.wind.iter()) {
            io.set_real(vr, *w);
        }
        io.set_real(V::Airspeed, m.airspeed);
    }
}

impl Model for Plant {
    fn info() -> &'static ModelInfo {
        &INFO
    }
    fn variables() -> &'static [Variable] {
        &VARIABLES
    }
    fn terminals() -> &'static [Terminal] {
        &TERMINALS
    }
    fn new() -> Self {
        Plant { sim: None, t0: 0.0, me: MeState::default(), warned_f_max: false }
    }

    fn initialize(&mut self, io: &mut Store, t: f64, log: &mut Log) -> Result<(), ModelError> {
        let cfg = config(io, t);
        let mut sim = Sim::with_environment(&cfg, &environment(io, t))?;
        let hover = cfg.vehicle.hover_thrust();
        if cfg.thrust_limits && cfg.f_max <= hover && !self.warned_f_max {
            self.warned_f_max = true;
            // Not refused: a user may mean to watch it fall (the controller refuses it).
            log.warning(format_args!(
                "{}: F_max = {} N is not above the hover thrust m g / 4 = {} N: four rotors cannot hold the \
                 vehicle (F_max is one rotor's largest thrust)",
                log.call(),
                Num(cfg.f_max),
                Num(hover)
            ));
        }
        sim.set_start_thrust(&inputs(io));
        self.sim = Some(sim);
        self.t0 = t;
        self.me = MeState::new(io.real(V::NoisePeriod));
        self.write_outputs(io);
        Ok(())
    }

    fn do_step(&mut self, io: &mut Store, _t: f64, h: f64, log: &mut Log) -> Result<(), ModelError> {
        let cmd = vec4(io, [V::FCmd1, V::FCmd2, V::FCmd3, V::FCmd4]);
        let loss = vec4(io, [V::Loss1, V::Loss2, V::Loss3, V::Loss4]);
        let offset = vec4(io, [V::FOffset1, V::FOffset2, V::FOffset3, V::FOffset4]);
        let wind = Vector3::new(io.real(V::WindX), io.real(V::WindY), io.real(V::WindZ));
        let t0 = self.t0;
        let sim = self.sim.as_mut().ok_or("the plant was not initialized")?;
        sim.set_wind_input(wind);
        let f = log.call();
        let stepped = sim.advance(&cmd, &loss, &offset, h, |ev| log_event(log, f, t0, ev));
        if let Err(e) = stepped {
            // Never a NaN or Inf on an output: the outputs keep their last values.
            return Err(format!(
                "{e} at t = {} (are the inputs physically sensible? F_cmd = [{}, {}, {}, {}])",
                Time(t0 + sim.elapsed),
                Num(cmd[0]),
                Num(cmd[1]),
                Num(cmd[2]),
                Num(cmd[3])
            )
            .into());
        }
        self.write_outputs(io);
        Ok(())
    }

    fn validate(&self) -> Result<(), ModelError> {
        if !self.t0.is_finite() {
            return Err(format!("the start time {} is not finite", Num(self.t0)).into());
        }
        self.me.check()?;
        match &self.sim {
            Some(s) => s.check().map_err(ModelError::from),
            None => Ok(()),
        }
    }

    fn model_exchange() -> Option<&'static MeInfo> {
        Some(&ME_INFO)
    }

    fn continuous(&mut self) -> Option<&mut dyn Continuous> {
        Some(self)
    }

    fn provides_directional_derivatives() -> bool {
        true
    }

    fn directional_derivative(
        &mut self,
        io: &Store,
        interface: Interface,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
        out: &mut [f64],
    ) -> Result<(), ModelError> {
        self.partials(io, interface, unknowns, knowns, seed, out)
    }
}

impl Plant {
    fn sim_mut(&mut self) -> Result<&mut Sim, ModelError> {
        self.sim.as_mut().ok_or_else(|| ModelError::from("the plant was not initialized"))
    }
}

/// Model Exchange: the importer's solver integrates the plant's states (quad_plant::sim::me).
impl Continuous for Plant {
    fn states(&self, x: &mut [f64]) {
        match &self.sim {
            Some(s) => s.me_states(x),
            None => x.fill(0.0),
        }
    }
    fn set_states(&mut self, x: &[f64]) {
        if let Some(s) = self.sim.as_mut() {
            s.me_set_states(x);
        }
    }
    fn derivatives(&mut self, io: &Store, t: f64, dx: &mut [f64]) -> Result<(), ModelError> {
        let t0 = self.t0;
        let sim = self.sim.as_ref().ok_or("the plant was not initialized")?;
        sim.me_derivatives(&self.me, &inputs(io), t - t0, dx);
        Ok(())
    }
    fn event_indicators(&mut self, io: &Store, _t: f64, z: &mut [f64]) -> Result<(), ModelError> {
        self.sim_mut()?.me_indicators(&inputs(io), z);
        Ok(())
    }
    fn refresh(&mut self, io: &mut Store, t: f64) -> Result<(), ModelError> {
        let t0 = self.t0;
        let Some(sim) = self.sim.as_mut() else { return Ok(()) };
        sim.elapsed = t - t0;
        let m = sim.me_measure(&self.me, &inputs(io));
        write_measurement(io, &m);
        write_states(sim, &self.me, io);
        Ok(())
    }
    fn update_discrete(&mut self, io: &mut Store, t: f64, log: &mut Log) -> Result<EventUpdate, ModelError> {
        let t0 = self.t0;
        let f = log.call();
        let sim = self.sim.as_mut().ok_or("the plant was not initialized")?;
        let u = sim
            .me_update(&mut self.me, &inputs(io), t - t0, |ev| log_event(log, f, t0, ev))
            .map_err(|e| format!("{e} at t = {}", Time(t)))?;
        Ok(EventUpdate {
            states_changed: u.states_changed,
            next_event_time: u.next_event.map(|e| e + t0),
            ..Default::default()
        })
    }
    fn completed_integrator_step(&mut self, _io: &mut Store, t: f64) -> Result<bool, ModelError> {
        let t0 = self.t0;
        self.sim_mut()?.me_completed_step(t - t0);
        Ok(false)
    }
}

fmi2_cs::export_fmu!(Plant);
fmi2_cs::export_fmu_me!(Plant);
// The FMI 3.0 interface of the same model: fmi3* symbols in the same library.
fmi3_cs::export_fmu3!(Plant);
