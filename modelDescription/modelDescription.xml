<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="BioFish" guid="{05a47a1f-ba08-e7a4-c5a8-36187aba1f9f}" description="Biomimetic fish-like underwater vehicle: six actuated spine joints and a ten-link passive tail in a 2-D unsteady panel-method flow with a free vortex wake (Galls &amp; Rediniotis, AIAA J. 45(5), 2007)" author="biofish" version="0.1.0" license="MIT OR Apache-2.0" generationTool="biofish-fmu 0.1.0" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="BioFish" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="J">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="W">
      <BaseUnit kg="1" m="2" s="-3"/>
    </Unit>
    <Unit name="kg.m2">
      <BaseUnit kg="1" m="2"/>
    </Unit>
    <Unit name="kg/m3">
      <BaseUnit kg="1" m="-3"/>
    </Unit>
    <Unit name="m2/s">
      <BaseUnit m="2" s="-1"/>
    </Unit>
    <Unit name="N.m/rad">
      <BaseUnit kg="1" m="2" s="-2" rad="-1"/>
    </Unit>
    <Unit name="N.m.s/rad">
      <BaseUnit kg="1" m="2" s="-1" rad="-1"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="DragModel" description="Skin-friction model added to the inviscid loads">
      <Enumeration>
        <Item name="paper" value="1" description="No friction: the seed paper&apos;s inviscid model"/>
        <Item name="ittc57" value="2" description="ITTC-57 friction line times a form factor"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="CouplingScheme" description="Fluid-structure coupling scheme">
      <Enumeration>
        <Item name="added_mass_implicit" value="1" description="Added mass solved with the structure (stable for any mass ratio)"/>
        <Item name="explicit" value="2" description="Explicit staggered scheme: loads lag one step"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="Integrator" description="Time integrator of the structure">
      <Enumeration>
        <Item name="explicit_euler" value="1" description="Explicit Euler"/>
        <Item name="semi_implicit_euler" value="2" description="Semi-implicit (symplectic) Euler"/>
        <Item name="heun" value="3" description="Heun&apos;s second-order method"/>
        <Item name="rk4" value="4" description="Classical fourth-order Runge-Kutta"/>
        <Item name="linearly_implicit_midpoint" value="5" description="Linearly implicit midpoint rule: stiff tail springs implicit"/>
        <Item name="linearly_implicit_euler" value="6" description="Linearly implicit Euler: stiff tail springs implicit, one flow solve a step (first order)"/>
        <Item name="linearly_implicit_midpoint_start" value="7" description="Implicit midpoint on the tail springs, loads at the step&apos;s start: one flow solve a step (first order)"/>
        <Item name="predicted_midpoint" value="8" description="Linearly implicit midpoint with one stage placed by the last step&apos;s acceleration: two flow solves a step (second order)"/>
        <Item name="extrapolated_midpoint" value="9" description="The predicted midpoint with its stage&apos;s fluid loads extrapolated from the last two flow solves: one flow solve a step"/>
      </Enumeration>
    </SimpleType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Calls that change the instance&apos;s state: initialization, steps, resets, FMU states"/>
    <Category name="logStatusWarning" description="Messages of calls returning fmi2Warning"/>
    <Category name="logStatusDiscard" description="Messages of calls returning fmi2Discard (a step that diverged)"/>
    <Category name="logStatusError" description="Messages of calls returning fmi2Error"/>
    <Category name="logStatusFatal" description="Messages of calls returning fmi2Fatal"/>
    <Category name="logAll" description="Every message"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="20" stepSize="0.05"/>
  <ModelVariables>
    <ScalarVariable name="joint_angle[1]" valueReference="0" description="Setpoint of relative joint angle q1 (servo-followed, SpineCommand::JointAngles)" causality="input" variability="continuous">
      <Real unit="rad" min="-1.0471975511965979" max="1.0471975511965979" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="joint_angle[2]" valueReference="1" description="Setpoint of relative joint angle q2" causality="input" variability="continuous">
      <Real unit="rad" min="-1.0471975511965979" max="1.0471975511965979" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="joint_angle[3]" valueReference="2" description="Setpoint of relative joint angle q3" causality="input" variability="continuous">
      <Real unit="rad" min="-1.0471975511965979" max="1.0471975511965979" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="joint_angle[4]" valueReference="3" description="Setpoint of relative joint angle q4" causality="input" variability="continuous">
      <Real unit="rad" min="-1.0471975511965979" max="1.0471975511965979" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="joint_angle[5]" valueReference="4" description="Setpoint of relative joint angle q5" causality="input" variability="continuous">
      <Real unit="rad" min="-1.0471975511965979" max="1.0471975511965979" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="joint_angle[6]" valueReference="5" description="Setpoint of relative joint angle q6" causality="input" variability="continuous">
      <Real unit="rad" min="-1.0471975511965979" max="1.0471975511965979" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="x" valueReference="6" description="Centre of mass, inertial x" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="y" valueReference="7" description="Centre of mass, inertial y" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="theta" valueReference="8" description="Heading: the body axis against the inertial x axis, counter-clockwise positive (the body pitch of the seed)" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="u" valueReference="9" description="Centre-of-mass velocity along the body axis (forward)" causality="output" variability="continuous">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="v" valueReference="10" description="Centre-of-mass velocity across the body axis (to port)" causality="output" variability="continuous">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="omega" valueReference="11" description="Yaw rate d(theta)/dt, counter-clockwise positive" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="speed" valueReference="12" description="Centre-of-mass speed" causality="output" variability="continuous">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="joint_torque[1]" valueReference="13" description="Actuated joint torque Q1" causality="output" variability="continuous">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="joint_torque[2]" valueReference="14" description="Actuated joint torque Q2" causality="output" variability="continuous">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="joint_torque[3]" valueReference="15" description="Actuated joint torque Q3" causality="output" variability="continuous">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="joint_torque[4]" valueReference="16" description="Actuated joint torque Q4" causality="output" variability="continuous">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="joint_torque[5]" valueReference="17" description="Actuated joint torque Q5" causality="output" variability="continuous">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="joint_torque[6]" valueReference="18" description="Actuated joint torque Q6" causality="output" variability="continuous">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="tail_angle[1]" valueReference="19" description="Passive tail joint angle q7" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="tail_angle[2]" valueReference="20" description="Passive tail joint angle q8" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="tail_angle[3]" valueReference="21" description="Passive tail joint angle q9" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="tail_angle[4]" valueReference="22" description="Passive tail joint angle q10" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="tail_angle[5]" valueReference="23" description="Passive tail joint angle q11" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="tail_angle[6]" valueReference="24" description="Passive tail joint angle q12" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="tail_angle[7]" valueReference="25" description="Passive tail joint angle q13" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="tail_angle[8]" valueReference="26" description="Passive tail joint angle q14" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="tail_angle[9]" valueReference="27" description="Passive tail joint angle q15" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="tail_angle[10]" valueReference="28" description="Passive tail joint angle q16" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="force_x" valueReference="29" description="Total fluid force, inertial x" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="force_y" valueReference="30" description="Total fluid force, inertial y" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="moment" valueReference="31" description="Fluid moment about the centre of mass" causality="output" variability="continuous">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="power" valueReference="32" description="Actuator power, sum of Q_i dq_i/dt" causality="output" variability="continuous">
      <Real unit="W"/>
    </ScalarVariable>
    <ScalarVariable name="wake_vortices" valueReference="33" description="Number of free vortices in the wake" causality="output" variability="discrete">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="cross_track_error" valueReference="34" description="Mission: signed distance from the active leg, positive left of the path (0 without a mission)" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="waypoint_index" valueReference="35" description="Mission: index of the waypoint steered to (0-based; 0 without a mission)" causality="output" variability="discrete">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="tail_root_angle" valueReference="36" description="Tail-root deflection theta_6 against the body frame" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="energy" valueReference="37" description="Actuator energy spent so far" causality="output" variability="continuous">
      <Real unit="J"/>
    </ScalarVariable>
    <ScalarVariable name="mass" valueReference="38" description="Vehicle mass" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" start="10"/>
    </ScalarVariable>
    <ScalarVariable name="inertia" valueReference="39" description="Yaw inertia about the centre of mass" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" start="0.5"/>
    </ScalarVariable>
    <ScalarVariable name="com_fraction" valueReference="40" description="Centre of mass behind the leading edge, fraction of chord" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.12"/>
    </ScalarVariable>
    <ScalarVariable name="chord" valueReference="41" description="Body length" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="span" valueReference="42" description="Span turning 2-D loads per unit span into forces" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.1217"/>
    </ScalarVariable>
    <ScalarVariable name="fluid_density" valueReference="43" description="Fluid density" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg/m3" start="1000"/>
    </ScalarVariable>
    <ScalarVariable name="panels" valueReference="44" description="Number of surface panels (at least 16)" causality="parameter" variability="fixed" initial="exact">
      <Integer start="40"/>
    </ScalarVariable>
    <ScalarVariable name="dt" valueReference="45" description="Internal time step" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" start="0.0025"/>
    </ScalarVariable>
    <ScalarVariable name="tail_stiffness" valueReference="46" description="Torsional stiffness of each tail joint" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m/rad" start="80"/>
    </ScalarVariable>
    <ScalarVariable name="tail_damping" valueReference="47" description="Torsional damping of each tail joint" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" start="2.6"/>
    </ScalarVariable>
    <ScalarVariable name="initial_speed" valueReference="48" description="Initial forward speed" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" start="1.14"/>
    </ScalarVariable>
    <ScalarVariable name="initial_heading" valueReference="49" description="Initial heading (body pitch)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="initial_x" valueReference="50" description="Initial leading-edge x" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="initial_y" valueReference="51" description="Initial leading-edge y" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="drag_model" valueReference="52" description="Skin-friction model" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="DragModel" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="drag_form_factor" valueReference="53" description="ITTC-57 form factor (drag_model = ittc57)" causality="parameter" variability="fixed" initial="exact">
      <Real start="1.25"/>
    </ScalarVariable>
    <ScalarVariable name="drag_kinematic_viscosity" valueReference="54" description="Kinematic viscosity (drag_model = ittc57)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m2/s" start="1e-6"/>
    </ScalarVariable>
    <ScalarVariable name="coupling" valueReference="55" description="Fluid-structure coupling scheme" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="CouplingScheme" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="servo_frequency" valueReference="56" description="Natural frequency of the critically damped joint servo" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" start="40"/>
    </ScalarVariable>
    <ScalarVariable name="mission_script" valueReference="57" description="Lua mission script under resources/ (&quot;&quot; for none)" causality="parameter" variability="fixed" initial="exact">
      <String start=""/>
    </ScalarVariable>
    <ScalarVariable name="integrator" valueReference="58" description="Time integrator of the structure; only the linearly implicit ones (the midpoint rule, its predicted and extrapolated (the default) one-stage forms and the one-stage linearly implicit Euler and start-evaluated midpoint) are stable with the stiff default tail" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="Integrator" start="9"/>
    </ScalarVariable>
    <ScalarVariable name="drag_model_code" valueReference="59" description="drag_model as an Integer (for libcosim): 1 = paper, 2 = ittc57" causality="parameter" variability="fixed" initial="exact">
      <Integer start="1"/>
    </ScalarVariable>
    <ScalarVariable name="coupling_code" valueReference="60" description="coupling as an Integer (for libcosim): 1 = added_mass_implicit, 2 = explicit" causality="parameter" variability="fixed" initial="exact">
      <Integer start="1"/>
    </ScalarVariable>
    <ScalarVariable name="integrator_code" valueReference="61" description="integrator as an Integer (for libcosim): 1 = explicit_euler, 2 = semi_implicit_euler, 3 = heun, 4 = rk4, 5 = linearly_implicit_midpoint, 6 = linearly_implicit_euler, 7 = linearly_implicit_midpoint_start, 8 = predicted_midpoint, 9 = extrapolated_midpoint" causality="parameter" variability="fixed" initial="exact">
      <Integer start="9"/>
    </ScalarVariable>
    <ScalarVariable name="current_u" valueReference="62" description="Ambient current, inertial x: uniform; a new value is reached linearly over the next internal step, then held" causality="input" variability="continuous">
      <Real unit="m/s" min="-50" max="50" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="current_v" valueReference="63" description="Ambient current, inertial y (as current_u)" causality="input" variability="continuous">
      <Real unit="m/s" min="-50" max="50" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="snapshot_interval" valueReference="64" description="Interval of the body-and-wake snapshots written to snapshot_file (0: none)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="snapshot_file" valueReference="65" description="Snapshot file (JSON lines, docs/outputs.md), relative to the process&apos;s working directory (&quot;&quot;: none)" causality="parameter" variability="fixed" initial="exact">
      <String start=""/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="7"/>
      <Unknown index="8"/>
      <Unknown index="9"/>
      <Unknown index="10"/>
      <Unknown index="11"/>
      <Unknown index="12"/>
      <Unknown index="13"/>
      <Unknown index="14"/>
      <Unknown index="15"/>
      <Unknown index="16"/>
      <Unknown index="17"/>
      <Unknown index="18"/>
      <Unknown index="19"/>
      <Unknown index="20"/>
      <Unknown index="21"/>
      <Unknown index="22"/>
      <Unknown index="23"/>
      <Unknown index="24"/>
      <Unknown index="25"/>
      <Unknown index="26"/>
      <Unknown index="27"/>
      <Unknown index="28"/>
      <Unknown index="29"/>
      <Unknown index="30"/>
      <Unknown index="31"/>
      <Unknown index="32"/>
      <Unknown index="33"/>
      <Unknown index="34"/>
      <Unknown index="35"/>
      <Unknown index="36"/>
      <Unknown index="37"/>
      <Unknown index="38"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="7"/>
      <Unknown index="8"/>
      <Unknown index="9"/>
      <Unknown index="10"/>
      <Unknown index="11"/>
      <Unknown index="12"/>
      <Unknown index="13"/>
      <Unknown index="14"/>
      <Unknown index="15"/>
      <Unknown index="16"/>
      <Unknown index="17"/>
      <Unknown index="18"/>
      <Unknown index="19"/>
      <Unknown index="20"/>
      <Unknown index="21"/>
      <Unknown index="22"/>
      <Unknown index="23"/>
      <Unknown index="24"/>
      <Unknown index="25"/>
      <Unknown index="26"/>
      <Unknown index="27"/>
      <Unknown index="28"/>
      <Unknown index="29"/>
      <Unknown index="30"/>
      <Unknown index="31"/>
      <Unknown index="32"/>
      <Unknown index="33"/>
      <Unknown index="34"/>
      <Unknown index="35"/>
      <Unknown index="36"/>
      <Unknown index="37"/>
      <Unknown index="38"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
