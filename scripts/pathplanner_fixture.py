"""PathPlannerLib's own points for a few `.path` files: the fixture `src/planner/pathplanner`'s
tests compare the Rust reader with (issue 22). Optional; never run by CI.

    /work/peers/.venv/bin/python scripts/pathplanner_fixture.py

Reference: robotpy-pathplannerlib 2026.1.2 (plain Python: `pathplannerlib/path.py`,
`trajectory.py`) on robotpy-wpimath 2026.2.2, Python 3.11; the versions in use are checked
below and written into every fixture's header.

It writes, under tests/data/pathplanner/, for each case NAME:
- NAME.path, a version 2025.0 path file as the PathPlanner GUI writes them;
- NAME.csv, PathPlannerLib's reading of it: `PathPlannerPath.fromPathFile(NAME)`'s
  `getAllPathPoints()` (x, y, distanceAlongPath, waypointRelativePos, the point's
  constraints, SI with angles in rad as PathPlannerLib holds them) and the robot rotation of
  the same point in the ideal trajectory (`getIdealTrajectory(config)`, whose states are the
  points one for one; the rotation, rad, wrapped as wpimath's Rotation2d gives it).
- NAME.upstream.csv, the same columns from PathPlannerLib's Java code (the code robots run;
  the Python port differs from it in two places, see src/planner/pathplanner/sample.rs): its
  createPath and generateStates' rotation copied into scripts/pathplanner_upstream/Upstream.java
  with the WPILib geometry it uses, run by `java` (OpenJDK 17) when there is one.
It also writes trajectories/frc_mecanum_example.path (the shipped example) and its fixtures
tests/data/pathplanner/frc_mecanum_example.csv and .upstream.csv.

Floats are written with repr(), which round-trips exactly. The robot config only matters to the
trajectory's timing, never to its rotations (they depend on the points alone); it is a 54 kg
base with NEOs through 10.71:1, 40 A, wheel friction 1.0.
"""
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
from importlib.metadata import version

import pathplannerlib.path as pplpath
from pathplannerlib.config import ModuleConfig, RobotConfig
from pathplannerlib.path import PathPlannerPath
from wpimath.geometry import Translation2d
from wpimath.system.plant import DCMotor

EXPECTED = {"robotpy-pathplannerlib": "2026.1.2", "robotpy-wpimath": "2026.2.2"}
for pkg, want in EXPECTED.items():
    got = version(pkg)
    if got != want:
        sys.exit(f"{pkg} is {got}; this fixture was made with {want}")

root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
out_dir = os.path.join(root, "tests", "data", "pathplanner")


def pt(x, y):
    return {"x": x, "y": y}


def constraints(v=3.0, a=3.0, w=540.0, alpha=720.0, volts=12.0, unlimited=False):
    return {"maxVelocity": v, "maxAcceleration": a, "maxAngularVelocity": w,
            "maxAngularAcceleration": alpha, "nominalVoltage": volts, "unlimited": unlimited}


def path_file(waypoints, start=(0.0, 0.0), goal=(0.0, 0.0), targets=(), zones=(), towards=(),
              glob=None):
    """A .path document. `waypoints` are (prev, anchor, next) with None at the ends; `start` and
    `goal` are (velocity m/s, rotation deg); `targets` (pos, deg); `zones` (min, max,
    constraints); `towards` (x, y, min, max, offset deg)."""
    return {
        "version": "2025.0",
        "waypoints": [
            {"anchor": pt(*a), "prevControl": None if p is None else pt(*p),
             "nextControl": None if n is None else pt(*n), "isLocked": False, "linkedName": None}
            for (p, a, n) in waypoints
        ],
        "rotationTargets": [{"waypointRelativePos": p, "rotationDegrees": d} for p, d in targets],
        "constraintZones": [
            {"name": f"Zone {i}", "minWaypointRelativePos": lo, "maxWaypointRelativePos": hi,
             "constraints": c}
            for i, (lo, hi, c) in enumerate(zones)
        ],
        "pointTowardsZones": [
            {"fieldPosition": pt(x, y), "rotationOffset": off, "minWaypointRelativePos": lo,
             "maxWaypointRelativePos": hi, "name": f"Point {i}"}
            for i, (x, y, lo, hi, off) in enumerate(towards)
        ],
        "eventMarkers": [],
        "globalConstraints": glob if glob is not None else constraints(),
        "goalEndState": {"velocity": goal[0], "rotation": goal[1]},
        "reversed": False,
        "folder": None,
        "idealStartingState": {"velocity": start[0], "rotation": start[1]},
        "useDefaultConstraints": False,
    }


