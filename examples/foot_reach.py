#!/usr/bin/python3
"""Make a foot marker reach a point on the floor at a time.

    foot_reach.py TAKE MARKER TIME_S X Y Z -o OUT [--half-width S]

The marker (a heel or toe marker, say) is fitted as `mocap edit` fits it, and a `reach`
edit puts it at (X, Y, Z) mm at TIME_S, blending in over TIME_S +- half-width (0.5 s), the
duration kept. The edited take is written to OUT, and the marker's distance to the target
at TIME_S is printed, before and after (after the edit it is within 1e-6 mm of the fitted
motion's; the written frames sample that motion).
"""
import argparse
import sys

import numpy as np

import mocap


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[1])
    ap.add_argument("take")
    ap.add_argument("marker")
    ap.add_argument("time_s", type=float)
    ap.add_argument("target", type=float, nargs=3, metavar="XYZ")
    ap.add_argument("-o", "--out", required=True)
    ap.add_argument("--half-width", type=float, default=0.5)
    args = ap.parse_args(argv)

    take = mocap.read(args.take)
    target = np.array(args.target)
    before = mocap.fit(take, [args.marker])[args.marker].position(args.time_s)
    edit = {"op": "reach", "markers": [args.marker], "time_s": args.time_s,
            "target_mm": target.tolist(), "keep": "duration",
            "range_s": [args.time_s - args.half_width, args.time_s + args.half_width]}
    edited, report = mocap.edit(take, [edit])
    edited.write(args.out)
    after = mocap.fit(edited, [args.marker], tolerance_mm=0.01)[args.marker].position(args.time_s)
    print("%s at %.3f s: %.2f mm from the target before, %.3f mm after (%s)"
          % (args.marker, args.time_s, np.linalg.norm(before - target),
             np.linalg.norm(after - target), args.out))
    return 0


if __name__ == "__main__":
    sys.exit(main())
