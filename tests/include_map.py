#!/usr/bin/env python3
"""The include map of docs/architecture.md, checked against the code.

    include_map.py ROOT            check ROOT's src/ and include/chromatag/
    include_map.py ROOT --edges    also print every edge the code has
    include_map.py --self-test     show on made-up trees that the check fails

The rules have one source, docs/architecture.md: the stage table (which
stage owns which public header, which folder is a stage's) and, in the
section "Which folder may include which", the map (what each folder may
include), the shared public headers and the moves under way. Nothing of
the rules is written here.

Every `#include "..."` (and `#include <chromatag/...>`) line of every source
and header under src/ and include/chromatag/ is read. An include is either
a public header (`chromatag/board.hpp`: owned by the stage whose row of the
stage table names it, or shared) or an internal one (`detect/decode.hpp`,
or a name beside the file, `bindings.hpp`: owned by its folder under src/).
A folder may include its own headers, public and internal, and what its row
of the map names; a public header includes only public headers. The check
fails, naming the file, the line and the rule, on an include the map does not
allow, on a header no rule names, on a folder the map has no row for, and
when the map cannot be read.
"""

import os
import re
import sys
import tempfile

DOC = "docs/architecture.md"
SECTION = "Which folder may include which"
SOURCE_EXTENSIONS = (".c", ".cc", ".cpp", ".cxx", ".h", ".hh", ".hpp", ".hxx", ".inl", ".ipp", ".hpp.in", ".h.in")
INCLUDE_RE = re.compile(r'^\s*#\s*include\s*(?:"([^"]+)"|<([^>]+)>)')
NONE_WORDS = {"", "-", "\u2014", "none"}
ARROW = " \u2500\u2500> "
DASH = "\u2014"

STAGE_TABLE = ["stage", "folder", "public header"]
RULES_TABLE = ["folder", "public headers of", "internal headers"]
SHARED_TABLE = ["shared header", "may be included by"]
MOVES_TABLE = ["file", "moving to"]


class MapError(Exception):
    """The map in the doc cannot be read, or names what is not there."""


# ---------------------------------------------------------------- the doc


def markdown_tables(lines, first, last):
    """Tables among lines[first:last]: (line number of the header, header
    cells, [(line number, cells)])."""
    tables = []
    i = first
    while i < last:
        if not lines[i].lstrip().startswith("|"):
            i += 1
            continue
        start = i
        block = []
        while i < last and lines[i].lstrip().startswith("|"):
            block.append((i + 1, split_row(lines[i])))
            i += 1
        header = [c.lower() for c in block[0][1]]
        rows = block[1:]
        if rows and all(re.fullmatch(r":?-{3,}:?", c) for c in rows[0][1]):
            rows = rows[1:]
        tables.append((start + 1, header, rows))
    return tables


def split_row(line):
    cells = line.strip()
    if cells.startswith("|"):
        cells = cells[1:]
    if cells.endswith("|"):
        cells = cells[:-1]
    return [c.strip() for c in cells.split("|")]


def words(cell):
    """A cell's list: comma separated, backticks dropped; empty for none."""
    out = []
    for part in cell.split(","):
        part = part.strip().strip("`").strip()
        if part.lower() in NONE_WORDS:
            continue
        out.append(part)
    return out


def find_table(tables, columns, where, required=True):
    found = [t for t in tables if t[1][: len(columns)] == columns]
    if len(found) > 1:
        raise MapError(f"{where}: {len(found)} tables headed | {' | '.join(columns)} |, one expected")
    if not found:
        if required:
            raise MapError(f"{where}: no table headed | {' | '.join(columns)} |")
        return None
    return found[0]


class Rule:
    def __init__(self, folder, line, text):
        self.folder = folder
        self.line = line  # its line in the doc
        self.text = text  # its row as written, for messages
        self.public_all = False
        self.public_stages = set()
        self.public_headers = set()
        self.internal_folders = set()
        self.internal_headers = set()


class Map:
    def __init__(self):
        self.stage_folder = {}  # stage -> folder under src/
        self.folder_stage = {}  # folder -> stage
        self.owner = {}  # public header (board.hpp) -> stage
        self.shared = {}  # shared public header -> set of folders, or None for every folder
        self.shared_line = {}
        self.generated = set()  # shared headers the build makes
        self.rules = {}  # folder -> Rule
        self.moves = {}  # src/... path -> folder it is moving to
        self.move_line = {}


