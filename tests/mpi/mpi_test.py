#!/usr/bin/env python3
"""patchlight under mpirun: every split of a render or a study gives the bytes of one process.

Usage: mpi_test.py CASE PATCHLIGHT MPIEXEC NUMPROC_FLAG [PREFLAGS...]

CASE is one of
  render-png  teapot 160x120, 4 spp, PNG: -np 1..4 (oversubscribed) x interleaved, dynamic
  render-exr  EXR with AOVs (Z, N, P, uv, patch) at -np 2 and 4, and a region with Z at -np 2, 3
  render-modes  the depth mode (normalized over every rank's depth range) and the error mode
              (coloured over every rank's largest error)
  study       study CSV and JSON of the teapot (levels) and a subdivision cage (levels and
              --refine) at -np 2 and 3
  frames      --frames over ranks: as many frames as ranks or more (whole frames to ranks, each
              writing its own), fewer (every frame's tiles shared), and --skip-existing
  threads     each rank's thread pool has as many threads as the rank has CPUs in its affinity
              mask (what the launcher gave it), and --threads overrides it
  module      MPI is loaded only under a launcher (samples/mpi_module.h): a plain run never looks
              for the module; ranks that cannot load it say so and write nothing

The environment (set by tests/mpi/CMakeLists.txt) keeps Open MPI on this machine: shared memory
between ranks (btl self,vader), its runtime on loopback (oob_tcp_if_include lo).

Files must be equal whole, EXR and PNG alike (the EXR writer stamps no time of writing).
"""
import os
import re
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
CAGE = os.path.join(HERE, "..", "data", "subdiv", "catmark_cube.obj")
SCENE = ["builtin:teapot", "--size", "160x120", "--spp", "4"]
TURNTABLE = [os.path.join(HERE, "..", "..", "samples", "scenes", "turntable_teapot.json"),
             "--size", "96x72", "--spp", "2"]


class Runner:
    def __init__(self, patchlight, mpiexec, np_flag, preflags):
        self.patchlight, self.mpiexec, self.np_flag, self.preflags = (patchlight, mpiexec,
                                                                       np_flag, preflags)
        self.failures = []

    def run(self, args, ranks=None, env=None, check=True):
        """`args` under `ranks` ranks (none: a plain process); a failure ends the test unless
        `check` is false."""
        cmd = ([self.mpiexec, self.np_flag, str(ranks)] + self.preflags if ranks else []) + args
        done = subprocess.run(cmd, capture_output=True, text=True, timeout=120, env=env)
        if check and done.returncode != 0:
            sys.exit(f"{' '.join(cmd)}: exit {done.returncode}:\n{done.stdout}{done.stderr}")
        return done

    def patchlight_run(self, args, ranks=None, env=None, check=True):
        return self.run([self.patchlight] + args, ranks, env, check)

    def expect(self, condition, message):
        if not condition:
            self.failures.append(message)


def file_bytes(path):
    return open(path, "rb").read()


def same_file(r, serial, shared, what):
    a, b = file_bytes(serial), file_bytes(shared)
    if a != b:
        first = next((i for i in range(min(len(a), len(b))) if a[i] != b[i]), min(len(a), len(b)))
        r.failures.append(f"{what}: {shared} differs from {serial} at byte {first} "
                          f"({len(b)} vs {len(a)} bytes)")


def rank_lines(stderr):
    return re.findall(r"^patchlight: rank (\d+)/(\d+): (\d+) threads,.* (\d+) tiles in .* sent "
                      r"(\d+) bytes$", stderr, re.M)


