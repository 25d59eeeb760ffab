"""PNG files in numpy: FreeCAD's Python has no imaging library.

- ``write_png(path, rgba)``: an ``(H, W, 4)`` uint8 array as an 8-bit RGBA PNG.
- ``read_png(path)``: an 8-bit grey/RGB/RGBA non-interlaced PNG as ``(H, W, 4)`` floats 0..255, refusing files
  over :data:`MAX_TEXTURE_PIXELS` from their header, before anything is decompressed (a decompression bomb stops
  there), with :class:`cagd_wb.errors.FormatError` for what is not such a PNG.

``FONT``: 5 x 7 bitmaps of the few glyphs that the sample texture writes (:mod:`cagd_wb.samples.quadmap`).
"""
import struct
import zlib

import numpy as np

from cagd_wb.errors import FormatError, ResourceError

#: Largest PNG read (pixels); checked from its header before anything is decompressed (the PNG filters run per
#: byte in Python: a megapixel takes a few seconds).
MAX_TEXTURE_PIXELS = 1024 * 1024


def write_png(path, rgba):
    """Write ``(H, W, 4)`` uint8 as an 8-bit RGBA PNG."""
    a = np.ascontiguousarray(rgba, dtype=np.uint8)
    h, w = a.shape[:2]
    raw = b"".join(b"\x00" + a[y].tobytes() for y in range(h))

    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)
    png = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 6, 0, 0, 0))
    png += chunk(b"IDAT", zlib.compress(raw, 6)) + chunk(b"IEND", b"")
    with open(path, "wb") as fh:
        fh.write(png)


def read_png(path, name="ImageFile"):
    """Read an 8-bit RGB/RGBA/grey PNG (non-interlaced) as ``(H, W, 4)`` floats 0..255; messages start with
    ``name``, the argument or property that holds ``path``."""
    with open(path, "rb") as fh:
        data = fh.read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise FormatError(f"{name}: {path} is not a PNG file")
    pos, idat, hdr = 8, [], None
    while pos + 8 <= len(data):
        n, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + n]
        if kind == b"IHDR" and len(body) == 13:
            hdr = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat.append(body)
        pos += 12 + n
    if hdr is None:
        raise FormatError(f"{name}: {path} has no PNG header (IHDR)")
    w, h, depth, ctype, _, _, interlace = hdr
    channels = {0: 1, 2: 3, 4: 2, 6: 4}.get(ctype)
    if depth != 8 or channels is None or interlace:
        raise FormatError(f"{name}: {path}: only 8-bit non-interlaced grey/RGB/RGBA PNGs are read (depth "
                          f"{depth}, colour type {ctype}, interlace {interlace})")
    if not 0 < w * h <= MAX_TEXTURE_PIXELS:
        raise ResourceError(f"{name}: {path} is {w} x {h} pixels; at most {MAX_TEXTURE_PIXELS} pixels are read")
    size = h * (1 + w * channels)
    try:  # never inflate more than the header promises (a decompression bomb stops there)
        raw = zlib.decompressobj().decompress(b"".join(idat), size)
    except zlib.error as exc:
        raise FormatError(f"{name}: {path}: corrupt image data ({exc})") from None
    if len(raw) != size:
        raise FormatError(f"{name}: {path}: image data holds {len(raw)} bytes, the header needs {size}")
    raw = np.frombuffer(raw, dtype=np.uint8).reshape(h, 1 + w * channels)
    out = np.zeros((h, w * channels), dtype=np.int32)
    prev = np.zeros(w * channels, dtype=np.int32)
    c = channels
    for y in range(h):
        f, line = raw[y, 0], raw[y, 1:].astype(np.int32)
        if f == 0:
            cur = line
        elif f == 2:
            cur = (line + prev) & 255
        else:  # Sub, Average, Paeth depend on the pixel to the left: sequential
            cur = line.copy()
            for x in range(len(cur)):
                left = cur[x - c] if x >= c else 0
                up, ul = prev[x], (prev[x - c] if x >= c else 0)
                if f == 1:
                    cur[x] = (cur[x] + left) & 255
                elif f == 3:
                    cur[x] = (cur[x] + (left + up) // 2) & 255
                else:
                    p = left + up - ul
                    pa, pb, pc = abs(p - left), abs(p - up), abs(p - ul)
                    pred = left if pa <= pb and pa <= pc else (up if pb <= pc else ul)
                    cur[x] = (cur[x] + pred) & 255
        out[y] = cur
        prev = cur
    img = out.reshape(h, w, c).astype(float)
    if c == 1:
        img = np.repeat(img, 3, axis=2)
    elif c == 2:
        img = np.concatenate([np.repeat(img[..., :1], 3, axis=2), img[..., 1:]], axis=2)
    if img.shape[2] == 3:
        img = np.concatenate([img, np.full(img.shape[:2] + (1,), 255.0)], axis=2)
    return img


#: 5 x 7 bitmaps, one string a row ("1" is ink).
FONT = {
    "C": ["01111", "10000", "10000", "10000", "10000", "10000", "01111"],
    "A": ["01110", "10001", "10001", "11111", "10001", "10001", "10001"],
    "G": ["01111", "10000", "10000", "10111", "10001", "10001", "01110"],
    "D": ["11110", "10001", "10001", "10001", "10001", "10001", "11110"],
    "2": ["01110", "10001", "00001", "00110", "01000", "10000", "11111"],
    "1": ["00100", "01100", "00100", "00100", "00100", "00100", "01110"],
}