def read_map(root):
    path = os.path.join(root, DOC)
    try:
        with open(path, encoding="utf-8") as f:
            lines = f.read().split("\n")
    except OSError as e:
        raise MapError(f"{DOC}: cannot be read ({e.strerror})")
    m = Map()

    # The stage table, wherever it is in the doc.
    stage_table = find_table(markdown_tables(lines, 0, len(lines)), STAGE_TABLE, DOC)
    for line, cells in stage_table[2]:
        if len(cells) < 3:
            raise MapError(f"{DOC}:{line}: a row of the stage table with {len(cells)} cells, 3 or more expected")
        stage = cells[0].strip("`").strip()
        folder_match = re.fullmatch(r"`?src/([A-Za-z0-9_]+)/?`?", cells[1])
        if not stage or not folder_match:
            raise MapError(f"{DOC}:{line}: a row of the stage table without a stage and its folder (`src/<folder>/`)")
        folder = folder_match.group(1)
        if stage in m.stage_folder or folder in m.folder_stage:
            raise MapError(f"{DOC}:{line}: stage {stage} or folder src/{folder}/ in two rows of the stage table")
        m.stage_folder[stage] = folder
        m.folder_stage[folder] = stage
        for header in words(cells[2]):
            if not header.endswith(".hpp") or "/" in header:
                raise MapError(f"{DOC}:{line}: `{header}` in the public header column is not a header's name (x.hpp)")
            if header in m.owner:
                raise MapError(f"{DOC}:{line}: {header} is a public header of {m.owner[header]} and of {stage}")
            m.owner[header] = stage

    # The section of the map: from its heading to the next heading as high.
    start = None
    for i, text in enumerate(lines):
        heading = re.match(r"(#+)\s+(.*?)\s*$", text)
        if heading and heading.group(2) == SECTION:
            start, level = i, len(heading.group(1))
            break
    if start is None:
        raise MapError(f"{DOC}: no section headed \"{SECTION}\"")
    end = len(lines)
    for i in range(start + 1, len(lines)):
        heading = re.match(r"(#+)\s", lines[i])
        if heading and len(heading.group(1)) <= level:
            end = i
            break
    where = f"{DOC}:{start + 1} (\"{SECTION}\")"
    tables = markdown_tables(lines, start + 1, end)

    shared_table = find_table(tables, SHARED_TABLE, where)
    for line, cells in shared_table[2]:
        if len(cells) < 2:
            raise MapError(f"{DOC}:{line}: a row of the shared headers with {len(cells)} cells, 2 or more expected")
        header = cells[0].strip("`").strip()
        if not header.endswith(".hpp") or "/" in header:
            raise MapError(f"{DOC}:{line}: `{header}` is not a public header's name (x.hpp)")
        if header in m.shared:
            raise MapError(f"{DOC}:{line}: shared header {header} in two rows")
        who = words(cells[1])
        if who == ["all"]:
            m.shared[header] = None
        else:
            for folder in who:
                if folder not in m.folder_stage:
                    raise MapError(f"{DOC}:{line}: {header} shared with `{folder}`, which is no folder of the stage table")
            m.shared[header] = set(who)
        m.shared_line[header] = line
        # A third cell "generated": the build makes it (no file in the tree).
        if len(cells) > 2 and cells[2].strip().startswith("generated"):
            m.generated.add(header)

    rules_table = find_table(tables, RULES_TABLE, where)
    for line, cells in rules_table[2]:
        if len(cells) < 3:
            raise MapError(f"{DOC}:{line}: a row of the map with {len(cells)} cells, 3 expected")
        folder = cells[0].strip("`").strip().rstrip("/")
        if folder not in m.folder_stage:
            raise MapError(f"{DOC}:{line}: the map has a row for `{folder}`, which is no folder of the stage table")
        if folder in m.rules:
            raise MapError(f"{DOC}:{line}: the map has two rows for {folder}")
        rule = Rule(folder, line, f"{folder}{ARROW}public: {cells[1] or DASH}; internal: {cells[2] or DASH}")
        rule.text = rule.text.replace("`", "")
        public = words(cells[1])
        if public == ["all"]:
            rule.public_all = True
        else:
            for name in public:
                if name.endswith(".hpp"):
                    if name not in m.owner and name not in m.shared:
                        raise MapError(f"{DOC}:{line}: {folder}'s row names {name}, which is in no row of the stage table nor shared")
                    rule.public_headers.add(name)
                elif name in m.stage_folder:
                    rule.public_stages.add(name)
                else:
                    raise MapError(f"{DOC}:{line}: {folder}'s row names `{name}` among public headers: no stage of that name")
        for name in words(cells[2]):
            if "/" in name:
                owner_folder = name.split("/", 1)[0]
                if owner_folder not in m.folder_stage:
                    raise MapError(f"{DOC}:{line}: {folder}'s row names {name}, in no folder of the stage table")
                if not os.path.isfile(os.path.join(root, "src", name)):
                    raise MapError(f"{DOC}:{line}: {folder}'s row names {name}, and there is no src/{name}")
                rule.internal_headers.add(name)
            elif name.rstrip("/") in m.folder_stage:
                rule.internal_folders.add(name.rstrip("/"))
            else:
                raise MapError(f"{DOC}:{line}: {folder}'s row names `{name}` among internal headers: neither a folder nor a folder/header.hpp")
        m.rules[folder] = rule
    for folder in m.folder_stage:
        if folder not in m.rules:
            raise MapError(f"{where}: the map has no row for {folder} (a folder of the stage table)")

    moves_table = find_table(tables, MOVES_TABLE, where, required=False)
    if moves_table:
        for line, cells in moves_table[2]:
            if len(cells) < 2:
                raise MapError(f"{DOC}:{line}: a row of the moves with {len(cells)} cells, 2 expected")
            source = cells[0].strip("`").strip()
            target = re.fullmatch(r"`?src/([A-Za-z0-9_]+)/?`?", cells[1])
            if not source.startswith("src/") or not target or target.group(1) not in m.folder_stage:
                raise MapError(f"{DOC}:{line}: a move is `src/<folder>/<file>` to `src/<folder>/`, a folder of the stage table")
            m.moves[source] = target.group(1)
            m.move_line[source] = line

    check_layers(m)
    return m


