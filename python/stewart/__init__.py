"""stewart from Python: run experiment specs, bring your own controller,
replay recorded measurements (doc/python.md).

    import stewart
    exp = stewart.load("experiments/step.yaml", set={"duration": 2.0})
    res = stewart.run(exp, exp.names[0])      # res.t, res.q, res.x_hat, res.metrics, ...
"""
import re

import yaml

from ._stewart import ClosedLoop, Experiment, SpecError, estimate, run, run_all
from ._stewart import _load, _parse

__all__ = ["ClosedLoop", "Experiment", "Result", "SpecError", "estimate", "load", "load_dict",
           "run", "run_all"]


class Result:
    """One run, as its group of a trace file: each dataset (t, q, qdot, x_hat,
    P_diag, y, u, u_ff, f, r, nis, q_ref, nees, and mode_probability, bias_hat
    where the trace has them) is an attribute holding a NumPy array;
    ``metrics`` is the trace's metrics group as a dict; ``status`` is "ok" or
    "failed", ``message`` why ("" when ok), ``status_quantity`` and
    ``status_time`` as in the trace."""

    def __init__(self, datasets, metrics, status, message, status_quantity, status_time):
        self.datasets = datasets
        self.metrics = metrics
        self.status = status
        self.message = message
        self.status_quantity = status_quantity
        self.status_time = status_time

    def __getattr__(self, name):
        datasets = self.__dict__.get("datasets", {})
        if name in datasets:
            return datasets[name]
        raise AttributeError(f"Result has no dataset {name!r} (it has {', '.join(datasets)})")

    def __dir__(self):
        return sorted(set(super().__dir__()) | set(self.datasets))

    def __repr__(self):
        n = len(self.datasets["t"]) if "t" in self.datasets else 0
        return f"<stewart.Result {self.status}, {n} samples>"


def _yaml_value(value):
    # One line of YAML flow style, strings plain where YAML allows (as typed
    # after --set KEY=).
    text = yaml.safe_dump(value, default_flow_style=True, width=float("inf"))
    return text.removesuffix("\n...\n").strip()


def _overrides(values):
    return [f"{key}={_yaml_value(value)}" for key, value in (values or {}).items()]


def load(path, set=None):
    """Reads an experiment spec (YAML), with ``set`` overrides {dotted key:
    value} like --set. Raises SpecError (a ValueError) with the CLI's message."""
    return _load(str(path), _overrides(set))


def load_dict(spec, set=None, source="<dict>"):
    """The same from a dict with the keys of a YAML spec."""
    return _parse(yaml.safe_dump(spec, sort_keys=False), source, _overrides(set))


class _SpecLoader(yaml.SafeLoader):
    """YAML as the spec reader (yaml-cpp) reads it: only true/false are
    booleans, so that `force: {on: 2.0, off: 4.0}` keeps its keys (YAML 1.1,
    PyYAML's default, reads on/off/yes/no as booleans)."""


_SpecLoader.yaml_implicit_resolvers = {
    first: [(tag, regexp) for tag, regexp in resolvers if tag != "tag:yaml.org,2002:bool"]
    for first, resolvers in yaml.SafeLoader.yaml_implicit_resolvers.items()}
_SpecLoader.add_implicit_resolver("tag:yaml.org,2002:bool",
                                  re.compile(r"^(?:true|True|TRUE|false|False|FALSE)$"),
                                  list("tTfF"))


def _spec(self, name):
    """The resolved spec of one run or sweep point, as a dict."""
    return yaml.load(self.resolved_yaml(name), Loader=_SpecLoader)


Experiment.spec = _spec
