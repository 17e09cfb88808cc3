# Mixed wheel set in the general dialect: two mecanum wheels in front, two omni wheels
# behind rolling sideways. position = contact point [x, y] in the body frame (m),
# direction = rolling direction from body x, roller = roller angle (0 for omni wheels).
name: mixed
model: general
angle_unit: deg
mass: 18.0
inertia: 0.41
rolling_resistance: 0.0018
gravity: 9.81
wheels:
  - {name: mec_left,   radius: 0.05, position: [0.22, 0.18],   direction: 0,  roller: -45, inertia: 3.5e-4}
  - {name: mec_right,  radius: 0.05, position: [0.22, -0.18],  direction: 0,  roller: 45,  inertia: 3.5e-4}
  - {name: omni_left,  radius: 0.04, position: [-0.24, 0.16],  direction: 90,             inertia: 2.0e-4}
  - {name: omni_right, radius: 0.04, position: [-0.24, -0.16], direction: 90,             inertia: 2.0e-4}
