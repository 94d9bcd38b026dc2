#!/usr/bin/python3
"""Reads a Stewart trace file with h5py and prints what a script would see.

Usage: read_trace.py FILE

Prints one JSON object (keys sorted) to stdout:
  "datasets":   {path: {"shape", "dtype", "units", "chunks", "compression",
                        "compression_opts"}} for every dataset,
  "attributes": {path: {name: {"type": Python type name, "value": value}}}
                for every object with attributes ("/" included),
  "summary":    {"names": [...], "rows": [[...], ...]} when /summary exists
                (strings decoded as UTF-8, read as a NumPy structured array).
Exit status: 0 on success, 3 when h5py (or NumPy) cannot be imported, 1 on
any other error (message on stderr).
"""
import json
import math
import sys

try:
    import h5py
    import numpy as np
except ImportError as error:  # the caller skips its check
    print(f"read_trace.py: {error}", file=sys.stderr)
    sys.exit(3)


def plain(value):
    """A JSON-friendly version of an attribute or cell value."""
    if isinstance(value, bytes):
        return value.decode("utf-8")
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, float) and not math.isfinite(value):
        return repr(value)
    return value


def main(path):
    out = {"datasets": {}, "attributes": {}}

    def attributes(name, obj):
        if len(obj.attrs):
            out["attributes"][name] = {
                key: {"type": type(plain(val)).__name__, "value": plain(val)}
                for key, val in obj.attrs.items()
            }

    def visit(name, obj):
        name = "/" + name
        attributes(name, obj)
        if isinstance(obj, h5py.Dataset):
            units = obj.attrs.get("units")
            out["datasets"][name] = {
                "shape": list(obj.shape),
                "dtype": str(obj.dtype) if obj.dtype.names is None else "compound",
                "units": plain(units) if units is not None else None,
                "chunks": list(obj.chunks) if obj.chunks else None,
                "compression": obj.compression,
                "compression_opts": obj.compression_opts,
            }

    with h5py.File(path, "r") as f:
        attributes("/", f)
        f.visititems(visit)
        if "summary" in f:
            table = f["summary"][()]  # a NumPy structured array
            out["summary"] = {
                "names": list(table.dtype.names),
                "rows": [[plain(cell) for cell in row] for row in table.tolist()],
            }
    json.dump(out, sys.stdout, sort_keys=True, separators=(", ", ": "))
    print()


if __name__ == "__main__":
    if len(sys.argv) != 2:
        print(__doc__, file=sys.stderr)
        sys.exit(1)
    try:
        main(sys.argv[1])
    except Exception as error:  # noqa: BLE001 - reported to the caller
        print(f"read_trace.py: {sys.argv[1]}: {error}", file=sys.stderr)
        sys.exit(1)
