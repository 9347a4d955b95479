#!/usr/bin/env python3
"""Writes one OFF holding several closed meshes (a file of several components).

    combine_off.py [--scale S] [--shift X,Y,Z] A.off [--scale S] [--shift X,Y,Z] B.off ... > out.off

--scale and --shift apply to the next file only (scaled about the origin, then shifted).
"""
import sys


def off(path):
    t = [l for l in open(path).read().split("\n") if l.strip() and not l.startswith("#")]
    nv, nf = map(int, t[1].split()[:2]) if t[0].strip() == "OFF" else map(int, t[0].split()[1:3])
    body = t[2:] if t[0].strip() == "OFF" else t[1:]
    return [list(map(float, l.split()[:3])) for l in body[:nv]], [list(map(int, l.split()[1:4])) for l in body[nv:nv + nf]]


def main(args):
    verts, faces = [], []
    scale, shift = 1.0, [0.0, 0.0, 0.0]
    i = 0
    while i < len(args):
        if args[i] == "--scale":
            scale = float(args[i + 1]); i += 2; continue
        if args[i] == "--shift":
            shift = [float(c) for c in args[i + 1].split(",")]; i += 2; continue
        v, f = off(args[i])
        base = len(verts)
        verts += [[scale * p[k] + shift[k] for k in range(3)] for p in v]
        faces += [[base + j for j in tri] for tri in f]
        scale, shift = 1.0, [0.0, 0.0, 0.0]
        i += 1
    if not faces:
        sys.exit(__doc__)
    print("OFF"); print(len(verts), len(faces), 0)
    for p in verts: print(*p)
    for tri in faces: print(3, *tri)


if __name__ == "__main__":
    main(sys.argv[1:])
