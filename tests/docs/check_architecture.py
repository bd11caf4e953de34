#!/usr/bin/env python3
"""Keeps docs/architecture.md true: reads its tables and the CMakeLists.txt of every folder the
top-level CMakeLists.txt adds (text only, no build), and fails when

- a subfdc library or program is missing from the tables, or named there but not declared in its
  folder's CMakeLists.txt;
- the subfdc libraries a target links (target_link_libraries, every call, PUBLIC, PRIVATE and
  INTERFACE alike; subfdc_warnings left out) differ from its "links" cell, or a library links one
  below it in the table (the table is in dependency order);
- a library reaches something in its "may not depend on" cell through any chain of links, or one
  of its sources #includes a header of it (a subfdc library's folder, or the headers of
  nlohmann_json, cpp-httplib and MPI).

usage: check_architecture.py [--root DIR] [--doc FILE]   (default: this repository)
"""
import argparse
import glob
import os
import re
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
DEFAULT_ROOT = os.path.dirname(os.path.dirname(HERE))
NOT_A_LIBRARY = {"subfdc_warnings"}  # compiler flags, an INTERFACE target of the top level
# Outside targets whose headers can be named: an #include of one is a dependency too.
HEADERS = {
    "nlohmann_json::nlohmann_json": ("nlohmann/",),
    "PkgConfig::HTTPLIB": ("httplib.h",),
    "MPI::MPI_CXX": ("mpi.h",),
    "SQLite::SQLite3": ("sqlite3.h",),
    "prometheus-cpp::core": ("prometheus/",),
}
INCLUDE = re.compile(r'^\s*#\s*include\s*[<"]([^>"]+)[>"]', re.M)


