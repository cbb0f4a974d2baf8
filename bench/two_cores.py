#!/usr/bin/env python3
"""What a second core gives the render, next to what it gives a perfectly split loop.

Issue 16 asks two cores to render at least 1.9x as fast as one (the whole process, the default
teapot at 1280x720). On a shared virtual machine the second core is not always a whole core:
the host runs other work beside it. So each set here measures, in the same minute:

  ceiling  BM_SplitFma (bench/peak_bench.cpp): a fixed register-resident FMA loop split evenly
           over 1 and 2 threads, timed to the end of the slower half; the flop/s ratio is what
           a perfectly split, FMA-bound job gains from the second core at that moment (a job
           that leans less on the FMA pipes may gain a little more if the host shares them);
  render   `patchlight render --size WxH --threads 1` and `--threads 2`, interleaved as
           bench/interleave.py does; the ratio of the median wall times.

    bench/two_cores.py [--sets 6] [--runs 11] [--size 1280x720]
        [--patchlight build/release/patchlight] [--bench build/release/bench/patchlight_bench]
"""

import argparse
import csv
import io
import os
import shlex
import statistics
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from interleave import run_once  # noqa: E402


def ceiling(bench, runs):
    """Median flop/s with 2 threads over that with 1 (BM_SplitFma, interleaved repetitions)."""
    out = subprocess.run(
        [bench, "--benchmark_filter=SplitFma", f"--benchmark_repetitions={runs}",
         "--benchmark_enable_random_interleaving=true", "--benchmark_report_aggregates_only=true",
         "--benchmark_format=csv"], capture_output=True, text=True)
    if out.returncode != 0:
        sys.exit(f"two_cores.py: {bench} exited with {out.returncode}:\n{out.stderr}")
    # The medians of the repetitions; with one repetition, Google Benchmark reports the run alone.
    medians = {}
    for row in csv.DictReader(io.StringIO(out.stdout)):
        name = row["name"]
        if name.endswith("_median") or (runs == 1 and name.endswith("/manual_time")):
            medians[1 if "threads:1" in name else 2] = float(row["flop/s"])
    if set(medians) != {1, 2}:
        sys.exit(f"two_cores.py: no BM_SplitFma medians in the output of {bench}")
    return medians[2] / medians[1]


def render_ratio(patchlight, size, runs, tmp):
    """Median wall time with 1 thread over that with 2, interleaved (forward, then backward)."""
    commands = {t: f"{shlex.quote(patchlight)} render -q --size {shlex.quote(size)} --threads {t} "
                   f"-o {shlex.quote(os.path.join(tmp, f't{t}.png'))}" for t in (1, 2)}
    walls = {1: [], 2: []}
    for r in range(runs):
        for t in ((1, 2) if r % 2 == 0 else (2, 1)):
            walls[t].append(run_once(commands[t])[0])
    return statistics.median(walls[1]) / statistics.median(walls[2]), statistics.median(walls[1])


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--sets", type=int, default=6, help="sets (default 6)")
    parser.add_argument("--runs", type=int, default=11, help="runs per set (default 11)")
    parser.add_argument("--size", default="1280x720", help="render size (default 1280x720)")
    parser.add_argument("--patchlight", default="build/release/patchlight")
    parser.add_argument("--bench", default="build/release/bench/patchlight_bench")
    args = parser.parse_args()
    if args.sets < 1 or args.runs < 1:
        sys.exit("two_cores.py: --sets and --runs must be at least 1")
    for path in (args.patchlight, args.bench):
        if not os.access(path, os.X_OK):
            sys.exit(f"two_cores.py: {path}: not an executable (build it first: make build)")
    print("set  time      ceiling  render  render/ceiling  1-thread render")
    ceilings, renders = [], []
    with tempfile.TemporaryDirectory() as tmp:
        for s in range(1, args.sets + 1):
            c = ceiling(args.bench, args.runs)
            r, one = render_ratio(args.patchlight, args.size, args.runs, tmp)
            ceilings.append(c)
            renders.append(r)
            print(f"{s:>3}  {time.strftime('%H:%M:%S')}  {c:6.3f}x {r:6.3f}x  {r / c:9.3f}"
                  f"       {one:.4f} s", flush=True)
    print(f"medians of the sets: ceiling {statistics.median(ceilings):.3f}x, render "
          f"{statistics.median(renders):.3f}x; load average %.2f %.2f %.2f" % os.getloadavg())


if __name__ == "__main__":
    main()
