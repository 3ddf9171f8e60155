<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="CurrentModel"
  guid="{5f1c8e2a-7b3d-4c9e-a1f0-c0ffee000013}"
  description="Ocean current (uniform + tidal sine + a cross-current zone in y) and a battery integrating power; plain C against fmi2Functions.h"
  generationTool="biofish examples/cosim/current_model" variableNamingConvention="structured"
  numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="CurrentModel" canHandleVariableCommunicationStepSize="true"
    canGetAndSetFMUstate="true" canSerializeFMUstate="true" canNotUseMemoryManagementFunctions="true"
    providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="m"><BaseUnit m="1"/></Unit>
    <Unit name="s"><BaseUnit s="1"/></Unit>
    <Unit name="m/s"><BaseUnit m="1" s="-1"/></Unit>
    <Unit name="J"><BaseUnit kg="1" m="2" s="-2"/></Unit>
    <Unit name="W"><BaseUnit kg="1" m="2" s="-3"/></Unit>
  </UnitDefinitions>
  <DefaultExperiment startTime="0" stopTime="10" stepSize="0.1"/>
  <ModelVariables>
    <!-- 1 --><ScalarVariable name="current_u" valueReference="0" causality="output" variability="continuous" initial="calculated" description="Current, inertial x: uniform_u + tide_amplitude sin(2 pi t / tide_period)"><Real unit="m/s"/></ScalarVariable>
    <!-- 2 --><ScalarVariable name="current_v" valueReference="1" causality="output" variability="continuous" initial="calculated" description="Current, inertial y: uniform_v, plus zone_v where zone_y_min &lt;= y &lt;= zone_y_max"><Real unit="m/s"/></ScalarVariable>
    <!-- 3 --><ScalarVariable name="energy" valueReference="2" causality="output" variability="continuous" initial="calculated" description="Energy drawn: initial_energy + integral of power"><Real unit="J"/></ScalarVariable>
    <!-- 4 --><ScalarVariable name="state_of_charge" valueReference="3" causality="output" variability="continuous" initial="calculated" description="1 - energy / battery_capacity"><Real/></ScalarVariable>
    <!-- 5 --><ScalarVariable name="y" valueReference="4" causality="input" variability="continuous" description="Vehicle lateral position, inertial y"><Real unit="m" start="0"/></ScalarVariable>
    <!-- 6 --><ScalarVariable name="power" valueReference="5" causality="input" variability="continuous" description="Power drawn from the battery"><Real unit="W" start="0"/></ScalarVariable>
    <!-- 7 --><ScalarVariable name="uniform_u" valueReference="6" causality="parameter" variability="tunable" initial="exact"><Real unit="m/s" start="0"/></ScalarVariable>
    <!-- 8 --><ScalarVariable name="uniform_v" valueReference="7" causality="parameter" variability="tunable" initial="exact"><Real unit="m/s" start="0"/></ScalarVariable>
    <!-- 9 --><ScalarVariable name="tide_amplitude" valueReference="8" causality="parameter" variability="tunable" initial="exact"><Real unit="m/s" start="0"/></ScalarVariable>
    <!-- 10 --><ScalarVariable name="tide_period" valueReference="9" causality="parameter" variability="tunable" initial="exact" description="Period of the tidal sine (0: no tide)"><Real unit="s" start="60"/></ScalarVariable>
    <!-- 11 --><ScalarVariable name="zone_y_min" valueReference="10" causality="parameter" variability="tunable" initial="exact"><Real unit="m" start="0"/></ScalarVariable>
    <!-- 12 --><ScalarVariable name="zone_y_max" valueReference="11" causality="parameter" variability="tunable" initial="exact"><Real unit="m" start="0"/></ScalarVariable>
    <!-- 13 --><ScalarVariable name="zone_v" valueReference="12" causality="parameter" variability="tunable" initial="exact" description="Cross-current inside the zone"><Real unit="m/s" start="0"/></ScalarVariable>
    <!-- 14 --><ScalarVariable name="battery_capacity" valueReference="13" causality="parameter" variability="fixed" initial="exact"><Real unit="J" start="100000"/></ScalarVariable>
    <!-- 15 --><ScalarVariable name="initial_energy" valueReference="14" causality="parameter" variability="fixed" initial="exact"><Real unit="J" start="0"/></ScalarVariable>
    <!-- 16 --><ScalarVariable name="discard_after" valueReference="15" causality="parameter" variability="fixed" initial="exact" description="Test hook: steps ending after this time and longer than discard_max_step return fmi2Discard"><Real unit="s" start="1e300"/></ScalarVariable>
    <!-- 17 --><ScalarVariable name="discard_max_step" valueReference="16" causality="parameter" variability="fixed" initial="exact"><Real unit="s" start="0"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="1" dependencies=""/>
      <Unknown index="2" dependencies="5" dependenciesKind="discrete"/>
      <Unknown index="3" dependencies=""/>
      <Unknown index="4" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="1"/>
      <Unknown index="2"/>
      <Unknown index="3"/>
      <Unknown index="4"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
