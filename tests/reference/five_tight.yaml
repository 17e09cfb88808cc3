# Same as five.yaml but the middle wheel max_torque (0.05 N m) is below its rolling-resistance
# torque eta*N_i (~0.1 N m): broken at rest, slowdown must be null.
# General dialect, 5 wheels (N > 3): minimum-norm normal loads. Mixed set: two mecanum
# wheels in front, two omni wheels behind rolling sideways, one omni wheel in the middle
# rolling forward. With limits max_speed / max_torque, a falcon500 motor on every wheel.
name: five_tight
model: general
angle_unit: deg
mass: 25.0
inertia: 0.9
rolling_resistance: 0.002
gravity: 9.81
wheel_friction: 0.9
center_of_mass: [0.03, 0.01]
com_height: 0.25
battery: 12.0
motor: {type: falcon500, gear_ratio: 10, efficiency: 0.92, current_limit: 40}
wheels:
  - {name: mec_l, radius: 0.05, position: [0.25, 0.2], direction: 0, roller: -45, inertia: 4.0e-4, max_speed: 40, max_torque: 3.0}
  - {name: mec_r, radius: 0.05, position: [0.25, -0.2], direction: 0, roller: 45, inertia: 4.0e-4, max_speed: 40, max_torque: 3.0}
  - {name: omni_l, radius: 0.04, position: [-0.25, 0.18], direction: 90, inertia: 2.0e-4, max_speed: 50, max_torque: 2.0}
  - {name: omni_r, radius: 0.04, position: [-0.25, -0.18], direction: 90, inertia: 2.0e-4, max_speed: 50, max_torque: 2.0}
  - {name: mid, radius: 0.06, position: [0.0, 0.0], direction: 0, roller: 0, inertia: 6.0e-4, max_speed: 35, max_torque: 0.05}
