#!/usr/bin/env python3
"""Renders one .bpt model with patchlight and with POV-Ray 3.7 side by side.

Both get the same camera, image size, 16 samples per pixel, two shadowless point lights and a
plastic finish; POV-Ray renders every patch as `bicubic_patch { type 1 u_steps 4 v_steps 4 }`
(its fastest setting that looks smooth) with `+A0.0 +AM1 +R4 +WT2` (4×4 non-adaptive
supersampling, 2 threads). Prints both whole-process wall times, their ratio and both peak
resident set sizes, all read from `/usr/bin/time -v`.

POV-Ray is not part of the default install. `--install-povray` installs the Debian package
`povray` with apt-get first (needs root); without it the script stops with a message if
`povray` is missing.

Run: bench/povray_compare.py --patchlight build/release/patchlight [--install-povray]
"""

import argparse
import math
import os
import re
import shlex
import shutil
import statistics
import subprocess
import sys
import tempfile


def read_bpt(path):
    """Returns [(degU, degV, [(x,y,z), ...] row-major)] from a .bpt file (polynomial only)."""
    with open(path) as f:
        tokens = f.read().split()
    pos = 0

    def take():
        nonlocal pos
        t = tokens[pos]
        pos += 1
        return t

    count = int(take())
    patches = []
    for _ in range(count):
        du, dv = int(take()), int(take())
        pts = [(float(take()), float(take()), float(take())) for _ in range((du + 1) * (dv + 1))]
        patches.append((du, dv, pts))
    return patches


def bounds(patches):
    lo = [math.inf] * 3
    hi = [-math.inf] * 3
    for _, _, pts in patches:
        for p in pts:
            for k in range(3):
                lo[k] = min(lo[k], p[k])
                hi[k] = max(hi[k], p[k])
    return lo, hi


def vec(v):
    return "<%.9g, %.9g, %.9g>" % tuple(v)


def write_pov(path, patches, eye, target, up, fov, width, height, lights, mat):
    """POV-Ray is left-handed; `right -x·aspect` makes its camera right-handed like ours, and its
    `angle` is the horizontal field of view: 2·atan(tan(vfov/2)·aspect)."""
    aspect = width / height
    hfov = math.degrees(2.0 * math.atan(math.tan(math.radians(fov) / 2.0) * aspect))
    ka, kd, ks, n = mat
    with open(path, "w") as f:
        f.write("#version 3.7;\nglobal_settings { assumed_gamma 1.0 ambient_light rgb 1 }\n")
        f.write("background { rgb 0 }\n")
        f.write("camera { perspective location %s sky %s up %s right <-%.9g, 0, 0> "
                "angle %.9g look_at %s }\n" % (vec(eye), vec(up), vec(up), aspect, hfov,
                                                vec(target)))
        for p in lights:
            f.write("light_source { %s rgb 1 shadowless }\n" % vec(p))
        f.write("#declare M = texture { pigment { rgb 0.8 } finish { ambient %g diffuse %g "
                "phong %g phong_size %g } }\n" % (ka, kd, ks, n))
        f.write("union {\n")
        for du, dv, pts in patches:
            if du != 3 or dv != 3:
                sys.exit("povray_compare: POV-Ray's bicubic_patch needs degree 3x3 patches")
            f.write("  bicubic_patch { type 1 u_steps 4 v_steps 4 flatness 0\n    ")
            f.write(",\n    ".join(", ".join(vec(p) for p in pts[4 * i:4 * i + 4])
                                   for i in range(4)))
            f.write("\n    texture { M } }\n")
        f.write("}\n")


