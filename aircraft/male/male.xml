<?xml version="1.0"?>
<!--
  MALE-class UAV (Predator-class, ~1 t, turbocharged piston pusher), written for this project
  from public figures and first-principles estimates; no data copied from other models.

  Public figures (USAF fact sheet "MQ-1B Predator"; General Atomics RQ-1 brochure; Jane's
  Unmanned Aerial Vehicles and Targets): span 16.8 m (55 ft), length 8.22 m (27 ft),
  empty mass 512 kg (1,130 lb), MTOW 1,020 kg (2,250 lb), fuel 100 US gal (~300 kg),
  payload ~204 kg (450 lb), Rotax 914 (115 hp), cruise ~70 kt (84 mph), max ~117 kt
  (135 mph), ceiling 7,620 m (25,000 ft), endurance ~24 h.

  Estimates (not published; how they are derived):
  - Wing area 13.0 m2: aspect ratio b^2/S = 21.7, in the 20-24 band of long-endurance
    sailplane-like wings; mean chord S/b = 0.774 m.
  - CL_max 1.55 (clean, high-lift laminar aerofoil, no flaps): stall at MTOW, sea level
    sqrt(2 m g / (rho S CL_max)) = 28.5 m/s = 55 kt, inside the 50-60 kt class band.
  - Lift slope 5.5 /rad: Helmbold/DATCOM 2 pi A / (2 + sqrt(A^2 + 4)) = 5.75 /rad for
    A = 21.7, less ~5 % for fuselage and tail downwash; CL0 = 0.35 (cambered section).
  - Drag polar CD = 0.048 + 0.021 (CL - 0.2)^2: induced factor 1/(pi e A) with e = 0.70
    (inverted-V tail, fuselage, pusher interference); CD0 includes fixed gear, EO/IR turret
    (~0.4 m ball, CD.A ~ 0.065 m2), SATCOM fairing, antennas and engine cooling drag.
  - Pitch: static margin ~0.18 mac, Cm_alpha = -CL_alpha * 0.18 ~ -1.0 /rad; tail volume
    0.5 gives Cm_q ~ -15 and Cm_de ~ -1.1 /rad (ruddervators mixed as equivalent elevator
    and rudder).
  - Inertias from mass distribution (wing 150 kg spread over the span, fuselage masses near
    the CG): Ixx 3400, Iyy 1500, Izz 4700 kg m2.
