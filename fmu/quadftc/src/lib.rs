//! The controller FMU "quadftc": its variable table and its binding to the fmi2-cs runtime. The
//! control law is the quad-control crate; this file only wires the FMU's variables to it.
//!
//! Sampling (docs/design.md): a tick runs at every k Ts since the start time reached within a
//! step (inputs held over the step); outputs are those of the last tick; outputs before the
//! first step are those of tick 0, computed in fmi2ExitInitializationMode.
#![forbid(unsafe_code)]

use fmi_core::fmt::{Num, Time};
use fmi_core::{
    Category, Enumeration, Item, Log, Model, ModelError, ModelInfo, Start, Store, Terminal, Type, Variable,
};
use nalgebra::{Vector3, Vector4};
use quad_control::control::spin::SpinWeights;
use quad_control::control::{AsmcGains, PositionGains, ShapeLimits};
use quad_control::fdi::IndicatorRule;
use quad_control::supervisor::FtcMode;
use quad_control::{plausibility, Config, Controller, Event, Gains, Inputs, PartialRule};
use quad_fmu_common::{
    count_inputs, count_knowns, initial_outputs_depend_on, inputs_of, knowns, outputs_depend_on, read_vehicle,
    variable_table, with_vehicle,
};
use serde::{Deserialize, Serialize};

#[cfg(test)]
mod tests;

/// The FMI 3.0 terminals: the measurements in, the commands out (the plant's terminals of the
/// same kinds), and the references a master sets.
pub static TERMINALS: [Terminal; 3] = [
    quad_fmu_common::MEASUREMENTS,
    quad_fmu_common::COMMANDS,
    Terminal {
        name: "references",
        kind: "org.quadftc.references",
        matching_rule: "bus",
        description: "Where to fly: the position and yaw references and their feed-forward derivatives",
        members: &[
            "x_ref",
            "y_ref",
            "z_ref",
            "psi_ref",
            "x_ref_dot",
            "y_ref_dot",
            "z_ref_dot",
            "x_ref_ddot",
            "y_ref_ddot",
            "z_ref_ddot",
        ],
    },
];

/// ftc_mode's items (the values `config` reads).
pub const FTC_MODE: Enumeration = Enumeration {
    name: "FtcMode",
    description: "What the controller does once a rotor is diagnosed as failed",
    items: &[
        Item { name: "off", value: 0, description: "No reconfiguration: the fault is only reported" },
        Item {
            name: "paper_eq56",
            value: 1,
            description: "The paper's eq. (56); it needs negative thrust (thrust_limits = false on both FMUs)",
        },
        Item {
            name: "physical",
            value: 2,
            description: "Physical FTC: four rotors while they hold the vehicle, else the spin mode",
        },
    ],
};

/// body_rates_source's items.
pub const BODY_RATES_SOURCE: Enumeration = Enumeration {
    name: "BodyRatesSource",
    description: "Where the controller takes the body rates p, q, r from",
    items: &[
        Item { name: "inputs", value: 0, description: "The inputs p, q, r" },
        Item { name: "euler", value: 1, description: "Derived from the Euler angles and their rates" },
    ],
};

/// ftc_state's items (the output `write_outputs` writes).
pub const FTC_STATE: Enumeration = Enumeration {
    name: "FtcState",
    description: "The fault-tolerant control's state",
    items: &[
        Item { name: "healthy", value: 0, description: "No fault handled (healthy, or a fault only reported)" },
        Item {
            name: "four_rotors",
            value: 1,
            description: "Four-rotor mode: a partly failed rotor capped at what it gives, yaw given up first",
        },
        Item { name: "reconfigured", value: 2, description: "Reconfigured: the spin mode, or eq. (56)" },
    ],
};