def case_render_png(r, tmp):
    serial = os.path.join(tmp, "serial.png")
    r.patchlight_run(["render"] + SCENE + ["-q", "-o", serial])
    # One rank is the plain program whatever the assignment: -np 1 once.
    runs = [(1, "dynamic")] + [(n, a) for n in range(2, 5) for a in ["interleaved", "dynamic"]]
    for ranks, assignment in runs:
        out = os.path.join(tmp, f"np{ranks}_{assignment}.png")
        done = r.patchlight_run(["render"] + SCENE + ["--mpi-tiles", assignment, "-o", out],
                                ranks)
        same_file(r, serial, out, f"-np {ranks} {assignment}")
        lines = rank_lines(done.stderr)
        if ranks == 1:
            # One rank is the plain program: no shared frame, no per-rank costs.
            r.expect(not lines, f"-np 1 printed rank costs:\n{done.stderr}")
            continue
        r.expect(len(lines) == ranks, f"-np {ranks}: {len(lines)} rank lines:\n{done.stderr}")
        # 160x120 in 32-pixel tiles: 5 x 4 tiles, each computed by exactly one rank.
        r.expect(sum(int(l[3]) for l in lines) == 20,
                 f"-np {ranks} {assignment}: tiles over ranks do not sum to 20:\n{done.stderr}")
        r.expect(int(lines[0][4]) == 0, f"rank 0 sent bytes:\n{done.stderr}")
        if assignment == "interleaved":
            # Tile k to rank k mod N.
            for rank, _, _, tiles, _ in lines:
                want = len(range(int(rank), 20, ranks))
                r.expect(int(tiles) == want, f"-np {ranks} interleaved: rank {rank} took "
                         f"{tiles} tiles, expected {want}")


def shared_renders(r, tmp, name, args, suffix, runs):
    serial = os.path.join(tmp, f"serial_{name}{suffix}")
    r.patchlight_run(["render"] + SCENE + args + ["-q", "-o", serial])
    for ranks, assignment in runs:
        out = os.path.join(tmp, f"{name}_np{ranks}_{assignment}{suffix}")
        r.patchlight_run(["render"] + SCENE + args + ["--mpi-tiles", assignment, "-q", "-o", out],
                         ranks)
        same_file(r, serial, out, f"{name} -np {ranks} {assignment}")


def case_render_exr(r, tmp):
    shared_renders(r, tmp, "aovs", ["--aov", "Z,N,P,uv,patch"], ".exr",
                   [(2, "interleaved"), (4, "dynamic")])
    # A region (not on the 32-pixel tile grid) whose tiles the ranks share: the rank messages
    # carry frame coordinates into the region's image, EXR data window and all.
    shared_renders(r, tmp, "region", ["--region", "13,7,141,90", "--aov", "Z"], ".exr",
                   [(2, "interleaved"), (3, "dynamic")])


def case_render_modes(r, tmp):
    # Depth: normalized over the smallest and largest depth of all ranks. Error: coloured over
    # the largest error of all ranks (level 2: errors large enough to vary over the image).
    # Interleaved at -np 2 (and 4 for depth), where rank 0's tiles hold neither the nearest
    # depth nor the largest error (seen: these images differ when a rank uses its own range).
    runs = [(2, "interleaved"), (4, "interleaved")]
    shared_renders(r, tmp, "depth", ["--mode", "depth"], ".png", runs)
    shared_renders(r, tmp, "error", ["--mode", "error", "--level", "2"], ".png", runs[:1])


def case_study(r, tmp):
    studies = [("teapot", ["builtin:teapot", "--levels", "4,8,16,24"]),
               ("cage", [CAGE, "--levels", "4,8", "--refine", "1,2,3"])]
    for name, args in studies:
        def outputs(tag):
            return [os.path.join(tmp, f"{name}_{tag}.csv"), os.path.join(tmp, f"{name}_{tag}.json")]
        csv, js = outputs("serial")
        r.patchlight_run(["study"] + args + ["--csv", csv, "--json", js, "-q"])
        for ranks in [2, 3]:
            mcsv, mjs = outputs(f"np{ranks}")
            r.patchlight_run(["study"] + args + ["--csv", mcsv, "--json", mjs, "-q"], ranks)
            same_file(r, csv, mcsv, f"study {name} -np {ranks} CSV")
            same_file(r, js, mjs, f"study {name} -np {ranks} JSON")


