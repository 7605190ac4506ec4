#!/usr/bin/env python3
"""The shared library exports its public API and nothing else.

    python3 tests/exports_test.py LIBCHROMATAG.so INCLUDE_DIR

Reads the library's dynamic symbols (nm -D --defined-only, demangled) and
fails, naming each, on a symbol of ours that is internal: in a namespace
under chromatag:: (detect, io, python, ...) or an anonymous one, or whose
name no public header (INCLUDE_DIR/chromatag/*.hpp) declares. It also
fails when too few symbols are exported to be the API at all, so that a
library built with everything hidden does not pass.
"""
import glob
import os
import re
import subprocess
import sys

MIN_EXPORTED = 100  # the API has several hundred; fewer means the export macro is lost


def identifiers(include_dir):
    words = set()
    for path in glob.glob(os.path.join(include_dir, "chromatag", "*.hpp")):
        with open(path, encoding="utf-8") as f:
            words |= set(re.findall(r"[A-Za-z_]\w*", f.read()))
    return words


def ours(name):
    """The chromatag:: part of a demangled name, without parameters: the
    function or object itself, not the types it takes."""
    head = name.split("(", 1)[0]
    for prefix in ("typeinfo name for ", "typeinfo for ", "vtable for ", "VTT for ", "guard variable for "):
        if head.startswith(prefix):
            head = head[len(prefix):]
    head = re.sub(r"<.*>", "", head)  # template arguments
    head = re.sub(r"\[abi:\w+\]", "", head)  # the ABI tag of functions returning std::string
    head = head.split(" ")[-1]  # a return type before the name
    return head if head.startswith("chromatag::") else None


def main():
    if len(sys.argv) != 3:
        print(__doc__, file=sys.stderr)
        return 2
    library, include_dir = sys.argv[1:]
    out = subprocess.run(["nm", "-D", "--defined-only", "--demangle", library], check=True, capture_output=True, text=True).stdout
    public = identifiers(include_dir)
    problems, exported = [], 0
    for line in out.splitlines():
        parts = line.split(" ", 2)
        if len(parts) < 3:
            continue
        name = parts[2]
        head = ours(name)
        if head is None:
            continue
        exported += 1
        path = head.split("::")[1:]
        if "(anonymous namespace)" in name:
            problems.append(f"{name}: in an anonymous namespace")
        elif len(path) > 1 and path[0][:1].islower():
            # The public API has no namespace under chromatag:: (its classes
            # are capitalised): a lower-case one is src/'s.
            problems.append(f"{name}: in chromatag::{path[0]}, a namespace of src/")
        elif not all(p.lstrip("~") in public or p.startswith("operator") for p in path):
            missing = [p for p in path if p.lstrip("~") not in public and not p.startswith("operator")]
            problems.append(f"{name}: {', '.join(missing)} declared in no public header")
    for p in problems:
        print(f"exported, not public: {p}")
    if exported < MIN_EXPORTED:
        print(f"only {exported} symbols of chromatag:: exported, fewer than the API's {MIN_EXPORTED}: is CHROMATAG_EXPORT lost?")
        return 1
    print(f"{library}: {exported} symbols of chromatag:: exported, {len(problems)} of them internal")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
