#!/usr/bin/env python3
"""Writes the load-speed asset of issue 10 section 5: one .glb like a user's download, with five
embedded 2048x2048 JPEGs (base colour, normal, metallic-roughness, occlusion, emissive: wrinkle
uses the first two) on a 121x120-vertex grid (14,520 vertices, 28,560 triangles).

usage: make_load_asset.py ASSETS_DIR OUT.glb [--quality 90]

ASSETS_DIR is the shared assets folder (its Khronos NormalTangentTest and NormalTangentMirrorTest
PNGs are re-encoded as the JPEGs); oiiotool (openimageio-tools) does the encoding.
"""
import argparse
import math
import os
import struct
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import pack_glb  # noqa: E402

COLUMNS, ROWS = 121, 120


def grid():
    """positions | normals | uvs | u16 indices of a gently waved sheet, 2 x 2 units."""
    positions, normals, uvs = [], [], []
    for j in range(ROWS):
        for i in range(COLUMNS):
            u, v = i / (COLUMNS - 1), j / (ROWS - 1)
            x, y = 2 * u - 1, 1 - 2 * v
            z = 0.05 * math.sin(3 * x) * math.cos(3 * y)
            dzdx = 0.15 * math.cos(3 * x) * math.cos(3 * y)
            dzdy = -0.15 * math.sin(3 * x) * math.sin(3 * y)
            n = (-dzdx, -dzdy, 1.0)
            length = math.sqrt(sum(c * c for c in n))
            positions.append((x, y, z))
            normals.append(tuple(c / length for c in n))
            uvs.append((u, v))
    indices = []
    for j in range(ROWS - 1):
        for i in range(COLUMNS - 1):
            a = j * COLUMNS + i
            indices += [a, a + COLUMNS, a + 1, a + 1, a + COLUMNS, a + COLUMNS + 1]
    return positions, normals, uvs, indices


def jpeg(path, quality, tmp):
    out = os.path.join(tmp, os.path.basename(path) + ".jpg")
    subprocess.run(["oiiotool", path, "--attrib", "Compression", "jpeg:%d" % quality, "-o", out],
                   check=True)
    with open(out, "rb") as f:
        return f.read()


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("assets")
    parser.add_argument("output")
    parser.add_argument("--quality", type=int, default=90)
    args = parser.parse_args()
    ntt = os.path.join(args.assets, "gltf", "NormalTangentTest", "glTF", "NormalTangentTest_")
    mirror = os.path.join(args.assets, "gltf", "NormalTangentMirrorTest", "glTF",
                          "NormalTangentMirrorTest_")
    sources = [ntt + "BaseColor.png", ntt + "Normal.png", ntt + "OcclusionRoughnessMetallic.png",
               mirror + "OcclusionRoughnessMetallic.png", mirror + "BaseColor.png"]

    positions, normals, uvs, indices = grid()
    data = bytearray()
    views = []

    def view(payload, target=None):
        data.extend(b"\0" * (-len(data) % 4))
        v = {"buffer": 0, "byteOffset": len(data), "byteLength": len(payload)}
        if target:
            v["target"] = target
        views.append(v)
        data.extend(payload)
        return len(views) - 1

    pos = view(b"".join(struct.pack("<3f", *p) for p in positions), 34962)
    nor = view(b"".join(struct.pack("<3f", *n) for n in normals), 34962)
    tex = view(b"".join(struct.pack("<2f", *t) for t in uvs), 34962)
    idx = view(struct.pack("<%dH" % len(indices), *indices), 34963)
    with tempfile.TemporaryDirectory() as tmp:
        image_views = [view(jpeg(s, args.quality, tmp)) for s in sources]
    lo = [min(p[k] for p in positions) for k in range(3)]
    hi = [max(p[k] for p in positions) for k in range(3)]
    doc = {
        "asset": {"version": "2.0", "generator": "wrinkle tests/support/make_load_asset.py"},
        "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0, "name": "sheet"}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2},
                                    "indices": 3, "material": 0}]}],
        "accessors": [
            {"bufferView": pos, "componentType": 5126, "count": len(positions), "type": "VEC3",
             "min": lo, "max": hi},
            {"bufferView": nor, "componentType": 5126, "count": len(normals), "type": "VEC3"},
            {"bufferView": tex, "componentType": 5126, "count": len(uvs), "type": "VEC2"},
            {"bufferView": idx, "componentType": 5123, "count": len(indices), "type": "SCALAR"},
        ],
        "materials": [{
            "pbrMetallicRoughness": {"baseColorTexture": {"index": 0},
                                     "metallicRoughnessTexture": {"index": 2}},
            "normalTexture": {"index": 1}, "occlusionTexture": {"index": 3},
            "emissiveTexture": {"index": 4}, "emissiveFactor": [0.1, 0.1, 0.1]}],
        "textures": [{"source": i, "sampler": 0} for i in range(5)],
        "samplers": [{"magFilter": 9729, "minFilter": 9987}],
        "images": [{"bufferView": v, "mimeType": "image/jpeg"} for v in image_views],
        "bufferViews": views,
        "buffers": [{"byteLength": len(data)}],
    }
    temporary = args.output + ".tmp"
    with open(temporary, "wb") as f:
        f.write(pack_glb.glb_bytes(doc, bytes(data)))
    os.replace(temporary, args.output)


if __name__ == "__main__":
    main()