CASES = {
    # A straight line, controls a third of the way in; moving at both ends.
    "straight": path_file(
        [(None, (1.0, 1.0), (2.5, 1.0)), ((3.5, 1.0), (5.0, 1.0), None)],
        start=(1.0, 0.0), goal=(0.5, 0.0)),
    # An S through four waypoints, turning a quarter on the way.
    "s_curve": path_file(
        [(None, (1.5, 2.0), (2.5, 2.0)),
         ((2.6, 2.4), (3.5, 3.5), (4.4, 4.6)),
         ((5.0, 4.8), (6.0, 4.5), (7.0, 4.2)),
         ((7.5, 2.5), (8.5, 2.5), None)],
        start=(0.0, 0.0), goal=(0.0, 90.0), targets=[(1.5, 45.0)]),
    # Rotation targets: one between points, one on a waypoint, a half turn the short way
    # being ambiguous (90 to -90), and a goal across the ±180 seam.
    "rotation_targets": path_file(
        [(None, (2.0, 6.0), (3.0, 6.5)),
         ((4.0, 7.0), (5.0, 6.0), (6.0, 5.0)),
         ((7.0, 4.0), (8.0, 4.5), None)],
        start=(0.0, 90.0), goal=(0.0, 170.0),
        targets=[(0.37, -90.0), (1.0, -170.0), (1.62, 120.0)]),
    # Facing a field point (the speaker) from 0.3 to 1.4, and backwards (offset 180) later.
    "point_towards": path_file(
        [(None, (7.0, 1.0), (6.0, 2.0)),
         ((5.5, 3.0), (4.5, 4.0), (3.5, 5.0)),
         ((3.0, 6.0), (2.0, 6.5), None)],
        start=(0.0, 0.0), goal=(0.0, -45.0),
        towards=[(0.0, 5.55, 0.3, 1.4, 0.0), (8.0, 8.0, 1.6, 1.9, 180.0)]),
    # Constraint zones: a slow one, one overlapping it (the first in the file wins), an
    # unlimited one; the global constraints unlimited too; a fast start.
    "constraint_zones": path_file(
        [(None, (1.0, 4.0), (3.0, 4.0)),
         ((4.0, 4.0), (5.0, 5.0), (6.0, 6.0)),
         ((7.0, 6.0), (9.0, 6.0), None)],
        start=(2.0, 0.0), goal=(1.0, 0.0),
        zones=[(0.4, 0.9, constraints(1.0, 1.5, 90.0, 180.0, 11.0)),
               (0.8, 1.5, constraints(2.0, 2.5, 180.0, 360.0, 12.5)),
               (1.6, 2.0, constraints(4.0, 4.0, 720.0, 1440.0, 12.0, unlimited=True))],
        glob=constraints(4.5, 3.5, 600.0, 800.0, 12.0, unlimited=True)),
    # Control points equal to their anchors (a degenerate Bézier end at the start and at a
    # middle waypoint) and a sharp corner where PathPlannerLib adds points.
    "degenerate_controls": path_file(
        [(None, (1.0, 1.0), (1.0, 1.0)),
         ((3.0, 1.0), (3.0, 1.0), (3.05, 1.2)),
         ((2.0, 2.0), (3.0, 3.0), (3.0, 3.0)),
         ((4.0, 3.0), (5.0, 3.0), None)],
        start=(0.0, -30.0), goal=(0.0, 200.0), targets=[(2.5, 0.0)]),
    # One long segment, the step longer than the spacing.
    "long_line": path_file(
        [(None, (0.5, 0.5), (6.0, 0.5)), ((10.5, 0.5), (16.0, 0.5), None)],
        start=(0.0, 180.0), goal=(0.0, -180.0)),
}

# The shipped example: an FRC mecanum robot leaving the blue alliance's starting line,
# curving past the reef-like middle to a pickup near the right-hand station, turning to
# face it, with a slow zone on the approach. Field 16.54 m x 8.07 m.
EXAMPLE = path_file(
    [(None, (7.6, 6.2), (6.6, 6.4)),
     ((6.4, 7.0), (5.2, 6.9), (4.0, 6.8)),
     ((3.8, 6.1), (3.0, 6.0), (2.3, 5.9)),
     ((1.9, 6.45), (1.3, 7.0), None)],
    start=(0.0, 180.0), goal=(0.0, -54.0),
    targets=[(1.0, 150.0), (2.0, 60.0)],
    zones=[(2.6, 3.0, constraints(1.5, 2.0, 360.0, 540.0, 12.0))],
    glob=constraints(4.0, 3.0, 540.0, 720.0, 12.0))

config = RobotConfig(
    54.0, 5.0,
    ModuleConfig(0.0762, 4.5, 1.0, DCMotor.NEO(1).withReduction(10.71), 40.0, 1),
    [Translation2d(0.28, 0.28), Translation2d(0.28, -0.28), Translation2d(-0.28, 0.28),
     Translation2d(-0.28, -0.28)])

HEADER = ["x", "y", "rotation_rad", "distance", "waypoint_pos", "max_velocity",
          "max_acceleration", "max_angular_velocity", "max_angular_acceleration",
          "nominal_voltage", "unlimited"]