def check_layers(m):
    """The folders the map lets include one another go one way: no cycle
    (a shared header is no folder's, and makes none)."""
    edges = {}
    for folder, rule in m.rules.items():
        to = set(rule.internal_folders) | {h.split("/", 1)[0] for h in rule.internal_headers}
        if rule.public_all:
            to |= {m.stage_folder[s] for s in m.owner.values()}
        to |= {m.stage_folder[s] for s in rule.public_stages}
        to |= {m.stage_folder[m.owner[h]] for h in rule.public_headers if h in m.owner}
        to.discard(folder)
        edges[folder] = to
    state = {}

    def visit(folder, path):
        state[folder] = 1
        for nxt in sorted(edges[folder]):
            if state.get(nxt) == 1:
                cycle = path[path.index(nxt):] + [nxt]
                raise MapError(f"{DOC}: the map lets folders include one another in a ring: {ARROW.join(cycle)} "
                               f"(rows at lines {', '.join(str(m.rules[f].line) for f in cycle[:-1])}); layers go one way")
            if state.get(nxt) is None:
                visit(nxt, path + [nxt])
        state[folder] = 2

    for folder in sorted(edges):
        if state.get(folder) is None:
            visit(folder, [folder])


# ---------------------------------------------------------------- the code


def sources(root):
    for top in ("src", os.path.join("include", "chromatag")):
        base = os.path.join(root, top)
        for directory, subdirs, files in os.walk(base):
            subdirs.sort()
            for name in sorted(files):
                if name.endswith(SOURCE_EXTENSIONS):
                    yield os.path.relpath(os.path.join(directory, name), root).replace(os.sep, "/")


def public_name(path):
    """include/chromatag/version.hpp.in -> version.hpp"""
    name = path.split("/", 2)[2]
    return name[:-3] if name.endswith(".in") else name


class Result:
    def __init__(self):
        self.errors = []
        self.notes = []
        self.edges = {}  # (folder, what) -> [file:line]
        self.files = 0
        self.includes = 0


def describe_rule(m, rule):
    return f"its row of the map ({DOC}:{rule.line}) is \"{rule.text}\""


