#!/usr/bin/env python3
"""The Python package's speed (issue 25): in-process convert of N samples from numpy against
the CLI on the same samples as CSV, against a numpy implementation a user would write (also a
loose cross-check of the numbers), peak memory against the output's size, and two threads
against one.

    scripts/test --python        # once: the venv under target/python-venv
    (cd python && VIRTUAL_ENV=$PWD/../target/python-venv PATH=$PWD/../target/python-venv/bin:$PATH \
        CARGO_TARGET_DIR=$PWD/../target maturin develop --release)
    cargo build --release
    target/python-venv/bin/python scripts/bench_python.py [N]

Each figure is the median of 5 runs; memory is measured in a fresh process per case.
"""

from __future__ import annotations

import os
import statistics
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

import numpy as np

import omnidrive

ROOT = Path(__file__).resolve().parents[1]
CLI = ROOT / "target/release/omnidrive"
ROBOT = ROOT / "robots/mecanum.yaml"
N = int(sys.argv[1]) if len(sys.argv) > 1 and sys.argv[1].isdigit() else 1_000_000


def path(n: int):
    """A figure eight with a turning heading, at 1 kHz (as `omnidrive gen lemniscate`)."""
    t = np.arange(n) * 1e-3
    w = 2 * np.pi / 20.0
    s = np.sin(w * t)
    c = np.cos(w * t)
    x = 1.5 * c / (1 + s * s)
    y = 1.5 * s * c / (1 + s * s)
    phi = 0.3 * np.sin(0.5 * w * t)
    return t, x, y, phi


def median_time(f, runs=5):
    times = []
    for _ in range(runs):
        start = time.perf_counter()
        f()
        times.append(time.perf_counter() - start)
    return statistics.median(times), min(times), max(times)


def numpy_reference(robot: omnidrive.Robot, yaml: dict, t, x, y, phi):
    """What a user would write from SPEC 1.3 and 2: the wheel rows in the body frame, numpy's
    gradient for the derivatives, the body-frame pseudo-inverse once, rolling resistance by
    the sign of ω with the standstill band, wheel inertia by the gradient of ω."""
    dx, dy, dphi = (np.gradient(v, t, edge_order=2) for v in (x, y, phi))
    ddx, ddy, ddphi = (np.gradient(v, t, edge_order=2) for v in (dx, dy, dphi))
    c, s = np.cos(phi), np.sin(phi)
    u, v = c * dx + s * dy, -s * dx + c * dy  # body twist
    J0 = robot.J0
    omega = J0 @ np.vstack([u, v, dphi])  # N x samples
    M = float(yaml["mass"])
    radii = np.array([w["radius"] for w in robot.wheels])
    R = max(np.hypot(w["x"], w["y"]) for w in robot.wheels)
    Jr = float(yaml.get("inertia", 0.5 * M * R * R))
    Fx, Fy, Fphi = M * ddx, M * ddy, Jr * ddphi
    Fu, Fv = c * Fx + s * Fy, -s * Fx + c * Fy
    A0 = J0.T * radii  # 3 x N
    f = np.linalg.pinv(A0) @ np.vstack([Fu, Fv, Fphi])
    eta = float(yaml.get("rolling_resistance", 0.0))
    g = float(yaml.get("gravity", 9.80665))
    rolling = np.abs(radii[:, None] * omega) >= 1e-3
    sign = np.sign(omega) * rolling
    n = len(radii)
    inertia = np.array([w["inertia"] for w in robot.wheels])
    domega = np.gradient(omega, t, axis=1, edge_order=2)
    torque = radii[:, None] * (f + sign * M * g * eta / (n * radii[:, None])) + inertia[:, None] * domega
    names = [w["name"] for w in robot.wheels]
    out = {"t": t, "x": x, "y": y, "phi": phi, "dx": dx, "dy": dy, "dphi": dphi, "ddx": ddx, "ddy": ddy, "ddphi": ddphi}
    out.update({f"omega_{k}": omega[i] for i, k in enumerate(names)})
    out.update({f"torque_{k}": torque[i] for i, k in enumerate(names)})
    return out


def per_sample_reference(robot: omnidrive.Robot, yaml: dict, t, x, y, phi):
    """SPEC 2 transcribed sample by sample, as it reads: J(φ) = J0·diag(Rot(−φ), 1),
    A = Jᵀ·diag(r), f = A⁺·F with numpy's pinv at every sample."""
    dx, dy, dphi = (np.gradient(v, t, edge_order=2) for v in (x, y, phi))
    ddx, ddy, ddphi = (np.gradient(v, t, edge_order=2) for v in (dx, dy, dphi))
    J0, M = robot.J0, float(yaml["mass"])
    radii = np.array([w["radius"] for w in robot.wheels])
    R = max(np.hypot(w["x"], w["y"]) for w in robot.wheels)
    Jr = float(yaml.get("inertia", 0.5 * M * R * R))
    omega = np.empty((len(t), len(radii)))
    force = np.empty_like(omega)
    for k in range(len(t)):
        c, s = np.cos(phi[k]), np.sin(phi[k])
        J = J0 @ np.array([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]])
        omega[k] = J @ (dx[k], dy[k], dphi[k])
        force[k] = np.linalg.pinv(J.T * radii) @ (M * ddx[k], M * ddy[k], Jr * ddphi[k])
    return omega, force


