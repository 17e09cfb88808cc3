"""A WPILib data log of a mecanum robot, written by WPILib's own writer: the fixture the
`.wpilog` reader's tests read (issue 23, item 4). Optional; never run by CI.

    /work/peers/.venv/bin/python scripts/wpilog_fixture.py

Reference: robotpy-wpiutil 2026.2.2 (`wpiutil.DataLogWriter`, its typed log entries, its
struct schemas and packing) and robotpy-wpimath 2026.2.2 (`MecanumDriveKinematics`,
`MecanumDriveOdometry`, the geometry structs), Python 3.11; the versions in use are checked
below and written into the log's extra header.

The robot is robots/mecanum_frc.yaml: wheels of radius 0.0762 m at (±0.275, ±0.25) m from
the frame centre, front left at (+, +), the rollers at ±45° as WPILib's mecanum kinematics has
them (our `roller` model's deltas -45, 45, 45, -45 for fl, fr, rl, rr give the same wheel
speeds: checked by hand against `omnidrive convert`, see the note in the report of issue 23).
It drives a smooth 4 s path (a quintic smoothstep s(t) from rest to rest: x = 2 s, y =
0.6 sin(π s), φ = π/2 s); the wheel speeds are WPILib's inverse kinematics of the body twist,
their angles integrated finely (trapezoid, 50 µs).

It writes tests/data/logs/mecanum.wpilog, with the entries at different rates and offsets so
that interpolation matters, and one entry's records out of time order:
- /Drive/FL/Position … /Drive/RR/Position (double, the wheel's angle in rad, what our
  `pos_<w>` columns hold), 100 Hz from t0 = 1 s;
- /Drive/Positions (double[], the four angles fl, fr, rl, rr in rad), 100 Hz;
- /Drive/FL/Ticks (int64, the front-left encoder's counts at 2048 per wheel turn), 100 Hz;
- /Gyro/Yaw (double, rad, counter-clockwise), 200 Hz from t0 + 2.5 ms, every 40th pair of
  records written in swapped order;
- /Gyro/Connected (boolean), a few records;
- /PDH/Voltage (float, V), 50 Hz;
- /DS/Enabled (boolean), finished at t0 + 2 s and started again at t0 + 2.5 s;
- /Odometry/Robot (struct:Pose2d), WPILib's MecanumDriveOdometry of the logged wheel
  distances and gyro, 50 Hz from t0 + 1 ms;
- /Drive/WheelPositions (struct:MecanumDriveWheelPositions, metres, as WPILib has them: the
  wheel's angle times its radius), /Drive/WheelSpeeds (struct:MecanumDriveWheelSpeeds, m/s)
  and /Drive/ChassisSpeeds (struct:ChassisSpeeds, the body twist), 50 Hz.
robotpy-wpiutil 2026.2.2's StructLogEntry refuses every type ("ValueError: Object is closed",
from its bindings' WPyStructInfo), so the struct entries are written as WPILib's C++
StructLogEntry writes them: `addStructSchema(T)` (the `/.schema/struct:…` entries, nested
ones first), a raw entry of type `struct:T`, each value packed by `wpistruct.pack`.
robotpy-wpimath 2026.2.2 gives MecanumDriveWheelPositions no struct of its own, so the script
declares it with wpiutil's `make_wpistruct` under WPILib's name and with WPILib's schema
(`double front_left;double front_right;double rear_left;double rear_right`, as
MecanumDriveWheelPositionsStruct.java has it; wpiutil writes it with a space after each `;`).

And tests/data/logs/mecanum.expected.json: what was logged, from the Python side (every
entry's name, type, record count, first and last timestamp in µs; every record's timestamp
and value, in write order, struct fields by path), which the Rust tests compare against.
Floats are written by json with repr(), which round-trips exactly (the float entry's values
as the float32 they were stored as).
"""
import dataclasses
import json
import math
import os
import struct
import sys
from importlib.metadata import version

