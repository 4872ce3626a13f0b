#!/usr/bin/python3
"""Writes content/game/crate.gltf: the course's prop, a unit cube (centred, 1 m a side) with face
normals and a wooden material, its buffer embedded. Run from the project's root."""
import base64
import json
import struct
import sys

def cube():
    positions, normals, indices = [], [], []
    for axis in range(3):
        for sign in (1, -1):
            n = [0, 0, 0]
            n[axis] = sign
            u = [0, 0, 0]
            v = [0, 0, 0]
            u[(axis + 1) % 3] = 1
            v[(axis + 2) % 3] = 1
            base = len(positions)
            for a, b in ((-1, -1), (1, -1), (1, 1), (-1, 1)):
                positions.append([0.5 * (n[i] + a * u[i] + b * v[i]) for i in range(3)])
                normals.append(n)
            quad = [0, 1, 2, 0, 2, 3] if sign > 0 else [0, 2, 1, 0, 3, 2]
            indices += [base + q for q in quad]
    return positions, normals, indices

def main(out):
    positions, normals, indices = cube()
    data = b"".join(struct.pack("<3f", *p) for p in positions)
    data += b"".join(struct.pack("<3f", *n) for n in normals)
    data += b"".join(struct.pack("<H", i) for i in indices)
    count = len(positions)
    gltf = {
        "asset": {"version": "2.0", "generator": "hybrid tools/make_crate_gltf.py"},
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0, "name": "crate"}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1}, "indices": 2, "material": 0}]}],
        "materials": [{"name": "wood", "pbrMetallicRoughness": {"baseColorFactor": [0.55, 0.36, 0.18, 1],
                                                                 "metallicFactor": 0, "roughnessFactor": 0.75}}],
        "buffers": [{"byteLength": len(data),
                     "uri": "data:application/octet-stream;base64," + base64.b64encode(data).decode()}],
        "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 12 * count, "target": 34962},
                        {"buffer": 0, "byteOffset": 12 * count, "byteLength": 12 * count, "target": 34962},
                        {"buffer": 0, "byteOffset": 24 * count, "byteLength": 2 * len(indices), "target": 34963}],
        "accessors": [{"bufferView": 0, "componentType": 5126, "count": count, "type": "VEC3",
                       "min": [-0.5, -0.5, -0.5], "max": [0.5, 0.5, 0.5]},
                      {"bufferView": 1, "componentType": 5126, "count": count, "type": "VEC3"},
                      {"bufferView": 2, "componentType": 5123, "count": len(indices), "type": "SCALAR"}],
    }
    with open(out, "w") as f:
        json.dump(gltf, f, indent=1)
        f.write("\n")

if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "content/game/crate.gltf")
