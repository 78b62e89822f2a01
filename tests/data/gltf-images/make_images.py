#!/usr/bin/env python3
"""Writes the embedded-image test files for tests/gltf/test_gltf_images.cpp into this folder.

Five small images, one of each kind glTF files carry (PNG grey, RGB, RGBA and 16-bit RGB, and a
JPEG), and the same scene four times, once per way an image reaches a glTF loader:
  external.gltf    images[].uri names the files beside it
  datauri.gltf     images[].uri is a base64 data URI
  bufferview.gltf  images[].bufferView into an external .bin (mimeType set)
  embedded.glb     images[].bufferView into the GLB BIN chunk (what exporters write)
Every file holds the same bytes for each image, so a decoded texture can be compared texel by
texel with the file read directly. Node i draws a quad with material i: materials 0-3 use image i
as both normal texture and base colour; material 4 uses the grey image as base colour only (a
normal texture is RGB: glTF 2.0 section 3.9.3).

The JPEG is encoded by oiiotool (openimageio-tools); everything else is plain Python.
Run: python3 make_images.py
"""
import base64
import json
import os
import struct
import subprocess
import tempfile
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))
W, H = 24, 16  # not square, so a swapped axis shows


def png(width, height, channels, bits, value):
    """A PNG (no filtering) with value(x, y, c) as each sample."""
    colour_type = {1: 0, 3: 2, 4: 6}[channels]
    rows = b""
    for y in range(height):
        row = bytearray([0])  # filter type None
        for x in range(width):
            for c in range(channels):
                v = value(x, y, c)
                row += struct.pack(">H", v) if bits == 16 else bytes([v])
        rows += bytes(row)

    def chunk(kind, data):
        return (struct.pack(">I", len(data)) + kind + data +
                struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF))

    header = struct.pack(">IIBBBBB", width, height, bits, colour_type, 0, 0, 0)
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", zlib.compress(rows)) +
            chunk(b"IEND", b""))


def images():
    """(file name, mime type, bytes), in image index order."""
    grey = png(W, H, 1, 8, lambda x, y, c: (x * 10 + y * 3) % 256)
    rgb = png(W, H, 3, 8, lambda x, y, c: (x * 9 + y * 15 + c * 80) % 256)
    # Colour above alpha: a reader that premultiplies changes it.
    rgba = png(W, H, 4, 8, lambda x, y, c: 30 + x * 4 + y if c == 3 else 250 - (x + y + c) % 50)
    rgb16 = png(W, H, 3, 16, lambda x, y, c: (x * 2731 + y * 4099 + c * 0x0101 + 1) % 65536)
    with tempfile.TemporaryDirectory() as tmp:
        source = os.path.join(tmp, "rgb.png")
        with open(source, "wb") as f:
            f.write(png(W, H, 3, 8, lambda x, y, c: (x * 11 + y * 7 + c * 60) % 256))
        jpeg_path = os.path.join(tmp, "rgb.jpg")
        subprocess.run(["oiiotool", source, "--attrib", "Compression", "jpeg:90", "-o", jpeg_path],
                       check=True)
        with open(jpeg_path, "rb") as f:
            jpeg = f.read()
    return [("rgb8.png", "image/png", rgb), ("rgba8.png", "image/png", rgba),
            ("rgb16.png", "image/png", rgb16), ("rgb8.jpg", "image/jpeg", jpeg),
            ("grey8.png", "image/png", grey)]


def quad_bin():
    """positions (48) | normals (48) | uvs (32) | u16 indices (12) = 140 bytes."""
    data = b"".join(struct.pack("<3f", *p) for p in [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0)])
    data += struct.pack("<3f", 0, 0, 1) * 4
    data += b"".join(struct.pack("<2f", *t) for t in [(0, 1), (1, 1), (1, 0), (0, 0)])
    data += struct.pack("<6H", 0, 1, 2, 0, 2, 3)
    return data


