#!/usr/bin/env python3
"""Waits until a log file holds a line matching a regular expression (an event, not a fixed delay).

Usage: wait_for_line.py FILE REGEX [--pid PID] [--count N] [--timeout-s T]
Exits 0 as soon as N lines of FILE (default 1) match; 1 with one line on stderr when T seconds
(default 60) pass or when process PID (the one writing FILE) has exited without writing them.
"""
import argparse
import os
import re
import sys
import time


def alive(pid):
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    # A zombie (exited, not yet reaped by the test's shell) has finished writing too.
    try:
        with open(f"/proc/{pid}/stat") as f:
            return f.read().rsplit(")", 1)[1].split()[0] != "Z"
    except OSError:
        return False


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("file")
    ap.add_argument("regex")
    ap.add_argument("--pid", type=int)
    ap.add_argument("--count", type=int, default=1)
    ap.add_argument("--timeout-s", type=float, default=60.0)
    a = ap.parse_args()
    pattern = re.compile(a.regex)
    what = f"{a.count} line(s) matching '{a.regex}' in {a.file}"
    deadline = time.monotonic() + a.timeout_s
    while True:
        writer_done = a.pid is not None and not alive(a.pid)
        try:
            with open(a.file, errors="replace") as f:
                if sum(1 for line in f if pattern.search(line)) >= a.count:
                    return 0
        except FileNotFoundError:
            pass
        if writer_done:
            print(f"wait_for_line: process {a.pid} exited before {what}", file=sys.stderr)
            return 1
        if time.monotonic() > deadline:
            print(f"wait_for_line: no {what} after {a.timeout_s:g} s", file=sys.stderr)
            return 1
        time.sleep(0.02)


if __name__ == "__main__":
    sys.exit(main())
