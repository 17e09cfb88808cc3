"""What the CLI warns about is an OmnidriveWarning from Python, in the CLI's words (up to how
each says to fix it), and a warnings filter makes it an error as `--strict` does."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

import omnidrive
from conftest import ROOT, run_cli

DEG = ROOT / "trajectories/jittered_deg.csv"
FRC = ROOT / "robots/mecanum_frc.yaml"
MECANUM = ROOT / "robots/mecanum.yaml"


def cli_warnings(*args: str) -> list:
    """The CLI's warnings for the same command, without the prefix and the flag to pass."""
    out = run_cli(*args)
    prefix = "omnidrive: warning: "
    return [l[len(prefix):] for l in out.stderr.splitlines() if l.startswith(prefix)]


def said(record) -> list:
    return [str(w.message) for w in record if issubclass(w.category, omnidrive.OmnidriveWarning)]


def no_warning(f, *args, **kw):
    with warnings.catch_warnings():
        warnings.simplefilter("error", omnidrive.OmnidriveWarning)
        return f(*args, **kw)


def test_a_heading_in_degrees_warns_convert_check_and_retime_as_the_cli_does():
    robot, frc = omnidrive.Robot.from_yaml(MECANUM), omnidrive.Robot.from_yaml(FRC)
    for name, call, cli in [
        ("convert", lambda: robot.convert(str(DEG)), ("convert", "--robot", str(MECANUM), str(DEG))),
        ("check", lambda: robot.check(str(DEG)), ("check", "--robot", str(MECANUM), str(DEG))),
        ("retime", lambda: frc.retime(str(DEG)), ("retime", "--robot", str(FRC), str(DEG))),
    ]:
        with pytest.warns(omnidrive.OmnidriveWarning) as record:
            call()
        (ours,) = said(record)
        (theirs,) = cli_warnings(*cli) if name != "check" else [
            l[len("omnidrive: warning: "):]
            for l in run_cli(*cli, ok=False).stderr.splitlines()
            if l.startswith("omnidrive: warning: ")
        ]
        assert ours.endswith('Then pass heading_unit="deg"'), ours
        assert theirs.endswith("Then pass --heading-unit deg"), theirs
        assert ours.split(" Then pass")[0] == theirs.split(" Then pass")[0], name
        # Warnings point at the caller's line, not at the package's.
        assert record[0].filename == __file__
    # In degrees, nothing to say.
    no_warning(robot.convert, str(DEG), heading_unit="deg")


def test_a_warnings_filter_is_strict():
    robot = omnidrive.Robot.from_yaml(MECANUM)
    with warnings.catch_warnings():
        warnings.simplefilter("error", omnidrive.OmnidriveWarning)
        with pytest.raises(omnidrive.OmnidriveWarning, match="is it in degrees"):
            robot.convert(str(DEG))


def test_a_robot_file_that_looks_wrong_warns_once_where_it_is_read():
    text = (ROOT / "robots/kiwi.yaml").read_text().replace("angle_unit: deg", "angle_unit: rad")
    with pytest.warns(omnidrive.OmnidriveWarning, match="more than a full turn") as record:
        robot = omnidrive.Robot.from_yaml(text)
    assert len(said(record)) == len(robot.warnings) >= 1
    assert said(record) == robot.warnings
    # A pickled robot comes back without a word (Ray tasks unpickle it once each).
    import pickle

    no_warning(pickle.loads, pickle.dumps(robot))


def test_odometry_warns_of_a_gyro_in_the_other_unit_and_of_an_inverted_encoder():
    # ros2_controllers' omni base turning 0.05 rad a row, its gyro logged in degrees.
    robot = omnidrive.Robot.from_yaml(
        "model: omni_ring\nwheel_count: 4\nrobot_radius: 1.0\nradius: 0.1\n"
    )
    k = np.arange(21)
    w = np.full(21, -10.0 * 0.05 / 0.1)
    columns = {"t": k / 10.0, "gyro": np.degrees(0.05 * k)}
    columns.update({f"omega_{i}": w for i in range(1, 5)})
    with pytest.warns(omnidrive.OmnidriveWarning, match=r'times as far as the wheels: is it in degrees\? Then pass heading_unit="deg"'):
        robot.odometry(columns)
    no_warning(robot.odometry, columns, heading_unit="deg")

    mecanum = omnidrive.Robot.from_yaml(MECANUM)
    t = np.arange(601) / 100.0
    s = 2 * np.pi * t / 6.0
    path = dict(t=t, x=np.sin(s), y=np.sin(s) * np.cos(s), phi=0.5 * np.sin(s))
    wheels = mecanum.convert(path, emit=())
    speeds = {k: v for k, v in wheels.items() if k == "t" or k.startswith("omega_")}
    no_warning(mecanum.odometry, speeds)
    speeds["omega_fl"] = -speeds["omega_fl"]
    with pytest.warns(omnidrive.OmnidriveWarning, match="with wheel 'fl''s sign flipped"):
        mecanum.odometry(speeds)


