# yaml-language-server: $schema=../docs/evbook.schema.json
# Ford F-150 battery-electric conversion: the vehicle of the paper
# "Requirement Development for Electrical Vehicles Using Simulation Tools".
# Every dimensional value is "<number> <unit>" (any unit pint knows);
# dimensionless values are plain numbers. Build with:  evbook build templates/f150.yaml
name: Ford F-150 BEV conversion
notes: Parameters from the paper (Sections II and III). The motor curve is a representative AC induction motor, an assumption; the paper's Figure 6 data are not published.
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
battery:
  mass: 1000 lb
  specific_energy: 0.5 MJ/kg
  max_power: 140 kW
  voltage: 300 V
drivetrain:
  efficiency: 0.75              # eta: battery-to-wheel delivery efficiency
  gear_ratio: 10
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
  sweeps:                       # trade-off studies: any input against any output (1-D or 2-D)
    - name: 0-60 time over battery mass and gear ratio
      output: zero_to_sixty_time  # dynamic: Python, all design points at once
      x: {input: battery.mass, start: 500 lb, stop: 2500 lb, points: 21}
      y: {input: drivetrain.gear_ratio, start: 6, stop: 14, points: 17}
    - name: Range over battery mass and specific energy
      output: range_max_distance  # steady state: live formulas
      x: {input: battery.mass, start: 500 lb, stop: 2500 lb, points: 11}
      y: {input: battery.specific_energy, start: 0.2 MJ/kg, stop: 0.8 MJ/kg, points: 13}
    - name: 0-60 time vs battery power
      output: zero_to_sixty_time
      x: {input: battery.max_power, start: 60 kW, stop: 200 kW, points: 29}
  sensitivity:                  # change of key outputs for -/+10 % of each input, with tornado charts
    step: 0.1
    outputs: [zero_to_sixty_time, cruise_motor_power, range_max_distance]
