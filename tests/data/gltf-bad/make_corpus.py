#!/usr/bin/env python3
"""Writes the broken glTF corpus for tests/gltf/test_gltf_import.cpp into this folder.

Each file is one small triangle with exactly one defect (see CORPUS below); everything else about
it is valid, so the loader's error must name that defect. Run: python3 make_corpus.py
"""
import base64
import json
import os
import struct

HERE = os.path.dirname(os.path.abspath(__file__))

POSITIONS = [(0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (0.0, 1.0, 0.0)]
NORMALS = [(0.0, 0.0, 1.0)] * 3
UVS = [(0.0, 1.0), (1.0, 1.0), (0.0, 0.0)]


def triangle_bin(positions=POSITIONS, indices=(0, 1, 2)):
    """positions (36 bytes) | normals (36) | uvs (24) | u16 indices (6 + 2 padding) = 104 bytes."""
    data = b"".join(struct.pack("<3f", *p) for p in positions)
    data += b"".join(struct.pack("<3f", *n) for n in NORMALS)
    data += b"".join(struct.pack("<2f", *t) for t in UVS)
    data += struct.pack("<3H", *indices) + b"\0\0"
    return data


def data_uri(data):
    return "data:application/octet-stream;base64," + base64.b64encode(data).decode()


def triangle_gltf(data, uri=None, byte_length=None):
    """A valid one-triangle glTF over `data` (as triangle_bin lays it out)."""
    return {
        "asset": {"version": "2.0", "generator": "wrinkle tests/data/gltf-bad/make_corpus.py"},
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2},
                                    "indices": 3}]}],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
             "min": [0.0, 0.0, 0.0], "max": [1.0, 1.0, 0.0]},
            {"bufferView": 1, "componentType": 5126, "count": 3, "type": "VEC3"},
            {"bufferView": 2, "componentType": 5126, "count": 3, "type": "VEC2"},
            {"bufferView": 3, "componentType": 5123, "count": 3, "type": "SCALAR"},
        ],
        "bufferViews": [
            {"buffer": 0, "byteOffset": 0, "byteLength": 36, "target": 34962},
            {"buffer": 0, "byteOffset": 36, "byteLength": 36, "target": 34962},
            {"buffer": 0, "byteOffset": 72, "byteLength": 24, "target": 34962},
            {"buffer": 0, "byteOffset": 96, "byteLength": 6, "target": 34963},
        ],
        "buffers": [{"uri": uri if uri is not None else data_uri(data),
                     "byteLength": byte_length if byte_length is not None else len(data)}],
    }


def write_json(name, doc):
    with open(os.path.join(HERE, name), "w") as f:
        json.dump(doc, f, indent=1)
        f.write("\n")


def glb(doc, bin_data, json_length_delta=0):
    """A GLB container (glTF 2.0 section 4.4); json_length_delta corrupts the JSON chunk length."""
    text = json.dumps(doc).encode()
    text += b" " * (-len(text) % 4)
    bin_data += b"\0" * (-len(bin_data) % 4)
    body = struct.pack("<II", len(text) + json_length_delta, 0x4E4F534A) + text
    body += struct.pack("<II", len(bin_data), 0x004E4942) + bin_data
    return struct.pack("<III", 0x46546C67, 2, 12 + len(body)) + body


