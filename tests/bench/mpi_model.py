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
           request's round trip costs nothing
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


def one_process(run, units, frames):
    """The single-process time: compile, every tile on one thread, writes."""
    return (run["compile_seconds"] + sum(u["seconds"] for u in units) +
            sum(f["write_seconds"] for f in frames))


def simulate(run, tiles, writes, P, net, stretch=1.0):
    """Wall time of the job on P ranks.  tiles: (frame, seconds, bytes) in
    hand-out order; writes: each frame's write time."""
    lat, bw = NETS[net] if isinstance(net, str) else net
    hops = math.ceil(math.log2(P)) if P > 1 else 0
    start = hops * (lat + run["scene_bytes"] / bw) + run["compile_seconds"]
    left = {}
    for fr, _, _ in tiles:
        left[fr] = left.get(fr, 0) + 1
    free = [(start, r) for r in range(P)]   # (time a rank is free, rank)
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


def job(run, units, frames, repeat=1):
    tiles = [(u["frame"], u["seconds"], u["bytes"]) for u in units]
    writes = {f["frame"]: f["write_seconds"] for f in frames}
    if repeat > 1:
        # a sequence of `repeat` frames like the logged one(s)
        nf = max(writes) + 1 if writes else 1
        tiles = [(fr + k * nf, s, b) for k in range(repeat) for fr, s, b in tiles]
        writes = {fr + k * nf: w for k in range(repeat) for fr, w in writes.items()}
    return tiles, writes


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
    run, units, frames, _ = read_log(path)
    tiles, writes = job(run, units, frames, repeat)
    t1 = (run["compile_seconds"] + sum(s for _, s, _ in tiles) +
          sum(writes.values()))
    work = sum(s for _, s, _ in tiles)
    gbytes = sum(b for _, _, b in tiles)
    print(f"job: {run['width']}x{run['height']}, {len(writes)} frame(s), "
          f"{len(tiles)} tiles of {run['tile']}, work {work:.2f} s, "
          f"compile {run['compile_seconds']:.3f} s, writes "
          f"{sum(writes.values()):.2f} s, gather {gbytes / 1e6:.0f} MB; "
          f"one process {t1:.2f} s; network {net}")
    print("| ranks | predicted s | speed-up | efficiency |")
    print("|---:|---:|---:|---:|")
    for P in ranks:
        tp = simulate(run, tiles, writes, P, net)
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
    tiles, writes = job(run1, units1, frames1)
    print("| ranks | measured s | predicted s | error |")
    print("|---:|---:|---:|---:|")
    for p in paths:
        run, _, _, end = read_log(p)
        P = run["ranks"]
        # measured: from MPI_Init on rank 0 to its end
        meas = end["seconds"]
        # rank 0's queue thread takes little; the renderers share the cores
        pred = simulate(run1, tiles, writes, P, "shm", max(1.0, P / cores))
        print(f"| {P} | {meas:.3f} | {pred:.3f} | {100 * (pred - meas) / meas:+.0f}% |")


if __name__ == "__main__":
    if len(sys.argv) < 3 or sys.argv[1] not in ("predict", "validate"):
        sys.stderr.write(__doc__)
        sys.exit(2)
    (predict if sys.argv[1] == "predict" else validate)(sys.argv[2:])
