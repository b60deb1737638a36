# yaml-language-server: $schema=../docs/evbook.schema.json
# Nissan e-NV200 panel van with the 24 kWh pack of 48 Nissan Leaf modules (the van's original pack, and a
# salvaged Leaf's): a light van, front drive, speed-limited. The van itself as in templates/env200_van.yaml.
# Sources (published figures; everything else is marked "assumption"):
#  [M1]   motor1.com (fr), "Nissan e-NV200 autonomie" (2018), from Nissan's announcement: motor 80 kW
#         (109 ch) and 254 N*m, kerb mass 1,556 kg (panel van), 0-100 km/h in 14 s, top speed 123 km/h.
#  [GY]   Goodyear Japan press release: the e-NV200's tyre is 185/65R15.
#  [EPA]  US EPA Test Car List MY2022: the Leaf (same drive unit family) has a 8.19 reduction.
name: Nissan e-NV200 panel van, 48 Leaf modules (24 kWh)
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
battery:                        # a pack from modules: sets battery.mass, specific_energy, max_power and voltage
  series: 48                    # the 24 kWh e-NV200 and Leaf pack: 48 modules of 2s2p in series (mobility.lk, below)
  parallel: 1
  usable_fraction: 0.9          # assumption: a BMS that uses 90 % of the nominal energy
  packaging_mass_fraction: 0.15 # assumption: enclosure, BMS, busbars, contactors: 15 % of the modules
  module:                       # a salvaged 24 kWh Nissan Leaf (ZE0/AZE0) module: 4 AESC pouch cells, 2s2p
    # sources: https://mobility.lk/2021/07/29/leaf-24-kwh-battery/ (48 modules of 2s2p in series, 403.2 V full,
    #   module voltage 7.5 V); https://electriccycle.wordpress.com/components/batteries/ (66 A*h per cell pair,
    #   7.6 V, 500 W*h per module); https://qnovo.com/blogs/inside-the-battery-of-a-nissan-leaf (AESC: 48 modules,
    #   about 3.8 kg each); https://ogsolarstore.com/blogs/news/nissan-leaf-module-gen-2-details (cell range 3 to
    #   4.15 V); https://www.nissanexpert.org/articles/a/ak/akkumulyator-iz-elementov-nissan-leef.html (maximum
    #   discharge up to 2C, 1C recommended for longevity); https://newcargirl.blogspot.com/2009/08/nissan-leaf-
    #   electric-vehicle-headed-for.html (Nissan's specification: power output more than 90 kW, 48 modules)
    nominal_voltage: 7.5 V      # mobility.lk
    max_voltage: 8.4 V          # mobility.lk: 403.2 V / 48 modules
    min_voltage: 6.0 V          # ogsolarstore: 2 x 3.0 V
    capacity: 66 Ah             # electriccycle
    mass: 3.8 kg                # qnovo (AESC)
    continuous_c_rate: 1        # nissanexpert: 1C recommended for longevity
    peak_current: 250 A         # the Leaf's own pulse: more than 90 kW (newcargirl) / 360 V nominal (mobility.lk), ~3.8C
    internal_resistance: 2 mohm # assumption: about 1 mohm per 33 A*h pouch cell, 2s2p (not published)
    price: 60                   # assumption: USD per used module, order of magnitude of resellers' prices
  charging:                     # assumptions: the charger is chosen by the converter
    ac_power: 6.6 kW            # assumption: the Leaf's optional 6.6 kW on-board charger size
    dc_power: 50 kW             # assumption: a 50 kW DC fast charger (CCS or CHAdeMO)
    dc_voltage_min: 200 V       # assumption: many DC fast chargers need about 200 V or more
    dc_voltage_max: 500 V       # assumption: the upper end of a 50 kW charger's range
    efficiency: 0.9             # assumption: grid to pack
drivetrain:
  controller_voltage_min: 240 V # assumption: the inverter of a 360 V-nominal pack working from 240 V
  controller_voltage_max: 410 V # assumption: ... to a little above the full pack's 403 V (mobility.lk)
  efficiency: 0.82              # assumption: battery-to-wheel
  gear_ratio: 8.19              # assumption: the Leaf's reduction [EPA]
  gear_efficiency: 0.97         # assumption
requirements:
  range: 120 km                 # assumption: a delivery round the 24 kWh pack is to cover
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