import wpiutil
import wpiutil.log as wlog
import wpiutil.wpistruct as wstruct
from wpimath.geometry import Pose2d, Rotation2d, Translation2d
from wpimath.kinematics import (
    ChassisSpeeds,
    MecanumDriveKinematics,
    MecanumDriveOdometry,
    MecanumDriveWheelSpeeds,
)
from wpimath.kinematics import MecanumDriveWheelPositions as WpiPositions

VERSIONS = {"robotpy-wpiutil": "2026.2.2", "robotpy-wpimath": "2026.2.2"}
for package, wanted in VERSIONS.items():
    if version(package) != wanted:
        sys.exit(f"{package} {version(package)} installed, the fixture was made with {wanted}")

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
OUT = os.path.join(ROOT, "tests", "data", "logs")

RADIUS = 0.0762  # m, robots/mecanum_frc.yaml
HALF_BASE, HALF_TRACK = 0.275, 0.25  # m: the frame is 0.55 m × 0.50 m
DURATION = 4.0  # s
T0 = 1_000_000  # µs: records start 1 s after the robot program
COUNTS_PER_TURN = 2048


@wstruct.make_wpistruct(name="MecanumDriveWheelPositions")
@dataclasses.dataclass
class MecanumDriveWheelPositions:
    """WPILib's struct of that name (its schema, field for field)."""

    front_left: wstruct.double  # a plain `float` would be a float32
    front_right: wstruct.double
    rear_left: wstruct.double
    rear_right: wstruct.double


WPILIB_SCHEMA = "double front_left;double front_right;double rear_left;double rear_right"
# wpiutil writes a space after each `;`: the same schema.
assert wstruct.getSchema(MecanumDriveWheelPositions).replace("; ", ";") == WPILIB_SCHEMA


def path(t):
    """The pose (x, y, φ) and its world velocity at t seconds."""
    u = min(max(t / DURATION, 0.0), 1.0)
    s = u**3 * (10 - 15 * u + 6 * u * u)
    ds = 30 * u * u * (1 - u) ** 2 / DURATION
    pose = (2.0 * s, 0.6 * math.sin(math.pi * s), math.pi / 2 * s)
    vel = (2.0 * ds, 0.6 * math.pi * math.cos(math.pi * s) * ds, math.pi / 2 * ds)
    return pose, vel


KINEMATICS = MecanumDriveKinematics(
    Translation2d(HALF_BASE, HALF_TRACK),
    Translation2d(HALF_BASE, -HALF_TRACK),
    Translation2d(-HALF_BASE, HALF_TRACK),
    Translation2d(-HALF_BASE, -HALF_TRACK),
)


def body_twist(t):
    """WPILib's ChassisSpeeds (robot-relative) of the path at t."""
    (_, _, phi), (dx, dy, dphi) = path(t)
    c, s = math.cos(phi), math.sin(phi)
    return ChassisSpeeds(c * dx + s * dy, -s * dx + c * dy, dphi)


def wheel_rates(t):
    """The wheels' angular speeds (rad/s) fl, fr, rl, rr at t, by WPILib's kinematics."""
    w = KINEMATICS.toWheelSpeeds(body_twist(t))
    return [v / RADIUS for v in (w.frontLeft, w.frontRight, w.rearLeft, w.rearRight)]


def wheel_angles(times_us):
    """The wheels' angles (rad) at each of `times_us` (sorted), integrated from 0 at t0."""
    step = 50e-6
    angles, out = [0.0] * 4, {}
    t, rates = 0.0, wheel_rates(0.0)
    for target in times_us:
        end = (target - T0) / 1e6
        while t < end - 1e-12:
            h = min(step, end - t)
            nxt = wheel_rates(t + h)
            angles = [a + h * (r0 + r1) / 2 for a, r0, r1 in zip(angles, rates, nxt)]
            t, rates = t + h, nxt
        out[target] = list(angles)
    return out


