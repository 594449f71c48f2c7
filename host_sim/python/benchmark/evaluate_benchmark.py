#!/usr/bin/env python3
"""cdpr.cable.evaluate over N points in one call vs the C++ loop over the same points (evaluate_loop.cc), same
run, same machine, float32 and float64, order 3. Measured, never asserted (the issue's target: Python <= 2x).

  PYTHONPATH=build/host/host_sim/python /usr/bin/python3 host_sim/python/benchmark/evaluate_benchmark.py \
      --loop build/host/host_sim/python/cdpr_python_evaluate_loop [--n 1000000] [--repeat 7]

The points cover the model's precision domain (cable/catenary.h: xb 0.1..30 m, zb -15..15 m, tbx 10..20000 N,
CoGiRo's cable), as per-point arrays for all five inputs, the same bytes for both sides. Each side reports the
best of --repeat passes; the Python figures include everything a caller pays (argument checks, and either new
output arrays or, with out=, the reuse of an earlier call's). Each Python figure is set beside the C++ loop that
does the same with its memory: outputs reused, or outputs allocated (and first touched) in every pass.
"""
import argparse
import json
import os
import subprocess
import tempfile
import time

import numpy as np

import cdpr


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--loop", required=True, help="the cdpr_python_evaluate_loop executable")
    parser.add_argument("--n", type=int, default=1_000_000)
    parser.add_argument("--repeat", type=int, default=7)
    args = parser.parse_args()
    rng = np.random.default_rng(2026)
    n = args.n
    points = np.stack([10 ** rng.uniform(1, np.log10(20000), n), rng.uniform(0.1, 30, n), rng.uniform(-15, 15, n),
                       np.full(n, 0.62784), np.full(n, 35e9 * 8.2051e-6)])
    print(f"cdpr.cable.evaluate vs the C++ loop, {n} points, order 3, best of {args.repeat}")
    for dtype, scalar in ((np.float32, "float"), (np.float64, "double")):
        data = np.ascontiguousarray(points.astype(dtype))
        with tempfile.TemporaryDirectory() as tmp:
            path, result_path = os.path.join(tmp, "points.bin"), os.path.join(tmp, "results.bin")
            data.tofile(path)
            command = [args.loop, "--scalar", scalar, "--n", str(n), "--points", path, "--out", result_path,
                       "--repeat", str(args.repeat)]
            out = subprocess.run(command, capture_output=True, text=True, check=True, timeout=600)
            results = np.fromfile(result_path, dtype=np.uint8)
        cpp = json.loads(out.stdout)
        cpp_status, cpp_length = results[:n], results[n:].view(dtype)
        best = best_out = float("inf")
        for _ in range(args.repeat):
            start = time.perf_counter()
            e = cdpr.cable.evaluate(data[0], data[1], data[2], data[3], data[4], 3, errors="status")
            best = min(best, time.perf_counter() - start)
        for _ in range(args.repeat):
            start = time.perf_counter()
            cdpr.cable.evaluate(data[0], data[1], data[2], data[3], data[4], 3, errors="status", out=e)
            best_out = min(best_out, time.perf_counter() - start)
        ok = e.status == 0
        # The same points through the same template: the same statuses and the same lengths, bit for bit.
        same = np.array_equal(e.status, cpp_status) and np.array_equal(e.unstrained_length[ok], cpp_length[ok])
        reused, fresh = cpp["reused_output_s"], cpp["fresh_output_s"]
        print(f"  {scalar}: {cpp['failed']} points rejected by both sides, results "
              f"{'identical' if same else 'DIFFER'}\n"
              f"    C++ loop, outputs allocated once     {reused * 1e3:8.1f} ms\n"
              f"    C++ loop, outputs allocated per pass {fresh * 1e3:8.1f} ms\n"
              f"    Python call with out=                {best_out * 1e3:8.1f} ms   "
              f"{best_out / reused:.2f} x the first\n"
              f"    Python call, new outputs             {best * 1e3:8.1f} ms   {best / fresh:.2f} x the second, "
              f"{best / reused:.2f} x the first")


if __name__ == "__main__":
    main()
