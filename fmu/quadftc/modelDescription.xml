<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="quadftc" guid="{3dd2ddd0-0538-5359-bc63-7af83e07e602}" description="Quadcopter fault diagnosis (adaptive sliding-mode Thau observer) and fault-tolerant control (adaptive sliding-mode attitude control with RBF, PID position control, reconfiguration after a total rotor loss) after Nguyen &amp; Hong, Energies 2019, 12(6), 1139" author="quadftc developers" version="0.1.0" generationTool="quadftc fmi2-cs" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="quadftc" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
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
    <SimpleType name="FtcState" description="The fault-tolerant control&apos;s state">
      <Enumeration>
        <Item name="healthy" value="0" description="No fault handled (healthy, or a fault only reported)"/>
        <Item name="four_rotors" value="1" description="Four-rotor mode: a partly failed rotor capped at what it gives, yaw given up first"/>
        <Item name="reconfigured" value="2" description="Reconfigured: the spin mode, or eq. (56)"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="FtcMode" description="What the controller does once a rotor is diagnosed as failed">
      <Enumeration>
        <Item name="off" value="0" description="No reconfiguration: the fault is only reported"/>
        <Item name="paper_eq56" value="1" description="The paper&apos;s eq. (56); it needs negative thrust (thrust_limits = false on both FMUs)"/>
        <Item name="physical" value="2" description="Physical FTC: four rotors while they hold the vehicle, else the spin mode"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="BodyRatesSource" description="Where the controller takes the body rates p, q, r from">
      <Enumeration>
        <Item name="inputs" value="0" description="The inputs p, q, r"/>
        <Item name="euler" value="1" description="Derived from the Euler angles and their rates"/>
      </Enumeration>
    </SimpleType>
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
    <!-- index 1 -->
    <ScalarVariable name="phi" valueReference="0" description="Roll angle (ZYX Euler)" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" start="0"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="theta" valueReference="1" description="Pitch angle" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" start="0"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="psi" valueReference="2" description="Yaw angle (continuous)" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" start="0"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="phi_dot" valueReference="3" description="Roll angle rate" causality="input" variability="continuous">
      <Real unit="rad/s" displayUnit="deg/s" start="0"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="theta_dot" valueReference="4" description="Pitch angle rate" causality="input" variability="continuous">
      <Real unit="rad/s" displayUnit="deg/s" start="0"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="psi_dot" valueReference="5" description="Yaw angle rate" causality="input" variability="continuous">
      <Real unit="rad/s" displayUnit="deg/s" start="0"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="x" valueReference="6" description="Position x" causality="input" variability="continuous">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="y" valueReference="7" description="Position y" causality="input" variability="continuous">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="z" valueReference="8" description="Altitude (z up)" causality="input" variability="continuous">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="x_dot" valueReference="9" description="Velocity x" causality="input" variability="continuous">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="y_dot" valueReference="10" description="Velocity y" causality="input" variability="continuous">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="z_dot" valueReference="11" description="Velocity z" causality="input" variability="continuous">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="p" valueReference="12" description="Body rate about body x (used by the physical FTC mode)" causality="input" variability="continuous">
      <Real unit="rad/s" displayUnit="deg/s" start="0"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="q" valueReference="13" description="Body rate about body y" causality="input" variability="continuous">
      <Real unit="rad/s" displayUnit="deg/s" start="0"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="r" valueReference="14" description="Body rate about body z" causality="input" variability="continuous">
      <Real unit="rad/s" displayUnit="deg/s" start="0"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="x_ref" valueReference="15" description="Reference x" causality="input" variability="continuous">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="y_ref" valueReference="16" description="Reference y" causality="input" variability="continuous">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="z_ref" valueReference="17" description="Reference altitude" causality="input" variability="continuous">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="psi_ref" valueReference="18" description="Reference heading (yaw), turned to the short way" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" start="0"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="x_ref_dot" valueReference="19" description="Feed-forward: reference velocity x" causality="input" variability="continuous">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="y_ref_dot" valueReference="20" description="Feed-forward: reference velocity y" causality="input" variability="continuous">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="z_ref_dot" valueReference="21" description="Feed-forward: reference velocity z" causality="input" variability="continuous">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="x_ref_ddot" valueReference="22" description="Feed-forward: reference acceleration x" causality="input" variability="continuous">
      <Real unit="m/s2" start="0"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="y_ref_ddot" valueReference="23" description="Feed-forward: reference acceleration y" causality="input" variability="continuous">
      <Real unit="m/s2" start="0"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="z_ref_ddot" valueReference="24" description="Feed-forward: reference acceleration z" causality="input" variability="continuous">
      <Real unit="m/s2" start="0"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="F_cmd_1" valueReference="25" description="Thrust command of rotor 1 (+x)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="F_cmd_2" valueReference="26" description="Thrust command of rotor 2 (-y)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="F_cmd_3" valueReference="27" description="Thrust command of rotor 3 (-x)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="F_cmd_4" valueReference="28" description="Thrust command of rotor 4 (+y)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="U_T" valueReference="29" description="Virtual control: total thrust" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable name="U_phi" valueReference="30" description="Virtual control: roll torque" causality="output" variability="continuous">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable name="U_theta" valueReference="31" description="Virtual control: pitch torque" causality="output" variability="continuous">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable name="U_psi" valueReference="32" description="Virtual control: yaw torque (0 once yaw is given up)" causality="output" variability="continuous">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable name="phi_ref" valueReference="33" description="Roll set-point of eq. (55)" causality="output" variability="continuous">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable name="theta_ref" valueReference="34" description="Pitch set-point of eq. (55)" causality="output" variability="continuous">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 36 -->
    <ScalarVariable name="f_o_1" valueReference="35" description="Estimated lost thrust of rotor 1 (eq. 5)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 37 -->
    <ScalarVariable name="f_o_2" valueReference="36" description="Estimated lost thrust of rotor 2 (eq. 5)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 38 -->
    <ScalarVariable name="f_o_3" valueReference="37" description="Estimated lost thrust of rotor 3 (eq. 5)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 39 -->
    <ScalarVariable name="f_o_4" valueReference="38" description="Estimated lost thrust of rotor 4 (eq. 5)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 40 -->
    <ScalarVariable name="fault_level_1" valueReference="39" description="Estimated loss of effectiveness of rotor 1: f_o_1 / commanded thrust (compared with d_T)" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 41 -->
    <ScalarVariable name="fault_level_2" valueReference="40" description="Estimated loss of effectiveness of rotor 2" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 42 -->
    <ScalarVariable name="fault_level_3" valueReference="41" description="Estimated loss of effectiveness of rotor 3" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 43 -->
    <ScalarVariable name="fault_level_4" valueReference="42" description="Estimated loss of effectiveness of rotor 4" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 44 -->
    <ScalarVariable name="fault_flag_1" valueReference="43" description="Eq. (30) indicator of rotor 1 (latched)" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <!-- index 45 -->
    <ScalarVariable name="fault_flag_2" valueReference="44" description="Eq. (30) indicator of rotor 2 (latched)" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <!-- index 46 -->
    <ScalarVariable name="fault_flag_3" valueReference="45" description="Eq. (30) indicator of rotor 3 (latched)" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <!-- index 47 -->
    <ScalarVariable name="fault_flag_4" valueReference="46" description="Eq. (30) indicator of rotor 4 (latched)" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <!-- index 48 -->
    <ScalarVariable name="failed_rotor" valueReference="47" description="The rotor diagnosed as failed (1..4; 0 none)" causality="output" variability="discrete">
      <Integer min="0" max="4"/>
    </ScalarVariable>
    <!-- index 49 -->
    <ScalarVariable name="ftc_active" valueReference="48" description="The fault is handled: four-rotor mode or reconfigured (ftc_state)" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <!-- index 50 -->
    <ScalarVariable name="ftc_state" valueReference="49" description="State of the fault-tolerant control: healthy, four-rotor mode or reconfigured" causality="output" variability="discrete">
      <Enumeration declaredType="FtcState"/>
    </ScalarVariable>
    <!-- index 51 -->
    <ScalarVariable name="loe_1" valueReference="50" description="Loss of effectiveness of rotor 1 from the observer&apos;s torque channels" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 52 -->
    <ScalarVariable name="loe_2" valueReference="51" description="Loss of effectiveness of rotor 2 from the torque channels" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 53 -->
    <ScalarVariable name="loe_3" valueReference="52" description="Loss of effectiveness of rotor 3 from the torque channels" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 54 -->
    <ScalarVariable name="loe_4" valueReference="53" description="Loss of effectiveness of rotor 4 from the torque channels" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 55 -->
    <ScalarVariable name="saturated_1" valueReference="54" description="The command of rotor 1 sits at 0 or F_max" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <!-- index 56 -->
    <ScalarVariable name="saturated_2" valueReference="55" description="The command of rotor 2 sits at 0 or F_max" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <!-- index 57 -->
    <ScalarVariable name="saturated_3" valueReference="56" description="The command of rotor 3 sits at 0 or F_max" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <!-- index 58 -->
    <ScalarVariable name="saturated_4" valueReference="57" description="The command of rotor 4 sits at 0 or F_max" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <!-- index 59 -->
    <ScalarVariable name="Ts" valueReference="58" description="Internal sample time of the controller (observer T)" causality="parameter" variability="fixed">
      <Real unit="s" min="1e-5" max="0.1" start="0.001"/>
    </ScalarVariable>
    <!-- index 60 -->
    <ScalarVariable name="ftc_mode" valueReference="59" description="Reconfiguration after a diagnosed rotor failure: off, the paper&apos;s eq. (56) or physical" causality="parameter" variability="fixed">
      <Enumeration declaredType="FtcMode" start="2"/>
    </ScalarVariable>
    <!-- index 61 -->
    <ScalarVariable name="F_max" valueReference="60" description="Thrust ceiling per rotor (match the plant&apos;s)" causality="parameter" variability="fixed">
      <Real unit="N" min="0" start="3.985"/>
    </ScalarVariable>
    <!-- index 62 -->
    <ScalarVariable name="thrust_limits" valueReference="61" description="true: every command in [0, F_max]; false: the paper&apos;s idealisation (commands may be negative)" causality="parameter" variability="fixed">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 63 -->
    <ScalarVariable name="body_rates_source" valueReference="62" description="Body rates from the inputs p, q, r or derived from the Euler angles and rates" causality="parameter" variability="fixed">
      <Enumeration declaredType="BodyRatesSource" start="0"/>
    </ScalarVariable>
    <!-- index 64 -->
    <ScalarVariable name="d_T" valueReference="63" description="Threshold of the fault indicators (eq. 30) on the estimated loss of effectiveness" causality="parameter" variability="tunable">
      <Real unit="1" min="0" start="0.7"/>
    </ScalarVariable>
    <!-- index 65 -->
    <ScalarVariable name="t_trigger" valueReference="64" description="Time a fault level must stay above d_T before the flag" causality="parameter" variability="tunable">
      <Real unit="s" min="0" start="0.001"/>
    </ScalarVariable>
    <!-- index 66 -->
    <ScalarVariable name="sat_level" valueReference="65" description="With thrust limits: a rotor commanded at F_max whose level exceeds this is flagged too (0 disables)" causality="parameter" variability="tunable">
      <Real unit="1" min="0" start="0.5"/>
    </ScalarVariable>
    <!-- index 67 -->
    <ScalarVariable name="obs_Lambda" valueReference="66" description="Observer: fault estimation gain Lambda (eq. 19)" causality="parameter" variability="fixed">
      <Real unit="1" min="0" start="5"/>
    </ScalarVariable>
    <!-- index 68 -->
    <ScalarVariable name="obs_alpha" valueReference="67" description="Observer: sliding gain adaptation rate (not in the paper)" causality="parameter" variability="fixed">
      <Real unit="1" min="0" start="0.0001"/>
    </ScalarVariable>
    <!-- index 69 -->
    <ScalarVariable name="obs_l_k" valueReference="68" description="Observer: k_hat adaptation rate (not in the paper)" causality="parameter" variability="fixed">
      <Real unit="1" min="0" start="0.001"/>
    </ScalarVariable>
    <!-- index 70 -->
    <ScalarVariable name="obs_s_max" valueReference="69" description="Observer: bound of the sliding gain s" causality="parameter" variability="fixed">
      <Real unit="1" min="0" start="0.005"/>
    </ScalarVariable>
    <!-- index 71 -->
    <ScalarVariable name="obs_k_max" valueReference="70" description="Observer: bound of the adaptive gain k_hat" causality="parameter" variability="fixed">
      <Real unit="1" min="0" start="1"/>
    </ScalarVariable>
    <!-- index 72 -->
    <ScalarVariable name="c_phi" valueReference="71" description="ASMC sliding surface c, roll (eq. 44)" causality="parameter" variability="tunable">
      <Real unit="1/s" min="0" start="16"/>
    </ScalarVariable>
    <!-- index 73 -->
    <ScalarVariable name="c_theta" valueReference="72" description="ASMC sliding surface c, pitch" causality="parameter" variability="tunable">
      <Real unit="1/s" min="0" start="16"/>
    </ScalarVariable>
    <!-- index 74 -->
    <ScalarVariable name="c_psi" valueReference="73" description="ASMC sliding surface c, yaw" causality="parameter" variability="tunable">
      <Real unit="1/s" min="0" start="8"/>
    </ScalarVariable>
    <!-- index 75 -->
    <ScalarVariable name="v_phi" valueReference="74" description="ASMC integral weight v, roll (eq. 44)" causality="parameter" variability="tunable">
      <Real unit="1/s2" min="0" start="64"/>
    </ScalarVariable>
    <!-- index 76 -->
    <ScalarVariable name="v_theta" valueReference="75" description="ASMC integral weight v, pitch" causality="parameter" variability="tunable">
      <Real unit="1/s2" min="0" start="64"/>
    </ScalarVariable>
    <!-- index 77 -->
    <ScalarVariable name="v_psi" valueReference="76" description="ASMC integral weight v, yaw" causality="parameter" variability="tunable">
      <Real unit="1/s2" min="0" start="16"/>
    </ScalarVariable>
    <!-- index 78 -->
    <ScalarVariable name="Gamma0_phi" valueReference="77" description="ASMC initial switching gain, roll" causality="parameter" variability="fixed">
      <Real unit="rad/s2" min="0" start="5"/>
    </ScalarVariable>
    <!-- index 79 -->
    <ScalarVariable name="Gamma0_theta" valueReference="78" description="ASMC initial switching gain, pitch" causality="parameter" variability="fixed">
      <Real unit="rad/s2" min="0" start="5"/>
    </ScalarVariable>
    <!-- index 80 -->
    <ScalarVariable name="Gamma0_psi" valueReference="79" description="ASMC initial switching gain, yaw" causality="parameter" variability="fixed">
      <Real unit="rad/s2" min="0" start="2"/>
    </ScalarVariable>
    <!-- index 81 -->
    <ScalarVariable name="alpha1_phi" valueReference="80" description="ASMC switching gain adaptation, roll (eq. 47)" causality="parameter" variability="tunable">
      <Real unit="1" min="0" start="2"/>
    </ScalarVariable>
    <!-- index 82 -->
    <ScalarVariable name="alpha1_theta" valueReference="81" description="ASMC switching gain adaptation, pitch" causality="parameter" variability="tunable">
      <Real unit="1" min="0" start="2"/>
    </ScalarVariable>
    <!-- index 83 -->
    <ScalarVariable name="alpha1_psi" valueReference="82" description="ASMC switching gain adaptation, yaw" causality="parameter" variability="tunable">
      <Real unit="1" min="0" start="1"/>
    </ScalarVariable>
    <!-- index 84 -->
    <ScalarVariable name="alpha2_phi" valueReference="83" description="RBF weight adaptation, roll (eq. 48)" causality="parameter" variability="tunable">
      <Real unit="1" min="0" start="100"/>
    </ScalarVariable>
    <!-- index 85 -->
    <ScalarVariable name="alpha2_theta" valueReference="84" description="RBF weight adaptation, pitch" causality="parameter" variability="tunable">
      <Real unit="1" min="0" start="100"/>
    </ScalarVariable>
    <!-- index 86 -->
    <ScalarVariable name="alpha2_psi" valueReference="85" description="RBF weight adaptation, yaw" causality="parameter" variability="tunable">
      <Real unit="1" min="0" start="5"/>
    </ScalarVariable>
    <!-- index 87 -->
    <ScalarVariable name="smc_layer" valueReference="86" description="Boundary layer of sat(s) (Remark 3)" causality="parameter" variability="tunable">
      <Real unit="rad/s" displayUnit="deg/s" min="0" start="0.5"/>
    </ScalarVariable>
    <!-- index 88 -->
    <ScalarVariable name="Gamma_max" valueReference="87" description="Bound of the adaptive switching gain" causality="parameter" variability="tunable">
      <Real unit="rad/s2" min="0" start="50"/>
    </ScalarVariable>
    <!-- index 89 -->
    <ScalarVariable name="W_max" valueReference="88" description="Bound of the norm of the RBF weights" causality="parameter" variability="tunable">
      <Real unit="rad/s2" min="0" start="50"/>
    </ScalarVariable>
    <!-- index 90 -->
    <ScalarVariable name="rbf_sigma" valueReference="89" description="Width of the RBF nodes (eq. 40)" causality="parameter" variability="fixed">
      <Real unit="1" min="1e-6" start="2"/>
    </ScalarVariable>
    <!-- index 91 -->
    <ScalarVariable name="Kp_x" valueReference="90" description="Position PID Kp, x (eq. 54)" causality="parameter" variability="tunable">
      <Real unit="1/s2" min="0" start="4"/>
    </ScalarVariable>
    <!-- index 92 -->
    <ScalarVariable name="Kp_y" valueReference="91" description="Position PID Kp, y" causality="parameter" variability="tunable">
      <Real unit="1/s2" min="0" start="4"/>
    </ScalarVariable>
    <!-- index 93 -->
    <ScalarVariable name="Kp_z" valueReference="92" description="Position PID Kp, z" causality="parameter" variability="tunable">
      <Real unit="1/s2" min="0" start="36"/>
    </ScalarVariable>
    <!-- index 94 -->
    <ScalarVariable name="Kd_x" valueReference="93" description="Position PID Kd, x" causality="parameter" variability="tunable">
      <Real unit="1/s" min="0" start="4"/>
    </ScalarVariable>
    <!-- index 95 -->
    <ScalarVariable name="Kd_y" valueReference="94" description="Position PID Kd, y" causality="parameter" variability="tunable">
      <Real unit="1/s" min="0" start="4"/>
    </ScalarVariable>
    <!-- index 96 -->
    <ScalarVariable name="Kd_z" valueReference="95" description="Position PID Kd, z" causality="parameter" variability="tunable">
      <Real unit="1/s" min="0" start="12"/>
    </ScalarVariable>
    <!-- index 97 -->
    <ScalarVariable name="Ki_x" valueReference="96" description="Position PID Ki, x" causality="parameter" variability="tunable">
      <Real unit="1/s3" min="0" start="0.5"/>
    </ScalarVariable>
    <!-- index 98 -->
    <ScalarVariable name="Ki_y" valueReference="97" description="Position PID Ki, y" causality="parameter" variability="tunable">
      <Real unit="1/s3" min="0" start="0.5"/>
    </ScalarVariable>
    <!-- index 99 -->
    <ScalarVariable name="Ki_z" valueReference="98" description="Position PID Ki, z" causality="parameter" variability="tunable">
      <Real unit="1/s3" min="0" start="12"/>
    </ScalarVariable>
    <!-- index 100 -->
    <ScalarVariable name="tilt_max" valueReference="99" description="Largest tilt the position loop asks for" causality="parameter" variability="tunable">
      <Real unit="rad" displayUnit="deg" min="0" max="1.4" start="0.5"/>
    </ScalarVariable>
    <!-- index 101 -->
    <ScalarVariable name="filter_wn" valueReference="100" description="Natural frequency of the attitude set-point filter" causality="parameter" variability="tunable">
      <Real unit="rad/s" min="0" start="20"/>
    </ScalarVariable>
    <!-- index 102 -->
    <ScalarVariable name="spin_q_rate" valueReference="101" description="ftc_mode 2: LQR weight on the body rates p, q" causality="parameter" variability="fixed">
      <Real unit="1" min="0" start="1"/>
    </ScalarVariable>
    <!-- index 103 -->
    <ScalarVariable name="spin_q_dir" valueReference="102" description="ftc_mode 2: LQR weight on the thrust-direction error n_x, n_y" causality="parameter" variability="fixed">
      <Real unit="1" min="0" start="1000"/>
    </ScalarVariable>
    <!-- index 104 -->
    <ScalarVariable name="spin_r_torque" valueReference="103" description="ftc_mode 2: LQR weight on the torque" causality="parameter" variability="fixed">
      <Real unit="1" min="1e-12" start="100"/>
    </ScalarVariable>
    <!-- index 105 -->
    <ScalarVariable name="opposite_fraction" valueReference="104" description="ftc_mode 2: thrust of the rotor opposite the failed one, share of its neighbours&apos; (0: stopped)" causality="parameter" variability="fixed">
      <Real unit="1" min="0" max="1" start="0"/>
    </ScalarVariable>
    <!-- index 106 -->
    <ScalarVariable name="land_after_fault" valueReference="105" description="After a handled failure, descend at land_rate and touch down" causality="parameter" variability="fixed">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- index 107 -->
    <ScalarVariable name="land_rate" valueReference="106" description="Descent rate of the emergency landing" causality="parameter" variability="tunable">
      <Real unit="m/s" min="0" start="0.3"/>
    </ScalarVariable>
    <!-- index 108 -->
    <ScalarVariable name="n_confirm" valueReference="107" description="Consecutive measurements (communication points) a fault level must exceed d_T at before the flag" causality="parameter" variability="tunable">
      <Integer min="1" max="10" start="1"/>
    </ScalarVariable>
    <!-- index 109 -->
    <ScalarVariable name="motor_tau" valueReference="108" description="Time constant of the rotors&apos; first-order lag: set it to your plant&apos;s (0: not told)" causality="parameter" variability="fixed">
      <Real unit="s" min="0" max="1" start="0"/>
    </ScalarVariable>
    <!-- index 110 -->
    <ScalarVariable name="rotor_reaction" valueReference="109" description="The plant&apos;s rotors give the body their reaction torque -J_m dOmega/dt (false: the paper&apos;s eq. 1)" causality="parameter" variability="fixed">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 111 -->
    <ScalarVariable name="comm_step" valueReference="110" description="The master&apos;s communication step if longer than Ts, for the spin-mode design (0: Ts)" causality="parameter" variability="fixed">
      <Real unit="s" min="0" max="0.1" start="0"/>
    </ScalarVariable>
    <!-- index 112 -->
    <ScalarVariable name="spin_aug_q_rate" valueReference="111" description="ftc_mode 2, lag design: LQR weight on the body rates p, q" causality="parameter" variability="fixed">
      <Real unit="1" min="0" start="1"/>
    </ScalarVariable>
    <!-- index 113 -->
    <ScalarVariable name="spin_aug_q_dir" valueReference="112" description="ftc_mode 2, lag design: LQR weight on the thrust-direction error" causality="parameter" variability="fixed">
      <Real unit="1" min="0" start="300"/>
    </ScalarVariable>
    <!-- index 114 -->
    <ScalarVariable name="spin_aug_r_torque" valueReference="113" description="ftc_mode 2, lag design: LQR weight on the torque (motor_tau 0: 100)" causality="parameter" variability="fixed">
      <Real unit="1" min="1e-12" start="300"/>
    </ScalarVariable>
    <!-- index 115 -->
    <ScalarVariable name="spin_aug_r_min" valueReference="114" description="ftc_mode 2, lag design: below this yaw rate, the gain of this rate (motor_tau 0: 5 rad/s)" causality="parameter" variability="fixed">
      <Real unit="rad/s" displayUnit="deg/s" min="0.1" max="40" start="5.5"/>
    </ScalarVariable>
    <!-- index 116 -->
    <ScalarVariable name="spin_boost" valueReference="115" description="ftc_mode 2, lag design: time after the switch the two rotors give at least spin_boost_thrust" causality="parameter" variability="tunable">
      <Real unit="s" min="0" start="0.2"/>
    </ScalarVariable>
    <!-- index 117 -->
    <ScalarVariable name="spin_boost_thrust" valueReference="116" description="Collective thrust of the spin-up boost, in m g" causality="parameter" variability="tunable">
      <Real unit="1" min="0" start="1.25"/>
    </ScalarVariable>
    <!-- index 118 -->
    <ScalarVariable name="partial_losses" valueReference="117" description="ftc_mode 2 with limits: a partly failed rotor flies on, capped (four-rotor mode)" causality="parameter" variability="fixed">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 119 -->
    <ScalarVariable name="partial_level" valueReference="118" description="Partial-loss rule: flag a rotor whose loe_i exceeds this for partial_time" causality="parameter" variability="tunable">
      <Real unit="1" min="0" start="0.3"/>
    </ScalarVariable>
    <!-- index 120 -->
    <ScalarVariable name="partial_time" valueReference="119" description="Partial-loss rule: time loe_i must stay above partial_level" causality="parameter" variability="tunable">
      <Real unit="s" min="0" start="0.01"/>
    </ScalarVariable>
    <!-- index 121 -->
    <ScalarVariable name="partial_margin" valueReference="120" description="Four-rotor mode holds while 2 F_max (1 + eta) &gt;= (1 + partial_margin) m g" causality="parameter" variability="tunable">
      <Real unit="1" min="0" start="0.2"/>
    </ScalarVariable>
    <!-- index 122 -->
    <ScalarVariable name="partial_eta_min" valueReference="121" description="Smallest remaining effectiveness flown on four rotors" causality="parameter" variability="tunable">
      <Real unit="1" min="0" max="1" start="0.2"/>
    </ScalarVariable>
    <!-- index 123 -->
    <ScalarVariable name="total_level" valueReference="122" description="A d_T flag with loe_i at least this is a total loss: the spin mode at once" causality="parameter" variability="tunable">
      <Real unit="1" min="0" start="1.2"/>
    </ScalarVariable>
    <!-- index 124 -->
    <ScalarVariable name="escalate_time" valueReference="123" description="Four-rotor mode: time it may not hold the vehicle before the spin mode" causality="parameter" variability="tunable">
      <Real unit="s" min="0" start="0.03"/>
    </ScalarVariable>
    <!-- index 125 -->
    <ScalarVariable name="eta_filter" valueReference="124" description="Four-rotor mode: time constant of the estimate of the remaining effectiveness" causality="parameter" variability="tunable">
      <Real unit="s" min="0" start="0.05"/>
    </ScalarVariable>
    <!-- index 126 -->
    <ScalarVariable name="max_step_ticks" valueReference="125" description="Most controller ticks one fmi2DoStep may run; a longer step is refused" causality="parameter" variability="fixed">
      <Integer min="1" start="3600000"/>
    </ScalarVariable>
    <!-- index 127 -->
    <ScalarVariable name="opposite_tilt_max" valueReference="126" description="ftc_mode 2: largest tilt of the spin axis in the body that the opposite rotor&apos;s share may ask for" causality="parameter" variability="fixed">
      <Real unit="rad" displayUnit="deg" min="0" max="1" start="0.1"/>
    </ScalarVariable>
    <!-- index 128 -->
    <ScalarVariable name="plan_window" valueReference="127" description="ftc_mode 2, limits, motor_tau told: time after the switch the transition is planned (0: off)" causality="parameter" variability="fixed">
      <Real unit="s" min="0" start="2"/>
    </ScalarVariable>
    <!-- index 129 -->
    <ScalarVariable name="plan_horizon" valueReference="128" description="Planned transition: the prediction horizon" causality="parameter" variability="fixed">
      <Real unit="s" min="0" max="2" start="0.8"/>
    </ScalarVariable>
    <!-- index 130 -->
    <ScalarVariable name="plan_margin" valueReference="129" description="Planned transition: only below this thrust margin (2 F_max over the weight)" causality="parameter" variability="fixed">
      <Real unit="1" min="0" start="1.3"/>
    </ScalarVariable>
    <!-- index 131 -->
    <ScalarVariable name="spin_probe" valueReference="130" description="ftc_mode 2: share of F_max the failed rotor is probed with in the spin mode (0: off)" causality="parameter" variability="fixed">
      <Real unit="1" min="0" max="1" start="0.15"/>
    </ScalarVariable>
    <!-- index 132 -->
    <ScalarVariable name="plan_tilt" valueReference="131" description="Planned transition: largest tilt of the spin axis in the tilted spin (0: never)" causality="parameter" variability="fixed">
      <Real unit="rad" displayUnit="deg" min="0" max="1" start="0.2"/>
    </ScalarVariable>
    <!-- index 133 -->
    <ScalarVariable name="shape_references" valueReference="132" description="Fly a jump of x_ref .. psi_ref (a raw step) as a motion within ref_speed, ref_accel, ref_jerk" causality="parameter" variability="fixed">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 134 -->
    <ScalarVariable name="ref_speed" valueReference="133" description="Shaped references: horizontal speed" causality="parameter" variability="tunable">
      <Real unit="m/s" min="0.01" start="2"/>
    </ScalarVariable>
    <!-- index 135 -->
    <ScalarVariable name="ref_accel" valueReference="134" description="Shaped references: acceleration" causality="parameter" variability="tunable">
      <Real unit="m/s2" min="0.01" start="2"/>
    </ScalarVariable>
    <!-- index 136 -->
    <ScalarVariable name="ref_jerk" valueReference="135" description="Shaped references: jerk" causality="parameter" variability="tunable">
      <Real unit="m/s3" min="0.01" start="8"/>
    </ScalarVariable>
    <!-- index 137 -->
    <ScalarVariable name="ref_climb" valueReference="136" description="Shaped references: climb rate" causality="parameter" variability="tunable">
      <Real unit="m/s" min="0.01" start="1"/>
    </ScalarVariable>
    <!-- index 138 -->
    <ScalarVariable name="ref_sink" valueReference="137" description="Shaped references: sink rate" causality="parameter" variability="tunable">
      <Real unit="m/s" min="0.01" start="0.5"/>
    </ScalarVariable>
    <!-- index 139 -->
    <ScalarVariable name="ref_yaw_rate" valueReference="138" description="Shaped references: yaw rate" causality="parameter" variability="tunable">
      <Real unit="rad/s" displayUnit="deg/s" min="0.01" start="1"/>
    </ScalarVariable>
    <!-- index 140 -->
    <ScalarVariable name="ref_jump" valueReference="139" description="Shaped references: the smallest jump shaped [m, rad] (beyond the feed-forward velocity)" causality="parameter" variability="tunable">
      <Real unit="1" min="0" start="0.05"/>
    </ScalarVariable>
    <!-- index 141 -->
    <ScalarVariable name="rotor_drag_x" valueReference="140" description="The plant&apos;s rotor drag dx (fed forward)" causality="parameter" variability="fixed">
      <Real unit="N.s/m" min="0" start="0"/>
    </ScalarVariable>
    <!-- index 142 -->
    <ScalarVariable name="rotor_drag_y" valueReference="141" description="The plant&apos;s rotor drag dy" causality="parameter" variability="fixed">
      <Real unit="N.s/m" min="0" start="0"/>
    </ScalarVariable>
    <!-- index 143 -->
    <ScalarVariable name="rotor_drag_z" valueReference="142" description="The plant&apos;s rotor drag dz" causality="parameter" variability="fixed">
      <Real unit="N.s/m" min="0" start="0"/>
    </ScalarVariable>
    <!-- index 144 -->
    <ScalarVariable name="parasitic_drag_x" valueReference="143" description="The plant&apos;s parasitic drag cx (fed forward)" causality="parameter" variability="fixed">
      <Real unit="N.s2/m2" min="0" start="0"/>
    </ScalarVariable>
    <!-- index 145 -->
    <ScalarVariable name="parasitic_drag_y" valueReference="144" description="The plant&apos;s parasitic drag cy" causality="parameter" variability="fixed">
      <Real unit="N.s2/m2" min="0" start="0"/>
    </ScalarVariable>
    <!-- index 146 -->
    <ScalarVariable name="parasitic_drag_z" valueReference="145" description="The plant&apos;s parasitic drag cz" causality="parameter" variability="fixed">
      <Real unit="N.s2/m2" min="0" start="0"/>
    </ScalarVariable>
    <!-- index 147 -->
    <ScalarVariable name="m" valueReference="146" description="Mass" causality="parameter" variability="fixed">
      <Real unit="kg" min="1e-6" start="0.65"/>
    </ScalarVariable>
    <!-- index 148 -->
    <ScalarVariable name="L" valueReference="147" description="Arm length" causality="parameter" variability="fixed">
      <Real unit="m" min="1e-6" start="0.23"/>
    </ScalarVariable>
    <!-- index 149 -->
    <ScalarVariable name="Ix" valueReference="148" description="Moment of inertia about body x" causality="parameter" variability="fixed">
      <Real unit="kg.m2" min="1e-9" start="0.0075"/>
    </ScalarVariable>
    <!-- index 150 -->
    <ScalarVariable name="Iy" valueReference="149" description="Moment of inertia about body y" causality="parameter" variability="fixed">
      <Real unit="kg.m2" min="1e-9" start="0.0075"/>
    </ScalarVariable>
    <!-- index 151 -->
    <ScalarVariable name="Iz" valueReference="150" description="Moment of inertia about body z" causality="parameter" variability="fixed">
      <Real unit="kg.m2" min="1e-9" start="0.013"/>
    </ScalarVariable>
    <!-- index 152 -->
    <ScalarVariable name="b" valueReference="151" description="Thrust coefficient (F = b w^2)" causality="parameter" variability="fixed">
      <Real unit="N.s2" min="1e-12" start="3.13e-5"/>
    </ScalarVariable>
    <!-- index 153 -->
    <ScalarVariable name="d" valueReference="152" description="Drag torque coefficient (tau = d w^2)" causality="parameter" variability="fixed">
      <Real unit="N.m.s2" min="0" start="7.5e-7"/>
    </ScalarVariable>
    <!-- index 154 -->
    <ScalarVariable name="J_m" valueReference="153" description="Rotor inertia (gyroscopic term)" causality="parameter" variability="fixed">
      <Real unit="kg.m2" min="0" start="6e-5"/>
    </ScalarVariable>
    <!-- index 155 -->
    <ScalarVariable name="K1" valueReference="154" description="Rotational drag about x (assumed: not in the paper)" causality="parameter" variability="fixed">
      <Real unit="N.m.s" min="0" start="0.012"/>
    </ScalarVariable>
    <!-- index 156 -->
    <ScalarVariable name="K2" valueReference="155" description="Rotational drag about y (assumed)" causality="parameter" variability="fixed">
      <Real unit="N.m.s" min="0" start="0.012"/>
    </ScalarVariable>
    <!-- index 157 -->
    <ScalarVariable name="K3" valueReference="156" description="Rotational drag about z (assumed)" causality="parameter" variability="fixed">
      <Real unit="N.m.s" min="0" start="0.012"/>
    </ScalarVariable>
    <!-- index 158 -->
    <ScalarVariable name="K4" valueReference="157" description="Translational drag along x (assumed)" causality="parameter" variability="fixed">
      <Real unit="N.s/m" min="0" start="0.01"/>
    </ScalarVariable>
    <!-- index 159 -->
    <ScalarVariable name="K5" valueReference="158" description="Translational drag along y (assumed)" causality="parameter" variability="fixed">
      <Real unit="N.s/m" min="0" start="0.01"/>
    </ScalarVariable>
    <!-- index 160 -->
    <ScalarVariable name="K6" valueReference="159" description="Translational drag along z (assumed)" causality="parameter" variability="fixed">
      <Real unit="N.s/m" min="0" start="0.01"/>
    </ScalarVariable>
    <!-- index 161 -->
    <ScalarVariable name="g" valueReference="160" description="Gravity" causality="parameter" variability="fixed">
      <Real unit="m/s2" min="0" start="9.81"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="26" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25"/>
      <Unknown index="27" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25"/>
      <Unknown index="28" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25"/>
      <Unknown index="29" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25"/>
      <Unknown index="30" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25"/>
      <Unknown index="31" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25"/>
      <Unknown index="32" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25"/>
      <Unknown index="33" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25"/>
      <Unknown index="34" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25"/>
      <Unknown index="35" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25"/>
      <Unknown index="36" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25"/>
      <Unknown index="37" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25"/>
      <Unknown index="38" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25"/>
      <Unknown index="39" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25"/>
      <Unknown index="40" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25"/>
      <Unknown index="41" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25"/>
      <Unknown index="42" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25"/>
      <Unknown index="43" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25"/>
      <Unknown index="44" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25"/>
      <Unknown index="45" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25"/>
      <Unknown index="46" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25"/>
      <Unknown index="47" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25"/>
      <Unknown index="48" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25"/>
      <Unknown index="49" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25"/>
      <Unknown index="50" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25"/>
      <Unknown index="51" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25"/>
      <Unknown index="52" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25"/>
      <Unknown index="53" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25"/>
      <Unknown index="54" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25"/>
      <Unknown index="55" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25"/>
      <Unknown index="56" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25"/>
      <Unknown index="57" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25"/>
      <Unknown index="58" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="26" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161"/>
      <Unknown index="27" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161"/>
      <Unknown index="28" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161"/>
      <Unknown index="29" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161"/>
      <Unknown index="30" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161"/>
      <Unknown index="31" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161"/>
      <Unknown index="32" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161"/>
      <Unknown index="33" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161"/>
      <Unknown index="34" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161"/>
      <Unknown index="35" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161"/>
      <Unknown index="36" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161"/>
      <Unknown index="37" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161"/>
      <Unknown index="38" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161"/>
      <Unknown index="39" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161"/>
      <Unknown index="40" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161"/>
      <Unknown index="41" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161"/>
      <Unknown index="42" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161"/>
      <Unknown index="43" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161"/>
      <Unknown index="44" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161"/>
      <Unknown index="45" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161"/>
      <Unknown index="46" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161"/>
      <Unknown index="47" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161"/>
      <Unknown index="48" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161"/>
      <Unknown index="49" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161"/>
      <Unknown index="50" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161"/>
      <Unknown index="51" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161"/>
      <Unknown index="52" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161"/>
      <Unknown index="53" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161"/>
      <Unknown index="54" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161"/>
      <Unknown index="55" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161"/>
      <Unknown index="56" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161"/>
      <Unknown index="57" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161"/>
      <Unknown index="58" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
