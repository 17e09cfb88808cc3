"""omnidrive from Python: the wheel speeds and torques of an omni- or mecanum-wheeled robot
from a planned path, on numpy arrays, with the CLI's names, defaults and messages.

    >>> import omnidrive
    >>> robot = omnidrive.Robot.from_yaml("robots/mecanum.yaml")
    >>> out = robot.convert(t, x, y, phi, emit=("state",))   # column name -> numpy array
    >>> report = robot.check("trajectories/s_curve.csv")      # check --json's fields

Every function takes either numpy columns (``t, x, y, phi`` positionally, a mapping of
column name -> array such as ``omnidrive.read``'s result or a ``pandas.DataFrame``, or the
twist forms' keywords ``vx, vy, omega`` / ``vx_body, vy_body, omega``) or a path to a file
in any form the CLI reads (CSV, Choreo ``.traj``). Rust runs with the GIL released.

What the CLI warns about (a heading in degrees read as radians, a gyro in the other unit, an
inverted encoder, epoch times, a log's dropped rows or cut end, a doubtful robot file) is an
``OmnidriveWarning`` here, in the CLI's words; the CLI's ``--strict`` is a warnings filter:

    >>> import warnings
    >>> warnings.simplefilter("error", omnidrive.OmnidriveWarning)
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass
from typing import Any, Dict, Iterable, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

from . import _omnidrive
from ._omnidrive import InputError, OmnidriveError

__all__ = [
    "OmnidriveWarning",
    "Robot",
    "CheckResult",
    "WheelPeaks",
    "RetimeResult",
    "InputError",
    "OmnidriveError",
    "read",
]

Columns = Dict[str, np.ndarray]
PathLike = Union[str, "os.PathLike[str]"]

_TWIST_NAMES = ("vx", "vy", "omega", "vx_body", "vy_body")


class OmnidriveWarning(UserWarning):
    """An input that is valid but most likely not what its author meant (the CLI's
    ``omnidrive: warning: ...``). ``warnings.simplefilter("error", OmnidriveWarning)`` makes
    each one an exception, as the CLI's ``--strict`` does."""


def _path_kw(
    window: Optional[int] = None,
    order: Optional[int] = None,
    start: Optional[Sequence[float]] = None,
    heading_unit: str = "rad",
    unwrap: bool = True,
    map: Optional[Mapping[str, str]] = None,
    time_unit: str = "s",
    delimiter: Optional[str] = None,
    *,
    time_origin: str = "file",
    clock: Optional[str] = None,
    hold: bool = False,
    topic: Optional[str] = None,
    log_time: bool = False,
) -> Dict[str, Any]:
    return {
        "clock": clock,
        "hold": hold,
        "topic": topic,
        "log_time": log_time,
        "window": window,
        "order": order,
        "start": None if start is None else tuple(float(v) for v in start),
        "heading_unit": heading_unit,
        "unwrap": unwrap,
        "map": None if map is None else list(map.items()),
        "time_unit": time_unit,
        "time_origin": time_origin,
        "delimiter": delimiter,
    }


def _given(args: tuple, twist: Mapping[str, Any]) -> Any:
    """What the native functions take: a path, or (names, float64 arrays)."""
    given = {k: v for k, v in twist.items() if v is not None}
    if len(args) == 1 and isinstance(args[0], (str, os.PathLike)):
        if given:
            raise TypeError("give a file or columns, not both")
        return os.fspath(args[0])
    if len(args) == 1 and hasattr(args[0], "items") and hasattr(args[0], "keys"):
        columns = dict(args[0].items())
        columns.update(given)
    elif len(args) in (1, 4) or (len(args) <= 1 and given):
        names = ("t", "x", "y", "phi")[: len(args)]
        columns = dict(zip(names, args))
        columns.update(given)
    elif not args:
        raise TypeError("convert() needs a file, columns, or t, x, y, phi")
    else:
        raise TypeError(
            f"expected a file, a mapping of columns, or t, x, y, phi; got {len(args)} arrays"
        )
    names = [str(k) for k in columns]
    arrays = []
    for name in names:
        a = np.ascontiguousarray(np.asarray(columns[name], dtype=np.float64))
        if a.ndim != 1:
            raise InputError(f"column '{name}': expected one dimension, got shape {a.shape}")
        arrays.append(a)
    lengths = {len(a) for a in arrays}
    if len(lengths) > 1:
        sizes = ", ".join(f"{n}: {len(a)}" for n, a in zip(names, arrays))
        raise InputError(f"columns of different lengths ({sizes})")
    return (names, arrays)


@dataclass(frozen=True)
class WheelPeaks:
    """One wheel's peaks and limits as ``check --json`` gives them (``fields`` has them all)."""

    name: str
    fields: Dict[str, Any]

    def __getattr__(self, key: str) -> Any:
        try:
            return self.fields[key]
        except KeyError:
            raise AttributeError(key) from None