class Log:
    """The data log and, beside it, what was logged (the expected sidecar)."""

    def __init__(self, filename):
        header = "omnidrive fixture; " + ", ".join(f"{k} {v}" for k, v in VERSIONS.items())
        self.writer = wpiutil.DataLogWriter(filename, header)
        self.entries = {}
        self.values = {}

    def entry(self, cls, name, kind, start=T0):
        e = cls(self.writer, name, start)
        self.entries.setdefault(name, {"name": name, "type": kind, "times": []})
        return e

    def struct_entry(self, name, cls):
        """What WPILib's StructLogEntry does: the schema, then a raw entry of its type."""
        self.writer.addStructSchema(cls, T0)
        kind = "struct:" + wstruct.getTypeName(cls)
        e = wlog.RawLogEntry(self.writer, name, "", kind, T0)
        self.entries.setdefault(name, {"name": name, "type": kind, "times": []})
        return e

    def append(self, entry, name, value, t_us, fields):
        if isinstance(entry, wlog.RawLogEntry):
            value = wstruct.pack(value)
        entry.append(value, t_us)
        self.entries[name]["times"].append(t_us)
        for field, v in fields.items():
            self.values.setdefault(name + field, []).append([t_us, v])

    def close(self):
        self.writer.flush()
        self.writer.stop()
        entries = [
            {
                "name": e["name"],
                "type": e["type"],
                "count": len(e["times"]),
                "first_us": min(e["times"]),
                "last_us": max(e["times"]),
            }
            for e in self.entries.values()
        ]
        return {"entries": entries, "values": self.values}


def f32(v):
    return struct.unpack("<f", struct.pack("<f", v))[0]


