# Three-wheel "kiwi" omni base, wheels 120° apart, rolling tangentially.
# Omni dialect: alpha = ∠(body y, rolling direction),
# theta = ∠(body y, R_i), both counter-clockwise. Wheel at theta = -90° sits on the +x axis.
name: kiwi
model: omni
angle_unit: deg
mass: 8.5                  # kg, with battery
rolling_resistance: 0.0012 # m, hard floor
# A NEO 550 per wheel through a 20:1 planetary, 20 A limits, on a 12 V battery; rubber
# omni rollers on a hard floor.
motor: {type: neo550, gear_ratio: 20, efficiency: 0.85, current_limit: 20}
battery: 12.0
wheel_friction: 0.8
wheels:
  - name: front
    radius: 0.05
    distance: 0.19
    theta: -90
    alpha: 0
    inertia: 2.0e-4
  - name: rear_left
    radius: 0.05
    distance: 0.19
    theta: 30
    alpha: 120
    inertia: 2.0e-4
  - name: rear_right
    radius: 0.05
    distance: 0.19
    theta: 150
    alpha: 240
    inertia: 2.0e-4
