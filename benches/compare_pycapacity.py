"""pycapacity's velocity polytope of the 3x6 Jacobian the polytope bench
measures, timed here, and the ratios against criterion's medians.

Run by scripts/bench-kernels (which installs pycapacity in a venv and runs
this before and after `cargo bench --bench polytope`):

    python benches/compare_pycapacity.py JACOBIAN.json [CRITERION_DIR]

Without CRITERION_DIR it prints pycapacity's medians as JSON; with it, it
also reads criterion's medians and prints the ratios.
"""

import json
import statistics
import sys
import time

import numpy as np
from pycapacity.robot import velocity_polytope


def median_seconds(f, runs=200):
    f()  # warm up
    times = []
    for _ in range(runs):
        t = time.perf_counter()
        f()
        times.append(time.perf_counter() - t)
    return statistics.median(times)


def main():
    data = json.load(open(sys.argv[1]))
    J = np.array(data["jacobian"])
    lo = np.array(data["dq_min"])
    hi = np.array(data["dq_max"])
    faces = lambda: velocity_polytope(J, hi, lo, options={"calculate_faces": True})
    plain = lambda: velocity_polytope(J, hi, lo)
    p = faces()
    out = {
        "pycapacity_faces_s": median_seconds(faces),
        "pycapacity_vertices_s": median_seconds(plain),
        "pycapacity_vertices": int(p.vertices.shape[1]),
    }
    if len(sys.argv) > 2:
        crit = sys.argv[2]
        for name in ["summary", "boundary", "boundary_into", "volume"]:
            path = f"{crit}/mixed_3x6/{name}/new/estimates.json"
            try:
                est = json.load(open(path))
            except OSError:
                continue
            ns = est["median"]["point_estimate"]
            out[f"{name}_ns"] = ns
            out[f"{name}_ratio"] = out["pycapacity_faces_s"] * 1e9 / ns
    print(json.dumps(out, indent=1))


main()
