<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="quadplant" instantiationToken="{50727639-65a3-5d8c-a3c8-d1a938d9f8b1}" description="Quadcopter plant: the paper&apos;s model (Nguyen &amp; Hong 2019, eq. 1) or a rigid-body model, rotor limits, injectable faults, sensor noise, ground contact" author="quadftc developers" version="0.1.0" generationTool="quadftc fmi3-cs" variableNamingConvention="flat">
  <ModelExchange modelIdentifier="quadplant" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="true" providesAdjointDerivatives="true" providesPerElementDependencies="false" needsCompletedIntegratorStep="true" providesEvaluateDiscreteStates="false"/>
  <CoSimulation modelIdentifier="quadplant" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="true" providesAdjointDerivatives="true" providesPerElementDependencies="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false" providesEvaluateDiscreteStates="false"/>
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
    <Float64 name="F_offset_1" valueReference="8" description="Additive thrust loss of rotor 1 (Section 4.1 test)" causality="input" variability="continuous" unit="N" min="0" start="0"/>
    <Float64 name="F_offset_2" valueReference="9" description="Additive thrust loss of rotor 2 (Section 4.1 test)" causality="input" variability="continuous" unit="N" min="0" start="0"/>
    <Float64 name="F_offset_3" valueReference="10" description="Additive thrust loss of rotor 3" causality="input" variability="continuous" unit="N" min="0" start="0"/>
    <Float64 name="F_offset_4" valueReference="11" description="Additive thrust loss of rotor 4" causality="input" variability="continuous" unit="N" min="0" start="0"/>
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
    <Float64 name="state_x" valueReference="80" description="Model Exchange state: position x (world)" causality="local" variability="continuous" unit="m"/>
    <Float64 name="state_y" valueReference="81" description="Model Exchange state: position y" causality="local" variability="continuous" unit="m"/>
    <Float64 name="state_z" valueReference="82" description="Model Exchange state: altitude z" causality="local" variability="continuous" unit="m"/>
    <Float64 name="state_vx" valueReference="83" description="Model Exchange state: velocity x (world)" causality="local" variability="continuous" unit="m/s"/>
    <Float64 name="state_vy" valueReference="84" description="Model Exchange state: velocity y" causality="local" variability="continuous" unit="m/s"/>
    <Float64 name="state_vz" valueReference="85" description="Model Exchange state: velocity z" causality="local" variability="continuous" unit="m/s"/>
    <Float64 name="state_qw" valueReference="86" description="Model Exchange state: attitude quaternion w (body to world; renormalised at events)" causality="local" variability="continuous" unit="1"/>
    <Float64 name="state_qx" valueReference="87" description="Model Exchange state: attitude quaternion x" causality="local" variability="continuous" unit="1"/>
    <Float64 name="state_qy" valueReference="88" description="Model Exchange state: attitude quaternion y" causality="local" variability="continuous" unit="1"/>
    <Float64 name="state_qz" valueReference="89" description="Model Exchange state: attitude quaternion z" causality="local" variability="continuous" unit="1"/>
    <Float64 name="state_p" valueReference="90" description="Model Exchange state: body rate p" causality="local" variability="continuous" unit="rad/s" displayUnit="deg/s"/>
    <Float64 name="state_q" valueReference="91" description="Model Exchange state: body rate q" causality="local" variability="continuous" unit="rad/s" displayUnit="deg/s"/>
    <Float64 name="state_r" valueReference="92" description="Model Exchange state: body rate r" causality="local" variability="continuous" unit="rad/s" displayUnit="deg/s"/>
    <Float64 name="state_F_lag_1" valueReference="93" description="Model Exchange state: lagged thrust command of rotor 1 (motor lag)" causality="local" variability="continuous" unit="N"/>
    <Float64 name="state_F_lag_2" valueReference="94" description="Model Exchange state: lagged thrust command of rotor 2" causality="local" variability="continuous" unit="N"/>
    <Float64 name="state_F_lag_3" valueReference="95" description="Model Exchange state: lagged thrust command of rotor 3" causality="local" variability="continuous" unit="N"/>
    <Float64 name="state_F_lag_4" valueReference="96" description="Model Exchange state: lagged thrust command of rotor 4" causality="local" variability="continuous" unit="N"/>
    <Float64 name="state_gust_s" valueReference="97" description="Model Exchange state: distance the gust has travelled past the vehicle" causality="local" variability="continuous" unit="m"/>
    <Float64 name="der(state_x)" valueReference="98" description="Derivative of state_x (Model Exchange; in Co-Simulation at the last communication point)" causality="local" variability="continuous" unit="m/s" derivative="80"/>
    <Float64 name="der(state_y)" valueReference="99" description="Derivative of state_y (Model Exchange; in Co-Simulation at the last communication point)" causality="local" variability="continuous" unit="m/s" derivative="81"/>
    <Float64 name="der(state_z)" valueReference="100" description="Derivative of state_z (Model Exchange; in Co-Simulation at the last communication point)" causality="local" variability="continuous" unit="m/s" derivative="82"/>
    <Float64 name="der(state_vx)" valueReference="101" description="Derivative of state_vx (Model Exchange; in Co-Simulation at the last communication point)" causality="local" variability="continuous" unit="m/s2" derivative="83"/>
    <Float64 name="der(state_vy)" valueReference="102" description="Derivative of state_vy (Model Exchange; in Co-Simulation at the last communication point)" causality="local" variability="continuous" unit="m/s2" derivative="84"/>
    <Float64 name="der(state_vz)" valueReference="103" description="Derivative of state_vz (Model Exchange; in Co-Simulation at the last communication point)" causality="local" variability="continuous" unit="m/s2" derivative="85"/>
    <Float64 name="der(state_qw)" valueReference="104" description="Derivative of state_qw (Model Exchange; in Co-Simulation at the last communication point)" causality="local" variability="continuous" unit="1/s" derivative="86"/>
    <Float64 name="der(state_qx)" valueReference="105" description="Derivative of state_qx (Model Exchange; in Co-Simulation at the last communication point)" causality="local" variability="continuous" unit="1/s" derivative="87"/>
    <Float64 name="der(state_qy)" valueReference="106" description="Derivative of state_qy (Model Exchange; in Co-Simulation at the last communication point)" causality="local" variability="continuous" unit="1/s" derivative="88"/>
    <Float64 name="der(state_qz)" valueReference="107" description="Derivative of state_qz (Model Exchange; in Co-Simulation at the last communication point)" causality="local" variability="continuous" unit="1/s" derivative="89"/>
    <Float64 name="der(state_p)" valueReference="108" description="Derivative of state_p (Model Exchange; in Co-Simulation at the last communication point)" causality="local" variability="continuous" unit="rad/s2" derivative="90"/>
    <Float64 name="der(state_q)" valueReference="109" description="Derivative of state_q (Model Exchange; in Co-Simulation at the last communication point)" causality="local" variability="continuous" unit="rad/s2" derivative="91"/>
    <Float64 name="der(state_r)" valueReference="110" description="Derivative of state_r (Model Exchange; in Co-Simulation at the last communication point)" causality="local" variability="continuous" unit="rad/s2" derivative="92"/>
    <Float64 name="der(state_F_lag_1)" valueReference="111" description="Derivative of state_F_lag_1 (Model Exchange; in Co-Simulation at the last communication point)" causality="local" variability="continuous" unit="N/s" derivative="93"/>
    <Float64 name="der(state_F_lag_2)" valueReference="112" description="Derivative of state_F_lag_2 (Model Exchange; in Co-Simulation at the last communication point)" causality="local" variability="continuous" unit="N/s" derivative="94"/>
    <Float64 name="der(state_F_lag_3)" valueReference="113" description="Derivative of state_F_lag_3 (Model Exchange; in Co-Simulation at the last communication point)" causality="local" variability="continuous" unit="N/s" derivative="95"/>
    <Float64 name="der(state_F_lag_4)" valueReference="114" description="Derivative of state_F_lag_4 (Model Exchange; in Co-Simulation at the last communication point)" causality="local" variability="continuous" unit="N/s" derivative="96"/>
    <Float64 name="der(state_gust_s)" valueReference="115" description="Derivative of state_gust_s (Model Exchange; in Co-Simulation at the last communication point)" causality="local" variability="continuous" unit="m/s" derivative="97"/>
    <Float64 name="event_touchdown" valueReference="116" description="Event indicator: the altitude, a touchdown where it falls through 0 (1 when not in use)" causality="local" variability="continuous" unit="m"/>
    <Float64 name="event_liftoff" valueReference="117" description="Event indicator: on the ground, lift minus weight (lift-off where it rises through 0; 1 in the air)" causality="local" variability="continuous" unit="N"/>
    <Float64 name="noise_period" valueReference="118" description="Model Exchange: period of the sensor-noise samples (time events)" causality="parameter" variability="fixed" unit="s" min="1e-6" start="0.001"/>
    <Float64 name="m" valueReference="119" description="Mass" causality="parameter" variability="fixed" unit="kg" min="1e-6" start="0.65"/>
    <Float64 name="L" valueReference="120" description="Arm length" causality="parameter" variability="fixed" unit="m" min="1e-6" start="0.23"/>
    <Float64 name="Ix" valueReference="121" description="Moment of inertia about body x" causality="parameter" variability="fixed" unit="kg.m2" min="1e-9" start="0.0075"/>
    <Float64 name="Iy" valueReference="122" description="Moment of inertia about body y" causality="parameter" variability="fixed" unit="kg.m2" min="1e-9" start="0.0075"/>
    <Float64 name="Iz" valueReference="123" description="Moment of inertia about body z" causality="parameter" variability="fixed" unit="kg.m2" min="1e-9" start="0.013"/>
    <Float64 name="b" valueReference="124" description="Thrust coefficient (F = b w^2)" causality="parameter" variability="fixed" unit="N.s2" min="1e-12" start="3.13e-5"/>
    <Float64 name="d" valueReference="125" description="Drag torque coefficient (tau = d w^2)" causality="parameter" variability="fixed" unit="N.m.s2" min="0" start="7.5e-7"/>
    <Float64 name="J_m" valueReference="126" description="Rotor inertia (gyroscopic term)" causality="parameter" variability="fixed" unit="kg.m2" min="0" start="6e-5"/>
    <Float64 name="K1" valueReference="127" description="Rotational drag about x (assumed: not in the paper)" causality="parameter" variability="fixed" unit="N.m.s" min="0" start="0.012"/>
    <Float64 name="K2" valueReference="128" description="Rotational drag about y (assumed)" causality="parameter" variability="fixed" unit="N.m.s" min="0" start="0.012"/>
    <Float64 name="K3" valueReference="129" description="Rotational drag about z (assumed)" causality="parameter" variability="fixed" unit="N.m.s" min="0" start="0.012"/>
    <Float64 name="K4" valueReference="130" description="Translational drag along x (assumed)" causality="parameter" variability="fixed" unit="N.s/m" min="0" start="0.01"/>
    <Float64 name="K5" valueReference="131" description="Translational drag along y (assumed)" causality="parameter" variability="fixed" unit="N.s/m" min="0" start="0.01"/>
    <Float64 name="K6" valueReference="132" description="Translational drag along z (assumed)" causality="parameter" variability="fixed" unit="N.s/m" min="0" start="0.01"/>
    <Float64 name="g" valueReference="133" description="Gravity" causality="parameter" variability="fixed" unit="m/s2" min="0" start="9.81"/>
    <Float64 name="time" valueReference="134" description="Simulation time (the independent variable)" causality="independent" variability="continuous" unit="s"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="15" dependencies="80"/>
    <Output valueReference="16" dependencies="81"/>
    <Output valueReference="17" dependencies="82"/>
    <Output valueReference="18" dependencies="83"/>
    <Output valueReference="19" dependencies="84"/>
    <Output valueReference="20" dependencies="85"/>
    <Output valueReference="21" dependencies="86 87 88 89"/>
    <Output valueReference="22" dependencies="86 87 88 89"/>
    <Output valueReference="23" dependencies="86 87 88 89"/>
    <Output valueReference="24" dependencies="86 87 88 89 90 91 92"/>
    <Output valueReference="25" dependencies="86 87 88 89 91 92"/>
    <Output valueReference="26" dependencies="86 87 88 89 91 92"/>
    <Output valueReference="27" dependencies="90"/>
    <Output valueReference="28" dependencies="91"/>
    <Output valueReference="29" dependencies="92"/>
    <Output valueReference="30" dependencies="0 4 8 93"/>
    <Output valueReference="31" dependencies="1 5 9 94"/>
    <Output valueReference="32" dependencies="2 6 10 95"/>
    <Output valueReference="33" dependencies="3 7 11 96"/>
    <Output valueReference="34" dependencies="80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97"/>
    <Output valueReference="35" dependencies=""/>
    <Output valueReference="36" dependencies="80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97"/>
    <Output valueReference="37" dependencies="12 82 97"/>
    <Output valueReference="38" dependencies="13 82 97"/>
    <Output valueReference="39" dependencies="14 97"/>
    <Output valueReference="40" dependencies="12 13 14 82 83 84 85 97"/>
    <ContinuousStateDerivative valueReference="98" dependencies="83"/>
    <ContinuousStateDerivative valueReference="99" dependencies="84"/>
    <ContinuousStateDerivative valueReference="100" dependencies="85"/>
    <ContinuousStateDerivative valueReference="101" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 82 83 84 85 86 87 88 89 93 94 95 96 97"/>
    <ContinuousStateDerivative valueReference="102" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 82 83 84 85 86 87 88 89 93 94 95 96 97"/>
    <ContinuousStateDerivative valueReference="103" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 82 83 84 85 86 87 88 89 93 94 95 96 97"/>
    <ContinuousStateDerivative valueReference="104" dependencies="86 87 88 89 90 91 92"/>
    <ContinuousStateDerivative valueReference="105" dependencies="86 87 88 89 90 91 92"/>
    <ContinuousStateDerivative valueReference="106" dependencies="86 87 88 89 90 91 92"/>
    <ContinuousStateDerivative valueReference="107" dependencies="86 87 88 89 90 91 92"/>
    <ContinuousStateDerivative valueReference="108" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 90 91 92 93 94 95 96"/>
    <ContinuousStateDerivative valueReference="109" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 90 91 92 93 94 95 96"/>
    <ContinuousStateDerivative valueReference="110" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 90 91 92 93 94 95 96"/>
    <ContinuousStateDerivative valueReference="111" dependencies="0 93"/>
    <ContinuousStateDerivative valueReference="112" dependencies="1 94"/>
    <ContinuousStateDerivative valueReference="113" dependencies="2 95"/>
    <ContinuousStateDerivative valueReference="114" dependencies="3 96"/>
    <ContinuousStateDerivative valueReference="115" dependencies="82 83 84 85"/>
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
    <InitialUnknown valueReference="30" dependencies="0 4 8 42 43 44 51 53 79 119 133"/>
    <InitialUnknown valueReference="31" dependencies="1 5 9 42 43 44 51 53 79 119 133"/>
    <InitialUnknown valueReference="32" dependencies="2 6 10 42 43 44 51 53 79 119 133"/>
    <InitialUnknown valueReference="33" dependencies="3 7 11 42 43 44 51 53 79 119 133"/>
    <InitialUnknown valueReference="34" dependencies="51 53"/>
    <InitialUnknown valueReference="35" dependencies=""/>
    <InitialUnknown valueReference="36" dependencies=""/>
    <InitialUnknown valueReference="37" dependencies="41 49 50 51 53 59 61 62 63 64 65 66 67 68 69 70 71 72"/>
    <InitialUnknown valueReference="38" dependencies="41 49 50 51 53 59 61 62 63 64 65 66 67 68 69 70 71 72"/>
    <InitialUnknown valueReference="39" dependencies="41 49 50 51 53 59 61 62 63 64 65 66 67 68 69 70 71 72"/>
    <InitialUnknown valueReference="40" dependencies="41 49 50 51 53 59 61 62 63 64 65 66 67 68 69 70 71 72"/>
    <InitialUnknown valueReference="80"/>
    <InitialUnknown valueReference="81"/>
    <InitialUnknown valueReference="82"/>
    <InitialUnknown valueReference="83"/>
    <InitialUnknown valueReference="84"/>
    <InitialUnknown valueReference="85"/>
    <InitialUnknown valueReference="86"/>
    <InitialUnknown valueReference="87"/>
    <InitialUnknown valueReference="88"/>
    <InitialUnknown valueReference="89"/>
    <InitialUnknown valueReference="90"/>
    <InitialUnknown valueReference="91"/>
    <InitialUnknown valueReference="92"/>
    <InitialUnknown valueReference="93"/>
    <InitialUnknown valueReference="94"/>
    <InitialUnknown valueReference="95"/>
    <InitialUnknown valueReference="96"/>
    <InitialUnknown valueReference="97"/>
    <InitialUnknown valueReference="98"/>
    <InitialUnknown valueReference="99"/>
    <InitialUnknown valueReference="100"/>
    <InitialUnknown valueReference="101"/>
    <InitialUnknown valueReference="102"/>
    <InitialUnknown valueReference="103"/>
    <InitialUnknown valueReference="104"/>
    <InitialUnknown valueReference="105"/>
    <InitialUnknown valueReference="106"/>
    <InitialUnknown valueReference="107"/>
    <InitialUnknown valueReference="108"/>
    <InitialUnknown valueReference="109"/>
    <InitialUnknown valueReference="110"/>
    <InitialUnknown valueReference="111"/>
    <InitialUnknown valueReference="112"/>
    <InitialUnknown valueReference="113"/>
    <InitialUnknown valueReference="114"/>
    <InitialUnknown valueReference="115"/>
    <EventIndicator valueReference="116"/>
    <EventIndicator valueReference="117"/>
  </ModelStructure>
</fmiModelDescription>
