"""PathPlanner's own timing of the shipped example path, as a Choreo trajectory: the `.traj`
example of the README's "From PathPlanner or Choreo to a mecanum robot" (issue 22).
Optional; never run by CI.

    /work/peers/.venv/bin/python scripts/planner_examples.py

PathPlannerLib (robotpy-pathplannerlib 2026.1.2 on robotpy-wpimath 2026.2.2) times
trajectories/frc_mecanum_example.path for robots/mecanum_frc.yaml the only way it can: as
four swerve modules (54 kg, the robot file's default inertia ½·M·max R² = 3.72938 kg·m²,
NEOs through 10.71:1, 40 A, 6-inch wheels with μ = 1.0, modules at the wheels, the top speed
at the NEO's free speed, 12 V nominal). Its trajectory is written as a Choreo v3 `.traj`
(trajectories/frc_mecanum_example.traj) sampled every 20 ms as a robot follows it
(PathPlannerTrajectory.sample) and at its end:
- t, x, y, heading from a C2 cubic spline in time through PathPlannerLib's own states (its
  points on the path, at its times; at its end states' speeds), vx, vy, omega and ax, ay, alpha
  its derivatives (field frame, SI): PathPlannerLib's own sampling is linear between states,
  a kink at each, and it keeps no chassis acceleration;
- fx, fy: each module's force in the field frame (PathPlannerLib's robot-relative
  feedforward forces, rotated by the heading), modules FL, FR, BL, BR;
- every number rounded to 1e-5, as Choreo writes them.
The waypoints are the times PathPlannerLib's states reach each waypoint; no splits.
It prints PathPlannerLib's duration.
"""
import json
import math
import os
import sys
import tempfile
from importlib.metadata import version

import numpy as np
import pathplannerlib.path as pplpath
from pathplannerlib.config import ModuleConfig, RobotConfig
from pathplannerlib.path import PathPlannerPath
from scipy.interpolate import CubicSpline
from wpimath.geometry import Translation2d
from wpimath.system.plant import DCMotor

EXPECTED = {"robotpy-pathplannerlib": "2026.1.2", "robotpy-wpimath": "2026.2.2"}
for pkg, want in EXPECTED.items():
    if version(pkg) != want:
        sys.exit(f"{pkg} is {version(pkg)}; the example was made with {want}")

root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
name = "frc_mecanum_example"

# robots/mecanum_frc.yaml as PathPlanner's swerve model.
neo = DCMotor.NEO(1).withReduction(10.71)
radius = 0.0762
free_speed = neo.freeSpeed * radius  # m/s at 12 V
config = RobotConfig(
    54.0, 0.5 * 54.0 * 0.371652**2,
    ModuleConfig(radius, free_speed, 1.0, neo, 40.0, 1),
    [Translation2d(0.275, 0.25), Translation2d(0.275, -0.25), Translation2d(-0.275, 0.25),
     Translation2d(-0.275, -0.25)])

with tempfile.TemporaryDirectory() as deploy:
    os.makedirs(os.path.join(deploy, "pathplanner", "paths"))
    with open(os.path.join(root, "trajectories", name + ".path")) as f:
        text = f.read()
    with open(os.path.join(deploy, "pathplanner", "paths", name + ".path"), "w") as f:
        f.write(text)
    pplpath.getDeployDirectory = lambda: deploy
    PathPlannerPath.clearPathCache()
    path = PathPlannerPath.fromPathFile(name)
    traj = path.getIdealTrajectory(config)
# PathPlannerLib's own states lie on the path's Bézier curves at its own times, but it
# interpolates linearly between them (PathPlannerTrajectory.sample), which puts a kink in
# the path at every state. A Choreo trajectory is smooth, so the example is a C2 cubic spline
# in time through the states (moving at the ends as its end states do), sampled every 20 ms and
# at the end, with its own derivatives as the velocities and accelerations.
own = traj.getStates()
# States at one time (a zero-length step) are one point of the spline.
own = [s for i, s in enumerate(own) if i == 0 or s.timeSeconds > own[i - 1].timeSeconds]
t_own = np.array([s.timeSeconds for s in own])
heading_own, last = [], None
for s in own:
    h = s.pose.rotation().radians()
    if last is not None:
        h += 2 * math.pi * round((last - h) / (2 * math.pi))
    heading_own.append(h)
    last = h
