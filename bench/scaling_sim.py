#!/usr/bin/env python3
"""How one frame's render scales over MPI ranks, simulated from a measured per-tile cost map.

    bench/scaling_sim.py measure --tile-costs build/rel/bench/patchlight_tile_costs --maps DIR
    bench/scaling_sim.py plot --maps DIR [--png docs/images/scaling.png] [--table FILE.md]
    bench/scaling_sim.py check --maps DIR      (the prediction for 1 and 2 ranks on this machine)
    bench/scaling_sim.py runs --maps DIR --patchlight build/rel/patchlight --repeat 5
                                               (the same, against real mpirun runs)

`measure` renders the default teapot and the 1000-teapot grid of bench/teapot_grid.py (40x25,
framed) at 1920x1080, 16 spp, in one thread, at tile sizes 8, 16, 32, 64 and 128 (126: the cap
of 2^18 samples per tile), 3 repetitions each, with bench/tile_costs.cpp (per tile the median
wall and thread CPU time, samples shaded, micropolygon overlaps; per patch the tiles it reaches;
the fixed steps). Everything below is computed from those files and the constants named here.

The model. A rank is one core. Tile k costs c_k, its measured thread CPU seconds (what an idle
core spends; the wall times of a shared machine also hold the time the thread waited for a
core). N ranks render one frame as patchlight's MPI mode does (samples/render_shared.cpp):

  * every rank pays the fixed cost F = process start + MPI start + scene load + set-up + dicing
    (every rank dices every patch of the view: the tile bins need all of them), all at once,
    so F is on the critical path once and costs N·F CPU;
  * "dice culled" (dashed): a rank dices only the patches that reach one of its tiles (what a
    rank could do for a static assignment; each patch's dicing is apportioned from the measured
    total by its micropolygons). How many ranks dice each patch is the redundant dicing;
  * the tiles are assigned by one of
      blocks       rank r takes tiles [r·K/N, (r+1)·K/N) in row-major order (image strips),
      interleaved  tile k to rank k mod N,
      dynamic      each rank takes the next tile from a counter on rank 0: rank 0's own thread
                   directly, the others by a round trip of --request-latency seconds (one int
                   each way) through rank 0's dispatcher, which serves one request at a time
                   (DISPATCH_SERVICE seconds each); a rank waits for its reply before the
                   next tile (no prefetch), and one more round trip finds the counter empty;
  * rank r finishes at done_r = F (+ its dicing) + its tiles' costs (+ its round trips);
  * assembly: rank 0 receives every other rank's tiles in rank order once that rank is done,
    t = max(t, done_r) + bytes_r/B + a message latency, then pastes them (bytes/copy bandwidth),
    B = --gather-bandwidth;
    bytes_r = per tile a 20-byte header (index and rectangle, 5 int32) + 16 bytes per pixel
    (RGBA float; AOVs would add 4 bytes per channel per pixel);
  * rank 0 then writes the PNG (measured). The frame's time T(N) is when that ends, plus the
    launcher's own start and stop (mpirun's wall minus MPI_Init, measured here by a probe: MPI_Init and 20 gathers of 1 MiB per rank).

Speed-up S(N) = T_serial / T(N), where T_serial is one process without MPI on one core (start,
load, set-up, dice, every tile, write); efficiency S(N)/N. The same tiles and margins are
computed for every N (a tile samples its filter margin of M pixels on every side whoever
renders it), so margins cost (T+2M)²/T² − 1 of the samples at every N and only depend on the
tile size, which is the knob: more tiles per rank ("grains") balance better but pay more
margin, more per-tile overhead and, for dynamic, more round trips.

Not modelled: contention for memory bandwidth between ranks of one node, mpirun's launch time
growing with N on a real cluster, and a network slower or faster than the shared memory whose
rates are used here (B and the latencies are this machine's; pass others to see theirs).
"""

import argparse
import csv
import heapq
import json
import os
import statistics
import subprocess
import sys
import tempfile