variable_table! { V, OWN;
    Phi = Variable::input("phi", Phi, "rad", "Roll angle (ZYX Euler)"),
    Theta = Variable::input("theta", Theta, "rad", "Pitch angle"),
    Psi = Variable::input("psi", Psi, "rad", "Yaw angle (continuous)"),
    PhiDot = Variable::input("phi_dot", PhiDot, "rad/s", "Roll angle rate"),
    ThetaDot = Variable::input("theta_dot", ThetaDot, "rad/s", "Pitch angle rate"),
    PsiDot = Variable::input("psi_dot", PsiDot, "rad/s", "Yaw angle rate"),
    X = Variable::input("x", X, "m", "Position x"),
    Y = Variable::input("y", Y, "m", "Position y"),
    Z = Variable::input("z", Z, "m", "Altitude (z up)"),
    XDot = Variable::input("x_dot", XDot, "m/s", "Velocity x"),
    YDot = Variable::input("y_dot", YDot, "m/s", "Velocity y"),
    ZDot = Variable::input("z_dot", ZDot, "m/s", "Velocity z"),
    P = Variable::input("p", P, "rad/s", "Body rate about body x (used by the physical FTC mode)"),
    Q = Variable::input("q", Q, "rad/s", "Body rate about body y"),
    R = Variable::input("r", R, "rad/s", "Body rate about body z"),
    XRef = Variable::input("x_ref", XRef, "m", "Reference x"),
    YRef = Variable::input("y_ref", YRef, "m", "Reference y"),
    ZRef = Variable::input("z_ref", ZRef, "m", "Reference altitude"),
    PsiRef = Variable::input("psi_ref", PsiRef, "rad", "Reference heading (yaw), turned to the short way"),
    XRefDot = Variable::input("x_ref_dot", XRefDot, "m/s", "Feed-forward: reference velocity x"),
    YRefDot = Variable::input("y_ref_dot", YRefDot, "m/s", "Feed-forward: reference velocity y"),
    ZRefDot = Variable::input("z_ref_dot", ZRefDot, "m/s", "Feed-forward: reference velocity z"),
    XRefDdot = Variable::input("x_ref_ddot", XRefDdot, "m/s2", "Feed-forward: reference acceleration x"),
    YRefDdot = Variable::input("y_ref_ddot", YRefDdot, "m/s2", "Feed-forward: reference acceleration y"),
    ZRefDdot = Variable::input("z_ref_ddot", ZRefDdot, "m/s2", "Feed-forward: reference acceleration z"),
    FCmd1 = Variable::output("F_cmd_1", FCmd1, "N", "Thrust command of rotor 1 (+x)"),
    FCmd2 = Variable::output("F_cmd_2", FCmd2, "N", "Thrust command of rotor 2 (-y)"),
    FCmd3 = Variable::output("F_cmd_3", FCmd3, "N", "Thrust command of rotor 3 (-x)"),
    FCmd4 = Variable::output("F_cmd_4", FCmd4, "N", "Thrust command of rotor 4 (+y)"),
    UT = Variable::output("U_T", UT, "N", "Virtual control: total thrust"),
    UPhi = Variable::output("U_phi", UPhi, "N.m", "Virtual control: roll torque"),
    UTheta = Variable::output("U_theta", UTheta, "N.m", "Virtual control: pitch torque"),
    UPsi = Variable::output("U_psi", UPsi, "N.m", "Virtual control: yaw torque (0 once yaw is given up)"),
    PhiRef = Variable::output("phi_ref", PhiRef, "rad", "Roll set-point of eq. (55)"),
    ThetaRef = Variable::output("theta_ref", ThetaRef, "rad", "Pitch set-point of eq. (55)"),
    FO1 = Variable::output("f_o_1", FO1, "N", "Estimated lost thrust of rotor 1 (eq. 5)"),
    FO2 = Variable::output("f_o_2", FO2, "N", "Estimated lost thrust of rotor 2 (eq. 5)"),
    FO3 = Variable::output("f_o_3", FO3, "N", "Estimated lost thrust of rotor 3 (eq. 5)"),
    FO4 = Variable::output("f_o_4", FO4, "N", "Estimated lost thrust of rotor 4 (eq. 5)"),
    Level1 = Variable::output(
        "fault_level_1",
        Level1,
        "1",
        "Estimated loss of effectiveness of rotor 1: f_o_1 / commanded thrust (compared with d_T)"
    ),
    Level2 = Variable::output("fault_level_2", Level2, "1", "Estimated loss of effectiveness of rotor 2"),
    Level3 = Variable::output("fault_level_3", Level3, "1", "Estimated loss of effectiveness of rotor 3"),
    Level4 = Variable::output("fault_level_4", Level4, "1", "Estimated loss of effectiveness of rotor 4"),
    Flag1 = Variable::discrete_output("fault_flag_1", Flag1, Type::Boolean, "Eq. (30) indicator of rotor 1 (latched)"),
    Flag2 = Variable::discrete_output("fault_flag_2", Flag2, Type::Boolean, "Eq. (30) indicator of rotor 2 (latched)"),
    Flag3 = Variable::discrete_output("fault_flag_3", Flag3, Type::Boolean, "Eq. (30) indicator of rotor 3 (latched)"),
    Flag4 = Variable::discrete_output("fault_flag_4", Flag4, Type::Boolean, "Eq. (30) indicator of rotor 4 (latched)"),
    FailedRotor = Variable::discrete_output(
        "failed_rotor",
        FailedRotor,
        Type::Integer { min: Some(0), max: Some(4) },
        "The rotor diagnosed as failed (1..4; 0 none)"
    ),
    FtcActive = Variable::discrete_output(
        "ftc_active",
        FtcActive,
        Type::Boolean,
        "The fault is handled: four-rotor mode or reconfigured (ftc_state)"
    ),
    FtcState = Variable::discrete_output(
        "ftc_state",
        FtcState,
        Type::Integer { min: Some(0), max: Some(2) },
        "State of the fault-tolerant control: healthy, four-rotor mode or reconfigured"
    ).enumeration(&FTC_STATE),
    Loe1 = Variable::output(
        "loe_1",
        Loe1,
        "1",
        "Loss of effectiveness of rotor 1 from the observer's torque channels"
    )
    .details("Loss of effectiveness of rotor 1 from the observer's torque channels (single-fault hypothesis; \
         partial-loss rule)"),
    Loe2 = Variable::output("loe_2", Loe2, "1", "Loss of effectiveness of rotor 2 from the torque channels"),
    Loe3 = Variable::output("loe_3", Loe3, "1", "Loss of effectiveness of rotor 3 from the torque channels"),
    Loe4 = Variable::output("loe_4", Loe4, "1", "Loss of effectiveness of rotor 4 from the torque channels"),
    Sat1 = Variable::discrete_output("saturated_1", Sat1, Type::Boolean, "The command of rotor 1 sits at 0 or F_max"),
    Sat2 = Variable::discrete_output("saturated_2", Sat2, Type::Boolean, "The command of rotor 2 sits at 0 or F_max"),
    Sat3 = Variable::discrete_output("saturated_3", Sat3, Type::Boolean, "The command of rotor 3 sits at 0 or F_max"),
    Sat4 = Variable::discrete_output("saturated_4", Sat4, Type::Boolean, "The command of rotor 4 sits at 0 or F_max"),
    Ts = Variable::parameter(
        "Ts",
        Ts,
        "s",
        1e-3,
        "Internal sample time of the controller (observer T)"
    ).min(1e-5).max(0.1),
    FtcModeP = Variable::typed_parameter(
        "ftc_mode",
        FtcModeP,
        Type::Integer { min: Some(0), max: Some(2) },
        Start::Integer(2),
        "Reconfiguration after a diagnosed rotor failure: off, the paper's eq. (56) or physical"
    ).enumeration(&FTC_MODE),
    FMax = Variable::parameter("F_max", FMax, "N", 3.985, "Thrust ceiling per rotor (match the plant's)").min(0.0),
    ThrustLimits = Variable::typed_parameter(
        "thrust_limits",
        ThrustLimits,
        Type::Boolean,
        Start::Boolean(true),
        "true: every command in [0, F_max]; false: the paper's idealisation (commands may be negative)"
    ),
    BodyRatesSource = Variable::typed_parameter(
        "body_rates_source",
        BodyRatesSource,
        Type::Integer { min: Some(0), max: Some(1) },
        Start::Integer(0),
        "Body rates from the inputs p, q, r or derived from the Euler angles and rates"
    ).enumeration(&BODY_RATES_SOURCE),
    DT = Variable::parameter(
        "d_T",
        DT,
        "1",
        0.7,
        "Threshold of the fault indicators (eq. 30) on the estimated loss of effectiveness"
    ).tunable().min(0.0),
    TTrigger = Variable::parameter(
        "t_trigger",
        TTrigger,
        "s",
        1e-3,
        "Time a fault level must stay above d_T before the flag"
    ).tunable().min(0.0),
    SatLevel = Variable::parameter(
        "sat_level",
        SatLevel,
        "1",
        0.5,
        "With thrust limits: a rotor commanded at F_max whose level exceeds this is flagged too (0 disables)"
    ).tunable().min(0.0),
    ObsLambda = Variable::parameter(
        "obs_Lambda",
        ObsLambda,
        "1",
        5.0,
        "Observer: fault estimation gain Lambda (eq. 19)"
    ).min(0.0),
    ObsAlpha = Variable::parameter(
        "obs_alpha",
        ObsAlpha,
        "1",
        1e-4,
        "Observer: sliding gain adaptation rate (not in the paper)"
    ).min(0.0),
    ObsLk = Variable::parameter(
        "obs_l_k",
        ObsLk,
        "1",
        1e-3,
        "Observer: k_hat adaptation rate (not in the paper)"
    ).min(0.0),
    ObsSMax = Variable::parameter("obs_s_max", ObsSMax, "1", 0.005, "Observer: bound of the sliding gain s").min(0.0),
    ObsKMax = Variable::parameter(
        "obs_k_max",
        ObsKMax,
        "1",
        1.0,
        "Observer: bound of the adaptive gain k_hat"
    ).min(0.0),
    CPhi = Variable::parameter("c_phi", CPhi, "1/s", 16.0, "ASMC sliding surface c, roll (eq. 44)").tunable().min(0.0),
    CTheta = Variable::parameter("c_theta", CTheta, "1/s", 16.0, "ASMC sliding surface c, pitch").tunable().min(0.0),
    CPsi = Variable::parameter("c_psi", CPsi, "1/s", 8.0, "ASMC sliding surface c, yaw").tunable().min(0.0),
    VPhi = Variable::parameter("v_phi", VPhi, "1/s2", 64.0, "ASMC integral weight v, roll (eq. 44)").tunable().min(0.0),
    VTheta = Variable::parameter("v_theta", VTheta, "1/s2", 64.0, "ASMC integral weight v, pitch").tunable().min(0.0),
    VPsi = Variable::parameter("v_psi", VPsi, "1/s2", 16.0, "ASMC integral weight v, yaw").tunable().min(0.0),
    Gamma0Phi = Variable::parameter(
        "Gamma0_phi",
        Gamma0Phi,
        "rad/s2",
        5.0,
        "ASMC initial switching gain, roll"
    ).min(0.0),
    Gamma0Theta = Variable::parameter(
        "Gamma0_theta",
        Gamma0Theta,
        "rad/s2",
        5.0,
        "ASMC initial switching gain, pitch"
    ).min(0.0),
    Gamma0Psi = Variable::parameter(
        "Gamma0_psi",
        Gamma0Psi,
        "rad/s2",
        2.0,
        "ASMC initial switching gain, yaw"
    ).min(0.0),
    Alpha1Phi = Variable::parameter(
        "alpha1_phi",
        Alpha1Phi,
        "1",
        2.0,
        "ASMC switching gain adaptation, roll (eq. 47)"
    ).tunable().min(0.0),
    Alpha1Theta = Variable::parameter(
        "alpha1_theta",
        Alpha1Theta,
        "1",
        2.0,
        "ASMC switching gain adaptation, pitch"
    ).tunable().min(0.0),
    Alpha1Psi = Variable::parameter(
        "alpha1_psi",
        Alpha1Psi,
        "1",
        1.0,
        "ASMC switching gain adaptation, yaw"
    ).tunable().min(0.0),
    Alpha2Phi = Variable::parameter(
        "alpha2_phi",
        Alpha2Phi,
        "1",
        100.0,
        "RBF weight adaptation, roll (eq. 48)"
    ).tunable().min(0.0),
    Alpha2Theta = Variable::parameter(
        "alpha2_theta",
        Alpha2Theta,
        "1",
        100.0,
        "RBF weight adaptation, pitch"
    ).tunable().min(0.0),
    Alpha2Psi = Variable::parameter("alpha2_psi", Alpha2Psi, "1", 5.0, "RBF weight adaptation, yaw").tunable().min(0.0),
    SmcLayer = Variable::parameter(
        "smc_layer",
        SmcLayer,
        "rad/s",
        0.5,
        "Boundary layer of sat(s) (Remark 3)"
    ).tunable().min(0.0),
    GammaMax = Variable::parameter(
        "Gamma_max",
        GammaMax,
        "rad/s2",
        50.0,
        "Bound of the adaptive switching gain"
    ).tunable().min(0.0),
    WMax = Variable::parameter(
        "W_max",
        WMax,
        "rad/s2",
        50.0,
        "Bound of the norm of the RBF weights"
    ).tunable().min(0.0),
    RbfSigma = Variable::parameter("rbf_sigma", RbfSigma, "1", 2.0, "Width of the RBF nodes (eq. 40)").min(1e-6),
    KpX = Variable::parameter("Kp_x", KpX, "1/s2", 4.0, "Position PID Kp, x (eq. 54)").tunable().min(0.0),
    KpY = Variable::parameter("Kp_y", KpY, "1/s2", 4.0, "Position PID Kp, y").tunable().min(0.0),
    KpZ = Variable::parameter("Kp_z", KpZ, "1/s2", 36.0, "Position PID Kp, z").tunable().min(0.0),
    KdX = Variable::parameter("Kd_x", KdX, "1/s", 4.0, "Position PID Kd, x").tunable().min(0.0),
    KdY = Variable::parameter("Kd_y", KdY, "1/s", 4.0, "Position PID Kd, y").tunable().min(0.0),
    KdZ = Variable::parameter("Kd_z", KdZ, "1/s", 12.0, "Position PID Kd, z").tunable().min(0.0),
    KiX = Variable::parameter("Ki_x", KiX, "1/s3", 0.5, "Position PID Ki, x").tunable().min(0.0),
    KiY = Variable::parameter("Ki_y", KiY, "1/s3", 0.5, "Position PID Ki, y").tunable().min(0.0),
    KiZ = Variable::parameter("Ki_z", KiZ, "1/s3", 12.0, "Position PID Ki, z").tunable().min(0.0),
    TiltMax = Variable::parameter(
        "tilt_max",
        TiltMax,
        "rad",
        0.5,
        "Largest tilt the position loop asks for"
    ).tunable().min(0.0).max(1.4),
    FilterWn = Variable::parameter(
        "filter_wn",
        FilterWn,
        "rad/s",
        20.0,
        "Natural frequency of the attitude set-point filter"
    ).tunable().min(0.0).display_unit(None),
    SpinQRate = Variable::parameter(
        "spin_q_rate",
        SpinQRate,
        "1",
        1.0,
        "ftc_mode 2: LQR weight on the body rates p, q"
    ).min(0.0),
    SpinQDir = Variable::parameter(
        "spin_q_dir",
        SpinQDir,
        "1",
        1e3,
        "ftc_mode 2: LQR weight on the thrust-direction error n_x, n_y"
    ).min(0.0),
    SpinRTorque = Variable::parameter(
        "spin_r_torque",
        SpinRTorque,
        "1",
        1e2,
        "ftc_mode 2: LQR weight on the torque"
    ).min(1e-12),
    OppositeFraction = Variable::parameter(
        "opposite_fraction",
        OppositeFraction,
        "1",
        0.0,
        "ftc_mode 2: thrust of the rotor opposite the failed one, share of its neighbours' (0: stopped)"
    )
    .details("ftc_mode 2: largest thrust of the rotor opposite the failed one, as a fraction of its neighbours' mean: the tilted spin (0: stopped)").min(0.0).max(1.0),
    LandAfterFault = Variable::typed_parameter(
        "land_after_fault",
        LandAfterFault,
        Type::Boolean,
        Start::Boolean(false),
        "After a handled failure, descend at land_rate and touch down"
    ),
    LandRate = Variable::parameter(
        "land_rate",
        LandRate,
        "m/s",
        0.3,
        "Descent rate of the emergency landing"
    ).tunable().min(0.0),
    NConfirm = Variable::typed_parameter(
        "n_confirm",
        NConfirm,
        Type::Integer { min: Some(1), max: Some(10) },
        Start::Integer(1),
        "Consecutive measurements (communication points) a fault level must exceed d_T at before the flag"
    ).tunable(),
    MotorTau = Variable::parameter(
        "motor_tau",
        MotorTau,
        "s",
        0.0,
        "Time constant of the rotors' first-order lag: set it to your plant's (0: not told)"
    )
    .details("Time constant of the rotors' first-order lag: set it to your plant's motor time constant. Every loop then \
         uses the modelled produced thrust, and the spin-mode LQR is designed with the rotors' states (0: not told; \
         with thrust_limits the spin mode is then designed for 10 ms and the diagnosis allows for 20 ms)").min(0.0).max(1.0),
    RotorReaction = Variable::typed_parameter(
        "rotor_reaction",
        RotorReaction,
        Type::Boolean,
        Start::Boolean(true),
        "The plant's rotors give the body their reaction torque -J_m dOmega/dt (false: the paper's eq. 1)"
    )
    .details("The plant's rotors give the body the reaction torque -J_m dOmega/dt of their speed changes, as real \
         rotors do: the observer models it and the yaw command is shaped for it. Set false for a plant without \
         it (the paper's eq. 1)"),
    CommStep = Variable::parameter(
        "comm_step",
        CommStep,
        "s",
        0.0,
        "The master's communication step if longer than Ts, for the spin-mode design (0: Ts)"
    )
    .details("The master's communication step, if longer than Ts (e.g. 0.02): the spin-mode LQR is designed for a loop \
         sampled at it with one step of delay (0: Ts)").min(0.0).max(0.1),
    SpinAugQRate = Variable::parameter(
        "spin_aug_q_rate",
        SpinAugQRate,
        "1",
        1.0,
        "ftc_mode 2, lag design: LQR weight on the body rates p, q"
    )
    .details("ftc_mode 2, the lag design (thrust_limits, motor_tau or comm_step): LQR weight on the body rates p, q").min(0.0),
    SpinAugQDir = Variable::parameter(
        "spin_aug_q_dir",
        SpinAugQDir,
        "1",
        300.0,
        "ftc_mode 2, lag design: LQR weight on the thrust-direction error"
    )
    .details("ftc_mode 2, the lag design (thrust_limits, motor_tau or comm_step): LQR weight on the thrust-direction error").min(0.0),
    SpinAugRTorque = Variable::parameter(
        "spin_aug_r_torque",
        SpinAugRTorque,
        "1",
        300.0,
        "ftc_mode 2, lag design: LQR weight on the torque (motor_tau 0: 100)"
    )
    .details("ftc_mode 2, the lag design (thrust_limits, motor_tau or comm_step): LQR weight on the torque, with a lag \
         told (motor_tau 0: 100)").min(1e-12),
    SpinAugRMin = Variable::parameter(
        "spin_aug_r_min",
        SpinAugRMin,
        "rad/s",
        5.5,
        "ftc_mode 2, lag design: below this yaw rate, the gain of this rate (motor_tau 0: 5 rad/s)"
    )
    .details("ftc_mode 2, the lag design (thrust_limits, motor_tau or comm_step): below this yaw rate the spin-mode gain \
         of this rate is used, with a lag told (motor_tau 0: 5 rad/s)").min(0.1).max(40.0),
    SpinBoost = Variable::parameter(
        "spin_boost",
        SpinBoost,
        "s",
        0.2,
        "ftc_mode 2, lag design: time after the switch the two rotors give at least spin_boost_thrust"
    )
    .details("ftc_mode 2, the lag design (thrust_limits, motor_tau or comm_step): for this long after the switch the two \
         remaining rotors give at least spin_boost_thrust (their torque first)").tunable().min(0.0),
    SpinBoostThrust = Variable::parameter(
        "spin_boost_thrust",
        SpinBoostThrust,
        "1",
        1.25,
        "Collective thrust of the spin-up boost, in m g"
    ).tunable().min(0.0),
    PartialLosses = Variable::typed_parameter(
        "partial_losses",
        PartialLosses,
        Type::Boolean,
        Start::Boolean(true),
        "ftc_mode 2 with limits: a partly failed rotor flies on, capped (four-rotor mode)"
    )
    .details("ftc_mode 2 with thrust limits: a partially failed rotor keeps working, capped at what it still gives \
         (four-rotor mode); the spin mode only when what remains cannot hold the vehicle"),
    PartialLevel = Variable::parameter(
        "partial_level",
        PartialLevel,
        "1",
        0.3,
        "Partial-loss rule: flag a rotor whose loe_i exceeds this for partial_time"
    )
    .details("Partial-loss rule: flag a rotor whose loss of effectiveness from the torque channels (loe_i) exceeds this \
         for partial_time").tunable().min(0.0),
    PartialTime = Variable::parameter(
        "partial_time",
        PartialTime,
        "s",
        0.01,
        "Partial-loss rule: time loe_i must stay above partial_level"
    ).tunable().min(0.0),
    PartialMargin = Variable::parameter(
        "partial_margin",
        PartialMargin,
        "1",
        0.2,
        "Four-rotor mode holds while 2 F_max (1 + eta) >= (1 + partial_margin) m g"
    )
    .details("Four-rotor mode holds while 2 F_max (1 + eta) >= (1 + partial_margin) m g, eta the remaining effectiveness").tunable().min(0.0),
    PartialEtaMin = Variable::parameter(
        "partial_eta_min",
        PartialEtaMin,
        "1",
        0.2,
        "Smallest remaining effectiveness flown on four rotors"
    ).tunable().min(0.0).max(1.0),
    TotalLevel = Variable::parameter(
        "total_level",
        TotalLevel,
        "1",
        1.2,
        "A d_T flag with loe_i at least this is a total loss: the spin mode at once"
    )
    .details("A d_T flag with loe_i at least this (1 ms steps; 0.95 at longer ones) is a total loss: the spin mode at once").tunable().min(0.0),
    EscalateTime = Variable::parameter(
        "escalate_time",
        EscalateTime,
        "s",
        0.03,
        "Four-rotor mode: time it may not hold the vehicle before the spin mode"
    ).tunable().min(0.0),
    EtaFilter = Variable::parameter(
        "eta_filter",
        EtaFilter,
        "s",
        0.05,
        "Four-rotor mode: time constant of the estimate of the remaining effectiveness"
    ).tunable().min(0.0),
    MaxStepTicks = Variable::typed_parameter(
        "max_step_ticks",
        MaxStepTicks,
        Type::Integer { min: Some(1), max: None },
        Start::Integer(3_600_000),
        "Most controller ticks one fmi2DoStep may run; a longer step is refused"
    )
    .details("Most controller ticks one fmi2DoStep may run (default: 1 hour at Ts = 1 ms); a longer step is refused \
         with fmi2Error before any work"),
    OppositeTiltMax = Variable::parameter(
        "opposite_tilt_max",
        OppositeTiltMax,
        "rad",
        0.1,
        "ftc_mode 2: largest tilt of the spin axis in the body that the opposite rotor's share may ask for"
    ).min(0.0).max(1.0),
    PlanWindow = Variable::parameter(
        "plan_window",
        PlanWindow,
        "s",
        2.0,
        "ftc_mode 2, limits, motor_tau told: time after the switch the transition is planned (0: off)"
    )
    .details("ftc_mode 2 with limits and motor_tau told: how long after the switch the transition is planned by \
         rollout at a low thrust margin (0: the spin-mode law alone)").min(0.0),
    PlanHorizon = Variable::parameter(
        "plan_horizon",
        PlanHorizon,
        "s",
        0.8,
        "Planned transition: the prediction horizon"
    ).min(0.0).max(2.0),
    PlanMargin = Variable::parameter(
        "plan_margin",
        PlanMargin,
        "1",
        1.3,
        "Planned transition: only below this thrust margin (2 F_max over the weight)"
    )
    .details("Planned transition: only below this thrust margin, 2 F_max over the plant's weight as the altitude \
         loop found it").min(0.0),
    SpinProbe = Variable::parameter(
        "spin_probe",
        SpinProbe,
        "1",
        0.15,
        "ftc_mode 2: share of F_max the failed rotor is probed with in the spin mode (0: off)"
    )
    .details("ftc_mode 2 with limits and partial_losses: the spin mode entered with nothing known of the failed \
         rotor (a flag read as total) commands it this share of F_max for 0.25 s, reads from the body rates \
         what it still gives and flies that with its opposite matched (0: off)").min(0.0).max(1.0),
    PlanTilt = Variable::parameter(
        "plan_tilt",
        PlanTilt,
        "rad",
        0.2,
        "Planned transition: largest tilt of the spin axis in the tilted spin (0: never)"
    )
    .details("Planned transition: the largest tilt of the spin axis in the body of the tilted spin (the opposite \
         rotor on) that the plan may enter where it predicts at least 2 cm less altitude error (0: never; no \
         effect with opposite_fraction > 0)").min(0.0).max(1.0),
    ShapeReferences = Variable::typed_parameter(
        "shape_references",
        ShapeReferences,
        Type::Boolean,
        Start::Boolean(true),
        "Fly a jump of x_ref .. psi_ref (a raw step) as a motion within ref_speed, ref_accel, ref_jerk"
    ),
    RefSpeed = Variable::parameter("ref_speed", RefSpeed, "m/s", 2.0, "Shaped references: horizontal speed")
        .tunable()
        .min(0.01),
    RefAccel = Variable::parameter("ref_accel", RefAccel, "m/s2", 2.0, "Shaped references: acceleration")
        .tunable()
        .min(0.01),
    RefJerk = Variable::parameter("ref_jerk", RefJerk, "m/s3", 8.0, "Shaped references: jerk").tunable().min(0.01),
    RefClimb = Variable::parameter("ref_climb", RefClimb, "m/s", 1.0, "Shaped references: climb rate")
        .tunable()
        .min(0.01),
    RefSink = Variable::parameter("ref_sink", RefSink, "m/s", 0.5, "Shaped references: sink rate")
        .tunable()
        .min(0.01),
    RefYawRate = Variable::parameter("ref_yaw_rate", RefYawRate, "rad/s", 1.0, "Shaped references: yaw rate")
        .tunable()
        .min(0.01),
    RefJump = Variable::parameter(
        "ref_jump",
        RefJump,
        "1",
        0.05,
        "Shaped references: the smallest jump shaped [m, rad] (beyond the feed-forward velocity)"
    ).tunable().min(0.0),
    RotorDragX = Variable::parameter("rotor_drag_x", RotorDragX, "N.s/m", 0.0, "The plant's rotor drag dx (fed forward)")
        .min(0.0),
    RotorDragY = Variable::parameter("rotor_drag_y", RotorDragY, "N.s/m", 0.0, "The plant's rotor drag dy").min(0.0),
    RotorDragZ = Variable::parameter("rotor_drag_z", RotorDragZ, "N.s/m", 0.0, "The plant's rotor drag dz").min(0.0),
    ParasiticDragX =
        Variable::parameter("parasitic_drag_x", ParasiticDragX, "N.s2/m2", 0.0, "The plant's parasitic drag cx (fed forward)")
            .min(0.0),
    ParasiticDragY =
        Variable::parameter("parasitic_drag_y", ParasiticDragY, "N.s2/m2", 0.0, "The plant's parasitic drag cy").min(0.0),
    ParasiticDragZ =
        Variable::parameter("parasitic_drag_z", ParasiticDragZ, "N.s2/m2", 0.0, "The plant's parasitic drag cz").min(0.0),
}

