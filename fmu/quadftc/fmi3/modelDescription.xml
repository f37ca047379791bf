<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="quadftc" instantiationToken="{3dd2ddd0-0538-5359-bc63-7af83e07e602}" description="Quadcopter fault diagnosis (adaptive sliding-mode Thau observer) and fault-tolerant control (adaptive sliding-mode attitude control with RBF, PID position control, reconfiguration after a total rotor loss) after Nguyen &amp; Hong, Energies 2019, 12(6), 1139" author="quadftc developers" version="0.1.0" generationTool="quadftc fmi3-cs" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="quadftc" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false" providesEvaluateDiscreteStates="false"/>
  <UnitDefinitions>
    <Unit name="1">
      <BaseUnit/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
    <Unit name="m/s3">
      <BaseUnit m="1" s="-3"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
    </Unit>
    <Unit name="kg.m2">
      <BaseUnit kg="1" m="2"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
      <DisplayUnit name="deg/s" factor="57.29577951308232"/>
    </Unit>
    <Unit name="rad/s2">
      <BaseUnit s="-2" rad="1"/>
    </Unit>
    <Unit name="1/s">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="1/s2">
      <BaseUnit s="-2"/>
    </Unit>
    <Unit name="1/s3">
      <BaseUnit s="-3"/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="N.s2">
      <BaseUnit kg="1" m="1"/>
    </Unit>
    <Unit name="N.m.s2">
      <BaseUnit kg="1" m="2"/>
    </Unit>
    <Unit name="N.m.s">
      <BaseUnit kg="1" m="2" s="-1"/>
    </Unit>
    <Unit name="N.s/m">
      <BaseUnit kg="1" s="-1"/>
    </Unit>
    <Unit name="N.s2/m2">
      <BaseUnit kg="1" m="-1"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <EnumerationType name="FtcState" description="The fault-tolerant control&apos;s state">
      <Item name="healthy" value="0" description="No fault handled (healthy, or a fault only reported)"/>
      <Item name="four_rotors" value="1" description="Four-rotor mode: a partly failed rotor capped at what it gives, yaw given up first"/>
      <Item name="reconfigured" value="2" description="Reconfigured: the spin mode, or eq. (56)"/>
    </EnumerationType>
    <EnumerationType name="FtcMode" description="What the controller does once a rotor is diagnosed as failed">
      <Item name="off" value="0" description="No reconfiguration: the fault is only reported"/>
      <Item name="paper_eq56" value="1" description="The paper&apos;s eq. (56); it needs negative thrust (thrust_limits = false on both FMUs)"/>
      <Item name="physical" value="2" description="Physical FTC: four rotors while they hold the vehicle, else the spin mode"/>
    </EnumerationType>
    <EnumerationType name="BodyRatesSource" description="Where the controller takes the body rates p, q, r from">
      <Item name="inputs" value="0" description="The inputs p, q, r"/>
      <Item name="euler" value="1" description="Derived from the Euler angles and their rates"/>
    </EnumerationType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Events: initialization, mode switches, terminations"/>
    <Category name="logStatusWarning" description="Calls that returned fmi2Warning"/>
    <Category name="logStatusError" description="Calls that returned fmi2Error (always logged)"/>
    <Category name="logStatusFatal" description="Calls that returned fmi2Fatal (always logged)"/>
    <Category name="logAll" description="Every message of every category"/>
    <Category name="fdi" description="Fault diagnosis: detections"/>
    <Category name="ftc" description="Fault-tolerant control: mode switches"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="44" stepSize="0.001"/>
  <ModelVariables>
    <Float64 name="phi" valueReference="0" description="Roll angle (ZYX Euler)" causality="input" variability="continuous" unit="rad" displayUnit="deg" start="0"/>
    <Float64 name="theta" valueReference="1" description="Pitch angle" causality="input" variability="continuous" unit="rad" displayUnit="deg" start="0"/>
    <Float64 name="psi" valueReference="2" description="Yaw angle (continuous)" causality="input" variability="continuous" unit="rad" displayUnit="deg" start="0"/>
    <Float64 name="phi_dot" valueReference="3" description="Roll angle rate" causality="input" variability="continuous" unit="rad/s" displayUnit="deg/s" start="0"/>
    <Float64 name="theta_dot" valueReference="4" description="Pitch angle rate" causality="input" variability="continuous" unit="rad/s" displayUnit="deg/s" start="0"/>
    <Float64 name="psi_dot" valueReference="5" description="Yaw angle rate" causality="input" variability="continuous" unit="rad/s" displayUnit="deg/s" start="0"/>
    <Float64 name="x" valueReference="6" description="Position x" causality="input" variability="continuous" unit="m" start="0"/>
    <Float64 name="y" valueReference="7" description="Position y" causality="input" variability="continuous" unit="m" start="0"/>
    <Float64 name="z" valueReference="8" description="Altitude (z up)" causality="input" variability="continuous" unit="m" start="0"/>
    <Float64 name="x_dot" valueReference="9" description="Velocity x" causality="input" variability="continuous" unit="m/s" start="0"/>
    <Float64 name="y_dot" valueReference="10" description="Velocity y" causality="input" variability="continuous" unit="m/s" start="0"/>
    <Float64 name="z_dot" valueReference="11" description="Velocity z" causality="input" variability="continuous" unit="m/s" start="0"/>
    <Float64 name="p" valueReference="12" description="Body rate about body x (used by the physical FTC mode)" causality="input" variability="continuous" unit="rad/s" displayUnit="deg/s" start="0"/>
    <Float64 name="q" valueReference="13" description="Body rate about body y" causality="input" variability="continuous" unit="rad/s" displayUnit="deg/s" start="0"/>
    <Float64 name="r" valueReference="14" description="Body rate about body z" causality="input" variability="continuous" unit="rad/s" displayUnit="deg/s" start="0"/>
    <Float64 name="x_ref" valueReference="15" description="Reference x" causality="input" variability="continuous" unit="m" start="0"/>
    <Float64 name="y_ref" valueReference="16" description="Reference y" causality="input" variability="continuous" unit="m" start="0"/>
    <Float64 name="z_ref" valueReference="17" description="Reference altitude" causality="input" variability="continuous" unit="m" start="0"/>
    <Float64 name="psi_ref" valueReference="18" description="Reference heading (yaw), turned to the short way" causality="input" variability="continuous" unit="rad" displayUnit="deg" start="0"/>
    <Float64 name="x_ref_dot" valueReference="19" description="Feed-forward: reference velocity x" causality="input" variability="continuous" unit="m/s" start="0"/>
    <Float64 name="y_ref_dot" valueReference="20" description="Feed-forward: reference velocity y" causality="input" variability="continuous" unit="m/s" start="0"/>
    <Float64 name="z_ref_dot" valueReference="21" description="Feed-forward: reference velocity z" causality="input" variability="continuous" unit="m/s" start="0"/>
    <Float64 name="x_ref_ddot" valueReference="22" description="Feed-forward: reference acceleration x" causality="input" variability="continuous" unit="m/s2" start="0"/>
    <Float64 name="y_ref_ddot" valueReference="23" description="Feed-forward: reference acceleration y" causality="input" variability="continuous" unit="m/s2" start="0"/>
    <Float64 name="z_ref_ddot" valueReference="24" description="Feed-forward: reference acceleration z" causality="input" variability="continuous" unit="m/s2" start="0"/>
    <Float64 name="F_cmd_1" valueReference="25" description="Thrust command of rotor 1 (+x)" causality="output" variability="continuous" unit="N"/>
    <Float64 name="F_cmd_2" valueReference="26" description="Thrust command of rotor 2 (-y)" causality="output" variability="continuous" unit="N"/>
    <Float64 name="F_cmd_3" valueReference="27" description="Thrust command of rotor 3 (-x)" causality="output" variability="continuous" unit="N"/>
    <Float64 name="F_cmd_4" valueReference="28" description="Thrust command of rotor 4 (+y)" causality="output" variability="continuous" unit="N"/>
    <Float64 name="U_T" valueReference="29" description="Virtual control: total thrust" causality="output" variability="continuous" unit="N"/>
    <Float64 name="U_phi" valueReference="30" description="Virtual control: roll torque" causality="output" variability="continuous" unit="N.m"/>
    <Float64 name="U_theta" valueReference="31" description="Virtual control: pitch torque" causality="output" variability="continuous" unit="N.m"/>
    <Float64 name="U_psi" valueReference="32" description="Virtual control: yaw torque (0 once yaw is given up)" causality="output" variability="continuous" unit="N.m"/>
    <Float64 name="phi_ref" valueReference="33" description="Roll set-point of eq. (55)" causality="output" variability="continuous" unit="rad" displayUnit="deg"/>
    <Float64 name="theta_ref" valueReference="34" description="Pitch set-point of eq. (55)" causality="output" variability="continuous" unit="rad" displayUnit="deg"/>
    <Float64 name="f_o_1" valueReference="35" description="Estimated lost thrust of rotor 1 (eq. 5)" causality="output" variability="continuous" unit="N"/>
    <Float64 name="f_o_2" valueReference="36" description="Estimated lost thrust of rotor 2 (eq. 5)" causality="output" variability="continuous" unit="N"/>
    <Float64 name="f_o_3" valueReference="37" description="Estimated lost thrust of rotor 3 (eq. 5)" causality="output" variability="continuous" unit="N"/>
    <Float64 name="f_o_4" valueReference="38" description="Estimated lost thrust of rotor 4 (eq. 5)" causality="output" variability="continuous" unit="N"/>
    <Float64 name="fault_level_1" valueReference="39" description="Estimated loss of effectiveness of rotor 1: f_o_1 / commanded thrust (compared with d_T)" causality="output" variability="continuous" unit="1"/>
    <Float64 name="fault_level_2" valueReference="40" description="Estimated loss of effectiveness of rotor 2" causality="output" variability="continuous" unit="1"/>
    <Float64 name="fault_level_3" valueReference="41" description="Estimated loss of effectiveness of rotor 3" causality="output" variability="continuous" unit="1"/>
    <Float64 name="fault_level_4" valueReference="42" description="Estimated loss of effectiveness of rotor 4" causality="output" variability="continuous" unit="1"/>
    <Boolean name="fault_flag_1" valueReference="43" description="Eq. (30) indicator of rotor 1 (latched)" causality="output" variability="discrete"/>
    <Boolean name="fault_flag_2" valueReference="44" description="Eq. (30) indicator of rotor 2 (latched)" causality="output" variability="discrete"/>
    <Boolean name="fault_flag_3" valueReference="45" description="Eq. (30) indicator of rotor 3 (latched)" causality="output" variability="discrete"/>
    <Boolean name="fault_flag_4" valueReference="46" description="Eq. (30) indicator of rotor 4 (latched)" causality="output" variability="discrete"/>
    <Int32 name="failed_rotor" valueReference="47" description="The rotor diagnosed as failed (1..4; 0 none)" causality="output" variability="discrete" min="0" max="4"/>
    <Boolean name="ftc_active" valueReference="48" description="The fault is handled: four-rotor mode or reconfigured (ftc_state)" causality="output" variability="discrete"/>
    <Enumeration name="ftc_state" valueReference="49" description="State of the fault-tolerant control: healthy, four-rotor mode or reconfigured" causality="output" variability="discrete" declaredType="FtcState"/>
    <Float64 name="loe_1" valueReference="50" description="Loss of effectiveness of rotor 1 from the observer&apos;s torque channels" causality="output" variability="continuous" unit="1"/>
    <Float64 name="loe_2" valueReference="51" description="Loss of effectiveness of rotor 2 from the torque channels" causality="output" variability="continuous" unit="1"/>
    <Float64 name="loe_3" valueReference="52" description="Loss of effectiveness of rotor 3 from the torque channels" causality="output" variability="continuous" unit="1"/>
    <Float64 name="loe_4" valueReference="53" description="Loss of effectiveness of rotor 4 from the torque channels" causality="output" variability="continuous" unit="1"/>
    <Boolean name="saturated_1" valueReference="54" description="The command of rotor 1 sits at 0 or F_max" causality="output" variability="discrete"/>
    <Boolean name="saturated_2" valueReference="55" description="The command of rotor 2 sits at 0 or F_max" causality="output" variability="discrete"/>
    <Boolean name="saturated_3" valueReference="56" description="The command of rotor 3 sits at 0 or F_max" causality="output" variability="discrete"/>
    <Boolean name="saturated_4" valueReference="57" description="The command of rotor 4 sits at 0 or F_max" causality="output" variability="discrete"/>
    <Float64 name="Ts" valueReference="58" description="Internal sample time of the controller (observer T)" causality="parameter" variability="fixed" unit="s" min="1e-5" max="0.1" start="0.001"/>
    <Enumeration name="ftc_mode" valueReference="59" description="Reconfiguration after a diagnosed rotor failure: off, the paper&apos;s eq. (56) or physical" causality="parameter" variability="fixed" declaredType="FtcMode" start="2"/>
    <Float64 name="F_max" valueReference="60" description="Thrust ceiling per rotor (match the plant&apos;s)" causality="parameter" variability="fixed" unit="N" min="0" start="3.985"/>
    <Boolean name="thrust_limits" valueReference="61" description="true: every command in [0, F_max]; false: the paper&apos;s idealisation (commands may be negative)" causality="parameter" variability="fixed" start="true"/>
    <Enumeration name="body_rates_source" valueReference="62" description="Body rates from the inputs p, q, r or derived from the Euler angles and rates" causality="parameter" variability="fixed" declaredType="BodyRatesSource" start="0"/>
    <Float64 name="d_T" valueReference="63" description="Threshold of the fault indicators (eq. 30) on the estimated loss of effectiveness" causality="parameter" variability="tunable" unit="1" min="0" start="0.7"/>
    <Float64 name="t_trigger" valueReference="64" description="Time a fault level must stay above d_T before the flag" causality="parameter" variability="tunable" unit="s" min="0" start="0.001"/>
    <Float64 name="sat_level" valueReference="65" description="With thrust limits: a rotor commanded at F_max whose level exceeds this is flagged too (0 disables)" causality="parameter" variability="tunable" unit="1" min="0" start="0.5"/>
    <Float64 name="obs_Lambda" valueReference="66" description="Observer: fault estimation gain Lambda (eq. 19)" causality="parameter" variability="fixed" unit="1" min="0" start="5"/>
    <Float64 name="obs_alpha" valueReference="67" description="Observer: sliding gain adaptation rate (not in the paper)" causality="parameter" variability="fixed" unit="1" min="0" start="0.0001"/>
    <Float64 name="obs_l_k" valueReference="68" description="Observer: k_hat adaptation rate (not in the paper)" causality="parameter" variability="fixed" unit="1" min="0" start="0.001"/>
    <Float64 name="obs_s_max" valueReference="69" description="Observer: bound of the sliding gain s" causality="parameter" variability="fixed" unit="1" min="0" start="0.005"/>
    <Float64 name="obs_k_max" valueReference="70" description="Observer: bound of the adaptive gain k_hat" causality="parameter" variability="fixed" unit="1" min="0" start="1"/>
    <Float64 name="c_phi" valueReference="71" description="ASMC sliding surface c, roll (eq. 44)" causality="parameter" variability="tunable" unit="1/s" min="0" start="16"/>
    <Float64 name="c_theta" valueReference="72" description="ASMC sliding surface c, pitch" causality="parameter" variability="tunable" unit="1/s" min="0" start="16"/>
    <Float64 name="c_psi" valueReference="73" description="ASMC sliding surface c, yaw" causality="parameter" variability="tunable" unit="1/s" min="0" start="8"/>
    <Float64 name="v_phi" valueReference="74" description="ASMC integral weight v, roll (eq. 44)" causality="parameter" variability="tunable" unit="1/s2" min="0" start="64"/>
    <Float64 name="v_theta" valueReference="75" description="ASMC integral weight v, pitch" causality="parameter" variability="tunable" unit="1/s2" min="0" start="64"/>
    <Float64 name="v_psi" valueReference="76" description="ASMC integral weight v, yaw" causality="parameter" variability="tunable" unit="1/s2" min="0" start="16"/>
    <Float64 name="Gamma0_phi" valueReference="77" description="ASMC initial switching gain, roll" causality="parameter" variability="fixed" unit="rad/s2" min="0" start="5"/>
    <Float64 name="Gamma0_theta" valueReference="78" description="ASMC initial switching gain, pitch" causality="parameter" variability="fixed" unit="rad/s2" min="0" start="5"/>
    <Float64 name="Gamma0_psi" valueReference="79" description="ASMC initial switching gain, yaw" causality="parameter" variability="fixed" unit="rad/s2" min="0" start="2"/>
    <Float64 name="alpha1_phi" valueReference="80" description="ASMC switching gain adaptation, roll (eq. 47)" causality="parameter" variability="tunable" unit="1" min="0" start="2"/>
    <Float64 name="alpha1_theta" valueReference="81" description="ASMC switching gain adaptation, pitch" causality="parameter" variability="tunable" unit="1" min="0" start="2"/>
    <Float64 name="alpha1_psi" valueReference="82" description="ASMC switching gain adaptation, yaw" causality="parameter" variability="tunable" unit="1" min="0" start="1"/>
    <Float64 name="alpha2_phi" valueReference="83" description="RBF weight adaptation, roll (eq. 48)" causality="parameter" variability="tunable" unit="1" min="0" start="100"/>
    <Float64 name="alpha2_theta" valueReference="84" description="RBF weight adaptation, pitch" causality="parameter" variability="tunable" unit="1" min="0" start="100"/>
    <Float64 name="alpha2_psi" valueReference="85" description="RBF weight adaptation, yaw" causality="parameter" variability="tunable" unit="1" min="0" start="5"/>
    <Float64 name="smc_layer" valueReference="86" description="Boundary layer of sat(s) (Remark 3)" causality="parameter" variability="tunable" unit="rad/s" displayUnit="deg/s" min="0" start="0.5"/>
    <Float64 name="Gamma_max" valueReference="87" description="Bound of the adaptive switching gain" causality="parameter" variability="tunable" unit="rad/s2" min="0" start="50"/>
    <Float64 name="W_max" valueReference="88" description="Bound of the norm of the RBF weights" causality="parameter" variability="tunable" unit="rad/s2" min="0" start="50"/>
    <Float64 name="rbf_sigma" valueReference="89" description="Width of the RBF nodes (eq. 40)" causality="parameter" variability="fixed" unit="1" min="1e-6" start="2"/>
    <Float64 name="Kp_x" valueReference="90" description="Position PID Kp, x (eq. 54)" causality="parameter" variability="tunable" unit="1/s2" min="0" start="4"/>
    <Float64 name="Kp_y" valueReference="91" description="Position PID Kp, y" causality="parameter" variability="tunable" unit="1/s2" min="0" start="4"/>
    <Float64 name="Kp_z" valueReference="92" description="Position PID Kp, z" causality="parameter" variability="tunable" unit="1/s2" min="0" start="36"/>
    <Float64 name="Kd_x" valueReference="93" description="Position PID Kd, x" causality="parameter" variability="tunable" unit="1/s" min="0" start="4"/>
    <Float64 name="Kd_y" valueReference="94" description="Position PID Kd, y" causality="parameter" variability="tunable" unit="1/s" min="0" start="4"/>
    <Float64 name="Kd_z" valueReference="95" description="Position PID Kd, z" causality="parameter" variability="tunable" unit="1/s" min="0" start="12"/>
    <Float64 name="Ki_x" valueReference="96" description="Position PID Ki, x" causality="parameter" variability="tunable" unit="1/s3" min="0" start="0.5"/>
    <Float64 name="Ki_y" valueReference="97" description="Position PID Ki, y" causality="parameter" variability="tunable" unit="1/s3" min="0" start="0.5"/>
    <Float64 name="Ki_z" valueReference="98" description="Position PID Ki, z" causality="parameter" variability="tunable" unit="1/s3" min="0" start="12"/>
    <Float64 name="tilt_max" valueReference="99" description="Largest tilt the position loop asks for" causality="parameter" variability="tunable" unit="rad" displayUnit="deg" min="0" max="1.4" start="0.5"/>
    <Float64 name="filter_wn" valueReference="100" description="Natural frequency of the attitude set-point filter" causality="parameter" variability="tunable" unit="rad/s" min="0" start="20"/>
    <Float64 name="spin_q_rate" valueReference="101" description="ftc_mode 2: LQR weight on the body rates p, q" causality="parameter" variability="fixed" unit="1" min="0" start="1"/>
    <Float64 name="spin_q_dir" valueReference="102" description="ftc_mode 2: LQR weight on the thrust-direction error n_x, n_y" causality="parameter" variability="fixed" unit="1" min="0" start="1000"/>
    <Float64 name="spin_r_torque" valueReference="103" description="ftc_mode 2: LQR weight on the torque" causality="parameter" variability="fixed" unit="1" min="1e-12" start="100"/>
    <Float64 name="opposite_fraction" valueReference="104" description="ftc_mode 2: thrust of the rotor opposite the failed one, share of its neighbours&apos; (0: stopped)" causality="parameter" variability="fixed" unit="1" min="0" max="1" start="0"/>
    <Boolean name="land_after_fault" valueReference="105" description="After a handled failure, descend at land_rate and touch down" causality="parameter" variability="fixed" start="false"/>
    <Float64 name="land_rate" valueReference="106" description="Descent rate of the emergency landing" causality="parameter" variability="tunable" unit="m/s" min="0" start="0.3"/>
    <Int32 name="n_confirm" valueReference="107" description="Consecutive measurements (communication points) a fault level must exceed d_T at before the flag" causality="parameter" variability="tunable" min="1" max="10" start="1"/>
    <Float64 name="motor_tau" valueReference="108" description="Time constant of the rotors&apos; first-order lag: set it to your plant&apos;s (0: not told)" causality="parameter" variability="fixed" unit="s" min="0" max="1" start="0"/>
    <Boolean name="rotor_reaction" valueReference="109" description="The plant&apos;s rotors give the body their reaction torque -J_m dOmega/dt (false: the paper&apos;s eq. 1)" causality="parameter" variability="fixed" start="true"/>
    <Float64 name="comm_step" valueReference="110" description="The master&apos;s communication step if longer than Ts, for the spin-mode design (0: Ts)" causality="parameter" variability="fixed" unit="s" min="0" max="0.1" start="0"/>
    <Float64 name="spin_aug_q_rate" valueReference="111" description="ftc_mode 2, lag design: LQR weight on the body rates p, q" causality="parameter" variability="fixed" unit="1" min="0" start="1"/>
    <Float64 name="spin_aug_q_dir" valueReference="112" description="ftc_mode 2, lag design: LQR weight on the thrust-direction error" causality="parameter" variability="fixed" unit="1" min="0" start="300"/>
    <Float64 name="spin_aug_r_torque" valueReference="113" description="ftc_mode 2, lag design: LQR weight on the torque (motor_tau 0: 100)" causality="parameter" variability="fixed" unit="1" min="1e-12" start="300"/>
    <Float64 name="spin_aug_r_min" valueReference="114" description="ftc_mode 2, lag design: below this yaw rate, the gain of this rate (motor_tau 0: 5 rad/s)" causality="parameter" variability="fixed" unit="rad/s" displayUnit="deg/s" min="0.1" max="40" start="5.5"/>
    <Float64 name="spin_boost" valueReference="115" description="ftc_mode 2, lag design: time after the switch the two rotors give at least spin_boost_thrust" causality="parameter" variability="tunable" unit="s" min="0" start="0.2"/>
    <Float64 name="spin_boost_thrust" valueReference="116" description="Collective thrust of the spin-up boost, in m g" causality="parameter" variability="tunable" unit="1" min="0" start="1.25"/>
    <Boolean name="partial_losses" valueReference="117" description="ftc_mode 2 with limits: a partly failed rotor flies on, capped (four-rotor mode)" causality="parameter" variability="fixed" start="true"/>
    <Float64 name="partial_level" valueReference="118" description="Partial-loss rule: flag a rotor whose loe_i exceeds this for partial_time" causality="parameter" variability="tunable" unit="1" min="0" start="0.3"/>
    <Float64 name="partial_time" valueReference="119" description="Partial-loss rule: time loe_i must stay above partial_level" causality="parameter" variability="tunable" unit="s" min="0" start="0.01"/>
    <Float64 name="partial_margin" valueReference="120" description="Four-rotor mode holds while 2 F_max (1 + eta) &gt;= (1 + partial_margin) m g" causality="parameter" variability="tunable" unit="1" min="0" start="0.2"/>
    <Float64 name="partial_eta_min" valueReference="121" description="Smallest remaining effectiveness flown on four rotors" causality="parameter" variability="tunable" unit="1" min="0" max="1" start="0.2"/>
    <Float64 name="total_level" valueReference="122" description="A d_T flag with loe_i at least this is a total loss: the spin mode at once" causality="parameter" variability="tunable" unit="1" min="0" start="1.2"/>
    <Float64 name="escalate_time" valueReference="123" description="Four-rotor mode: time it may not hold the vehicle before the spin mode" causality="parameter" variability="tunable" unit="s" min="0" start="0.03"/>
    <Float64 name="eta_filter" valueReference="124" description="Four-rotor mode: time constant of the estimate of the remaining effectiveness" causality="parameter" variability="tunable" unit="s" min="0" start="0.05"/>
    <Int32 name="max_step_ticks" valueReference="125" description="Most controller ticks one fmi2DoStep may run; a longer step is refused" causality="parameter" variability="fixed" min="1" start="3600000"/>
    <Float64 name="opposite_tilt_max" valueReference="126" description="ftc_mode 2: largest tilt of the spin axis in the body that the opposite rotor&apos;s share may ask for" causality="parameter" variability="fixed" unit="rad" displayUnit="deg" min="0" max="1" start="0.1"/>
    <Float64 name="plan_window" valueReference="127" description="ftc_mode 2, limits, motor_tau told: time after the switch the transition is planned (0: off)" causality="parameter" variability="fixed" unit="s" min="0" start="2"/>
    <Float64 name="plan_horizon" valueReference="128" description="Planned transition: the prediction horizon" causality="parameter" variability="fixed" unit="s" min="0" max="2" start="0.8"/>
    <Float64 name="plan_margin" valueReference="129" description="Planned transition: only below this thrust margin (2 F_max over the weight)" causality="parameter" variability="fixed" unit="1" min="0" start="1.3"/>
    <Float64 name="spin_probe" valueReference="130" description="ftc_mode 2: share of F_max the failed rotor is probed with in the spin mode (0: off)" causality="parameter" variability="fixed" unit="1" min="0" max="1" start="0.15"/>
    <Float64 name="plan_tilt" valueReference="131" description="Planned transition: largest tilt of the spin axis in the tilted spin (0: never)" causality="parameter" variability="fixed" unit="rad" displayUnit="deg" min="0" max="1" start="0.2"/>
    <Boolean name="shape_references" valueReference="132" description="Fly a jump of x_ref .. psi_ref (a raw step) as a motion within ref_speed, ref_accel, ref_jerk" causality="parameter" variability="fixed" start="true"/>
    <Float64 name="ref_speed" valueReference="133" description="Shaped references: horizontal speed" causality="parameter" variability="tunable" unit="m/s" min="0.01" start="2"/>
    <Float64 name="ref_accel" valueReference="134" description="Shaped references: acceleration" causality="parameter" variability="tunable" unit="m/s2" min="0.01" start="2"/>
    <Float64 name="ref_jerk" valueReference="135" description="Shaped references: jerk" causality="parameter" variability="tunable" unit="m/s3" min="0.01" start="8"/>
    <Float64 name="ref_climb" valueReference="136" description="Shaped references: climb rate" causality="parameter" variability="tunable" unit="m/s" min="0.01" start="1"/>
    <Float64 name="ref_sink" valueReference="137" description="Shaped references: sink rate" causality="parameter" variability="tunable" unit="m/s" min="0.01" start="0.5"/>
    <Float64 name="ref_yaw_rate" valueReference="138" description="Shaped references: yaw rate" causality="parameter" variability="tunable" unit="rad/s" displayUnit="deg/s" min="0.01" start="1"/>
    <Float64 name="ref_jump" valueReference="139" description="Shaped references: the smallest jump shaped [m, rad] (beyond the feed-forward velocity)" causality="parameter" variability="tunable" unit="1" min="0" start="0.05"/>
    <Float64 name="rotor_drag_x" valueReference="140" description="The plant&apos;s rotor drag dx (fed forward)" causality="parameter" variability="fixed" unit="N.s/m" min="0" start="0"/>
    <Float64 name="rotor_drag_y" valueReference="141" description="The plant&apos;s rotor drag dy" causality="parameter" variability="fixed" unit="N.s/m" min="0" start="0"/>
    <Float64 name="rotor_drag_z" valueReference="142" description="The plant&apos;s rotor drag dz" causality="parameter" variability="fixed" unit="N.s/m" min="0" start="0"/>
    <Float64 name="parasitic_drag_x" valueReference="143" description="The plant&apos;s parasitic drag cx (fed forward)" causality="parameter" variability="fixed" unit="N.s2/m2" min="0" start="0"/>
    <Float64 name="parasitic_drag_y" valueReference="144" description="The plant&apos;s parasitic drag cy" causality="parameter" variability="fixed" unit="N.s2/m2" min="0" start="0"/>
    <Float64 name="parasitic_drag_z" valueReference="145" description="The plant&apos;s parasitic drag cz" causality="parameter" variability="fixed" unit="N.s2/m2" min="0" start="0"/>
    <Float64 name="m" valueReference="146" description="Mass" causality="parameter" variability="fixed" unit="kg" min="1e-6" start="0.65"/>
    <Float64 name="L" valueReference="147" description="Arm length" causality="parameter" variability="fixed" unit="m" min="1e-6" start="0.23"/>
    <Float64 name="Ix" valueReference="148" description="Moment of inertia about body x" causality="parameter" variability="fixed" unit="kg.m2" min="1e-9" start="0.0075"/>
    <Float64 name="Iy" valueReference="149" description="Moment of inertia about body y" causality="parameter" variability="fixed" unit="kg.m2" min="1e-9" start="0.0075"/>
    <Float64 name="Iz" valueReference="150" description="Moment of inertia about body z" causality="parameter" variability="fixed" unit="kg.m2" min="1e-9" start="0.013"/>
    <Float64 name="b" valueReference="151" description="Thrust coefficient (F = b w^2)" causality="parameter" variability="fixed" unit="N.s2" min="1e-12" start="3.13e-5"/>
    <Float64 name="d" valueReference="152" description="Drag torque coefficient (tau = d w^2)" causality="parameter" variability="fixed" unit="N.m.s2" min="0" start="7.5e-7"/>
    <Float64 name="J_m" valueReference="153" description="Rotor inertia (gyroscopic term)" causality="parameter" variability="fixed" unit="kg.m2" min="0" start="6e-5"/>
    <Float64 name="K1" valueReference="154" description="Rotational drag about x (assumed: not in the paper)" causality="parameter" variability="fixed" unit="N.m.s" min="0" start="0.012"/>
    <Float64 name="K2" valueReference="155" description="Rotational drag about y (assumed)" causality="parameter" variability="fixed" unit="N.m.s" min="0" start="0.012"/>
    <Float64 name="K3" valueReference="156" description="Rotational drag about z (assumed)" causality="parameter" variability="fixed" unit="N.m.s" min="0" start="0.012"/>
    <Float64 name="K4" valueReference="157" description="Translational drag along x (assumed)" causality="parameter" variability="fixed" unit="N.s/m" min="0" start="0.01"/>
    <Float64 name="K5" valueReference="158" description="Translational drag along y (assumed)" causality="parameter" variability="fixed" unit="N.s/m" min="0" start="0.01"/>
    <Float64 name="K6" valueReference="159" description="Translational drag along z (assumed)" causality="parameter" variability="fixed" unit="N.s/m" min="0" start="0.01"/>
    <Float64 name="g" valueReference="160" description="Gravity" causality="parameter" variability="fixed" unit="m/s2" min="0" start="9.81"/>
    <Float64 name="time" valueReference="161" description="Simulation time (the independent variable)" causality="independent" variability="continuous" unit="s"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="25" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24"/>
    <Output valueReference="26" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24"/>
    <Output valueReference="27" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24"/>
    <Output valueReference="28" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24"/>
    <Output valueReference="29" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24"/>
    <Output valueReference="30" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24"/>
    <Output valueReference="31" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24"/>
    <Output valueReference="32" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24"/>
    <Output valueReference="33" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24"/>
    <Output valueReference="34" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24"/>
    <Output valueReference="35" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24"/>
    <Output valueReference="36" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24"/>
    <Output valueReference="37" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24"/>
    <Output valueReference="38" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24"/>
    <Output valueReference="39" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24"/>
    <Output valueReference="40" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24"/>
    <Output valueReference="41" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24"/>
    <Output valueReference="42" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24"/>
    <Output valueReference="43" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24"/>
    <Output valueReference="44" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24"/>
    <Output valueReference="45" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24"/>
    <Output valueReference="46" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24"/>
    <Output valueReference="47" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24"/>
    <Output valueReference="48" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24"/>
    <Output valueReference="49" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24"/>
    <Output valueReference="50" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24"/>
    <Output valueReference="51" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24"/>
    <Output valueReference="52" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24"/>
    <Output valueReference="53" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24"/>
    <Output valueReference="54" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24"/>
    <Output valueReference="55" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24"/>
    <Output valueReference="56" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24"/>
    <Output valueReference="57" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24"/>
    <InitialUnknown valueReference="25" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
    <InitialUnknown valueReference="26" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
    <InitialUnknown valueReference="27" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
    <InitialUnknown valueReference="28" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
    <InitialUnknown valueReference="29" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
    <InitialUnknown valueReference="30" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
    <InitialUnknown valueReference="31" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
    <InitialUnknown valueReference="32" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
    <InitialUnknown valueReference="33" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
    <InitialUnknown valueReference="34" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
    <InitialUnknown valueReference="35" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
    <InitialUnknown valueReference="36" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
    <InitialUnknown valueReference="37" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
    <InitialUnknown valueReference="38" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
    <InitialUnknown valueReference="39" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
    <InitialUnknown valueReference="40" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
    <InitialUnknown valueReference="41" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
    <InitialUnknown valueReference="42" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
    <InitialUnknown valueReference="43" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
    <InitialUnknown valueReference="44" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
    <InitialUnknown valueReference="45" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
    <InitialUnknown valueReference="46" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
    <InitialUnknown valueReference="47" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
    <InitialUnknown valueReference="48" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
    <InitialUnknown valueReference="49" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
    <InitialUnknown valueReference="50" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
    <InitialUnknown valueReference="51" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
    <InitialUnknown valueReference="52" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
    <InitialUnknown valueReference="53" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
    <InitialUnknown valueReference="54" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
    <InitialUnknown valueReference="55" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
    <InitialUnknown valueReference="56" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
    <InitialUnknown valueReference="57" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160"/>
  </ModelStructure>
</fmiModelDescription>
