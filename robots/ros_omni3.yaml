# Three omni wheels on a ring, as ros2_controllers' omni_wheel_drive_controller describes
# them: wheel_offset is the first wheel's angle from +x, the others follow counter-clockwise
# every 360°/wheel_count, each rolling clockwise along the ring (r·ω_i = sin θ_i·vx −
# cos θ_i·vy − R·ω). The controller's parameters carry over unchanged (radians).
name: ros_omni3
model: omni_ring
wheel_count: 3
robot_radius: 0.18   # m, centre to contact points
wheel_offset: 0.0    # rad
radius: 0.05         # m
mass: 6.0
