#!/usr/bin/env python3
"""Makes a deterministic synthetic dataset of meshes from the 36 YCB scans, for grasp-bench's
throughput figures (BENCHMARKS.md, "A dataset at scale").

Mesh i is made from scan i mod 36 (sorted by name) with a generator seeded by (seed, i):
  - a uniform scale, log-uniform in [0.6, 1.5];
  - an anisotropic stretch along three random orthogonal axes, each factor log-uniform in
    [0.75, 1.33] (a bottle becomes a flatter or taller bottle: a shape that is not in YCB);
  - a random rotation (the planner must not depend on the scan's own axes);
  - every fourth variant: one midpoint subdivision (4x the triangles; the surface unchanged),
    so that a quarter of the dataset has about 65k triangles instead of 16k.
The output is OBJ (vertices and triangles), one file per mesh, with its recipe in a comment.
The YCB scans are CC BY 4.0 (../shared/meshes/SOURCES.md); so is what this makes of them.

Usage: make_synthetic_dataset.py OUT_DIR [--count 504] [--seed 1] [--source ../shared/meshes]
"""
import argparse
import pathlib
import sys

import numpy as np


def read_obj(path):
    vertices, faces = [], []
    with open(path) as f:
        for line in f:
            if line.startswith("v "):
                vertices.append([float(x) for x in line.split()[1:4]])
            elif line.startswith("f "):
                idx = [int(tok.split("/")[0]) for tok in line.split()[1:]]
                for k in range(1, len(idx) - 1):  # a fan (the scans are triangles already)
                    faces.append([idx[0] - 1, idx[k] - 1, idx[k + 1] - 1])
    return np.array(vertices, dtype=float), np.array(faces, dtype=np.int64)


def subdivide(V, F):
    """Midpoint subdivision: every triangle into four, one new vertex per edge."""
    edges = np.sort(np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]]), axis=1)
    unique, inverse = np.unique(edges, axis=0, return_inverse=True)
    inverse = inverse.reshape(-1)
    mid = len(V) + inverse.reshape(3, -1).T  # per face: midpoints of edges 01, 12, 20
    V2 = np.concatenate([V, 0.5 * (V[unique[:, 0]] + V[unique[:, 1]])])
    a, b, c = F[:, 0], F[:, 1], F[:, 2]
    ab, bc, ca = mid[:, 0], mid[:, 1], mid[:, 2]
    F2 = np.concatenate([np.stack([a, ab, ca], 1), np.stack([ab, b, bc], 1),
                         np.stack([ca, bc, c], 1), np.stack([ab, bc, ca], 1)])
    return V2, F2


def random_rotation(rng):
    q, r = np.linalg.qr(rng.normal(size=(3, 3)))
    q = q * np.sign(np.diag(r))
    if np.linalg.det(q) < 0:
        q[:, 0] = -q[:, 0]
    return q


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("out_dir", type=pathlib.Path)
    ap.add_argument("--count", type=int, default=504)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--source", type=pathlib.Path,
                    default=pathlib.Path(__file__).resolve().parents[1] / ".." / "shared" / "meshes")
    args = ap.parse_args()
    if args.count < 1:
        sys.exit("make_synthetic_dataset: --count must be >= 1")
    scans = sorted(args.source.glob("ycb_*.obj"))
    if len(scans) != 36:
        sys.exit(f"make_synthetic_dataset: expected the 36 YCB scans in {args.source}, found {len(scans)}")
    args.out_dir.mkdir(parents=True, exist_ok=True)
    meshes = {}
    for i in range(args.count):
        scan = scans[i % len(scans)]
        variant = i // len(scans)
        if scan not in meshes:
            meshes[scan] = read_obj(scan)
        V, F = meshes[scan]
        rng = np.random.default_rng([args.seed, i])
        scale = float(np.exp(rng.uniform(np.log(0.6), np.log(1.5))))
        axes = random_rotation(rng)
        stretch = np.exp(rng.uniform(np.log(0.75), np.log(1.33), size=3))
        rotation = random_rotation(rng)
        centre = V.mean(axis=0)
        A = scale * rotation @ axes @ np.diag(stretch) @ axes.T
        W = (V - centre) @ A.T + centre
        G = F
        subdivided = variant % 4 == 3
        if subdivided:
            W, G = subdivide(W, G)
        name = f"syn_{i:04d}_{scan.stem}.obj"
        with open(args.out_dir / name, "w") as out:
            out.write(f"# synthetic mesh {i} (bench/make_synthetic_dataset.py --seed {args.seed})\n")
            out.write(f"# from {scan.name} (YCB Object and Model Set, CC BY 4.0; ../shared/meshes/SOURCES.md)\n")
            out.write(f"# scale {scale:.4f}, stretch {stretch[0]:.4f} {stretch[1]:.4f} {stretch[2]:.4f}, "
                      f"random rotation, subdivided: {'yes' if subdivided else 'no'}; metres\n")
            np.savetxt(out, W, fmt="v %.9g %.9g %.9g")
            np.savetxt(out, G + 1, fmt="f %d %d %d")
    print(f"{args.count} meshes in {args.out_dir}")


if __name__ == "__main__":
    main()
