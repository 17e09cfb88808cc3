"""The native part of omnidrive (Rust, PyO3): called through ``omnidrive``'s functions,
which give these their keywords."""

from typing import Any, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

Given = Union[str, Tuple[Sequence[str], Sequence[npt.NDArray[np.float64]]]]
Columns = Dict[str, npt.NDArray[np.float64]]

class OmnidriveError(Exception):
    """A computation that is not the caller's input failed."""

class InputError(ValueError):
    """Bad input: a robot file, a path, a column or an option."""

    file: Optional[str]
    line: Optional[int]
    column: Optional[str]

class Robot:
    @staticmethod
    def from_yaml_text(text: str, file: Optional[str], quiet: bool = False) -> "Robot": ...
    @property
    def wheels(self) -> List[Dict[str, Any]]: ...
    def j0(self, as_printed: bool) -> npt.NDArray[np.float64]: ...
    @property
    def conditioning(self) -> Tuple[int, float, Tuple[float, float, float]]: ...
    @property
    def warnings(self) -> List[str]: ...
    @property
    def has_mass(self) -> bool: ...

# Each function warns the CLI's warnings as omnidrive.OmnidriveWarning at its caller.
def convert(robot: Robot, given: Given, path: Dict[str, Any], kw: Dict[str, Any]) -> Columns: ...
def check(robot: Robot, given: Given, path: Dict[str, Any], kw: Dict[str, Any]) -> str: ...
def retime(
    robot: Robot, given: Given, path: Dict[str, Any], kw: Dict[str, Any]
) -> Tuple[Columns, Tuple[float, Optional[float], Optional[float]]]: ...
def odometry(robot: Robot, given: Given, path: Dict[str, Any], kw: Dict[str, Any]) -> Columns: ...
def read(given: str, path: Dict[str, Any]) -> Columns: ...
