#!/usr/bin/env python3
"""Writes a scene of N SDF primitives (mixed shapes, some smooth blends and subtractions) scattered
over a floor, for benches and tests of culling. Deterministic for a given N and seed. Eight shapes
alone and four two-shape prefabs: twelve distinct structures at most.

Usage: tools/make_many_scene.py N --out SCENE.json [--seed S]
"""
import argparse
import json
import math
import os
import random
import sys


def shape(rng, radius):
    kind = rng.choice(["sphere", "box", "round_box", "torus", "capsule", "cylinder", "octahedron", "ellipsoid"])
    r = radius * rng.uniform(0.5, 1.0)
    if kind == "sphere":
        return {"shape": "sphere", "radius": r}
    if kind == "box":
        return {"shape": "box", "half_size": [r * rng.uniform(0.5, 1), r * rng.uniform(0.5, 1), r * rng.uniform(0.5, 1)]}
    if kind == "round_box":
        return {"shape": "round_box", "half_size": [r * 0.7, r * 0.6, r * 0.7], "radius": r * 0.2}
    if kind == "torus":
        return {"shape": "torus", "major_radius": r * 0.7, "minor_radius": r * 0.3}
    if kind == "capsule":
        return {"shape": "capsule", "a": [0, -r * 0.6, 0], "b": [0, r * 0.6, 0], "radius": r * 0.35}
    if kind == "cylinder":
        return {"shape": "cylinder", "radius": r * 0.6, "half_height": r * 0.8}
    if kind == "octahedron":
        return {"shape": "octahedron", "radius": r}
    return {"shape": "ellipsoid", "radii": [r, r * 0.6, r * 0.8]}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("n", type=int)
    ap.add_argument("--out", required=True)
    ap.add_argument("--seed", type=int, default=1)
    args = ap.parse_args()
    if not 1 <= args.n <= 100000:
        sys.exit("error: N must be in [1, 100000]")
    rng = random.Random(args.seed)
    # A square field whose area grows with N: the density, and so what a pixel sees, stays alike.
    side = 2.0 * math.sqrt(args.n)
    radius = 0.45
    nodes, count = [], 0
    while count < args.n:
        pos = [rng.uniform(-side / 2, side / 2), radius, rng.uniform(-side, 0)]
        rot = [0, rng.uniform(0, 180), 0]
        kind = rng.random()
        # Compounds come from a few prefabs, as a level's props do: the GPU runs one function per
        # distinct structure (compile/sdf_codegen.h), not per instance.
        if kind < 0.15 and args.n - count >= 2:  # a smooth blend of two
            first = rng.choice(["sphere", "round_box"])
            a = shape(rng, radius * 0.8)
            while a["shape"] != first:
                a = shape(rng, radius * 0.8)
            b = {"shape": "capsule", "a": [0, -radius * 0.4, 0], "b": [0, radius * 0.4, 0], "radius": radius * 0.3,
                 "position": [radius * 0.6, radius * 0.3, 0]}
            nodes.append({"op": "smooth_union", "radius": 0.15, "position": pos, "rotation_deg": rot,
                          "material": rng.choice(["red", "green", "blue", "white"]), "children": [a, b]})
            count += 2
        elif kind < 0.25 and args.n - count >= 2:  # a box or cylinder with a sphere cut out of it
            base = rng.choice(["box", "cylinder"])
            a = shape(rng, radius)
            while a["shape"] != base:
                a = shape(rng, radius)
            b = {"shape": "sphere", "radius": radius * 0.5, "position": [radius * 0.5, radius * 0.3, 0]}
            nodes.append({"op": "subtract", "position": pos, "rotation_deg": rot,
                          "material": rng.choice(["red", "green", "blue", "white"]), "children": [a, b]})
            count += 2
        else:
            s = shape(rng, radius)
            s.update({"position": pos, "rotation_deg": rot, "material": rng.choice(["red", "green", "blue", "white"])})
            nodes.append(s)
            count += 1
    scene = {
        "camera": {"position": [0, 2.5, 4], "target": [0, 0.3, -side / 3], "fov_y_deg": 55, "near": 0.05,
                   "far": 4 * side + 50},
        "lights": [{"type": "directional", "direction": [-0.4, -1, -0.3], "color": [1, 0.97, 0.9], "intensity": 3,
                    "radius": 0.02}],
        "sky": {"type": "gradient", "zenith": [0.2, 0.4, 0.8], "horizon": [0.8, 0.9, 1.0]},
        "materials": {"red": {"color": [0.8, 0.15, 0.1], "roughness": 0.5},
                      "green": {"color": [0.2, 0.7, 0.3], "roughness": 0.4},
                      "blue": {"color": [0.15, 0.3, 0.8], "roughness": 0.3, "metallic": 0.5},
                      "white": {"color": [0.85, 0.85, 0.8], "roughness": 0.6}},
        "sdf": [{"shape": "plane", "material": {"color": [0.5, 0.5, 0.5], "roughness": 0.8}}] + nodes,
    }
    tmp = args.out + ".tmp"
    with open(tmp, "w") as f:
        json.dump(scene, f, indent=1)
        f.write("\n")
    os.replace(tmp, args.out)


if __name__ == "__main__":
    main()
