"""Every error as a Python exception: bad input an InputError (a ValueError) with the CLI's
message, file and line; a missing file a FileNotFoundError; options named by keyword."""

from __future__ import annotations

import numpy as np
import pytest

import omnidrive
from conftest import run_cli


def cli_message(*args):
    out = run_cli(*args, ok=False)
    assert out.returncode == 2, out.stderr
    return out.stderr.strip().removeprefix("omnidrive: ")


def test_input_error_is_a_value_error():
    assert issubclass(omnidrive.InputError, ValueError)
    assert issubclass(omnidrive.OmnidriveError, Exception)


def test_a_bad_cell_names_file_line_and_column(tmp_path):
    bad = tmp_path / "bad.csv"
    bad.write_text("t,x,y,phi\n0,0,0,0\n0.1,abc,0,0\n0.2,0,0,0\n")
    r = omnidrive.Robot.from_yaml("robots/kiwi.yaml")
    with pytest.raises(omnidrive.InputError) as e:
        r.convert(bad)
    assert str(e.value) == cli_message("convert", "--robot", "robots/kiwi.yaml", str(bad))
    assert (e.value.file, e.value.line, e.value.column) == (str(bad), 3, "x")
    with pytest.raises(omnidrive.InputError) as e:
        omnidrive.read(bad)
    assert e.value.line == 3 and "abc" in str(e.value)


def test_a_nan_in_an_array_is_located_at_its_row():
    r = omnidrive.Robot.from_yaml("robots/kiwi.yaml")
    x = np.zeros(5)
    x[3] = np.nan
    with pytest.raises(omnidrive.InputError) as e:
        r.convert(np.arange(5) * 0.1, x, np.zeros(5), np.zeros(5))
    # Rows count as a file's lines, the names being line 1.
    assert str(e.value) == "line 5, column 'x': \"NaN\" is not a finite number"
    assert (e.value.file, e.value.line, e.value.column) == (None, 5, "x")


def test_a_missing_header_column_and_a_short_path():
    r = omnidrive.Robot.from_yaml("robots/kiwi.yaml")
    with pytest.raises(omnidrive.InputError, match="line 1 \\(header\\)") as e:
        r.convert({"t": [0, 1, 2], "x": [0, 1, 2]})
    assert e.value.line == 1
    with pytest.raises(omnidrive.InputError, match="samples, but at least"):
        r.convert([0.0, 1.0], [0, 0], [0, 0], [0, 0])


def test_a_bad_robot_file_names_its_key_and_line(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("model: omni\nwheels: 3\n")
    with pytest.raises(omnidrive.InputError) as e:
        omnidrive.Robot.from_yaml(bad)
    assert str(e.value) == cli_message("convert", "--robot", str(bad), "trajectories/s_curve.csv")
    assert e.value.line == 2 and e.value.file == str(bad)
    with pytest.raises(omnidrive.InputError, match="wheels"):
        omnidrive.Robot.from_yaml("model: omni\nwheels: 3\n")


def test_missing_files_are_os_errors():
    with pytest.raises(FileNotFoundError):
        omnidrive.Robot.from_yaml("robots/nonexistent.yaml")
    r = omnidrive.Robot.from_yaml("robots/kiwi.yaml")
    with pytest.raises(FileNotFoundError, match="nonexistent.csv"):
        r.convert("trajectories/nonexistent.csv")
    with pytest.raises(FileNotFoundError):
        omnidrive.read("nonexistent.csv")


@pytest.mark.parametrize(
    "kw,message,flags",
    [
        (dict(window=4), "window must be odd, got 4", ["--window", "4"]),
        (dict(window=5, order=5), "order (5) must be less than window (5)", ["--window", "5", "--order", "5"]),
        (dict(standstill=-1.0), "standstill", ["--standstill=-1"]),
    ],
)
def test_option_errors_name_the_keyword_as_the_cli_names_its_flag(kw, message, flags):
    r = omnidrive.Robot.from_yaml("robots/kiwi.yaml")
    with pytest.raises(omnidrive.InputError) as e:
        r.convert("trajectories/s_curve.csv", **kw)
    assert str(e.value).startswith(message)
    cli = cli_message("convert", "--robot", "robots/kiwi.yaml", "trajectories/s_curve.csv", *flags)
    # The same message, with the flag's `--` and dashes where Python has a keyword.
    assert cli.replace("--", "") == str(e.value)


def test_emit_needs_what_the_robot_lacks():
    r = omnidrive.Robot.from_yaml("robots/mecanum.yaml")
    with pytest.raises(omnidrive.InputError, match="emit 'electrical'") as e:
        r.convert("trajectories/s_curve.csv", emit=("electrical",))
    cli = cli_message("convert", "--robot", "robots/mecanum.yaml", "trajectories/s_curve.csv", "--emit", "electrical")
    assert cli.replace("--emit electrical", "emit 'electrical'") == str(e.value)
    with pytest.raises(omnidrive.InputError, match="emit: expected state"):
        r.convert("trajectories/s_curve.csv", emit=("torque",))


def test_keyword_values_and_shapes_are_checked():
    r = omnidrive.Robot.from_yaml("robots/kiwi.yaml")
    with pytest.raises(omnidrive.InputError, match="heading_unit"):
        r.convert("trajectories/s_curve.csv", heading_unit="grad")
    with pytest.raises(omnidrive.InputError, match="time_unit|time unit"):
        r.convert("trajectories/s_curve.csv", time_unit="h")
    with pytest.raises(omnidrive.InputError, match="different lengths"):
        r.convert([0, 1, 2], [0, 1], [0, 1, 2], [0, 1, 2])
    with pytest.raises(omnidrive.InputError, match="one dimension"):
        r.convert(np.zeros((3, 2)), [0, 1, 2], [0, 1, 2], [0, 1, 2])
    with pytest.raises(omnidrive.InputError, match="integrator"):
        r.odometry("trajectories/s_curve.csv", integrator="euler")
    with pytest.raises(TypeError):
        r.convert([0, 1], [0, 1])


def test_retime_without_limits_is_an_input_error():
    with pytest.raises(omnidrive.InputError, match="nothing bounds the speed"):
        omnidrive.Robot.from_yaml("robots/mecanum.yaml").retime("trajectories/s_curve.csv")
    with pytest.raises(omnidrive.InputError, match="margin"):
        omnidrive.Robot.from_yaml("robots/omni4.yaml").retime("trajectories/s_curve.csv", margin=2.0)


def test_a_bad_planner_file_is_an_input_error(tmp_path):
    bad = tmp_path / "bad.traj"
    bad.write_text("{\"name\": 3}")
    with pytest.raises(omnidrive.InputError) as e:
        omnidrive.Robot.from_yaml("robots/kiwi.yaml").convert(bad)
    assert str(e.value) == cli_message("convert", "--robot", "robots/kiwi.yaml", str(bad))