# The ends move as PathPlannerLib's end states do (the path's start and goal speeds).
ends = [(s.fieldSpeeds.vx, s.fieldSpeeds.vy, s.fieldSpeeds.omega) for s in (own[0], own[-1])]
splines = [CubicSpline(t_own, np.array(values), bc_type=((1, ends[0][c]), (1, ends[1][c])))
           for c, values in enumerate(([s.pose.X() for s in own], [s.pose.Y() for s in own],
                                       heading_own))]
total = float(t_own[-1])
steps = math.floor(total / 0.02 + 1e-9)
times = [k * 0.02 for k in range(steps + 1)] + ([total] if total - steps * 0.02 > 1e-6 else [])


def r5(v):
    return round(float(v), 5) + 0.0  # no -0.0


samples = []
for tk in times:
    x, y, h = (float(sp(tk)) for sp in splines)
    v = [float(sp(tk, 1)) for sp in splines]
    a = [float(sp(tk, 2)) for sp in splines]
    # PathPlannerLib's module forces at the same time, rotated into the field frame.
    state = traj.sample(tk)
    ff = state.feedforwards
    c, sn = math.cos(h), math.sin(h)
    fx, fy = [], []
    for m in range(4):
        rx = ff.robotRelativeForcesXNewtons[m] if ff else 0.0
        ry = ff.robotRelativeForcesYNewtons[m] if ff else 0.0
        fx.append(r5(c * rx - sn * ry))
        fy.append(r5(sn * rx + c * ry))
    samples.append({
        "t": r5(tk), "x": r5(x), "y": r5(y), "heading": r5(h),
        "vx": r5(v[0]), "vy": r5(v[1]), "omega": r5(v[2]),
        "ax": r5(a[0]), "ay": r5(a[1]), "alpha": r5(a[2]),
        "fx": fx, "fy": fy,
    })

# The time each waypoint is reached: the first of PathPlannerLib's own states at or past its
# waypoint position.
waypoints = []
count = round(own[-1].waypointRelativePos) + 1
for w in range(count):
    i = next(i for i, p in enumerate(own) if p.waypointRelativePos >= w - 1e-9)
    waypoints.append(r5(own[i].timeSeconds))

doc = {
    "name": name,
    "version": 3,
    "snapshot": {"waypoints": [], "constraints": [], "targetDt": 0.05},
    "params": {"waypoints": [], "constraints": [], "targetDt": {"exp": "0.05 s", "val": 0.05}},
    "trajectory": {
        "config": None,
        "sampleType": "Swerve",
        "waypoints": waypoints,
        "samples": samples,
        "splits": [0],
    },
    "events": [],
}
out = os.path.join(root, "trajectories", name + ".traj")
with open(out, "w") as f:
    f.write("{\n")
    f.write(f' "name": {json.dumps(name)},\n "version": 3,\n')
    f.write(f' "snapshot": {json.dumps(doc["snapshot"])},\n')
    f.write(f' "params": {json.dumps(doc["params"])},\n')
    f.write(' "trajectory": {\n  "config": null,\n  "sampleType": "Swerve",\n')
    f.write(f'  "waypoints": {json.dumps(waypoints)},\n  "samples": [\n')
    f.write(",\n".join("   " + json.dumps(s) for s in samples))
    f.write('\n  ],\n  "splits": [0]\n },\n "events": []\n}\n')
print(f"{out}: PathPlannerLib's timing, {len(samples)} samples, {total:.4f} s, "
      f"waypoints at {waypoints}")
