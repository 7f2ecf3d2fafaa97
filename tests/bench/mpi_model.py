#!/usr/bin/env python3
"""mpi_model.py - the scaling model of vecino-mpi (issue 15).

From the log of a one-rank, one-thread run (VECINO_MPI_LOG=FILE mpirun -np 1
vecino-mpi --threads 1 ...), which records each tile's render time and bytes,
the scene's bytes and its compile time, and each frame's write time, it
predicts the wall time of the same job on P ranks of one thread each, and the
parallel efficiency E(P) = T(1 process) / (P * T(P)).

The job on P ranks, as vecino-mpi runs it:
  start    rank 0 reads the scene; a broadcast of B bytes to P ranks
           (binomial tree: ceil(log2 P) hops of latency + B / bandwidth);
           every rank compiles it (in parallel: one compile's time)
  tiles    handed out in order (frame, row, column), one at a time to the
           first rank that is free; a rank renders it in the time the
           one-rank run measured, then sends its pixels to rank 0, whose
           link takes one message at a time (bytes / bandwidth + latency +
           rank 0's copy), the rank waiting for its send as vecino-mpi's
           does; its next tile was asked for before (prefetch), so the
           request's round trip costs nothing; a rank's first tile of a
           frame costs the frame's setup too (camera, vc_tiles_new)
  writes   rank 0 writes each frame when its last tile is in, holding its
           link meanwhile (the queue waits), as vecino-mpi's single
           thread of messages does
This is a simulation of that list schedule over the measured tile times, not
a formula, so that the tail (the last tiles of a frame on few ranks) and the
gather (every pixel through rank 0) are counted as they happen.  With more
ranks than cores (-np 4 on this 2-core machine), ranks share cores: tile
times are stretched by ranks / cores.

Usage:
  mpi_model.py predict LOG [--net NAME] [--frames N] [--ranks 16,64,256]
  mpi_model.py validate LOG1 LOGP... [--cores 2]
"""
import heapq
import math
import sys

# Networks into rank 0: latency (s) and bandwidth (bytes/s).  "shm" is
# this machine's shared memory (Open MPI's vader), the others a cluster's.
NETS = {
    "shm": (2e-6, 4e9),
    "10g": (30e-6, 1.1e9),
    "100g": (3e-6, 11e9),
}
# rank 0's cost per tile besides the transfer: the copy into the picture
# (a memcpy, ~4 GB/s here) and the message's handling
COPY_BW = 4e9
PER_UNIT = 10e-6


def read_log(path):
    run, units, frames, end = {}, [], [], None
    with open(path) as f:
        for line in f:
            kind, *fields = line.split()
            kv = {}
            for fld in fields:
                k, v = fld.split("=", 1)
                kv[k] = float(v) if any(c in v for c in ".e") else int(v)
            if kind == "run":
                run = kv
            elif kind == "unit":
                units.append(kv)
            elif kind == "frame":
                frames.append(kv)
            elif kind == "end":
                end = kv
    units.sort(key=lambda u: (u["frame"], u["y"], u["x"]))
    return run, units, frames, end


def simulate(start, tiles, writes, setups, P, net, stretch=1.0):
    """Wall time of the job on P ranks.  tiles: (frame, seconds, bytes) in
    hand-out order; writes: each frame's write time; setups: the time a
    rank takes to set up for a frame (its camera, vc_tiles_new), paid at
    its first tile of the frame; start: when the first tile can go out."""
    lat, bw = NETS[net]
    left = {}
    for fr, _, _ in tiles:
        left[fr] = left.get(fr, 0) + 1
    free = [(start, r) for r in range(P)]   # (time a rank is free, rank)
    on = [-1] * P                           # the frame each rank is set for
    heapq.heapify(free)
    busy = []                               # (render done, rank, frame, bytes)
    link = start                            # rank 0's link free from
    done_at = start
    i = 0
    while i < len(tiles) or busy:
        # hand out tiles to free ranks in order, while any is free
        while i < len(tiles) and free and (not busy or free[0][0] <= busy[0][0]):
            t, r = heapq.heappop(free)
            fr, sec, nbytes = tiles[i]
            if on[r] != fr:
                sec += setups.get(fr, 0.0)
                on[r] = fr
            heapq.heappush(busy, (t + sec * stretch, r, fr, nbytes))
            i += 1
        t, r, fr, nbytes = heapq.heappop(busy)
        s = max(t, link)
        e = s + lat + nbytes / bw + nbytes / COPY_BW + PER_UNIT
        link = e
        left[fr] -= 1
        if left[fr] == 0:
            link += writes.get(fr, 0.0)
            done_at = max(done_at, link)
        heapq.heappush(free, (e, r))
    return max(done_at, link)


