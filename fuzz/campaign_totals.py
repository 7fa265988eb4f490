#!/usr/bin/python3
"""How long each fuzzer has run in the campaigns recorded in fuzz/campaigns.tsv (by
run_fuzzers.sh with RECORD=1): total seconds and executions per target, the last
commit run, and whether any run failed. Prints a markdown table, or with --write FILE
puts it between the fuzz-campaigns markers of FILE (docs/reliability.md).

Usage: campaign_totals.py [--write FILE]"""
import csv
import os
import sys

BEGIN, END = "<!-- fuzz-campaigns:begin (fuzz/campaign_totals.py) -->", "<!-- fuzz-campaigns:end -->"
HERE = os.path.dirname(os.path.abspath(__file__))


def table():
    totals = {}
    with open(os.path.join(HERE, "campaigns.tsv"), newline="") as f:
        for row in csv.DictReader(f, delimiter="\t"):
            t = totals.setdefault(row["target"], {"seconds": 0, "runs": 0, "campaigns": 0, "failed": 0, "last": ""})
            t["seconds"] += int(row["seconds"])
            t["runs"] += int(row["runs"])
            t["campaigns"] += 1
            t["failed"] += row["result"] != "ok"
            t["last"] = f'{row["date"]} at {row["commit"]}'
    lines = ["| fuzzer | time in all | executions | campaigns | failed | last run |", "|---|---:|---:|---:|---:|---|"]
    for name, t in sorted(totals.items()):
        lines.append(f'| `fuzz_{name}` | {t["seconds"] / 60:.0f} min | {t["runs"]:,} | {t["campaigns"]} | {t["failed"]} | {t["last"]} |')
    return "\n".join(lines) + "\n"


def main(argv):
    if len(argv) == 3 and argv[1] == "--write":
        text = open(argv[2]).read()
        start, end = text.index(BEGIN) + len(BEGIN), text.index(END)
        open(argv[2], "w").write(text[:start] + "\n" + table() + text[end:])
    else:
        sys.stdout.write(table())
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
