# Four omni wheels in an X, each rolling tangentially (a common "X-drive" base).
# theta = ∠(body y, R_i) counter-clockwise, so the front-left wheel (+x, +y) has theta = -45°.
name: x-drive
model: omni
angle_unit: deg
mass: 14.0
inertia: 0.32              # kg·m², measured
rolling_resistance: 0.0015
# A Falcon 500 per wheel through an 8.45:1 gearbox, 40 A limits, 12 V; the per-wheel boxes
# (max_speed, max_torque) are a controller's own limits below what the motors can do.
motor: {type: falcon500, gear_ratio: 8.45, efficiency: 0.9, current_limit: 40}
battery: 12.0
wheels:
  - {name: fl, radius: 0.0508, distance: 0.26, theta: -45, alpha: 45, inertia: 3.0e-4, max_speed: 30, max_torque: 0.9}
  - {name: rl, radius: 0.0508, distance: 0.26, theta: 45, alpha: 135, inertia: 3.0e-4, max_speed: 30, max_torque: 0.9}
  - {name: rr, radius: 0.0508, distance: 0.26, theta: 135, alpha: 225, inertia: 3.0e-4, max_speed: 30, max_torque: 0.9}
  - {name: fr, radius: 0.0508, distance: 0.26, theta: -135, alpha: -45, inertia: 3.0e-4, max_speed: 30, max_torque: 0.9}
