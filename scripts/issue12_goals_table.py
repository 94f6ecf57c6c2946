#!/usr/bin/python3
"""Print the summary of bench/issue12_goals.sh as a markdown table (for the closing note).

    /usr/bin/python3 scripts/issue12_goals_table.py bench/results/issue12_goals.csv
"""
import csv
import sys


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__.strip())
    with open(sys.argv[1]) as f:
        lines = f.readlines()
    for line in lines:
        if line.startswith("#"):
            print(f"    {line[1:].strip()}")
    rows = list(csv.DictReader(l for l in lines if not l.startswith("#")))
    print()
    cols = ["measurement", "threads", "size", "basis", "value", "goal", "met", "detail"]
    print("| " + " | ".join(cols) + " |")
    print("|---" * len(cols) + "|")
    for r in rows:
        cells = [r[c] for c in cols]
        if r["met"] in ("yes", "no"):
            cells[6] = f"**{r['met']}**"
        print("| " + " | ".join(c.replace("|", "/") for c in cells) + " |")


if __name__ == "__main__":
    main()
