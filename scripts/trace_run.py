"""One run (or sweep point) of a stewart-run trace, for scripts/plot_run and
scripts/animate: its datasets, the resolved spec of its group, the joint
geometry, the rotation of doc/model.md eq (1), and the two ways these scripts
end: a user error (one line on stderr, exit 2) or a figure written through a
temporary file renamed into place (no half-written output).

Runs under Debian's /usr/bin/python3 (h5py, numpy, PyYAML).
"""
import os
import sys
import tempfile

import h5py
import numpy as np
import yaml


class UserError(Exception):
    """Bad input: the message is printed as one line and the exit code is 2."""


def fail(program, message):
    """Prints `program: message` on stderr and exits 2."""
    print("%s: %s" % (program, message), file=sys.stderr)
    sys.exit(2)


def rotation(theta):
    """R_WP = Rz(θz) Ry(θy) Rx(θx) (doc/model.md eq 1) for angles (3,) in rad."""
    cx, cy, cz = np.cos(theta)
    sx, sy, sz = np.sin(theta)
    rx = np.array([[1, 0, 0], [0, cx, -sx], [0, sx, cx]])
    ry = np.array([[cy, 0, sy], [0, 1, 0], [-sy, 0, cy]])
    rz = np.array([[cz, -sz, 0], [sz, cz, 0], [0, 0, 1]])
    return rz @ ry @ rx


def joints_on_circle(radius, angles_deg):
    """The six joints radius·(cos a, sin a, 0), (6, 3) in m."""
    a = np.radians(np.asarray(angles_deg, dtype=float))
    return radius * np.stack([np.cos(a), np.sin(a), np.zeros_like(a)], axis=1)


class Run:
    """The datasets of one run's group (N+1 rows each), its spec and status."""

    def __init__(self, path, run):
        if not os.path.exists(path):
            raise UserError("%s: no such file" % path)
        try:
            f = h5py.File(path, "r")
        except OSError as e:
            raise UserError("%s: not a readable HDF5 trace (%s)" % (path, e))
        with f:
            runs = list_runs(f)
            if run is None:
                if len(runs) != 1:
                    raise UserError("%s holds %d runs; choose one with --run (%s)"
                                    % (path, len(runs), ", ".join(runs)))
                run = runs[0]
            if run not in runs:
                raise UserError("%s: no run '%s' (runs: %s)" % (path, run, ", ".join(runs)))
            g = f[run]
            self.path, self.name = path, run
            self.data = {k: g[k][()] for k in g if isinstance(g[k], h5py.Dataset)}
            self.units = {k: _text(g[k].attrs.get("units", "")) for k in self.data}
            self.metrics = {k: g["metrics"][k][()] for k in g["metrics"]} if "metrics" in g else {}
            self.status = _text(g.attrs.get("status", "ok"))
            self.message = _text(g.attrs.get("message", ""))
            self.status_time = float(g.attrs.get("status_time", 0.0))
            self.spec = yaml.safe_load(_text(g.attrs["spec"]))
        self.t = self.data["t"]
        if len(self.t) == 0:
            raise UserError("%s: run '%s' has no samples" % (path, run))

    def __getitem__(self, name):
        return self.data[name]

    def has(self, name):
        return name in self.data

    @property
    def failed(self):
        return self.status != "ok"

    def geometry(self):
        """Base joints p_WB (6, 3) in W and platform joints p_PP (6, 3) in P, m."""
        p = self.spec["platform"]
        return (joints_on_circle(p["base_radius"], p["base_angles_deg"]),
                joints_on_circle(p["platform_radius"], p["platform_angles_deg"]))

    def actuator(self, key):
        """actuator.KEY of the spec as a float (.inf and null: infinity)."""
        value = self.spec.get("actuator", {}).get(key)
        return float("inf") if value is None else float(value)


def _text(value):
    return value.decode() if isinstance(value, bytes) else str(value)


def list_runs(f):
    """Every group with a `t` dataset, in the file's creation order."""
    runs = []

    def visit(group, prefix):
        for name in group:
            child = group[name]
            if isinstance(child, h5py.Group):
                if "t" in child and isinstance(child["t"], h5py.Dataset):
                    runs.append(prefix + name)
                visit(child, prefix + name + "/")
    visit(f["/"], "")
    return runs


def save_atomically(output, write):
    """Calls write(temporary_path) and renames the result to `output`; on any
    failure the temporary file is removed and `output` left untouched."""
    folder = os.path.dirname(os.path.abspath(output))
    if not os.path.isdir(folder):
        raise UserError("%s: its folder does not exist" % output)
    suffix = os.path.splitext(output)[1]
    fd, temporary = tempfile.mkstemp(prefix="." + os.path.basename(output) + ".", suffix=suffix,
                                     dir=folder)
    os.close(fd)
    umask = os.umask(0)
    os.umask(umask)
    try:
        write(temporary)
        os.chmod(temporary, 0o666 & ~umask)  # as open() would have made it
        os.replace(temporary, output)
    except BaseException:
        if os.path.exists(temporary):
            os.remove(temporary)
        raise
