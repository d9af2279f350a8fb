#!/usr/bin/python3
"""Compare a marker's speed in two takes and picture both paths.

    compare_speeds.py TAKE_A TAKE_B MARKER [-o compare.png]

Both takes are fitted as `mocap fit` fits them; the marker's speed |V(t)| (mm/s) is
sampled every 1/100 s over each fitted piece and summed up (median, 95th percentile,
top speed and when). The picture puts the two takes' path views side by side (the module's
renderer: the fitted path, the samples, ticks at equal time steps, so their spacing shows
the speed), ghosts fading back from each take's fastest moment.
"""
import argparse
import struct
import sys
import zlib

import numpy as np

import mocap


def speeds(take, marker):
    fitted = mocap.fit(take, [marker])[marker]
    t = np.concatenate([np.arange(p.start_s, p.end_s, 0.01) for p in fitted.pieces])
    return t, np.linalg.norm(fitted.velocity(t), axis=-1)


def write_png(path, rgb):
    """An 8-bit RGB array as a PNG file (zlib only: no imaging library needed)."""
    h, w, _ = rgb.shape
    raw = b"".join(b"\x00" + rgb[y].tobytes() for y in range(h))

    def chunk(kind, data):
        return (struct.pack(">I", len(data)) + kind + data +
                struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF))

    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0)) +
                chunk(b"IDAT", zlib.compress(raw, 6)) + chunk(b"IEND", b""))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[1])
    ap.add_argument("take_a")
    ap.add_argument("take_b")
    ap.add_argument("marker")
    ap.add_argument("-o", "--out", default="compare.png")
    args = ap.parse_args(argv)

    images = []
    for path in (args.take_a, args.take_b):
        take = mocap.read(path)
        t, v = speeds(take, args.marker)
        fastest = float(t[np.argmax(v)])
        print("%s %s: median %.0f mm/s, 95%% %.0f mm/s, top %.0f mm/s at %.2f s"
              % (path, args.marker, np.median(v), np.percentile(v, 95), v.max(), fastest))
        images.append(mocap.render_path(take, [args.marker], view="perspective", width_px=640,
                                        height_px=480, time_s=fastest, title=path))
    write_png(args.out, np.concatenate(images, axis=1))
    print("pictures side by side: %s" % args.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