# Measured on this machine (2 cores of an AMD EPYC, Zen 5, shared with other work), in seconds
# or bytes per second; see docs/cluster.md "Scaling" for how.
PROCESS_START = 0.06  # `patchlight --version`, median of 7: exec and dynamic linking
MPI_START = 0.22  # the probe (see LAUNCHER's docstring): the largest MPI_Init at 2 ranks (223 ms)
LAUNCHER = 0.38  # the probe: mpirun's wall at 1 rank (0.60 s) minus its MPI_Init (0.22 s)
REQUEST_LATENCY = 250e-6  # bench/mpi_pingpong.c, Iprobe + 50 us sleep dispatcher: median trip
BLOCKING_LATENCY = 1e-6  # bench/mpi_pingpong.c with a blocking receive: median trip 0.9 us
DISPATCH_SERVICE = 1e-6  # the dispatcher's busy time per request: one receive and one send
GATHER_BANDWIDTH = 1048576 / 1.6e-3  # the probe: 1 MiB per rank gathered in 1.6 ms at 2 ranks
MESSAGE_LATENCY = 1e-6  # one message's start-up, as the blocking round trip halved, rounded up
COPY_BANDWIDTH = 2.2e9  # pasting into the image: numpy copy of a 1920x1080 RGBA float image
TILE_HEADER = 20  # bytes: tile index, x0, y0, x1, y1 as int32
PIXEL_BYTES = 16  # RGBA float

TILE_SIZES = (8, 16, 32, 64, 128)
SCENES = {"teapot": "builtin:teapot", "grid": "grid.json"}
POSTER = ("builtin:teapot", "7680x4320")  # the teapot as a poster: 16x the pixels, 32 px tiles
TITLES = {"teapot": "teapot", "grid": "1000 teapots", "poster": "teapot poster"}
RANKS = [2**i for i in range(11)]  # 1 .. 1024


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


class CostMap:
    """One scene's measured map at one tile size (bench/tile_costs.cpp's three files)."""

    def __init__(self, prefix, use_wall=False):
        self.summary = {r["key"]: r["value"] for r in read_csv(prefix + ".summary.csv")}
        s = self.num
        tiles = read_csv(prefix + ".tiles.csv")
        self.cost = [float(t["seconds" if use_wall else "cpu_seconds"]) for t in tiles]
        self.pixels = [int(t["width"]) * int(t["height"]) for t in tiles]
        self.tiles_x = int(s("tiles_x"))
        self.tile_size = int(s("tile_size"))
        self.margin = int(s("margin"))
        self.width, self.height = int(s("width")), int(s("height"))
        key = "" if use_wall else "_cpu"
        self.load = s(f"load{key}_seconds")
        self.setup = s(f"setup{key}_seconds")
        self.dice = s(f"dice{key}_seconds")
        self.write = s(f"write_png{key}_seconds")
        patches = read_csv(prefix + ".patches.csv")
        total_mp = sum(int(p["micropolygons"]) for p in patches) or 1
        # Each reaching patch: its tile range and its share of the dicing time.
        self.patches = [(int(p["tx0"]), int(p["ty0"]), int(p["tx1"]), int(p["ty1"]),
                         self.dice * int(p["micropolygons"]) / total_mp)
                        for p in patches if int(p["tx0"]) <= int(p["tx1"])]

    def num(self, key):
        return float(self.summary[key])

    def scaled(self, k):
        """The same map on a core k times slower: the render's own work (load, set-up, dicing,
        tiles, write) scaled by k; process, MPI and launcher start-ups, latencies and
        bandwidths are the constants above and stay."""
        import copy
        out = copy.copy(self)
        out.cost = [c * k for c in self.cost]
        out.load, out.setup, out.dice, out.write = (k * self.load, k * self.setup,
                                                    k * self.dice, k * self.write)
        out.patches = [(a, b, c, d, k * e) for a, b, c, d, e in self.patches]
        return out

    def serial(self):
        return PROCESS_START + self.load + self.setup + self.dice + sum(self.cost) + self.write

    def margin_overhead(self):
        """Samples computed over samples owned: Σ (w+2M)(h+2M) / (W·H) − 1 (exact)."""
        m, t = self.margin, self.tile_size
        computed = 0
        for k, p in enumerate(self.pixels):
            tx, ty = k % self.tiles_x, k // self.tiles_x
            w = min(t, self.width - tx * t)
            h = p // w
            computed += (w + 2 * m) * (h + 2 * m)
        return computed / (self.width * self.height) - 1.0


