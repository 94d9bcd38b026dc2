#!/usr/bin/python3
"""Prints the comparison of a reproduction with the paper's reported figures:
quantity | paper | this run | band | within band?

Usage: scripts/compare_paper.py RESULTS_DIR
Reads RESULTS_DIR/<scenario>.h5 for each scenario of
experiments/paper-scenarios.txt and RESULTS_DIR/observability.h5 (written by
scripts/reproduce). The bands and their reasons are in paper_results.py.
Ends with one verdict line, "N of M within the paper's bands"; exits 1 when
a row is outside its band.
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import paper_results  # noqa: E402


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    out = sys.argv[1]
    rows = [(q, p, v, b, "yes" if ok else "NO") for q, p, v, b, ok in
            paper_results.paper_rows(paper_results.read_metrics(out), paper_results.read_table1(out))]
    header = ("quantity", "paper", "this run", "band", "within band?")
    widths = [max(len(r[i]) for r in rows + [header]) for i in range(5)]
    def line(r):
        return "| " + " | ".join(s.ljust(w) for s, w in zip(r, widths)) + " |"
    print(line(header))
    print("|" + "|".join("-" * (w + 2) for w in widths) + "|")
    for r in rows:
        print(line(r))
    within = sum(r[4] == "yes" for r in rows)
    print("\n%d of %d within the paper's bands" % (within, len(rows)))
    if within != len(rows):
        sys.exit(1)


if __name__ == "__main__":
    main()
