"""Robot logs from Python as the CLI reads them: a WPILib data log and a ROS 2 bag, mapped,
converted and driven back by odometry, to the CLI's last bit."""

from __future__ import annotations

import pytest

import omnidrive
from conftest import assert_bit_equal, parse_csv, run_cli

WPILOG = "tests/data/logs/mecanum.wpilog"
BAG = "tests/data/bags/omni3.mcap"
POSE = {"x": "/Odometry/Robot", "y": "/Odometry/Robot", "phi": "/Odometry/Robot"}
WHEELS = {f"pos_{w}": f"/Drive/{w.upper()}/Position" for w in ("fl", "fr", "rl", "rr")}
BAG_WHEELS = {f"pos_{k}": f"/joint_states.wheel_{k}_joint" for k in (1, 2, 3)}


def flag(mapping):
    return ",".join(f"{k}={v}" for k, v in mapping.items())


def test_a_data_logs_pose_converts_as_the_cli_does():
    cli = run_cli("convert", "--robot", "robots/mecanum_frc.yaml", WPILOG, "--map", flag(POSE), "--emit", "state")
    r = omnidrive.Robot.from_yaml("robots/mecanum_frc.yaml")
    expected = parse_csv(cli.stdout)
    assert_bit_equal(r.convert(WPILOG, map=POSE), expected, "data log")
    columns = omnidrive.read(WPILOG, **POSE)
    assert list(columns) == ["t", "x", "y", "phi"]
    assert_bit_equal(r.convert(columns), expected, "data log read, then converted")


def test_odometry_of_a_data_log_and_of_a_bag():
    mapping = dict(WHEELS, gyro="/Gyro/Yaw")
    cli = run_cli("odometry", "--robot", "robots/mecanum_frc.yaml", WPILOG, "--map", flag(mapping))
    r = omnidrive.Robot.from_yaml("robots/mecanum_frc.yaml")
    # The gyro's first and last samples lie inside the encoders' span: the CLI's warning.
    with pytest.warns(omnidrive.OmnidriveWarning, match="dropped 1 row of '/Drive/FL/Position'"):
        odometry = r.odometry(WPILOG, map=mapping)
    assert_bit_equal(odometry, parse_csv(cli.stdout), "data log odometry")
    assert "dropped 1 row of '/Drive/FL/Position'" in cli.stderr
    mapping = dict(BAG_WHEELS, gyro="/imu/data")
    cli = run_cli("odometry", "--robot", "robots/ros_omni3.yaml", BAG, "--map", flag(mapping))
    r = omnidrive.Robot.from_yaml("robots/ros_omni3.yaml")
    with pytest.warns(omnidrive.OmnidriveWarning, match="dropped 1 row of '/joint_states.wheel_1_joint'"):
        odometry = r.odometry(BAG, map=mapping)
    assert_bit_equal(odometry, parse_csv(cli.stdout), "bag odometry")


def test_a_bag_topic_converts_and_checks_as_the_cli_does():
    cli = run_cli("convert", "--robot", "robots/ros_omni3.yaml", BAG, "--topic", "/odom", "--emit", "state")
    r = omnidrive.Robot.from_yaml("robots/ros_omni3.yaml")
    assert_bit_equal(r.convert(BAG, topic="/odom"), parse_csv(cli.stdout), "bag topic")
    import json

    check = run_cli("check", "--robot", "robots/ros_omni3.yaml", BAG, "--topic", "/odom", "--json", ok=False)
    assert r.check(BAG, topic="/odom").json == json.loads(check.stdout)


def test_a_log_without_a_map_is_refused():
    with pytest.raises(OSError, match="mapped"):
        omnidrive.read(WPILOG)
    with pytest.raises(OSError, match="topic"):
        omnidrive.read(BAG)
    with pytest.raises(omnidrive.InputError):
        omnidrive.read(WPILOG, x="/No/Such/Entry", y="/No/Such/Entry", phi="/No/Such/Entry")


def test_a_data_log_in_degrees_reads_its_rotations_in_degrees_too():
    cli = run_cli("convert", "--robot", "robots/mecanum_frc.yaml", WPILOG, "--map", flag(POSE), "--heading-unit", "deg", "--emit", "state")
    r = omnidrive.Robot.from_yaml("robots/mecanum_frc.yaml")
    assert_bit_equal(r.convert(WPILOG, map=POSE, heading_unit="deg"), parse_csv(cli.stdout), "data log in degrees")
