#!/usr/bin/env python3
"""xwd_to_png.py IN.xwd OUT.png: an X window dump (xwd, ZPixmap, 24 or 32 bits per pixel, as Xvfb's
root window gives) as PNG, with numpy and zlib only (no ImageMagick on a fresh machine)."""
import struct
import sys
import zlib

import numpy as np


def read_xwd(path):
    data = open(path, 'rb').read()
    fields = struct.unpack('>25I', data[:100])
    header_size, version, pixmap_format, _depth, width, height = fields[:6]
    byte_order, bits_per_pixel, bytes_per_line, ncolors = fields[7], fields[11], fields[12], fields[19]
    red_mask, green_mask, blue_mask = fields[14], fields[15], fields[16]  # [13]: visual class
    if version != 7 or pixmap_format != 2 or bits_per_pixel not in (24, 32):
        raise SystemExit('%s: unsupported xwd (version %d, format %d, %d bpp)'
                         % (path, version, pixmap_format, bits_per_pixel))
    offset = header_size + 12 * ncolors
    step = bits_per_pixel // 8
    rows = np.frombuffer(data, np.uint8, bytes_per_line * height, offset)
    pixels = rows.reshape(height, bytes_per_line)[:, :width * step].reshape(height, width, step)
    pixels = pixels.astype(np.uint32)
    if byte_order == 0:  # LSBFirst: the pixel value's low byte comes first
        pixels = pixels[:, :, ::-1]
    values = np.zeros((height, width), np.uint32)
    for b in range(step):
        values = (values << 8) | pixels[:, :, b]

    def channel(mask):
        low = (mask & -mask).bit_length() - 1
        return ((values & mask) >> low).astype(np.uint8)
    return np.dstack([channel(red_mask), channel(green_mask), channel(blue_mask)])


def write_png(path, rgb):
    height, width, _ = rgb.shape
    raw = b''.join(b'\x00' + rgb[y].tobytes() for y in range(height))

    def block(kind, payload):
        return (struct.pack('>I', len(payload)) + kind + payload +
                struct.pack('>I', zlib.crc32(kind + payload) & 0xffffffff))
    with open(path, 'wb') as out:
        out.write(b'\x89PNG\r\n\x1a\n')
        out.write(block(b'IHDR', struct.pack('>IIBBBBB', width, height, 8, 2, 0, 0, 0)))
        out.write(block(b'IDAT', zlib.compress(raw, 9)))
        out.write(block(b'IEND', b''))


if __name__ == '__main__':
    if len(sys.argv) != 3:
        raise SystemExit(__doc__)
    write_png(sys.argv[2], read_xwd(sys.argv[1]))