def case_frames(r, tmp):
    frames = [0, 2, 4, 6]

    def render(tag, ranks, extra=()):
        pattern = os.path.join(tmp, f"{tag}.##.png")
        r.patchlight_run(["render"] + TURNTABLE + ["--frames", "0-6:2", "-q", "-o", pattern] +
                         list(extra), ranks)
        return [pattern.replace("##", f"{f:02d}") for f in frames]

    serial = render("serial", None)
    for tag, ranks in [("np3", 3), ("np4", 4), ("np6", 6)]:  # frames to ranks; np6: tiles
        for a, b in zip(serial, render(tag, ranks)):
            same_file(r, a, b, f"--frames -np {ranks}")
    # A re-run after a lost frame renders only that one, the same file again.
    shared = render("skip", 2)
    os.remove(shared[1])
    stamp = os.stat(shared[0]).st_mtime_ns
    render("skip", 2, ["--skip-existing"])
    same_file(r, serial[1], shared[1], "--skip-existing -np 2")
    r.expect(os.stat(shared[0]).st_mtime_ns == stamp, "--skip-existing rewrote an existing frame")


def case_threads(r, tmp):
    # What the launcher gives each rank, seen by a child of its own. Each writes its own file:
    # the launcher forwards the ranks' stdout unsynchronised, and two "1\n" came out as "11\n".
    probe_dir = os.path.join(tmp, "cpus")
    os.mkdir(probe_dir)
    r.run([sys.executable, "-c", "import os, sys; open(os.path.join(sys.argv[1], str(os.getpid())),"
           " 'w').write(str(len(os.sched_getaffinity(0))))", probe_dir], 2)
    given = sorted(int(file_bytes(os.path.join(probe_dir, f))) for f in os.listdir(probe_dir))
    out = os.path.join(tmp, "threads.png")
    done = r.patchlight_run(["render"] + SCENE + ["-o", out], 2)
    got = sorted(int(l[2]) for l in rank_lines(done.stderr))
    r.expect(got == given, f"rank threads {got}, CPUs given {given}:\n{done.stderr}")
    done = r.patchlight_run(["render"] + SCENE + ["--threads", "3", "-o", out], 2)
    got = [int(l[2]) for l in rank_lines(done.stderr)]
    r.expect(got == [3, 3], f"--threads 3: rank threads {got}:\n{done.stderr}")


def case_module(r, tmp):
    # MPI is in patchlight_mpi.so, loaded only under a launcher. Without one, a module path
    # that names nothing is never looked at; under mpirun, a rank that cannot load the module
    # says so in one line and exits 1 before writing anything (it would do the whole job alone).
    missing = os.path.join(tmp, "no_such_module.so")
    env = dict(os.environ, PATCHLIGHT_MPI_MODULE=missing)
    out = os.path.join(tmp, "plain.png")
    done = r.patchlight_run(["render"] + SCENE + ["-o", out], env=env, check=False)
    r.expect(done.returncode == 0 and os.path.exists(out),
             f"a plain run looked for the MPI module: exit {done.returncode}\n{done.stderr}")
    out = os.path.join(tmp, "launched.png")
    done = r.patchlight_run(["render"] + SCENE + ["-o", out], 2, env=env, check=False)
    lines = [l for l in done.stderr.splitlines() if l.startswith("patchlight:")]
    r.expect(done.returncode != 0, f"mpirun without the module exited 0:\n{done.stderr}")
    # mpirun ends the job when the first rank exits, so the other may not get to print.
    r.expect(1 <= len(lines) <= 2 and all("MPI module" in l and missing in l for l in lines),
             f"expected a line per rank that got to print, naming {missing}:\n{done.stderr}")
    r.expect(not os.path.exists(out), "a rank without the MPI module wrote the image")


CASES = {"render-png": case_render_png, "render-exr": case_render_exr,
         "render-modes": case_render_modes, "study": case_study, "frames": case_frames,
         "threads": case_threads, "module": case_module}


def main():
    if len(sys.argv) < 5 or sys.argv[1] not in CASES:
        sys.exit(__doc__)
    r = Runner(sys.argv[2], sys.argv[3], sys.argv[4], sys.argv[5:])
    with tempfile.TemporaryDirectory() as tmp:
        CASES[sys.argv[1]](r, tmp)
    for f in r.failures:
        print(f)
    print(f"mpi {sys.argv[1]}: {len(r.failures)} failed")
    return 1 if r.failures else 0


if __name__ == "__main__":
    sys.exit(main())
