#!/usr/bin/env python3
"""Writes a closed (2, 3) torus-knot tube of about N triangles as a glTF file (positions, normals and
indices in one embedded buffer): a dense mesh for timing distance-field bakes.
Usage: make_dense_mesh.py TRIANGLES --out FILE.gltf"""
import argparse
import base64
import json
import math
import struct


def knot(t):
    r = 0.6 + 0.25 * math.cos(3 * t)
    return (r * math.cos(2 * t), 0.25 * math.sin(3 * t), r * math.sin(2 * t))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("triangles", type=int)
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    sides = 40
    segments = max(8, a.triangles // (2 * sides))
    radius = 0.09
    pos, nrm = [], []
    for i in range(segments):
        t = 2 * math.pi * i / segments
        c, n = knot(t), knot(t + 1e-4)
        tangent = [n[k] - c[k] for k in range(3)]
        tl = math.sqrt(sum(x * x for x in tangent))
        tangent = [x / tl for x in tangent]
        up = (0.0, 1.0, 0.0)
        side = [tangent[1] * up[2] - tangent[2] * up[1], tangent[2] * up[0] - tangent[0] * up[2],
                tangent[0] * up[1] - tangent[1] * up[0]]
        sl = math.sqrt(sum(x * x for x in side))
        side = [x / sl for x in side]
        normal = [side[1] * tangent[2] - side[2] * tangent[1], side[2] * tangent[0] - side[0] * tangent[2],
                  side[0] * tangent[1] - side[1] * tangent[0]]
        for j in range(sides):
            v = 2 * math.pi * j / sides
            d = [math.cos(v) * side[k] + math.sin(v) * normal[k] for k in range(3)]
            pos.append([c[k] + radius * d[k] for k in range(3)])
            nrm.append(d)
    idx = []
    for i in range(segments):
        for j in range(sides):
            a0 = i * sides + j
            b0 = ((i + 1) % segments) * sides + j
            c0 = ((i + 1) % segments) * sides + (j + 1) % sides
            d0 = i * sides + (j + 1) % sides
            idx += [a0, b0, c0, a0, c0, d0]
    blob = b"".join(struct.pack("<3f", *p) for p in pos) + b"".join(struct.pack("<3f", *n) for n in nrm)
    ioff = len(blob)
    blob += struct.pack("<%dI" % len(idx), *idx)
    lo = [min(p[k] for p in pos) for k in range(3)]
    hi = [max(p[k] for p in pos) for k in range(3)]
    n = len(pos)
    gltf = {
        "asset": {"version": "2.0", "generator": "hybrid tools/make_dense_mesh.py"},
        "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
        "meshes": [{"name": "knot", "primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1}, "indices": 2, "material": 0}]}],
        "materials": [{"name": "clay", "pbrMetallicRoughness": {"baseColorFactor": [0.8, 0.45, 0.3, 1], "metallicFactor": 0,
                                                                 "roughnessFactor": 0.6}}],
        "buffers": [{"byteLength": len(blob), "uri": "data:application/octet-stream;base64," + base64.b64encode(blob).decode()}],
        "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 12 * n}, {"buffer": 0, "byteOffset": 12 * n, "byteLength": 12 * n},
                        {"buffer": 0, "byteOffset": ioff, "byteLength": 4 * len(idx)}],
        "accessors": [{"bufferView": 0, "componentType": 5126, "count": n, "type": "VEC3", "min": lo, "max": hi},
                      {"bufferView": 1, "componentType": 5126, "count": n, "type": "VEC3"},
                      {"bufferView": 2, "componentType": 5125, "count": len(idx), "type": "SCALAR"}],
    }
    with open(a.out + ".tmp", "w") as f:
        json.dump(gltf, f)
    import os
    os.replace(a.out + ".tmp", a.out)


if __name__ == "__main__":
    main()
