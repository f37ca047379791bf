<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="quadplant" guid="{c8bc89bc-e00b-5fd9-863f-924b54e36d13}" description="Quadcopter plant: the paper&apos;s model (Nguyen &amp; Hong 2019, eq. 1) or a rigid-body model, rotor limits, injectable faults, sensor noise, ground contact" author="quadftc developers" version="0.1.0" generationTool="quadftc fmi2-cs" variableNamingConvention="flat">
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
      <DisplayUnit name="deg" factor="57.29577951308232"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
      <DisplayUnit name="deg/s" factor="57.29577951308232"/>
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
    <ScalarVariable name="m" valueReference="80" description="Mass" causality="parameter" variability="fixed">
      <Real unit="kg" min="1e-6" start="0.65"/>
    </ScalarVariable>
    <!-- index 82 -->
    <ScalarVariable name="L" valueReference="81" description="Arm length" causality="parameter" variability="fixed">
      <Real unit="m" min="1e-6" start="0.23"/>
    </ScalarVariable>
    <!-- index 83 -->
    <ScalarVariable name="Ix" valueReference="82" description="Moment of inertia about body x" causality="parameter" variability="fixed">
      <Real unit="kg.m2" min="1e-9" start="0.0075"/>
    </ScalarVariable>
    <!-- index 84 -->
    <ScalarVariable name="Iy" valueReference="83" description="Moment of inertia about body y" causality="parameter" variability="fixed">
      <Real unit="kg.m2" min="1e-9" start="0.0075"/>
    </ScalarVariable>
    <!-- index 85 -->
    <ScalarVariable name="Iz" valueReference="84" description="Moment of inertia about body z" causality="parameter" variability="fixed">
      <Real unit="kg.m2" min="1e-9" start="0.013"/>
    </ScalarVariable>
    <!-- index 86 -->
    <ScalarVariable name="b" valueReference="85" description="Thrust coefficient (F = b w^2)" causality="parameter" variability="fixed">
      <Real unit="N.s2" min="1e-12" start="3.13e-5"/>
    </ScalarVariable>
    <!-- index 87 -->
    <ScalarVariable name="d" valueReference="86" description="Drag torque coefficient (tau = d w^2)" causality="parameter" variability="fixed">
      <Real unit="N.m.s2" min="0" start="7.5e-7"/>
    </ScalarVariable>
    <!-- index 88 -->
    <ScalarVariable name="J_m" valueReference="87" description="Rotor inertia (gyroscopic term)" causality="parameter" variability="fixed">
      <Real unit="kg.m2" min="0" start="6e-5"/>
    </ScalarVariable>
    <!-- index 89 -->
    <ScalarVariable name="K1" valueReference="88" description="Rotational drag about x (assumed: not in the paper)" causality="parameter" variability="fixed">
      <Real unit="N.m.s" min="0" start="0.012"/>
    </ScalarVariable>
    <!-- index 90 -->
    <ScalarVariable name="K2" valueReference="89" description="Rotational drag about y (assumed)" causality="parameter" variability="fixed">
      <Real unit="N.m.s" min="0" start="0.012"/>
    </ScalarVariable>
    <!-- index 91 -->
    <ScalarVariable name="K3" valueReference="90" description="Rotational drag about z (assumed)" causality="parameter" variability="fixed">
      <Real unit="N.m.s" min="0" start="0.012"/>
    </ScalarVariable>
    <!-- index 92 -->
    <ScalarVariable name="K4" valueReference="91" description="Translational drag along x (assumed)" causality="parameter" variability="fixed">
      <Real unit="N.s/m" min="0" start="0.01"/>
    </ScalarVariable>
    <!-- index 93 -->
    <ScalarVariable name="K5" valueReference="92" description="Translational drag along y (assumed)" causality="parameter" variability="fixed">
      <Real unit="N.s/m" min="0" start="0.01"/>
    </ScalarVariable>
    <!-- index 94 -->
    <ScalarVariable name="K6" valueReference="93" description="Translational drag along z (assumed)" causality="parameter" variability="fixed">
      <Real unit="N.s/m" min="0" start="0.01"/>
    </ScalarVariable>
    <!-- index 95 -->
    <ScalarVariable name="g" valueReference="94" description="Gravity" causality="parameter" variability="fixed">
      <Real unit="m/s2" min="0" start="9.81"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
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
      <Unknown index="35" dependencies=""/>
      <Unknown index="36" dependencies=""/>
      <Unknown index="37" dependencies=""/>
      <Unknown index="38" dependencies=""/>
      <Unknown index="39" dependencies=""/>
      <Unknown index="40" dependencies=""/>
      <Unknown index="41" dependencies=""/>
    </Outputs>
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
      <Unknown index="31" dependencies=""/>
      <Unknown index="32" dependencies=""/>
      <Unknown index="33" dependencies=""/>
      <Unknown index="34" dependencies=""/>
      <Unknown index="35" dependencies="52 54"/>
      <Unknown index="36" dependencies=""/>
      <Unknown index="37" dependencies=""/>
      <Unknown index="38" dependencies="42 50 51 52 54 60 62 63 64 65 66 67 68 69 70 71 72 73"/>
      <Unknown index="39" dependencies="42 50 51 52 54 60 62 63 64 65 66 67 68 69 70 71 72 73"/>
      <Unknown index="40" dependencies="42 50 51 52 54 60 62 63 64 65 66 67 68 69 70 71 72 73"/>
      <Unknown index="41" dependencies="42 50 51 52 54 60 62 63 64 65 66 67 68 69 70 71 72 73"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
