#!/usr/bin/env python3
"""Small files that claim what would not fit (issue 13, section 2): each is a few hundred bytes,
and each claim must be refused before anything is allocated for it.

Usage: make_limit_inputs.py DIR
"""
import base64
import json
import struct
import sys
import zlib
from pathlib import Path


def png_header(width, height, bit_depth=8, colour_type=6):
    """A PNG signature and IHDR chunk claiming width x height, then an empty IDAT and IEND: the
    header readers see the claim, a decoder would allocate for it."""
    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))
    ihdr = struct.pack(">IIBBBBB", width, height, bit_depth, colour_type, 0, 0, 0)
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IDAT", zlib.compress(b"")) + chunk(b"IEND", b"")


def gltf(buffers=(), accessors=(), images=(), mesh=True):
    doc = {"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}]}
    doc["meshes"] = [{"primitives": [{"attributes": {"POSITION": 0}}]}] if mesh else []
    if buffers:
        doc["buffers"] = list(buffers)
    if accessors:
        doc["accessors"] = list(accessors)
    if images:
        doc["images"] = list(images)
        doc["textures"] = [{"source": 0}]
        doc["materials"] = [{"normalTexture": {"index": 0}}]
        doc["meshes"][0]["primitives"][0]["material"] = 0
    return json.dumps(doc)


def main():
    out = Path(sys.argv[1])
    out.mkdir(parents=True, exist_ok=True)
    (out / "png_100000.png").write_bytes(png_header(100000, 100000))
    (out / "png_16000_rgba16.png").write_bytes(png_header(16000, 16000, bit_depth=16))
    # Two buffers of 1 GiB each: within the per-buffer limit, 2 GiB together.
    (out / "buffers_2gib.gltf").write_text(json.dumps({
        "asset": {"version": "2.0"}, "buffers": [{"byteLength": 1 << 30}, {"byteLength": 1 << 30}]}))
    # 10^7 VEC3 positions without a bufferView: zeros, 120 MB the loader would allocate.
    (out / "accessor_no_view.gltf").write_text(gltf(accessors=[{
        "componentType": 5126, "count": 10_000_000, "type": "VEC3", "min": [0, 0, 0], "max": [0, 0, 0]}]))
    # The same with NORMAL and TEXCOORD_0 (zeros too): a primitive `wrinkle tangents` would read.
    doc = json.loads(gltf(accessors=[
        {"componentType": 5126, "count": 10_000_000, "type": t, "min": [0] * n, "max": [0] * n}
        for t, n in (("VEC3", 3), ("VEC3", 3), ("VEC2", 2))]))
    doc["meshes"][0]["primitives"][0]["attributes"].update({"NORMAL": 1, "TEXCOORD_0": 2})
    (out / "accessors_no_view_tangents.gltf").write_text(json.dumps(doc))
    # A data-URI PNG of 100000x100000 as a material's normal texture.
    uri = "data:image/png;base64," + base64.b64encode(png_header(100000, 100000)).decode()
    tri = struct.pack("<9f", 0, 0, 0, 1, 0, 0, 0, 1, 0)
    buffer = {"byteLength": len(tri), "uri": "data:application/octet-stream;base64," + base64.b64encode(tri).decode()}
    doc = json.loads(gltf(buffers=[buffer], accessors=[{"bufferView": 0, "componentType": 5126, "count": 3,
                                                         "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]}],
                          images=[{"uri": uri}]))
    doc["bufferViews"] = [{"buffer": 0, "byteLength": len(tri)}]
    (out / "image_100000.gltf").write_text(json.dumps(doc))
    # One case more than wrinkle golden takes.
    cases = [{"name": f"c{i}", "render": {}, "golden": f"c{i}.png"} for i in range(100001)]
    (out / "manifest_100001.json").write_text(json.dumps({"cases": cases}))


if __name__ == "__main__":
    main()
