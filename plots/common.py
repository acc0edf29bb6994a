"""Shared helpers of the plots/ scripts: read CSV with the header row, save PNG."""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_csv(path):
    """Returns a dict column name -> list of floats (non-numbers become nan)."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    cols = {h: [] for h in header}
    for r in body:
        for h, v in zip(header, r):
            try:
                cols[h].append(float(v))
            except ValueError:
                cols[h].append(float("nan"))
    return cols


def save(fig, path):
    """Saves a figure as PNG at a resolution fit for screens and slides."""
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def usage(n, text):
    if len(sys.argv) < n + 1:
        sys.exit("usage: " + sys.argv[0] + " " + text)
