# The thermal model of NAO T14's arm motors (issue 27, "Heat"): one first-order model per motor,
#   C dT/dt = P - (T - T_ambient) / R_th,
# where P is the motor's Joule heat (nao_coop_dynamics.model.motor_heat, from Table 4's stall
# torque, no-load speed and reduction, read from ../nao_t14.yaml: they are not repeated here).
# Loaded by nao_coop_dynamics.model.thermal_config. These parameters belong in the robot
# description once one robot file holds everything ("Any pair of arms from its URDF"); until
# then they live here, not in nao_t14.yaml.
#
# Rows by Table 4's motor index 1..5; the left arm's joint 5+k uses motor k, as nao_t14.yaml says.
# Units: r_th K/W (winding to ambient), heat_capacity J/K or time_constant s (give one of the two:
# C = time_constant / r_th), temperatures deg C.
#
# None of these values is NAO's own: neither the paper nor NAO's public documentation gives the
# motors' thermal data, so every value is ASSUMED, from the catalogue data of the class of NAO's
# arm motors (small 17 mm coreless DC motors; Table 4 gives all five the same stall torque and
# no-load speed, so one motor type with five gears, hence five equal rows):
#   r_th 38 K/W       winding to housing about 9 K/W plus housing to ambient about 29 K/W, as
#                     catalogues of 17 mm coreless motors print them (motor alone, in free air).
#   time_constant     300 s: the motor's (housing) thermal time constant of that class, 300-400 s.
#                     A first-order model has one time constant; for holds of minutes the slow
#                     one governs. The winding's own (10-15 s) is left out: over the first
#                     half-minute the model is low by up to P x 9 K/W, never in the steady state.
#   t_max 85 C        the winding limit of that class's lower-cost variants (others allow 125 C);
#                     NAO's firmware cuts a joint's stiffness when its estimate runs hot, so the
#                     lower one stands for that.
#   t_ambient 25 C    the catalogues' reference ambient. Inside NAO's arm shells it is warmer:
#                     a higher value shortens every hold (docs/study.md, "Holding the object").
# A check against Table 4: its nominal torque, 3.4 mNm, heats a motor by 0.95 W, 36 K here, so it
# is continuous under these values (they allow 4.4 mNm); tests/dynamics/test_thermal_config.py.
schema_version: 1
provenance: "assumed: catalogue values of 17 mm coreless DC motors, not NAO's measured data"
assumed: [r_th, time_constant, t_max, t_ambient]
motors:
  - {motor: 1, r_th: 38.0, time_constant: 300.0, t_max: 85.0, t_ambient: 25.0}
  - {motor: 2, r_th: 38.0, time_constant: 300.0, t_max: 85.0, t_ambient: 25.0}
  - {motor: 3, r_th: 38.0, time_constant: 300.0, t_max: 85.0, t_ambient: 25.0}
  - {motor: 4, r_th: 38.0, time_constant: 300.0, t_max: 85.0, t_ambient: 25.0}
  - {motor: 5, r_th: 38.0, time_constant: 300.0, t_max: 85.0, t_ambient: 25.0}
