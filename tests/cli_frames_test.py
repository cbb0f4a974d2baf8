#!/usr/bin/env python3
"""render --frames end to end: the frames of a turntable rendered one by one, as a range, and
as a range again with --skip-existing after one was deleted, are the same files byte for byte.

Small images (96x72, 2 samples per pixel) keep the whole test well under a second of rendering.
Usage: cli_frames_test.py PATCHLIGHT
"""
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
SCENE = os.path.join(HERE, "..", "samples", "scenes", "turntable_teapot.json")
SMALL = ["--size", "96x72", "--spp", "2"]


def run(args):
    done = subprocess.run(args, capture_output=True, text=True, timeout=120)
    if done.returncode != 0:
        sys.exit(f"{' '.join(args)}: exit {done.returncode}: {done.stderr}")
    return done.stderr


def read(path):
    """The file's bytes, all of them: the EXR writer stamps no time of writing (DateTime is
    $SOURCE_DATE_EPOCH or the epoch), so two writes of one image are the same file."""
    with open(path, "rb") as f:
        return f.read()


def main():
    patchlight = sys.argv[1]
    failures = []
    with tempfile.TemporaryDirectory(prefix="patchlight-frames-") as tmp:
        for ext in ("png", "exr"):
            ranged = os.path.join(tmp, f"range.####.{ext}")
            single = os.path.join(tmp, f"single.###.{ext}")
            frames = [0, 2, 4, 6]
            log = run([patchlight, "render", SCENE, *SMALL, "--frames", "0-6:2", "-o", ranged])
            lines = log.strip().split("\n")
            # One line per frame and the summary.
            if len(lines) != len(frames) + 1 or "4 frames rendered, 0 skipped" not in lines[-1]:
                failures.append(f"{ext}: unexpected progress output:\n{log}")
            for f in frames:
                run([patchlight, "render", SCENE, *SMALL, "--frames", str(f), "-o", single, "-q"])
            names = {f: (os.path.join(tmp, f"range.{f:04d}.{ext}"),
                         os.path.join(tmp, f"single.{f:03d}.{ext}")) for f in frames}
            kept = {f: read(names[f][0]) for f in frames}
            for f in frames:
                if kept[f] != read(names[f][1]):
                    failures.append(f"{ext}: frame {f}: one by one differs from the range")
            if kept[0] == kept[2]:
                failures.append(f"{ext}: frames 0 and 2 are the same image (camera still?)")
            # A re-run after a failure: only the missing frame is rendered, to the same bytes.
            os.remove(names[4][0])
            before = {f: os.stat(names[f][0]).st_mtime_ns for f in (0, 2, 6)}
            log = run([patchlight, "render", SCENE, *SMALL, "--frames", "0-6:2", "-o", ranged,
                       "--skip-existing"])
            if "1 frames rendered, 3 skipped" not in log or log.count("skipped\n") != 3:
                failures.append(f"{ext}: --skip-existing output:\n{log}")
            if read(names[4][0]) != kept[4]:
                failures.append(f"{ext}: frame 4 re-rendered differs")
            for f, mtime in before.items():
                if os.stat(names[f][0]).st_mtime_ns != mtime:
                    failures.append(f"{ext}: frame {f} was rewritten despite --skip-existing")
            if run([patchlight, "render", SCENE, *SMALL, "--frames", "0-6:2", "-o", ranged,
                    "--skip-existing", "-q"]) != "":
                failures.append(f"{ext}: --quiet printed something")
        # Nothing but the frames asked for, and no temporary file left.
        expected = {f"{kind}.{f:0{width}d}.{ext}" for ext in ("png", "exr")
                    for kind, width in (("range", 4), ("single", 3)) for f in (0, 2, 4, 6)}
        if set(os.listdir(tmp)) != expected:
            failures.append(f"files: {sorted(set(os.listdir(tmp)) ^ expected)}")
    for failure in failures:
        print(failure, file=sys.stderr)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