static TABLE: [Variable; V::COUNT + 15] = with_vehicle(OWN);
/// The knowns of Initialization Mode: the initial outputs are those of tick 0, a full pass of
/// the control law, which reads every input and parameter.
static KNOWNS: [u32; count_knowns(&TABLE)] = knowns(&TABLE);
/// Between steps every output depends on every input (direct feedthrough): read after the
/// inputs of a communication point are set, the outputs are those of that point's tick, whose
/// command answers its own measurement (`Model::answer`); read before, those of the last tick.
static INPUTS: [u32; count_inputs(&TABLE)] = inputs_of(&TABLE);

/// The table: the controller's own variables, then the vehicle (value references from V::COUNT).
pub static VARIABLES: [Variable; V::COUNT + 15] = outputs_depend_on(initial_outputs_depend_on(TABLE, &KNOWNS), &INPUTS);
const VEHICLE: u32 = V::COUNT as u32;

static INFO: ModelInfo = ModelInfo {
    model_identifier: "quadftc",
    model_name: "quadftc",
    description: "Quadcopter fault diagnosis (adaptive sliding-mode Thau observer) and fault-tolerant control \
        (adaptive sliding-mode attitude control with RBF, PID position control, reconfiguration after a total rotor \
        loss) after Nguyen & Hong, Energies 2019, 12(6), 1139",
    author: "quadftc developers",
    version: env!("CARGO_PKG_VERSION"),
    extra_log_categories: &[("fdi", "Fault diagnosis: detections"), ("ftc", "Fault-tolerant control: mode switches")],
    default_start: 0.0,
    default_stop: 44.0,
    default_step: 1e-3,
};

