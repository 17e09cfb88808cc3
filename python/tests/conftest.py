"""Shared fixtures: the repository's shipped robots and trajectories, and the CLI binary
that every output is compared with."""

from __future__ import annotations

import csv
import io
import os
import subprocess
from pathlib import Path
from typing import Dict, List

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
ROBOTS = sorted((ROOT / "robots").glob("*.yaml"))
CSV_PATHS = sorted((ROOT / "trajectories").glob("*.csv"))
TRAJ_PATHS = sorted((ROOT / "trajectories").glob("*.traj"))


def cli_binary() -> Path:
    """The CLI to compare with: $OMNIDRIVE_CLI, else the newest of target/{release,debug}."""
    given = os.environ.get("OMNIDRIVE_CLI")
    if given:
        return Path(given)
    built = [p for p in (ROOT / "target/release/omnidrive", ROOT / "target/debug/omnidrive") if p.exists()]
    if not built:
        pytest.skip("no omnidrive binary: run `cargo build` first (scripts/test does)")
    return max(built, key=lambda p: p.stat().st_mtime)


def run_cli(*args: str, ok: bool = True) -> subprocess.CompletedProcess:
    out = subprocess.run([str(cli_binary()), *args], cwd=ROOT, capture_output=True, text=True)
    if ok and out.returncode != 0:
        raise AssertionError(f"omnidrive {' '.join(args)}: {out.returncode}: {out.stderr}")
    return out


def parse_csv(text: str) -> Dict[str, np.ndarray]:
    """A CSV text's columns; Python's float() reads each shortest round-trip number back to
    its very double."""
    rows: List[List[str]] = list(csv.reader(io.StringIO(text)))
    names, body = rows[0], rows[1:]
    return {n: np.array([float(r[k]) for r in body]) for k, n in enumerate(names)}


def heading_args(path: Path) -> List[str]:
    return ["--heading-unit", "deg"] if path.stem.endswith("_deg") else []


def groups(robot: Path) -> List[str]:
    """Every column group the robot can give (electrical needs motors, loads mass)."""
    import omnidrive

    r = omnidrive.Robot.from_yaml(robot)
    emit = ["state"]
    if all(w["motor"] for w in r.wheels) and r._native.has_mass:
        emit.append("electrical")
    if r._native.has_mass:
        emit.append("loads")
    return emit


def assert_bit_equal(actual: Dict[str, np.ndarray], expected: Dict[str, np.ndarray], what: str) -> None:
    assert list(actual) == list(expected), what
    for name, e in expected.items():
        a = actual[name]
        assert a.dtype == np.float64, (what, name)
        assert a.shape == e.shape, (what, name)
        same = a.view(np.uint64) == e.view(np.uint64)
        if not same.all():
            k = int(np.argmin(same))
            raise AssertionError(f"{what}: column {name}, row {k}: {a[k]!r} != {e[k]!r}")


@pytest.fixture(scope="session")
def root() -> Path:
    return ROOT


@pytest.fixture(autouse=True)
def in_the_repository(monkeypatch):
    """Paths in the tests are the repository's, as the README's commands write them."""
    monkeypatch.chdir(ROOT)
