"""Line plots as PNG with the Python standard library only (no matplotlib here): a canvas, a 5x7
bitmap font, axes with ticks and labels, one polyline with square markers per series, a legend.
Used by scripts/accuracy for the docs/accuracy.md figures."""

import struct
import zlib

# 5x7 glyphs, rows top to bottom. Upper-case text is drawn in lower case.
_GLYPHS = {
    " ": "00000 00000 00000 00000 00000 00000 00000",
    "0": "01110 10001 10011 10101 11001 10001 01110",
    "1": "00100 01100 00100 00100 00100 00100 01110",
    "2": "01110 10001 00001 00010 00100 01000 11111",
    "3": "11111 00010 00100 00010 00001 10001 01110",
    "4": "00010 00110 01010 10010 11111 00010 00010",
    "5": "11111 10000 11110 00001 00001 10001 01110",
    "6": "00110 01000 10000 11110 10001 10001 01110",
    "7": "11111 00001 00010 00100 01000 01000 01000",
    "8": "01110 10001 10001 01110 10001 10001 01110",
    "9": "01110 10001 10001 01111 00001 00010 01100",
    "a": "00000 00000 01110 00001 01111 10001 01111",
    "b": "10000 10000 10110 11001 10001 10001 11110",
    "c": "00000 00000 01110 10000 10000 10001 01110",
    "d": "00001 00001 01101 10011 10001 10001 01111",
    "e": "00000 00000 01110 10001 11111 10000 01110",
    "f": "00110 01001 01000 11100 01000 01000 01000",
    "g": "00000 01111 10001 10001 01111 00001 01110",
    "h": "10000 10000 10110 11001 10001 10001 10001",
    "i": "00100 00000 01100 00100 00100 00100 01110",
    "j": "00010 00000 00110 00010 00010 10010 01100",
    "k": "10000 10000 10010 10100 11000 10100 10010",
    "l": "01100 00100 00100 00100 00100 00100 01110",
    "m": "00000 00000 11010 10101 10101 10001 10001",
    "n": "00000 00000 10110 11001 10001 10001 10001",
    "o": "00000 00000 01110 10001 10001 10001 01110",
    "p": "00000 00000 11110 10001 11110 10000 10000",
    "q": "00000 00000 01101 10011 01111 00001 00001",
    "r": "00000 00000 10110 11001 10000 10000 10000",
    "s": "00000 00000 01110 10000 01110 00001 11110",
    "t": "01000 01000 11100 01000 01000 01001 00110",
    "u": "00000 00000 10001 10001 10001 10011 01101",
    "v": "00000 00000 10001 10001 10001 01010 00100",
    "w": "00000 00000 10001 10001 10101 10101 01010",
    "x": "00000 00000 10001 01010 00100 01010 10001",
    "y": "00000 00000 10001 10001 01111 00001 01110",
    "z": "00000 00000 11111 00010 00100 01000 11111",
    ".": "00000 00000 00000 00000 00000 01100 01100",
    ",": "00000 00000 00000 00000 01100 00100 01000",
    "-": "00000 00000 00000 11111 00000 00000 00000",
    "%": "11000 11001 00010 00100 01000 10011 00011",
    "(": "00010 00100 01000 01000 01000 00100 00010",
    ")": "01000 00100 00010 00010 00010 00100 01000",
    "/": "00000 00001 00010 00100 01000 10000 00000",
    ":": "00000 01100 01100 00000 01100 01100 00000",
    "=": "00000 00000 11111 00000 11111 00000 00000",
    "+": "00000 00100 00100 11111 00100 00100 00000",
    "_": "00000 00000 00000 00000 00000 00000 11111",
    ">": "01000 00100 00010 00001 00010 00100 01000",
    "<": "00010 00100 01000 10000 01000 00100 00010",
    "*": "00000 00100 10101 01110 10101 00100 00000",
    ";": "00000 01100 01100 00000 01100 00100 01000",
    "?": "01110 10001 00001 00010 00100 00000 00100",
}

# Distinguishable colours (Okabe-Ito).
COLOURS = [(0, 114, 178), (213, 94, 0), (0, 158, 115), (204, 121, 167), (230, 159, 0), (86, 180, 233),
           (0, 0, 0)]