def regroup(run, units, P):
    """The units vecino-mpi hands out on P ranks, from a log's: each logged
    unit split into its tiles (time and bytes shared evenly), then cut
    into runs of at most a quarter of a rank's share of a frame, as
    master.c caps them (the size a rank asks for, worker.c, is the
    logged unit's)."""
    share = max(1, run["columns"] * run["rows"] // (4 * P))
    out = []
    for u in units:
        n = u["tiles"]
        for k in range(0, n, share):
            m = min(share, n - k)
            v = dict(u)
            v["tiles"], v["seconds"], v["bytes"] = (m, u["seconds"] * m / n,
                                                    u["bytes"] * m // n)
            out.append(v)
    return out


def start_on(run, P, net):
    """When rank 0 hands out the first tile on P ranks: its start as the
    logged run measured it (options, read, compile, checks), with the
    broadcast over ceil(log2 P) hops of a binomial tree added."""
    lat, bw = NETS[net]
    hops = math.ceil(math.log2(P)) if P > 1 else 0
    return run["start_seconds"] + hops * (lat + run["scene_bytes"] / bw)


def job(run, units, frames, end, repeat=1, P=None):
    """The tiles, writes and setups of a logged run.  What the one-rank run
    spent beyond them (rank 0's frame buffers, its bookkeeping) is charged
    to each frame's write, evenly: it is rank 0's serial time.  With P,
    the units are those of P ranks (regroup())."""
    tiles = [(u["frame"], u["seconds"], u["bytes"]) for u in units]
    if P is not None:
        units_p = regroup(run, units, P)
        tiles_p = [(u["frame"], u["seconds"], u["bytes"]) for u in units_p]
    writes = {f["frame"]: f["write_seconds"] for f in frames}
    # a frame's setup, as the first rank to render it paid it
    setups = {}
    for u in sorted(units, key=lambda u: u["at"]):
        setups.setdefault(u["frame"], u.get("setup", 0.0))
    if run["ranks"] == 1 and end and writes:
        rest = end["seconds"] - simulate(run["start_seconds"], tiles, writes,
                                         setups, 1, "shm")
        for fr in writes:
            writes[fr] += max(0.0, rest) / len(writes)
    if P is not None:
        tiles = tiles_p
    if repeat > 1:
        # a sequence of `repeat` frames like the logged one(s)
        nf = max(writes) + 1 if writes else 1
        tiles = [(fr + k * nf, s, b) for k in range(repeat) for fr, s, b in tiles]
        writes = {fr + k * nf: w for k in range(repeat) for fr, w in writes.items()}
        setups = {fr + k * nf: w for k in range(repeat) for fr, w in setups.items()}
    return tiles, writes, setups


def predict(argv):
    path, net, ranks, repeat = argv[0], "10g", [16, 64, 256], 1
    args = argv[1:]
    while args:
        a = args.pop(0)
        if a == "--net":
            net = args.pop(0)
        elif a == "--frames":
            repeat = int(args.pop(0))
        elif a == "--ranks":
            ranks = [int(x) for x in args.pop(0).split(",")]
    run, units, frames, end = read_log(path)
    tiles, writes, setups = job(run, units, frames, end, repeat)
    ntiles = sum(u["tiles"] for u in units) * repeat
    t1 = (run["start_seconds"] + sum(s for _, s, _ in tiles) +
          sum(writes.values()) + sum(setups.values()))
    if repeat == 1 and end:
        t1 = end["seconds"]  # measured
    work = sum(s for _, s, _ in tiles)
    gbytes = sum(b for _, _, b in tiles)
    print(f"job: {run['width']}x{run['height']}, {len(writes)} frame(s), "
          f"{ntiles} tiles of {run['tile']}, work {work:.2f} s, "
          f"compile {run['compile_seconds']:.3f} s, writes "
          f"{sum(writes.values()):.2f} s, gather {gbytes / 1e6:.0f} MB; "
          f"one process {t1:.2f} s; network {net}")
    lat, bw = NETS[net]
    per_tile = gbytes / ntiles
    link = lat + per_tile / bw + per_tile / COPY_BW + PER_UNIT
    serial = run["start_seconds"] + sum(writes.values())
    print(f"rank 0 takes a tile in {1e6 * link:.0f} us against "
          f"{1e3 * work / ntiles:.2f} ms to render one: the gather feeds "
          f"{work / ntiles / link:.0f} ranks at most; start + writes "
          f"({serial:.2f} s) stay serial, each rank sets up each frame "
          f"({1e3 * sum(setups.values()) / len(writes):.1f} ms), so the speed-up stays below "
          f"{t1 / (serial + gbytes * (1 / bw + 1 / COPY_BW)):.1f}")
    print()
    print("| ranks | predicted s | speed-up | efficiency |")
    print("|---:|---:|---:|---:|")
    for P in ranks:
        tp_t, _, _ = job(run, units, frames, end, repeat, P)
        tp = simulate(start_on(run, P, net), tp_t, writes, setups, P, net)
        print(f"| {P} | {tp:.3f} | {t1 / tp:.1f} | {t1 / (P * tp):.2f} |")


def validate(argv):
    cores, paths = 2, []
    args = list(argv)
    while args:
        a = args.pop(0)
        if a == "--cores":
            cores = int(args.pop(0))
        else:
            paths.append(a)
    run1, units1, frames1, end1 = read_log(paths[0])
    _, writes, setups = job(run1, units1, frames1, end1)
    print("| ranks | measured s | from 1 rank's tiles | error | from its own tiles | error |")
    print("|---:|---:|---:|---:|---:|---:|")
    for p in paths:
        run, units, frames, end = read_log(p)
        P = run["ranks"]
        # measured: from MPI_Init on rank 0 to its end
        meas = end["seconds"]
        # rank 0's queue thread takes little; the renderers share the cores
        tiles, _, _ = job(run1, units1, frames1, end1, 1, P)
        pred = simulate(start_on(run1, P, "shm"), tiles, writes, setups, P,
                        "shm", max(1.0, P / cores))
        # the same model over the tile and write times this run measured,
        # which carry the sharing of the cores and the load: the queue,
        # gather and writes alone are modelled
        own_t, own_w, own_s = job(run, units, frames, end)
        own = simulate(run["start_seconds"], own_t, own_w, own_s, P, "shm")
        print(f"| {P} | {meas:.3f} | {pred:.3f} | {100 * (pred - meas) / meas:+.0f}% "
              f"| {own:.3f} | {100 * (own - meas) / meas:+.0f}% |")


if __name__ == "__main__":
    if len(sys.argv) < 3 or sys.argv[1] not in ("predict", "validate"):
        sys.stderr.write(__doc__)
        sys.exit(2)
    (predict if sys.argv[1] == "predict" else validate)(sys.argv[2:])