const LOG_FDI: Category = Category::model(0);
const LOG_FTC: Category = Category::model(1);

/// The documentation's "connect and run" section (the core adds the terminals, the variables and
/// the enumerations from the tables); quickstart.png is packaged beside index.html.
pub const DOC_HTML: &str = "<h2>Connect and run</h2>
<p><img src=\"quickstart.png\" width=\"640\" alt=\"Position and rotor thrusts: rotor 2 lost at 10 s in hover\"><br>
<small>Hover at 1 m, a total loss of rotor 2 at 10 s: the controller flags it 5 ms later and flies on the three \
rotors left (position above, rotor thrusts below).</small></p>
<ol><li>Connect every output of the plant quadplant.fmu to the input of the same name here (phi .. z_dot, p, q, r: \
the terminal <code>measurements</code>) and the outputs F_cmd_1..F_cmd_4 to the plant's inputs of the same names \
(the terminal <code>commands</code>). Without p, q, r set body_rates_source = euler.</li>
<li>Set where to fly: z_ref (x_ref, y_ref, psi_ref; the terminal <code>references</code>), and on the plant its \
start z0 = z_ref to start in hover.</li>
<li>At each communication point set this FMU's inputs first, then read its commands: they answer the measurement \
of the same point (direct feedthrough). Step 1 ms; for a longer step (up to 20 ms) set comm_step to it.</li>
<li>Inject the fault on the plant (its input loss_2 = 1 at 10 s, or its parameters fault_rotor = 2, \
fault_time = 10) and watch failed_rotor, ftc_state and fault_flag_1..4.</li></ol>
<p>The controller ticks every Ts = 1 ms whatever the communication step; inputs are held over a step. \
ftc_mode = paper_eq56 is the paper's reconfiguration (eq. 56), which needs negative rotor thrust: set \
thrust_limits = false on both FMUs to reproduce the paper.</p>";

