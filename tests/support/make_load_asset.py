#!/usr/bin/env python3
"""Writes the load-speed asset of issue 10 section 5: one .glb like a user's download, with five
embedded 2048x2048 JPEGs (base colour, normal, metallic-roughness, occlusion, emissive: wrinkle
uses the first two) on a 121x120-vertex grid (14,520 vertices, 28,560 triangles).

usage: make_load_asset.py ASSETS_DIR OUT.glb [--quality 90] [--content flat|photo]

ASSETS_DIR is the test assets folder (tests/assets). oiiotool (openimageio-tools) does the
encoding. What the two used textures hold:
  flat   (the default) the Khronos NormalTangentTest base colour and normal map, re-encoded: drawn
         art with large flat areas, so each 2048^2 JPEG is ~0.1 MB and decodes in a few ms, the
         cheapest decode a 2048^2 map has and so the hardest case for issue 10's 2x;
  photo  the content of a real asset's maps: the CC0 photographed crate texture
         (textures/crate01_color.png, 512^2) tiled 4 x 4 as the base colour, and a normal map
         made from the terrain height map (textures/terrain_height_r16.png, 1024^2, tiled 2 x 2):
         ~1 MB JPEGs that decode in ~20 ms each, as the JPEGs of the asset the issue measured
         (40 ms each in OpenImageIO).
The other three textures (which wrinkle does not sample) are the Khronos PNGs either way.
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


def photo_maps(assets, tmp):
    """The photo content's base colour and normal map, as 2048^2 PNGs in tmp."""
    textures = os.path.join(assets, "textures")
    colour, height = os.path.join(tmp, "photo_colour.png"), os.path.join(tmp, "height.exr")
    crate = os.path.join(textures, "crate01_color.png")
    subprocess.run(["oiiotool"] + [crate] * 16 + ["--mosaic", "4x4", "-d", "uint8", "-o", colour],
                   check=True)
    terrain = os.path.join(textures, "terrain_height_r16.png")
    subprocess.run(["oiiotool"] + [terrain] * 4 + ["--mosaic", "2x2", "-d", "float", "-o", height],
                   check=True)
    # n = normalize(-k dh/dx, k dh/dy, 1) by central differences (the image's rows run down and
    # glTF's green points up the image), k = 100: the terrain's whole height range over 50 texels.
    nx, ny = os.path.join(tmp, "nx.exr"), os.path.join(tmp, "ny.exr")
    length, normal = os.path.join(tmp, "length.exr"), os.path.join(tmp, "photo_normal.png")
    subprocess.run(["oiiotool", height, "--cshift", "-1+0", height, "--cshift", "+1+0", "--sub",
                    "--mulc", "-100", "-o", nx], check=True)
    subprocess.run(["oiiotool", height, "--cshift", "+0-1", height, "--cshift", "+0+1", "--sub",
                    "--mulc", "100", "-o", ny], check=True)
    subprocess.run(["oiiotool", nx, nx, "--mul", ny, ny, "--mul", "--add", "--addc", "1",
                    "--powc", "0.5", "-o", length], check=True)
    subprocess.run(["oiiotool", nx, length, "--div", ny, length, "--div", "--chappend",
                    height, "--mulc", "0", "--addc", "1", length, "--div", "--chappend",
                    "--mulc", "0.5", "--addc", "0.5", "--chnames", "R,G,B", "-d", "uint8",
                    "-o", normal], check=True)
    return colour, normal


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("assets")
    parser.add_argument("output")
    parser.add_argument("--quality", type=int, default=90)
    parser.add_argument("--content", choices=["flat", "photo"], default="flat")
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
        if args.content == "photo":
            sources[0], sources[1] = photo_maps(args.assets, tmp)
        image_views = [view(jpeg(s, args.quality, tmp)) for s in sources]
    lo = [min(p[k] for p in positions) for k in range(3)]
    hi = [max(p[k] for p in positions) for k in range(3)]
    doc = {
        "asset": {"version": "2.0",
                  "generator": "wrinkle tests/support/make_load_asset.py --content " + args.content},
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