@dataclass(frozen=True)
class CheckResult:
    """``check --json``: whether every limit holds, the least slowdown, the peaks per wheel."""

    within_limits: bool
    slowdown: Optional[float]
    samples: int
    wheels: List[WheelPeaks]
    json: Dict[str, Any]

    @property
    def verdict(self) -> str:
        """``"ok"`` when every limit holds, ``"limit exceeded"`` otherwise (exit 0 / 3)."""
        return "ok" if self.within_limits else "limit exceeded"

    @property
    def peaks(self) -> Dict[str, WheelPeaks]:
        """The wheels' peaks by wheel name."""
        return {w.name: w for w in self.wheels}


@dataclass(frozen=True)
class RetimeResult:
    """A retimed path: its columns (``t, x, y, phi``; the twist with ``emit_twist``), the new
    duration, the input's own, and the input run by its uniform slowdown."""

    columns: Columns
    duration: float
    input_duration: Optional[float]
    uniform: Optional[float]

    def __getitem__(self, key: str) -> np.ndarray:
        return self.columns[key]

    def keys(self) -> Iterable[str]:
        return self.columns.keys()

    def items(self):
        return self.columns.items()


class Robot:
    """A validated robot file: wheels, J0 and the torque map built once."""

    __slots__ = ("_native", "yaml")

    def __init__(self, native: Any, yaml: str) -> None:
        self._native = native
        #: The robot file's text (a robot is pickled as its text, for other processes).
        self.yaml = yaml

    def __reduce__(self):
        # Unpickled quietly: its warnings were said where it was read.
        return (Robot._from_text, (self.yaml,))

    @classmethod
    def _from_text(cls, text: str) -> "Robot":
        return cls(_omnidrive.Robot.from_yaml_text(text, None, True), text)

    @classmethod
    def from_yaml(cls, path_or_text: Union[PathLike, str]) -> "Robot":
        """A robot from a YAML file's path, or from YAML text (anything holding a newline or
        a colon that is not an existing file)."""
        p = os.fspath(path_or_text)
        if isinstance(path_or_text, os.PathLike) or ("\n" not in p and os.path.exists(p)):
            with open(p, encoding="utf-8") as f:
                text = f.read()
            return cls(_omnidrive.Robot.from_yaml_text(text, p), text)
        if "\n" not in p and ":" not in p:
            raise FileNotFoundError(2, "No such file or directory", p)
        return cls(_omnidrive.Robot.from_yaml_text(p, None), p)

    @property
    def warnings(self) -> List[str]:
        """What looks like a mistake in the robot file but is not an error (warned when it
        was read)."""
        return list(self._native.warnings)

    @property
    def wheels(self) -> List[Dict[str, Any]]:
        """The wheel table: name, contact point x, y (m), rolling direction and roller angle
        (rad), radius (m), inertia, max_speed, max_torque, motor (bool)."""
        return self._native.wheels

    @property
    def J0(self) -> np.ndarray:
        """J0 (N x 3): wheel speeds = J0 @ (u, v, dphi), the body twist."""
        return self._native.j0(False)

    @property
    def rank(self) -> int:
        """Numerical rank of J0 (3 for a robot that can follow any path)."""
        return self._native.conditioning[0]

    @property
    def condition(self) -> float:
        """Condition number of J0 (largest over smallest singular value)."""
        return self._native.conditioning[1]

    @property
    def singular_values(self) -> Tuple[float, float, float]:
        """Singular values of J0, largest first."""
        return tuple(self._native.conditioning[2])

    def convert(
        self,
        *args: Any,
        vx: Any = None,
        vy: Any = None,
        omega: Any = None,
        vx_body: Any = None,
        vy_body: Any = None,
        emit: Sequence[str] = ("state",),
        window: Optional[int] = None,
        order: Optional[int] = None,
        start: Optional[Sequence[float]] = None,
        heading_unit: str = "rad",
        unwrap: bool = True,
        as_printed: bool = False,
        standstill: Optional[float] = None,
        map: Optional[Mapping[str, str]] = None,
        time_unit: str = "s",
        time_origin: str = "file",
        delimiter: Optional[str] = None,
        clock: Optional[str] = None,
        hold: bool = False,
        topic: Optional[str] = None,
        log_time: bool = False,
    ) -> Columns:
        """``omnidrive convert``: column name -> numpy array (``t``, the state with
        ``emit=("state",)``, ``omega_<wheel>``, ``torque_<wheel>``, ...)."""
        twist = dict(vx=vx, vy=vy, omega=omega, vx_body=vx_body, vy_body=vy_body)
        return _omnidrive.convert(
            self._native,
            _given(args, twist),
            _path_kw(window, order, start, heading_unit, unwrap, map, time_unit, delimiter, time_origin=time_origin, clock=clock, hold=hold, topic=topic, log_time=log_time),
            {"emit": list(emit), "as_printed": as_printed, "standstill": standstill},
        )

    def check(
        self,
        *args: Any,
        vx: Any = None,
        vy: Any = None,
        omega: Any = None,
        vx_body: Any = None,
        vy_body: Any = None,
        window: Optional[int] = None,
        order: Optional[int] = None,
        start: Optional[Sequence[float]] = None,
        heading_unit: str = "rad",
        unwrap: bool = True,
        as_printed: bool = False,
        standstill: Optional[float] = None,
        map: Optional[Mapping[str, str]] = None,
        time_unit: str = "s",
        time_origin: str = "file",
        delimiter: Optional[str] = None,
        clock: Optional[str] = None,
        hold: bool = False,
        topic: Optional[str] = None,
        log_time: bool = False,
    ) -> CheckResult:
        """``omnidrive check --json``: the verdict, the slowdown and every wheel's peaks."""
        twist = dict(vx=vx, vy=vy, omega=omega, vx_body=vx_body, vy_body=vy_body)
        text = _omnidrive.check(
            self._native,
            _given(args, twist),
            _path_kw(window, order, start, heading_unit, unwrap, map, time_unit, delimiter, time_origin=time_origin, clock=clock, hold=hold, topic=topic, log_time=log_time),
            {"emit": [], "as_printed": as_printed, "standstill": standstill},
        )
        report = json.loads(text)
        wheels = [WheelPeaks(w.get("name", str(i)), w) for i, w in enumerate(report["wheels"])]
        return CheckResult(
            within_limits=report["within_limits"],
            slowdown=report["slowdown"],
            samples=report["samples"],
            wheels=wheels,
            json=report,
        )

    def retime(
        self,
        *args: Any,
        vx: Any = None,
        vy: Any = None,
        omega: Any = None,
        vx_body: Any = None,
        vy_body: Any = None,
        rate: Optional[float] = None,
        margin: Optional[float] = None,
        emit_twist: bool = False,
        start: Optional[Sequence[float]] = None,
        heading_unit: str = "rad",
        unwrap: bool = True,
        map: Optional[Mapping[str, str]] = None,
        time_unit: str = "s",
        time_origin: str = "file",
        delimiter: Optional[str] = None,
        clock: Optional[str] = None,
        hold: bool = False,
        topic: Optional[str] = None,
        log_time: bool = False,
    ) -> RetimeResult:
        """``omnidrive retime``: the fastest timing of the path the robot can drive."""
        twist = dict(vx=vx, vy=vy, omega=omega, vx_body=vx_body, vy_body=vy_body)
        columns, (duration, input_duration, uniform) = _omnidrive.retime(
            self._native,
            _given(args, twist),
            _path_kw(None, None, start, heading_unit, unwrap, map, time_unit, delimiter, time_origin=time_origin, clock=clock, hold=hold, topic=topic, log_time=log_time),
            {"margin": margin, "rate": rate, "emit_twist": emit_twist},
        )
        return RetimeResult(columns, duration, input_duration, uniform)

    def odometry(
        self,
        *args: Any,
        start: Optional[Sequence[float]] = None,
        heading_unit: str = "rad",
        integrator: str = "exact",
        map: Optional[Mapping[str, str]] = None,
        time_unit: str = "s",
        time_origin: str = "file",
        delimiter: Optional[str] = None,
        clock: Optional[str] = None,
        hold: bool = False,
        topic: Optional[str] = None,
        log_time: bool = False,
        **wheels: Any,
    ) -> Columns:
        """``omnidrive odometry``: the path from wheel speeds (``omega_<wheel>``) or
        positions (``pos_<wheel>``), with a ``gyro`` column if given. ``heading_unit`` is
        the gyro's."""
        if len(args) == 1 and isinstance(args[0], (str, os.PathLike)):
            given: Any = os.fspath(args[0])
        elif len(args) == 1:
            given = _given(args, wheels)
        elif not args:
            given = _given((wheels,), {})
        else:
            raise TypeError("odometry() takes a file, a mapping of columns, or columns by name")
        return _omnidrive.odometry(
            self._native,
            given,
            _path_kw(None, None, start, heading_unit, True, map, time_unit, delimiter, time_origin=time_origin, clock=clock, hold=hold, topic=topic, log_time=log_time),
            {"integrator": integrator},
        )


def read(
    path: PathLike,
    *,
    time_unit: str = "s",
    time_origin: str = "file",
    delimiter: Optional[str] = None,
    heading_unit: str = "rad",
    clock: Optional[str] = None,
    hold: bool = False,
    topic: Optional[str] = None,
    log_time: bool = False,
    **map: str,
) -> Columns:
    """Every column of a file as numpy arrays: a CSV file's (``name=COLUMN`` keywords rename
    columns as ``--map`` does, times in seconds), a Choreo trajectory's ``t, x, y, phi`` and
    their derivatives as given, a robot log's mapped signals on one clock (``x="/Pose.x"``;
    ``clock``, ``hold``, ``topic``, ``log_time`` as the CLI's ``--clock``, ``--hold``,
    ``--topic``, ``--log-time``)."""
    return _omnidrive.read(
        os.fspath(path),
        _path_kw(
            None, None, None, heading_unit, True, map or None, time_unit, delimiter,
            time_origin=time_origin, clock=clock, hold=hold, topic=topic, log_time=log_time,
        ),
    )