fn v3(io: &Store, a: V, b: V, c: V) -> Vector3<f64> {
    Vector3::new(io.real(a), io.real(b), io.real(c))
}

/// The fixed configuration, read once in fmi2ExitInitializationMode.
pub fn config(io: &Store) -> Config {
    Config {
        vehicle: read_vehicle(io, VEHICLE),
        ts: io.real(V::Ts),
        ftc: FtcMode::from_int(io.integer(V::FtcModeP)),
        f_max: io.real(V::FMax),
        thrust_limits: io.boolean(V::ThrustLimits),
        body_rates_from_euler: io.integer(V::BodyRatesSource) == 1,
        obs: [io.real(V::ObsLambda), io.real(V::ObsAlpha), io.real(V::ObsLk), io.real(V::ObsSMax), io.real(V::ObsKMax)],
        spin: SpinWeights {
            q_rate: io.real(V::SpinQRate),
            q_dir: io.real(V::SpinQDir),
            r_torque: io.real(V::SpinRTorque),
        },
        opposite_fraction: io.real(V::OppositeFraction),
        opposite_tilt_max: io.real(V::OppositeTiltMax),
        plan_window: io.real(V::PlanWindow),
        plan_horizon: io.real(V::PlanHorizon),
        plan_margin: io.real(V::PlanMargin),
        plan_tilt: io.real(V::PlanTilt),
        spin_probe: io.real(V::SpinProbe),
        land_after_fault: io.boolean(V::LandAfterFault),
        max_step_ticks: io.integer(V::MaxStepTicks).max(1) as u64,
        motor_tau: io.real(V::MotorTau),
        comm_step: io.real(V::CommStep),
        spin_aug: SpinWeights {
            q_rate: io.real(V::SpinAugQRate),
            q_dir: io.real(V::SpinAugQDir),
            r_torque: io.real(V::SpinAugRTorque),
        },
        spin_aug_r_min: io.real(V::SpinAugRMin),
        partial_losses: io.boolean(V::PartialLosses),
        rotor_reaction: io.boolean(V::RotorReaction),
        shape_references: io.boolean(V::ShapeReferences),
        aero: quad_model::aero::Aero {
            rotor_drag: v3(io, V::RotorDragX, V::RotorDragY, V::RotorDragZ),
            parasitic: v3(io, V::ParasiticDragX, V::ParasiticDragY, V::ParasiticDragZ),
        },
    }
}

