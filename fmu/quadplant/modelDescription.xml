<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="quadplant" guid="{04a7bbc1-14e0-5a79-bcf4-fe576edbc888}" description="Quadcopter plant: the paper&apos;s model (Nguyen &amp; Hong 2019, eq. 1) or a rigid-body model, rotor limits, injectable faults, sensor noise, ground contact" author="quadftc developers" version="0.1.0" generationTool="quadftc fmi2-cs" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="quadplant" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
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
    <Unit name="kg">
      <BaseUnit kg="1"/>
    </Unit>
    <Unit name="kg.m2">
      <BaseUnit kg="1" m="2"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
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
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Events: initialization, mode switches, terminations"/>
    <Category name="logStatusWarning" description="Calls that returned fmi2Warning"/>
    <Category name="logStatusError" description="Calls that returned fmi2Error (always logged)"/>
    <Category name="logStatusFatal" description="Calls that returned fmi2Fatal (always logged)"/>
    <Category name="logAll" description="Every message of every category"/>
    <Category name="fdi" description="Fault diagnosis"/>
    <Category name="ftc" description="Fault-tolerant control"/>
    <Category name="plant" description="Plant events: scheduled faults, touchdowns, crashes"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="44" stepSize="0.001"/>
  <ModelVariables>
    <!-- index 1 -->
    <ScalarVariable name="F_cmd_1" valueReference="0" description="Thrust command of rotor 1 (+x)" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="F_cmd_2" valueReference="1" description="Thrust command of rotor 2 (-y)" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="F_cmd_3" valueReference="2" description="Thrust command of rotor 3 (-x)" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="F_cmd_4" valueReference="3" description="Thrust command of rotor 4 (+y)" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="loss_1" valueReference="4" description="Loss of effectiveness of rotor 1 (0 healthy, 1 total loss)" causality="input" variability="continuous">
      <Real unit="1" min="0" max="1" start="0"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="loss_2" valueReference="5" description="Loss of effectiveness of rotor 2 (0 healthy, 1 total loss)" causality="input" variability="continuous">
      <Real unit="1" min="0" max="1" start="0"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="loss_3" valueReference="6" description="Loss of effectiveness of rotor 3 (0 healthy, 1 total loss)" causality="input" variability="continuous">
      <Real unit="1" min="0" max="1" start="0"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="loss_4" valueReference="7" description="Loss of effectiveness of rotor 4 (0 healthy, 1 total loss)" causality="input" variability="continuous">
      <Real unit="1" min="0" max="1" start="0"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="F_offset_1" valueReference="8" description="Additive thrust loss of rotor 1 (Section 4.1 test)" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="F_offset_2" valueReference="9" description="Additive thrust loss of rotor 2 (Section 4.1 test)" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="F_offset_3" valueReference="10" description="Additive thrust loss of rotor 3" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="F_offset_4" valueReference="11" description="Additive thrust loss of rotor 4" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="x" valueReference="12" description="Position x (world, z up)" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="y" valueReference="13" description="Position y" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="z" valueReference="14" description="Altitude z" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="x_dot" valueReference="15" description="Velocity x" causality="output" variability="continuous">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="y_dot" valueReference="16" description="Velocity y" causality="output" variability="continuous">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="z_dot" valueReference="17" description="Velocity z" causality="output" variability="continuous">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="phi" valueReference="18" description="Roll angle (ZYX Euler)" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="theta" valueReference="19" description="Pitch angle (ZYX Euler)" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="psi" valueReference="20" description="Yaw angle (ZYX Euler), continuous: not wrapped to (-pi, pi]" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="phi_dot" valueReference="21" description="Roll angle rate" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="theta_dot" valueReference="22" description="Pitch angle rate" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="psi_dot" valueReference="23" description="Yaw angle rate" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="p" valueReference="24" description="Body rate about body x" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="q" valueReference="25" description="Body rate about body y" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="r" valueReference="26" description="Body rate about body z" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="F_1" valueReference="27" description="Thrust produced by rotor 1" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="F_2" valueReference="28" description="Thrust produced by rotor 2" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="F_3" valueReference="29" description="Thrust produced by rotor 3" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable name="F_4" valueReference="30" description="Thrust produced by rotor 4" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable name="on_ground" valueReference="31" description="The vehicle rests on the ground (z = 0)" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable name="impact_speed" valueReference="32" description="Vertical speed at the last touchdown" causality="output" variability="continuous">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable name="crashed" valueReference="33" description="A touchdown faster than crash_speed or tilted more than 60 degrees happened (latched; the flight ends: rotors stop, the vehicle stays down)" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable name="model" valueReference="34" description="Equations of motion: 1 = the paper&apos;s eq. (1), 2 = rigid body (default)" causality="parameter" variability="fixed">
      <Integer min="1" max="2" start="2"/>
    </ScalarVariable>
    <!-- index 36 -->
    <ScalarVariable name="F_max" valueReference="35" description="Thrust ceiling per rotor (with thrust_limits)" causality="parameter" variability="fixed">
      <Real unit="N" min="0" start="3.985"/>
    </ScalarVariable>
    <!-- index 37 -->
    <ScalarVariable name="thrust_limits" valueReference="36" description="true: 0 &lt;= F_i &lt;= F_max (physical); false: unbounded, thrust may be negative (the paper&apos;s idealisation)" causality="parameter" variability="fixed">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 38 -->
    <ScalarVariable name="motor_tau" valueReference="37" description="Time constant of a first-order motor lag (0: none)" causality="parameter" variability="fixed">
      <Real unit="s" min="0" start="0"/>
    </ScalarVariable>
    <!-- index 39 -->
    <ScalarVariable name="rotor_reaction" valueReference="38" description="The reaction torque -J_m dOmega/dt of the rotors&apos; speed changes acts on the body about z (with motor_tau = 0 the speeds change within a sub-step and exchange the same momentum); false: the paper&apos;s eq. 1, without it" causality="parameter" variability="fixed">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 40 -->
    <ScalarVariable name="fault_rotor" valueReference="39" description="Scheduled fault: rotor 1..4 (0: none)" causality="parameter" variability="fixed">
      <Integer min="0" max="4" start="0"/>
    </ScalarVariable>
    <!-- index 41 -->
    <ScalarVariable name="fault_time" valueReference="40" description="Scheduled fault: from the first sub-step starting at or after this time" causality="parameter" variability="fixed">
      <Real unit="s" start="0"/>
    </ScalarVariable>
    <!-- index 42 -->
    <ScalarVariable name="fault_loss" valueReference="41" description="Scheduled fault: loss of effectiveness (1 = total loss)" causality="parameter" variability="fixed">
      <Real unit="1" min="0" max="1" start="1"/>
    </ScalarVariable>
    <!-- index 43 -->
    <ScalarVariable name="x0" valueReference="42" description="Initial x" causality="parameter" variability="fixed">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <!-- index 44 -->
    <ScalarVariable name="y0" valueReference="43" description="Initial y" causality="parameter" variability="fixed">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <!-- index 45 -->
    <ScalarVariable name="z0" valueReference="44" description="Initial altitude (0: on the ground)" causality="parameter" variability="fixed">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <!-- index 46 -->
    <ScalarVariable name="psi0" valueReference="45" description="Initial yaw" causality="parameter" variability="fixed">
      <Real unit="rad" start="0"/>
    </ScalarVariable>
    <!-- index 47 -->
    <ScalarVariable name="ground" valueReference="46" description="Ground contact at z = 0" causality="parameter" variability="fixed">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 48 -->
    <ScalarVariable name="crash_speed" valueReference="47" description="A touchdown faster than this is a crash" causality="parameter" variability="fixed">
      <Real unit="m/s" min="0" start="1"/>
    </ScalarVariable>
    <!-- index 49 -->
    <ScalarVariable name="noise_angle" valueReference="48" description="Sensor noise standard deviation on phi, theta, psi" causality="parameter" variability="fixed">
      <Real unit="rad" min="0" start="0"/>
    </ScalarVariable>
    <!-- index 50 -->
    <ScalarVariable name="noise_rate" valueReference="49" description="Sensor noise standard deviation on the Euler-angle rates and p, q, r" causality="parameter" variability="fixed">
      <Real unit="rad/s" min="0" start="0"/>
    </ScalarVariable>
    <!-- index 51 -->
    <ScalarVariable name="noise_pos" valueReference="50" description="Sensor noise standard deviation on x, y, z" causality="parameter" variability="fixed">
      <Real unit="m" min="0" start="0"/>
    </ScalarVariable>
    <!-- index 52 -->
    <ScalarVariable name="noise_vel" valueReference="51" description="Sensor noise standard deviation on the velocities" causality="parameter" variability="fixed">
      <Real unit="m/s" min="0" start="0"/>
    </ScalarVariable>
    <!-- index 53 -->
    <ScalarVariable name="seed" valueReference="52" description="Seed of the sensor noise (same seed, same noise)" causality="parameter" variability="fixed">
      <Integer min="0" start="1"/>
    </ScalarVariable>
    <!-- index 54 -->
    <ScalarVariable name="max_substeps" valueReference="53" description="Most RK4 sub-steps one fmi2DoStep may take (default: 1 hour of 1 ms sub-steps); a longer step is refused with fmi2Error before any work" causality="parameter" variability="fixed">
      <Integer min="1" start="3600000"/>
    </ScalarVariable>
    <!-- index 55 -->
    <ScalarVariable name="m" valueReference="54" description="Mass" causality="parameter" variability="fixed">
      <Real unit="kg" min="1e-6" start="0.65"/>
    </ScalarVariable>
    <!-- index 56 -->
    <ScalarVariable name="L" valueReference="55" description="Arm length" causality="parameter" variability="fixed">
      <Real unit="m" min="1e-6" start="0.23"/>
    </ScalarVariable>
    <!-- index 57 -->
    <ScalarVariable name="Ix" valueReference="56" description="Moment of inertia about body x" causality="parameter" variability="fixed">
      <Real unit="kg.m2" min="1e-9" start="0.0075"/>
    </ScalarVariable>
    <!-- index 58 -->
    <ScalarVariable name="Iy" valueReference="57" description="Moment of inertia about body y" causality="parameter" variability="fixed">
      <Real unit="kg.m2" min="1e-9" start="0.0075"/>
    </ScalarVariable>
    <!-- index 59 -->
    <ScalarVariable name="Iz" valueReference="58" description="Moment of inertia about body z" causality="parameter" variability="fixed">
      <Real unit="kg.m2" min="1e-9" start="0.013"/>
    </ScalarVariable>
    <!-- index 60 -->
    <ScalarVariable name="b" valueReference="59" description="Thrust coefficient (F = b w^2)" causality="parameter" variability="fixed">
      <Real unit="N.s2" min="1e-12" start="3.13e-5"/>
    </ScalarVariable>
    <!-- index 61 -->
    <ScalarVariable name="d" valueReference="60" description="Drag torque coefficient (tau = d w^2)" causality="parameter" variability="fixed">
      <Real unit="N.m.s2" min="0" start="7.5e-7"/>
    </ScalarVariable>
    <!-- index 62 -->
    <ScalarVariable name="J_m" valueReference="61" description="Rotor inertia (gyroscopic term)" causality="parameter" variability="fixed">
      <Real unit="kg.m2" min="0" start="6e-5"/>
    </ScalarVariable>
    <!-- index 63 -->
    <ScalarVariable name="K1" valueReference="62" description="Rotational drag about x (assumed: not in the paper)" causality="parameter" variability="fixed">
      <Real unit="N.m.s" min="0" start="0.012"/>
    </ScalarVariable>
    <!-- index 64 -->
    <ScalarVariable name="K2" valueReference="63" description="Rotational drag about y (assumed)" causality="parameter" variability="fixed">
      <Real unit="N.m.s" min="0" start="0.012"/>
    </ScalarVariable>
    <!-- index 65 -->
    <ScalarVariable name="K3" valueReference="64" description="Rotational drag about z (assumed)" causality="parameter" variability="fixed">
      <Real unit="N.m.s" min="0" start="0.012"/>
    </ScalarVariable>
    <!-- index 66 -->
    <ScalarVariable name="K4" valueReference="65" description="Translational drag along x (assumed)" causality="parameter" variability="fixed">
      <Real unit="N.s/m" min="0" start="0.01"/>
    </ScalarVariable>
    <!-- index 67 -->
    <ScalarVariable name="K5" valueReference="66" description="Translational drag along y (assumed)" causality="parameter" variability="fixed">
      <Real unit="N.s/m" min="0" start="0.01"/>
    </ScalarVariable>
    <!-- index 68 -->
    <ScalarVariable name="K6" valueReference="67" description="Translational drag along z (assumed)" causality="parameter" variability="fixed">
      <Real unit="N.s/m" min="0" start="0.01"/>
    </ScalarVariable>
    <!-- index 69 -->
    <ScalarVariable name="g" valueReference="68" description="Gravity" causality="parameter" variability="fixed">
      <Real unit="m/s2" min="0" start="9.81"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="13" dependencies=""/>
      <Unknown index="14" dependencies=""/>
      <Unknown index="15" dependencies=""/>
      <Unknown index="16" dependencies=""/>
      <Unknown index="17" dependencies=""/>
      <Unknown index="18" dependencies=""/>
      <Unknown index="19" dependencies=""/>
      <Unknown index="20" dependencies=""/>
      <Unknown index="21" dependencies=""/>
      <Unknown index="22" dependencies=""/>
      <Unknown index="23" dependencies=""/>
      <Unknown index="24" dependencies=""/>
      <Unknown index="25" dependencies=""/>
      <Unknown index="26" dependencies=""/>
      <Unknown index="27" dependencies=""/>
      <Unknown index="28" dependencies=""/>
      <Unknown index="29" dependencies=""/>
      <Unknown index="30" dependencies=""/>
      <Unknown index="31" dependencies=""/>
      <Unknown index="32" dependencies=""/>
      <Unknown index="33" dependencies=""/>
      <Unknown index="34" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="13" dependencies="43 51 53"/>
      <Unknown index="14" dependencies="44 51 53"/>
      <Unknown index="15" dependencies="45 47 51 53"/>
      <Unknown index="16" dependencies="51 52 53"/>
      <Unknown index="17" dependencies="51 52 53"/>
      <Unknown index="18" dependencies="51 52 53"/>
      <Unknown index="19" dependencies="49 51 52 53"/>
      <Unknown index="20" dependencies="49 51 52 53"/>
      <Unknown index="21" dependencies="46 49 51 52 53"/>
      <Unknown index="22" dependencies="49 50 51 52 53"/>
      <Unknown index="23" dependencies="49 50 51 52 53"/>
      <Unknown index="24" dependencies="49 50 51 52 53"/>
      <Unknown index="25" dependencies="49 50 51 52 53"/>
      <Unknown index="26" dependencies="49 50 51 52 53"/>
      <Unknown index="27" dependencies="49 50 51 52 53"/>
      <Unknown index="28" dependencies=""/>
      <Unknown index="29" dependencies=""/>
      <Unknown index="30" dependencies=""/>
      <Unknown index="31" dependencies=""/>
      <Unknown index="32" dependencies="45 47"/>
      <Unknown index="33" dependencies=""/>
      <Unknown index="34" dependencies=""/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
