#!/usr/bin/python3
"""No function longer than LIMIT lines (long functions are split into named
phases). Counts from the line of a function's opening brace to its closing one, for
every function at namespace or class level (lambdas count with the function they are
in), in the C++ files under the given directories. Comments and string literals are
blanked first so that their braces do not count.

Usage: function_length.py [--limit N] DIR...      exit 1 naming each function over N
"""
import os
import re
import sys


def blank_comments_and_strings(text):
    out, i, n = [], 0, len(text)
    while i < n:
        if text.startswith("//", i):
            j = text.find("\n", i)
            i = n if j < 0 else j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            out.append("\n" * text.count("\n", i, j + 2))
            i = j + 2
        elif text.startswith('R"', i) and re.match(r'R"([^(\s]*)\(', text[i:]):
            delimiter = re.match(r'R"([^(\s]*)\(', text[i:]).group(1)
            j = text.find(")" + delimiter + '"', i)
            out.append('""' + "\n" * text.count("\n", i, j))
            i = j + len(delimiter) + 2
        elif text[i] == '"' or (text[i] == "'" and not (i > 0 and text[i - 1].isalnum())):
            quote, j = text[i], i + 1
            while j < n and text[j] != quote:
                j += 2 if text[j] == "\\" else 1
            out.append(quote * 2)
            i = j + 1
        else:
            out.append(text[i])
            i += 1
    return "".join(out)


FUNCTION_HEAD = re.compile(r"\)\s*(const|override|noexcept|final|mutable|->\s*[\w:<>,\s*&]+|\s)*$")
CONTROL = re.compile(r"\b(if|for|while|switch|catch)\s*\(.*\)\s*$")
NAME = re.compile(r"([\w:~]+)\s*\([^()]*(\([^()]*\)[^()]*)*\)[^()]*$")


def long_functions(path, limit):
    lines = blank_comments_and_strings(open(path, encoding="utf-8").read()).split("\n")
    stack, found = [], []
    for number, line in enumerate(lines):
        for column, char in enumerate(line):
            if char == "{":
                before = (" ".join(lines[max(0, number - 3):number]) + " " + line[:column]).rstrip()
                last_statement = re.split(r"[;{}]", before)[-1]
                is_function = bool(FUNCTION_HEAD.search(before)) and not CONTROL.search(last_statement)
                name = NAME.search(before)
                stack.append((number, is_function, name.group(1) if name else "?"))
            elif char == "}" and stack:
                start, is_function, name = stack.pop()
                inside_function = any(entry[1] for entry in stack)
                if is_function and not inside_function and number - start + 1 > limit:
                    found.append((number - start + 1, path, start + 1, name))
    return found


def main(argv):
    limit = 60
    if len(argv) > 2 and argv[1] == "--limit":
        limit = int(argv[2])
        argv = argv[2:]
    found = []
    for top in argv[1:]:
        for root, _, files in os.walk(top):
            for name in sorted(files):
                if name.endswith((".cpp", ".h", ".hpp")):
                    found += long_functions(os.path.join(root, name), limit)
    for length, path, line, name in sorted(found, reverse=True):
        print(f"{path}:{line}: {name} is {length} lines (at most {limit})")
    print(f"function_length: {len(found)} functions over {limit} lines")
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
