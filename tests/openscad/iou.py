#!/usr/bin/env python3
# iou.py REF.png OURS.png - the intersection over union of the pixels that
# are not background: OpenSCAD's preview (background 255 255 229) against
# vecino's picture (background 0.1 0.1 0.12 linear: 89 89 98 in sRGB),
# each within 12 of its background counted as background.  Reads the
# pictures through ImageMagick's convert (binary PPM).
import subprocess
import sys


def mask(path, bg, tol=12):
    data = subprocess.run(['convert', path, '-depth', '8', 'ppm:-'],
                          capture_output=True, check=True).stdout
    magic, w, h, _, px = data.split(maxsplit=4)
    w, h = int(w), int(h)
    return w * h, [abs(px[3 * i] - bg[0]) + abs(px[3 * i + 1] - bg[1])
                   + abs(px[3 * i + 2] - bg[2]) > tol for i in range(w * h)]


def main():
    n, a = mask(sys.argv[1], (255, 255, 229))
    m, b = mask(sys.argv[2], (89, 89, 98))
    if n != m:
        sys.exit('iou.py: the pictures differ in size')
    inter = sum(1 for x, y in zip(a, b) if x and y)
    union = sum(1 for x, y in zip(a, b) if x or y)
    print('%.4f' % (inter / union if union else 1.0))


main()
