#!/usr/bin/env python3
"""Groups the sources that lint.sh checks into one translation unit per build target.

clang-tidy parses every header of a translation unit and runs its matchers over all of it,
Eigen, PCL and OpenCV included, before it silences what is outside HeaderFilterRegex. Nine
sources of one library mean nine parses of the same headers. This script writes, for each set of
sources that a target compiles with the same command, one file that includes them all, and a
compile database for those files:

    lint_units.py BUILD_DIR OUT_DIR SOURCE...

OUT_DIR/<target>.cpp       #include of each source, in the order given
OUT_DIR/<target>.sources   the sources, one per line (lint.sh lints them one by one when their
                           unit does not compile, e.g. two anonymous-namespace helpers of one name)
OUT_DIR/compile_commands.json

OUT_DIR must be inside the repository, so that clang-tidy finds the repository's .clang-tidy.
A source that BUILD_DIR compiles with two different commands is in two units.
"""

import json
import os
import re
import shlex
import sys


def arguments(entry):
    if "arguments" in entry:
        return list(entry["arguments"])
    return shlex.split(entry["command"])


def without_output_and_input(args, directory, source):
    """The compiler, its flags, less `-o OUT`, `-c` and the source (absolute) itself."""
    kept = []
    skip_next = False
    for a in args:
        if skip_next:
            skip_next = False
            continue
        if a == "-o":
            skip_next = True
            continue
        if a == "-c" or os.path.abspath(os.path.join(directory, a)) == source:
            continue
        kept.append(a)
    return kept


def target_name(args):
    """`legato_aicp` from `-o .../CMakeFiles/legato_aicp.dir/src/x.cpp.o`."""
    for i, a in enumerate(args[:-1]):
        if a == "-o":
            m = re.search(r"CMakeFiles/([^/]+)\.dir/", args[i + 1])
            if m:
                return m.group(1)
    return "unit"


def main(argv):
    if len(argv) < 4:
        sys.stderr.write(__doc__)
        return 2
    build_dir, out_dir, sources = argv[1], argv[2], argv[3:]
    with open(os.path.join(build_dir, "compile_commands.json"), encoding="utf-8") as f:
        database = json.load(f)
    wanted = {os.path.abspath(s): i for i, s in enumerate(sources)}
    groups = {}  # (directory, flags) -> (target, [sources])
    for entry in database:
        source = os.path.abspath(os.path.join(entry["directory"], entry["file"]))
        if source not in wanted:
            continue
        args = arguments(entry)
        key = (entry["directory"],
               tuple(without_output_and_input(args, entry["directory"], source)))
        members = groups.setdefault(key, (target_name(args), []))[1]
        if source not in members:  # two targets, one command: once is enough
            members.append(source)
    found = {s for _, members in groups.values() for s in members}
    missing = [s for s in sources if os.path.abspath(s) not in found]
    if missing:
        sys.stderr.write("lint_units.py: not in %s/compile_commands.json (not built?): %s\n" %
                         (build_dir, " ".join(missing)))
        return 1

    os.makedirs(out_dir, exist_ok=True)
    out_dir = os.path.abspath(out_dir)
    names = set()
    units = []
    for (directory, flags), (target, members) in groups.items():
        name = target
        n = 2
        while name in names:
            name = "%s_%d" % (target, n)
            n += 1
        names.add(name)
        members.sort(key=lambda s: wanted[s])
        unit = os.path.join(out_dir, name + ".cpp")
        with open(unit, "w", encoding="utf-8") as f:
            f.write("// Written by scripts/lint_units.py for clang-tidy: the sources of %s.\n" %
                    target)
            for s in members:
                f.write('#include "%s"  // NOLINT(bugprone-suspicious-include)\n' % s)
        with open(os.path.join(out_dir, name + ".sources"), "w", encoding="utf-8") as f:
            f.write("".join(os.path.relpath(s) + "\n" for s in members))
        units.append({"directory": directory, "file": unit,
                      "arguments": list(flags) + ["-c", unit]})
    with open(os.path.join(out_dir, "compile_commands.json"), "w", encoding="utf-8") as f:
        json.dump(units, f, indent=1)
    for u in units:
        print(u["file"])
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
