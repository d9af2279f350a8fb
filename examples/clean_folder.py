#!/usr/bin/python3
"""Clean a folder of takes and list the ones that need a look.

    clean_folder.py SHOOT [-o OUTDIR] [-j N]

Every take under SHOOT is cleaned as `mocap batch SHOOT -o OUTDIR` cleans it (resumable:
takes already cleaned are skipped). Then the takes to look at are listed, the worst first:
those that failed, then those with warnings (long gaps left, mostly missing markers, fills
at sharp turns, ...), with the first warnings of each from its cleanup report.
"""
import argparse
import json
import os
import sys

import mocap


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[1])
    ap.add_argument("shoot")
    ap.add_argument("-o", "--out", default="cleaned")
    ap.add_argument("-j", "--jobs", type=int, default=None)
    args = ap.parse_args(argv)

    rows = mocap.batch(args.shoot, args.out, jobs=args.jobs)
    look = []
    for row in rows:
        if row["status"] == "failed":
            look.append((2, 0, row["file"], [row["error"]]))
            continue
        with open(row["output"] + ".report.json") as f:
            warnings = json.load(f)["warnings"]
        if warnings:
            lines = ["%s%s" % (w["marker"] + ": " if w["marker"] else "", w["message"])
                     for w in warnings]
            look.append((1, len(warnings), row["file"], lines))
    cleaned = sum(r["status"] in ("cleaned", "skipped") for r in rows)
    print("%d of %d takes clean; %d to look at" % (cleaned, len(rows), len(look)))
    for _, count, name, lines in sorted(look, key=lambda x: (-x[0], -x[1], x[2])):
        print("%s (%s)" % (name, "failed" if not count else "%d warnings" % count))
        for line in lines[:3]:
            print("    " + line)
    return 0


if __name__ == "__main__":
    sys.exit(main())
