"""check, retime and odometry from Python against the CLI."""

from __future__ import annotations

import json

import pytest

import omnidrive
from conftest import CSV_PATHS, ROBOTS, assert_bit_equal, heading_args, parse_csv, run_cli

PAIRS = [(r, t) for r in ROBOTS for t in CSV_PATHS]


@pytest.mark.parametrize("robot,traj", PAIRS, ids=[f"{r.stem}-{t.stem}" for r, t in PAIRS])
def test_check_gives_check_json(robot, traj):
    cli = run_cli("check", "--robot", str(robot), str(traj), "--json", *heading_args(traj), ok=False)
    assert cli.returncode in (0, 3), cli.stderr
    expected = json.loads(cli.stdout)
    unit = "deg" if heading_args(traj) else "rad"
    result = omnidrive.Robot.from_yaml(robot).check(traj, heading_unit=unit)
    assert result.json == expected
    assert result.within_limits == (cli.returncode == 0)
    assert result.verdict == ("ok" if cli.returncode == 0 else "limit exceeded")
    assert result.slowdown == expected["slowdown"]
    assert [w.name for w in result.wheels] == [w["name"] for w in expected["wheels"]]
    assert set(result.peaks) == {w["name"] for w in expected["wheels"]}
    assert result.wheels[0].peak_speed == expected["wheels"][0]["peak_speed"]
    # From arrays, the same report.
    arrays = omnidrive.read(traj)
    assert omnidrive.Robot.from_yaml(robot).check(arrays, heading_unit=unit).json == expected


def test_a_limit_exceeded_is_a_verdict_not_an_exception(root, tmp_path):
    fast = tmp_path / "fast.csv"
    run_cli("gen", "line", "--length", "40", "--duration", "2", "-o", str(fast))
    cli = run_cli("check", "--robot", "robots/omni4.yaml", str(fast), "--json", ok=False)
    assert cli.returncode == 3
    result = omnidrive.Robot.from_yaml("robots/omni4.yaml").check(fast)
    assert result.verdict == "limit exceeded" and result.slowdown > 1
    assert result.json == json.loads(cli.stdout)


@pytest.mark.parametrize("robot", ["omni4", "omni4_dc", "kiwi"])
@pytest.mark.parametrize("twist", [False, True])
def test_retime_gives_the_cli_rows(robot, twist, tmp_path):
    flags = ["--emit", "twist"] if twist else []
    cli = run_cli("retime", "--robot", f"robots/{robot}.yaml", "trajectories/s_curve.csv", "-q", *flags)
    r = omnidrive.Robot.from_yaml(f"robots/{robot}.yaml")
    retimed = r.retime("trajectories/s_curve.csv", emit_twist=twist)
    assert_bit_equal(retimed.columns, parse_csv(cli.stdout), f"{robot} retimed")
    assert retimed.duration == pytest.approx(retimed["t"][-1], rel=1e-12)
    assert retimed.input_duration == 8.0 and retimed.duration > 0
    assert retimed.uniform is None or retimed.uniform >= retimed.duration * (1 - 1e-9)
    # Retimed from arrays: the same rows.
    again = r.retime(omnidrive.read("trajectories/s_curve.csv"), emit_twist=twist)
    assert_bit_equal(again.columns, retimed.columns, "retimed from arrays")
    # and the retimed path passes check.
    assert r.check(retimed.columns).within_limits


def test_retime_at_a_rate_and_margin():
    cli = run_cli("retime", "--robot", "robots/omni4.yaml", "trajectories/s_curve.csv", "-q", "--rate", "50", "--margin", "0.1")
    out = omnidrive.Robot.from_yaml("robots/omni4.yaml").retime("trajectories/s_curve.csv", rate=50, margin=0.1)
    assert_bit_equal(out.columns, parse_csv(cli.stdout), "rate 50 margin 0.1")


@pytest.mark.parametrize("integrator", ["exact", "trapezoid"])
def test_odometry_gives_the_cli_path(integrator, tmp_path):
    wheels = tmp_path / "wheels.csv"
    run_cli("convert", "--robot", "robots/mecanum.yaml", "trajectories/s_curve.csv", "-o", str(wheels))
    cli = run_cli("odometry", "--robot", "robots/mecanum.yaml", str(wheels), "--integrator", integrator)
    r = omnidrive.Robot.from_yaml("robots/mecanum.yaml")
    expected = parse_csv(cli.stdout)
    assert_bit_equal(r.odometry(wheels, integrator=integrator), expected, "odometry of the file")
    converted = r.convert("trajectories/s_curve.csv", emit=())
    assert_bit_equal(r.odometry(converted, integrator=integrator), expected, "odometry of arrays")
    by_name = {k: v for k, v in converted.items() if k == "t" or k.startswith("omega_")}
    assert_bit_equal(r.odometry(**by_name, integrator=integrator), expected, "odometry by keywords")
    # The path driven is the path planned, within integration error.
    path = omnidrive.read("trajectories/s_curve.csv")
    assert abs(expected["x"][-1] - path["x"][-1]) < 1e-3
