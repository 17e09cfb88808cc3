"""toppra against `omnidrive retime` on the same path and the same number of grid points
(issue 20's benchmark; optional, never run by CI).

    REF=/work/ref/retime $REF/.venv/bin/python scripts/bench_toppra.py [N_POSES ...]

The path is the README's figure eight with N poses; the robot is the independent reference's
`tests/omni4_box.yaml` (the X-drive's speed and torque boxes, no motor or rolling resistance:
limits toppra takes as linear constraints), for both. `examples/retime_solver` gives the
product's grid size and the time of its passes (best of 20) and of its set-up; toppra gets the
reference's C2 geometry (the same not-a-knot spline in chord length) on a uniform grid of as
many points, interpolation discretisation, seidel solver: `compute_parameterization`, best of
3, its constraint set-up apart. The whole `omnidrive retime` process (read, solve, check,
repair, write) is timed too, median of 5.
"""
import os, subprocess, sys, tempfile, time

ref = os.environ.get("REF", "/work/ref/retime")
sys.path.insert(0, ref)
import numpy as np  # noqa: E402
import toppra as ta  # noqa: E402
import toppra.algorithm as talgo  # noqa: E402
import check, limits, optimum  # noqa: E402
from toppra_xcheck import Path, constraints  # noqa: E402

ta.setup_logging("WARNING")
root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
bin_ = os.path.join(root, "target/release/omnidrive")
solver = os.path.join(root, "target/release/examples/retime_solver")
robot = os.path.join(ref, "tests/omni4_box.yaml")
subprocess.run(["cargo", "build", "--release", "--quiet", "--bin", "omnidrive",
                "--example", "retime_solver"], cwd=root, check=True)
print(f"machine: {os.cpu_count()} cores, load average {open('/proc/loadavg').read().split()[:3]}")
print(f"{'poses':>7} {'grid':>6} {'passes s':>10} {'set-up s':>10} {'retime s':>10} "
      f"{'toppra s':>10} {'solver x':>9} {'process x':>9} {'dur':>8} {'toppra dur':>10}")
with tempfile.TemporaryDirectory() as d:
    for n in [int(a) for a in sys.argv[1:]] or [1000, 10000]:
        path = os.path.join(d, "eight.csv")
        subprocess.run([bin_, "gen", "lemniscate", "--radius", "1.5", "--duration", "8",
                        "--heading", "tangent", "--rate", str(n / 8), "-o", path], check=True)
        out = subprocess.run([solver, robot, path, "20", "0"], capture_output=True, text=True,
                             check=True).stdout.split()
        points, setup, passes, dur = int(out[1]), float(out[3]), float(out[5]), float(out[7])
        walls = []
        for _ in range(5):
            t0 = time.perf_counter()
            subprocess.run([bin_, "retime", "-q", "--margin", "0", "--robot", robot, path,
                            "-o", os.path.join(d, "out.csv")], check=True)
            walls.append(time.perf_counter() - t0)
        wall = sorted(walls)[2]
        rob = limits.load_robot(robot)
        _, q = check.read_pose_csv(path)
        seg = optimum.Segment(q, float(np.max(rob.Rdist)))
        grid = np.linspace(0.0, seg.L, points)
        best, tdur = np.inf, 0.0
        for _ in range(3):
            inst = talgo.TOPPRA(constraints(rob), Path(rob, seg), gridpoints=grid,
                                solver_wrapper="seidel")
            t0 = time.perf_counter()
            res = inst.compute_parameterization(0.0, 0.0)
            best = min(best, time.perf_counter() - t0)
            sd = res[1]
            tdur = float(np.sum(2 * np.diff(grid) / (sd[:-1] + sd[1:])))
        print(f"{n:>7} {points:>6} {passes:>10.6f} {setup:>10.6f} {wall:>10.4f} {best:>10.4f} "
              f"{best / passes:>9.1f} {best / wall:>9.1f} {dur:>8.4f} {tdur:>10.4f}")