def assign(kind, tiles, ranks):
    """The tiles of each rank for a static assignment."""
    if kind == "interleaved":
        return [list(range(r, tiles, ranks)) for r in range(ranks)]
    return [list(range(r * tiles // ranks, (r + 1) * tiles // ranks)) for r in range(ranks)]


def owner(kind, tile, tiles, ranks):
    """The rank of a tile under a static assignment (the inverse of assign)."""
    if kind == "interleaved":
        return tile % ranks
    return ((tile + 1) * ranks - 1) // tiles  # the r with r·K/N <= tile < (r+1)·K/N (floors)


def culled_dice(cmap, ranks, kind):
    """Per rank: the dicing seconds of the patches that reach one of its tiles."""
    tiles = len(cmap.cost)
    dice = [0.0] * ranks
    for tx0, ty0, tx1, ty1, seconds in cmap.patches:
        for r in {owner(kind, ty * cmap.tiles_x + tx, tiles, ranks)
                  for ty in range(ty0, ty1 + 1) for tx in range(tx0, tx1 + 1)}:
            dice[r] += seconds
    return dice


def dynamic_done(cmap, ranks, fixed, latency, service):
    """Per rank: when it finishes, and its tiles, under dynamic assignment (see the docstring)."""
    tiles = len(cmap.cost)
    done = [fixed] * ranks
    owned = [[] for _ in range(ranks)]
    next_tile, dispatcher_free = 0, 0.0
    # Events: (time the rank's ask reaches the counter, rank).
    events = [(fixed if r == 0 else fixed + latency / 2, r) for r in range(ranks)]
    heapq.heapify(events)
    while events:
        t, r = heapq.heappop(events)
        if r == 0:
            start = t
        else:
            served = max(t, dispatcher_free)
            dispatcher_free = served + service
            start = served + service + latency / 2
        if next_tile >= tiles:
            done[r] = start  # the reply "none left" has arrived
            continue
        k = next_tile
        next_tile += 1
        owned[r].append(k)
        finish = start + cmap.cost[k]
        heapq.heappush(events, (finish if r == 0 else finish + latency / 2, r))
    return done, owned


def frame_time(cmap, ranks, kind, cull=False, latency=None, service=DISPATCH_SERVICE):
    """T(N) and the bytes sent to rank 0, for one assignment."""
    latency = REQUEST_LATENCY if latency is None else latency
    fixed = PROCESS_START + MPI_START + cmap.load + cmap.setup
    if kind == "dynamic":
        done, owned = dynamic_done(cmap, ranks, fixed + cmap.dice, latency, service)
    else:
        owned = assign(kind, len(cmap.cost), ranks)
        dice = culled_dice(cmap, ranks, kind) if cull else [cmap.dice] * ranks
        done = [fixed + d + sum(cmap.cost[k] for k in o) for d, o in zip(dice, owned)]
    sent = [sum(TILE_HEADER + PIXEL_BYTES * cmap.pixels[k] for k in o) for o in owned]
    t = done[0]
    for r in range(1, ranks):
        t = max(t, done[r]) + sent[r] / GATHER_BANDWIDTH + MESSAGE_LATENCY
    t += sum(sent[1:]) / COPY_BANDWIDTH
    return LAUNCHER + t + cmap.write, sum(sent[1:])


def tile_pass(cmap, ranks, kind):
    """The tile pass alone (no fixed cost, no assembly): the last rank's end."""
    if kind == "dynamic":
        return max(dynamic_done(cmap, ranks, 0.0, REQUEST_LATENCY, DISPATCH_SERVICE)[0])
    return max(sum(cmap.cost[k] for k in o) for o in assign(kind, len(cmap.cost), ranks))


def redundant_dicing(cmap, ranks, kind):
    """Patches diced by several ranks, culled to their tiles: Σ_r dice_r / dice − 1."""
    return max(0.0, sum(culled_dice(cmap, ranks, kind)) / max(cmap.dice, 1e-12) - 1.0)


def curve_list():
    """label, assignment, dice culled, request latency (None: --request-latency)."""
    return [
        ("blocks", "blocks", False, None),
        ("interleaved", "interleaved", False, None),
        (f"dynamic ({REQUEST_LATENCY * 1e6:.0f} us requests)", "dynamic", False, None),
        (f"dynamic ({BLOCKING_LATENCY * 1e6:.0f} us requests)", "dynamic", False,
         BLOCKING_LATENCY),
        ("blocks, dice culled", "blocks", True, None),
        ("interleaved, dice culled", "interleaved", True, None),
    ]


def curves(cmap):
    serial = cmap.serial()
    out = {}
    for label, kind, cull, latency in curve_list():
        out[label] = [serial / frame_time(cmap, n, kind, cull, latency)[0] for n in RANKS]
    return out


def plot(maps, use_wall, png, table_path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    figure, grid = plt.subplots(2, 2, figsize=(10.0, 7.6), dpi=80)
    axes = grid.flatten()
    styles = dict(zip([c[0] for c in curve_list()[:4]], ("C0", "C1", "C2", "C3")))
    lines = []
    for ax, scene in zip(axes[:3], ("teapot", "grid", "poster")):
        if not os.path.exists(os.path.join(maps, f"{scene}.t32.tiles.csv")):
            ax.set_visible(False)
            continue
        cmap = CostMap(os.path.join(maps, f"{scene}.t32"), use_wall)
        result = curves(cmap)
        ax.plot(RANKS, RANKS, color="0.75", lw=1, label="ideal")
        for label, values in result.items():
            base = label.split(",")[0]
            ax.plot(RANKS, values, color=styles[base], ls="--" if "culled" in label else "-",
                    marker=".", lw=1.3, label=label)
        ax.set_xscale("log", base=2)
        ax.set_yscale("log", base=2)
        ax.set_ylim(0.4, 16.0)  # the measured curves, not the ideal line, set the scale
        ax.set_xlabel("ranks (one core each)")
        ax.set_ylabel("speed-up over one process")
        ax.set_title(f"{TITLES[scene]} {cmap.width}x{cmap.height}: serial "
                     f"{cmap.serial():.2f} s", fontsize=10)
        ax.grid(True, which="major", color="0.9")
        lines.append((scene, cmap, result))
    axes[0].legend(fontsize=7, loc="upper left")

    # The knob: tiles per rank, from the maps at every tile size (grid), for the tile pass
    # alone: W_32 / (N · its makespan), W_32 the tiles' total at 32 px. Small tiles lose to
    # margins and per-tile overhead (and round trips), large ones to imbalance.
    ax = axes[3]
    knob = {size: CostMap(os.path.join(maps, f"grid.t{size}"), use_wall) for size in TILE_SIZES
            if os.path.exists(os.path.join(maps, f"grid.t{size}.tiles.csv"))}
    work = sum(knob[32].cost)
    for n, colour in ((4, "C0"), (16, "C1"), (128, "C4"), (1024, "C3")):
        for kind, style in (("interleaved", "-"), ("dynamic", ":")):
            xs = [len(c.cost) / n for c in knob.values()]
            ys = [work / (n * tile_pass(c, n, kind)) for c in knob.values()]
            ax.plot(xs, ys, color=colour, marker="o" if style == "-" else "s", ms=4, lw=1,
                    ls=style, label=f"{n} ranks, {kind}")
    ax.set_xscale("log")
    ax.set_xlabel("tiles per rank (tile sizes 128, 64, 32, 16, 8 px)")
    ax.set_ylabel("tile-pass efficiency (vs 32 px tiles' work)")
    ax.set_title("1000 teapots: the tile size knob (tile pass only)", fontsize=10)
    ax.grid(True, color="0.9")
    ax.legend(fontsize=7)
    figure.tight_layout()
    if png:
        figure.savefig(png, metadata={"Software": None})
    text = tables(lines, maps, use_wall)
    if table_path:
        with open(table_path, "w") as f:
            f.write(text)
    print(text)


def tables(lines, maps, use_wall):
    out = []
    for scene, cmap, result in lines:
        out.append(f"\n{scene}: serial {cmap.serial():.3f} s = start {PROCESS_START:.3f} + load "
                   f"{cmap.load:.3f} + set-up {cmap.setup:.3f} + dice {cmap.dice:.3f} + "
                   f"tiles {sum(cmap.cost):.3f} + write {cmap.write:.3f}; "
                   f"fixed per rank {PROCESS_START + MPI_START + cmap.load + cmap.setup + cmap.dice:.3f} s; "
                   f"margin overhead {100 * cmap.margin_overhead():.1f} % of samples "
                   f"(M = {cmap.margin}, T = {cmap.tile_size})\n")
        out.append("Speed-up (efficiency):\n")
        out.append("| ranks | " + " | ".join(result) + " |")
        out.append("|---|" + "---|" * len(result))
        for i, n in enumerate(RANKS):
            cells = [f"{result[label][i]:.2f}× ({100 * result[label][i] / n:.0f} %)"
                     for label in result]
            out.append(f"| {n} | " + " | ".join(cells) + " |")
        out.append("\nCosts per frame: bytes to rank 0 (interleaved; blocks and dynamic differ "
                   "only by which tiles rank 0 keeps), dynamic's request messages (4-byte ask and "
                   "reply per tile, one more pair per rank to find none left), and the redundant "
                   "dicing if ranks diced only the patches reaching their tiles (as built, every "
                   "rank dices every patch: N − 1 redundant copies):\n")
        out.append("| ranks | MB to rank 0 | assembly at rank 0 s | dynamic messages | "
                   "redundant dicing, blocks | redundant dicing, interleaved |")
        out.append("|---|---|---|---|---|---|")
        tiles = len(cmap.cost)
        for n in RANKS:
            sent = frame_time(cmap, n, "interleaved")[1]
            assembly = sent / GATHER_BANDWIDTH + sent / COPY_BANDWIDTH
            messages = 0 if n == 1 else 2 * (tiles + n - 1)
            out.append(f"| {n} | {sent / 1e6:.1f} | {assembly:.3f} | {messages} | "
                       f"{100 * redundant_dicing(cmap, n, 'blocks'):.0f} % | "
                       f"{100 * redundant_dicing(cmap, n, 'interleaved'):.0f} % |")
    return "\n".join(out) + "\n"


def check(maps, use_wall):
    """The prediction for this machine's 1 and 2 ranks (one core each), teapot and grid."""
    for scene in ("teapot", "grid"):
        if not os.path.exists(os.path.join(maps, f"{scene}.t32.tiles.csv")):
            continue
        cmap = CostMap(os.path.join(maps, f"{scene}.t32"), use_wall)
        one = frame_time(cmap, 1, "interleaved")[0]
        print(f"{scene}: serial {cmap.serial():.3f} s; mpirun -np 1 {one:.3f} s")
        for kind in ("interleaved", "dynamic"):
            two = frame_time(cmap, 2, kind)[0]
            print(f"  -np 2 {kind}: {two:.3f} s, ratio np1/np2 {one / two:.2f}")


# The loopback-only Open MPI environment of the project's MPI tests (tests/mpi/CMakeLists.txt).
MPI_ENV = {"OMPI_ALLOW_RUN_AS_ROOT": "1", "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM": "1",
           "OMPI_MCA_rmaps_base_oversubscribe": "1", "OMPI_MCA_btl": "self,vader",
           "OMPI_MCA_btl_vader_single_copy_mechanism": "none",
           "OMPI_MCA_oob_tcp_if_include": "lo"}


def runs(maps, patchlight, repeat):
    """Real wall times against the prediction: one process with one thread, mpirun -np 1 and
    -np 2 (interleaved, dynamic), `repeat` interleaved rounds, medians."""
    import time
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    from teapot_grid import grid_scene
    env = dict(os.environ, **MPI_ENV)
    with tempfile.TemporaryDirectory() as tmp:
        grid = os.path.join(tmp, "grid.json")
        with open(grid, "w") as f:
            json.dump(grid_scene(40, 25), f)
        configs = [("serial", [], []), ("np1", ["mpirun", "-np", "1"], []),
                   ("np2 interleaved", ["mpirun", "-np", "2"], ["--mpi-tiles", "interleaved"]),
                   ("np2 dynamic", ["mpirun", "-np", "2"], ["--mpi-tiles", "dynamic"])]
        for scene, source in (("teapot", "builtin:teapot"), ("grid", grid)):
            cmap = CostMap(os.path.join(maps, f"{scene}.t32"))
            predicted = {"serial": cmap.serial(),
                         "np1": frame_time(cmap, 1, "interleaved")[0],
                         "np2 interleaved": frame_time(cmap, 2, "interleaved")[0],
                         "np2 dynamic": frame_time(cmap, 2, "dynamic")[0]}
            walls = {name: [] for name, _, _ in configs}
            for _ in range(repeat):
                for name, launcher, extra in configs:
                    cmd = launcher + [patchlight, "render", source, "-o",
                                      os.path.join(tmp, "out.png"), "--threads", "1"] + extra
                    start = time.perf_counter()
                    done = subprocess.run(cmd, capture_output=True, text=True, env=env)
                    walls[name].append(time.perf_counter() - start)
                    if done.returncode != 0:
                        sys.exit(f"scaling_sim: {' '.join(cmd)} failed:\n{done.stderr}")
            # The machine's speed for this render drifts between minutes (the tile pass of the
            # default teapot took 0.60 s and 1.17 s of CPU in two runs ten minutes apart on an
            # idle machine), so besides the map as measured, the prediction is also given with
            # the map scaled to this run's serial time (CostMap.scaled): what the model says
            # for the cores as fast as they were during these runs.
            serial = statistics.median(walls["serial"])
            k = (serial - PROCESS_START) / (predicted["serial"] - PROCESS_START)
            scaled = cmap.scaled(k)
            calibrated = {"serial": scaled.serial(),
                          "np1": frame_time(scaled, 1, "interleaved")[0],
                          "np2 interleaved": frame_time(scaled, 2, "interleaved")[0],
                          "np2 dynamic": frame_time(scaled, 2, "dynamic")[0]}
            print(f"\n{scene} (load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores; "
                  f"map scaled by {k:.2f} to this run's serial time)")
            print("| run | predicted s | predicted, scaled s | measured s (median of "
                  f"{repeat}) | predicted / serial | scaled / serial | measured / serial |")
            print("|---|---|---|---|---|---|---|")
            for name, _, _ in configs:
                m = statistics.median(walls[name])
                print(f"| {name} | {predicted[name]:.2f} | {calibrated[name]:.2f} | {m:.2f} | "
                      f"{predicted[name] / predicted['serial']:.2f} | "
                      f"{calibrated[name] / calibrated['serial']:.2f} | {m / serial:.2f} |")

def measure(tile_costs, maps, repeat):
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    from teapot_grid import grid_scene
    os.makedirs(maps, exist_ok=True)
    with tempfile.TemporaryDirectory() as tmp:
        grid = os.path.join(tmp, "grid.json")
        with open(grid, "w") as f:
            json.dump(grid_scene(40, 25), f)
        for size in TILE_SIZES:
            for scene, source in SCENES.items():
                source = grid if scene == "grid" else source
                subprocess.run([tile_costs, source, os.path.join(maps, f"{scene}.t{size}"),
                                "--tile-size", str(size), "--repeat", str(repeat)], check=True)
        subprocess.run([tile_costs, POSTER[0], os.path.join(maps, "poster.t32"), "--size",
                        POSTER[1], "--repeat", "1"], check=True)


def main():
    # The model's two network constants can be another machine's or cluster's.
    global REQUEST_LATENCY, GATHER_BANDWIDTH
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("command", choices=["measure", "plot", "check", "runs"])
    parser.add_argument("--maps", required=True, help="folder of the cost maps")
    parser.add_argument("--tile-costs", default="build/rel/bench/patchlight_tile_costs")
    parser.add_argument("--patchlight", default="build/rel/patchlight", help="(runs)")
    parser.add_argument("--repeat", type=int, default=3, help="repetitions (measure, runs)")
    parser.add_argument("--png", help="the figure (plot)")
    parser.add_argument("--table", help="the tables as Markdown (plot)")
    parser.add_argument("--wall", action="store_true",
                        help="use the tiles' wall times instead of their CPU times")
    parser.add_argument("--request-latency", type=float, default=REQUEST_LATENCY,
                        help="dynamic: seconds of one tile request's round trip")
    parser.add_argument("--gather-bandwidth", type=float, default=GATHER_BANDWIDTH,
                        help="bytes per second rank 0 receives tiles at")
    args = parser.parse_args()
    REQUEST_LATENCY, GATHER_BANDWIDTH = args.request_latency, args.gather_bandwidth
    if args.command == "measure":
        measure(args.tile_costs, args.maps, args.repeat)
    elif args.command == "plot":
        plot(args.maps, args.wall, args.png, args.table)
    elif args.command == "runs":
        runs(args.maps, args.patchlight, args.repeat)
    else:
        check(args.maps, args.wall)


if __name__ == "__main__":
    main()
