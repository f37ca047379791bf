<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="quadplant" guid="{50727639-65a3-5d8c-a3c8-d1a938d9f8b1}" description="Quadcopter plant: the paper&apos;s model (Nguyen &amp; Hong 2019, eq. 1) or a rigid-body model, rotor limits, injectable faults, sensor noise, ground contact" author="quadftc developers" version="0.1.0" generationTool="quadftc fmi2-cs" variableNamingConvention="flat" numberOfEventIndicators="2">
  <ModelExchange modelIdentifier="quadplant" needsExecutionTool="false" completedIntegratorStepNotNeeded="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="true"/>
  <CoSimulation modelIdentifier="quadplant" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="true"/>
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
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
    <Unit name="N/s">
      <BaseUnit kg="1" m="1" s="-3"/>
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
    <SimpleType name="PlantModel" description="The equations of motion">
      <Enumeration>
        <Item name="paper_eq1" value="1" description="The paper&apos;s eq. (1)"/>
        <Item name="rigid_body" value="2" description="Rigid body (the default)"/>
      </Enumeration>
    </SimpleType>
  </TypeDefinitions>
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
      <Real unit="N" min="0" start="0"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="F_offset_2" valueReference="9" description="Additive thrust loss of rotor 2 (Section 4.1 test)" causality="input" variability="continuous">
      <Real unit="N" min="0" start="0"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="F_offset_3" valueReference="10" description="Additive thrust loss of rotor 3" causality="input" variability="continuous">
      <Real unit="N" min="0" start="0"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="F_offset_4" valueReference="11" description="Additive thrust loss of rotor 4" causality="input" variability="continuous">
      <Real unit="N" min="0" start="0"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="wind_x" valueReference="12" description="Wind input x (world, z up), added to the plant&apos;s wind from the next step on" causality="input" variability="continuous">
      <Real unit="m/s" min="-100" max="100" start="0"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="wind_y" valueReference="13" description="Wind input y (world, z up), added to the plant&apos;s wind from the next step on" causality="input" variability="continuous">
      <Real unit="m/s" min="-100" max="100" start="0"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="wind_z" valueReference="14" description="Wind input z (world, z up), added to the plant&apos;s wind from the next step on" causality="input" variability="continuous">
      <Real unit="m/s" min="-100" max="100" start="0"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="x" valueReference="15" description="Position x (world, z up)" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="y" valueReference="16" description="Position y" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="z" valueReference="17" description="Altitude z" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="x_dot" valueReference="18" description="Velocity x" causality="output" variability="continuous">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="y_dot" valueReference="19" description="Velocity y" causality="output" variability="continuous">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="z_dot" valueReference="20" description="Velocity z" causality="output" variability="continuous">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="phi" valueReference="21" description="Roll angle (ZYX Euler)" causality="output" variability="continuous">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="theta" valueReference="22" description="Pitch angle (ZYX Euler)" causality="output" variability="continuous">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="psi" valueReference="23" description="Yaw angle (ZYX Euler), continuous: not wrapped to (-pi, pi]" causality="output" variability="continuous">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="phi_dot" valueReference="24" description="Roll angle rate" causality="output" variability="continuous">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="theta_dot" valueReference="25" description="Pitch angle rate" causality="output" variability="continuous">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="psi_dot" valueReference="26" description="Yaw angle rate" causality="output" variability="continuous">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="p" valueReference="27" description="Body rate about body x" causality="output" variability="continuous">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="q" valueReference="28" description="Body rate about body y" causality="output" variability="continuous">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="r" valueReference="29" description="Body rate about body z" causality="output" variability="continuous">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable name="F_1" valueReference="30" description="Thrust produced by rotor 1" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable name="F_2" valueReference="31" description="Thrust produced by rotor 2" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable name="F_3" valueReference="32" description="Thrust produced by rotor 3" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable name="F_4" valueReference="33" description="Thrust produced by rotor 4" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable name="on_ground" valueReference="34" description="The vehicle rests on the ground (z = 0)" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <!-- index 36 -->
    <ScalarVariable name="impact_speed" valueReference="35" description="Vertical speed at the last touchdown" causality="output" variability="continuous">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 37 -->
    <ScalarVariable name="crashed" valueReference="36" description="A crash: a touchdown faster than crash_speed or tilted more than 60 degrees (latched)" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <!-- index 38 -->
    <ScalarVariable name="wind_at_x" valueReference="37" description="Wind at the vehicle, x (world; the wind input of the last step included)" causality="output" variability="continuous">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 39 -->
    <ScalarVariable name="wind_at_y" valueReference="38" description="Wind at the vehicle, y (world; the wind input of the last step included)" causality="output" variability="continuous">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 40 -->
    <ScalarVariable name="wind_at_z" valueReference="39" description="Wind at the vehicle, z (world; the wind input of the last step included)" causality="output" variability="continuous">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 41 -->
    <ScalarVariable name="airspeed" valueReference="40" description="Airspeed |v - wind| (no noise)" causality="output" variability="continuous">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 42 -->
    <ScalarVariable name="model" valueReference="41" description="Equations of motion: the paper&apos;s eq. (1) or rigid body (default)" causality="parameter" variability="fixed">
      <Enumeration declaredType="PlantModel" start="2"/>
    </ScalarVariable>
    <!-- index 43 -->
    <ScalarVariable name="F_max" valueReference="42" description="Thrust ceiling per rotor (with thrust_limits)" causality="parameter" variability="fixed">
      <Real unit="N" min="0" start="3.985"/>
    </ScalarVariable>
    <!-- index 44 -->
    <ScalarVariable name="thrust_limits" valueReference="43" description="true: 0 &lt;= F_i &lt;= F_max (physical); false: unbounded, the paper&apos;s idealisation" causality="parameter" variability="fixed">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 45 -->
    <ScalarVariable name="motor_tau" valueReference="44" description="Time constant of a first-order motor lag (0: none)" causality="parameter" variability="fixed">
      <Real unit="s" min="0" start="0"/>
    </ScalarVariable>
    <!-- index 46 -->
    <ScalarVariable name="rotor_reaction" valueReference="45" description="The rotors&apos; reaction torque -J_m dOmega/dt acts on the body about z (false: the paper&apos;s eq. 1)" causality="parameter" variability="fixed">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 47 -->
    <ScalarVariable name="fault_rotor" valueReference="46" description="Scheduled fault: rotor 1..4 (0: none)" causality="parameter" variability="fixed">
      <Integer min="0" max="4" start="0"/>
    </ScalarVariable>
    <!-- index 48 -->
    <ScalarVariable name="fault_time" valueReference="47" description="Scheduled fault: from the first sub-step starting at or after this time" causality="parameter" variability="fixed">
      <Real unit="s" start="0"/>
    </ScalarVariable>
    <!-- index 49 -->
    <ScalarVariable name="fault_loss" valueReference="48" description="Scheduled fault: loss of effectiveness (1 = total loss)" causality="parameter" variability="fixed">
      <Real unit="1" min="0" max="1" start="1"/>
    </ScalarVariable>
    <!-- index 50 -->
    <ScalarVariable name="x0" valueReference="49" description="Initial x" causality="parameter" variability="fixed">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <!-- index 51 -->
    <ScalarVariable name="y0" valueReference="50" description="Initial y" causality="parameter" variability="fixed">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <!-- index 52 -->
    <ScalarVariable name="z0" valueReference="51" description="Initial altitude (0: on the ground)" causality="parameter" variability="fixed">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <!-- index 53 -->
    <ScalarVariable name="psi0" valueReference="52" description="Initial yaw" causality="parameter" variability="fixed">
      <Real unit="rad" displayUnit="deg" start="0"/>
    </ScalarVariable>
    <!-- index 54 -->
    <ScalarVariable name="ground" valueReference="53" description="Ground contact at z = 0" causality="parameter" variability="fixed">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 55 -->
    <ScalarVariable name="crash_speed" valueReference="54" description="A touchdown faster than this is a crash" causality="parameter" variability="fixed">
      <Real unit="m/s" min="0" start="1"/>
    </ScalarVariable>
    <!-- index 56 -->
    <ScalarVariable name="noise_angle" valueReference="55" description="Sensor noise standard deviation on phi, theta, psi" causality="parameter" variability="fixed">
      <Real unit="rad" displayUnit="deg" min="0" start="0"/>
    </ScalarVariable>
    <!-- index 57 -->
    <ScalarVariable name="noise_rate" valueReference="56" description="Sensor noise standard deviation on the Euler-angle rates and p, q, r" causality="parameter" variability="fixed">
      <Real unit="rad/s" displayUnit="deg/s" min="0" start="0"/>
    </ScalarVariable>
    <!-- index 58 -->
    <ScalarVariable name="noise_pos" valueReference="57" description="Sensor noise standard deviation on x, y, z" causality="parameter" variability="fixed">
      <Real unit="m" min="0" start="0"/>
    </ScalarVariable>
    <!-- index 59 -->
    <ScalarVariable name="noise_vel" valueReference="58" description="Sensor noise standard deviation on the velocities" causality="parameter" variability="fixed">
      <Real unit="m/s" min="0" start="0"/>
    </ScalarVariable>
    <!-- index 60 -->
    <ScalarVariable name="seed" valueReference="59" description="Seed of the sensor noise (same seed, same noise)" causality="parameter" variability="fixed">
      <Integer min="0" start="1"/>
    </ScalarVariable>
    <!-- index 61 -->
    <ScalarVariable name="max_substeps" valueReference="60" description="Most RK4 sub-steps one fmi2DoStep may take; a longer step is refused" causality="parameter" variability="fixed">
      <Integer min="1" start="3600000"/>
    </ScalarVariable>
    <!-- index 62 -->
    <ScalarVariable name="wind_speed" valueReference="61" description="Mean wind speed (at 20 ft with wind_shear)" causality="parameter" variability="fixed">
      <Real unit="m/s" min="0" start="0"/>
    </ScalarVariable>
    <!-- index 63 -->
    <ScalarVariable name="wind_from" valueReference="62" description="Azimuth the mean wind blows from, about +z from +x" causality="parameter" variability="fixed">
      <Real unit="rad" displayUnit="deg" start="0"/>
    </ScalarVariable>
    <!-- index 64 -->
    <ScalarVariable name="wind_shear" valueReference="63" description="The mean wind follows the MIL-F-8785C log profile with altitude" causality="parameter" variability="fixed">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- index 65 -->
    <ScalarVariable name="wind_z0" valueReference="64" description="Surface roughness z0 of the shear profile (0.15 ft)" causality="parameter" variability="fixed">
      <Real unit="m" min="0" max="0.9" start="0.045720000000000004"/>
    </ScalarVariable>
    <!-- index 66 -->
    <ScalarVariable name="turbulence_w20" valueReference="65" description="Dryden turbulence: wind at 20 ft W20 (0 off; light 7.72, moderate 15.43)" causality="parameter" variability="fixed">
      <Real unit="m/s" min="0" start="0"/>
    </ScalarVariable>
    <!-- index 67 -->
    <ScalarVariable name="advection_min_speed" valueReference="66" description="Least speed at which the vehicle crosses the turbulence and gust" causality="parameter" variability="fixed">
      <Real unit="m/s" min="0" start="1"/>
    </ScalarVariable>
    <!-- index 68 -->
    <ScalarVariable name="gust_amplitude" valueReference="67" description="1-cosine gust: peak speed (0: no gust)" causality="parameter" variability="fixed">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <!-- index 69 -->
    <ScalarVariable name="gust_length" valueReference="68" description="1-cosine gust: build-up distance d_m" causality="parameter" variability="fixed">
      <Real unit="m" min="0" start="5"/>
    </ScalarVariable>
    <!-- index 70 -->
    <ScalarVariable name="gust_hold" valueReference="69" description="1-cosine gust: distance the peak holds (negative: for ever)" causality="parameter" variability="fixed">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <!-- index 71 -->
    <ScalarVariable name="gust_from" valueReference="70" description="1-cosine gust: azimuth it blows from" causality="parameter" variability="fixed">
      <Real unit="rad" displayUnit="deg" start="0"/>
    </ScalarVariable>
    <!-- index 72 -->
    <ScalarVariable name="gust_elevation" valueReference="71" description="1-cosine gust: angle above the horizontal (pi/2: updraft)" causality="parameter" variability="fixed">
      <Real unit="rad" displayUnit="deg" start="0"/>
    </ScalarVariable>
    <!-- index 73 -->
    <ScalarVariable name="gust_start" valueReference="72" description="1-cosine gust: start time (a time of the simulation, like fault_time)" causality="parameter" variability="fixed">
      <Real unit="s" start="0"/>
    </ScalarVariable>
    <!-- index 74 -->
    <ScalarVariable name="rotor_drag_x" valueReference="73" description="Rotor drag dx along body x (linear in the airspeed)" causality="parameter" variability="fixed">
      <Real unit="N.s/m" min="0" start="0"/>
    </ScalarVariable>
    <!-- index 75 -->
    <ScalarVariable name="rotor_drag_y" valueReference="74" description="Rotor drag dy along body y" causality="parameter" variability="fixed">
      <Real unit="N.s/m" min="0" start="0"/>
    </ScalarVariable>
    <!-- index 76 -->
    <ScalarVariable name="rotor_drag_z" valueReference="75" description="Rotor drag dz along body z" causality="parameter" variability="fixed">
      <Real unit="N.s/m" min="0" start="0"/>
    </ScalarVariable>
    <!-- index 77 -->
    <ScalarVariable name="parasitic_drag_x" valueReference="76" description="Parasitic drag cx along body x (quadratic in the airspeed)" causality="parameter" variability="fixed">
      <Real unit="N.s2/m2" min="0" start="0"/>
    </ScalarVariable>
    <!-- index 78 -->
    <ScalarVariable name="parasitic_drag_y" valueReference="77" description="Parasitic drag cy along body y" causality="parameter" variability="fixed">
      <Real unit="N.s2/m2" min="0" start="0"/>
    </ScalarVariable>
    <!-- index 79 -->
    <ScalarVariable name="parasitic_drag_z" valueReference="78" description="Parasitic drag cz along body z" causality="parameter" variability="fixed">
      <Real unit="N.s2/m2" min="0" start="0"/>
    </ScalarVariable>
    <!-- index 80 -->
    <ScalarVariable name="motor_tau_down" valueReference="79" description="Motor time constant while braking (negative: motor_tau)" causality="parameter" variability="fixed">
      <Real unit="s" start="-1"/>
    </ScalarVariable>
    <!-- index 81 -->
    <ScalarVariable name="state_x" valueReference="80" description="Model Exchange state: position x (world)" causality="local" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 82 -->
    <ScalarVariable name="state_y" valueReference="81" description="Model Exchange state: position y" causality="local" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 83 -->
    <ScalarVariable name="state_z" valueReference="82" description="Model Exchange state: altitude z" causality="local" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 84 -->
    <ScalarVariable name="state_vx" valueReference="83" description="Model Exchange state: velocity x (world)" causality="local" variability="continuous">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 85 -->
    <ScalarVariable name="state_vy" valueReference="84" description="Model Exchange state: velocity y" causality="local" variability="continuous">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 86 -->
    <ScalarVariable name="state_vz" valueReference="85" description="Model Exchange state: velocity z" causality="local" variability="continuous">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 87 -->
    <ScalarVariable name="state_qw" valueReference="86" description="Model Exchange state: attitude quaternion w (body to world; renormalised at events)" causality="local" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 88 -->
    <ScalarVariable name="state_qx" valueReference="87" description="Model Exchange state: attitude quaternion x" causality="local" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 89 -->
    <ScalarVariable name="state_qy" valueReference="88" description="Model Exchange state: attitude quaternion y" causality="local" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 90 -->
    <ScalarVariable name="state_qz" valueReference="89" description="Model Exchange state: attitude quaternion z" causality="local" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 91 -->
    <ScalarVariable name="state_p" valueReference="90" description="Model Exchange state: body rate p" causality="local" variability="continuous">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <!-- index 92 -->
    <ScalarVariable name="state_q" valueReference="91" description="Model Exchange state: body rate q" causality="local" variability="continuous">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <!-- index 93 -->
    <ScalarVariable name="state_r" valueReference="92" description="Model Exchange state: body rate r" causality="local" variability="continuous">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <!-- index 94 -->
    <ScalarVariable name="state_F_lag_1" valueReference="93" description="Model Exchange state: lagged thrust command of rotor 1 (motor lag)" causality="local" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 95 -->
    <ScalarVariable name="state_F_lag_2" valueReference="94" description="Model Exchange state: lagged thrust command of rotor 2" causality="local" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 96 -->
    <ScalarVariable name="state_F_lag_3" valueReference="95" description="Model Exchange state: lagged thrust command of rotor 3" causality="local" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 97 -->
    <ScalarVariable name="state_F_lag_4" valueReference="96" description="Model Exchange state: lagged thrust command of rotor 4" causality="local" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 98 -->
    <ScalarVariable name="state_gust_s" valueReference="97" description="Model Exchange state: distance the gust has travelled past the vehicle" causality="local" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 99 -->
    <ScalarVariable name="der(state_x)" valueReference="98" description="Derivative of state_x (Model Exchange; in Co-Simulation at the last communication point)" causality="local" variability="continuous">
      <Real unit="m/s" derivative="81"/>
    </ScalarVariable>
    <!-- index 100 -->
    <ScalarVariable name="der(state_y)" valueReference="99" description="Derivative of state_y (Model Exchange; in Co-Simulation at the last communication point)" causality="local" variability="continuous">
      <Real unit="m/s" derivative="82"/>
    </ScalarVariable>
    <!-- index 101 -->
    <ScalarVariable name="der(state_z)" valueReference="100" description="Derivative of state_z (Model Exchange; in Co-Simulation at the last communication point)" causality="local" variability="continuous">
      <Real unit="m/s" derivative="83"/>
    </ScalarVariable>
    <!-- index 102 -->
    <ScalarVariable name="der(state_vx)" valueReference="101" description="Derivative of state_vx (Model Exchange; in Co-Simulation at the last communication point)" causality="local" variability="continuous">
      <Real unit="m/s2" derivative="84"/>
    </ScalarVariable>
    <!-- index 103 -->
    <ScalarVariable name="der(state_vy)" valueReference="102" description="Derivative of state_vy (Model Exchange; in Co-Simulation at the last communication point)" causality="local" variability="continuous">
      <Real unit="m/s2" derivative="85"/>
    </ScalarVariable>
    <!-- index 104 -->
    <ScalarVariable name="der(state_vz)" valueReference="103" description="Derivative of state_vz (Model Exchange; in Co-Simulation at the last communication point)" causality="local" variability="continuous">
      <Real unit="m/s2" derivative="86"/>
    </ScalarVariable>
    <!-- index 105 -->
    <ScalarVariable name="der(state_qw)" valueReference="104" description="Derivative of state_qw (Model Exchange; in Co-Simulation at the last communication point)" causality="local" variability="continuous">
      <Real unit="1/s" derivative="87"/>
    </ScalarVariable>
    <!-- index 106 -->
    <ScalarVariable name="der(state_qx)" valueReference="105" description="Derivative of state_qx (Model Exchange; in Co-Simulation at the last communication point)" causality="local" variability="continuous">
      <Real unit="1/s" derivative="88"/>
    </ScalarVariable>
    <!-- index 107 -->
    <ScalarVariable name="der(state_qy)" valueReference="106" description="Derivative of state_qy (Model Exchange; in Co-Simulation at the last communication point)" causality="local" variability="continuous">
      <Real unit="1/s" derivative="89"/>
    </ScalarVariable>
    <!-- index 108 -->
    <ScalarVariable name="der(state_qz)" valueReference="107" description="Derivative of state_qz (Model Exchange; in Co-Simulation at the last communication point)" causality="local" variability="continuous">
      <Real unit="1/s" derivative="90"/>
    </ScalarVariable>
    <!-- index 109 -->
    <ScalarVariable name="der(state_p)" valueReference="108" description="Derivative of state_p (Model Exchange; in Co-Simulation at the last communication point)" causality="local" variability="continuous">
      <Real unit="rad/s2" derivative="91"/>
    </ScalarVariable>
    <!-- index 110 -->
    <ScalarVariable name="der(state_q)" valueReference="109" description="Derivative of state_q (Model Exchange; in Co-Simulation at the last communication point)" causality="local" variability="continuous">
      <Real unit="rad/s2" derivative="92"/>
    </ScalarVariable>
    <!-- index 111 -->
    <ScalarVariable name="der(state_r)" valueReference="110" description="Derivative of state_r (Model Exchange; in Co-Simulation at the last communication point)" causality="local" variability="continuous">
      <Real unit="rad/s2" derivative="93"/>
    </ScalarVariable>
    <!-- index 112 -->
    <ScalarVariable name="der(state_F_lag_1)" valueReference="111" description="Derivative of state_F_lag_1 (Model Exchange; in Co-Simulation at the last communication point)" causality="local" variability="continuous">
      <Real unit="N/s" derivative="94"/>
    </ScalarVariable>
    <!-- index 113 -->
    <ScalarVariable name="der(state_F_lag_2)" valueReference="112" description="Derivative of state_F_lag_2 (Model Exchange; in Co-Simulation at the last communication point)" causality="local" variability="continuous">
      <Real unit="N/s" derivative="95"/>
    </ScalarVariable>
    <!-- index 114 -->
    <ScalarVariable name="der(state_F_lag_3)" valueReference="113" description="Derivative of state_F_lag_3 (Model Exchange; in Co-Simulation at the last communication point)" causality="local" variability="continuous">
      <Real unit="N/s" derivative="96"/>
    </ScalarVariable>
    <!-- index 115 -->
    <ScalarVariable name="der(state_F_lag_4)" valueReference="114" description="Derivative of state_F_lag_4 (Model Exchange; in Co-Simulation at the last communication point)" causality="local" variability="continuous">
      <Real unit="N/s" derivative="97"/>
    </ScalarVariable>
    <!-- index 116 -->
    <ScalarVariable name="der(state_gust_s)" valueReference="115" description="Derivative of state_gust_s (Model Exchange; in Co-Simulation at the last communication point)" causality="local" variability="continuous">
      <Real unit="m/s" derivative="98"/>
    </ScalarVariable>
    <!-- index 117 -->
    <ScalarVariable name="event_touchdown" valueReference="116" description="Event indicator: the altitude, a touchdown where it falls through 0 (1 when not in use)" causality="local" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 118 -->
    <ScalarVariable name="event_liftoff" valueReference="117" description="Event indicator: on the ground, lift minus weight (lift-off where it rises through 0; 1 in the air)" causality="local" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 119 -->
    <ScalarVariable name="noise_period" valueReference="118" description="Model Exchange: period of the sensor-noise samples (time events)" causality="parameter" variability="fixed">
      <Real unit="s" min="1e-6" start="0.001"/>
    </ScalarVariable>
    <!-- index 120 -->
    <ScalarVariable name="m" valueReference="119" description="Mass" causality="parameter" variability="fixed">
      <Real unit="kg" min="1e-6" start="0.65"/>
    </ScalarVariable>
    <!-- index 121 -->
    <ScalarVariable name="L" valueReference="120" description="Arm length" causality="parameter" variability="fixed">
      <Real unit="m" min="1e-6" start="0.23"/>
    </ScalarVariable>
    <!-- index 122 -->
    <ScalarVariable name="Ix" valueReference="121" description="Moment of inertia about body x" causality="parameter" variability="fixed">
      <Real unit="kg.m2" min="1e-9" start="0.0075"/>
    </ScalarVariable>
    <!-- index 123 -->
    <ScalarVariable name="Iy" valueReference="122" description="Moment of inertia about body y" causality="parameter" variability="fixed">
      <Real unit="kg.m2" min="1e-9" start="0.0075"/>
    </ScalarVariable>
    <!-- index 124 -->
    <ScalarVariable name="Iz" valueReference="123" description="Moment of inertia about body z" causality="parameter" variability="fixed">
      <Real unit="kg.m2" min="1e-9" start="0.013"/>
    </ScalarVariable>
    <!-- index 125 -->
    <ScalarVariable name="b" valueReference="124" description="Thrust coefficient (F = b w^2)" causality="parameter" variability="fixed">
      <Real unit="N.s2" min="1e-12" start="3.13e-5"/>
    </ScalarVariable>
    <!-- index 126 -->
    <ScalarVariable name="d" valueReference="125" description="Drag torque coefficient (tau = d w^2)" causality="parameter" variability="fixed">
      <Real unit="N.m.s2" min="0" start="7.5e-7"/>
    </ScalarVariable>
    <!-- index 127 -->
    <ScalarVariable name="J_m" valueReference="126" description="Rotor inertia (gyroscopic term)" causality="parameter" variability="fixed">
      <Real unit="kg.m2" min="0" start="6e-5"/>
    </ScalarVariable>
    <!-- index 128 -->
    <ScalarVariable name="K1" valueReference="127" description="Rotational drag about x (assumed: not in the paper)" causality="parameter" variability="fixed">
      <Real unit="N.m.s" min="0" start="0.012"/>
    </ScalarVariable>
    <!-- index 129 -->
    <ScalarVariable name="K2" valueReference="128" description="Rotational drag about y (assumed)" causality="parameter" variability="fixed">
      <Real unit="N.m.s" min="0" start="0.012"/>
    </ScalarVariable>
    <!-- index 130 -->
    <ScalarVariable name="K3" valueReference="129" description="Rotational drag about z (assumed)" causality="parameter" variability="fixed">
      <Real unit="N.m.s" min="0" start="0.012"/>
    </ScalarVariable>
    <!-- index 131 -->
    <ScalarVariable name="K4" valueReference="130" description="Translational drag along x (assumed)" causality="parameter" variability="fixed">
      <Real unit="N.s/m" min="0" start="0.01"/>
    </ScalarVariable>
    <!-- index 132 -->
    <ScalarVariable name="K5" valueReference="131" description="Translational drag along y (assumed)" causality="parameter" variability="fixed">
      <Real unit="N.s/m" min="0" start="0.01"/>
    </ScalarVariable>
    <!-- index 133 -->
    <ScalarVariable name="K6" valueReference="132" description="Translational drag along z (assumed)" causality="parameter" variability="fixed">
      <Real unit="N.s/m" min="0" start="0.01"/>
    </ScalarVariable>
    <!-- index 134 -->
    <ScalarVariable name="g" valueReference="133" description="Gravity" causality="parameter" variability="fixed">
      <Real unit="m/s2" min="0" start="9.81"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="16" dependencies="81"/>
      <Unknown index="17" dependencies="82"/>
      <Unknown index="18" dependencies="83"/>
      <Unknown index="19" dependencies="84"/>
      <Unknown index="20" dependencies="85"/>
      <Unknown index="21" dependencies="86"/>
      <Unknown index="22" dependencies="87 88 89 90"/>
      <Unknown index="23" dependencies="87 88 89 90"/>
      <Unknown index="24" dependencies="87 88 89 90"/>
      <Unknown index="25" dependencies="87 88 89 90 91 92 93"/>
      <Unknown index="26" dependencies="87 88 89 90 92 93"/>
      <Unknown index="27" dependencies="87 88 89 90 92 93"/>
      <Unknown index="28" dependencies="91"/>
      <Unknown index="29" dependencies="92"/>
      <Unknown index="30" dependencies="93"/>
      <Unknown index="31" dependencies="1 5 9 94"/>
      <Unknown index="32" dependencies="2 6 10 95"/>
      <Unknown index="33" dependencies="3 7 11 96"/>
      <Unknown index="34" dependencies="4 8 12 97"/>
      <Unknown index="35" dependencies="81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98"/>
      <Unknown index="36" dependencies=""/>
      <Unknown index="37" dependencies="81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98"/>
      <Unknown index="38" dependencies="13 83 98"/>
      <Unknown index="39" dependencies="14 83 98"/>
      <Unknown index="40" dependencies="15 98"/>
      <Unknown index="41" dependencies="13 14 15 83 84 85 86 98"/>
    </Outputs>
    <Derivatives>
      <Unknown index="99" dependencies="84"/>
      <Unknown index="100" dependencies="85"/>
      <Unknown index="101" dependencies="86"/>
      <Unknown index="102" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 83 84 85 86 87 88 89 90 94 95 96 97 98"/>
      <Unknown index="103" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 83 84 85 86 87 88 89 90 94 95 96 97 98"/>
      <Unknown index="104" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 83 84 85 86 87 88 89 90 94 95 96 97 98"/>
      <Unknown index="105" dependencies="87 88 89 90 91 92 93"/>
      <Unknown index="106" dependencies="87 88 89 90 91 92 93"/>
      <Unknown index="107" dependencies="87 88 89 90 91 92 93"/>
      <Unknown index="108" dependencies="87 88 89 90 91 92 93"/>
      <Unknown index="109" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 91 92 93 94 95 96 97"/>
      <Unknown index="110" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 91 92 93 94 95 96 97"/>
      <Unknown index="111" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 91 92 93 94 95 96 97"/>
      <Unknown index="112" dependencies="1 94"/>
      <Unknown index="113" dependencies="2 95"/>
      <Unknown index="114" dependencies="3 96"/>
      <Unknown index="115" dependencies="4 97"/>
      <Unknown index="116" dependencies="83 84 85 86"/>
    </Derivatives>
    <InitialUnknowns>
      <Unknown index="16" dependencies="50 58 60"/>
      <Unknown index="17" dependencies="51 58 60"/>
      <Unknown index="18" dependencies="52 54 58 60"/>
      <Unknown index="19" dependencies="58 59 60"/>
      <Unknown index="20" dependencies="58 59 60"/>
      <Unknown index="21" dependencies="58 59 60"/>
      <Unknown index="22" dependencies="56 58 59 60"/>
      <Unknown index="23" dependencies="56 58 59 60"/>
      <Unknown index="24" dependencies="53 56 58 59 60"/>
      <Unknown index="25" dependencies="56 57 58 59 60"/>
      <Unknown index="26" dependencies="56 57 58 59 60"/>
      <Unknown index="27" dependencies="56 57 58 59 60"/>
      <Unknown index="28" dependencies="56 57 58 59 60"/>
      <Unknown index="29" dependencies="56 57 58 59 60"/>
      <Unknown index="30" dependencies="56 57 58 59 60"/>
      <Unknown index="31" dependencies="1 5 9 43 44 45 52 54 80 120 134"/>
      <Unknown index="32" dependencies="2 6 10 43 44 45 52 54 80 120 134"/>
      <Unknown index="33" dependencies="3 7 11 43 44 45 52 54 80 120 134"/>
      <Unknown index="34" dependencies="4 8 12 43 44 45 52 54 80 120 134"/>
      <Unknown index="35" dependencies="52 54"/>
      <Unknown index="36" dependencies=""/>
      <Unknown index="37" dependencies=""/>
      <Unknown index="38" dependencies="42 50 51 52 54 60 62 63 64 65 66 67 68 69 70 71 72 73"/>
      <Unknown index="39" dependencies="42 50 51 52 54 60 62 63 64 65 66 67 68 69 70 71 72 73"/>
      <Unknown index="40" dependencies="42 50 51 52 54 60 62 63 64 65 66 67 68 69 70 71 72 73"/>
      <Unknown index="41" dependencies="42 50 51 52 54 60 62 63 64 65 66 67 68 69 70 71 72 73"/>
      <Unknown index="81"/>
      <Unknown index="82"/>
      <Unknown index="83"/>
      <Unknown index="84"/>
      <Unknown index="85"/>
      <Unknown index="86"/>
      <Unknown index="87"/>
      <Unknown index="88"/>
      <Unknown index="89"/>
      <Unknown index="90"/>
      <Unknown index="91"/>
      <Unknown index="92"/>
      <Unknown index="93"/>
      <Unknown index="94"/>
      <Unknown index="95"/>
      <Unknown index="96"/>
      <Unknown index="97"/>
      <Unknown index="98"/>
      <Unknown index="99"/>
      <Unknown index="100"/>
      <Unknown index="101"/>
      <Unknown index="102"/>
      <Unknown index="103"/>
      <Unknown index="104"/>
      <Unknown index="105"/>
      <Unknown index="106"/>
      <Unknown index="107"/>
      <Unknown index="108"/>
      <Unknown index="109"/>
      <Unknown index="110"/>
      <Unknown index="111"/>
      <Unknown index="112"/>
      <Unknown index="113"/>
      <Unknown index="114"/>
      <Unknown index="115"/>
      <Unknown index="116"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
