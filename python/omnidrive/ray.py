"""Batch conversion beyond one machine, on Ray Data: one task per file, each file's
conversion written as Parquet (the CLI's columns plus ``file``), and a summary table.

    >>> import omnidrive.ray
    >>> summary = omnidrive.ray.convert("logs/", "robots/mecanum.yaml", "out/",
    ...                                 address="auto")   # an existing cluster

``inputs`` is a folder (its ``.csv``, ``.tsv`` and ``.traj`` files), a list of paths, or an
object-store prefix (``s3://bucket/paths/``, anything ``pyarrow.fs`` opens); ``out_dir`` may
be an object-store prefix too. As ``omnidrive convert A.csv B.csv --out-dir DIR`` does, two
inputs with the same file name are refused before any work starts, and a bad file does not
stop the others: its summary row has its error, and nothing is written for it.
"""

from __future__ import annotations

import os
import posixpath
import tempfile
import warnings
from typing import Any, Dict, List, Optional, Sequence, Union

import omnidrive

__all__ = ["convert"]

SUFFIXES = (".csv", ".tsv", ".traj")
SUMMARY = "_summary.parquet"


def _is_uri(path: str) -> bool:
    return "://" in path


def _list_inputs(inputs: Union[str, "os.PathLike[str]", Sequence[Any]]) -> List[str]:
    if not isinstance(inputs, (str, os.PathLike)):
        return [os.fspath(p) for p in inputs]
    root = os.fspath(inputs)
    if _is_uri(root):
        import pyarrow.fs as pafs

        fs, base = pafs.FileSystem.from_uri(root)
        infos = fs.get_file_info(pafs.FileSelector(base, recursive=False))
        scheme = root.split("://", 1)[0]
        return sorted(
            f"{scheme}://{i.path}" for i in infos if i.is_file and i.path.lower().endswith(SUFFIXES)
        )
    if os.path.isdir(root):
        names = sorted(n for n in os.listdir(root) if n.lower().endswith(SUFFIXES))
        return [os.path.join(root, n) for n in names]
    return [root]


def _stem(path: str) -> str:
    name = posixpath.basename(path.rstrip("/")) if _is_uri(path) else os.path.basename(path)
    return os.path.splitext(name)[0]


def _robot_text(robot: Union["omnidrive.Robot", str, "os.PathLike[str]"], strict: bool) -> str:
    if isinstance(robot, omnidrive.Robot):
        if strict and robot.warnings:
            raise omnidrive.OmnidriveWarning(f"{robot.warnings[0]} (an error with strict)")
        return robot.yaml
    with warnings.catch_warnings():
        if strict:
            warnings.simplefilter("error", omnidrive.OmnidriveWarning)
        omnidrive.Robot.from_yaml(robot)  # refused here, before any task, if it is bad
    text = os.fspath(robot)
    if "\n" not in text and os.path.exists(text):
        with open(text, encoding="utf-8") as f:
            return f.read()
    return text


