#!/usr/bin/env python3
"""Cost grows with the visible work, not with the model count. Three measurements, each of
whole `patchlight render` processes (wall time and peak resident memory, medians of --repeat
interleaved runs), framed automatically:

  grid       one teapot filling a 1920x1080 frame at 16 spp, then COLUMNSxROWS teapots on the
             floor filling the same frame (--grid, default 40x25 = 1000; target <= ~10x one);
  block      one teapot filling a 960x540 frame at 4 spp, then an NxNxN block of teapots filling
             it (--block, default 10x10x10 = 1000; issue 16's target: <= 4x one, peak < 100 MB);
  instances  blocks of one teapot model referenced by N objects (--instances, default
             1000,10000,100000 teapots, 960x540 at 4 spp): the growth of peak memory per
             instance (target <= ~4 KB) and of time per instance between the sizes (linear).

Run: bench/teapot_grid.py --patchlight build/release/patchlight [--only grid,block,instances]
     [--grid 40x25] [--block 10x10x10] [--instances 1000,10000,100000] [--repeat 3]
"""

import argparse
import json
import math
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time


def floor_scene(columns, rows):
    # Teapots on the floor (z up), 7 x 5 units apart (a teapot is about 6 x 4 x 3); no camera,
    # so patchlight frames the whole grid the way it frames a single teapot.
    return {"objects": [{"model": "builtin:teapot", "translate": [7.0 * i, 5.0 * j, 0.0]}
                        for j in range(rows) for i in range(columns)]}


def block_scene(nx, ny, nz):
    # A 3-D block, 7 x 5 x 4 units apart: seen from the framing's viewpoint (in front and above)
    # most teapots are behind others.
    return {"objects": [{"model": "builtin:teapot", "translate": [7.0 * i, 5.0 * j, 4.0 * k]}
                        for k in range(nz) for j in range(ny) for i in range(nx)]}


def block_dims(n):
    """Three factors of about n^(1/3) whose product is close to n."""
    a = max(1, round(n ** (1.0 / 3.0)))
    b = a
    c = max(1, round(n / (a * b)))
    return a, b, c


def run(cmd, tmp):
    """Wall seconds, peak RSS in MB (this child's own, from wait4) and the micropolygon count."""
    err_path = os.path.join(tmp, "stderr.txt")
    with open(err_path, "w") as err:
        start = time.perf_counter()
        child = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=err)
        _, status, usage = os.wait4(child.pid, 0)
        wall = time.perf_counter() - start
    child.returncode = os.waitstatus_to_exitcode(status)
    with open(err_path) as f:
        stderr = f.read()
    if child.returncode != 0:
        sys.exit(f"teapot_grid: {' '.join(cmd)} failed:\n{stderr}")
    found = re.search(r"(\d+) micropolygons", stderr)
    return wall, usage.ru_maxrss / 1024.0, int(found.group(1)) if found else 0


def measure(named_cmds, repeat, tmp):
    """Interleaved runs: {name: (median wall, median peak MB, micropolygons)}."""
    runs = {name: [] for name, _ in named_cmds}
    for _ in range(repeat):
        for name, cmd in named_cmds:
            runs[name].append(run(cmd, tmp))
    return {name: (statistics.median(r[0] for r in rs), statistics.median(r[1] for r in rs),
                   rs[0][2]) for name, rs in runs.items()}


def write_scene(tmp, name, scene):
    path = os.path.join(tmp, name + ".json")
    with open(path, "w") as f:
        json.dump(scene, f)
    return path


def render_cmd(patchlight, tmp, what, extra):
    return [patchlight, "render", what, "-o", os.path.join(tmp, "out.png")] + extra


def print_row(label, result):
    wall, mb, mp = result
    print(f"{label:<34} wall {wall:7.3f} s  peak {mb:7.1f} MB  {mp:>9} micropolygons")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--patchlight", default="build/release/patchlight")
    parser.add_argument("--only", default="grid,block,instances")
    parser.add_argument("--grid", default="40x25", help="COLUMNSxROWS (default 40x25 = 1000)")
    parser.add_argument("--block", default="10x10x10", help="NXxNYxNZ (default 10x10x10)")
    parser.add_argument("--instances", default="1000,10000,100000")
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    only = set(args.only.split(","))
    with tempfile.TemporaryDirectory() as tmp:
        if "grid" in only:
            columns, rows = (int(x) for x in args.grid.lower().split("x"))
            scene = write_scene(tmp, "grid", floor_scene(columns, rows))
            r = measure([("one", render_cmd(args.patchlight, tmp, "builtin:teapot", [])),
                         ("grid", render_cmd(args.patchlight, tmp, scene, []))], args.repeat, tmp)
            print("grid: 1920x1080, 16 spp")
            print_row("1 teapot", r["one"])
            print_row(f"{columns * rows} teapots ({columns}x{rows})", r["grid"])
            print(f"ratio {r['grid'][0] / r['one'][0]:.2f}x (target <= ~10x)")
        small = ["--size", "960x540", "--spp", "4"]
        if "block" in only:
            nx, ny, nz = (int(x) for x in args.block.lower().split("x"))
            scene = write_scene(tmp, "block", block_scene(nx, ny, nz))
            r = measure([("one", render_cmd(args.patchlight, tmp, "builtin:teapot", small)),
                         ("block", render_cmd(args.patchlight, tmp, scene, small))],
                        args.repeat, tmp)
            print("block: 960x540, 4 spp")
            print_row("1 teapot", r["one"])
            print_row(f"{nx * ny * nz} teapots ({nx}x{ny}x{nz})", r["block"])
            print(f"ratio {r['block'][0] / r['one'][0]:.2f}x (target <= 4x), "
                  f"peak {r['block'][1]:.1f} MB (target < 100 MB)")
        if "instances" in only:
            sizes = [int(x) for x in args.instances.split(",")]
            cmds, counts = [], {}
            for n in sizes:
                dims = block_dims(n)
                counts[n] = math.prod(dims)
                scene = write_scene(tmp, f"inst{n}", block_scene(*dims))
                cmds.append((n, render_cmd(args.patchlight, tmp, scene, small)))
            r = measure(cmds, args.repeat, tmp)
            print("instances: one teapot model, NxNxN blocks, 960x540, 4 spp")
            for n in sizes:
                print_row(f"{counts[n]} instances", r[n])
            for a, b in zip(sizes, sizes[1:]):
                dn = counts[b] - counts[a]
                print(f"{counts[a]} -> {counts[b]}: "
                      f"{1024.0 * 1024.0 * (r[b][1] - r[a][1]) / dn:.0f} bytes/instance, "
                      f"{1e6 * (r[b][0] - r[a][0]) / dn:.2f} us/instance (target <= ~4096 B)")


if __name__ == "__main__":
    main()
