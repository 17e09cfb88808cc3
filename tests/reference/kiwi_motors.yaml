# Kiwi: 3 omni wheels 120 deg apart rolling tangentially, omni dialect, angles in rad.
# Custom top-level motor; wheel 'back_right' has its own motor (replaces the top-level one
# whole): a CIM preset with count 2.
name: kiwi_motors
model: omni
angle_unit: rad
mass: 9.0
rolling_resistance: 0.0015
wheel_friction: 0.8
battery: 12.5
motor:
  type: custom
  stall_torque: 1.2
  stall_current: 70
  free_current: 1.5
  free_speed: 6000
  nominal_voltage: 12
  gear_ratio: 10
  efficiency: 0.85
  current_limit: 30
wheels:
  - {name: front, radius: 0.05, distance: 0.19, theta: -1.5707963267948966, alpha: 0.0, inertia: 2.0e-4}
  - {name: back_left, radius: 0.05, distance: 0.19, theta: 0.5235987755982988, alpha: 2.0943951023931953, inertia: 2.0e-4}
  - name: back_right
    radius: 0.05
    distance: 0.19
    theta: 2.6179938779914944
    alpha: 4.1887902047863905
    inertia: 2.0e-4
    motor: {type: cim, count: 2, gear_ratio: 12, efficiency: 0.9, current_limit: 35}