def fixture(name, doc, path_out):
    with open(path_out, "w") as f:
        json.dump(doc, f, indent=2)
        f.write("\n")
    with tempfile.TemporaryDirectory() as deploy:
        os.makedirs(os.path.join(deploy, "pathplanner", "paths"))
        with open(os.path.join(deploy, "pathplanner", "paths", name + ".path"), "w") as f:
            json.dump(doc, f)
        # fromPathFile reads <deploy>/pathplanner/paths/NAME.path.
        pplpath.getDeployDirectory = lambda: deploy
        PathPlannerPath.clearPathCache()
        path = PathPlannerPath.fromPathFile(name)
    points = path.getAllPathPoints()
    states = path.getIdealTrajectory(config).getStates()
    assert len(states) == len(points), name
    rows = []
    for p, s in zip(points, states):
        assert s.pose.translation() == p.position, name
        c = p.constraints
        rows.append([p.position.x, p.position.y, s.pose.rotation().radians(), p.distanceAlongPath,
                     p.waypointRelativePos, c.maxVelocityMps, c.maxAccelerationMpsSq,
                     c.maxAngularVelocityRps, c.maxAngularAccelerationRpsSq, c.nominalVoltage,
                     int(c.unlimited)])
    with open(os.path.join(out_dir, name + ".csv"), "w") as f:
        f.write("# PathPlannerLib %s (robotpy-wpimath %s): getAllPathPoints() of %s.path and "
                "the ideal trajectory's rotation\n"
                % (EXPECTED["robotpy-pathplannerlib"], EXPECTED["robotpy-wpimath"], name))
        f.write(",".join(HEADER) + "\n")
        for r in rows:
            f.write(",".join(repr(float(v)) if i < 10 else str(v) for i, v in enumerate(r)) + "\n")
    upstream(name, doc)
    print(f"{name}: {len(rows)} points, {points[-1].distanceAlongPath:.3f} m, ends at "
          f"({points[-1].position.x:.4f}, {points[-1].position.y:.4f})")


def upstream(name, doc):
    """NAME.upstream.csv from the Java harness, if java is on the PATH."""
    java = shutil.which("java")
    if java is None:
        print("no java: upstream fixtures not made", file=sys.stderr)
        return
    nan = float("nan")

    def c(j):
        return [j["maxVelocity"], j["maxAcceleration"], j["maxAngularVelocity"],
                j["maxAngularAcceleration"], j["nominalVoltage"], int(j["unlimited"])]

    lines = [["W", len(doc["waypoints"])]]
    for w in doc["waypoints"]:
        prev, nxt = w["prevControl"] or {"x": nan, "y": nan}, w["nextControl"] or {"x": nan, "y": nan}
        lines.append([w["anchor"]["x"], w["anchor"]["y"], prev["x"], prev["y"], nxt["x"], nxt["y"]])
    lines.append(["T", len(doc["rotationTargets"])])
    lines += [[t["waypointRelativePos"], t["rotationDegrees"]] for t in doc["rotationTargets"]]
    lines.append(["Z", len(doc["constraintZones"])])
    lines += [[z["minWaypointRelativePos"], z["maxWaypointRelativePos"]] + c(z["constraints"])
              for z in doc["constraintZones"]]
    lines.append(["P", len(doc["pointTowardsZones"])])
    lines += [[z["fieldPosition"]["x"], z["fieldPosition"]["y"], z["minWaypointRelativePos"],
               z["maxWaypointRelativePos"], z["rotationOffset"]] for z in doc["pointTowardsZones"]]
    lines.append(["G"] + c(doc["globalConstraints"]))
    lines.append(["S", doc["idealStartingState"]["rotation"], doc["goalEndState"]["rotation"]])
    text = "\n".join(" ".join(v if isinstance(v, str) else repr(float(v)) if not isinstance(v, int)
                               else str(v) for v in line) for line in lines) + "\n"
    with tempfile.NamedTemporaryFile("w", suffix=".txt", delete=False) as f:
        f.write(text)
    try:
        harness = os.path.join(root, "scripts", "pathplanner_upstream", "Upstream.java")
        out = subprocess.run([java, harness, f.name], check=True, capture_output=True,
                             text=True).stdout
    finally:
        os.unlink(f.name)
    jv = subprocess.run([java, "-version"], capture_output=True, text=True).stderr.splitlines()[0]
    with open(os.path.join(out_dir, name + ".upstream.csv"), "w") as f:
        f.write("# PathPlannerLib 2026.1 Java (scripts/pathplanner_upstream/Upstream.java, %s): "
                "the points and rotations of %s.path\n" % (jv, name))
        f.write(",".join(HEADER) + "\n")
        f.write(out.replace("Infinity", "inf"))


os.makedirs(out_dir, exist_ok=True)
for name, doc in CASES.items():
    fixture(name, doc, os.path.join(out_dir, name + ".path"))
fixture("frc_mecanum_example", EXAMPLE,
        os.path.join(root, "trajectories", "frc_mecanum_example.path"))
