# A competition-style (FRC) mecanum base: 6" mecanum wheels at the corners of a 0.55 m ×
# 0.50 m frame, one NEO per wheel through a 10.71:1 gearbox, 40 A current limits, a 12 V
# battery, 54 kg with battery and bumpers, the centre of mass 4 cm behind and 2 cm left of the
# frame's centre at 0.25 m, rollers on carpet with μ = 1.0.
name: mecanum-frc
model: roller
angle_unit: deg
mass: 54.0
rolling_resistance: 0.002        # m, rollers on carpet
center_of_mass: [-0.04, 0.02]    # m, from the frame centre the path describes
com_height: 0.25                 # m
wheel_friction: 1.0
battery: 12.0
motor: {type: neo, gear_ratio: 10.71, efficiency: 0.9, current_limit: 40}
wheels:
  - {name: fl, radius: 0.0762, distance: 0.371652, alpha: 42.273689,   delta: -45, inertia: 1.2e-3}
  - {name: fr, radius: 0.0762, distance: 0.371652, alpha: -42.273689,  delta: 45,  inertia: 1.2e-3}
  - {name: rl, radius: 0.0762, distance: 0.371652, alpha: 137.726311,  delta: 45,  inertia: 1.2e-3}
  - {name: rr, radius: 0.0762, distance: 0.371652, alpha: -137.726311, delta: -45, inertia: 1.2e-3}
