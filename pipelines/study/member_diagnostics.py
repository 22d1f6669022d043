#!/usr/bin/env python3
"""The /diagnostics of a whole member run (docs/formats.md), as one CSV, from its recording or,
for a member stopped and resumed (pipelines/member.sh), from the pieces it left: the first run's
recording (recording.h5 when it completed, recording.partial.h5 when it was stopped,
recording.h5.partial when it was killed) and each continuation recording.from-checkpoint-N(...),
whose row k is frame message continues_run_from_frame + k of the stream.

Each frame comes from the earliest run's piece that holds it: a restart repeats the stopped run
bit for bit, and a continuation's first frame, which repeats the frame at its checkpoint, has NaN where
no step of its own run preceded it. The pieces must cover every frame from 0 to the end of the
latest run's piece, which must be complete; else nothing is written and the exit status is 3.

  member_diagnostics.py DIR --out DIR/diagnostics.csv
"""
import argparse
import csv
import glob
import os
import re
import sys

HERE = os.path.dirname(os.path.realpath(__file__))
sys.path.insert(0, os.path.join(HERE, os.pardir, os.pardir, "python"))
from fluidbed_mr import FormatError, open_recording  # noqa: E402


def fail(message):
    print(f"member_diagnostics.py: {message}", file=sys.stderr)
    sys.exit(3)


def pieces(directory):
    """(start frame, run, path, complete, columns) of every readable piece, in the order of the
    runs that wrote them: run -1 is the first run, run N the continuation from checkpoint N
    (checkpoint numbers only grow from run to run; of several runs from one checkpoint, only the
    last can have finished). Several runs may start at the same frame: a run resumed before it
    recorded a new frame continues from the frame its predecessor did."""
    found = []
    first = [p for p in ("recording.h5", "recording.partial.h5", "recording.h5.partial")
             if os.path.exists(os.path.join(directory, p))]
    if not first:
        fail(f"{directory}: no recording (recording.h5, recording.partial.h5 or recording.h5.partial)")
    found.append((0, -1, os.path.join(directory, first[0])))
    for path in glob.glob(os.path.join(directory, "recording.from-checkpoint-*")):
        m = re.search(r"recording\.from-checkpoint-(\d+)(\.h5|\.partial\.h5|\.h5\.partial)$", path)
        if m:
            found.append((None, int(m.group(1)), path))
    out = []
    for start, run, path in found:
        try:
            rec = open_recording(path, accept_partial=True)
        except FormatError as e:  # a killed writer's file can be unreadable; coverage then fails below
            print(f"member_diagnostics.py: {path}: unreadable, skipped ({e})", file=sys.stderr)
            continue
        with rec:
            if start is not None and rec.first_frame != start:
                fail(f"{path}: the first run's recording continues another (continues_run_from_frame)")
            if start is None and "continues_run_from_frame" not in rec.attrs:
                fail(f"{path}: a continuation without continues_run_from_frame")
            complete = int(rec.attrs.get("complete", 0)) == 1
            # Whole frames only (a killed writer's last frame may be cut short).
            columns = {k: v[: len(rec)] for k, v in rec.diagnostics.items()}
            out.append((rec.first_frame, run, path, complete, columns))
    # Runs from the same checkpoint: a stopped or failed attempt before the one that finished.
    return sorted(out, key=lambda p: (p[1], p[3], p[0]))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("directory")
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    parts = pieces(a.directory)
    last_start, _, last_path, last_complete, last_columns = parts[-1]  # the latest run's
    if not last_complete:
        fail(f"{last_path}: the last piece is not complete (the member has not finished)")
    # (A run stopped before its first frame leaves a piece without rows, and without columns.)
    recorded = [set(p[4]) for p in parts if len(p[4].get("time", ())) > 0]
    names = sorted(set.intersection(*recorded)) if recorded else []
    if "time" not in names:
        fail(f"{a.directory}: the recordings hold no /diagnostics/time")
    total = last_start + len(last_columns.get("time", ()))
    rows = [None] * total
    for start, _, _, _, columns in parts:  # the earliest run first: it wins
        for k in range(len(columns.get("time", ()))):
            f = start + k
            if f < total and rows[f] is None:
                rows[f] = [columns[n][k] for n in names]
    missing = [f for f, r in enumerate(rows) if r is None]
    if missing:
        fail(f"{a.directory}: frames {missing[0]}..{missing[-1]} ({len(missing)} of {total}) are in no piece")
    tmp = a.out + ".partial"
    with open(tmp, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["frame"] + names)
        for i, r in enumerate(rows):
            w.writerow([i] + [repr(float(v)) for v in r])
    os.replace(tmp, a.out)
    print(f"member_diagnostics.py: {a.out}: {total} frames from {len(parts)} piece(s)")


if __name__ == "__main__":
    main()
