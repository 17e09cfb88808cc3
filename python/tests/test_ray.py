"""omnidrive.ray on a real local Ray cluster: a head node and a second worker node on
this host (Ray's cluster utilities start both as separate raylets), the shipped trajectories
converted one task per file, every Parquet output equal to the CLI's on the same file."""

from __future__ import annotations

import shutil
from pathlib import Path

import pandas as pd
import pyarrow.parquet as pq
import pytest

from conftest import CSV_PATHS, ROOT, TRAJ_PATHS, assert_bit_equal, groups, parse_csv, run_cli

ray = pytest.importorskip("ray")
pytestmark = pytest.mark.ray


@pytest.fixture(scope="module")
def cluster():
    from ray.cluster_utils import Cluster

    c = Cluster(
        initialize_head=True,
        head_node_args={"num_cpus": 1, "include_dashboard": False},
    )
    c.add_node(num_cpus=1)
    c.wait_for_nodes()
    # Both raylets and the driver on this host. (Ray 2.61 rewrites 127.0.0.1 in a driver's
    # address to the host's own, so nodes bound to loopback alone cannot be joined: the nodes
    # bind the host's address, which never leaves the machine either.)
    ray.init(address=c.address, log_to_driver=False)
    yield c
    ray.shutdown()
    c.shutdown()


@pytest.mark.parametrize("robot", ["mecanum", "omni4_dc"])
def test_a_cluster_converts_every_file_as_the_cli_does(cluster, robot, tmp_path):
    import omnidrive.ray

    robot_path = ROOT / f"robots/{robot}.yaml"
    emit = groups(robot_path)
    bad = tmp_path / "in" / "broken.csv"
    bad.parent.mkdir()
    bad.write_text("t,x,y,phi\n0,0,0,0\n0.1,abc,0,0\n0.2,0,0,0\n")
    inputs = [*CSV_PATHS, *TRAJ_PATHS, bad]
    out = tmp_path / "out"
    summary = omnidrive.ray.convert(inputs, robot_path, out, emit=emit, address=cluster.address)
    alive = [n for n in ray.nodes() if n["Alive"]]
    assert len(alive) == 2

    assert list(summary.columns) == ["file", "rows", "verdict", "slowdown", "warnings", "error"]
    assert list(summary["file"]) == [str(p) for p in inputs]
    for row in summary.itertuples():
        path = row.file
        if path == str(bad):
            assert row.verdict == "error" and "line 3, column 'x'" in row.error
            assert not (out / "broken.parquet").exists()
            continue
        assert pd.isna(row.error), row.error
        cli = run_cli("convert", "--robot", str(robot_path), path, "--emit", ",".join(emit))
        expected = parse_csv(cli.stdout)
        # The file's warnings are the CLI's, up to how each says to fix them.
        said = [w.split(" Then pass")[0] for w in row.warnings.splitlines()]
        told = [
            line[len("omnidrive: warning: "):].split(" Then pass")[0]
            for line in cli.stderr.splitlines()
        ]
        assert said == told, path
        table = pq.read_table(out / f"{Path(path).stem}.parquet")
        assert table.column("file").to_pylist() == [path] * table.num_rows
        columns = {n: table.column(n).to_numpy() for n in table.column_names if n != "file"}
        assert_bit_equal(columns, expected, f"{robot} × {path} on the cluster")
        assert row.rows == table.num_rows
        check = run_cli("check", "--robot", str(robot_path), path, "--json", ok=False)
        assert row.verdict == ("ok" if check.returncode == 0 else "limit exceeded")
    # jittered_deg.csv, in degrees and read as radians, warns: the comparison above is not empty.
    assert (summary["warnings"] != "").sum() == 1
    written = pq.read_table(out / "_summary.parquet").to_pandas()
    assert list(written["file"]) == list(summary["file"])


def test_a_folder_is_its_files_and_names_are_kept_apart(cluster, tmp_path):
    import omnidrive.ray

    folder = tmp_path / "paths"
    folder.mkdir()
    for p in CSV_PATHS[:2]:
        shutil.copy(p, folder / p.name)
    (folder / "notes.txt").write_text("not a path")
    summary = omnidrive.ray.convert(folder, ROOT / "robots/kiwi.yaml", tmp_path / "o", address=cluster.address)
    assert sorted(summary["file"]) == sorted(str(folder / p.name) for p in CSV_PATHS[:2])
    twin = tmp_path / "twin"
    twin.mkdir()
    shutil.copy(CSV_PATHS[0], twin / CSV_PATHS[0].name)
    with pytest.raises(ValueError, match="would both be written"):
        omnidrive.ray.convert([CSV_PATHS[0], twin / CSV_PATHS[0].name], ROOT / "robots/kiwi.yaml", tmp_path / "o")


def test_strict_makes_a_files_warning_its_error_and_spares_the_others(cluster, tmp_path):
    import omnidrive.ray

    deg, plain = ROOT / "trajectories/jittered_deg.csv", ROOT / "trajectories/s_curve.csv"
    out = tmp_path / "o"
    summary = omnidrive.ray.convert(
        [deg, plain], ROOT / "robots/kiwi.yaml", out, strict=True, address=cluster.address
    )
    bad, good = summary.itertuples()
    assert bad.verdict == "error"
    assert "is it in degrees?" in bad.error and bad.error.endswith("(an error with strict)")
    assert not (out / "jittered_deg.parquet").exists()
    assert good.verdict == "ok" and pd.isna(good.error) and (out / "s_curve.parquet").exists()
