#!/usr/bin/env python3
"""Every reference to a section of a Markdown file in the repository's sources and documents
(as `docs/design-notes.md#vehicle-length`, or a Markdown link relative to the file that holds
it) names a heading that exists, with GitHub's anchor rule (lower case, punctuation dropped, spaces to hyphens).
A comment that points at a section renamed or removed fails here.

usage: check_doc_anchors.py [--root DIR]   (default: this repository)
"""
import argparse
import os
import re
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
DEFAULT_ROOT = os.path.dirname(os.path.dirname(HERE))
# The folders that hold sources and documents, and the files at the top.
FOLDERS = ("api", "bench", "cli", "cluster", "detect", "docker", "docs", "experiment", "render",
           "rng", "scripts", "server", "sim", "tests", "web")
SKIP = {"node_modules", ".git", "figures"}
SUFFIXES = (".h", ".cpp", ".md", ".txt", ".py", ".js", ".sh", ".cmake", ".json", ".yaml")
REFERENCE = re.compile(r"((?:[\w.-]+/)*[\w.-]+\.md)#([A-Za-z0-9_-]+)")


def anchor(heading):
    return re.sub(r"[^\w\- ]", "", heading.strip().lower()).replace(" ", "-")


def anchors_of(path, cache={}):
    if path not in cache:
        found, fenced = set(), False
        for line in open(path, encoding="utf-8"):
            if line.startswith("```"):
                fenced = not fenced
            elif not fenced and line.startswith("#"):
                found.add(anchor(line.lstrip("#")))
        cache[path] = found
    return cache[path]


def files(root):
    for name in os.listdir(root):
        if name.endswith(".md"):
            yield os.path.join(root, name)
    for folder in FOLDERS:
        for directory, subdirectories, names in os.walk(os.path.join(root, folder)):
            subdirectories[:] = [d for d in subdirectories if d not in SKIP]
            for name in names:
                if name.endswith(SUFFIXES) or name == "CMakeLists.txt":
                    yield os.path.join(directory, name)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--root", default=DEFAULT_ROOT)
    root = os.path.abspath(parser.parse_args().root)
    errors, checked = [], 0
    for path in files(root):
        try:
            text = open(path, encoding="utf-8").read()
        except UnicodeDecodeError:
            continue
        for number, line in enumerate(text.split("\n"), 1):
            for target, section in REFERENCE.findall(line):
                # Relative to the file (a Markdown link), else to the top of the repository.
                candidates = [os.path.normpath(os.path.join(os.path.dirname(path), target)),
                              os.path.normpath(os.path.join(root, target))]
                existing = [c for c in candidates if os.path.isfile(c)]
                where = "%s:%d" % (os.path.relpath(path, root), number)
                checked += 1
                if not existing:
                    errors.append("%s: %s does not exist" % (where, target))
                elif section not in anchors_of(existing[0]):
                    errors.append("%s: %s has no section #%s" % (where, target, section))
    for e in errors:
        print(e)
    if errors:
        return 1
    print("%d section references, each to an existing heading" % checked)
    return 0


if __name__ == "__main__":
    sys.exit(main())