def main():
    data = triangle_bin()

    # External .bin shorter than buffers[0].byteLength.
    write_json("truncated_bin.gltf", triangle_gltf(data, uri="truncated_bin.bin"))
    with open(os.path.join(HERE, "truncated_bin.bin"), "wb") as f:
        f.write(data[:40])

    # An index value (5) past the 3 vertices.
    write_json("index_out_of_range.gltf", triangle_gltf(triangle_bin(indices=(0, 1, 5))))

    # The primitive names accessor 7; the file has 4.
    doc = triangle_gltf(data)
    doc["meshes"][0]["primitives"][0]["indices"] = 7
    write_json("accessor_missing.gltf", doc)

    # POSITION claims 4 elements (48 bytes) in a 36-byte bufferView.
    doc = triangle_gltf(data)
    doc["accessors"][0]["count"] = 4
    doc["accessors"][1]["count"] = 4
    doc["accessors"][2]["count"] = 4
    write_json("accessor_past_view.gltf", doc)

    # A bufferView that runs past the end of its buffer.
    doc = triangle_gltf(data)
    doc["bufferViews"][3]["byteLength"] = 64
    write_json("bufferview_past_buffer.gltf", doc)

    # A normal map whose image file does not exist.
    doc = triangle_gltf(data)
    doc["materials"] = [{"normalTexture": {"index": 0}}]
    doc["textures"] = [{"source": 0}]
    doc["images"] = [{"uri": "does_not_exist.png"}]
    doc["meshes"][0]["primitives"][0]["material"] = 0
    write_json("missing_image.gltf", doc)

    # A NaN in POSITION (min/max stay finite and plausible).
    write_json("nan_positions.gltf",
               triangle_gltf(triangle_bin(positions=[(0, 0, 0), (float("nan"), 0, 0), (0, 1, 0)])))

    # "count": "three".
    doc = triangle_gltf(data)
    doc["accessors"][0]["count"] = "three"
    write_json("wrong_json_types.gltf", doc)

    # POSITION as VEC2.
    doc = triangle_gltf(data)
    doc["accessors"][0]["type"] = "VEC2"
    doc["accessors"][0]["min"] = [0.0, 0.0]
    doc["accessors"][0]["max"] = [1.0, 1.0]
    write_json("wrong_attribute_type.gltf", doc)

    # LINES (mode 1): not triangles.
    doc = triangle_gltf(data)
    doc["meshes"][0]["primitives"][0]["mode"] = 1
    write_json("lines_mode.gltf", doc)

    # byteLength 4 GiB over a 104-byte data URI: refused before anything is allocated.
    write_json("buffer_4gib.gltf", triangle_gltf(data, byte_length=4 << 30))

    # A required extension wrinkle does not have.
    doc = triangle_gltf(data)
    doc["extensionsUsed"] = ["KHR_draco_mesh_compression"]
    doc["extensionsRequired"] = ["KHR_draco_mesh_compression"]
    write_json("required_extension.gltf", doc)

    # A future major version (glTF 2.0 section 3.2: refused, UNKNOWN_ASSET_MAJOR_VERSION).
    doc = triangle_gltf(data)
    doc["asset"]["version"] = "3.0"
    write_json("version_3.gltf", doc)

    # An asset that needs a glTF 2.1 loader.
    doc = triangle_gltf(data)
    doc["asset"]["minVersion"] = "2.1"
    write_json("min_version_2_1.gltf", doc)

    # A normal map whose data URI is percent-encoded text, not base64.
    doc = triangle_gltf(data)
    doc["materials"] = [{"normalTexture": {"index": 0}}]
    doc["textures"] = [{"source": 0}]
    doc["images"] = [{"uri": "data:image/png,%89PNG%0D%0A%1A%0A"}]
    doc["meshes"][0]["primitives"][0]["material"] = 0
    write_json("image_data_uri_not_base64.gltf", doc)

    # A base colour image in a bufferView whose bytes are a GIF (mimeType honest), not PNG or JPEG.
    gif = (b"GIF89a\x01\x00\x01\x00\x80\x00\x00\xff\xff\xff\x00\x00\x00!\xf9\x04\x01\x00"
           b"\x00\x00\x00,\x00\x00\x00\x00\x01\x00\x01\x00\x00\x02\x02D\x01\x00;")
    with_image = data + gif
    doc = triangle_gltf(with_image)
    doc["bufferViews"].append({"buffer": 0, "byteOffset": len(data), "byteLength": len(gif)})
    doc["materials"] = [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}]
    doc["textures"] = [{"source": 0}]
    doc["images"] = [{"bufferView": 4, "mimeType": "image/gif"}]
    doc["meshes"][0]["primitives"][0]["material"] = 0
    write_json("image_not_png_or_jpeg.gltf", doc)

    # A normal map in a bufferView: a JPEG (../gltf-images/rgb8.jpg, from make_images.py) cut off
    # in its scan data. Its header is whole, so `wrinkle render`, which decodes JPEGs into their
    # textures, finds the cut at the upload: it must still be bad input naming images[0].
    with open(os.path.join(HERE, "..", "gltf-images", "rgb8.jpg"), "rb") as f:
        cut = f.read()
    sos = cut.index(b"\xff\xda")
    scan = sos + 2 + struct.unpack(">H", cut[sos + 2:sos + 4])[0]  # where the scan data starts
    cut = cut[:scan + (len(cut) - scan) // 2]
    with_image = data + cut
    doc = triangle_gltf(with_image)
    doc["bufferViews"].append({"buffer": 0, "byteOffset": len(data), "byteLength": len(cut)})
    doc["materials"] = [{"normalTexture": {"index": 0}}]
    doc["textures"] = [{"source": 0}]
    doc["images"] = [{"bufferView": 4, "mimeType": "image/jpeg"}]
    doc["meshes"][0]["primitives"][0]["material"] = 0
    write_json("image_jpeg_cut_short.gltf", doc)

    with open(os.path.join(HERE, "not_json.gltf"), "w") as f:
        f.write("this is not JSON { \"asset\": \n")

    # KHR_mesh_quantization is used, but NORMAL is normalized UNSIGNED_BYTE, a type its table does
    # not allow (NORMAL: FLOAT, normalized BYTE, normalized SHORT). Normals (0, 0, 1) stored as
    # (0, 0, 255) with the stride of 4 the extension asks for.
    quantized = data[:36] + b"".join(struct.pack("<4B", 0, 0, 255, 0) for _ in range(3)) + data[72:]
    doc = triangle_gltf(quantized)
    doc["extensionsUsed"] = ["KHR_mesh_quantization"]
    doc["extensionsRequired"] = ["KHR_mesh_quantization"]
    doc["accessors"][1].update({"componentType": 5121, "normalized": True})
    doc["bufferViews"][1].update({"byteLength": 12, "byteStride": 4})
    doc["bufferViews"][2]["byteOffset"] = 48
    doc["bufferViews"][3]["byteOffset"] = 72
    write_json("quantized_type_not_allowed.gltf", doc)

    # EXT_meshopt_compression: POSITION's bufferView lives in a fallback buffer (no data of its
    # own) and its compressed stream in buffer 0 is 40 bytes that are not an ATTRIBUTES stream (the
    # header byte must be 0xa0).
    junk = bytes(range(40))
    doc = triangle_gltf(data + junk)
    doc["extensionsUsed"] = ["EXT_meshopt_compression"]
    doc["extensionsRequired"] = ["EXT_meshopt_compression"]
    doc["buffers"].append({"byteLength": 36,
                           "extensions": {"EXT_meshopt_compression": {"fallback": True}}})
    doc["bufferViews"][0] = {
        "buffer": 1, "byteOffset": 0, "byteLength": 36, "byteStride": 12, "target": 34962,
        "extensions": {"EXT_meshopt_compression": {
            "buffer": 0, "byteOffset": len(data), "byteLength": len(junk), "byteStride": 12,
            "count": 3, "mode": "ATTRIBUTES"}}}
    write_json("meshopt_does_not_decode.gltf", doc)

    # GLB whose JSON chunk claims 1000 bytes more than the file holds.
    doc = triangle_gltf(data)
    del doc["buffers"][0]["uri"]
    with open(os.path.join(HERE, "bad_chunk_length.glb"), "wb") as f:
        f.write(glb(doc, data, json_length_delta=1000))


if __name__ == "__main__":
    main()
