#!/usr/bin/env python3
"""May an analysis variant take its frames and mr windows from another run's stream?

A variant is a set of scene overrides (table.key=value) for mrsim and average only. Its stream
would be the one `simulate` publishes for the scene without them when simulate asks the scene
nothing whose answer they change: no key they set (its value or presence) and no table they would
add (docs/stream.md, "Analyses that share a stream"). LISTING is what `simulate --list-read-keys`
prints for the run that publishes: "key K", "table T present" and "table T absent" lines.

Usage: shares_stream.py LISTING table.key=value ...
Exit 0 when the overrides may share the stream; 1, with one line per override that may not,
naming the key and what simulate asks of it; 2 for a LISTING or an override that cannot be read.
"""
import sys


def read_listing(path):
    keys, absent_tables = set(), set()
    with open(path) as f:
        for number, line in enumerate(f, 1):
            words = line.split()
            if len(words) == 2 and words[0] == "key":
                keys.add(words[1])
            elif len(words) == 3 and words[0] == "table" and words[2] in ("present", "absent"):
                if words[2] == "absent":
                    absent_tables.add(words[1])
            else:
                raise ValueError(f"{path}:{number}: not a line of simulate --list-read-keys: {line.strip()!r}")
    return keys, absent_tables


def conflicts(keys, absent_tables, overrides):
    """One message per override whose key simulate reads or whose table it finds absent."""
    found = []
    for assignment in overrides:
        key, eq, _ = assignment.partition("=")
        if not eq or "." not in key:
            raise ValueError(f"override {assignment!r}: expected table.key=value")
        if key in keys:
            found.append(f"{key}: simulate reads it")
            continue
        parts = key.split(".")[:-1]
        tables = [".".join(parts[:n]) for n in range(1, len(parts) + 1)]
        added = [t for t in tables if t in absent_tables]
        if added:
            found.append(f"{key}: it adds the table [{added[0]}], whose absence simulate reads")
    return found


def main():
    if len(sys.argv) < 2:
        print("usage: shares_stream.py LISTING table.key=value ...", file=sys.stderr)
        sys.exit(2)
    try:
        keys, absent = read_listing(sys.argv[1])
        found = conflicts(keys, absent, sys.argv[2:])
    except (OSError, ValueError) as e:
        print(f"shares_stream.py: {e}", file=sys.stderr)
        sys.exit(2)
    for line in found:
        print(line)
    sys.exit(1 if found else 0)


if __name__ == "__main__":
    main()
