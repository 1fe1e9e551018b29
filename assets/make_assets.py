#!/usr/bin/env python3
"""Regenerates the procedural assets in this folder (textures, the UV-mapped meshes and the
sky).

Uses only the Python standard library for PNG, EXR and OBJ; JPEG files are converted from
PNG with ImageMagick (`convert`). Run from anywhere: python3 assets/make_assets.py
"""
import math
import os
import struct
import subprocess
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))


def write_png(path, w, h, pixel):
    rows = b""
    for y in range(h):
        rows += b"\0" + bytes(c for x in range(w) for c in pixel(x, y))
    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)
    png = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0))
    png += chunk(b"IDAT", zlib.compress(rows, 9)) + chunk(b"IEND", b"")
    with open(path, "wb") as f:
        f.write(png)


def write_exr(path, w, h, pixel):
    """An uncompressed scanline OpenEXR of 32-bit float R, G, B (pixel(x, y) -> (r, g, b))."""
    def attr(name, kind, data):
        return name.encode() + b"\0" + kind.encode() + b"\0" + struct.pack("<i", len(data)) + data
    chlist = b"".join(c.encode() + b"\0" + struct.pack("<iB3xii", 2, 0, 1, 1) for c in "BGR") + b"\0"
    box = struct.pack("<iiii", 0, 0, w - 1, h - 1)
    header = (attr("channels", "chlist", chlist) + attr("compression", "compression", b"\0")
              + attr("dataWindow", "box2i", box) + attr("displayWindow", "box2i", box)
              + attr("lineOrder", "lineOrder", b"\0") + attr("pixelAspectRatio", "float", struct.pack("<f", 1.0))
              + attr("screenWindowCenter", "v2f", struct.pack("<ff", 0.0, 0.0))
              + attr("screenWindowWidth", "float", struct.pack("<f", 1.0)) + b"\0")
    start = 8 + len(header) + 8 * h
    line_bytes = 12 * w
    offsets = b"".join(struct.pack("<Q", start + y * (8 + line_bytes)) for y in range(h))
    lines = b""
    for y in range(h):
        px = [pixel(x, y) for x in range(w)]
        data = b"".join(struct.pack(f"<{w}f", *[p[c] for p in px]) for c in (2, 1, 0))
        lines += struct.pack("<ii", y, len(data)) + data
    with open(path, "wb") as f:
        f.write(b"\x76\x2f\x31\x01" + struct.pack("<I", 2) + header + offsets + lines)


def sky(x, y, w=128, h=64):
    """An equirectangular sky (Mitsuba's envmap orientation: v down from +y, u = atan2(x, -z)
    / 2 pi): a blue gradient above a brown ground, and a sun 4 degrees in radius, 40
    degrees up, holding most of the light."""
    u, v = (x + 0.5) / w, (y + 0.5) / h
    theta, phi = v * math.pi, u * 2 * math.pi
    d = (math.sin(theta) * math.sin(phi), math.cos(theta), -math.sin(theta) * math.cos(phi))
    up = d[1]
    if up > 0:
        t = up ** 0.5
        c = (0.55 - 0.35 * t, 0.7 - 0.3 * t, 1.0 - 0.1 * t)
    else:
        c = (0.25, 0.2, 0.15)
    sun_theta, sun_phi = math.radians(50), math.radians(120)
    s = (math.sin(sun_theta) * math.sin(sun_phi), math.cos(sun_theta), -math.sin(sun_theta) * math.cos(sun_phi))
    if sum(a * b for a, b in zip(d, s)) > math.cos(math.radians(4.0)):
        c = (900.0, 800.0, 650.0)
    return c


def clamp8(v):
    return max(0, min(255, int(round(v))))