def main():
    os.makedirs(OUT, exist_ok=True)
    filename = os.path.join(OUT, "mecanum.wpilog")
    log = Log(filename)
    wheels = ["FL", "FR", "RL", "RR"]
    pos = [log.entry(wlog.DoubleLogEntry, f"/Drive/{w}/Position", "double") for w in wheels]
    positions = log.entry(wlog.DoubleArrayLogEntry, "/Drive/Positions", "double[]")
    ticks = log.entry(wlog.IntegerLogEntry, "/Drive/FL/Ticks", "int64")
    yaw = log.entry(wlog.DoubleLogEntry, "/Gyro/Yaw", "double")
    connected = log.entry(wlog.BooleanLogEntry, "/Gyro/Connected", "boolean")
    volts = log.entry(wlog.FloatLogEntry, "/PDH/Voltage", "float")
    enabled = log.entry(wlog.BooleanLogEntry, "/DS/Enabled", "boolean")
    robot = log.struct_entry("/Odometry/Robot", Pose2d)
    wheel_pos = log.struct_entry("/Drive/WheelPositions", MecanumDriveWheelPositions)
    wheel_speeds = log.struct_entry("/Drive/WheelSpeeds", MecanumDriveWheelSpeeds)
    chassis = log.struct_entry("/Drive/ChassisSpeeds", ChassisSpeeds)

    ms = 1000
    enc_times = [T0 + 10 * ms * k for k in range(401)]
    gyro_times = [T0 + 2500 + 5 * ms * k for k in range(800)]
    slow_times = [T0 + ms + 20 * ms * k for k in range(200)]
    angles = wheel_angles(sorted(set(enc_times) | set(slow_times)))

    log.append(connected, "/Gyro/Connected", True, T0, {"": 1.0})
    log.append(enabled, "/DS/Enabled", True, T0, {"": 1.0})
    for k, t in enumerate(enc_times):
        a = angles[t]
        for w, e, v in zip(wheels, pos, a):
            log.append(e, f"/Drive/{w}/Position", v, t, {"": v})
        log.append(positions, "/Drive/Positions", a, t, {f"[{i}]": v for i, v in enumerate(a)})
        n = round(a[0] / (2 * math.pi) * COUNTS_PER_TURN)
        log.append(ticks, "/Drive/FL/Ticks", n, t, {"": float(n)})
        if t == T0 + 2_000_000:
            enabled.finish(t)
        if t == T0 + 2_500_000:
            enabled = log.entry(wlog.BooleanLogEntry, "/DS/Enabled", "boolean", t)
            log.append(enabled, "/DS/Enabled", True, t, {"": 1.0})
    # The gyro: every 40th pair written the other way round (a logger's two threads).
    order = list(range(len(gyro_times)))
    for k in range(0, len(order) - 1, 40):
        order[k], order[k + 1] = order[k + 1], order[k]
    for k in order:
        t = gyro_times[k]
        phi = path((t - T0) / 1e6)[0][2]
        log.append(yaw, "/Gyro/Yaw", phi, t, {"": phi})
    log.append(connected, "/Gyro/Connected", False, T0 + 3_000_000, {"": 0.0})
    log.append(connected, "/Gyro/Connected", True, T0 + 3_100_000, {"": 1.0})

    odometry = MecanumDriveOdometry(KINEMATICS, Rotation2d(0.0), WpiPositions())
    for t in slow_times:
        secs = (t - T0) / 1e6
        a = angles[t]
        metres = [v * RADIUS for v in a]
        phi = path(secs)[0][2]
        wpi = WpiPositions()
        wpi.frontLeft, wpi.frontRight, wpi.rearLeft, wpi.rearRight = metres
        pose = odometry.update(Rotation2d(phi), wpi)
        log.append(
            robot,
            "/Odometry/Robot",
            pose,
            t,
            {
                ".translation.x": pose.X(),
                ".translation.y": pose.Y(),
                ".rotation.value": pose.rotation().radians(),
            },
        )
        mp = MecanumDriveWheelPositions(*metres)
        names = ["front_left", "front_right", "rear_left", "rear_right"]
        log.append(
            wheel_pos, "/Drive/WheelPositions", mp, t, {f".{n}": v for n, v in zip(names, metres)}
        )
        tw = body_twist(secs)
        ws = KINEMATICS.toWheelSpeeds(tw)
        speeds = [ws.frontLeft, ws.frontRight, ws.rearLeft, ws.rearRight]
        log.append(
            wheel_speeds, "/Drive/WheelSpeeds", ws, t, {f".{n}": v for n, v in zip(names, speeds)}
        )
        log.append(
            chassis,
            "/Drive/ChassisSpeeds",
            tw,
            t,
            {".vx": tw.vx, ".vy": tw.vy, ".omega": tw.omega},
        )
        v = 12.6 - 0.4 * math.sin(math.pi * secs / DURATION)
        log.append(volts, "/PDH/Voltage", v, t, {"": f32(v)})

    expected = log.close()
    with open(os.path.join(OUT, "mecanum.expected.json"), "w") as f:
        # One line per entry and per series of values: small, and readable in a diff.
        tight = {"separators": (",", ":")}
        f.write('{"entries":[\n')
        f.write(",\n".join(json.dumps(e, **tight) for e in expected["entries"]))
        f.write('\n],\n"values":{\n')
        f.write(
            ",\n".join(
                f"{json.dumps(k)}:{json.dumps(v, **tight)}" for k, v in expected["values"].items()
            )
        )
        f.write("\n}}\n")

    # WPILib's own reader reads it back, every record of every entry.
    counts = {}
    names = {}
    for record in wlog.DataLogReader(filename):
        if record.isStart():
            s = record.getStartData()
            names[s.entry] = s.name
        elif not record.isControl():
            counts[names[record.getEntry()]] = counts.get(names[record.getEntry()], 0) + 1
    for e in expected["entries"]:
        assert counts[e["name"]] == e["count"], (e, counts.get(e["name"]))
    final = expected["values"]["/Odometry/Robot.translation.x"][-1][1]
    print(f"wrote {filename}: {os.path.getsize(filename)} bytes; odometry ends at x = {final:.6f}")


main()
