#!/usr/bin/env python3
"""Writes content/sky/{px,nx,py,ny,pz,nz}.png: a procedural sky cubemap (gradient, sun, a ring of
hills on the horizon, a few clouds) so reflections show something recognisable. Standard library only."""
import math, os, struct, zlib

SIZE = 64
FACES = {  # Vulkan cube face order and orientation: (major axis, u axis, v axis) for +x -x +y -y +z -z
    "px": ((1, 0, 0), (0, 0, -1), (0, -1, 0)), "nx": ((-1, 0, 0), (0, 0, 1), (0, -1, 0)),
    "py": ((0, 1, 0), (1, 0, 0), (0, 0, 1)), "ny": ((0, -1, 0), (1, 0, 0), (0, 0, -1)),
    "pz": ((0, 0, 1), (1, 0, 0), (0, -1, 0)), "nz": ((0, 0, -1), (-1, 0, 0), (0, -1, 0)),
}
SUN = (0.45, 0.55, -0.7)

def norm(v):
    l = math.sqrt(sum(c * c for c in v)); return tuple(c / l for c in v)

def sky(d):
    x, y, z = d
    az = math.atan2(z, x)
    hills = 0.06 + 0.05 * math.sin(az * 5) + 0.03 * math.sin(az * 13 + 1.0)
    if y < hills:  # ground and hills
        g = 0.25 + 0.15 * max(0.0, y + 0.2)
        return (0.22 * g / 0.3, 0.3 * g / 0.3, 0.16 * g / 0.3) if y > -0.02 else (0.3, 0.27, 0.24)
    t = max(0.0, y) ** 0.5
    c = [0.85 + (0.25 - 0.85) * t, 0.88 + (0.45 - 0.88) * t, 0.95 + (0.85 - 0.95) * t]
    s = norm(SUN)
    sd = x * s[0] + y * s[1] + z * s[2]
    if sd > 0.995: c = [4.0, 3.8, 3.4]
    else: c = [ci + 0.5 * max(0.0, sd) ** 32 for ci in c]
    cloud = max(0.0, math.sin(az * 3.0 + y * 9.0) * math.sin(az * 7.0 - y * 5.0)) * (1 - t)
    return tuple(ci + (1.0 - ci) * 0.6 * cloud for ci in c)

def encode(v):  # linear -> sRGB 8-bit, clamped (the sun saturates)
    v = max(0.0, min(1.0, v))
    return int(round(255 * (12.92 * v if v <= 0.0031308 else 1.055 * v ** (1 / 2.4) - 0.055)))

def png(path, w, h, rows):
    raw = b"".join(b"\x00" + bytes(r) for r in rows)
    chunk = lambda t, d: struct.pack(">I", len(d)) + t + d + struct.pack(">I", zlib.crc32(t + d) & 0xffffffff)
    data = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0)) + \
        chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b"")
    open(path, "wb").write(data)

out = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "content", "sky")
os.makedirs(out, exist_ok=True)
for name, (major, u, v) in FACES.items():
    rows = []
    for j in range(SIZE):
        row = []
        for i in range(SIZE):
            a, b = 2 * (i + 0.5) / SIZE - 1, 2 * (j + 0.5) / SIZE - 1
            d = norm(tuple(major[k] + a * u[k] + b * v[k] for k in range(3)))
            row += [encode(c) for c in sky(d)]
        rows.append(row)
    png(os.path.join(out, name + ".png"), SIZE, SIZE, rows)
print("wrote", out)