def timed(cmd):
    """Runs cmd under /usr/bin/time -v; returns (wall seconds, peak RSS MB, stderr)."""
    r = subprocess.run(["/usr/bin/time", "-v"] + cmd, stdout=subprocess.PIPE,
                       stderr=subprocess.PIPE, text=True)
    if r.returncode != 0:
        sys.exit("povray_compare: failed (%d): %s\n%s" % (r.returncode, " ".join(cmd),
                                                          r.stderr[-2000:]))
    wall = re.search(r"Elapsed \(wall clock\) time \(h:mm:ss or m:ss\): (\S+)", r.stderr).group(1)
    secs = 0.0
    for part in wall.split(":"):
        secs = secs * 60.0 + float(part)
    rss = int(re.search(r"Maximum resident set size \(kbytes\): (\d+)", r.stderr).group(1))
    return secs, rss / 1024.0, r.stderr


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--model", default=os.path.join(here, "..", "samples", "models",
                                                    "teapot.bpt"))
    ap.add_argument("--patchlight", default=os.path.join(here, "..", "build", "release",
                                                         "patchlight"))
    ap.add_argument("--size", default="1920x1080")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--install-povray", action="store_true",
                    help="apt-get install povray first (optional, needs root)")
    ap.add_argument("--keep", help="directory to keep the .pov file and both images in")
    ap.add_argument("--repeat", type=int, default=3,
                    help="runs of each renderer, interleaved; the medians are compared")
    ap.add_argument("--show-commands", action="store_true", help="print both command lines")
    args = ap.parse_args()

    if args.install_povray and not shutil.which("povray"):
        subprocess.run(["apt-get", "install", "-y", "--no-install-recommends", "povray"],
                       check=True)
    if not shutil.which("povray"):
        sys.exit("povray_compare: povray not found; rerun with --install-povray (Debian package "
                 "'povray', not part of the default install)")

    width, height = (int(x) for x in args.size.lower().split("x"))
    patches = read_bpt(args.model)
    lo, hi = bounds(patches)
    # One explicit camera for both: the box centre, seen from a diagonal above, with the box's
    # bounding sphere filling the vertical 30° view.
    target = [(a + b) / 2.0 for a, b in zip(lo, hi)]
    radius = 0.5 * math.dist(lo, hi)
    fov = 30.0
    dist = radius / math.sin(math.radians(fov) / 2.0)
    d = [0.6, -0.75, 0.45]
    dn = math.sqrt(sum(x * x for x in d))
    eye = [t + dist * x / dn for t, x in zip(target, d)]
    up = [0.0, 0.0, 1.0]
    lights = [[t + dist * x for t, x in zip(target, off)]
              for off in ([-0.5, -1.0, 1.0], [1.0, -0.3, 0.6])]
    mat = (0.1, 0.7, 0.5, 40.0)  # patchlight's "plastic": ka kd ks n

    out = args.keep or tempfile.mkdtemp(prefix="povray_compare_")
    os.makedirs(out, exist_ok=True)
    pov = os.path.join(out, "scene.pov")
    write_pov(pov, patches, eye, target, up, fov, width, height, lights, mat)

    def csv(v):
        return ",".join("%.9g" % x for x in v)

    pl_cmd = [args.patchlight, "render", args.model, "-o", os.path.join(out, "patchlight.png"),
              "--size", args.size, "--spp", "16", "--threads", str(args.threads), "--eye",
              csv(eye), "--target", csv(target), "--up", csv(up), "--fov", str(fov),
              "--material", "%g,%g,%g,%g" % mat, "--quiet"]
    for p in lights:
        pl_cmd += ["--light", "point:" + csv(p)]
    pov_cmd = ["povray", "+I" + pov, "+O" + os.path.join(out, "povray.png"), "+W%d" % width,
               "+H%d" % height, "+A0.0", "+AM1", "+R4", "+WT%d" % args.threads, "-D", "+FN",
               "-GA"]

    if args.show_commands:
        print(" ".join(shlex.quote(c) for c in pl_cmd))
        print(" ".join(shlex.quote(c) for c in pov_cmd))
    # Interleaved, so that a change in the machine's load hits both renderers alike.
    pl_runs, pov_runs = [], []
    for _ in range(max(1, args.repeat)):
        pl_runs.append(timed(pl_cmd))
        pov_runs.append(timed(pov_cmd))
    pl_time = statistics.median(r[0] for r in pl_runs)
    pl_rss = max(r[1] for r in pl_runs)
    pov_time = statistics.median(r[0] for r in pov_runs)
    pov_rss = max(r[1] for r in pov_runs)
    print("model %s, %s, 16 spp, %d threads, %d patches" % (os.path.basename(args.model),
                                                          args.size, args.threads, len(patches)))
    print("runs of each: %d (wall: median, peak: max)" % len(pl_runs))
    print("patchlight  wall %7.2f s  peak %7.1f MB" % (pl_time, pl_rss))
    print("povray      wall %7.2f s  peak %7.1f MB" % (pov_time, pov_rss))
    print("ratio povray/patchlight %.2fx (issue 16's target: >= 50x)" % (pov_time / pl_time))
    print("files in %s" % out)


if __name__ == "__main__":
    main()
