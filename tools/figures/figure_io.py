"""Shared by the figure scripts: a figure as PNG with the CSV of its plotted series beside it."""
import csv
import os


def save(png, fig, columns):
    """Writes fig to png (120 dpi) and png's name with .csv: one column per (name, values) pair."""
    fig.tight_layout()
    fig.savefig(png, dpi=120)
    with open(os.path.splitext(png)[0] + ".csv", "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow([name for name, _ in columns])
        w.writerows(zip(*[v for _, v in columns]))
