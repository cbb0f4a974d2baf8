#!/usr/bin/env python3
"""render --region and merge through the program: regions of the built-in teapot (160x120,
4 spp) in 2x2, one-pixel-wide, overlapping and 3x1 splits, merged by `patchlight merge`, equal
the whole render: PNG byte for byte (the merge writes the whole render's file), EXR in every
value of every channel (idiff -fail 0; the EXR header's DateTime differs), EXR regions merged
into a PNG in every pixel, and oiiotool's `--paste:mergeroi=1:all=1 +0+0` assembles the EXR
regions too (skipped, and said, without oiiotool/idiff).

Usage: cli_region_test.py PATCHLIGHT
"""
import os
import shutil
import subprocess
import sys
import tempfile

FRAME = ["--size", "160x120", "--spp", "4", "-q"]
# Every split is also assembled in-process by tests/region_test.cpp; here a few go through the
# files: per-sample shading (the default) with a Z AOV in the EXRs, and 3x1 per-pixel RGBA-only
# EXRs that merge into a PNG.
SPLITS = {
    "2x2": ["0,0,80,60", "80,0,160,60", "0,60,80,120", "80,60,160,120"],
    "one_pixel": ["0,0,70,120", "70,0,71,120", "71,0,160,119", "71,119,160,120"],
    "overlap": ["0,0,90,70", "60,0,160,70", "0,50,100,120", "40,40,160,120"],
}
THREE_BY_ONE = ["0,0,53,120", "53,0,107,120", "107,0,160,120"]


def run(args):
    done = subprocess.run(args, capture_output=True, text=True, timeout=120)
    if done.returncode != 0:
        sys.exit(f"{' '.join(args)}: exit {done.returncode}: {done.stderr}")
    return done


def same_bytes(a, b):
    with open(a, "rb") as fa, open(b, "rb") as fb:
        return fa.read() == fb.read()


def main():
    patchlight = sys.argv[1]
    idiff = shutil.which("idiff")
    oiiotool = shutil.which("oiiotool")
    failures = []

    def identical(a, b):
        """Every value of every channel equal (idiff -fail 0: not even the smallest
        difference); the EXR header's DateTime may differ."""
        done = subprocess.run([idiff, "-fail", "0", "-warn", "0", a, b], capture_output=True,
                              text=True)
        return done.returncode == 0

    with tempfile.TemporaryDirectory(prefix="patchlight-region-") as tmp:
        def path(name):
            return os.path.join(tmp, name)

        def render_regions(opts, regions, ext, name):
            files = []
            for k, region in enumerate(regions):
                files.append(path(f"{name}_{k}{ext}"))
                run([patchlight, "render"] + opts + ["--region", region, "-o", files[-1]])
            return files

        exr_opts = FRAME + ["--aov", "Z"]
        run([patchlight, "render"] + FRAME + ["-o", path("full.png")])
        run([patchlight, "render"] + exr_opts + ["-o", path("full.exr")])
        for name, regions in SPLITS.items():
            pngs = render_regions(FRAME, regions, ".png", name)
            exrs = render_regions(exr_opts, regions, ".exr", name)
            run([patchlight, "merge", "-q", "-o", path("merged.png")] + pngs)
            if not same_bytes(path("merged.png"), path("full.png")):
                failures.append(f"{name}: merged PNG differs from the whole render's PNG")
            run([patchlight, "merge", "-q", "-o", path("merged.exr")] + exrs)
            if idiff and not identical(path("full.exr"), path("merged.exr")):
                failures.append(f"{name}: merged EXR differs from the whole render's")
            if oiiotool and idiff:
                # Foreground first: every image on the stack pasted at its data window.
                run([oiiotool] + exrs + ["--paste:mergeroi=1:all=1", "+0+0", "-o",
                                         path("pasted.exr")])
                if not identical(path("full.exr"), path("pasted.exr")):
                    failures.append(f"{name}: oiiotool --paste differs from the whole render")

        # Per-pixel shading, 3x1: PNG regions merge into the whole render's bytes; EXR regions
        # merge into a PNG with the whole render's pixels (the attributes come back from the EXR
        # in another order, so the bytes differ).
        opts = FRAME + ["--shade", "per-pixel"]
        run([patchlight, "render"] + opts + ["-o", path("full_pp.png")])
        pngs = render_regions(opts, THREE_BY_ONE, ".png", "pp")
        exrs = render_regions(opts, THREE_BY_ONE, ".exr", "pp")
        run([patchlight, "merge", "-q", "-o", path("merged_pp.png")] + pngs)
        if not same_bytes(path("merged_pp.png"), path("full_pp.png")):
            failures.append("per-pixel 3x1: merged PNG differs from the whole render's PNG")
        run([patchlight, "merge", "-q", "-o", path("from_exr.png")] + exrs)
        if idiff and not identical(path("from_exr.png"), path("full_pp.png")):
            failures.append("per-pixel 3x1: EXR regions merged into a PNG differ from the render")
    if not (oiiotool and idiff):
        print("cli_region: oiiotool or idiff not found: the EXR pixel and oiiotool checks were "
              "skipped")
    for f in failures:
        print("FAIL", f)
    if failures:
        sys.exit(1)
    print("cli_region: every split's merge equals the whole render"
          + (" (and oiiotool's paste)" if oiiotool and idiff else ""))


if __name__ == "__main__":
    main()