def cmake_commands(text):
    """(name, [arguments]) of every command, comments dropped, quoted arguments unquoted."""
    commands, i, n = [], 0, len(text)
    while i < n:
        c = text[i]
        if c == "#":
            i = text.find("\n", i)
            i = n if i < 0 else i
        elif c.isalpha() or c == "_":
            m = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\s*\(").match(text, i)
            if not m:
                i += 1
                continue
            name = m.group(0).rstrip("( \t\n").lower()
            i = m.end()
            args, token, depth = [], "", 1
            while i < n and depth:
                c = text[i]
                if c == '"':
                    j = i + 1
                    while j < n and text[j] != '"':
                        j += 2 if text[j] == "\\" else 1
                    token += text[i + 1:j]
                    i = j + 1
                    continue
                if c == "#":
                    i = text.find("\n", i)
                    i = n if i < 0 else i
                    continue
                if c == "(":
                    depth += 1
                elif c == ")":
                    depth -= 1
                if depth and not c.isspace() and c not in "()":
                    token += c
                elif token:
                    args.append(token)
                    token = ""
                i += 1
            commands.append((name, args))
        else:
            i += 1
    return commands


class Target:
    def __init__(self, name, folder, kind, sources):
        self.name, self.folder, self.kind, self.sources = name, folder, kind, sources
        self.links = []


def read_targets(root):
    top = cmake_commands(open(os.path.join(root, "CMakeLists.txt")).read())
    folders = [a[0] for name, a in top if name == "add_subdirectory" and a[0] not in
               ("tests", "bench", "tests/fuzz")]
    targets, links = {}, []
    for folder in folders:
        directory = os.path.abspath(os.path.join(root, folder))
        commands = cmake_commands(open(os.path.join(directory, "CMakeLists.txt")).read())
        globbed, removed = {}, {}

        def path_of(token):
            return os.path.normpath(token.replace("${CMAKE_CURRENT_SOURCE_DIR}", directory)
                                    if "${CMAKE_CURRENT_SOURCE_DIR}" in token
                                    else os.path.join(directory, token))

        def sources_of(tokens):
            files, from_glob = [], False
            for token in tokens:
                m = re.fullmatch(r"\$\{(\w+)\}", token)
                if m and m.group(1) in globbed:
                    files += [f for f in globbed[m.group(1)] if f not in removed.get(m.group(1), ())]
                    from_glob = True
                elif "${" not in token.replace("${CMAKE_CURRENT_SOURCE_DIR}", "") and \
                        token.endswith((".cpp", ".h")):
                    files.append(path_of(token))
            stems = {os.path.splitext(f)[0] for f in files}
            headers = [os.path.normpath(h) for h in glob.glob(os.path.join(directory, "*.h"))
                       if from_glob or os.path.splitext(h)[0] in stems]
            return sorted(set(files) | set(headers))

        for name, args in commands:
            if name == "file" and args and args[0] == "GLOB":
                patterns = [a for a in args[2:] if a != "CONFIGURE_DEPENDS"]
                globbed[args[1]] = sorted(f for p in patterns for f in glob.glob(path_of(p)))
            elif name == "list" and args[:1] == ["REMOVE_ITEM"]:
                removed.setdefault(args[1], set()).update(path_of(a) for a in args[2:])
            elif name == "add_library":
                kind = args[1] if len(args) > 1 and args[1] in ("STATIC", "SHARED",
                                                                "INTERFACE") else "STATIC"
                sources = (sorted(glob.glob(os.path.join(directory, "*.h")))
                           if kind == "INTERFACE" else sources_of(args[1:]))
                targets[args[0]] = Target(args[0], folder, "library", sources)
            elif name == "add_executable":
                targets[args[0]] = Target(args[0], folder, "program", sources_of(args[1:]))
            elif name == "target_link_libraries":
                links.append((args[0], [a for a in args[1:]
                                        if a not in ("PUBLIC", "PRIVATE", "INTERFACE")]))
    for target, items in links:
        if target in targets:
            targets[target].links += items
    return targets


def read_table(doc, heading):
    """The rows of the first table after `heading`, as dicts keyed by its header cells."""
    lines = open(doc).read().split("\n")
    start = lines.index(heading)
    rows, header = [], None
    for line in lines[start + 1:]:
        if line.startswith("## "):
            break
        if not line.startswith("|"):
            if header:
                break
            continue
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if header is None:
            header = cells
        elif not set("".join(cells)) <= set("-: "):
            rows.append(dict(zip(header, cells)))
    return rows


def names(cell):
    return re.findall(r"`([^`]+)`", cell)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--root", default=DEFAULT_ROOT)
    parser.add_argument("--doc")
    args = parser.parse_args()
    doc = args.doc or os.path.join(args.root, "docs", "architecture.md")
    targets = read_targets(args.root)
    libraries = read_table(doc, "## Libraries in dependency order")
    programs = read_table(doc, "## Programs")
    errors = []
    rules = 0

    def subfdc_links(target):
        return {x for x in target.links if x in targets and x not in NOT_A_LIBRARY}

    def reach(name, seen=None):
        seen = set() if seen is None else seen
        for x in targets[name].links if name in targets else ():
            if x not in seen:
                seen.add(x)
                reach(x, seen)
        return seen

    declared = {t.name for t in targets.values()
                if t.kind == "library" and t.name not in NOT_A_LIBRARY}
    tabled = [names(r["library"])[0] for r in libraries]
    for name in sorted(declared - set(tabled)):
        errors.append("%s (%s/CMakeLists.txt) is not in the table" % (name, targets[name].folder))
    declared_programs = {t.name for t in targets.values() if t.kind == "program"}
    for name in sorted(declared_programs - {names(r["program"])[0] for r in programs}):
        errors.append("program %s (%s/CMakeLists.txt) is not in the table of programs"
                      % (name, targets[name].folder))

    for kind, rows, key in (("library", libraries, "library"), ("program", programs, "program")):
        for position, row in enumerate(rows):
            name, folder = names(row[key])[0], names(row["folder"])[0]
            target = targets.get(name)
            if not target or target.kind != kind:
                errors.append("%s %s is not declared in any CMakeLists.txt" % (kind, name))
                continue
            if target.folder != folder:
                errors.append("%s is declared in %s/, the table says %s/" %
                              (name, target.folder, folder))
            want, have = set(names(row["links"])), subfdc_links(target)
            if want != have:
                errors.append("%s links %s; the table says %s" %
                              (name, sorted(have) or "none", sorted(want) or "none"))
            if kind == "library":
                above = set(tabled[:position])
                for x in sorted(have - above):
                    errors.append("%s links %s, which is not above it in the table" % (name, x))
                forbidden = []
                for x in names(row["may not depend on"]):
                    forbidden += [t for t in tabled if t != name] if x == "subfdc_*" else [x]
                reached = reach(name)
                includes = set()
                for source in target.sources:
                    includes.update(INCLUDE.findall(open(source, errors="replace").read()))
                for x in forbidden:
                    rules += 1
                    if x in reached:
                        errors.append("%s reaches %s through its links, which it may not" %
                                      (name, x))
                    prefixes = ((targets[x].folder + "/",) if x in targets
                                else HEADERS.get(x, ()))
                    bad = sorted(i for i in includes if i.startswith(prefixes))
                    if prefixes and bad:
                        errors.append("%s includes %s, a header of %s, which it may not" %
                                      (name, ", ".join(bad), x))

    for e in errors:
        print("docs/architecture.md: " + e)
    if errors:
        return 1
    print("docs/architecture.md holds: %d libraries, %d programs, %d 'may not depend on' rules "
          "checked against links and includes" % (len(libraries), len(programs), rules))
    return 0


if __name__ == "__main__":
    sys.exit(main())
