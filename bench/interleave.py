#!/usr/bin/env python3
"""Whole-process timings of a few commands, interleaved, so that they share the machine's state.

This project's machine is a shared virtual machine whose speed drifts by up to 2x from one
minute to the next: two builds timed one after the other can differ by more than the change
between them. This runs every command once per round, in a different order each round (forward,
then backward), and reports per command the median wall time and the median CPU time (user +
system of the child, from getrusage), and each command's ratio to the first. Only ratios from
one run mean much; quote them with the machine's load (printed at the end).

    bench/interleave.py [--runs N] LABEL=COMMAND [LABEL=COMMAND ...]

COMMAND is run by the shell, its output discarded; a command that fails stops the run. Examples:

    # the start-up of two builds (docs/performance.md, "Highway's and Open MPI's libraries")
    bench/interleave.py --runs 31 \\
        "before=../old/build/release/patchlight render --size 64x36 -o a.png" \\
        "after=build/release/patchlight render --size 64x36 -o b.png"
    # two cores against one (issue 16's target: 1.9x for the whole process at 1280x720)
    bench/interleave.py --runs 15 \\
        "1-thread=build/release/patchlight render --size 1280x720 --threads 1 -o a.png" \\
        "2-threads=build/release/patchlight render --size 1280x720 --threads 2 -o b.png"
"""

import argparse
import os
import resource
import statistics
import subprocess
import sys
import time


def run_once(command):
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    done = subprocess.run(command, shell=True, stdout=subprocess.DEVNULL,
                          stderr=subprocess.PIPE, text=True)
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if done.returncode != 0:
        sys.exit(f"interleave.py: '{command}' exited with {done.returncode}:\n{done.stderr}")
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return wall, cpu


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--runs", type=int, default=11, help="rounds (default 11)")
    parser.add_argument("commands", nargs="+", metavar="LABEL=COMMAND")
    args = parser.parse_args()
    if args.runs < 1:
        sys.exit("interleave.py: --runs must be at least 1")
    specs = []
    for spec in args.commands:
        label, sep, command = spec.partition("=")
        if not sep or not label or not command:
            sys.exit(f"interleave.py: expected LABEL=COMMAND, got '{spec}'")
        specs.append((label, command))
    times = {label: [] for label, _ in specs}
    for r in range(args.runs):
        for label, command in (specs if r % 2 == 0 else specs[::-1]):
            times[label].append(run_once(command))
    first = specs[0][0]
    wall0 = statistics.median(w for w, _ in times[first])
    cpu0 = statistics.median(c for _, c in times[first])
    width = max(len(label) for label, _ in specs)
    print(f"{args.runs} interleaved runs each; medians")
    for label, _ in specs:
        wall = statistics.median(w for w, _ in times[label])
        cpu = statistics.median(c for _, c in times[label])
        print(f"{label:<{width}}  wall {wall:8.4f} s  cpu {cpu:8.4f} s  "
              f"{first}/this: wall {wall0 / wall:5.3f}x  cpu {cpu0 / cpu:5.3f}x")
    print("load average %.2f %.2f %.2f" % os.getloadavg())


if __name__ == "__main__":
    main()
