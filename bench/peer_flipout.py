#!/usr/bin/env python3
"""Peer benchmark (not a runtime dependency): FlipOut (Sharp & Crane, "You Can
Find Geodesic Paths in Triangle Meshes by Just Flipping Edges", SIGGRAPH Asia
2020; geometry-central via PyPI's potpourri3d) started on every ring of an
rc-plan result, against ropecage's stretched length.

    pip install potpourri3d numpy
    build/pipeline/rc-plan MESH --up z --out result.json --no-grasps
    bench/peer_flipout.py MESH result.json

Each ring's points are snapped to a closed walk of mesh vertices (an edge point
to its nearer end), which FlipOut shortens to a geodesic loop in the same
homotopy class. Printed per ring: ropecage's length, FlipOut's length, their
relative difference and FlipOut's time for that loop.
"""
import json
import sys
import time

import numpy as np
import potpourri3d as pp3d


def read_off(path):
    tok = []
    with open(path) as f:
        for line in f:
            line = line.split("#")[0].split()
            tok.extend(line)
    i = 1 if tok[0].endswith("OFF") else 0
    nv, nf = int(tok[i]), int(tok[i + 1])
    i += 3
    v = np.array(tok[i:i + 3 * nv], dtype=float).reshape(nv, 3)
    i += 3 * nv
    faces = []
    for _ in range(nf):
        n = int(tok[i])
        idx = [int(x) for x in tok[i + 1:i + 1 + n]]
        faces.extend([idx[0], idx[k], idx[k + 1]] for k in range(1, n - 1))
        i += 1 + n
    return v, np.array(faces, dtype=np.int64)


def vertex_walk(ring):
    walk = []
    for on in ring["on"]:
        if "vertex" in on:
            v = on["vertex"]
        else:
            a, b = on["edge"]
            v = a if on["t"] < 0.5 else b
        if not walk or walk[-1] != v:
            walk.append(v)
    while len(walk) > 1 and walk[0] == walk[-1]:
        walk.pop()
    return walk


def loop_length(p):
    p = np.asarray(p)
    return float(np.linalg.norm(np.roll(p, -1, axis=0) - p, axis=1).sum())


def main():
    if len(sys.argv) != 3:
        print(__doc__)
        return 2
    mesh, result = sys.argv[1], sys.argv[2]
    if mesh.lower().endswith(".off"):
        v, f = read_off(mesh)
    else:
        v, f = pp3d.read_mesh(mesh)
    t0 = time.perf_counter()
    solver = pp3d.EdgeFlipGeodesicSolver(v, f)
    setup = time.perf_counter() - t0
    data = json.load(open(result))
    rings = []
    for comp in data["components"]:
        for r in comp.get("rings", []):
            rings.append(r)
            rings.extend(r.get("alternates", {}).get("rings", []))
    print(f"{mesh}: {len(v)} vertices, {len(f)} faces; FlipOut setup {setup * 1e3:.1f} ms; {len(rings)} rings")
    print(f"{'cage':7} {'ropecage':>10} {'FlipOut':>10} {'rel diff':>10} {'FlipOut ms':>10}")
    times, diffs = [], []
    for r in rings:
        walk = vertex_walk(r)
        if len(walk) < 3:
            continue
        t0 = time.perf_counter()
        try:
            pts = solver.find_geodesic_loop(walk)
        except Exception as e:  # a walk FlipOut cannot take (e.g. not a simple loop)
            print(f"{r['cage']:7} {r['length']:10.6f}  FlipOut failed: {e}")
            continue
        dt = time.perf_counter() - t0
        length = loop_length(pts)
        rel = (length - r["length"]) / r["length"]
        times.append(dt)
        diffs.append(rel)
        print(f"{r['cage']:7} {r['length']:10.6f} {length:10.6f} {rel:+10.2e} {dt * 1e3:10.2f}")
    if times:
        print(f"FlipOut: {len(times)} loops, mean {1e3 * sum(times) / len(times):.2f} ms per loop, "
              f"median relative difference {float(np.median(diffs)):+.2e}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
