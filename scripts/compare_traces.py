#!/usr/bin/python3
"""Compare the datasets of two stewart-run trace files, bit for bit.

    scripts/compare_traces.py A.h5 B.h5 [--ignore NAME]...

Every dataset of A must exist in B with the same shape, type and bytes, and
the other way round; so must every attribute of every group and dataset,
except `version` (the build that wrote the file). Datasets and attributes
whose name matches an --ignore entry (the last path component, e.g.
wall_time) are skipped. Exit 0 when identical, 1 otherwise, with one line per
difference.
"""
import argparse
import sys

import h5py
import numpy as np


def datasets(f):
    found = {}

    def visit(name, obj):
        if isinstance(obj, h5py.Dataset):
            found[name] = obj

    f.visititems(visit)
    return found


def attributes(f, ignore):
    """{(object path, attribute name): value as bytes} of every attribute."""
    found = {}

    def add(name, obj):
        for key in obj.attrs:
            if key in ignore:
                continue
            value = obj.attrs[key]
            found[(name, key)] = (value.encode() if isinstance(value, str)
                                  else np.asarray(value).tobytes())

    add("/", f)
    f.visititems(add)
    return found


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("a")
    ap.add_argument("b")
    ap.add_argument("--ignore", action="append", default=[],
                    help="dataset name (last path component) to skip")
    args = ap.parse_args()
    diffs = 0
    with h5py.File(args.a, "r") as fa, h5py.File(args.b, "r") as fb:
        da, db = datasets(fa), datasets(fb)
        for name in sorted(set(da) | set(db)):
            if name.rsplit("/", 1)[-1] in args.ignore:
                continue
            if name not in db or name not in da:
                print(f"{name}: only in {args.a if name in da else args.b}")
                diffs += 1
                continue
            x, y = da[name], db[name]
            if x.shape != y.shape or x.dtype != y.dtype:
                print(f"{name}: shape/type {x.shape} {x.dtype} vs {y.shape} {y.dtype}")
                diffs += 1
                continue
            ax, ay = x[()], y[()]
            # bytes, not ==: NaN metrics (e.g. false_alarms of a run without
            # an mh-ekf) must compare equal to themselves
            if np.asarray(ax).tobytes() != np.asarray(ay).tobytes():
                print(f"{name}: values differ")
                diffs += 1
        skip = set(args.ignore) | {"version"}
        aa, ab = attributes(fa, skip), attributes(fb, skip)
        for where, key in sorted(set(aa) | set(ab)):
            if (where, key) not in aa or (where, key) not in ab:
                print(f"{where} @{key}: only in {args.a if (where, key) in aa else args.b}")
                diffs += 1
            elif aa[(where, key)] != ab[(where, key)]:
                print(f"{where} @{key}: values differ")
                diffs += 1
        print(f"{len(set(da) | set(db))} datasets and {len(set(aa) | set(ab))} attributes "
              f"compared, {diffs} differ")
    return 1 if diffs else 0


if __name__ == "__main__":
    sys.exit(main())