def _convert_one(
    row: Dict[str, Any], yaml: str, out_dir: str, options: Dict[str, Any], strict: bool = False
) -> Dict[str, Any]:
    """One file: convert and check it, write its Parquet, give its summary row."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    path = row["file"]
    summary: Dict[str, Any] = {
        "file": path, "rows": 0, "verdict": "error", "slowdown": None, "warnings": "", "error": None,
    }
    said = []
    local = path
    try:
        # The robot's own warnings were said once, before any task (_robot_text).
        robot = omnidrive.Robot._from_text(yaml)
        with tempfile.TemporaryDirectory() as tmp:
            if _is_uri(path):
                import pyarrow.fs as pafs

                fs, src = pafs.FileSystem.from_uri(path)
                local = os.path.join(tmp, posixpath.basename(src))
                with fs.open_input_stream(src) as f, open(local, "wb") as out:
                    out.write(f.read())
            with warnings.catch_warnings(record=True) as said:
                warnings.simplefilter("error" if strict else "always", omnidrive.OmnidriveWarning)
                columns = robot.convert(local, **options)
                check_options = {k: v for k, v in options.items() if k != "emit"}
                # check sees the same input: its warnings are convert's again.
                with warnings.catch_warnings():
                    warnings.simplefilter("ignore", omnidrive.OmnidriveWarning)
                    report = robot.check(local, **check_options)
        table = pa.table(columns)
        table = table.append_column("file", pa.array([path] * table.num_rows, pa.string()))
        target = _join(out_dir, _stem(path) + ".parquet")
        fs, where = _filesystem(target)
        pq.write_table(table, where, filesystem=fs)
        summary.update(rows=table.num_rows, verdict=report.verdict, slowdown=report.slowdown)
    except (omnidrive.InputError, omnidrive.OmnidriveWarning, OSError) as e:
        error = str(e) + (" (an error with strict)" if isinstance(e, Warning) else "")
        summary["error"] = error.replace(local, path)
    # An object-store input was read from a temporary copy: the messages name the input.
    summary["warnings"] = "\n".join(
        str(w.message).replace(local, path)
        for w in said
        if issubclass(w.category, omnidrive.OmnidriveWarning)
    )
    return summary


def _join(base: str, name: str) -> str:
    return base.rstrip("/") + "/" + name if _is_uri(base) else os.path.join(base, name)


def _filesystem(target: str):
    if _is_uri(target):
        import pyarrow.fs as pafs

        return pafs.FileSystem.from_uri(target)
    return None, target


def convert(
    inputs: Union[str, "os.PathLike[str]", Sequence[Union[str, "os.PathLike[str]"]]],
    robot: Union["omnidrive.Robot", str, "os.PathLike[str]"],
    out_dir: Union[str, "os.PathLike[str]"],
    *,
    emit: Sequence[str] = ("state",),
    address: Optional[str] = None,
    strict: bool = False,
    **options: Any,
):
    """Converts every input on a Ray cluster, one task per file, into ``out_dir/<name>.parquet``
    (the columns of ``omnidrive convert``, and ``file``); returns the summary as a pandas
    DataFrame (file, rows, verdict, slowdown, warnings: the file's OmnidriveWarnings one a
    line, error), also written to
    ``out_dir/_summary.parquet``. ``address`` is the cluster's (``"auto"``, ``"ray://…"``,
    ``"HOST:PORT"``); without one, a Ray already started in this process is used, or a local
    one is started. ``strict`` makes a file's warnings its error, as the CLI's ``--strict``
does (nothing is written for it). ``options`` are ``Robot.convert``'s keywords (``window``, ``heading_unit``, …)."""
    import pandas as pd
    import pyarrow as pa
    import pyarrow.parquet as pq
    import ray

    files = _list_inputs(inputs)
    if not files:
        raise omnidrive.InputError(f"{os.fspath(inputs)}: no .csv, .tsv or .traj files")
    seen: Dict[str, str] = {}
    for f in files:
        stem = _stem(f)
        if stem in seen:
            raise omnidrive.InputError(
                f"{seen[stem]} and {f} would both be written to {stem}.parquet: rename one"
            )
        seen[stem] = f
    yaml = _robot_text(robot, strict)
    out = os.fspath(out_dir)
    if not _is_uri(out):
        os.makedirs(out, exist_ok=True)
        out = os.path.abspath(out)
    files = [f if _is_uri(f) else os.path.abspath(f) for f in files]
    options = dict(options, emit=tuple(emit))

    if not ray.is_initialized():
        ray.init(address=address, ignore_reinit_error=True, log_to_driver=False)
    ctx = ray.data.DataContext.get_current()
    ctx.enable_progress_bars = False
    dataset = ray.data.from_items([{"file": f} for f in files], override_num_blocks=len(files))
    rows = dataset.map(
        _convert_one,
        fn_kwargs={"yaml": yaml, "out_dir": out, "options": options, "strict": strict},
        num_cpus=1,
    ).take_all()
    by_file = {r["file"]: r for r in rows}
    summary = pd.DataFrame(
        [by_file[f] for f in files],
        columns=["file", "rows", "verdict", "slowdown", "warnings", "error"],
    )
    fs, where = _filesystem(_join(out, SUMMARY))
    pq.write_table(pa.Table.from_pandas(summary, preserve_index=False), where, filesystem=fs)
    return summary
