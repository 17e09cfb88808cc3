# An FTC mecanum base described as its builders measure it: the standard base, rollers in an X
# seen from above, wheels fl, fr, rl, rr. Same kinematics as ros2_controllers'
# mecanum_drive_controller and WPILib's MecanumDriveKinematics with the wheels at
# (±wheelbase/2, ±track/2). goBILDA 96 mm mecanum wheels on 312 rpm gear motors.
name: ftc_mecanum
model: mecanum
wheelbase: 0.336   # m, front to rear axle
track: 0.384       # m, left to right contact points
radius: 0.048      # m
mass: 12.5         # kg
rolling_resistance: 0.002
wheels:
  - {max_speed: 32.6, max_torque: 2.3}
  - {max_speed: 32.6, max_torque: 2.3}
  - {max_speed: 32.6, max_torque: 2.3}
  - {max_speed: 32.6, max_torque: 2.3}