class Canvas:
    def __init__(self, width, height, background=(255, 255, 255)):
        self.w, self.h = width, height
        self.px = bytearray(bytes(background) * (width * height))

    def set(self, x, y, colour):
        if 0 <= x < self.w and 0 <= y < self.h:
            i = 3 * (y * self.w + x)
            self.px[i:i + 3] = bytes(colour)

    def rect(self, x0, y0, x1, y1, colour):
        for y in range(max(0, y0), min(self.h, y1 + 1)):
            for x in range(max(0, x0), min(self.w, x1 + 1)):
                self.set(x, y, colour)

    def line(self, x0, y0, x1, y1, colour, width=1):
        x0, y0, x1, y1 = int(round(x0)), int(round(y0)), int(round(x1)), int(round(y1))
        dx, dy = abs(x1 - x0), -abs(y1 - y0)
        sx, sy = (1 if x0 < x1 else -1), (1 if y0 < y1 else -1)
        err = dx + dy
        lo, hi = -(width // 2), (width - 1) // 2
        while True:
            for oy in range(lo, hi + 1):
                for ox in range(lo, hi + 1):
                    self.set(x0 + ox, y0 + oy, colour)
            if x0 == x1 and y0 == y1:
                break
            e2 = 2 * err
            if e2 >= dy:
                err += dy
                x0 += sx
            if e2 <= dx:
                err += dx
                y0 += sy

    def text(self, x, y, s, colour=(0, 0, 0), scale=2):
        for ch in s.lower():
            rows = _GLYPHS.get(ch, _GLYPHS["?"]).split()
            for r, row in enumerate(rows):
                for c, bit in enumerate(row):
                    if bit == "1":
                        self.rect(x + c * scale, y + r * scale, x + (c + 1) * scale - 1, y + (r + 1) * scale - 1,
                                  colour)
            x += 6 * scale

    def png(self, path):
        raw = b"".join(b"\x00" + bytes(self.px[3 * y * self.w:3 * (y + 1) * self.w]) for y in range(self.h))

        def chunk(kind, data):
            return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)

        with open(path, "wb") as f:
            f.write(b"\x89PNG\r\n\x1a\n")
            f.write(chunk(b"IHDR", struct.pack(">IIBBBBB", self.w, self.h, 8, 2, 0, 0, 0)))
            f.write(chunk(b"IDAT", zlib.compress(raw, 9)))
            f.write(chunk(b"IEND", b""))


def text_width(s, scale=2):
    return 6 * scale * len(s)


def _ticks(lo, hi, n=5):
    span = hi - lo
    raw = span / n
    mag = 10 ** len(str(int(raw))) / 10 if raw >= 1 else 1.0
    step = 1.0
    for m in (0.01, 0.02, 0.05, 0.1, 0.2, 0.5, 1, 2, 5, 10, 20, 50, 100):
        step = m * mag if raw >= 1 else m
        if span / step <= n:
            break
    out, v = [], lo
    while v <= hi + 1e-9:
        out.append(v)
        v += step
    return out


def line_plot(path, title, x_label, y_label, series, y_max, x_max=None, hlines=()):
    """series: [(label, [(x, y), ...])]; hlines: [(y, label)] dashed target lines."""
    width, height = 920, 470
    left, right, top, bottom = 80, 300, 56, 60
    c = Canvas(width, height)
    pw, ph = width - left - right, height - top - bottom
    xs = [x for _, pts in series for x, _ in pts]
    x_hi = x_max if x_max is not None else (max(xs) if xs else 1)
    x_hi = max(x_hi, 1)

    def X(x):
        return left + pw * x / x_hi

    def Y(y):
        return top + ph * (1 - min(max(y, 0), y_max) / y_max)

    c.text(left, 12, title, scale=2)
    c.text(left, 34, y_label, (60, 60, 60), scale=2)
    grey, dark = (225, 225, 225), (40, 40, 40)
    for t in _ticks(0, y_max):
        c.line(left, Y(t), left + pw, Y(t), grey)
        label = ("%g" % t)
        c.text(left - 8 - text_width(label), int(Y(t)) - 7, label, dark)
    for t in _ticks(0, x_hi, 10):
        c.line(X(t), top, X(t), top + ph, grey)
        label = "%g" % t
        c.text(int(X(t)) - text_width(label) // 2, top + ph + 8, label, dark)
    c.line(left, top, left, top + ph, dark)
    c.line(left, top + ph, left + pw, top + ph, dark)
    c.text(left + pw // 2 - text_width(x_label) // 2, top + ph + 32, x_label, (60, 60, 60))
    for y, label in hlines:
        yy = Y(y)
        for x in range(left, left + pw, 12):
            c.line(x, yy, min(x + 6, left + pw), yy, (150, 0, 0))
        c.text(left + pw - text_width(label, 1) - 4, int(yy) - 10, label, (150, 0, 0), scale=1)
    for i, (label, pts) in enumerate(series):
        col = COLOURS[i % len(COLOURS)]
        for (x0, y0), (x1, y1) in zip(pts, pts[1:]):
            c.line(X(x0), Y(y0), X(x1), Y(y1), col, width=2)
        for x, y in pts:
            c.rect(int(X(x)) - 3, int(Y(y)) - 3, int(X(x)) + 3, int(Y(y)) + 3, col)
        ly = top + 10 + 26 * i
        c.rect(left + pw + 16, ly + 3, left + pw + 34, ly + 9, col)
        c.text(left + pw + 42, ly, label, dark)
    c.png(path)
