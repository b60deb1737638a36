# yaml-language-server: $schema=../docs/evbook.schema.json
# Ford F-150 battery-electric conversion with salvaged Tesla Model S modules: the vehicle of the paper
# "Requirement Development for Electrical Vehicles Using Simulation Tools" with a battery a converter can buy.
# Everything but the battery, the charger and the controller's voltage window is templates/f150.yaml.
# Build with:  evbook build templates/f150-tesla-modules.yaml
name: Ford F-150 BEV conversion, Tesla Model S modules
notes: The paper's F-150 with 16 salvaged Tesla Model S 85 kWh modules (6S74P each) in series; the Pack sheet derives the smallest configuration that meets the range, 0-60 mph, cruise-current and controller-window requirements at once.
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
  series: 16                    # the Model S 85 kWh pack: 16 modules in series (teslamotors.wiki, below)
  parallel: 1
  usable_fraction: 0.9          # assumption: a BMS that uses 90 % of the nominal energy (about 4.0 to 2.8 V per cell)
  packaging_mass_fraction: 0.15 # assumption: enclosure, BMS boards, busbars, contactors, cooling: 15 % of the modules
  module:                       # a salvaged Tesla Model S 85 kWh module, 6S74P of Panasonic 18650 NCA cells
    # sources: https://www.evtv.me/wiki/model-s-modules/ (6S74P, 3.6 V nominal per group, 233 A*h, 5032 W*h,
    #   25.6 kg, never above 4.2 V or below 2.8 V per group; "a Model S draws as much as 1200 A briefly ...
    #   the fuse is 450 A and this is a more reasonable figure for long term current production");
    #   http://www.teslamotors.wiki/wiki/Battery_Pack (96 groups of 74 cells, 16 modules of 6 groups, 25.2 V)
    nominal_voltage: 21.6 V     # 6 x 3.6 V (EVTV)
    max_voltage: 25.2 V         # 6 x 4.2 V (EVTV, teslamotors.wiki)
    min_voltage: 16.8 V         # 6 x 2.8 V (EVTV)
    capacity: 233 Ah            # EVTV
    mass: 25.6 kg               # EVTV: 56.5 lb
    continuous_current: 450 A   # EVTV: the pack fuse, "a more reasonable figure for long term current"
    peak_current: 1200 A        # EVTV: "as much as 1200 A briefly upon acceleration"
    internal_resistance: 3.6 mohm   # assumption: 6 x 45 mohm / 74, a ~45 mohm DC resistance per 18650 cell (not published)
    price: 1000                 # assumption: USD per used module, order of magnitude of resellers' prices
  charging:                     # assumptions: the charger is chosen by the converter
    ac_power: 6.6 kW            # assumption: a 6.6 kW on-board charger (a common OEM size, e.g. the Nissan Leaf's option)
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
