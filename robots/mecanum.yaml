# Four-wheel mecanum cart, top rollers in the usual "X" seen from above (the floor rollers,
# which delta describes, form an O). Roller dialect: alpha = ∠(body x, R_i) to the contact point,
# delta = ∠(wheel tangent, roller axis). Half wheelbase 0.20 m, half track 0.17 m.
name: mecanum
model: roller
angle_unit: deg
mass: 22.0
rolling_resistance: 0.002  # m, mecanum rollers on concrete
wheels:
  - {name: fl, radius: 0.0485, distance: 0.262488, alpha: 40.364536,   delta: -45, inertia: 4.0e-4}
  - {name: fr, radius: 0.0485, distance: 0.262488, alpha: -40.364536,  delta: 45,  inertia: 4.0e-4}
  - {name: rl, radius: 0.0485, distance: 0.262488, alpha: 139.635464,  delta: 45,  inertia: 4.0e-4}
  - {name: rr, radius: 0.0485, distance: 0.262488, alpha: -139.635464, delta: -45, inertia: 4.0e-4}
