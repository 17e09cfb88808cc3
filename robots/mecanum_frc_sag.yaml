# robots/mecanum_frc.yaml with a battery that sags (SPEC 12): 12.6 V open-circuit, 18 mΩ
# for the battery, its leads and the main breaker together, and the roboRIO's first brownout
# stage at 6.8 V.
name: mecanum-frc-sag
model: roller
angle_unit: deg
mass: 54.0
rolling_resistance: 0.002        # m, rollers on carpet
center_of_mass: [-0.04, 0.02]    # m, from the frame centre the path describes
com_height: 0.25                 # m
wheel_friction: 1.0
battery: {voltage: 12.6, resistance: 0.018, brownout: 6.8}
motor: {type: neo, gear_ratio: 10.71, efficiency: 0.9, current_limit: 40}
wheels:
  - {name: fl, radius: 0.0762, distance: 0.371652, alpha: 42.273689,   delta: -45, inertia: 1.2e-3}
  - {name: fr, radius: 0.0762, distance: 0.371652, alpha: -42.273689,  delta: 45,  inertia: 1.2e-3}
  - {name: rl, radius: 0.0762, distance: 0.371652, alpha: 137.726311,  delta: 45,  inertia: 1.2e-3}
  - {name: rr, radius: 0.0762, distance: 0.371652, alpha: -137.726311, delta: -45, inertia: 1.2e-3}
