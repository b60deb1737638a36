# yaml-language-server: $schema=../docs/evbook.schema.json
# Nissan e-NV200 panel van, 40 kWh (2018): a light van, front drive, speed-limited.
# Sources (published figures; everything else is marked "assumption"):
#  [M1]   motor1.com (fr), "Nissan e-NV200 autonomie" (2018), from Nissan's announcement: motor 80 kW
#         (109 ch) and 254 N*m, kerb mass 1,556 kg (panel van), 0-100 km/h in 14 s, top speed 123 km/h.
#  [GY]   Goodyear Japan press release: the e-NV200's tyre is 185/65R15.
#  [EPA]  US EPA Test Car List MY2022: the Leaf (same drive unit family) has a 8.19 reduction.
name: Nissan e-NV200 40 kWh panel van (front drive, speed limiter)
notes: Light commercial van; motor from its datasheet; electronically limited to 123 km/h. Published 0-100 km/h 14 s (Nissan, via motor1.com).
vehicle:
  mass: 1328 kg                 # 1556 kg kerb [M1] - 303 kg battery + 75 kg driver
  frontal_area: 2.93 m^2        # assumption: 0.9 x width 1.755 m x height 1.858 m
  drag_coefficient: 0.35        # assumption (boxy van)
  lift_coefficient: 0.1         # assumption
  rolling_resistance_coefficient: 0.01   # assumption (van tyres)
  wheelbase: 2725 mm            # NV200 wheelbase
  cg_height: 0.7 m              # assumption, empty van
  drag_height: 0.85 m           # assumption
  front_weight_fraction: 0.55   # assumption, empty van
  wheel_radius: 0.30 m          # 185/65R15 [GY]: 0.311 m unloaded, ~0.30 m loaded
  driven_axle: front
  rotating_mass: 35 kg          # assumption
  top_speed_limit: 123 km/h     # [M1]
environment:
  air_density: 1.2 kg/m^3
  gravity: 9.80665 m/s^2
  road_friction_coefficient: 0.9
  grade: 0 %
battery:
  mass: 303 kg                  # assumption: the 40 kWh Leaf pack
  specific_energy: 132 W*h/kg   # 40 kWh / 303 kg
  max_power: 90 kW              # assumption
  voltage: 350 V                # assumption: nominal of the 40 kWh pack
drivetrain:
  efficiency: 0.82              # assumption: battery-to-wheel
  gear_ratio: 8.19              # assumption: the Leaf's reduction [EPA]
  gear_efficiency: 0.97         # assumption
requirements:
  range: 200 km                 # Nissan's WLTP figure for the 40 kWh van
  range_speed: 50 km/h
  average_grade: 0 %
  cruise_speed: 110 km/h
  zero_to_sixty: 14 s
  acceleration:
    - {from: 0 km/h, to: 100 km/h, within: 14 s}    # [M1]
motor:
  description: e-NV200 drive motor [M1]; maximum speed and efficiency assumptions
  peak_torque: 254 N*m          # [M1]
  peak_power: 80 kW             # [M1]
  max_speed: 10390 rpm          # assumption: the Leaf's EM57 motor
  efficiency: 0.9               # assumption