/// The tunable gains as they are in the store now (they may change at a communication point).
pub fn gains(io: &Store, cfg: &Config) -> Gains {
    let att = |c: V, v: V, g0: V, a1: V, a2: V| AsmcGains {
        c: io.real(c),
        v: io.real(v),
        gamma0: io.real(g0),
        alpha1: io.real(a1),
        alpha2: io.real(a2),
        phi: io.real(V::SmcLayer).max(1e-9),
        gamma_max: io.real(V::GammaMax),
        w_max: io.real(V::WMax),
        sigma: io.real(V::RbfSigma),
        int_max: 1.0,
    };
    let ticks = |v: V| ((io.real(v) / cfg.ts) - 1e-9).ceil().max(1.0) as u32;
    Gains {
        rule: IndicatorRule {
            d_t: io.real(V::DT),
            n_trigger: ((io.real(V::TTrigger) / cfg.ts) - 1e-9).ceil().max(1.0) as u32,
            cmd_floor: 0.1 * cfg.vehicle.hover_thrust(),
            sat_level: io.real(V::SatLevel),
            n_confirm: io.integer(V::NConfirm).max(1) as u32,
        },
        att: [
            att(V::CPhi, V::VPhi, V::Gamma0Phi, V::Alpha1Phi, V::Alpha2Phi),
            att(V::CTheta, V::VTheta, V::Gamma0Theta, V::Alpha1Theta, V::Alpha2Theta),
            att(V::CPsi, V::VPsi, V::Gamma0Psi, V::Alpha1Psi, V::Alpha2Psi),
        ],
        pos: PositionGains {
            kp: v3(io, V::KpX, V::KpY, V::KpZ),
            kd: v3(io, V::KdX, V::KdY, V::KdZ),
            ki: v3(io, V::KiX, V::KiY, V::KiZ),
            tilt_max: io.real(V::TiltMax),
            int_max: 2.0,
        },
        filter_wn: io.real(V::FilterWn),
        land_rate: io.real(V::LandRate),
        partial: PartialRule {
            level: io.real(V::PartialLevel),
            n_ticks: ticks(V::PartialTime),
            margin: io.real(V::PartialMargin),
            eta_min: io.real(V::PartialEtaMin),
            total_level: io.real(V::TotalLevel),
            n_escalate: ticks(V::EscalateTime),
            eta_filter: io.real(V::EtaFilter),
        },
        spin_boost: io.real(V::SpinBoost),
        spin_boost_thrust: io.real(V::SpinBoostThrust),
        shape: ShapeLimits {
            speed: io.real(V::RefSpeed),
            accel: io.real(V::RefAccel),
            jerk: io.real(V::RefJerk),
            climb: io.real(V::RefClimb),
            sink: io.real(V::RefSink),
            yaw_rate: io.real(V::RefYawRate),
            jump: io.real(V::RefJump),
        },
    }
}

pub fn inputs(io: &Store) -> Inputs {
    Inputs {
        euler: v3(io, V::Phi, V::Theta, V::Psi),
        euler_rates: v3(io, V::PhiDot, V::ThetaDot, V::PsiDot),
        pos: v3(io, V::X, V::Y, V::Z),
        vel: v3(io, V::XDot, V::YDot, V::ZDot),
        body_rates: v3(io, V::P, V::Q, V::R),
        r: v3(io, V::XRef, V::YRef, V::ZRef),
        dr: v3(io, V::XRefDot, V::YRefDot, V::ZRefDot),
        ddr: v3(io, V::XRefDdot, V::YRefDdot, V::ZRefDdot),
        psi_ref: io.real(V::PsiRef),
    }
}

/// The controller FMU.
#[derive(Clone, Serialize, Deserialize)]
pub struct QuadFtc {
    pub ctrl: Option<Controller>,
    /// the start time (for the log only: the control law counts time from the start)
    t0: f64,
    /// Direct feedthrough: the controller before this communication point's tick (its design
    /// shared), and the inputs that tick answered. Inputs set again before the step
    /// run the tick again from here, so the outputs always answer the inputs last set.
    before: Option<Controller>,
    answered_with: Inputs,
    /// The gains of the tunable parameters and the store's parameters_version they were read
    /// at: read again only after a parameter was set (reading them costs more than the rest
    /// of the binding's step). Not serialized: a restored model reads them again.
    #[serde(skip)]
    gains: Option<(u64, Gains)>,
    /// the plausibility warnings logged so far (bits: quad_control::plausibility's causes,
    /// NO_INPUTS, LONG_STEP), each once per run
    #[serde(default)]
    reported: u8,
}

/// The feed-forward inputs (Plausibility::ff_var) and the references they are derivatives of.
const FEED_FORWARDS: [&str; 6] = ["x_ref_dot", "y_ref_dot", "z_ref_dot", "x_ref_ddot", "y_ref_ddot", "z_ref_ddot"];
const REFERENCES: [&str; 6] = ["x_ref", "y_ref", "z_ref", "x_ref_dot", "y_ref_dot", "z_ref_dot"];

/// Warning bits beside the controller's plausibility causes.
const NO_INPUTS: u8 = 64;
const LONG_STEP: u8 = 128;
/// ftc_mode 1 with thrust limits (logged by initialize, which runs again after each setter in
/// Initialization Mode).
const PAPER_LIMITED: u8 = 32;
const _: () = assert!(
    PAPER_LIMITED & (plausibility::MISWIRED | plausibility::RATES_UNCONNECTED | plausibility::FEED_FORWARD) == 0
);
/// The longest communication step the tests and campaigns fly [s].
pub const TESTED_STEP: f64 = 0.02;

/// The measurement inputs (the plant's outputs) a master never set: a partial connection. The
/// body rates only where the controller reads them (body_rates_source = inputs).
struct Unset<'a>(&'a Store, &'a Config);

impl Unset<'_> {
    /// The measurement terminal's members never set (its one list of the plant's outputs).
    fn names(&self) -> impl Iterator<Item = &'static str> + '_ {
        let read = |n: &str| !matches!(n, "p" | "q" | "r") || !self.1.body_rates_from_euler;
        let set = |n: &str| VARIABLES.iter().any(|v| v.name == n && self.0.input_was_set(v.vr));
        quad_fmu_common::MEASUREMENTS.members.iter().copied().filter(move |n| read(n) && !set(n))
    }

    fn any(&self) -> bool {
        self.names().next().is_some()
    }
}

