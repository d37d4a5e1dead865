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
    t = time.perf_counter()
    f()  # warm up
    if time.perf_counter() - t > 0.5:
        runs = 3  # seconds a call (6 x 12): three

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
    # The n-D code's Jacobians (issue #37), written beside the 3x6 one.
    import os
    base = os.path.dirname(sys.argv[1])
    for nd in ["nd_6x6", "nd_6x12"]:
        path = os.path.join(base, f"{nd}.json")
        if not os.path.exists(path):
            continue
        d = json.load(open(path))
        Jn = np.array(d["jacobian"])
        lo_n, hi_n = np.array(d["dq_min"]), np.array(d["dq_max"])
        f = lambda: velocity_polytope(Jn, hi_n, lo_n, options={"calculate_faces": True})
        plain = lambda: velocity_polytope(Jn, hi_n, lo_n)
        # Qhull may refuse the faces of a 6-D polytope (a topology
        # error); that is a result too, kept with the vertices' time.
        try:
            out[f"{nd}_pycapacity_faces_s"] = median_seconds(f)
        except Exception as e:  # noqa: BLE001 (scipy's QhullError)
            out[f"{nd}_pycapacity_faces_error"] = str(e).splitlines()[0][:200]
        try:
            out[f"{nd}_pycapacity_vertices_s"] = median_seconds(plain)
            out[f"{nd}_pycapacity_vertices"] = int(plain().vertices.shape[1])
        except Exception as e:  # noqa: BLE001
            out[f"{nd}_pycapacity_vertices_error"] = str(e).splitlines()[0][:200]
        if len(sys.argv) > 2:
            for name in ["summary", "boundary"]:
                est_path = f"{sys.argv[2]}/nd/{nd[3:]}_{name}/new/estimates.json"
                try:
                    est = json.load(open(est_path))
                except OSError:
                    continue
                ns = est["median"]["point_estimate"]
                out[f"{nd}_{name}_ns"] = ns
                py = out.get(f"{nd}_pycapacity_faces_s", out.get(f"{nd}_pycapacity_vertices_s"))
                if py is not None:
                    out[f"{nd}_{name}_ratio"] = py * 1e9 / ns
    print(json.dumps(out, indent=1))


main()