def checker(x, y):
    on = ((x // 32) + (y // 32)) % 2 == 0
    return (232, 222, 200) if on else (70, 78, 92)


def uvgrid(x, y, w=512, h=256):
    u, v = x / w, 1 - y / h
    # hue around u, lighter towards the top; dark grid lines every 1/16 in u and 1/8 in v
    r = 0.5 + 0.5 * math.cos(2 * math.pi * (u + 0.0))
    g = 0.5 + 0.5 * math.cos(2 * math.pi * (u - 1 / 3))
    b = 0.5 + 0.5 * math.cos(2 * math.pi * (u - 2 / 3))
    k = 0.35 + 0.65 * v
    line = (x % (w // 16) in (0, 1)) or (y % (h // 8) in (0, 1))
    if line:
        return (20, 20, 20)
    return tuple(clamp8(255 * (0.15 + 0.85 * c * k)) for c in (r, g, b))


def wood(x, y, w=512):
    """Wood grain that tiles: every term is periodic in x and y over the image."""
    u, v = x / w, y / w
    tau = 2 * math.pi
    d = 6 * v + 0.35 * math.sin(tau * u) + 0.15 * math.sin(tau * (2 * u + v)) + 0.05 * math.sin(tau * (7 * u - 3 * v))
    ring = (0.5 + 0.5 * math.sin(tau * d)) ** 3
    fine = 0.06 * math.sin(tau * (40 * v + 3 * math.sin(tau * u)))
    base = (150, 96, 52)
    dark = (92, 52, 24)
    return tuple(clamp8((b * (1 - ring) + k * ring) * (1 + fine)) for b, k in zip(base, dark))


def torus_obj(path, major=0.3, minor=0.12, nu=64, nv=32):
    lines = ["# torus with UVs and normals, made by make_assets.py"]
    for j in range(nv + 1):
        for i in range(nu + 1):
            u, v = i / nu, j / nv
            phi, theta = 2 * math.pi * u, 2 * math.pi * v
            cx, cz = math.cos(phi), -math.sin(phi)
            x = (major + minor * math.cos(theta)) * cx
            z = (major + minor * math.cos(theta)) * cz
            y = minor * math.sin(theta)
            lines.append(f"v {x:.6f} {y:.6f} {z:.6f}")
            lines.append(f"vt {u * 4:.6f} {v:.6f}")
            lines.append(f"vn {math.cos(theta) * cx:.6f} {math.sin(theta):.6f} {math.cos(theta) * cz:.6f}")
    row = nu + 1
    for j in range(nv):
        for i in range(nu):
            a, b = j * row + i + 1, j * row + i + 2
            c, d = (j + 1) * row + i + 2, (j + 1) * row + i + 1
            lines.append(f"f {a}/{a}/{a} {b}/{b}/{b} {c}/{c}/{c}")
            lines.append(f"f {a}/{a}/{a} {c}/{c}/{c} {d}/{d}/{d}")
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")


def mtl_cube(path_obj, path_mtl):
    """A unit cube whose faces use two MTL materials: a textured diffuse and a Phong."""
    v = [(x, y, z) for x in (-0.5, 0.5) for y in (-0.5, 0.5) for z in (-0.5, 0.5)]
    idx = lambda x, y, z: 1 + (4 if x > 0 else 0) + (2 if y > 0 else 0) + (1 if z > 0 else 0)
    # faces as quads wound counter-clockwise seen from outside
    quads = [
        ((1, -1, -1), (1, 1, -1), (1, 1, 1), (1, -1, 1)),      # +x
        ((-1, -1, 1), (-1, 1, 1), (-1, 1, -1), (-1, -1, -1)),  # -x
        ((-1, 1, -1), (-1, 1, 1), (1, 1, 1), (1, 1, -1)),      # +y
        ((-1, -1, 1), (-1, -1, -1), (1, -1, -1), (1, -1, 1)),  # -y
        ((-1, -1, 1), (1, -1, 1), (1, 1, 1), (-1, 1, 1)),      # +z
        ((1, -1, -1), (-1, -1, -1), (-1, 1, -1), (1, 1, -1)),  # -z
    ]
    out = ["# cube with two MTL materials, made by make_assets.py", "mtllib mtl_cube.mtl"]
    out += [f"v {x} {y} {z}" for x, y, z in v]
    out += ["vt 0 0", "vt 1 0", "vt 1 1", "vt 0 1"]
    for k, q in enumerate(quads):
        if k in (0, 2):
            out.append("usemtl checker_diffuse" if k == 0 else "usemtl red_plastic")
        ids = [idx(*[c * 0.5 for c in p]) for p in q]
        out.append("f " + " ".join(f"{i}/{t + 1}" for t, i in enumerate(ids)))
    with open(path_obj, "w") as f:
        f.write("\n".join(out) + "\n")
    with open(path_mtl, "w") as f:
        f.write("newmtl checker_diffuse\nKd 0.8 0.8 0.8\nmap_Kd checker.png\n\n"
                "newmtl red_plastic\nKd 0.6 0.05 0.05\nKs 0.3 0.3 0.3\nNs 80\n")


if __name__ == "__main__":
    write_png(os.path.join(HERE, "checker.png"), 256, 256, checker)
    write_png(os.path.join(HERE, "uvgrid.png"), 512, 256, uvgrid)
    tmp = os.path.join(HERE, "_wood.png")
    write_png(tmp, 512, 512, wood)
    subprocess.run(["convert", tmp, "-quality", "90", os.path.join(HERE, "wood.jpg")], check=True)
    os.remove(tmp)
    torus_obj(os.path.join(HERE, "torus.obj"))
    mtl_cube(os.path.join(HERE, "mtl_cube.obj"), os.path.join(HERE, "mtl_cube.mtl"))
    write_exr(os.path.join(HERE, "sky.exr"), 128, 64, sky)
