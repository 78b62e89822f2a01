#!/usr/bin/env python3
"""Tiny image reader and comparisons for the window tests, standard library only.

Reads 8-bit PNG (grey, RGB, RGBA; non-interlaced) and X11 XWD dumps (ZPixmap, 24/32 bits per
pixel, as `xwd -root` writes them), so the tests need neither pip packages nor ImageMagick.

  imgtool.py size FILE                       -> "W H"
  imgtool.py maxdiff A B                     -> largest per-channel difference in codes (RGB)
  imgtool.py mean FILE X Y W H               -> "r g b" mean of the region
"""
import struct
import sys
import zlib


def read_png(path):
    data = open(path, 'rb').read()
    if data[:8] != b'\x89PNG\r\n\x1a\n':
        raise SystemExit(f'{path}: not a PNG')
    pos, idat, width = 8, b'', 0
    while pos < len(data):
        length, kind = struct.unpack('>I4s', data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        pos += 12 + length
        if kind == b'IHDR':
            width, height, depth, ctype, _, _, interlace = struct.unpack('>IIBBBBB', body)
            if depth != 8 or interlace or ctype not in (0, 2, 6):
                raise SystemExit(f'{path}: only 8-bit non-interlaced grey/RGB/RGBA PNGs')
            channels = {0: 1, 2: 3, 6: 4}[ctype]
        elif kind == b'IDAT':
            idat += body
    raw = zlib.decompress(idat)
    stride = width * channels
    rows, prev = [], bytearray(stride)
    for y in range(height):
        f = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - channels] if i >= channels else 0
            b = prev[i]
            c = prev[i - channels] if i >= channels else 0
            if f == 1:
                line[i] = (line[i] + a) & 255
            elif f == 2:
                line[i] = (line[i] + b) & 255
            elif f == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append([tuple(line[x * channels:x * channels + 3]) if channels >= 3
                     else (line[x],) * 3 for x in range(width)])
        prev = line
    return width, height, rows


def read_xwd(path):
    data = open(path, 'rb').read()
    header_size = struct.unpack('>I', data[:4])[0]
    fields = struct.unpack('>25I', data[:100])
    (_, version, fmt, depth, width, height, _, byte_order, _, _, _, bpp, bpl, _, rmask, gmask,
     bmask, _, ncolors, _, _, _, _, _, _) = fields
    if version != 7 or fmt != 2 or bpp not in (24, 32):
        raise SystemExit(f'{path}: only ZPixmap XWD files with 24/32 bits per pixel')
    pixels = data[header_size + ncolors * 12:]
    shift = lambda m: (m & -m).bit_length() - 1
    rs, gs, bs = shift(rmask), shift(gmask), shift(bmask)
    step = bpp // 8
    order = '<' if byte_order == 0 else '>'
    rows = []
    for y in range(height):
        row = []
        for x in range(width):
            off = y * bpl + x * step
            chunk = pixels[off:off + step] + (b'\0' if step == 3 else b'')
            v = struct.unpack(order + 'I', chunk)[0]
            row.append(((v & rmask) >> rs, (v & gmask) >> gs, (v & bmask) >> bs))
        rows.append(row)
    return width, height, rows


def read(path):
    return read_xwd(path) if path.endswith('.xwd') else read_png(path)


def region_mean(rows, x, y, w, h):
    total = [0, 0, 0]
    for yy in range(y, y + h):
        for xx in range(x, x + w):
            for c in range(3):
                total[c] += rows[yy][xx][c]
    return [t / (w * h) for t in total]


def main(argv):
    cmd = argv[1]
    if cmd == 'size':
        w, h, _ = read(argv[2])
        print(w, h)
    elif cmd == 'maxdiff':
        wa, ha, a = read(argv[2])
        wb, hb, b = read(argv[3])
        if (wa, ha) != (wb, hb):
            print(f'sizes differ: {wa}x{ha} and {wb}x{hb}', file=sys.stderr)
            print(255)
            return
        print(max(abs(p - q) for ra, rb in zip(a, b) for pa, pb in zip(ra, rb)
                  for p, q in zip(pa, pb)))
    elif cmd == 'mean':
        _, _, rows = read(argv[2])
        x, y, w, h = map(int, argv[3:7])
        print(' '.join(f'{v:.2f}' for v in region_mean(rows, x, y, w, h)))
    else:
        raise SystemExit(f'unknown command {cmd}')


if __name__ == '__main__':
    main(sys.argv)