def check(root):
    m = read_map(root)
    r = Result()

    for header in sorted(set(m.owner) | set(m.shared)):
        exists = any(os.path.isfile(os.path.join(root, "include", "chromatag", header + ext)) for ext in ("", ".in"))
        if exists or header in m.generated:
            continue
        if header in m.owner:
            r.errors.append(f"{DOC}: the stage table names {header} as {m.owner[header]}'s, and there is no include/chromatag/{header}")
        else:
            r.notes.append(f"{header} (shared, {DOC}:{m.shared_line[header]}) is not in include/chromatag/ yet")

    src = os.path.join(root, "src")
    if os.path.isdir(src):
        for name in sorted(os.listdir(src)):
            if os.path.isdir(os.path.join(src, name)) and name not in m.rules:
                r.errors.append(f"src/{name}/: a folder with no row in the stage table nor in the map ({DOC})")

    for source, folder in sorted(m.moves.items()):
        dest = f"src/{folder}/{os.path.basename(source)}"
        here = os.path.isfile(os.path.join(root, source))
        there = os.path.isfile(os.path.join(root, dest))
        line = m.move_line[source]
        if here and not there:
            r.notes.append(f"{source} is checked as {folder}'s: it is moving to src/{folder}/ ({DOC}:{line}); "
                           f"once it has, delete that row")
        elif there and not here:
            r.errors.append(f"{DOC}:{line}: {source} has moved to {dest}: delete the row of the move")
        elif here and there:
            r.errors.append(f"{DOC}:{line}: both {source} and {dest} exist: the move is half done")
        else:
            r.errors.append(f"{DOC}:{line}: neither {source} nor {dest} exists: the row of the move names nothing")

    used = set()
    for path in sources(root):
        r.files += 1
        public_file = path.startswith("include/")
        if public_file:
            header = public_name(path)
            if header in m.owner:
                folder = m.stage_folder[m.owner[header]]
                who = f"{header} (a public header of {m.owner[header]})"
            elif header in m.shared:
                folder = None
                who = f"{header} (a shared public header)"
            else:
                r.errors.append(f"{path}: a public header in no row of the stage table nor shared ({DOC})")
                continue
        else:
            folder = m.moves.get(path) or path.split("/")[1]
            if "/" not in path[len("src/"):] or folder not in m.rules:
                if "/" not in path[len("src/"):]:
                    r.errors.append(f"{path}: a file directly in src/, in no stage's folder")
                continue
            who = folder
        rule = m.rules.get(folder) if folder else None

        with open(os.path.join(root, path), encoding="utf-8", errors="replace") as f:
            lines = f.read().split("\n")
        for number, text in enumerate(lines, 1):
            match = INCLUDE_RE.match(text)
            if not match:
                continue
            quoted, angled = match.group(1), match.group(2)
            if angled is not None and not angled.startswith("chromatag/"):
                continue  # a system or outside library's header
            name = quoted if quoted is not None else angled
            r.includes += 1
            at = f"{path}:{number}"

            # What it names: a public header, or an internal one of a folder.
            target = None
            beside = os.path.normpath(os.path.join(os.path.dirname(path), name)).replace(os.sep, "/")
            if quoted is not None and os.path.isfile(os.path.join(root, beside)) and "/" not in name:
                target = beside
            elif name.startswith("chromatag/"):
                target = "include/" + name
            elif name.split("/", 1)[0] in m.rules and "/" in name:
                target = "src/" + name
            if target is None:
                first = name.split("/", 1)[0] if "/" in name else None
                why = (f"`{first}` is no folder of the stage table" if first else "it is neither beside the file nor under a stage's folder")
                r.errors.append(f"{at}: #include \"{name}\" names a header no rule covers: {why} "
                                f"(an outside library's header goes in <...>)")
                continue

            if target.startswith("include/"):
                header = public_name(target)
                if header not in m.owner and header not in m.shared:
                    r.errors.append(f"{at}: #include \"{name}\": {header} is in no row of the stage table nor shared ({DOC})")
                    continue
                if (not os.path.isfile(os.path.join(root, target)) and not os.path.isfile(os.path.join(root, target + ".in"))
                        and header not in m.generated):
                    r.errors.append(f"{at}: #include \"{name}\": there is no {target}")
                    continue
                stage = m.owner.get(header)
                owner_folder = m.stage_folder[stage] if stage else None
                ok = False
                how = None
                if owner_folder is not None and owner_folder == folder:
                    ok, how = True, "own"
                elif header in m.shared and (m.shared[header] is None or (folder in m.shared[header])):
                    ok, how = True, f"shared:{header}"
                elif public_file and folder is None:
                    ok = False  # a shared header includes only other shared headers
                elif rule is not None and rule.public_all:
                    ok, how = True, "public:all"
                elif rule is not None and stage in rule.public_stages:
                    ok, how = True, f"public:{stage}"
                elif rule is not None and header in rule.public_headers:
                    ok, how = True, f"public:{header}"
                if ok:
                    r.edges.setdefault((folder or header, f"public {stage or 'shared'}: {header}"), []).append(at)
                    used.add((folder, how))
                    continue
                what = f"a public header of {stage}" if stage else "a shared public header"
                if folder is None:
                    r.errors.append(f"{at}: {who} may not include \"{name}\" ({what}): a shared public header includes "
                                    f"only other shared public headers and system headers")
                else:
                    sharing = ""
                    if header in m.shared:
                        sharing = f"; {header} is shared with {', '.join(sorted(m.shared[header]))} only ({DOC}:{m.shared_line[header]})"
                    r.errors.append(f"{at}: {folder} may not include \"{name}\" ({what}): {describe_rule(m, rule)}{sharing}")
                continue

            # An internal header: src/<folder>/...
            owner_folder = target.split("/")[1]
            if public_file:
                r.errors.append(f"{at}: {who} includes \"{name}\", an internal header of src/{owner_folder}/: a public "
                                f"header includes only public headers (chromatag/...) and system headers")
                continue
            if not os.path.isfile(os.path.join(root, target)):
                r.errors.append(f"{at}: #include \"{name}\": there is no {target}")
                continue
            inner = target[len("src/"):]
            if owner_folder == folder:
                how = "own"
            elif owner_folder in rule.internal_folders:
                how = f"internal:{owner_folder}"
            elif inner in rule.internal_headers:
                how = f"internal:{inner}"
            else:
                r.errors.append(f"{at}: {folder} may not include \"{name}\" (an internal header of {owner_folder}): "
                                f"{describe_rule(m, rule)}")
                continue
            r.edges.setdefault((folder, f"internal: {inner}"), []).append(at)
            used.add((folder, how))

    # What the map allows and no file uses: the map says more than the code.
    for folder, rule in sorted(m.rules.items()):
        unused = []
        if rule.public_all and (folder, "public:all") not in used:
            unused.append("all public headers")
        unused += [f"{s} (public)" for s in sorted(rule.public_stages) if (folder, f"public:{s}") not in used]
        unused += [f"{h} (public)" for h in sorted(rule.public_headers) if (folder, f"public:{h}") not in used]
        unused += [f"{g} (internal)" for g in sorted(rule.internal_folders) if (folder, f"internal:{g}") not in used]
        unused += [f"{h} (internal)" for h in sorted(rule.internal_headers) if (folder, f"internal:{h}") not in used]
        if unused:
            r.notes.append(f"the map lets {folder} include {', '.join(unused)}, and no file of {folder} does ({DOC}:{rule.line})")
    return r


