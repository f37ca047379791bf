<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="quadplant" instantiationToken="{c8bc89bc-e00b-5fd9-863f-924b54e36d13}" description="Quadcopter plant: the paper&apos;s model (Nguyen &amp; Hong 2019, eq. 1) or a rigid-body model, rotor limits, injectable faults, sensor noise, ground contact" author="quadftc developers" version="0.1.0" generationTool="quadftc fmi3-cs" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="quadplant" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false" providesEvaluateDiscreteStates="false"/>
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
    <EnumerationType name="PlantModel" description="The equations of motion">
      <Item name="paper_eq1" value="1" description="The paper&apos;s eq. (1)"/>
      <Item name="rigid_body" value="2" description="Rigid body (the default)"/>
    </EnumerationType>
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
    <Float64 name="F_cmd_1" valueReference="0" description="Thrust command of rotor 1 (+x)" causality="input" variability="continuous" unit="N" start="0"/>
    <Float64 name="F_cmd_2" valueReference="1" description="Thrust command of rotor 2 (-y)" causality="input" variability="continuous" unit="N" start="0"/>
    <Float64 name="F_cmd_3" valueReference="2" description="Thrust command of rotor 3 (-x)" causality="input" variability="continuous" unit="N" start="0"/>
    <Float64 name="F_cmd_4" valueReference="3" description="Thrust command of rotor 4 (+y)" causality="input" variability="continuous" unit="N" start="0"/>
    <Float64 name="loss_1" valueReference="4" description="Loss of effectiveness of rotor 1 (0 healthy, 1 total loss)" causality="input" variability="continuous" unit="1" min="0" max="1" start="0"/>
    <Float64 name="loss_2" valueReference="5" description="Loss of effectiveness of rotor 2 (0 healthy, 1 total loss)" causality="input" variability="continuous" unit="1" min="0" max="1" start="0"/>
    <Float64 name="loss_3" valueReference="6" description="Loss of effectiveness of rotor 3 (0 healthy, 1 total loss)" causality="input" variability="continuous" unit="1" min="0" max="1" start="0"/>
    <Float64 name="loss_4" valueReference="7" description="Loss of effectiveness of rotor 4 (0 healthy, 1 total loss)" causality="input" variability="continuous" unit="1" min="0" max="1" start="0"/>
    <Float64 name="F_offset_1" valueReference="8" description="Additive thrust loss of rotor 1 (Section 4.1 test)" causality="input" variability="continuous" unit="N" start="0"/>
    <Float64 name="F_offset_2" valueReference="9" description="Additive thrust loss of rotor 2 (Section 4.1 test)" causality="input" variability="continuous" unit="N" start="0"/>
    <Float64 name="F_offset_3" valueReference="10" description="Additive thrust loss of rotor 3" causality="input" variability="continuous" unit="N" start="0"/>
    <Float64 name="F_offset_4" valueReference="11" description="Additive thrust loss of rotor 4" causality="input" variability="continuous" unit="N" start="0"/>
    <Float64 name="wind_x" valueReference="12" description="Wind input x (world, z up), added to the plant&apos;s wind from the next step on" causality="input" variability="continuous" unit="m/s" min="-100" max="100" start="0"/>
    <Float64 name="wind_y" valueReference="13" description="Wind input y (world, z up), added to the plant&apos;s wind from the next step on" causality="input" variability="continuous" unit="m/s" min="-100" max="100" start="0"/>
    <Float64 name="wind_z" valueReference="14" description="Wind input z (world, z up), added to the plant&apos;s wind from the next step on" causality="input" variability="continuous" unit="m/s" min="-100" max="100" start="0"/>
    <Float64 name="x" valueReference="15" description="Position x (world, z up)" causality="output" variability="continuous" unit="m"/>
    <Float64 name="y" valueReference="16" description="Position y" causality="output" variability="continuous" unit="m"/>
    <Float64 name="z" valueReference="17" description="Altitude z" causality="output" variability="continuous" unit="m"/>
    <Float64 name="x_dot" valueReference="18" description="Velocity x" causality="output" variability="continuous" unit="m/s"/>
    <Float64 name="y_dot" valueReference="19" description="Velocity y" causality="output" variability="continuous" unit="m/s"/>
    <Float64 name="z_dot" valueReference="20" description="Velocity z" causality="output" variability="continuous" unit="m/s"/>
    <Float64 name="phi" valueReference="21" description="Roll angle (ZYX Euler)" causality="output" variability="continuous" unit="rad" displayUnit="deg"/>
    <Float64 name="theta" valueReference="22" description="Pitch angle (ZYX Euler)" causality="output" variability="continuous" unit="rad" displayUnit="deg"/>
    <Float64 name="psi" valueReference="23" description="Yaw angle (ZYX Euler), continuous: not wrapped to (-pi, pi]" causality="output" variability="continuous" unit="rad" displayUnit="deg"/>
    <Float64 name="phi_dot" valueReference="24" description="Roll angle rate" causality="output" variability="continuous" unit="rad/s" displayUnit="deg/s"/>
    <Float64 name="theta_dot" valueReference="25" description="Pitch angle rate" causality="output" variability="continuous" unit="rad/s" displayUnit="deg/s"/>
    <Float64 name="psi_dot" valueReference="26" description="Yaw angle rate" causality="output" variability="continuous" unit="rad/s" displayUnit="deg/s"/>
    <Float64 name="p" valueReference="27" description="Body rate about body x" causality="output" variability="continuous" unit="rad/s" displayUnit="deg/s"/>
    <Float64 name="q" valueReference="28" description="Body rate about body y" causality="output" variability="continuous" unit="rad/s" displayUnit="deg/s"/>
    <Float64 name="r" valueReference="29" description="Body rate about body z" causality="output" variability="continuous" unit="rad/s" displayUnit="deg/s"/>
    <Float64 name="F_1" valueReference="30" description="Thrust produced by rotor 1" causality="output" variability="continuous" unit="N"/>
    <Float64 name="F_2" valueReference="31" description="Thrust produced by rotor 2" causality="output" variability="continuous" unit="N"/>
    <Float64 name="F_3" valueReference="32" description="Thrust produced by rotor 3" causality="output" variability="continuous" unit="N"/>
    <Float64 name="F_4" valueReference="33" description="Thrust produced by rotor 4" causality="output" variability="continuous" unit="N"/>
    <Boolean name="on_ground" valueReference="34" description="The vehicle rests on the ground (z = 0)" causality="output" variability="discrete"/>
    <Float64 name="impact_speed" valueReference="35" description="Vertical speed at the last touchdown" causality="output" variability="continuous" unit="m/s"/>
    <Boolean name="crashed" valueReference="36" description="A crash: a touchdown faster than crash_speed or tilted more than 60 degrees (latched)" causality="output" variability="discrete"/>
    <Float64 name="wind_at_x" valueReference="37" description="Wind at the vehicle, x (world; the wind input of the last step included)" causality="output" variability="continuous" unit="m/s"/>
    <Float64 name="wind_at_y" valueReference="38" description="Wind at the vehicle, y (world; the wind input of the last step included)" causality="output" variability="continuous" unit="m/s"/>
    <Float64 name="wind_at_z" valueReference="39" description="Wind at the vehicle, z (world; the wind input of the last step included)" causality="output" variability="continuous" unit="m/s"/>
    <Float64 name="airspeed" valueReference="40" description="Airspeed |v - wind| (no noise)" causality="output" variability="continuous" unit="m/s"/>
    <Enumeration name="model" valueReference="41" description="Equations of motion: the paper&apos;s eq. (1) or rigid body (default)" causality="parameter" variability="fixed" declaredType="PlantModel" start="2"/>
    <Float64 name="F_max" valueReference="42" description="Thrust ceiling per rotor (with thrust_limits)" causality="parameter" variability="fixed" unit="N" min="0" start="3.985"/>
    <Boolean name="thrust_limits" valueReference="43" description="true: 0 &lt;= F_i &lt;= F_max (physical); false: unbounded, the paper&apos;s idealisation" causality="parameter" variability="fixed" start="true"/>
    <Float64 name="motor_tau" valueReference="44" description="Time constant of a first-order motor lag (0: none)" causality="parameter" variability="fixed" unit="s" min="0" start="0"/>
    <Boolean name="rotor_reaction" valueReference="45" description="The rotors&apos; reaction torque -J_m dOmega/dt acts on the body about z (false: the paper&apos;s eq. 1)" causality="parameter" variability="fixed" start="true"/>
    <Int32 name="fault_rotor" valueReference="46" description="Scheduled fault: rotor 1..4 (0: none)" causality="parameter" variability="fixed" min="0" max="4" start="0"/>
    <Float64 name="fault_time" valueReference="47" description="Scheduled fault: from the first sub-step starting at or after this time" causality="parameter" variability="fixed" unit="s" start="0"/>
    <Float64 name="fault_loss" valueReference="48" description="Scheduled fault: loss of effectiveness (1 = total loss)" causality="parameter" variability="fixed" unit="1" min="0" max="1" start="1"/>
    <Float64 name="x0" valueReference="49" description="Initial x" causality="parameter" variability="fixed" unit="m" start="0"/>
    <Float64 name="y0" valueReference="50" description="Initial y" causality="parameter" variability="fixed" unit="m" start="0"/>
    <Float64 name="z0" valueReference="51" description="Initial altitude (0: on the ground)" causality="parameter" variability="fixed" unit="m" start="0"/>
    <Float64 name="psi0" valueReference="52" description="Initial yaw" causality="parameter" variability="fixed" unit="rad" displayUnit="deg" start="0"/>
    <Boolean name="ground" valueReference="53" description="Ground contact at z = 0" causality="parameter" variability="fixed" start="true"/>
    <Float64 name="crash_speed" valueReference="54" description="A touchdown faster than this is a crash" causality="parameter" variability="fixed" unit="m/s" min="0" start="1"/>
    <Float64 name="noise_angle" valueReference="55" description="Sensor noise standard deviation on phi, theta, psi" causality="parameter" variability="fixed" unit="rad" displayUnit="deg" min="0" start="0"/>
    <Float64 name="noise_rate" valueReference="56" description="Sensor noise standard deviation on the Euler-angle rates and p, q, r" causality="parameter" variability="fixed" unit="rad/s" displayUnit="deg/s" min="0" start="0"/>
    <Float64 name="noise_pos" valueReference="57" description="Sensor noise standard deviation on x, y, z" causality="parameter" variability="fixed" unit="m" min="0" start="0"/>
    <Float64 name="noise_vel" valueReference="58" description="Sensor noise standard deviation on the velocities" causality="parameter" variability="fixed" unit="m/s" min="0" start="0"/>
    <Int32 name="seed" valueReference="59" description="Seed of the sensor noise (same seed, same noise)" causality="parameter" variability="fixed" min="0" start="1"/>
    <Int32 name="max_substeps" valueReference="60" description="Most RK4 sub-steps one fmi2DoStep may take; a longer step is refused" causality="parameter" variability="fixed" min="1" start="3600000"/>
    <Float64 name="wind_speed" valueReference="61" description="Mean wind speed (at 20 ft with wind_shear)" causality="parameter" variability="fixed" unit="m/s" min="0" start="0"/>
    <Float64 name="wind_from" valueReference="62" description="Azimuth the mean wind blows from, about +z from +x" causality="parameter" variability="fixed" unit="rad" displayUnit="deg" start="0"/>
    <Boolean name="wind_shear" valueReference="63" description="The mean wind follows the MIL-F-8785C log profile with altitude" causality="parameter" variability="fixed" start="false"/>
    <Float64 name="wind_z0" valueReference="64" description="Surface roughness z0 of the shear profile (0.15 ft)" causality="parameter" variability="fixed" unit="m" min="0" max="0.9" start="0.045720000000000004"/>
    <Float64 name="turbulence_w20" valueReference="65" description="Dryden turbulence: wind at 20 ft W20 (0 off; light 7.72, moderate 15.43)" causality="parameter" variability="fixed" unit="m/s" min="0" start="0"/>
    <Float64 name="advection_min_speed" valueReference="66" description="Least speed at which the vehicle crosses the turbulence and gust" causality="parameter" variability="fixed" unit="m/s" min="0" start="1"/>
    <Float64 name="gust_amplitude" valueReference="67" description="1-cosine gust: peak speed (0: no gust)" causality="parameter" variability="fixed" unit="m/s" start="0"/>
    <Float64 name="gust_length" valueReference="68" description="1-cosine gust: build-up distance d_m" causality="parameter" variability="fixed" unit="m" min="0" start="5"/>
    <Float64 name="gust_hold" valueReference="69" description="1-cosine gust: distance the peak holds (negative: for ever)" causality="parameter" variability="fixed" unit="m" start="0"/>
    <Float64 name="gust_from" valueReference="70" description="1-cosine gust: azimuth it blows from" causality="parameter" variability="fixed" unit="rad" displayUnit="deg" start="0"/>
    <Float64 name="gust_elevation" valueReference="71" description="1-cosine gust: angle above the horizontal (pi/2: updraft)" causality="parameter" variability="fixed" unit="rad" displayUnit="deg" start="0"/>
    <Float64 name="gust_start" valueReference="72" description="1-cosine gust: start time (a time of the simulation, like fault_time)" causality="parameter" variability="fixed" unit="s" start="0"/>
    <Float64 name="rotor_drag_x" valueReference="73" description="Rotor drag dx along body x (linear in the airspeed)" causality="parameter" variability="fixed" unit="N.s/m" min="0" start="0"/>
    <Float64 name="rotor_drag_y" valueReference="74" description="Rotor drag dy along body y" causality="parameter" variability="fixed" unit="N.s/m" min="0" start="0"/>
    <Float64 name="rotor_drag_z" valueReference="75" description="Rotor drag dz along body z" causality="parameter" variability="fixed" unit="N.s/m" min="0" start="0"/>
    <Float64 name="parasitic_drag_x" valueReference="76" description="Parasitic drag cx along body x (quadratic in the airspeed)" causality="parameter" variability="fixed" unit="N.s2/m2" min="0" start="0"/>
    <Float64 name="parasitic_drag_y" valueReference="77" description="Parasitic drag cy along body y" causality="parameter" variability="fixed" unit="N.s2/m2" min="0" start="0"/>
    <Float64 name="parasitic_drag_z" valueReference="78" description="Parasitic drag cz along body z" causality="parameter" variability="fixed" unit="N.s2/m2" min="0" start="0"/>
    <Float64 name="motor_tau_down" valueReference="79" description="Motor time constant while braking (negative: motor_tau)" causality="parameter" variability="fixed" unit="s" start="-1"/>
    <Float64 name="m" valueReference="80" description="Mass" causality="parameter" variability="fixed" unit="kg" min="1e-6" start="0.65"/>
    <Float64 name="L" valueReference="81" description="Arm length" causality="parameter" variability="fixed" unit="m" min="1e-6" start="0.23"/>
    <Float64 name="Ix" valueReference="82" description="Moment of inertia about body x" causality="parameter" variability="fixed" unit="kg.m2" min="1e-9" start="0.0075"/>
    <Float64 name="Iy" valueReference="83" description="Moment of inertia about body y" causality="parameter" variability="fixed" unit="kg.m2" min="1e-9" start="0.0075"/>
    <Float64 name="Iz" valueReference="84" description="Moment of inertia about body z" causality="parameter" variability="fixed" unit="kg.m2" min="1e-9" start="0.013"/>
    <Float64 name="b" valueReference="85" description="Thrust coefficient (F = b w^2)" causality="parameter" variability="fixed" unit="N.s2" min="1e-12" start="3.13e-5"/>
    <Float64 name="d" valueReference="86" description="Drag torque coefficient (tau = d w^2)" causality="parameter" variability="fixed" unit="N.m.s2" min="0" start="7.5e-7"/>
    <Float64 name="J_m" valueReference="87" description="Rotor inertia (gyroscopic term)" causality="parameter" variability="fixed" unit="kg.m2" min="0" start="6e-5"/>
    <Float64 name="K1" valueReference="88" description="Rotational drag about x (assumed: not in the paper)" causality="parameter" variability="fixed" unit="N.m.s" min="0" start="0.012"/>
    <Float64 name="K2" valueReference="89" description="Rotational drag about y (assumed)" causality="parameter" variability="fixed" unit="N.m.s" min="0" start="0.012"/>
    <Float64 name="K3" valueReference="90" description="Rotational drag about z (assumed)" causality="parameter" variability="fixed" unit="N.m.s" min="0" start="0.012"/>
    <Float64 name="K4" valueReference="91" description="Translational drag along x (assumed)" causality="parameter" variability="fixed" unit="N.s/m" min="0" start="0.01"/>
    <Float64 name="K5" valueReference="92" description="Translational drag along y (assumed)" causality="parameter" variability="fixed" unit="N.s/m" min="0" start="0.01"/>
    <Float64 name="K6" valueReference="93" description="Translational drag along z (assumed)" causality="parameter" variability="fixed" unit="N.s/m" min="0" start="0.01"/>
    <Float64 name="g" valueReference="94" description="Gravity" causality="parameter" variability="fixed" unit="m/s2" min="0" start="9.81"/>
    <Float64 name="time" valueReference="95" description="Simulation time (the independent variable)" causality="independent" variability="continuous" unit="s"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="15" dependencies=""/>
    <Output valueReference="16" dependencies=""/>
    <Output valueReference="17" dependencies=""/>
    <Output valueReference="18" dependencies=""/>
    <Output valueReference="19" dependencies=""/>
    <Output valueReference="20" dependencies=""/>
    <Output valueReference="21" dependencies=""/>
    <Output valueReference="22" dependencies=""/>
    <Output valueReference="23" dependencies=""/>
    <Output valueReference="24" dependencies=""/>
    <Output valueReference="25" dependencies=""/>
    <Output valueReference="26" dependencies=""/>
    <Output valueReference="27" dependencies=""/>
    <Output valueReference="28" dependencies=""/>
    <Output valueReference="29" dependencies=""/>
    <Output valueReference="30" dependencies=""/>
    <Output valueReference="31" dependencies=""/>
    <Output valueReference="32" dependencies=""/>
    <Output valueReference="33" dependencies=""/>
    <Output valueReference="34" dependencies=""/>
    <Output valueReference="35" dependencies=""/>
    <Output valueReference="36" dependencies=""/>
    <Output valueReference="37" dependencies=""/>
    <Output valueReference="38" dependencies=""/>
    <Output valueReference="39" dependencies=""/>
    <Output valueReference="40" dependencies=""/>
    <InitialUnknown valueReference="15" dependencies="49 57 59"/>
    <InitialUnknown valueReference="16" dependencies="50 57 59"/>
    <InitialUnknown valueReference="17" dependencies="51 53 57 59"/>
    <InitialUnknown valueReference="18" dependencies="57 58 59"/>
    <InitialUnknown valueReference="19" dependencies="57 58 59"/>
    <InitialUnknown valueReference="20" dependencies="57 58 59"/>
    <InitialUnknown valueReference="21" dependencies="55 57 58 59"/>
    <InitialUnknown valueReference="22" dependencies="55 57 58 59"/>
    <InitialUnknown valueReference="23" dependencies="52 55 57 58 59"/>
    <InitialUnknown valueReference="24" dependencies="55 56 57 58 59"/>
    <InitialUnknown valueReference="25" dependencies="55 56 57 58 59"/>
    <InitialUnknown valueReference="26" dependencies="55 56 57 58 59"/>
    <InitialUnknown valueReference="27" dependencies="55 56 57 58 59"/>
    <InitialUnknown valueReference="28" dependencies="55 56 57 58 59"/>
    <InitialUnknown valueReference="29" dependencies="55 56 57 58 59"/>
    <InitialUnknown valueReference="30" dependencies=""/>
    <InitialUnknown valueReference="31" dependencies=""/>
    <InitialUnknown valueReference="32" dependencies=""/>
    <InitialUnknown valueReference="33" dependencies=""/>
    <InitialUnknown valueReference="34" dependencies="51 53"/>
    <InitialUnknown valueReference="35" dependencies=""/>
    <InitialUnknown valueReference="36" dependencies=""/>
    <InitialUnknown valueReference="37" dependencies="41 49 50 51 53 59 61 62 63 64 65 66 67 68 69 70 71 72"/>
    <InitialUnknown valueReference="38" dependencies="41 49 50 51 53 59 61 62 63 64 65 66 67 68 69 70 71 72"/>
    <InitialUnknown valueReference="39" dependencies="41 49 50 51 53 59 61 62 63 64 65 66 67 68 69 70 71 72"/>
    <InitialUnknown valueReference="40" dependencies="41 49 50 51 53 59 61 62 63 64 65 66 67 68 69 70 71 72"/>
  </ModelStructure>
</fmiModelDescription>
