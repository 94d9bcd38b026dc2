#!/usr/bin/python3
"""Regenerates results/reference/metrics.json: the reference metrics of every
scenario and Table 1, from a run of the code at this revision.

Usage: scripts/make_reference.py [--binary build/app/stewart-run]
Run it after an intentional change of the numbers; `git diff results/reference`
then shows what moved, and the regression test (tests/regression) holds the
code to the new reference.
"""
import argparse
import datetime
import json
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import paper_results  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--binary", default=os.path.join(paper_results.ROOT, "build", "app", "stewart-run"))
    a = ap.parse_args()
    with tempfile.TemporaryDirectory() as out:
        paper_results.run_scenarios(a.binary, out)
        metrics = paper_results.read_metrics(out)
        table1 = paper_results.read_table1(out)
    version = subprocess.run([a.binary, "--version"], capture_output=True, text=True).stdout.strip()
    reference = {
        "generated_by": "scripts/make_reference.py",
        "binary_version": version,
        "date": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ"),
        "metrics": metrics,
        "table1_rank_added": dict(zip(paper_results.TABLE1_CASES, table1)),
    }
    path = os.path.join(paper_results.ROOT, "results", "reference", "metrics.json")
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        json.dump(reference, f, indent=2, ensure_ascii=False)
        f.write("\n")
    print("wrote", path, "from", version)


if __name__ == "__main__":
    main()
