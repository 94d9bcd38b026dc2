#!/usr/bin/python3
"""Prints the comparison of a reproduction with the paper's reported figures:
quantity | paper | this run | band | within band?

Usage: scripts/compare_paper.py RESULTS_DIR
Reads RESULTS_DIR/<scenario>.h5 for each scenario of
experiments/paper-scenarios.txt and RESULTS_DIR/observability.h5 (written by
scripts/reproduce). The bands and their reasons are in paper_results.py.
Writes the same table into doc/results.md and a shorter one (Table 1 in one
row) into README.md, between their `paper` markers (scripts/doc_tables.py).
Ends with one verdict line, "N of M within the paper's bands"; exits 1 when
a row is outside its band.
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import doc_tables  # noqa: E402
import paper_results  # noqa: E402


def markdown(header, rows):
    """A Markdown table, its columns padded to their widest cell."""
    widths = [max(len(r[i]) for r in rows + [header]) for i in range(len(header))]
    def line(r):
        return "| " + " | ".join(s.ljust(w) for s, w in zip(r, widths)) + " |\n"
    return (line(header) + "|" + "|".join("-" * (w + 2) for w in widths) + "|\n" +
            "".join(line(r) for r in rows))


def short_table(rows, table1):
    """The reported figures, then Table 1 in one row: quantity | paper | this run | band."""
    figures = [r[:4] for r in rows[:len(paper_results.PAPER_FIGURES)]]
    ranks = lambda t: ", ".join("%d/%d/%d" % tuple(c) for c in t)
    figures.append(("Table 1: rank added by H/HA/HA², six cases", ranks(paper_results.TABLE1_PAPER),
                    "identical" if table1 == paper_results.TABLE1_PAPER else ranks(table1),
                    "exact"))
    return markdown(("quantity", "paper", "this run", "band"), figures)


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    out = sys.argv[1]
    table1 = paper_results.read_table1(out)
    rows = [(q, p, v, b, "yes" if ok else "NO") for q, p, v, b, ok in
            paper_results.paper_rows(paper_results.read_metrics(out), table1)]
    table = markdown(("quantity", "paper", "this run", "band", "within band?"), rows)
    print(table, end="")
    doc_tables.write("doc/results.md", "paper", table)
    doc_tables.write("README.md", "paper", short_table(rows, table1))
    within = sum(r[4] == "yes" for r in rows)
    print("\n%d of %d within the paper's bands" % (within, len(rows)))
    if within != len(rows):
        sys.exit(1)


if __name__ == "__main__":
    main()