def peak_rss_child(n: int):
    """(RSS before, peak RSS during, output size), MiB, of a fresh process that builds the
    path and converts it; the peak is reset after the path is built (/proc/self/clear_refs),
    so it is the conversion's own."""
    code = f"""
import sys
sys.path.insert(0, {str(ROOT / 'scripts')!r})
import bench_python as b, omnidrive
def status(key):
    for line in open("/proc/self/status"):
        if line.startswith(key):
            return int(line.split()[1]) / 1024
r = omnidrive.Robot.from_yaml({str(ROBOT)!r})
t, x, y, phi = b.path({n})
open("/proc/self/clear_refs", "w").write("5")
base = status("VmRSS:")
out = r.convert(t, x, y, phi, emit=("state",))
peak = status("VmHWM:")
print(base, peak, sum(a.nbytes for a in out.values()) / 2**20)
"""
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    return tuple(float(v) for v in out.stdout.split())


def main():
    import yaml as _yaml  # noqa: F401  (PyYAML comes with ray; only for the reference)

    robot = omnidrive.Robot.from_yaml(ROBOT)
    spec = _yaml.safe_load(ROBOT.read_text())
    t, x, y, phi = path(N)
    print(f"{N} samples, {ROBOT.name}, load {os.getloadavg()[0]:.2f}")

    with tempfile.TemporaryDirectory() as tmp:
        csv = Path(tmp) / "path.csv"
        # The same doubles as text: Python's repr is the shortest round trip, as the CLI writes.
        with open(csv, "w") as f:
            f.write("t,x,y,phi\n")
            for row in zip(t.tolist(), x.tolist(), y.tolist(), phi.tolist()):
                f.write(",".join(map(repr, row)) + "\n")
        back = omnidrive.read(csv)
        assert all(np.array_equal(back[k], v) for k, v in zip("t x y phi".split(), (t, x, y, phi)))
        out_csv = Path(tmp) / "out.csv"
        for emit, flags in ((("state",), ["--emit", "state"]), ((), [])):
            cli = median_time(lambda: subprocess.run(
                [str(CLI), "convert", "--robot", str(ROBOT), str(csv), "-o", str(out_csv), *flags], check=True))
            py = median_time(lambda: robot.convert(t, x, y, phi, emit=emit))
            label = "--emit state" if emit else "default columns"
            print(f"[{label}] CLI file→file {cli[0]:.3f} s (min {cli[1]:.3f}); "
                  f"Python from numpy {py[0]:.3f} s (min {py[1]:.3f}); ratio {cli[0] / py[0]:.2f}×")
        # The Python result against the CLI's file: to the last bit.
        subprocess.run([str(CLI), "convert", "--robot", str(ROBOT), str(csv), "-o", str(out_csv), "--emit", "state"], check=True)
        ours = robot.convert(t, x, y, phi)
        theirs = omnidrive.read(out_csv)
        assert all(np.array_equal(ours[k], theirs[k]) for k in theirs), "differs from the CLI"

    ref_time = median_time(lambda: numpy_reference(robot, spec, t, x, y, phi), runs=3)
    py = median_time(lambda: robot.convert(t, x, y, phi))
    ref = numpy_reference(robot, spec, t, x, y, phi)
    ours = robot.convert(t, x, y, phi)
    worst = {}
    for k in ours:
        scale = max(np.abs(ref[k]).max(), 1e-12)
        worst[k] = np.abs(ours[k] - ref[k]).max() / scale
    print(f"numpy reference {ref_time[0]:.3f} s; ratio {ref_time[0] / py[0]:.1f}×; "
          f"worst column-scaled difference {max(worst.values()):.2e} ({max(worst, key=worst.get)})")

    # The least time any implementation takes: writing the output's columns once, into fresh
    # memory, from values already computed (one multiply a column). 50x the vectorised numpy
    # would have to be faster than that.
    size = len(ours)
    def floor():
        src = t * 1.0
        return [np.multiply(src, 1.0) for _ in range(size)]
    write_once = median_time(floor)
    print(f"writing the {size} output columns once: {write_once[0]:.3f} s (min {write_once[1]:.3f}); "
          f"50× the vectorised numpy would be {ref_time[0] / 50:.3f} s")

    # The sample-by-sample transcription, timed on a slice and scaled (it is linear in N).
    k = min(N, 20_000)
    loop = median_time(lambda: per_sample_reference(robot, spec, t[:k], x[:k], y[:k], phi[:k]), runs=1)
    omega, _ = per_sample_reference(robot, spec, t[:k], x[:k], y[:k], phi[:k])
    part = robot.convert(t[:k], x[:k], y[:k], phi[:k])
    diff = max(np.abs(part[f"omega_{w['name']}"] - omega[:, i]).max() for i, w in enumerate(robot.wheels))
    scaled = loop[0] * N / k
    print(f"per-sample numpy (pinv at every sample) {scaled:.1f} s for {N} (timed on {k}); "
          f"ratio {scaled / py[0]:.0f}×; wheel speeds differ by ≤ {diff:.2e} rad/s")

    base, peak, size = peak_rss_child(N)
    print(f"memory: output {size:.1f} MiB; peak RSS {peak:.1f} MiB, before convert {base:.1f} MiB; "
          f"added {peak - base:.1f} MiB = {(peak - base) / size:.2f}× the output")

    # Like with like: a conversion on a thread of its own, then two threads at once (on the
    # main thread, glibc's main arena reuses the freed columns; another thread's arena maps
    # and faults in fresh pages each time, which is most of the difference between them).
    def threads(k):
        pool = [threading.Thread(target=robot.convert, args=(t, x, y, phi)) for _ in range(k)]
        for th in pool:
            th.start()
        for th in pool:
            th.join()
    main_thread = median_time(lambda: robot.convert(t, x, y, phi))
    one = median_time(lambda: threads(1))
    both = median_time(lambda: threads(2))
    print(f"threads: one conversion on its own thread {one[0]:.3f} s (on the main thread "
          f"{main_thread[0]:.3f} s), two at once {both[0]:.3f} s "
          f"({both[0] / one[0]:.2f}× one; {os.cpu_count()} cores)")


if __name__ == "__main__":
    main()
