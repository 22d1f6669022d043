#!/usr/bin/python3
"""A PNG is written and not trivial: at least MIN_WIDTH x MIN_HEIGHT pixels, MIN_BYTES bytes, and
varied content (not one flat colour).

Usage: check_png.py FILE.png MIN_WIDTH MIN_HEIGHT MIN_BYTES      exit status 0 on pass
"""

import os
import sys

import numpy as np
from PIL import Image


def main():
    path, min_w, min_h, min_bytes = sys.argv[1], *map(int, sys.argv[2:5])
    if not os.path.isfile(path):
        sys.exit(f"FAIL: {path} not written")
    size = os.path.getsize(path)
    with Image.open(path) as image:
        width, height = image.size
        pixels = np.asarray(image.convert("RGB"), dtype=float) / 255
    spread = float(pixels.std())
    print(f"{os.path.basename(path)}: {width} x {height} px, {size} bytes, colour spread {spread:.3f}")
    if width < min_w or height < min_h or size < min_bytes or spread < 0.05:
        sys.exit(f"FAIL: {path} is trivial (needs >= {min_w} x {min_h} px, {min_bytes} bytes, spread 0.05)")


if __name__ == "__main__":
    main()
