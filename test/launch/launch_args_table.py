#!/usr/bin/python3
"""The table of launch arguments in docs/ros.md, made from the launch files themselves (name,
default, the files that declare it, its doc=), and the check that docs/ros.md holds it
and that its parameter table names every parameter the jobs read.

Usage: launch_args_table.py LAUNCH_DIR            print the table
       launch_args_table.py LAUNCH_DIR DOC SRC_ROS_DIR   check (exit 1 on a difference)"""
import os
import re
import sys
import xml.etree.ElementTree as ET

BEGIN, END = "<!-- launch-args:begin (test/launch/launch_args_table.py) -->", "<!-- launch-args:end -->"


def launch_args(launch_dir):
    """{arg: [(file, default, doc)]} for every public arg of every launch file."""
    args = {}
    for name in sorted(os.listdir(launch_dir)):
        if not name.endswith(".launch"):
            continue
        for arg in ET.parse(os.path.join(launch_dir, name)).getroot().iter("arg"):
            if arg.get("name", "").startswith("_") or arg.get("value") is not None:
                continue
            args.setdefault(arg.get("name"), []).append((name, arg.get("default"), arg.get("doc", "")))
    return args


def table(launch_dir):
    rows = ["| arg | default | declared in | meaning |", "|---|---|---|---|"]
    for name, uses in sorted(launch_args(launch_dir).items()):
        main = next((u for u in uses if u[0] == "geolocation.launch"), uses[0])
        default = "(required)" if main[1] is None else f"`{main[1]}`" if main[1] else '`""`'
        others = [f"{f}: `{d}`" for f, d, _ in uses if f != main[0] and d != main[1]]
        if others:
            default += " (" + ", ".join(others) + ")"
        files = ", ".join(f.replace(".launch", "") for f, _, _ in uses)
        doc = main[2].replace("|", "\\|").replace("$(find sea_target_geolocation)", "…")
        rows.append(f"| `{name}` | {default.replace('$(find sea_target_geolocation)', '…')} | {files} | {doc} |")
    return "\n".join(rows) + "\n"


def parameters_read(src_dir):
    names = set()
    for name in os.listdir(src_dir):
        if name.endswith(".cpp"):
            text = open(os.path.join(src_dir, name)).read()
            names |= set(re.findall(r'pnh_?\.(?:param|getParam)(?:<[^>]*>)?\("([a-z_]+)"', text))
    return names


def check(launch_dir, readme_path, src_dir):
    readme = open(readme_path).read()
    failures = []
    if BEGIN not in readme or END not in readme:
        failures.append(f"docs/ros.md has no {BEGIN} … {END} block")
    else:
        block = readme.split(BEGIN, 1)[1].split(END, 1)[0].strip() + "\n"
        if block != table(launch_dir):
            failures.append("docs/ros.md's launch-argument table differs from the launch files; the table they give:\n"
                            + table(launch_dir))
    section = readme.split("**Parameters.**", 1)[-1].split("**Launch files", 1)[0]
    documented = set(re.findall(r"`([a-z_]+)`", section))
    for name in sorted(parameters_read(src_dir) - documented):
        failures.append(f"parameter {name} is read by a job but not in the parameter table of docs/ros.md")
    launch_text = "".join(open(os.path.join(launch_dir, f)).read() for f in os.listdir(launch_dir) if f.endswith(".launch"))
    set_by_launch = set(re.findall(r'<param (?:if="[^"]*" )?name="([a-z_]+)"', launch_text)) | \
        set(re.findall(r'<rosparam param="([a-z_]+)"', launch_text))
    for name in sorted(parameters_read(src_dir) - set_by_launch):
        failures.append(f"parameter {name} is read by a job but no launch file sets it from an arg")
    for f in failures:
        print("FAIL", f)
    print(f"launch tables: {len(launch_args(launch_dir))} args, {len(parameters_read(src_dir))} parameters, "
          f"{len(failures)} problems")
    return 1 if failures else 0


if __name__ == "__main__":
    if len(sys.argv) == 2:
        sys.stdout.write(table(sys.argv[1]))
    else:
        sys.exit(check(*sys.argv[1:4]))