-->
<fdm_config name="MALE UAV" version="2.0" release="ALPHA"
  xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
  xsi:noNamespaceSchemaLocation="http://jsbsim.sourceforge.net/JSBSim.xsd">

  <fileheader>
    <author> MALE bench team </author>
    <filecreationdate> 2026-12-14 </filecreationdate>
    <version> 1 </version>
    <description> Predator-class MALE UAV for mission-planning test bench </description>
    <reference refID="USAF-MQ1B" author="US Air Force" title="MQ-1B Predator fact sheet" date="2015"/>
    <reference refID="ROTAX914" author="BRP-Rotax" title="Operator's manual for Rotax 914 series" date="2010"/>
  </fileheader>

  <metrics>
    <wingarea unit="M2"> 13.0 </wingarea>
    <wingspan unit="M"> 16.8 </wingspan>
    <chord unit="M"> 0.774 </chord>
    <htailarea unit="M2"> 2.0 </htailarea>
    <htailarm unit="M"> 3.6 </htailarm>
    <vtailarea unit="M2"> 1.2 </vtailarea>
    <vtailarm unit="M"> 3.6 </vtailarm>
    <location name="AERORP" unit="M"> <x> 3.40 </x> <y> 0.0 </y> <z> 0.10 </z> </location>
    <location name="EYEPOINT" unit="M"> <x> 0.60 </x> <y> 0.0 </y> <z> 0.0 </z> </location>
    <location name="VRP" unit="M"> <x> 3.40 </x> <y> 0.0 </y> <z> 0.0 </z> </location>
  </metrics>

  <mass_balance>
    <ixx unit="KG*M2"> 3400 </ixx>
    <iyy unit="KG*M2"> 1500 </iyy>
    <izz unit="KG*M2"> 4700 </izz>
    <ixz unit="KG*M2"> 0 </ixz>
    <emptywt unit="KG"> 512 </emptywt>
    <location name="CG" unit="M"> <x> 3.55 </x> <y> 0.0 </y> <z> 0.0 </z> </location>
    <pointmass name="payload">
      <weight unit="KG"> 204 </weight>
      <location unit="M"> <x> 3.00 </x> <y> 0.0 </y> <z> -0.15 </z> </location>
    </pointmass>
  </mass_balance>

  <ground_reactions>
    <contact type="BOGEY" name="NOSE">
      <location unit="M"> <x> 1.20 </x> <y> 0.0 </y> <z> -0.90 </z> </location>
      <static_friction> 0.8 </static_friction>
      <dynamic_friction> 0.5 </dynamic_friction>
      <rolling_friction> 0.02 </rolling_friction>
      <spring_coeff unit="N/M"> 20000 </spring_coeff>
      <damping_coeff unit="N/M/SEC"> 2500 </damping_coeff>
      <max_steer unit="DEG"> 10 </max_steer>
      <brake_group> NONE </brake_group>
      <retractable> 0 </retractable>
    </contact>
    <contact type="BOGEY" name="LEFT_MAIN">
      <location unit="M"> <x> 3.80 </x> <y> -1.00 </y> <z> -0.90 </z> </location>
      <static_friction> 0.8 </static_friction>
      <dynamic_friction> 0.5 </dynamic_friction>
      <rolling_friction> 0.02 </rolling_friction>
      <spring_coeff unit="N/M"> 60000 </spring_coeff>
      <damping_coeff unit="N/M/SEC"> 6000 </damping_coeff>
      <max_steer unit="DEG"> 0 </max_steer>
      <brake_group> LEFT </brake_group>
      <retractable> 0 </retractable>
    </contact>
    <contact type="BOGEY" name="RIGHT_MAIN">
      <location unit="M"> <x> 3.80 </x> <y> 1.00 </y> <z> -0.90 </z> </location>
      <static_friction> 0.8 </static_friction>
      <dynamic_friction> 0.5 </dynamic_friction>
      <rolling_friction> 0.02 </rolling_friction>
      <spring_coeff unit="N/M"> 60000 </spring_coeff>
      <damping_coeff unit="N/M/SEC"> 6000 </damping_coeff>
      <max_steer unit="DEG"> 0 </max_steer>
      <brake_group> RIGHT </brake_group>
      <retractable> 0 </retractable>
    </contact>
    <contact type="STRUCTURE" name="LEFT_WINGTIP">
      <location unit="M"> <x> 3.40 </x> <y> -8.40 </y> <z> 0.20 </z> </location>
      <static_friction> 1.0 </static_friction>
      <dynamic_friction> 1.0 </dynamic_friction>
      <spring_coeff unit="N/M"> 40000 </spring_coeff>
      <damping_coeff unit="N/M/SEC"> 8000 </damping_coeff>
    </contact>
    <contact type="STRUCTURE" name="RIGHT_WINGTIP">
      <location unit="M"> <x> 3.40 </x> <y> 8.40 </y> <z> 0.20 </z> </location>
      <static_friction> 1.0 </static_friction>
      <dynamic_friction> 1.0 </dynamic_friction>
      <spring_coeff unit="N/M"> 40000 </spring_coeff>
      <damping_coeff unit="N/M/SEC"> 8000 </damping_coeff>
    </contact>
    <contact type="STRUCTURE" name="TAIL">
      <location unit="M"> <x> 7.60 </x> <y> 0.0 </y> <z> -0.40 </z> </location>
      <static_friction> 1.0 </static_friction>
      <dynamic_friction> 1.0 </dynamic_friction>
      <spring_coeff unit="N/M"> 40000 </spring_coeff>
      <damping_coeff unit="N/M/SEC"> 8000 </damping_coeff>
    </contact>
  </ground_reactions>

  <propulsion>
    <engine file="rotax914">
      <feed> 0 </feed>
      <feed> 1 </feed>
      <thruster file="prop_male_2b">
        <sense> 1 </sense>
        <location unit="M"> <x> 8.10 </x> <y> 0.0 </y> <z> 0.10 </z> </location>
        <orient unit="DEG"> <pitch> 0 </pitch> <roll> 0 </roll> <yaw> 0 </yaw> </orient>
      </thruster>
    </engine>
    <!-- Two fuselage tanks either side of the CG: 2 x 150 kg usable avgas. -->
    <tank type="FUEL" number="0">
      <location unit="M"> <x> 3.20 </x> <y> 0.0 </y> <z> 0.0 </z> </location>
      <capacity unit="KG"> 150 </capacity>
      <contents unit="KG"> 150 </contents>
      <unusable unit="KG"> 0 </unusable>
      <type> AVGAS </type>
    </tank>
    <tank type="FUEL" number="1">
      <location unit="M"> <x> 3.60 </x> <y> 0.0 </y> <z> 0.0 </z> </location>
      <capacity unit="KG"> 150 </capacity>
      <contents unit="KG"> 150 </contents>
      <unusable unit="KG"> 0 </unusable>
      <type> AVGAS </type>
    </tank>
  </propulsion>

  <system file="autopilot"/>

  <flight_control name="MALE FCS">
    <channel name="Pitch">
      <switch name="fcs/elevator-source-norm">
        <default value="fcs/elevator-cmd-norm"/>
        <test logic="AND" value="ap/elevator-cmd-norm"> ap/pitch-engaged EQ 1 </test>
      </switch>
      <actuator name="fcs/elevator-actuator">
        <input> fcs/elevator-source-norm </input>
        <rate_limit> 3.0 </rate_limit>
        <clipto> <min> -1 </min> <max> 1 </max> </clipto>
        <output> fcs/elevator-pos-norm </output>
      </actuator>
      <aerosurface_scale name="fcs/elevator-scale">
        <input> fcs/elevator-pos-norm </input>
        <range> <min> -0.349 </min> <max> 0.349 </max> </range>
        <output> fcs/elevator-pos-rad </output>
      </aerosurface_scale>
    </channel>
    <channel name="Roll">
      <switch name="fcs/aileron-source-norm">
        <default value="fcs/aileron-cmd-norm"/>
        <test logic="AND" value="ap/aileron-cmd-norm"> ap/roll-engaged EQ 1 </test>
      </switch>
      <actuator name="fcs/aileron-actuator">
        <input> fcs/aileron-source-norm </input>
        <rate_limit> 3.0 </rate_limit>
        <clipto> <min> -1 </min> <max> 1 </max> </clipto>
        <output> fcs/right-aileron-pos-norm </output>
      </actuator>
      <aerosurface_scale name="fcs/aileron-scale">
        <input> fcs/right-aileron-pos-norm </input>
        <range> <min> -0.314 </min> <max> 0.314 </max> </range>
        <output> fcs/left-aileron-pos-rad </output>
      </aerosurface_scale>
    </channel>
    <channel name="Yaw">
      <summer name="fcs/rudder-source-norm">
        <input> fcs/rudder-cmd-norm </input>
        <input> ap/rudder-cmd-norm </input>
        <clipto> <min> -1 </min> <max> 1 </max> </clipto>
      </summer>
      <actuator name="fcs/rudder-actuator">
        <input> fcs/rudder-source-norm </input>
        <rate_limit> 3.0 </rate_limit>
        <clipto> <min> -1 </min> <max> 1 </max> </clipto>
        <output> fcs/rudder-pos-norm </output>
      </actuator>
      <aerosurface_scale name="fcs/rudder-scale">
        <input> fcs/rudder-pos-norm </input>
        <range> <min> -0.349 </min> <max> 0.349 </max> </range>
        <output> fcs/rudder-pos-rad </output>
      </aerosurface_scale>
    </channel>
    <channel name="Engine">
      <!-- Throttle: pilot command, or the airspeed-hold output when engaged. -->
      <switch name="fcs/throttle-source-norm">
        <default value="fcs/throttle-cmd-norm[0]"/>
        <test logic="AND" value="ap/throttle-cmd-norm"> ap/airspeed-hold EQ 1 </test>
        <clipto> <min> 0 </min> <max> 1 </max> </clipto>
        <output> fcs/throttle-pos-norm[0] </output>
      </switch>
      <!-- Altitude-compensating mixture (the 914's carburettors sit in the boosted airbox):
           JSBSim's equivalence ratio is 1.3 * mixture * p_SL / p_amb, so this schedule holds
           it at ap/equivalence-ratio. -->
      <fcs_function name="fcs/mixture-auto-norm">
        <function>
          <product>
            <quotient> <property> ap/equivalence-ratio </property> <value> 1.3 </value> </quotient>
            <quotient> <property> atmosphere/P-psf </property> <value> 2116.22 </value> </quotient>
          </product>
        </function>
        <clipto> <min> 0 </min> <max> 1 </max> </clipto>
        <output> fcs/mixture-pos-norm[0] </output>
      </fcs_function>
      <!-- Propeller governor: engine speed scheduled smoothly with the power lever,
           advance = throttle^2 (4,000 rpm at idle to ~5,450 rpm at max continuous), so that
           part-load flight runs at economical low rpm and the performance table stays smooth. -->
      <fcs_function name="fcs/advance-auto-norm">
        <function>
          <pow> <property> fcs/throttle-pos-norm[0] </property> <value> 2.0 </value> </pow>
        </function>
        <clipto> <min> 0 </min> <max> 1 </max> </clipto>
        <output> fcs/advance-pos-norm[0] </output>
      </fcs_function>
    </channel>
  </flight_control>

  <aerodynamics>
    <function name="aero/function/cl-alpha">
      <description> Wing-body lift coefficient against alpha, with stall at 13.5 deg </description>
      <table>
        <independentVar lookup="row"> aero/alpha-deg </independentVar>
        <tableData>
          -90.0  0.00
          -60.0 -0.80
          -30.0 -0.80
          -20.0 -0.70
          -16.0 -0.75
          -14.0 -0.90
          -12.0 -0.80
          -10.0 -0.61
           -5.0 -0.13
            0.0  0.35
            5.0  0.83
            8.0  1.118
           10.0  1.31
           11.0  1.39
           12.0  1.46
           13.0  1.53
           13.5  1.55
           14.0  1.54
           15.0  1.45
           16.0  1.30
           18.0  1.15
           20.0  1.05
           25.0  0.95
           30.0  0.95
           45.0  1.00
           60.0  0.80
           90.0  0.00
        </tableData>
      </table>
    </function>

    <axis name="LIFT">
      <function name="aero/force/lift_alpha">
        <description> Lift due to alpha </description>
        <product>
          <property> aero/qbar-psf </property>
          <property> metrics/Sw-sqft </property>
          <property> aero/function/cl-alpha </property>
        </product>
      </function>
      <function name="aero/force/lift_elevator">
        <description> Lift due to elevator, CL_de = 0.35 /rad </description>
        <product>
          <property> aero/qbar-psf </property>
          <property> metrics/Sw-sqft </property>
          <property> fcs/elevator-pos-rad </property>
          <value> 0.35 </value>
        </product>
      </function>
      <function name="aero/force/lift_pitch_rate">
        <description> Lift due to pitch rate, CL_q = 5.0 </description>
        <product>
          <property> aero/qbar-psf </property>
          <property> metrics/Sw-sqft </property>
          <property> velocities/q-aero-rad_sec </property>
          <property> aero/ci2vel </property>
          <value> 5.0 </value>
        </product>
      </function>
    </axis>

    <axis name="DRAG">
      <function name="aero/force/drag_basic">
        <description> Zero-lift drag CD0 = 0.048 </description>
        <product>
          <property> aero/qbar-psf </property>
          <property> metrics/Sw-sqft </property>
          <value> 0.048 </value>
        </product>
      </function>
      <function name="aero/force/drag_induced">
        <description> Lift-dependent drag 0.021 (CL - 0.2)^2, e = 0.70 </description>
        <product>
          <property> aero/qbar-psf </property>
          <property> metrics/Sw-sqft </property>
          <value> 0.021 </value>
          <pow>
            <difference> <property> aero/function/cl-alpha </property> <value> 0.2 </value> </difference>
            <value> 2.0 </value>
          </pow>
        </product>
      </function>
      <function name="aero/force/drag_stall">
        <description> Separated-flow drag beyond the stall </description>
        <product>
          <property> aero/qbar-psf </property>
          <property> metrics/Sw-sqft </property>
          <table>
            <independentVar lookup="row"> aero/alpha-deg </independentVar>
            <tableData>
              -90.0  1.50
              -60.0  1.30
              -45.0  1.00
              -30.0  0.50
              -20.0  0.20
              -16.0  0.08
              -14.0  0.02
              -12.0  0.00
               12.0  0.00
               14.0  0.02
               16.0  0.08
               20.0  0.20
               30.0  0.50
               45.0  1.00
               60.0  1.30
               90.0  1.50
            </tableData>
          </table>
        </product>
      </function>
      <function name="aero/force/drag_beta">
        <description> Drag due to sideslip, 0.15 beta^2 </description>
        <product>
          <property> aero/qbar-psf </property>
          <property> metrics/Sw-sqft </property>
          <pow> <property> aero/beta-rad </property> <value> 2.0 </value> </pow>
          <value> 0.15 </value>
        </product>
      </function>
      <function name="aero/force/drag_elevator">
        <description> Drag due to elevator deflection, 0.03 |de| </description>
        <product>
          <property> aero/qbar-psf </property>
          <property> metrics/Sw-sqft </property>
          <abs> <property> fcs/elevator-pos-rad </property> </abs>
          <value> 0.03 </value>
        </product>
      </function>
    </axis>

    <axis name="SIDE">
      <function name="aero/force/side_beta">
        <description> Side force due to sideslip, CY_beta = -0.35 /rad </description>
        <product>
          <property> aero/qbar-psf </property>
          <property> metrics/Sw-sqft </property>
          <property> aero/beta-rad </property>
          <value> 0.35 </value>
        </product>
      </function>
      <function name="aero/force/side_rudder">
        <description> Side force due to rudder, CY_dr = 0.12 /rad </description>
        <product>
          <property> aero/qbar-psf </property>
          <property> metrics/Sw-sqft </property>
          <property> fcs/rudder-pos-rad </property>
          <value> 0.12 </value>
        </product>
      </function>
    </axis>

    <axis name="ROLL">
      <function name="aero/moment/roll_beta">
        <description> Dihedral effect, Cl_beta = -0.10 /rad </description>
        <product>
          <property> aero/qbar-psf </property>
          <property> metrics/Sw-sqft </property>
          <property> metrics/bw-ft </property>
          <property> aero/beta-rad </property>
          <value> -0.10 </value>
        </product>
      </function>
      <function name="aero/moment/roll_damp">
        <description> Roll damping, Cl_p = -0.60 (high aspect ratio) </description>
        <product>
          <property> aero/qbar-psf </property>
          <property> metrics/Sw-sqft </property>
          <property> metrics/bw-ft </property>
          <property> aero/bi2vel </property>
          <property> velocities/p-aero-rad_sec </property>
          <value> -0.60 </value>
        </product>
      </function>
      <function name="aero/moment/roll_yaw_rate">
        <description> Roll due to yaw rate, Cl_r = CL / 4 </description>
        <product>
          <property> aero/qbar-psf </property>
          <property> metrics/Sw-sqft </property>
          <property> metrics/bw-ft </property>
          <property> aero/bi2vel </property>
          <property> velocities/r-aero-rad_sec </property>
          <property> aero/function/cl-alpha </property>
          <value> 0.25 </value>
        </product>
      </function>
      <function name="aero/moment/roll_aileron">
        <description> Roll due to aileron, Cl_da = 0.18 /rad </description>
        <product>
          <property> aero/qbar-psf </property>
          <property> metrics/Sw-sqft </property>
          <property> metrics/bw-ft </property>
          <property> fcs/left-aileron-pos-rad </property>
          <value> 0.18 </value>
        </product>
      </function>
      <function name="aero/moment/roll_rudder">
        <description> Roll due to rudder, Cl_dr = 0.01 /rad </description>
        <product>
          <property> aero/qbar-psf </property>
          <property> metrics/Sw-sqft </property>
          <property> metrics/bw-ft </property>
          <property> fcs/rudder-pos-rad </property>
          <value> 0.01 </value>
        </product>
      </function>
    </axis>

    <axis name="PITCH">
      <function name="aero/moment/pitch_basic">
        <description> Pitching moment Cm0 = 0.05, Cm_alpha = -1.0 /rad, nose-down break past stall </description>
        <product>
          <property> aero/qbar-psf </property>
          <property> metrics/Sw-sqft </property>
          <property> metrics/cbarw-ft </property>
          <table>
            <independentVar lookup="row"> aero/alpha-rad </independentVar>
            <tableData>
              -1.571  0.60
              -0.524  0.40
              -0.262  0.312
               0.000  0.05
               0.236 -0.186
               0.349 -0.40
               0.524 -0.60
               1.571 -1.00
            </tableData>
          </table>
        </product>
      </function>
      <function name="aero/moment/pitch_elevator">
        <description> Pitch due to elevator, Cm_de = -1.1 /rad </description>
        <product>
          <property> aero/qbar-psf </property>
          <property> metrics/Sw-sqft </property>
          <property> metrics/cbarw-ft </property>
          <property> fcs/elevator-pos-rad </property>
          <value> -1.1 </value>
        </product>
      </function>
      <function name="aero/moment/pitch_damp">
        <description> Pitch damping, Cm_q = -15 </description>
        <product>
          <property> aero/qbar-psf </property>
          <property> metrics/Sw-sqft </property>
          <property> metrics/cbarw-ft </property>
          <property> aero/ci2vel </property>
          <property> velocities/q-aero-rad_sec </property>
          <value> -15.0 </value>
        </product>
      </function>
      <function name="aero/moment/pitch_alphadot">
        <description> Pitch due to alpha rate, Cm_alphadot = -5 </description>
        <product>
          <property> aero/qbar-psf </property>
          <property> metrics/Sw-sqft </property>
          <property> metrics/cbarw-ft </property>
          <property> aero/ci2vel </property>
          <property> aero/alphadot-rad_sec </property>
          <value> -5.0 </value>
        </product>
      </function>
    </axis>

    <axis name="YAW">
      <function name="aero/moment/yaw_beta">
        <description> Weathercock stability, Cn_beta = 0.06 /rad </description>
        <product>
          <property> aero/qbar-psf </property>
          <property> metrics/Sw-sqft </property>
          <property> metrics/bw-ft </property>
          <property> aero/beta-rad </property>
          <value> 0.06 </value>
        </product>
      </function>
      <function name="aero/moment/yaw_damp">
        <description> Yaw damping, Cn_r = -0.09 </description>
        <product>
          <property> aero/qbar-psf </property>
          <property> metrics/Sw-sqft </property>
          <property> metrics/bw-ft </property>
          <property> aero/bi2vel </property>
          <property> velocities/r-aero-rad_sec </property>
          <value> -0.09 </value>
        </product>
      </function>
      <function name="aero/moment/yaw_roll_rate">
        <description> Yaw due to roll rate, Cn_p = -CL / 8 </description>
        <product>
          <property> aero/qbar-psf </property>
          <property> metrics/Sw-sqft </property>
          <property> metrics/bw-ft </property>
          <property> aero/bi2vel </property>
          <property> velocities/p-aero-rad_sec </property>
          <property> aero/function/cl-alpha </property>
          <value> -0.125 </value>
        </product>
      </function>
      <function name="aero/moment/yaw_rudder">
        <description> Yaw due to rudder, Cn_dr = -0.06 /rad </description>
        <product>
          <property> aero/qbar-psf </property>
          <property> metrics/Sw-sqft </property>
          <property> metrics/bw-ft </property>
          <property> fcs/rudder-pos-rad </property>
          <value> -0.06 </value>
        </product>
      </function>
      <function name="aero/moment/yaw_aileron">
        <description> Adverse yaw, Cn_da = -0.01 /rad </description>
        <product>
          <property> aero/qbar-psf </property>
          <property> metrics/Sw-sqft </property>
          <property> metrics/bw-ft </property>
          <property> fcs/left-aileron-pos-rad </property>
          <value> -0.01 </value>
        </product>
      </function>
    </axis>
  </aerodynamics>
</fdm_config>
