# SPDX-License-Identifier: BSD-3-Clause
"""Converts an X window dump (xwd, 24/32-bit ZPixmap TrueColor, as `xwd -root` writes under
Xvfb) to an RGB PNG, optionally cropped; plain Python, since neither ImageMagick nor PIL is a
dependency of the project.

    python3 xwd2png.py in.xwd out.png [x,y,width,height]
"""
import struct
import sys
import zlib


def read_xwd(path):
    data = open(path, "rb").read()
    header = struct.unpack(">25I", data[:100])
    header_size, pixmap_format, width, height = header[0], header[2], header[4], header[5]
    byte_order, bits_per_pixel, bytes_per_line = header[7], header[11], header[12]
    ncolors = header[19]
    if pixmap_format != 2 or bits_per_pixel not in (24, 32):
        raise SystemExit("%s: only 24/32-bit ZPixmap dumps are supported" % path)
    step = bits_per_pixel // 8
    pixels = data[header_size + 12 * ncolors:]
    rows = []
    for y in range(height):
        line = pixels[y * bytes_per_line:y * bytes_per_line + width * step]
        # Channel order follows the dump's byte order (red mask 0xff0000).
        if byte_order == 0:
            b, g, r = line[0::step], line[1::step], line[2::step]
        else:
            r, g, b = line[step - 3::step], line[step - 2::step], line[step - 1::step]
        row = bytearray(3 * width)
        row[0::3], row[1::3], row[2::3] = r, g, b
        rows.append(bytes(row))
    return width, height, rows


def write_png(path, width, height, rows):
    def chunk(kind, body):
        crc = zlib.crc32(kind + body) & 0xFFFFFFFF
        return struct.pack(">I", len(body)) + kind + body + struct.pack(">I", crc)

    raw = b"".join(b"\0" + row for row in rows)
    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n")
        f.write(chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)))
        f.write(chunk(b"IDAT", zlib.compress(raw, 9)))
        f.write(chunk(b"IEND", b""))


def main(argv):
    if len(argv) not in (3, 4):
        raise SystemExit(__doc__)
    width, height, rows = read_xwd(argv[1])
    if len(argv) == 4:
        x, y, w, h = (int(v) for v in argv[3].split(","))
        rows = [row[3 * x:3 * (x + w)] for row in rows[y:y + h]]
        width, height = w, h
    write_png(argv[2], width, height, rows)


if __name__ == "__main__":
    main(sys.argv)
