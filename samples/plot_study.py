#!/usr/bin/python3
"""Convergence plot of a `patchlight study` CSV (Debian python3 + python3-matplotlib).

    samples/plot_study.py study.csv -o study.png [--metric rms|max|mean|p99] [--sites a,b]

One log-log panel per site (vertex, interior-sample, boundary, near-degenerate, and for the
refined cages of subdivision models extraordinary), one line per method: error in degrees
against N (grid cells per patch edge; 2^k for a cage refined k times). The legend gives each line's
convergence order p, error ~ N^-p, from the least-squares slope of log(error) against log(N) --
the same fit `patchlight study` prints. Methods that are exact (every error <= 1e-9 degrees,
the study's kExactDegrees) are drawn but labelled "exact" instead of an order.
A CSV of `patchlight study part.step` (OpenCASCADE's own mesh; columns with deflection and
face_type) is drawn the same way with one line per face type against the deflection (fraction
of the model's size), the order p read as error ~ deflection^p; its sites are vertex, boundary,
interior-sample and interior-closest.
The image is written to a temporary file beside the output and renamed into place.
"""
import argparse
import csv
import math
import os
import sys
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

SITES = ["vertex", "interior-sample", "boundary", "near-degenerate", "extraordinary"]
EXACT_DEGREES = 1e-9
COLUMNS = ["model", "level", "method", "site", "count", "max_deg", "rms_deg", "mean_deg",
           "p99_deg"]
CAD_SITES = ["vertex", "boundary", "interior-sample", "interior-closest"]
CAD_COLUMNS = ["model", "deflection", "method", "face_type", "site", "count", "max_deg",
               "rms_deg", "mean_deg", "p99_deg", "triangles", "max_dist_rel"]


def read_rows(path):
    """The rows, and whether they are a CAD study's (x = deflection, one line per face type)."""
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        cad = reader.fieldnames == CAD_COLUMNS
        if reader.fieldnames != COLUMNS and not cad:
            sys.exit(f"{path}:1: expected the columns {','.join(COLUMNS)} "
                     f"(or a CAD study's {','.join(CAD_COLUMNS)}), "
                     f"got {','.join(reader.fieldnames or [])}")
        rows = []
        for line, row in enumerate(reader, start=2):
            try:
                if cad:
                    # The plot's x is the deflection, its lines the face types.
                    row["level"] = float(row["deflection"])
                    row["method"] = row["face_type"]
                    numbers = CAD_COLUMNS[5:]
                else:
                    row["level"] = int(row["level"])
                    numbers = COLUMNS[4:]
                for key in numbers:
                    row[key] = float(row[key])
            except ValueError as e:
                sys.exit(f"{path}:{line}: expected numbers in the numeric columns ({e})")
            rows.append(row)
    return rows, cad


def order(levels, errors):
    """-slope of the least-squares line through (log N, log error); None if undetermined."""
    pts = [(math.log(n), math.log(e)) for n, e in zip(levels, errors) if e > 0]
    if len(pts) < 2:
        return None
    mx = sum(x for x, _ in pts) / len(pts)
    my = sum(y for _, y in pts) / len(pts)
    sxx = sum((x - mx) ** 2 for x, _ in pts)
    if sxx == 0:
        return None
    return -sum((x - mx) * (y - my) for x, y in pts) / sxx


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("csv", help="a CSV written by `patchlight study --csv`")
    parser.add_argument("-o", "--output", default="study.png", help="image file (png, pdf, svg)")
    parser.add_argument("--metric", default="rms", choices=["rms", "max", "mean", "p99"])
    parser.add_argument("--sites", default="",
                        help="comma-separated sites to plot (default: all present)")
    args = parser.parse_args()

    rows, cad = read_rows(args.csv)
    all_sites = CAD_SITES if cad else SITES
    if not rows:
        sys.exit(f"{args.csv}: no rows to plot")
    wanted = [s for s in args.sites.split(",") if s] or all_sites
    for s in wanted:
        if s not in all_sites:
            sys.exit(f"--sites: unknown site '{s}', expected one of {','.join(all_sites)}")
    sites = [s for s in wanted if any(r["site"] == s for r in rows)]
    if not sites:
        sys.exit(f"{args.csv}: none of the sites {','.join(wanted)} has rows")
    methods = list(dict.fromkeys(r["method"] for r in rows))
    key = args.metric + "_deg"

    fig, axes = plt.subplots(1, len(sites), figsize=(5 * len(sites), 4.5), squeeze=False)
    for ax, site in zip(axes[0], sites):
        for method in methods:
            pts = sorted((r["level"], r[key], r["max_deg"]) for r in rows
                         if r["site"] == site and r["method"] == method)
            if not pts:
                continue
            levels = [p[0] for p in pts]
            errors = [p[1] for p in pts]
            if all(p[2] <= EXACT_DEGREES for p in pts):
                label = f"{method} (exact)"
            else:
                p = order(levels, errors)
                if p is not None and cad:
                    p = -p  # error ~ deflection^p: the slope itself
                label = f"{method} (p = {p:.2f})" if p is not None else method
            # An exact zero cannot sit on a log axis: draw it far below the exactness bar.
            shown = [e if e > 0 else EXACT_DEGREES * 1e-6 for e in errors]
            ax.loglog(levels, shown, marker="o", label=label)
        levels = sorted({r["level"] for r in rows})
        ax.set_xticks(levels)
        ax.set_xticklabels([f"{n:g}" for n in levels])
        ax.minorticks_off()
        ax.set_title(site)
        if cad:
            ax.invert_xaxis()  # finer meshes to the right, as for N
            ax.set_xlabel("OpenCASCADE deflection (fraction of the model's size)")
        else:
            ax.set_xlabel("N (grid cells per patch edge)")
        ax.set_ylabel(f"{args.metric} angle error (degrees)")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize="small")
    what = "OpenCASCADE's mesh normals" if cad else "mesh normals"
    fig.suptitle(f"{rows[0]['model']}: {what} against exact normals")
    fig.tight_layout()

    out_dir = os.path.dirname(os.path.abspath(args.output))
    suffix = os.path.splitext(args.output)[1] or ".png"
    fd, temp = tempfile.mkstemp(prefix=".plot_study.", suffix=suffix, dir=out_dir)
    os.close(fd)
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(temp, 0o666 & ~umask)  # mkstemp's 0600 is not what a plot wants
    try:
        fig.savefig(temp, dpi=120)
        os.replace(temp, args.output)
    except Exception:
        os.unlink(temp)
        raise
    return 0


if __name__ == "__main__":
    sys.exit(main())
