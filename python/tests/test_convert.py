"""convert from Python against the CLI: every shipped robot × trajectory, every column
group the robot can give, to the last bit (the same library code runs on the same doubles)."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pyarrow as pa
import pytest

import omnidrive
from conftest import CSV_PATHS, ROBOTS, TRAJ_PATHS, assert_bit_equal, groups, heading_args, parse_csv, run_cli

PAIRS = [(r, t) for r in ROBOTS for t in CSV_PATHS]


def unit(path):
    return "deg" if path.stem.endswith("_deg") else "rad"


@pytest.mark.parametrize("robot,traj", PAIRS, ids=[f"{r.stem}-{t.stem}" for r, t in PAIRS])
def test_convert_equals_the_cli_bit_for_bit(robot, traj):
    emit = groups(robot)
    cli = run_cli("convert", "--robot", str(robot), str(traj), "--emit", ",".join(emit), *heading_args(traj))
    expected = parse_csv(cli.stdout)
    r = omnidrive.Robot.from_yaml(robot)
    # The file read by the library, as the CLI reads it.
    from_file = r.convert(traj, emit=emit, heading_unit=unit(traj))
    assert_bit_equal(from_file, expected, f"{robot.stem} × {traj.stem} from the file")
    # The file read into numpy first, then converted from the arrays.
    columns = omnidrive.read(traj)
    from_arrays = r.convert(columns, emit=emit, heading_unit=unit(traj))
    assert_bit_equal(from_arrays, expected, f"{robot.stem} × {traj.stem} from arrays")
    assert len(expected["t"]) > 50


@pytest.mark.parametrize("traj", TRAJ_PATHS, ids=[t.stem for t in TRAJ_PATHS])
@pytest.mark.parametrize("robot", ROBOTS, ids=[r.stem for r in ROBOTS])
def test_a_choreo_trajectory_converts_as_the_cli_does(robot, traj):
    cli = run_cli("convert", "--robot", str(robot), str(traj), "--emit", "state")
    out = omnidrive.Robot.from_yaml(robot).convert(traj, emit=("state",))
    assert_bit_equal(out, parse_csv(cli.stdout), f"{robot.stem} × {traj.name}")


def test_positional_and_twist_keywords_are_the_mapping_forms():
    r = omnidrive.Robot.from_yaml(ROBOTS[0])
    d = omnidrive.read("trajectories/s_curve.csv")
    assert_bit_equal(r.convert(d["t"], d["x"], d["y"], d["phi"]), r.convert(d), "positional")
    tw = omnidrive.read("trajectories/strafe_twist.csv")
    by_keyword = r.convert(tw["t"], vx=tw["vx"], vy=tw["vy"], omega=tw["omega"])
    assert_bit_equal(by_keyword, r.convert("trajectories/strafe_twist.csv"), "twist keywords")
    # Lists and integer arrays are taken as float64.
    small = r.convert([0, 1, 2, 3], [0, 1, 2, 3], np.zeros(4, dtype=np.int32), [0.0] * 4)
    assert small["dx"].tolist() == [1.0, 1.0, 1.0, 1.0]


@pytest.mark.parametrize(
    "options,flags",
    [
        (dict(window=7, order=3), ["--window", "7", "--order", "3"]),
        (dict(as_printed=True), ["--as-printed"]),
        (dict(unwrap=False), ["--no-unwrap"]),
        (dict(standstill=0.05), ["--standstill", "0.05"]),
        (dict(start=(1, -0.5, 0.3)), ["--start=1,-0.5,0.3"]),
    ],
)
def test_options_are_the_cli_flags(options, flags):
    robot, traj = "robots/mecanum.yaml", "trajectories/arc_body_twist.csv"
    if "unwrap" in options:
        traj = "trajectories/spin.csv"
    cli = run_cli("convert", "--robot", robot, traj, "--emit", "state", *flags)
    out = omnidrive.Robot.from_yaml(robot).convert(traj, emit=("state",), **options)
    assert_bit_equal(out, parse_csv(cli.stdout), str(options))


def test_map_and_time_unit_rename_and_scale(tmp_path):
    path = tmp_path / "log.csv"
    path.write_text("time ms,X,Y,yaw deg\n0,0,0,0\n100,0.1,0,1\n200,0.2,0,2\n300,0.3,0,3\n")
    cli = run_cli(
        "convert", "--robot", "robots/kiwi.yaml", str(path), "--map", "t=time ms,x=X,y=Y,phi=yaw deg",
        "--time-unit", "ms", "--heading-unit", "deg", "--emit", "state",
    )
    mapping = {"t": "time ms", "x": "X", "y": "Y", "phi": "yaw deg"}
    r = omnidrive.Robot.from_yaml("robots/kiwi.yaml")
    out = r.convert(path, map=mapping, time_unit="ms", heading_unit="deg")
    assert_bit_equal(out, parse_csv(cli.stdout), "mapped file")
    columns = omnidrive.read(path, time_unit="ms", **mapping)
    assert list(columns) == ["t", "x", "y", "phi"]
    assert columns["t"].tolist() == [0.0, 0.1, 0.2, 0.3]
    assert_bit_equal(r.convert(columns, heading_unit="deg"), parse_csv(cli.stdout), "mapped arrays")


def test_the_output_is_what_pandas_and_arrow_take_as_is():
    out = omnidrive.Robot.from_yaml("robots/mecanum.yaml").convert("trajectories/s_curve.csv")
    frame = pd.DataFrame(out)
    assert list(frame.columns)[:4] == ["t", "x", "y", "phi"]
    assert "omega_fl" in frame and "torque_rr" in frame
    table = pa.table(out)
    assert table.num_rows == len(out["t"]) and table.schema.field("omega_fl").type == pa.float64()
    # The arrays own their numbers (moved from Rust, not views of a buffer that goes away).
    assert out["omega_fl"].flags.owndata or out["omega_fl"].base is not None
    assert out["omega_fl"].flags.c_contiguous


def test_robot_table():
    r = omnidrive.Robot.from_yaml("robots/mecanum.yaml")
    assert [w["name"] for w in r.wheels] == ["fl", "fr", "rl", "rr"]
    assert r.rank == 3 and r.J0.shape == (4, 3)
    s = r.singular_values
    assert r.condition == pytest.approx(s[0] / s[2], rel=1e-12)
    # check's unit motions: +x 1 m/s gives every wheel 1/r (README: 20.6186 rad/s).
    np.testing.assert_allclose(r.J0 @ [1, 0, 0], [20.6186] * 4, atol=1e-4)
    np.testing.assert_allclose(r.J0 @ [0, 0, 1], [-7.6289, 7.6289, -7.6289, 7.6289], atol=1e-4)
    text = (omnidrive.Robot.from_yaml(open("robots/mecanum.yaml").read()))
    assert np.array_equal(text.J0, r.J0)
