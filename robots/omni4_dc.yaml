# The X-drive of omni4.yaml with a DC motor on each wheel instead of speed and torque boxes:
# the motor's curve has the same corners as omni4's box (0.9 N·m at rest, 30 rad/s free), so
# `check` shows what the straight torque–speed line costs. Through a 1:1 "gearbox" the numbers
# are the wheel's own; a real base would use a preset (neo, falcon500, …) and its gear ratio.
name: x-drive-dc
model: omni
angle_unit: deg
mass: 14.0
inertia: 0.32              # kg·m², measured
rolling_resistance: 0.0015
motor:
  type: custom
  stall_torque: 0.9        # N·m
  stall_current: 60        # A
  free_current: 0.5        # A
  free_speed: 286.4788976  # rpm = 30 rad/s
  nominal_voltage: 12      # V
  gear_ratio: 1
battery: 12
wheel_friction: 0.9        # rubber rollers on carpet
wheels:
  - {name: fl, radius: 0.0508, distance: 0.26, theta: -45, alpha: 45, inertia: 3.0e-4}
  - {name: rl, radius: 0.0508, distance: 0.26, theta: 45, alpha: 135, inertia: 3.0e-4}
  - {name: rr, radius: 0.0508, distance: 0.26, theta: 135, alpha: 225, inertia: 3.0e-4}
  - {name: fr, radius: 0.0508, distance: 0.26, theta: -135, alpha: -45, inertia: 3.0e-4}
