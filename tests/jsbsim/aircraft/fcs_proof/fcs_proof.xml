<?xml version="1.0"?>
<!--
  A test aircraft of delay-analysis (not part of JSBSim): a point mass with no aerodynamics
  or engines, whose <system> holds one small channel per flight-control component type, each
  driven by its own input property.  tests/responses/test_jsbsim_proof.py drives them in JSBSim and
  compares with the toolkit's prediction.  No shipped aircraft uses execrate, a second-order
  filter, or a pure-lag actuator or sensor: these channels do.
-->
<fdm_config name="fcs_proof" version="2.0" release="ALPHA">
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

  <system name="proof">
    <property value="0"> test/lag-in </property>
    <property value="0"> test/leadlag-in </property>
    <property value="0"> test/washout-in </property>
    <property value="0"> test/order2-in </property>
    <property value="0"> test/integrator-in </property>
    <property value="0"> test/pid-in </property>
    <property value="0"> test/gain-in </property>
    <property value="0"> test/actuator-in </property>
    <property value="0"> test/sensor-in </property>
    <property value="0"> test/delay-in </property>
    <property value="0"> test/sched-in </property>
    <property value="0.5"> test/schedule </property>
    <property value="0.2"> test/scale-in </property>
    <property value="0"> test/mr-in </property>

    <channel name="Lag">
      <lag_filter name="test/lag-out">
        <input> test/lag-in </input>
        <c1> 5 </c1>
        <clipto> <min> -10 </min> <max> 10 </max> </clipto>
      </lag_filter>
    </channel>

    <channel name="Lead lag">
      <lead_lag_filter name="test/leadlag-out">
        <input> -test/leadlag-in </input>
        <c1> 0.5 </c1> <c2> 2 </c2> <c3> 0.1 </c3> <c4> 1 </c4>
      </lead_lag_filter>
    </channel>

    <channel name="Washout">
      <washout_filter name="test/washout-out">
        <input> test/washout-in </input>
        <c1> 2 </c1>
      </washout_filter>
    </channel>

    <channel name="Second order">
      <second_order_filter name="test/order2-out">
        <input> test/order2-in </input>
        <c1> 0 </c1> <c2> 0 </c2> <c3> 100 </c3>
        <c4> 1 </c4> <c5> 8 </c5> <c6> 100 </c6>
      </second_order_filter>
    </channel>

    <channel name="Integrator">
      <integrator name="test/integrator-out">
        <input> test/integrator-in </input>
        <c1> 2 </c1>
      </integrator>
    </channel>

    <channel name="PIDs">
      <pid name="test/pid-default">
        <input> test/pid-in </input>
        <kp> 0.5 </kp> <ki> 0.3 </ki> <kd> 0.01 </kd>
      </pid>
      <pid name="test/pid-rect">
        <input> test/pid-in </input>
        <kp> 0.5 </kp> <ki type="rect"> 0.3 </ki>
      </pid>
      <pid name="test/pid-trap">
        <input> test/pid-in </input>
        <kp> 0.5 </kp> <ki type="trap"> 0.3 </ki> <kd> 0.02 </kd>
      </pid>
      <pid name="test/pid-ab2">
        <input> test/pid-in </input>
        <ki type="ab2"> 0.3 </ki>
      </pid>
      <pid name="test/pid-ab3">
        <input> test/pid-in </input>
        <kp> 0.5 </kp> <ki type="ab3"> 0.3 </ki> <kd> 0.01 </kd>
      </pid>
      <pid name="test/pid-standard" type="standard">
        <input> test/pid-in </input>
        <kp> 2 </kp> <ki type="trap"> 0.3 </ki> <kd> 0.01 </kd>
      </pid>
    </channel>

    <channel name="Gain and summer">
      <pure_gain name="test/gain-out">
        <input> test/gain-in </input>
        <gain> 2.5 </gain>
      </pure_gain>
      <summer name="test/summer-out">
        <input> test/gain-out </input>
        <input> -test/gain-in </input>
        <bias> 0.3 </bias>
      </summer>
    </channel>

    <channel name="Actuator lag">
      <actuator name="test/actuator-out">
        <input> test/actuator-in </input>
        <lag> 30 </lag>
      </actuator>
    </channel>

    <channel name="Sensor lag">
      <sensor name="test/sensor-out">
        <input> test/sensor-in </input>
        <lag> 20 </lag>
        <gain> 2 </gain>
      </sensor>
      <sensor name="test/delay-out">
        <input> test/delay-in </input>
        <delay type="frames"> 3 </delay>
      </sensor>
    </channel>

    <channel name="Scheduled">
      <scheduled_gain name="test/sched-out">
        <input> test/sched-in </input>
        <table>
          <independentVar> test/schedule </independentVar>
          <tableData>
            0.0  1.0
            1.0  3.0
          </tableData>
        </table>
      </scheduled_gain>
      <aerosurface_scale name="test/scale-out">
        <input> test/scale-in </input>
        <range> <min> -20 </min> <max> 30 </max> </range>
        <gain> 0.01745 </gain>
      </aerosurface_scale>
    </channel>

    <!-- multirate: a fast channel, a slow one (every 4th frame), a fast one after it that
         the first reads back (a previous-frame read) -->
    <channel name="Rate 1 before">
      <summer name="test/mr-pre">
        <input> test/mr-in </input>
        <input> -test/mr-back </input>
      </summer>
    </channel>
    <channel name="Rate 4" execrate="4">
      <lag_filter name="test/mr-slow">
        <input> test/mr-pre </input>
        <c1> 5 </c1>
      </lag_filter>
    </channel>
    <channel name="Rate 1 after">
      <lag_filter name="test/mr-out">
        <input> test/mr-slow </input>
        <c1> 20 </c1>
      </lag_filter>
      <pure_gain name="test/mr-back">
        <input> test/mr-out </input>
        <gain> 0.5 </gain>
      </pure_gain>
    </channel>
  </system>
</fdm_config>