def run(root, edges=False, out=sys.stdout):
    try:
        r = check(root)
    except MapError as e:
        print(f"include map: cannot read the map: {e}", file=out)
        return 2
    if edges:
        print("edges the code has (folder: what it includes, from where):", file=out)
        for (folder, what), where in sorted(r.edges.items()):
            print(f"  {folder}{ARROW}{what}    [{len(where)}: {', '.join(where[:3])}{', ...' if len(where) > 3 else ''}]", file=out)
    for note in r.notes:
        print(f"note: {note}", file=out)
    for error in r.errors:
        print(f"error: {error}", file=out)
    if r.errors:
        print(f"include map: {len(r.errors)} error(s) in {r.files} files ({DOC}, \"{SECTION}\")", file=out)
        return 1
    print(f"include map: {r.files} files, {r.includes} includes of ours, all as {DOC} says", file=out)
    return 0


# ---------------------------------------------------------------- self-test


FAKE_DOC = """# Architecture

| stage | folder | public header | what it owns |
| --- | --- | --- | --- |
| base | `src/base/` | `base.hpp` | the first stage |
| top | `src/top/` | `top.hpp`, `extra.hpp` | the next stage |
| util | `src/util/` | | helpers |
| app | `src/app/` | | a program |

### Which folder may include which

| folder | public headers of | internal headers |
| --- | --- | --- |
| `base` | \u2014 | `util` |
| `top` | base | `base/detail.hpp`, `util` |
| `util` | \u2014 | \u2014 |
| `app` | all | \u2014 |

| shared header | may be included by |
| --- | --- |
| `version.hpp` | all |
| `soon.hpp` | top, app |
{moves}
## Next
"""

