<?xml version="1.0"?>
<!--
  Inner autopilot loops of the MALE UAV, driven by guidance through SI set-points:
  roll/heading hold, vertical-speed/altitude hold with climb- and descent-rate limits,
  pitch hold, airspeed hold through throttle, yaw damper. Every integrator is clipped
  (anti-windup) and every command is limited. Guidance writes only the ap/* inputs below.
  Units: rad, m, m/s; conversions from JSBSim's ft and kt are done here, at the boundary.
  Every channel runs at half the model rate (execrate 2: 60 Hz at the standard 120 Hz), far
  above the loops' bandwidths (< 2 Hz), for 11 % less cost per step.
  Integrators hold (do not integrate) while their loop is disengaged and are reset with the
  initial conditions; the ap/*-trim-* biases carry the trim so the integrators start at 0.
-->
<system name="MALE autopilot">

  <!-- Inputs (set-points and modes) -->
  <property value="0"> ap/roll-engaged </property>
  <property value="0"> ap/heading-hold </property>
  <property value="0"> ap/roll-setpoint-rad </property>
  <property value="0"> ap/heading-setpoint-rad </property>
  <property value="0.436"> ap/bank-limit-rad </property>
  <property value="0"> ap/pitch-engaged </property>
  <property value="0"> ap/altitude-hold </property>
  <property value="0"> ap/altitude-setpoint-m </property>
  <property value="0"> ap/vs-setpoint-mps </property>
  <property value="2.5"> ap/climb-rate-max-mps </property>
  <property value="2.5"> ap/descent-rate-max-mps </property>
  <property value="0"> ap/airspeed-hold </property>
  <property value="36"> ap/tas-setpoint-mps </property>
  <property value="0.98"> ap/throttle-max </property>
  <property value="0.02"> ap/throttle-min </property>
  <property value="1"> ap/yaw-damper </property>
  <property value="1.0"> ap/equivalence-ratio </property>
  <!-- Trim biases, set from the trim solution so that engaging the loops causes no jump -->
  <property value="0"> ap/pitch-trim-rad </property>
  <property value="0"> ap/elevator-trim-norm </property>
  <property value="0.5"> ap/throttle-trim-norm </property>

  <channel name="AP state in SI" execrate="2">
    <fcs_function name="ap/altitude-m">
      <function> <product> <property> position/h-sl-ft </property> <value> 0.3048 </value> </product> </function>
    </fcs_function>
    <fcs_function name="ap/vs-mps">
      <function> <product> <property> velocities/h-dot-fps </property> <value> 0.3048 </value> </product> </function>
    </fcs_function>
    <fcs_function name="ap/tas-mps">
      <function> <product> <property> velocities/vtrue-kts </property> <value> 0.514444 </value> </product> </function>
    </fcs_function>
  </channel>

  <channel name="Heading and roll" execrate="2">
    <fcs_function name="ap/heading-error-rad">
      <function>
        <atan2>
          <sin> <difference> <property> ap/heading-setpoint-rad </property> <property> attitude/psi-rad </property> </difference> </sin>
          <cos> <difference> <property> ap/heading-setpoint-rad </property> <property> attitude/psi-rad </property> </difference> </cos>
        </atan2>
      </function>
    </fcs_function>
    <switch name="ap/roll-target-rad">
      <default value="ap/roll-setpoint-rad"/>
      <test logic="AND" value="ap/heading-roll-rad"> ap/heading-hold EQ 1 </test>
    </switch>
    <fcs_function name="ap/heading-roll-rad">
      <!-- bank for a heading-error time constant of ~12 s: phi = atan(V psi_err / (g tau)) -->
      <function>
        <atan>
          <quotient>
            <product> <property> ap/tas-mps </property> <property> ap/heading-error-rad </property> </product>
            <value> 117.7 </value>
          </quotient>
        </atan>
      </function>
    </fcs_function>
    <fcs_function name="ap/roll-cmd-rad">
      <function>
        <max>
          <product> <value> -1 </value> <property> ap/bank-limit-rad </property> </product>
          <min> <property> ap/bank-limit-rad </property> <property> ap/roll-target-rad </property> </min>
        </max>
      </function>
    </fcs_function>
    <summer name="ap/roll-error-rad">
      <input> ap/roll-cmd-rad </input>
      <input> -attitude/phi-rad </input>
    </summer>
    <switch name="ap/roll-integrator-enable">
      <default value="0"/>
      <test logic="AND" value="1"> ap/roll-engaged EQ 1 </test>
    </switch>
    <integrator name="ap/roll-integral">
      <input> ap/roll-error-rad </input>
      <c1> 0.1 </c1>
      <trigger> ap/roll-integrator-reset </trigger>
      <clipto> <min> -0.3 </min> <max> 0.3 </max> </clipto>
    </integrator>
    <fcs_function name="ap/roll-integrator-reset">
      <function> <difference> <value> 1 </value> <property> ap/roll-integrator-enable </property> </difference> </function>
    </fcs_function>
    <fcs_function name="ap/aileron-cmd-norm">
      <function>
        <sum>
          <product> <value> 2.5 </value> <property> ap/roll-error-rad </property> </product>
          <product> <value> -1.0 </value> <property> velocities/p-aero-rad_sec </property> </product>
          <property> ap/roll-integral </property>
        </sum>
      </function>
      <clipto> <min> -1 </min> <max> 1 </max> </clipto>
    </fcs_function>
  </channel>

  <channel name="Yaw damper" execrate="2">
    <washout_filter name="ap/yaw-rate-washout">
      <input> velocities/r-aero-rad_sec </input>
      <c1> 0.5 </c1>
    </washout_filter>
    <fcs_function name="ap/rudder-cmd-norm">
      <!-- yaw damper (washed-out yaw rate), sideslip feedback and aileron-rudder interconnect
           against adverse yaw; positive rudder yaws the nose left -->
      <function>
        <product>
          <property> ap/yaw-damper </property>
          <sum>
            <product> <value> 2.0 </value> <property> ap/yaw-rate-washout </property> </product>
            <product> <value> -2.0 </value> <property> aero/beta-rad </property> </product>
            <product> <value> -0.3 </value> <property> fcs/aileron-source-norm </property> </product>
          </sum>
        </product>
      </function>
      <clipto> <min> -0.5 </min> <max> 0.5 </max> </clipto>
    </fcs_function>
  </channel>

  <channel name="Altitude and vertical speed" execrate="2">
    <fcs_function name="ap/vs-from-altitude-mps">
      <!-- 1/tau = 0.1 /s: 10 m of altitude error asks 1 m/s -->
      <function>
        <product> <value> 0.1 </value> <difference> <property> ap/altitude-setpoint-m </property> <property> ap/altitude-m </property> </difference> </product>
      </function>
    </fcs_function>
    <switch name="ap/vs-target-mps">
      <default value="ap/vs-setpoint-mps"/>
      <test logic="AND" value="ap/vs-from-altitude-mps"> ap/altitude-hold EQ 1 </test>
    </switch>
    <!-- Speed protection: each m/s of airspeed deficit takes 1 m/s off the allowed climb rate,
         each m/s of excess takes 1 m/s off the allowed descent rate (energy goes to speed first). -->
    <fcs_function name="ap/climb-rate-allowed-mps">
      <function>
        <max> <value> 0 </value>
          <difference> <property> ap/climb-rate-max-mps </property>
            <max> <value> 0 </value> <difference> <property> ap/tas-error-mps </property> <value> 0.5 </value> </difference> </max>
          </difference>
        </max>
      </function>
    </fcs_function>
    <fcs_function name="ap/descent-rate-allowed-mps">
      <function>
        <max> <value> 0 </value>
          <difference> <property> ap/descent-rate-max-mps </property>
            <max> <value> 0 </value> <difference> <value> -0.5 </value> <property> ap/tas-error-mps </property> </difference> </max>
          </difference>
        </max>
      </function>
    </fcs_function>
    <fcs_function name="ap/vs-cmd-mps">
      <function>
        <max>
          <product> <value> -1 </value> <property> ap/descent-rate-allowed-mps </property> </product>
          <min> <property> ap/climb-rate-allowed-mps </property> <property> ap/vs-target-mps </property> </min>
        </max>
      </function>
    </fcs_function>
    <summer name="ap/vs-error-mps">
      <input> ap/vs-cmd-mps </input>
      <input> -ap/vs-mps </input>
    </summer>
    <fcs_function name="ap/pitch-integrator-reset">
      <function> <difference> <value> 1 </value> <property> ap/pitch-engaged </property> </difference> </function>
    </fcs_function>
    <integrator name="ap/vs-integral">
      <input> ap/vs-error-mps </input>
      <c1> 0.004 </c1>
      <trigger> ap/pitch-integrator-reset </trigger>
      <clipto> <min> -0.2 </min> <max> 0.2 </max> </clipto>
    </integrator>
    <fcs_function name="ap/pitch-cmd-rad">
      <!-- flight-path feed-forward vs/V, plus PI on vertical-speed error -->
      <function>
        <sum>
          <quotient> <property> ap/vs-cmd-mps </property> <max> <property> ap/tas-mps </property> <value> 15 </value> </max> </quotient>
          <product> <value> 0.015 </value> <property> ap/vs-error-mps </property> </product>
          <property> ap/vs-integral </property>
          <property> ap/pitch-trim-rad </property>
        </sum>
      </function>
      <clipto> <min> -0.26 </min> <max> 0.26 </max> </clipto>
    </fcs_function>
    <!-- Angle-of-attack protection: never ask a pitch attitude that would put alpha above
         12 deg (CL_max is at 13.5 deg) -->
    <fcs_function name="ap/pitch-cmd-protected-rad">
      <function>
        <min>
          <property> ap/pitch-cmd-rad </property>
          <sum> <property> attitude/theta-rad </property> <value> 0.2094 </value> <product> <value> -1 </value> <property> aero/alpha-rad </property> </product> </sum>
        </min>
      </function>
    </fcs_function>
    <summer name="ap/pitch-error-rad">
      <input> ap/pitch-cmd-protected-rad </input>
      <input> -attitude/theta-rad </input>
    </summer>
    <integrator name="ap/pitch-integral">
      <input> ap/pitch-error-rad </input>
      <c1> -0.8 </c1>
      <trigger> ap/pitch-integrator-reset </trigger>
      <clipto> <min> -0.6 </min> <max> 0.6 </max> </clipto>
    </integrator>
    <fcs_function name="ap/elevator-cmd-norm">
      <!-- positive elevator is trailing-edge down (nose down) -->
      <function>
        <sum>
          <product> <value> -2.5 </value> <property> ap/pitch-error-rad </property> </product>
          <product> <value> 0.8 </value> <property> velocities/q-aero-rad_sec </property> </product>
          <property> ap/pitch-integral </property>
          <property> ap/elevator-trim-norm </property>
        </sum>
      </function>
      <clipto> <min> -1 </min> <max> 1 </max> </clipto>
    </fcs_function>
  </channel>

  <channel name="Airspeed through throttle" execrate="2">
    <summer name="ap/tas-error-mps">
      <input> ap/tas-setpoint-mps </input>
      <input> -ap/tas-mps </input>
    </summer>
    <!-- Anti-windup by conditional integration: hold the integral while disengaged or while
         the throttle is saturated and the error pushes it further into saturation -->
    <fcs_function name="ap/throttle-integrator-reset">
      <function>
        <or>
          <lt> <property> ap/airspeed-hold </property> <value> 0.5 </value> </lt>
          <and>
            <ge> <property> ap/throttle-unclipped-norm </property> <property> ap/throttle-max </property> </ge>
            <gt> <property> ap/tas-error-mps </property> <value> 0 </value> </gt>
          </and>
          <and>
            <le> <property> ap/throttle-unclipped-norm </property> <property> ap/throttle-min </property> </le>
            <lt> <property> ap/tas-error-mps </property> <value> 0 </value> </lt>
          </and>
        </or>
      </function>
    </fcs_function>
    <integrator name="ap/throttle-integral">
      <input> ap/tas-error-mps </input>
      <c1> 0.02 </c1>
      <trigger> ap/throttle-integrator-reset </trigger>
      <clipto> <min> -1 </min> <max> 1 </max> </clipto>
    </integrator>
    <fcs_function name="ap/throttle-unclipped-norm">
      <function>
        <sum>
          <product> <value> 0.08 </value> <property> ap/tas-error-mps </property> </product>
          <product> <value> 0.04 </value> <property> ap/vs-cmd-mps </property> </product>
          <property> ap/throttle-integral </property>
          <property> ap/throttle-trim-norm </property>
        </sum>
      </function>
    </fcs_function>
    <fcs_function name="ap/throttle-cmd-norm">
      <function> <property> ap/throttle-unclipped-norm </property> </function>
      <clipto> <min> ap/throttle-min </min> <max> ap/throttle-max </max> </clipto>
    </fcs_function>
  </channel>
</system>