def scene(image_list, mode):
    """The glTF JSON and the bytes of buffer 0 (geometry, then the images for bufferView modes)."""
    geometry = quad_bin()
    data = bytearray(geometry)
    views = [
        {"buffer": 0, "byteOffset": 0, "byteLength": 48, "target": 34962},
        {"buffer": 0, "byteOffset": 48, "byteLength": 48, "target": 34962},
        {"buffer": 0, "byteOffset": 96, "byteLength": 32, "target": 34962},
        {"buffer": 0, "byteOffset": 128, "byteLength": 12, "target": 34963},
    ]
    json_images = []
    for name, mime, payload in image_list:
        if mode == "external":
            json_images.append({"uri": name})
        elif mode == "datauri":
            json_images.append({"uri": "data:%s;base64,%s" % (mime, base64.b64encode(payload).decode())})
        else:
            data += b"\0" * (-len(data) % 4)
            views.append({"buffer": 0, "byteOffset": len(data), "byteLength": len(payload)})
            json_images.append({"bufferView": len(views) - 1, "mimeType": mime})
            data += payload
    materials = []
    for i in range(4):
        materials.append({"name": image_list[i][0], "normalTexture": {"index": i},
                          "pbrMetallicRoughness": {"baseColorTexture": {"index": i}}})
    materials.append({"name": image_list[4][0],
                      "pbrMetallicRoughness": {"baseColorTexture": {"index": 4}}})
    doc = {
        "asset": {"version": "2.0", "generator": "wrinkle tests/data/gltf-images/make_images.py"},
        "scene": 0,
        "scenes": [{"nodes": list(range(5))}],
        "nodes": [{"name": image_list[i][0], "mesh": i, "translation": [1.5 * i, 0, 0]}
                  for i in range(5)],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2},
                                    "indices": 3, "material": i}]} for i in range(5)],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3",
             "min": [0.0, 0.0, 0.0], "max": [1.0, 1.0, 0.0]},
            {"bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC3"},
            {"bufferView": 2, "componentType": 5126, "count": 4, "type": "VEC2"},
            {"bufferView": 3, "componentType": 5123, "count": 6, "type": "SCALAR"},
        ],
        "bufferViews": views,
        "materials": materials,
        "textures": [{"source": i} for i in range(5)],
        "images": json_images,
        "buffers": [{"byteLength": len(data)}],
    }
    return doc, bytes(data)


def write_json(name, doc):
    with open(os.path.join(HERE, name), "w") as f:
        json.dump(doc, f, indent=1)
        f.write("\n")


def glb(doc, bin_data):
    """A GLB container (glTF 2.0 section 4.4)."""
    text = json.dumps(doc).encode()
    text += b" " * (-len(text) % 4)
    bin_data += b"\0" * (-len(bin_data) % 4)
    body = struct.pack("<II", len(text), 0x4E4F534A) + text
    body += struct.pack("<II", len(bin_data), 0x004E4942) + bin_data
    return struct.pack("<III", 0x46546C67, 2, 12 + len(body)) + body


def main():
    image_list = images()
    for name, _, payload in image_list:
        with open(os.path.join(HERE, name), "wb") as f:
            f.write(payload)

    for mode in ("external", "datauri"):
        doc, data = scene(image_list, mode)
        doc["buffers"][0]["uri"] = "data:application/octet-stream;base64," + base64.b64encode(data).decode()
        write_json(mode + ".gltf", doc)

    doc, data = scene(image_list, "bufferview")
    doc["buffers"][0]["uri"] = "bufferview.bin"
    write_json("bufferview.gltf", doc)
    with open(os.path.join(HERE, "bufferview.bin"), "wb") as f:
        f.write(data)

    doc, data = scene(image_list, "glb")
    with open(os.path.join(HERE, "embedded.glb"), "wb") as f:
        f.write(glb(doc, data))


if __name__ == "__main__":
    main()
