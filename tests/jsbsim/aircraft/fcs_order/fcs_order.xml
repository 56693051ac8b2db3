<?xml version="1.0"?>
<!--
  A test aircraft of delay-analysis (not part of JSBSim): its sections are written in the
  reverse of the order JSBSim runs them (FGFDMExec::LoadModel loads every <system>, then
  <autopilot>, then <flight_control>), each reading the one before it in that order, and
  the first reading the last back (one frame late).  tests/program/jsbsim/test_jsbsim_facts.py and
  tests/responses/test_jsbsim_proof.py check the order against JSBSim itself.
-->
<fdm_config name="fcs_order" version="2.0" release="ALPHA">
  <metrics>
    <wingarea unit="FT2"> 1 </wingarea>
    <wingspan unit="FT"> 1 </wingspan>
    <chord unit="FT"> 1 </chord>
    <htailarea unit="FT2"> 0 </htailarea>
    <htailarm unit="FT"> 0 </htailarm>
    <vtailarea unit="FT2"> 0 </vtailarea>
    <vtailarm unit="FT"> 0 </vtailarm>
    <location name="AERORP" unit="IN"> <x> 0 </x> <y> 0 </y> <z> 0 </z> </location>
    <location name="EYEPOINT" unit="IN"> <x> 0 </x> <y> 0 </y> <z> 0 </z> </location>
    <location name="VRP" unit="IN"> <x> 0 </x> <y> 0 </y> <z> 0 </z> </location>
  </metrics>
  <mass_balance>
    <ixx unit="SLUG*FT2"> 10 </ixx>
    <iyy unit="SLUG*FT2"> 10 </iyy>
    <izz unit="SLUG*FT2"> 10 </izz>
    <emptywt unit="LBS"> 100 </emptywt>
    <location name="CG" unit="IN"> <x> 0 </x> <y> 0 </y> <z> 0 </z> </location>
  </mass_balance>
  <ground_reactions/>
  <propulsion/>
  <aerodynamics>
    <axis name="DRAG"/>
    <axis name="SIDE"/>
    <axis name="LIFT"/>
    <axis name="ROLL"/>
    <axis name="PITCH"/>
    <axis name="YAW"/>
  </aerodynamics>

  <flight_control name="last">
    <channel name="Flight control">
      <lag_filter name="test/fcs-out">
        <input> test/ap-out </input>
        <c1> 10 </c1>
      </lag_filter>
    </channel>
  </flight_control>

  <autopilot name="middle">
    <channel name="Autopilot">
      <pure_gain name="test/ap-out">
        <input> test/sys-out </input>
        <gain> 3 </gain>
      </pure_gain>
    </channel>
  </autopilot>

  <system name="first">
    <property value="0"> test/in </property>
    <channel name="System">
      <summer name="test/sys-out">
        <input> test/in </input>
        <input> -test/fcs-back </input>
      </summer>
      <pure_gain name="test/fcs-back">
        <input> test/fcs-out </input>
        <gain> 0.25 </gain>
      </pure_gain>
    </channel>
  </system>
</fdm_config>
