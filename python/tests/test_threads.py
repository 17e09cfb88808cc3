"""The GIL is released while Rust computes: Python code runs during a conversion, and two
threads convert side by side."""

from __future__ import annotations

import threading
import time

import numpy as np

import omnidrive


def big_path(n=400_000):
    t = np.arange(n) * 0.001
    return t, np.sin(t), np.cos(0.5 * t), 0.2 * t


def test_python_runs_while_rust_converts():
    r = omnidrive.Robot.from_yaml("robots/mecanum.yaml")
    t, x, y, phi = big_path()
    done = threading.Event()
    ticks = []

    def work():
        r.convert(t, x, y, phi, emit=("state",))
        done.set()

    worker = threading.Thread(target=work)
    start = time.perf_counter()
    worker.start()
    # Counting in Python while the worker converts: with the GIL held for the whole
    # conversion, this loop would not run until the conversion ended.
    while not done.is_set():
        ticks.append(time.perf_counter())
    worker.join()
    elapsed = time.perf_counter() - start
    assert elapsed > 0.01
    # The main thread ran throughout: no gap near the conversion's length.
    gaps = np.diff([start] + ticks)
    assert len(ticks) > 1000, len(ticks)
    assert gaps.max() < 0.5 * elapsed, (gaps.max(), elapsed)


def test_two_threads_convert_at_once_and_agree():
    r = omnidrive.Robot.from_yaml("robots/mecanum.yaml")
    t, x, y, phi = big_path(200_000)
    results = [None, None]
    inside = [0]
    overlap = [False]
    lock = threading.Lock()

    def work(k):
        with lock:
            inside[0] += 1
        results[k] = r.convert(t, x, y, phi)
        with lock:
            if inside[0] == 2:
                overlap[0] = True
            inside[0] -= 1

    threads = [threading.Thread(target=work, args=(k,)) for k in range(2)]
    for th in threads:
        th.start()
    for th in threads:
        th.join()
    for name in results[0]:
        assert np.array_equal(results[0][name], results[1][name])
    assert overlap[0], "the second conversion started only after the first ended"
