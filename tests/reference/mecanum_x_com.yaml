# 4-wheel mecanum X-drive, roller dialect. Contact points (+-0.25, +-0.2) m, r = 0.05 m.
# Standard "X" roller pattern: fl/rr delta = -45, fr/rl delta = +45 (left wheels go
# backwards when spinning CCW, with the corrected erratum-1 sign).
name: mecanum_x_com
model: roller
angle_unit: deg
mass: 30.0
rolling_resistance: 0.002
wheel_friction: 1.0
battery: 12.0
motor: {type: neo, gear_ratio: 8.45, efficiency: 0.9, current_limit: 40}
center_of_mass: [0.05, -0.02]
com_height: 0.3
wheels:
  - {name: fl, radius: 0.05, distance: 0.32015621187164245, alpha: 38.659808254090095, delta: -45, inertia: 5.0e-4}
  - {name: fr, radius: 0.05, distance: 0.32015621187164245, alpha: -38.659808254090095, delta: 45, inertia: 5.0e-4}
  - {name: rl, radius: 0.05, distance: 0.32015621187164245, alpha: 141.34019174590992, delta: 45, inertia: 5.0e-4}
  - {name: rr, radius: 0.05, distance: 0.32015621187164245, alpha: -141.34019174590992, delta: -45, inertia: 5.0e-4}
