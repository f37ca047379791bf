#!/usr/bin/env python3
"""Draws the FMUs' icons, fmu/quadftc/model.png and fmu/quadplant/model.png (committed; run again
after a change): a quadcopter seen from above, 128 x 128 pixels (FMI 3.0 recommends at least
100 x 100), the controller's with a blue body and its diagnosis ring, the plant's grey. Only the
standard library (zlib), so it runs anywhere python3 does."""

import math
import struct
import sys
import zlib
from pathlib import Path

N = 128


def png(pixels) -> bytes:
    """An 8-bit RGBA PNG of the N x N rows of (r, g, b, a) tuples."""
    raw = b"".join(b"\0" + bytes(c for px in row for c in px) for row in pixels)

    def chunk(kind: bytes, data: bytes) -> bytes:
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))

    header = struct.pack(">IIBBBBB", N, N, 8, 6, 0, 0, 0)
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b"")


def icon(body, ring) -> bytes:
    c = (N - 1) / 2
    rotors = [(c + 38 * math.cos(a), c - 38 * math.sin(a)) for a in (0, -math.pi / 2, math.pi, math.pi / 2)]

    def colour(x, y):
        # Rotor discs (rotor 2, at -y, drawn red: the lost rotor of the examples), arms, body.
        for k, (rx, ry) in enumerate(rotors):
            d = math.hypot(x - rx, y - ry)
            if d <= 20:
                edge = d >= 17
                if k == 1:
                    return (200, 40, 40, 255) if edge else (240, 170, 170, 255)
                return (60, 60, 60, 255) if edge else (200, 200, 200, 255)
        arm = (abs(x - c) <= 3 and abs(y - c) <= 38) or (abs(y - c) <= 3 and abs(x - c) <= 38)
        d = math.hypot(x - c, y - c)
        if ring and 18 <= d <= 21:
            return ring
        if d <= 14:
            return body
        if arm:
            return (80, 80, 80, 255)
        return (0, 0, 0, 0)

    return png([[colour(x, y) for x in range(N)] for y in range(N)])


def main(root: Path) -> None:
    for name, body, ring in (("quadftc", (30, 90, 200, 255), (30, 90, 200, 255)),
                             ("quadplant", (110, 110, 110, 255), None)):
        out = root / "fmu" / name / "model.png"
        out.write_bytes(icon(body, ring))
        print(f"{out}: {out.stat().st_size} bytes")


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else Path(__file__).resolve().parent.parent)