def test_epoch_times_warn_and_time_origin_first_counts_from_the_first_row(tmp_path):
    path = tmp_path / "epoch.csv"
    rows = ["t,x,y,phi"] + [f"{1.7e9 + k / 100:.2f},{0.001 * k * k},0,0" for k in range(100)]
    path.write_text("\n".join(rows) + "\n")
    robot = omnidrive.Robot.from_yaml(MECANUM)
    with pytest.warns(omnidrive.OmnidriveWarning, match='looks like an epoch.*time_origin="first"'):
        omnidrive.read(path)
    out = no_warning(robot.convert, str(path), time_origin="first")
    assert out["t"][0] == 0.0 and out["t"][-1] == pytest.approx(0.99, abs=1e-9)
    with pytest.raises(omnidrive.InputError, match="time_origin"):
        robot.convert(str(path), time_origin="last")


def test_a_logs_dropped_rows_and_cut_end_warn_as_the_cli_does(tmp_path):
    log = ROOT / "tests/data/logs/mecanum.wpilog"
    names = {"pos_fl": "FL", "pos_fr": "FR", "pos_rl": "RL", "pos_rr": "RR"}
    map_ = {k: f"/Drive/{v}/Position" for k, v in names.items()}
    map_["gyro"] = "/Gyro/Yaw"
    with pytest.warns(omnidrive.OmnidriveWarning) as record:
        omnidrive.read(log, **map_)
    cli = cli_warnings(
        "odometry", "--robot", str(FRC), str(log), "--map", ",".join(f"{k}={v}" for k, v in map_.items())
    )
    assert said(record) == cli and len(cli) == 1 and "dropped 1 row" in cli[0]
    cut = tmp_path / "cut.wpilog"
    cut.write_bytes(log.read_bytes()[:-3])
    with pytest.warns(omnidrive.OmnidriveWarning) as record:
        omnidrive.read(cut, **map_)
    assert any("the log is cut short inside the record at byte" in w for w in said(record))


def test_strict_filter_stops_retime_dropping_repeated_poses_as_cli_strict_does(tmp_path):
    # `omnidrive retime --strict` fails on this file (1 pose dropped): so does the filter.
    path = tmp_path / "rep.csv"
    path.write_text("t,x,y,phi\n0,0,0,0\n0.1,0.01,0,0\n0.2,0.01,0,0\n0.3,0.03,0,0\n0.4,0.05,0,0\n")
    robot = omnidrive.Robot.from_yaml(ROOT / "robots/mecanum_frc.yaml")
    with warnings.catch_warnings():
        warnings.simplefilter("error", omnidrive.OmnidriveWarning)
        with pytest.raises(omnidrive.OmnidriveWarning, match="poses dropped"):
            robot.retime(str(path))


def test_ray_summary_warnings_name_the_uri_not_the_temporary_copy(tmp_path):
    # An object-store input is copied to a temporary folder and converted there: its
    # warnings column names the input, not that copy (the review found the copy's name).
    import omnidrive.ray as ray

    path = ROOT / "trajectories/jittered_deg.csv"
    uri = "file://" + str(path)
    yaml = (ROOT / "robots/mecanum.yaml").read_text()
    summary = ray._convert_one({"file": uri}, yaml, str(tmp_path), {}, False)
    assert "is it in degrees" in summary["warnings"]
    assert summary["warnings"].startswith(uri), summary["warnings"]


def test_warnings_said_before_an_error_are_warned_before_it_is_raised(tmp_path):
    # A cut log read with a clock that is not among its signals: the CLI says the cut, then
    # fails; so does Python.
    log = ROOT / "tests/data/logs/mecanum.wpilog"
    cut = tmp_path / "cut.wpilog"
    cut.write_bytes(log.read_bytes()[:-3])
    with pytest.warns(omnidrive.OmnidriveWarning, match="the log is cut short") as record:
        with pytest.raises(omnidrive.InputError):
            omnidrive.read(cut, gyro="/Gyro/Yaw", clock="/Drive/FL/Position")
    assert record[0].filename == __file__