FAKE_TREE = {
    "include/chromatag/base.hpp": '#pragma once\n#include <string>\n#include "chromatag/version.hpp"\n',
    "include/chromatag/top.hpp": '#pragma once\n#include "chromatag/base.hpp"\n',
    "include/chromatag/extra.hpp": '#pragma once\n#include "chromatag/top.hpp"\n',
    "include/chromatag/version.hpp.in": "#pragma once\n",
    "src/base/base.cpp": '#include "chromatag/base.hpp"\n#include "base/detail.hpp"\n#include "util/text.hpp"\n',
    "src/base/detail.hpp": "#pragma once\n",
    "src/top/top.cpp": '#include "chromatag/top.hpp"\n#include "chromatag/base.hpp"\n#include "base/detail.hpp"\n#include "util/text.hpp"\n',
    "src/util/text.hpp": "#pragma once\n#include <string>\n",
    "src/app/main.cpp": '#include "chromatag/top.hpp"\n#include "chromatag/extra.hpp"\n#include "local.hpp"\n',
    "src/app/local.hpp": "#pragma once\n",
}


def fake_tree(base, doc_moves="", edits=None, doc_edit=None):
    files = dict(FAKE_TREE)
    files[DOC] = FAKE_DOC.replace("{moves}", doc_moves)
    if doc_edit:
        files[DOC] = doc_edit(files[DOC])
    for path, text in (edits or {}).items():
        if text is None:
            files.pop(path, None)
        else:
            files[path] = text
    for path, text in files.items():
        full = os.path.join(base, path)
        os.makedirs(os.path.dirname(full), exist_ok=True)
        with open(full, "w", encoding="utf-8") as f:
            f.write(text)


MOVE = "\n| file | moving to |\n| --- | --- |\n| `src/base/late.cpp` | `src/top/` |\n"