impl std::fmt::Display for Unset<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        for (k, name) in self.names().enumerate() {
            write!(f, "{}{name}", if k == 0 { "" } else { ", " })?;
        }
        let n = self.names().count();
        write!(f, " {}", if n == 1 { "was" } else { "were" })
    }
}

/// Logs each new plausibility warning once: the controller's causes, inputs never set before
/// the first step, a communication step beyond the tested range.
fn warn_doubts(reported: &mut u8, c: &Controller, io: &Store, h: f64, log: &mut Log) {
    let p = &c.state.plausibility;
    let mut new = p.raised & !*reported;
    // (at the first step: a master that connects an input sets it before then)
    let first = c.state.elapsed == h;
    if *reported & NO_INPUTS == 0 && (io.inputs_version() == 0 || first && Unset(io, c.cfg()).any()) {
        new |= NO_INPUTS;
    }
    if h > TESTED_STEP * (1.0 + 1e-9) && *reported & LONG_STEP == 0 {
        new |= LONG_STEP;
    }
    if new == 0 {
        return;
    }
    *reported |= new;
    let (f, t) = (log.call(), Time(c.state.elapsed));
    if new & plausibility::DEGREES != 0 {
        log.warning(format_args!(
            "{f}: phi, theta, psi: at {t} s after the start an angle changes {} times what its rate (phi_dot, \
             theta_dot, psi_dot) integrates to, or roll or pitch is beyond a turn: are the angles (or their rates) in \
             degrees, or the rates unconnected? The inputs are rad, rad/s",
            Num(p.value[0])
        ));
    }
    if new & plausibility::BODY_DEGREES != 0 {
        log.warning(format_args!(
            "{f}: p, q: at {t} s after the start they integrate to {} times the body rates that phi .. psi and \
             their rates give: are p, q, r in degrees per second? The inputs are rad/s",
            Num(p.value[4])
        ));
    }
    if new & plausibility::Z_DOWN != 0 {
        log.warning(format_args!(
            "{f}: z, z_dot: at {t} s after the start the vertical velocity (z_dot = {} m/s) moves against the \
             thrust commanded, twice in a row, running away from z_ref: is z positive down? The controller's z is the altitude, up",
            Num(p.value[1])
        ));
    }
    if new & plausibility::RATES_UNCONNECTED != 0 {
        log.warning(format_args!(
            "{f}: p, q, r: at {t} s after the start they are still their start values while the Euler rates \
             changed by {} rad/s: are p, q, r connected? (body_rates_source = euler computes them)",
            Num(p.value[2])
        ));
    }
    if new & plausibility::FEED_FORWARD != 0 {
        let v = p.ff_var as usize;
        let (var, of) = (FEED_FORWARDS[v.min(5)], REFERENCES[v.min(5)]);
        let unit = if v < 3 { "m/s" } else { "m/s2" };
        log.warning(format_args!(
            "{f}: {var} = {} {unit}: at {t} s after the start {of} has not moved for {} s while its feed-forward \
             says it moves: {var} is its derivative, not a command of its own; it is not flown (the vehicle \
             holds {})",
            Num(p.value[3]),
            Num(quad_control::control::shape::FF_HOLD),
            REFERENCES[v.min(5) % 3]
        ));
    }
    if new & NO_INPUTS != 0 && io.inputs_version() == 0 {
        log.warning(format_args!(
            "{f}: no input was set before the first step: phi .. r and x_ref .. psi_ref are their start values; \
             connect the plant's outputs to the inputs of the same name"
        ));
    } else if new & NO_INPUTS != 0 {
        log.warning(format_args!(
            "{f}: {} never set before the first step (each is its start value, 0): connect the plant's outputs \
             to the inputs of the same name",
            Unset(io, c.cfg())
        ));
    }
    if new & LONG_STEP != 0 {
        log.warning(format_args!(
            "{f}: the communication step h = {} s is beyond the tested range (up to {} s): the diagnosis may \
             flag late or the wrong rotor, and a total loss may not be flown",
            Num(h),
            Num(TESTED_STEP)
        ));
    }
}

/// The gains of `io`'s tunable parameters, from `cache` unless a parameter was set since.
fn cached_gains(cache: &mut Option<(u64, Gains)>, io: &Store, cfg: &Config) -> Gains {
    match cache {
        Some((v, g)) if *v == io.parameters_version() => *g,
        _ => {
            let g = gains(io, cfg);
            *cache = Some((io.parameters_version(), g));
            g
        }
    }
}

fn write_outputs(io: &mut Store, c: &Controller) {
    let o = &c.state.out;
    let reals = [
        (V::FCmd1, o.f_cmd[0]),
        (V::FCmd2, o.f_cmd[1]),
        (V::FCmd3, o.f_cmd[2]),
        (V::FCmd4, o.f_cmd[3]),
        (V::UT, o.u[0]),
        (V::UPhi, o.u[1]),
        (V::UTheta, o.u[2]),
        (V::UPsi, o.u[3]),
        (V::PhiRef, o.phi_ref),
        (V::ThetaRef, o.theta_ref),
        (V::FO1, o.f_o[0]),
        (V::FO2, o.f_o[1]),
        (V::FO3, o.f_o[2]),
        (V::FO4, o.f_o[3]),
        (V::Level1, o.level[0]),
        (V::Level2, o.level[1]),
        (V::Level3, o.level[2]),
        (V::Level4, o.level[3]),
        // (a loss is within [0, 1]; a reading beyond is logged as an inconsistency)
        (V::Loe1, o.loe[0].clamp(0.0, 1.0)),
        (V::Loe2, o.loe[1].clamp(0.0, 1.0)),
        (V::Loe3, o.loe[2].clamp(0.0, 1.0)),
        (V::Loe4, o.loe[3].clamp(0.0, 1.0)),
    ];
    for (vr, x) in reals {
        // Never a NaN on an output: a non-finite value is reported as 0 (and the step fails).
        io.set_real(vr, if x.is_finite() { x } else { 0.0 });
    }
    for (k, vr) in [V::Flag1, V::Flag2, V::Flag3, V::Flag4].into_iter().enumerate() {
        io.set_boolean(vr, o.flag[k]);
    }
    for (k, vr) in [V::Sat1, V::Sat2, V::Sat3, V::Sat4].into_iter().enumerate() {
        io.set_boolean(vr, o.saturated[k]);
    }
    io.set_integer(V::FailedRotor, o.failed_rotor);
    io.set_boolean(V::FtcActive, o.ftc_active);
    io.set_integer(V::FtcState, o.ftc_state);
}

fn finite(c: &Controller) -> bool {
    let o = &c.state.out;
    o.f_cmd.iter().chain(o.u.iter()).chain(o.f_o.iter()).all(|x| x.is_finite())
}

