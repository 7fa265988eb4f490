#!/usr/bin/env python3
"""Puts one benchmark script's output into docs/benchmarks.md, between the markers
<!-- bench:NAME:begin --> and <!-- bench:NAME:end --> (appended when absent), headed
with the machine, the date and the commit it was measured at, so that every figure in
the docs says where it comes from.

Usage: write_section.py DOCS_FILE NAME TITLE OUTPUT_FILE"""
import datetime
import platform
import re
import subprocess
import sys
from pathlib import Path


def machine() -> str:
    cpu = ""
    for line in Path("/proc/cpuinfo").read_text().splitlines():
        if line.startswith("model name"):
            cpu = line.split(":", 1)[1].strip()
            break
    cores = len([l for l in Path("/proc/cpuinfo").read_text().splitlines() if l.startswith("processor")])
    memory_kb = int(re.search(r"MemTotal:\s+(\d+)", Path("/proc/meminfo").read_text()).group(1))
    return f"{cores} cores of {cpu}, {memory_kb / 1024 / 1024:.0f} GiB, {platform.system()} {platform.release()}"


def commit(root: Path) -> str:
    git = ["git", "-C", str(root)]
    head = subprocess.run(git + ["rev-parse", "--short", "HEAD"], capture_output=True, text=True).stdout.strip()
    # (docs/benchmarks.md itself changes with every section written: not a change of what was measured)
    dirty = [line for line in subprocess.run(git + ["status", "--porcelain", "--untracked-files=no"],
                                             capture_output=True, text=True).stdout.splitlines()
             if not line.endswith("docs/benchmarks.md")]
    return head + (" with uncommitted changes" if dirty else "") if head else "unknown"


def figures(output: Path) -> str:
    """The script's output without ROS's log lines (INFO/WARN from the jobs under test)."""
    lines = [line for line in output.read_text().splitlines()
             if not re.search(r"\[ (INFO|WARN|DEBUG)\]", line)]
    return "\n".join(lines).rstrip()


def main() -> int:
    docs, name, title, output = Path(sys.argv[1]), sys.argv[2], sys.argv[3], Path(sys.argv[4])
    begin, end = f"<!-- bench:{name}:begin -->", f"<!-- bench:{name}:end -->"
    when = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    body = (f"{begin}\n## {title}\n\nMeasured {when} at commit {commit(docs.resolve().parent.parent)}, "
            f"on {machine()}.\n\n```\n{figures(output)}\n```\n{end}")
    text = docs.read_text() if docs.exists() else "# Benchmarks\n"
    if begin in text and end in text:
        text = text[:text.index(begin)] + body + text[text.index(end) + len(end):]
    else:
        text = text.rstrip() + "\n\n" + body + "\n"
    docs.write_text(text)
    print(f"{docs}: section '{name}' written")
    return 0


if __name__ == "__main__":
    sys.exit(main())
