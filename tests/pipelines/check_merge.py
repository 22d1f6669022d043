#!/usr/bin/python3
"""Assertions on merged members (mrsim --merge, average --merge); prints what it compared.

  check_merge.py kspace_close A B RTOL   /mr k-space of B within RTOL * max|A| of A's, visits equal
  check_merge.py maps_close A B TOL      every map of A in B: same defined pixels, |v_A - v_B| <= TOL m/s,
                                         weight within 1e-12 of A's largest, weighted_sum within
                                         1e-12 m/s times it
  check_merge.py mean_differs A B C MIN  some map of A differs from the mean of B's and C's by > MIN m/s
                                         (so that maps_close could tell a merge from an average of maps)
  check_merge.py study FILE MEMBERS HELD ALL   /study: members, members_held ("0,2"), all_members_held
  check_merge.py unvisited FILE          prints the k-space lines with no visit (from /mr/line_visits)
"""
import sys

import h5py
import numpy as np


def die(msg):
    print("FAIL: " + msg, file=sys.stderr)
    sys.exit(1)


def complete(f, path):
    if f.attrs.get("complete") != 1:
        die(f"{path}: not complete")


def kspace_close(a_path, b_path, rtol):
    with h5py.File(a_path, "r") as a, h5py.File(b_path, "r") as b:
        complete(a, a_path), complete(b, b_path)
        for d in ("kspace_re", "kspace_im"):
            x, y = a["mr"][d][()], b["mr"][d][()]
            rel = np.abs(x - y).max() / np.abs(x).max()
            print(f"/mr/{d}: max |A - B| / max |A| = {rel:.3g}, tolerance {rtol:g}")
            if not rel <= rtol:
                die(f"/mr/{d} of {b_path} differs from {a_path} by {rel:.3g} relative")
        if not np.array_equal(a["mr"]["line_visits"][()], b["mr"]["line_visits"][()]):
            die(f"/mr/line_visits differ between {a_path} and {b_path}")


def maps_close(a_path, b_path, tol):
    with h5py.File(a_path, "r") as a, h5py.File(b_path, "r") as b:
        complete(a, a_path), complete(b, b_path)
        for m in a["maps"]:
            va, vb = a["maps"][m]["velocity_z"][()], b["maps"][m]["velocity_z"][()]
            if not np.array_equal(np.isnan(va), np.isnan(vb)):
                die(f"{m}: defined pixels differ between {a_path} and {b_path}")
            defined = np.isfinite(va)
            worst = np.abs(va[defined] - vb[defined]).max()
            print(f"{m}: {defined.sum()} defined pixels, max |v_A - v_B| = {worst:.3g} m/s, tolerance {tol:g}")
            if defined.sum() < 50 or not worst <= tol:
                die(f"{m}: {defined.sum()} defined pixels, max |v_A - v_B| = {worst:.3g} m/s")
            wa, wb = a["maps"][m]["weight"][()], b["maps"][m]["weight"][()]
            scale = np.abs(wa).max()
            if not np.abs(wa - wb).max() <= 1e-12 * scale:
                die(f"{m}/weight differs between {a_path} and {b_path}")
            if "weighted_sum" in a["maps"][m]:
                # sum of weight * v: within 1e-12 m/s times the largest weight (the sums of a
                # pulsed field cancel to round-off, so relative to their own size says nothing)
                d = np.abs(a["maps"][m]["weighted_sum"][()] - b["maps"][m]["weighted_sum"][()]).max()
                if not d <= 1e-12 * scale:
                    die(f"{m}/weighted_sum differs between {a_path} and {b_path} by {d:.3g}")


def mean_differs(a_path, b_path, c_path, least):
    with h5py.File(a_path, "r") as a, h5py.File(b_path, "r") as b, h5py.File(c_path, "r") as c:
        worst = 0.0
        for m in a["maps"]:
            mean = 0.5 * (b["maps"][m]["velocity_z"][()] + c["maps"][m]["velocity_z"][()])
            d = np.abs(a["maps"][m]["velocity_z"][()] - mean)
            worst = max(worst, np.nanmax(d))
        print(f"largest |v_single - mean of the members' maps| = {worst:.3g} m/s (must exceed {least:g})")
        if not worst > least:
            die("the members' maps average to the single run: the test cannot tell a merge from an average of maps")


def study(path, members, held, all_held):
    with h5py.File(path, "r") as f:
        g = f["study"]
        got = (int(g.attrs["members"]), ",".join(str(k) for k in g["members_held"][()]), int(g.attrs["all_members_held"]))
        want = (int(members), held, int(all_held))
        print(f"{path}: /study members, members_held, all_members_held = {got}, expected {want}")
        if got != want:
            die(f"{path}: /study is {got}, expected {want}")
        if "merged_from" not in g.attrs and int(g.attrs["member"]) != int(held):
            die(f"{path}: /study member = {g.attrs['member']}, expected {held}")


def main(argv):
    cmd, args = argv[1], argv[2:]
    if cmd == "kspace_close":
        kspace_close(args[0], args[1], float(args[2]))
    elif cmd == "maps_close":
        maps_close(args[0], args[1], float(args[2]))
    elif cmd == "mean_differs":
        mean_differs(args[0], args[1], args[2], float(args[3]))
    elif cmd == "study":
        study(*args)
    elif cmd == "unvisited":
        with h5py.File(args[0], "r") as f:
            print(int((f["mr"]["line_visits"][()] == 0).sum()))
    else:
        die("unknown command " + cmd)


if __name__ == "__main__":
    main(sys.argv)
