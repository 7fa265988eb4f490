#!/usr/bin/env python3
"""The repository's documentation holds together:

* every file a document links to, or names in backquotes (`path/to/file.ext`, or a header or source
  named from include/sea_target_geolocation/ or src/) exists, so a reference in the code
  or docs resolves inside the repository;
* docs/architecture.md has its table of which file owns each rule, and every file named
  there exists;
* nothing in the tree cites a design brief outside it, an issue number or a working
  session: the repository speaks of the product;
* the README stays short (at most 200 lines).

Usage: docs_check.py REPO_ROOT   (exit 1 listing every failure)"""
import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(sys.argv[1]).resolve()
README_MAX_LINES = 200
EXTENSIONS = ("h", "cpp", "py", "sh", "yaml", "launch", "md", "msg", "srv", "lcm", "rviz", "xml", "tsv", "txt")
LINK = re.compile(r"\]\(([^)#\s]+)\)")  # a Markdown link or image: a path relative to the document
PATH_IN_QUOTES = re.compile(r"`([A-Za-z0-9_./-]+\.(?:" + "|".join(EXTENSIONS) + r"))(?::[0-9-]+)?`")
# Where a short name (`core/status.h`, `cli/common.cpp`) may live.
PREFIXES = ("", "include/sea_target_geolocation/", "src/", "test/", "test/unit/", "scripts/", "bench/", "config/",
            "launch/", "msg/", "srv/", "lcm/", "docs/", "fuzz/")
# Names the docs use for files that a run creates, not files of the repository.
GENERATED = {"results.csv", "tracks.csv", "report.md", "report.json", "seageo-manifest.txt", "install.yaml",
             "filter.csv", "plot_data.json", "ctest.log", "build.log", "outputs.sha256", "config.yaml",
             "montecarlo.md", "tracks.cot.xml"}
# Words that speak of who worked on the code when, not of the product.
FORBIDDEN = [
    (re.compile(r"\bSPEC\b"), "cites the design brief outside the repository (cite docs/ instead)"),
    (re.compile(r"\b[Ii]ssues? #?[0-9]+"), "cites an issue number"),
    (re.compile(r"\b[Tt]he issue'?s?\b|\(issue:"), "speaks of the work's issue, not of the product"),
    (re.compile(r"\b[Ss]essions?\b"), "speaks of a working session"),
]
# Text files of the tree; generated and third-party files are not ours to word.
SKIP_SUFFIXES = {".png", ".jpg", ".bag", ".lcmlog", ".ts", ".klv", ".gtx", ".sha256", ".ico"}
SKIP_PARTS: set = set()


def exists(name: str, basenames: set) -> bool:
    if name.rsplit("/", 1)[-1] in GENERATED or name.startswith(("/", "build", "~", "DIR/", "OUT/")):
        return True
    if "/" not in name:  # a bare file name: any file of the tree by that name
        return name in basenames
    return any((ROOT / prefix / name).exists() for prefix in PREFIXES)


def tracked_files():
    git = subprocess.run(["git", "-C", str(ROOT), "ls-files"], capture_output=True, text=True)
    if git.returncode == 0:
        names = git.stdout.splitlines()
    else:  # not a git checkout: every file but the build trees
        names = [str(p.relative_to(ROOT)) for p in ROOT.rglob("*")
                 if p.is_file() and not p.relative_to(ROOT).parts[0].startswith(("build", ".git", "out"))]
    for line in names:
        path = ROOT / line
        if path.suffix in SKIP_SUFFIXES or SKIP_PARTS & set(Path(line).parts) or not path.is_file():
            continue
        yield line, path


def main() -> int:
    failures = []
    basenames = {Path(name).name for name, _ in tracked_files()}
    documents = [ROOT / "README.md", ROOT / "CHANGELOG.md", *sorted((ROOT / "docs").glob("*.md"))]
    for doc in documents:
        if not doc.exists():
            failures.append(f"{doc.relative_to(ROOT)} is missing")
            continue
        for number, line in enumerate(doc.read_text().splitlines(), 1):
            for target in LINK.findall(line):
                if not target.startswith(("http://", "https://", "mailto:")) and not (doc.parent / target).exists():
                    failures.append(f"{doc.relative_to(ROOT)}:{number}: links to {target}, which is not in the repository")
            for name in PATH_IN_QUOTES.findall(line):
                if not exists(name, basenames):
                    failures.append(f"{doc.relative_to(ROOT)}:{number}: names `{name}`, which is not in the repository")
    readme_lines = len((ROOT / "README.md").read_text().splitlines())
    if readme_lines > README_MAX_LINES:
        failures.append(f"README.md has {readme_lines} lines (at most {README_MAX_LINES}: the rest belongs in docs/)")
    architecture = ROOT / "docs" / "architecture.md"
    if architecture.exists():
        text = architecture.read_text()
        if "| rule |" not in text:
            failures.append("docs/architecture.md has no table of which file owns each rule ('| rule | …')")
        owners = re.findall(r"^\|[^|]+\|\s*`([^`]+)`", text, re.MULTILINE)
        if len(owners) < 10:
            failures.append(f"docs/architecture.md's rule table names {len(owners)} files (expected every rule's owner)")
        for owner in owners:
            if not (ROOT / owner).exists():
                failures.append(f"docs/architecture.md: the rule table names {owner}, which does not exist")
    this_file = Path(__file__).resolve()
    for name, path in tracked_files():
        if path.resolve() == this_file:
            continue
        try:
            text = path.read_text()
        except UnicodeDecodeError:
            continue
        for number, line in enumerate(text.splitlines(), 1):
            for pattern, why in FORBIDDEN:
                if pattern.search(line):
                    failures.append(f"{name}:{number}: {why}: {line.strip()[:100]}")
    for failure in failures:
        print(failure)
    print(f"docs_check: {len(failures)} failure(s)")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
