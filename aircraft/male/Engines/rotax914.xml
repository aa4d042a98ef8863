<?xml version="1.0"?>
<!--
  Rotax 914-class turbocharged four-cylinder piston engine, written for this project.
  Public figures (Rotax 914 F/UL operator's and installation manuals, type certificate data):
  displacement 1211.2 cm3, bore 79.5 mm, stroke 61 mm, compression ratio 9.0, 4 cylinders,
  4 stroke; take-off power 84.5 kW (115 hp) at 5800 rpm and 39.4 inHg MAP (5 min),
  maximum continuous power 73.5 kW (100 hp) at 5500 rpm and 35.4 inHg MAP; idle ~1400 rpm;
  gearbox 2.43:1 to the propeller.
  Turbocharger: MAP is regulated to the rated boost up to the rated altitude, so power holds
  to altitude (value chosen for a Predator-class installation that reaches 7,600 m).
  Boost figures in JSBSim are given above sea-level ambient (29.92 inHg): max continuous
  35.4 inHg abs = 5.5 inHg boost; take-off 39.4 inHg abs = 9.5 inHg = 4.65 psi boost.
  Throttle 0..0.98 spans idle to max continuous boost; 0.99..1.0 selects take-off boost.
-->
<piston_engine name="Rotax 914-class turbocharged">
  <minmp unit="INHG"> 8.0 </minmp>
  <maxmp unit="INHG"> 29.5 </maxmp>
  <displacement unit="CC"> 1211.2 </displacement>
  <bore unit="M"> 0.0795 </bore>
  <stroke unit="M"> 0.061 </stroke>
  <cylinders> 4 </cylinders>
  <compression-ratio> 9.0 </compression-ratio>
  <cycles> 4 </cycles>
  <maxhp unit="HP"> 115.0 </maxhp>
  <idlerpm> 1400 </idlerpm>
  <maxrpm> 5800 </maxrpm>
  <sparkfaildrop> 0.05 </sparkfaildrop>
  <!-- friction of a stopped engine (2 hp) plus the accessory drive of a MALE installation:
       alternator for ~2 kW of payload, SATCOM and avionics at ~70 % efficiency, pumps (3 hp) -->
  <static-friction unit="HP"> 5.0 </static-friction>
  <volumetric-efficiency> 1.13 </volumetric-efficiency>
  <bsfc unit="LBS/HP*HR"> 0.36 </bsfc>
  <cooling-factor> 0.5 </cooling-factor>
  <man-press-lag> 0.5 </man-press-lag>
  <numboostspeeds> 1 </numboostspeeds>
  <boostoverride> 0 </boostoverride>
  <boost-loss-factor> 1.15 </boost-loss-factor>
  <ratedboost1 unit="INHG"> 5.5 </ratedboost1>
  <ratedrpm1> 5500 </ratedrpm1>
  <ratedaltitude1 unit="M"> 4000 </ratedaltitude1>
  <ratedpower1 unit="HP"> 100 </ratedpower1>
  <takeoffboost unit="PSI"> 4.65 </takeoffboost>
</piston_engine>
