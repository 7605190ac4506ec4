"""The mutants of tests/mutants.txt: read, checked, applied and judged.

Called by scripts/mutants.sh (which says how to use it):
    mutants.py list  LIST
    mutants.py check LIST ROOT [ID...]
    mutants.py sync  ROOT COPY
    mutants.py run   LIST SCRATCH JOBS [ID...]

LIST holds one mutant a block, blocks split by blank lines, `#` lines
ignored. Each block's fields, one a line as `name: value`:
    id        a name, unique
    file      the file it breaks, from the tree's root
    from      text in that file, exactly once
    to        what replaces it
    tests     a CTest regular expression: the tests that must kill it
    why       the bug it stands for
    survives  (optional) why no test can see it, if none can
"""
import os
import pathlib
import subprocess
import sys
import time

FIELDS = ("id", "file", "from", "to", "tests", "why", "survives")
REQUIRED = ("id", "file", "from", "to", "tests", "why")


def read_list(path):
    mutants, block = [], {}
    lines = pathlib.Path(path).read_text().splitlines() + [""]
    for number, line in enumerate(lines, 1):
        if line.startswith("#"):
            continue
        if not line.strip():
            if block:
                missing = [f for f in REQUIRED if f not in block]
                if missing:
                    sys.exit(f"{path}:{number}: mutant {block.get('id', '?')} lacks {', '.join(missing)}")
                mutants.append(block)
                block = {}
            continue
        name, sep, value = line.partition(": ")
        if not sep or name not in FIELDS:
            sys.exit(f"{path}:{number}: not a field of a mutant: {line}")
        if name in block:
            sys.exit(f"{path}:{number}: {name} given twice")
        block[name] = value
    ids = [m["id"] for m in mutants]
    twice = {i for i in ids if ids.count(i) > 1}
    if twice:
        sys.exit(f"{path}: ids given twice: {', '.join(sorted(twice))}")
    return mutants


def chosen(mutants, ids):
    unknown = set(ids) - {m["id"] for m in mutants}
    if unknown:
        sys.exit("no mutant named " + ", ".join(sorted(unknown)))
    return [m for m in mutants if not ids or m["id"] in ids]


def stale(mutant, tree):
    text = (pathlib.Path(tree) / mutant["file"]).read_text()
    n = text.count(mutant["from"])
    return None if n == 1 else f"its from text is in {mutant['file']} {n} times, not once"


def tracked(root):
    out = subprocess.run(["git", "-C", root, "ls-files", "-z", "--cached", "--others", "--exclude-standard"],
                         check=True, capture_output=True).stdout
    return [p for p in out.decode().split("\0") if p]


def sync(root, copy):
    """COPY becomes ROOT's tracked files; a file whose bytes are already
    there is left alone, so its build stays valid."""
    written = 0
    for rel in tracked(root):
        src, dst = pathlib.Path(root) / rel, pathlib.Path(copy) / rel
        if not src.is_file():
            continue
        data = src.read_bytes()
        if dst.is_file() and dst.read_bytes() == data:
            continue
        dst.parent.mkdir(parents=True, exist_ok=True)
        dst.write_bytes(data)
        dst.chmod(src.stat().st_mode & 0o777)
        written += 1
    print(f"mutants: {written} files brought up to date")


def ctest(build, regex, jobs, log):
    with open(log, "w") as out:
        r = subprocess.run(["ctest", "-R", regex, "-j", str(jobs), "--timeout", "900", "--no-tests=error"],
                           cwd=build, stdout=out, stderr=subprocess.STDOUT)
    return r.returncode == 0


def run(list_path, scratch, jobs, ids):
    mutants = chosen(read_list(list_path), ids)
    src, build = pathlib.Path(scratch) / "src", pathlib.Path(scratch) / "build"
    logs = pathlib.Path(scratch) / "logs"
    logs.mkdir(exist_ok=True)
    # One alternation, no groups: CMake's regular expressions take at most 9.
    union = "|".join(sorted({word for m in mutants for word in m["tests"].split("|")}))
    print(f"mutants: the unmutated copy against the tests of {len(mutants)} mutants")
    if not ctest(build, union, jobs, logs / "baseline.log"):
        sys.exit(f"mutants: the unmutated copy fails its tests (see {logs / 'baseline.log'}): fix that first")
    results = []
    for i, m in enumerate(mutants, 1):
        path = src / m["file"]
        original = path.read_bytes()
        start = time.monotonic()
        problem = stale(m, src)
        verdict = "stale"
        if not problem:
            try:
                path.write_bytes(original.replace(m["from"].encode(), m["to"].encode(), 1))
                log = logs / f"{m['id']}.log"
                with open(log, "w") as out:
                    built = subprocess.run(["cmake", "--build", str(build), "-j", str(jobs)], stdout=out,
                                           stderr=subprocess.STDOUT).returncode == 0
                if not built:
                    verdict, problem = "stillborn", f"does not build ({log})"
                elif ctest(build, m["tests"], jobs, log):
                    verdict = "survived"
                    problem = ("known: " + m["survives"]) if "survives" in m else f"no test of /{m['tests']}/ failed"
                else:
                    verdict = "killed"
            finally:
                path.write_bytes(original)  # newer than the mutant's objects: the next build redoes them
        results.append((m, verdict, problem))
        print(f"[{i}/{len(mutants)}] {verdict:9} {m['id']}: {m['why']}"
              + (f" ({problem})" if problem else "") + f", {time.monotonic() - start:.0f} s", flush=True)
    killed = sum(v == "killed" for _, v, _ in results)
    known = sum(v == "survived" and "survives" in m for m, v, _ in results)
    bad = [(m, v, p) for m, v, p in results if v != "killed" and not (v == "survived" and "survives" in m)]
    print(f"mutants: {killed} killed, {known} survived with a reason, {len(bad)} to look at, of {len(results)}")
    for m, v, p in bad:
        print(f"    {v}: {m['id']} ({m['file']}): {p}")
    return 1 if bad else 0


def main(argv):
    if len(argv) < 3:
        sys.exit(__doc__)
    command = argv[1]
    if command == "list":
        for m in read_list(argv[2]):
            print(f"{m['id']:32} {m['file']:34} {m['why']}")
        return 0
    if command == "check":
        mutants = chosen(read_list(argv[2]), argv[4:])
        bad = [(m["id"], p) for m in mutants if (p := stale(m, argv[3]))]
        for i, p in bad:
            print(f"mutants: {i}: {p}", file=sys.stderr)
        return 1 if bad else 0
    if command == "sync":
        sync(argv[2], argv[3])
        return 0
    if command == "run":
        return run(argv[2], argv[3], int(argv[4]), argv[5:])
    sys.exit(__doc__)


if __name__ == "__main__":
    sys.exit(main(sys.argv))