# (what the case shows, tree edits, moves table, doc edit, exit code, what the output must say)
CASES = [
    ("a tree as its map says passes", {}, "", None, 0,
     ["include map: ", "all as docs/architecture.md says", "note: soon.hpp (shared"]),
    ("a stage including a later stage's public header fails, naming file, line and rule",
     {"src/base/base.cpp": '#include "chromatag/base.hpp"\n\n#include "chromatag/top.hpp"\n'}, "", None, 1,
     ['error: src/base/base.cpp:3: base may not include "chromatag/top.hpp" (a public header of top): '
      'its row of the map (docs/architecture.md:14) is "base \u2500\u2500> public: \u2014; internal: util"']),
    ("another folder's internal header the row does not name fails",
     {"src/app/main.cpp": '#include "chromatag/top.hpp"\n#include "base/detail.hpp"\n'}, "", None, 1,
     ['error: src/app/main.cpp:2: app may not include "base/detail.hpp" (an internal header of base): '
      'its row of the map (docs/architecture.md:17)']),
    ("a public header including an internal one fails",
     {"include/chromatag/top.hpp": '#pragma once\n#include "util/text.hpp"\n'}, "", None, 1,
     ['error: include/chromatag/top.hpp:2: top.hpp (a public header of top) includes "util/text.hpp", an internal '
      'header of src/util/: a public header includes only public headers']),
    ("a public header in no row fails, where it is and where it is included",
     {"include/chromatag/stray.hpp": "#pragma once\n",
      "src/app/main.cpp": '#include "chromatag/stray.hpp"\n'}, "", None, 1,
     ["error: include/chromatag/stray.hpp: a public header in no row of the stage table nor shared",
      'error: src/app/main.cpp:1: #include "chromatag/stray.hpp": stray.hpp is in no row of the stage table nor shared']),
    ("an include of a folder that is no stage fails",
     {"src/top/top.cpp": '#include "chromatag/top.hpp"\n#include "nowhere/thing.hpp"\n'}, "", None, 1,
     ['error: src/top/top.cpp:2: #include "nowhere/thing.hpp" names a header no rule covers: `nowhere` is no folder of the stage table']),
    ("a folder under src/ with no row fails",
     {"src/extra/x.cpp": '#include "chromatag/base.hpp"\n'}, "", None, 1,
     ["error: src/extra/: a folder with no row in the stage table nor in the map"]),
    ("a shared header outside the folders it is shared with fails",
     {"include/chromatag/soon.hpp": "#pragma once\n",
      "src/base/base.cpp": '#include "chromatag/soon.hpp"\n'}, "", None, 1,
     ['error: src/base/base.cpp:1: base may not include "chromatag/soon.hpp" (a shared public header)',
      "soon.hpp is shared with app, top only"]),
    ("a file being moved is checked as its new folder's, and the note says so",
     {"src/base/late.cpp": '#include "chromatag/top.hpp"\n#include "chromatag/base.hpp"\n'}, MOVE, None, 0,
     ["note: src/base/late.cpp is checked as top's: it is moving to src/top/", "once it has, delete that row"]),
    ("a file being moved still breaks its new folder's rule",
     {"src/base/late.cpp": '#include "chromatag/top.hpp"\n#include "app/local.hpp"\n'}, MOVE, None, 1,
     ['error: src/base/late.cpp:2: top may not include "app/local.hpp" (an internal header of app)']),
    ("a move that has happened fails until its row goes",
     {"src/top/late.cpp": '#include "chromatag/top.hpp"\n'}, MOVE, None, 1,
     ["src/base/late.cpp has moved to src/top/late.cpp: delete the row of the move"]),
    ("a map without its table cannot be read",
     {}, "", lambda d: d.replace("| folder | public headers of | internal headers |", "| folder | may include |"), 2,
     ["include map: cannot read the map: docs/architecture.md:10 (\"Which folder may include which\"): no table headed "
      "| folder | public headers of | internal headers |"]),
    ("a map naming a stage that does not exist cannot be read",
     {}, "", lambda d: d.replace("| `top` | base |", "| `top` | base, bottom |"), 2,
     ["cannot read the map: docs/architecture.md:15: top's row names `bottom` among public headers: no stage of that name"]),
    ("a map whose folders include one another in a ring cannot be read",
     {}, "", lambda d: d.replace("| `base` | \u2014 |", "| `base` | top |"), 2,
     ["the map lets folders include one another in a ring: base \u2500\u2500> top \u2500\u2500> base"]),
    ("a map without its section cannot be read",
     {}, "", lambda d: d.replace("### Which folder may include which", "### Includes"), 2,
     ['cannot read the map: docs/architecture.md: no section headed "Which folder may include which"']),
]


class Capture:
    def __init__(self):
        self.text = ""

    def write(self, s):
        self.text += s


def self_test():
    failed = 0
    for title, edits, moves, doc_edit, code, expected in CASES:
        with tempfile.TemporaryDirectory(prefix="include_map_") as base:
            fake_tree(base, moves, edits, doc_edit)
            out = Capture()
            got = run(base, out=out)
        missing = [e for e in expected if e not in out.text]
        if got != code or missing:
            failed += 1
            print(f"FAIL: {title}: exit {got} (expected {code})", file=sys.stderr)
            for e in missing:
                print(f"  missing from the output: {e}", file=sys.stderr)
            print("  output:\n    " + out.text.replace("\n", "\n    "), file=sys.stderr)
        else:
            print(f"ok: {title}")
    if failed:
        print(f"include map self-test: {failed} of {len(CASES)} cases failed", file=sys.stderr)
        return 1
    print(f"include map self-test: {len(CASES)} cases, the check fails where it must")
    return 0


def main(argv):
    args = argv[1:]
    if args == ["--self-test"]:
        return self_test()
    edges = "--edges" in args
    args = [a for a in args if a != "--edges"]
    if len(args) != 1:
        print(__doc__.strip().split("\n\n")[1], file=sys.stderr)
        return 2
    return run(args[0], edges=edges)


if __name__ == "__main__":
    sys.exit(main(sys.argv))