/// One log line per controller event, begun with the FMI function that ran the tick.
fn log_event(log: &mut Log, ev: Event, t: f64) {
    let (f, t) = (log.call(), Time(t));
    if let Event::Escalated { rotor, eta } = ev {
        log.info(
            LOG_FTC,
            format_args!(
                "{f}: at t = {t} s four rotors cannot hold the vehicle with rotor {} at {} % effectiveness: spin \
                mode, yaw given up",
                rotor + 1,
                Num((100.0 * eta).round())
            ),
        );
    }
    if let Event::Detected { rotor, level, reconfigured, four_rotor, near_max } = ev {
        let then = match (reconfigured, four_rotor) {
            (_, true) => ": four-rotor mode, the rotor capped at what it still gives, yaw given up first",
            (true, false) => ": reconfigured, yaw given up",
            (false, false) => "",
        };
        // (the estimate overshoots a total loss by up to 15 %: a loss is at most 1)
        log.info(
            LOG_FDI,
            format_args!(
                "{f}: fault detected on rotor {} at t = {t} s (estimated loss of effectiveness {}){then}",
                rotor + 1,
                Num(level.clamp(0.0, 1.0))
            ),
        );
        // A note on the flag, not a problem of the call (a status Warning would stop a master
        // that stops at warnings at every such flag): in the flag's category, status OK.
        if let Some((cmd, f_max)) = near_max {
            log.info(
                LOG_FDI,
                format_args!(
                    "{f}: rotor {} was commanded {} N, near F_max = {} N: if the plant's F_max is lower, this \
                     is that mismatch and not a failure (set the same F_max on both FMUs)",
                    rotor + 1,
                    Num(cmd),
                    Num(f_max)
                ),
            );
        }
    }
    if let Event::Inconsistent { rotor, level, loe } = ev {
        log.warning(format_args!(
            "{f}: at t = {t} s rotor {} reads a loss of {} (level) / {} (torques), beyond what a rotor can lose \
                 (1): not taken as a failure; the model or the wiring is inconsistent with the plant (angles in \
                 degrees? body rates unconnected? the vehicle parameters or F_max?); no rotor is flagged for {} s",
            rotor + 1,
            Num(level),
            Num(loe),
            Num(quad_control::fdi::IMPLAUSIBLE_HOLD)
        ));
    }
}

fn check_inputs(inp: &Inputs) -> Result<(), ModelError> {
    let all = [inp.euler, inp.euler_rates, inp.pos, inp.vel, inp.body_rates, inp.r, inp.dr, inp.ddr];
    match all.iter().flat_map(|v| v.iter()).chain([inp.psi_ref].iter()).find(|x| !x.is_finite()) {
        Some(bad) => Err(format!("an input is not finite ({})", Num(*bad)).into()),
        None => Ok(()),
    }
}

impl Model for QuadFtc {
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
        QuadFtc { ctrl: None, t0: 0.0, before: None, answered_with: Inputs::default(), gains: None, reported: 0 }
    }

    fn initialize(&mut self, io: &mut Store, t: f64, log: &mut Log) -> Result<(), ModelError> {
        let cfg = config(io);
        let inp = inputs(io);
        check_inputs(&inp)?;
        let c = Controller::new(cfg, &gains(io, &cfg), &inp)?;
        if cfg.ftc == FtcMode::Paper && cfg.thrust_limits && self.reported & PAPER_LIMITED == 0 {
            self.reported |= PAPER_LIMITED;
            // The catalogue flies this on purpose (scenario1_physical_mode1); a user who meant
            // the paper's setting has set only one of the two.
            log.warning(format_args!(
                "{}: ftc_mode = 1 (the paper's eq. (56)) with thrust_limits = true: eq. (56) asks the rotor \
                 opposite a lost one for negative thrust, which is clamped at 0, and after a total loss the \
                 vehicle tilts and swings away; the paper's setting is thrust_limits = false on both FMUs, \
                 physical rotors want ftc_mode = 2",
                log.call()
            ));
        }
        if let Some(j) = c.state.indicators.failed {
            log_event(
                log,
                Event::Detected {
                    rotor: j,
                    level: c.state.indicators.level[j],
                    reconfigured: false,
                    four_rotor: false,
                    near_max: None,
                },
                t,
            );
        }
        if !finite(&c) {
            return Err("the initial outputs are not finite (check the parameters and initial inputs)".into());
        }
        write_outputs(io, &c);
        self.ctrl = Some(c);
        self.t0 = t;
        Ok(())
    }

    fn do_step(&mut self, io: &mut Store, _t: f64, h: f64, log: &mut Log) -> Result<(), ModelError> {
        // Inputs are finite: the setters and a restored state's checks refuse anything else.
        let inp = inputs(io);
        // The command the plant holds over this step: the last one the master could read.
        let held = Vector4::new(io.real(V::FCmd1), io.real(V::FCmd2), io.real(V::FCmd3), io.real(V::FCmd4));
        let c = self.ctrl.as_mut().ok_or("the controller was not initialized")?;
        let (cfg, t0, ts) = (*c.cfg(), self.t0, c.cfg().ts);
        // the tunable gains are read only if a tick runs (an answered 1 ms step runs none)
        let (store, cache): (&Store, _) = (io, &mut self.gains);
        c.advance(|| cached_gains(cache, store, &cfg), &inp, h, &held, |k, ev| log_event(log, ev, t0 + k as f64 * ts))?;
        warn_doubts(&mut self.reported, c, io, h, log);
        if !finite(c) {
            return Err(
                format!("the control law produced a non-finite command at t = {}", Time(t0 + c.state.elapsed)).into()
            );
        }
        write_outputs(io, c);
        Ok(())
    }

    /// Direct feedthrough: the tick of this communication point with the inputs just set; its
    /// command is what the master reads, and the plant then holds it over the step. Inputs
    /// changed again (a master iterating) run it again from the state before it.
    fn answer(&mut self, io: &mut Store, _t: f64, log: &mut Log) -> Result<(), ModelError> {
        // Inputs are finite: the setters and a restored state's checks refuse anything else.
        let inp = inputs(io);
        let c = self.ctrl.as_mut().ok_or("the controller was not initialized")?;
        if c.state.answered {
            match &self.before {
                // (the design is shared: a clone of the snapshot does not allocate)
                Some(b) if inp != self.answered_with => *c = b.clone(),
                // the same inputs, or a point the FMU did not answer (tick 0, a restored state)
                _ => return Ok(()),
            }
        } else {
            self.before = Some(c.clone());
        }
        let g = cached_gains(&mut self.gains, io, c.cfg());
        if let Some((k, ev)) = c.answer(&g, &inp) {
            log_event(log, ev, self.t0 + k as f64 * c.cfg().ts);
            if !finite(c) {
                return Err(format!(
                    "the control law produced a non-finite command at t = {}",
                    Time(self.t0 + c.state.elapsed)
                )
                .into());
            }
            write_outputs(io, c);
        }
        self.answered_with = inp;
        Ok(())
    }

    fn validate(&self) -> Result<(), ModelError> {
        if !self.t0.is_finite() {
            return Err(format!("the start time {} is not finite", Num(self.t0)).into());
        }
        match (&self.ctrl, &self.before) {
            (Some(c), Some(b)) => {
                c.check()?;
                b.check().map_err(|e| ModelError::from(format!("the state before the answered tick: {e}")))
            }
            (Some(c), None) => c.check().map_err(ModelError::from),
            (None, Some(_)) => Err("a state before an answered tick, but no controller".into()),
            (None, None) => Ok(()),
        }
    }
}

fmi2_cs::export_fmu!(QuadFtc);
// The FMI 3.0 interface of the same model: fmi3* symbols in the same library.
fmi3_cs::export_fmu3!(QuadFtc);
