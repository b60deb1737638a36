# yaml-language-server: $schema=../docs/evbook.schema.json
# Ford F-150 battery-electric conversion with salvaged Nissan Leaf modules: the vehicle of the paper
# "Requirement Development for Electrical Vehicles Using Simulation Tools" with a battery a converter can buy.
# Everything but the battery, the charger and the controller's voltage window is templates/f150.yaml.
# Build with:  evbook build templates/f150-leaf-modules.yaml
name: Ford F-150 BEV conversion, Nissan Leaf modules
notes: The paper's F-150 with salvaged 24 kWh Nissan Leaf modules (2s2p pouch cells), 48 in series as in the Leaf and 3 strings in parallel; the Pack sheet derives the smallest configuration that meets the range, 0-60 mph, cruise-current and controller-window requirements at once.
vehicle:
  mass: 4000 lb                 # W0: with motor, without engine, transmission, battery
  frontal_area: 34 ft^2
  drag_coefficient: 0.45
  lift_coefficient: 0.4
  rolling_resistance_coefficient: 0.015
  wheelbase: 126 in
  cg_height: 1 m
  drag_height: 1.1 m
  front_weight_fraction: 0.55
  wheel_radius: 0.351 m
  driven_axle: rear
environment:
  air_density: 0.00236 slug/ft^3
  gravity: 9.80665 m/s^2
  road_friction_coefficient: 0.95
  grade: 0 deg                  # theta: incline for cruise and acceleration
battery:                        # a pack from modules: sets battery.mass, specific_energy, max_power and voltage
  series: 48                    # as the Leaf's own 24 kWh pack: 48 modules in series (mobility.lk, below)
  parallel: 3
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
  efficiency: 0.75              # eta: battery-to-wheel delivery efficiency
  gear_ratio: 10
  controller_voltage_min: 200 V # assumption: a 400 V-class motor controller (inverter) working from 200 V to 450 V
  controller_voltage_max: 450 V
  regen_fraction: 0.6           # share of the braking energy at the wheels fed back (drive cycles): the conversion keeps
                                #   the hydraulic brakes and regenerates on the driven rear axle only, which carries
                                #   roughly 40-50 % of a stop's braking; blending and the motor's limits lose the rest
  auxiliary_power: 300 W        # constant 12 V load (controllers, pumps, fans, lights) without HVAC, as on the EPA
                                #   dynamometer tests; FASTSim's BEV files use 250-700 W
requirements:
  range: 100 mi
  range_speed: 40 mph
  average_grade: 0 deg          # theta*: average slope of the trip
  cruise_speed: 80 mph
  zero_to_sixty: 10 s
  grade_speed: 55 mph           # gradeability (beyond the paper): hold this grade at this speed
  grade: 6 %
  range_cycle: udds             # the range requirement is also checked on this drive cycle (Cycles sheet)
cycles: [udds, hwfet, us06, wltc_3b]   # drive cycles (beyond the paper): bundled names or CSV paths
motor:
  description: >-
    Representative AC induction motor (an assumption: the paper's Figure 6 data
    are not given): 350 N*m constant torque up to a 3500 rpm base speed
    (128 kW), then roughly constant power to a 12000 rpm limit.
  speed_unit: rpm
  torque_unit: N*m
  curve:                        # [speed, maximum torque, efficiency]
    - [0, 350, 0.70]
    - [1000, 350, 0.85]
    - [2000, 350, 0.90]
    - [3500, 350, 0.92]
    - [4500, 272, 0.93]
    - [6000, 204, 0.93]
    - [8000, 153, 0.92]
    - [10000, 122, 0.91]
    - [12000, 95, 0.89]
studies:                        # sweeps behind the paper's figures
  fig2:                         # minimum battery mass vs specific energy, at requirements.range_speed
    ranges: [50 mi, 100 mi, 150 mi, 200 mi]
    battery_mass_min: 500 lb
    battery_mass_max: 4000 lb
    points: 36
  fig3:                         # motor power vs maximum cruise speed
    speed_min: 20 mph
    speed_max: 100 mph
    points: 17
  fig4:                         # motor and battery power vs battery mass, at requirements.cruise_speed
    battery_mass_min: 500 lb
    battery_mass_max: 1500 lb
    points: 11
  fig9:                         # 0-60 mph time vs battery mass (dynamic model, Python)
    battery_mass_min: 250 lb
    battery_mass_max: 2500 lb
    points: 51
  sensitivity:                  # change of key outputs for -/+10 % of each input, with tornado charts
    step: 0.1
    outputs: [zero_to_sixty_time, cruise_motor_power, range_max_distance]
