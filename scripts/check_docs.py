#!/usr/bin/env python3
"""Checks that what the READMEs point at exists (python3 standard library only).

usage: check_docs.py [REPO_ROOT]     (default: the folder above this script)
       check_docs.py --self-test       (plants broken links, anchors, citations, paths in a scratch tree)

Reads README.md and every README.md below it (cases/, models/, couplings/, src/, ...; hidden
folders, build*/, out/ and runs/ are skipped) and checks:

 (a) every relative link, [text](target), [id]: target, <a href>, <img src>, outside code: the target
     resolves from the README's folder (a file or a folder), and a #anchor names a heading of the
     target markdown file (GitHub's heading ids: lower case, punctuation dropped, spaces to '-',
     repeats suffixed -1, -2, ...) or an explicit <a name/id>;
 (b) every gtest citation `Suite.Name` in backticks names a TEST / TEST_F / TEST_P / TYPED_TEST /
     TYPED_TEST_P defined in tests/. Instantiation prefixes and type/value indices are stripped
     (`Prefix/Suite/0.Name/1` -> Suite.Name), `*`/`?` are matched as ctest/gtest patterns,
     a trailing `…` or `...` is a prefix; a citation that cannot be checked (brackets,
     alternatives) is skipped. Outside backticks a Suite.Name is checked only when Suite is a
     suite of tests/ (so prose like "Table 3.4" is left alone);
 (c) every repository path in backticks that starts with a top-level folder of the repository
     (`cases/harness/hybrid_case.h`) exists, as given or with an extension added
     (`cases/studies/case_runner`); placeholders (NAME, NNN, DIR, *, <...>) are skipped.

Prints "FILE:LINE: what is wrong" for each problem and exits 1 if there is one, else prints a
one-line summary and exits 0.
"""
import difflib
import fnmatch
import glob
import os
import re
import sys
import unicodedata
import urllib.parse

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))  # set by check()
SKIP_DIRS = {"out", "runs", "node_modules", "__pycache__"}


def readmes():
    found = []
    for folder, dirs, files in os.walk(ROOT):
        dirs[:] = sorted(d for d in dirs
                         if not d.startswith(".") and not d.startswith("build") and d not in SKIP_DIRS
                         and not os.path.exists(os.path.join(folder, d, "CMakeCache.txt")))
        if "README.md" in files:
            found.append(os.path.join(folder, "README.md"))
    return sorted(found)


FENCE = re.compile(r"^\s{0,3}(`{3,}|~{3,})")


def prose_lines(text):
    """(line number, line) outside fenced code blocks."""
    fence = None
    for number, line in enumerate(text.split("\n"), 1):
        m = FENCE.match(line)
        if fence is None and m:
            fence = m.group(1)[0] * len(m.group(1))
            continue
        if fence is not None:
            if m and m.group(1).startswith(fence):
                fence = None
            continue
        yield number, line


CODE_SPAN = re.compile(r"(?<!`)(`+)(?!`)(.+?)(?<!`)\1(?!`)", re.DOTALL)


def paragraphs(text):
    """Per paragraph outside fenced code (a code span does not cross a blank line; a table row is
    a paragraph of its own): its lines
    [(number, line with code spans blanked)] and its code spans [(number, content)], a span that
    runs over a line break joined with a space and numbered by the line it starts on."""
    block = []

    def flush():
        if not block:
            return None
        joined = "\n".join(line for _, line in block)
        starts, at = [], 0
        for number, line in block:
            starts.append((at, number))
            at += len(line) + 1
        spans = []
        for m in CODE_SPAN.finditer(joined):
            number = [n for a, n in starts if a <= m.start()][-1]
            spans.append((number, " ".join(m.group(2).split())))
        blanked = CODE_SPAN.sub(lambda m: re.sub(r"[^\n]", " ", m.group(0)), joined).split("\n")
        return [(number, blanked[i]) for i, (number, _) in enumerate(block)], spans

    previous = 0
    for number, line in prose_lines(text):
        table_row = line.lstrip().startswith("|")  # GFM parses each table cell on its own
        if (not line.strip() or number != previous + 1 or table_row) and block:
            yield flush()
            block = []
        if line.strip():
            block.append((number, line))
        if table_row:
            yield flush()
            block = []
        previous = number
    if block:
        yield flush()


# --- (a) links and anchors ------------------------------------------------------------------
def slug(heading):
    """GitHub's heading id (github-slugger): the rendered text, lower case, keeping letters,
    marks, digits, connector punctuation ('_'), spaces and '-'; spaces become '-'."""
    text = re.sub(r"!?\[([^\]]*)\]\([^)]*\)", r"\1", heading)  # a link renders as its text
    text = re.sub(r"<[^>]+>", "", text)  # inline HTML tags
    text = text.replace("`", "").strip().lower()
    keep = []
    for ch in text:
        cat = unicodedata.category(ch)
        if ch in " -" or cat[0] in "LMN" or cat == "Pc":
            keep.append(ch)
    return "".join(keep).replace(" ", "-")


_anchor_cache = {}


def anchors(path):
    if path in _anchor_cache:
        return _anchor_cache[path]
    with open(path, encoding="utf-8") as f:
        text = f.read()
    ids, seen = set(), {}
    previous = None
    for _, line in prose_lines(text):
        heading = None
        m = re.match(r"^\s{0,3}#{1,6}\s+(.*?)\s*#*\s*$", line)
        if m:
            heading = m.group(1)
        elif previous is not None and previous.strip() and re.match(r"^\s{0,3}(=+|-+)\s*$", line) \
                and not previous.lstrip().startswith(("|", "-", "*", ">")):
            heading = previous.strip()
        if heading is not None:
            base = slug(heading)
            n = seen.get(base, 0)
            ids.add(base if n == 0 else f"{base}-{n}")
            seen[base] = n + 1
        for m in re.finditer(r"<a\s+[^>]*(?:name|id)\s*=\s*\"([^\"]+)\"", line):
            ids.add(m.group(1))
        previous = line
    _anchor_cache[path] = ids
    return ids


INLINE_LINK = re.compile(r"!?\[(?:[^\[\]]|\[[^\[\]]*\])*\]\(\s*<?([^)\s>]*)>?(?:\s+(?:\"[^\"]*\"|'[^']*'))?\s*\)")
HTML_LINK = re.compile(r"<(?:a|img)\s[^>]*?(?:href|src)\s*=\s*\"([^\"]*)\"", re.IGNORECASE)
REF_DEF = re.compile(r"^\s{0,3}\[[^\]]+\]:\s*<?(\S+?)>?(?:\s+.*)?$")
SCHEME = re.compile(r"^[A-Za-z][A-Za-z0-9+.-]*:|^//")


def check_link(readme, number, target, problems):
    if not target or SCHEME.match(target):
        return
    path_part, _, anchor = target.partition("#")
    path_part = urllib.parse.unquote(path_part)
    here = os.path.dirname(readme)
    resolved = readme if path_part == "" else os.path.normpath(os.path.join(here, path_part))
    where = f"{os.path.relpath(readme, ROOT)}:{number}"
    if path_part.startswith("/"):
        problems.append(f"{where}: link '{target}' is absolute (a repository link is relative to the README's folder)")
        return
    if not os.path.exists(resolved):
        problems.append(f"{where}: link '{target}': {os.path.relpath(resolved, ROOT)} does not exist")
        return
    if anchor and resolved.endswith(".md") and os.path.isfile(resolved):
        anchor = urllib.parse.unquote(anchor)
        ids = anchors(resolved)
        if anchor not in ids:
            close = difflib.get_close_matches(anchor, sorted(ids), n=1)
            hint = f" (closest heading id: #{close[0]})" if close else ""
            problems.append(f"{where}: link '{target}': no heading #{anchor} in "
                            f"{os.path.relpath(resolved, ROOT)}{hint}")


# --- (b) test citations ---------------------------------------------------------------------
TEST_DEF = re.compile(r"^[ \t]*(?:TEST|TEST_F|TEST_P|TYPED_TEST|TYPED_TEST_P)\s*\(\s*(\w+)\s*,\s*(\w+)\s*\)",
                      re.MULTILINE)


def defined_tests():
    tests = {}
    for folder, dirs, files in os.walk(os.path.join(ROOT, "tests")):
        dirs[:] = [d for d in dirs if not d.startswith(".")]
        for name in files:
            if name.endswith((".cpp", ".cc", ".cxx", ".h", ".hpp")):
                with open(os.path.join(folder, name), encoding="utf-8", errors="replace") as f:
                    for suite, test in TEST_DEF.findall(f.read()):
                        tests.setdefault(suite, set()).add(strip_disabled(test))
    return tests


def strip_disabled(name):
    return name[len("DISABLED_"):] if name.startswith("DISABLED_") else name


# Prefix/Suite/0.Name/1 with optional prefix, type/value index and a trailing ellipsis.
CITATION = re.compile(r"^(?:(?P<prefix>[A-Za-z]\w*)/)?(?P<suite>[A-Za-z*?][\w*?]*)(?:/(?:\d+|\*))?"
                      r"\.(?P<name>[\w*?]+)(?:/(?:\w+|\*))?(?P<more>…|\.\.\.)?$")
LOOKS_LIKE_CITATION = re.compile(r"^[\w/*?]+\.[\w*?\[\]|/]+(?:…|\.\.\.)?$")
PROSE_CITATION = re.compile(r"(?<![\w/.])([A-Z]\w*)(?:/\d+)?\.([A-Z]\w*)(…|\.\.\.)?")


def is_test_shaped(text):
    """Suite.Name with an upper-case (or wildcard) start on both sides: `summary.json`,
    `StateImpl.h`, `OUT/validation.md` are files, not tests."""
    if not LOOKS_LIKE_CITATION.match(text):
        return False
    before, _, after = text.partition(".")
    suite = [c for c in before.split("/") if c and not c.isdigit() and c != "*"]
    return bool(suite) and suite[-1][0] in "ABCDEFGHIJKLMNOPQRSTUVWXYZ*?" and after[0] in "ABCDEFGHIJKLMNOPQRSTUVWXYZ*?"


def check_citation(where, text, tests, problems, strict=True):
    m = CITATION.match(text)
    if not m:
        return "skipped"  # alternatives, brackets: cannot be checked
    suite, name, prefix_match = m.group("suite"), strip_disabled(m.group("name")), bool(m.group("more"))
    suites = [s for s in tests if fnmatch.fnmatchcase(s, suite)]
    if not suites:
        if strict:
            close = difflib.get_close_matches(suite, sorted(tests), n=1)
            hint = f" (closest suite: {close[0]})" if close else ""
            problems.append(f"{where}: test `{text}`: no test suite {suite} in tests/{hint}")
        return "bad"
    pattern = name + "*" if prefix_match else name
    if any(fnmatch.fnmatchcase(t, pattern) for s in suites for t in tests[s]):
        return "ok"
    close = difflib.get_close_matches(name, sorted(t for s in suites for t in tests[s]), n=1)
    hint = f" (closest: {suites[0]}.{close[0]})" if close else ""
    problems.append(f"{where}: test `{text}`: no test {suite}.{name}{'…' if prefix_match else ''} in tests/{hint}")
    return "bad"


# --- (c) repository paths in backticks ------------------------------------------------------
def top_level_folders():
    return {d for d in os.listdir(ROOT)
            if os.path.isdir(os.path.join(ROOT, d)) and not d.startswith(".") and not d.startswith("build")
            and d not in SKIP_DIRS} | {".ci"}


PLACEHOLDER = re.compile(r"[*?<>{}$]|\bNAME\b|NNN|\bDIR\b|\bOUT\b|\bX\b|\bN\b")


def check_path(where, text, tops, problems):
    token = text.split()[0] if text.split() else ""
    if token != text or "/" not in token or token.split("/")[0] not in tops or PLACEHOLDER.search(token):
        return False
    token = token.rstrip(".,;:")
    full = os.path.join(ROOT, token)
    # `cases/studies/case_runner` names the .h/.cpp pair, `tests/ballistic/test_validate` a test
    # source: a path without its extension is there when a file with one is.
    if not os.path.exists(full) and not glob.glob(glob.escape(full) + ".*"):
        problems.append(f"{where}: path `{token}` does not exist in the repository")
    return True


def check(root):
    """The problems of the tree at `root` (a list of "FILE:LINE: what" lines) and the counts."""
    global ROOT
    ROOT = os.path.abspath(root)
    _anchor_cache.clear()
    problems = []
    tests = defined_tests()
    tops = top_level_folders()
    counts = {"readmes": 0, "links": 0, "citations": 0, "skipped": 0, "paths": 0}
    for readme in readmes():
        counts["readmes"] += 1
        with open(readme, encoding="utf-8") as f:
            text = f.read()
        rel = os.path.relpath(readme, ROOT)
        for lines, spans in paragraphs(text):
            for number, prose in lines:
                where = f"{rel}:{number}"
                m = REF_DEF.match(prose)
                targets = [m.group(1)] if m else []
                targets += INLINE_LINK.findall(prose) + HTML_LINK.findall(prose)
                for target in targets:
                    counts["links"] += 1
                    check_link(readme, number, target, problems)
                for suite, name, more in PROSE_CITATION.findall(prose):
                    if suite in tests:
                        counts["citations"] += 1
                        check_citation(where, f"{suite}.{name}{more}", tests, problems, strict=False)
            for number, span in spans:
                where = f"{rel}:{number}"
                if is_test_shaped(span):
                    result = check_citation(where, span, tests, problems)
                    counts["skipped" if result == "skipped" else "citations"] += 1
                elif check_path(where, span, tops, problems):
                    counts["paths"] += 1
    return problems, counts


SELF_TEST_README = """# Top

## Sled case (`sled`)

[ok file](sub/README.md) [ok anchor](#sled-case-sled) [ok there](sub/README.md#a-b) [ok dir](sub)
[ok url](https://example.org/x.md) `[not a link](nowhere.md)` <img src="sub/README.md">
[bad file](sub/none.md) [bad anchor](#nope) [bad there](sub/README.md#zz) <a href="gone.md">x</a>
`Plain.Test` `Plain.DISABLED_Off` `Rib/0.Typed` `Ribs2To10/Param.Value/3` `Param.*` `Plain.Te…`
`Plain.Missing` `NoSuite.Test` `Plain.Miss*` and in prose Plain.Absent, `A.Tes[t]` skipped
`sub/README.md` `tests/t` `sub/missing.h` `summary.json` `sub/NAME.csv` and a span over a line
break, `Plain.Test --x
y`, `Plain.Broken`

```sh
[fenced](not_checked.md) `Plain.NotChecked`
```
"""
SELF_TEST_EXPECTED = [
    "README.md:7: link 'sub/none.md': sub/none.md does not exist",
    "README.md:7: link '#nope': no heading #nope in README.md",
    "README.md:7: link 'sub/README.md#zz': no heading #zz in sub/README.md",
    "README.md:7: link 'gone.md': gone.md does not exist",
    "README.md:9: test `Plain.Missing`: no test Plain.Missing in tests/",
    "README.md:9: test `NoSuite.Test`: no test suite NoSuite in tests/",
    "README.md:9: test `Plain.Miss*`: no test Plain.Miss* in tests/",
    "README.md:9: test `Plain.Absent`: no test Plain.Absent in tests/",
    "README.md:10: path `sub/missing.h` does not exist in the repository",
    "README.md:12: test `Plain.Broken`: no test Plain.Broken in tests/",
]


def self_test():
    """Plants good and broken links, anchors, citations and paths in a scratch tree and checks
    that exactly the broken ones are reported."""
    import tempfile
    with tempfile.TemporaryDirectory() as root:
        os.makedirs(os.path.join(root, "sub"))
        os.makedirs(os.path.join(root, "tests"))
        os.makedirs(os.path.join(root, "build", "sub"))
        with open(os.path.join(root, "README.md"), "w", encoding="utf-8") as f:
            f.write(SELF_TEST_README)
        with open(os.path.join(root, "sub", "README.md"), "w", encoding="utf-8") as f:
            f.write("A b\n===\n\n[up](../README.md#top)\n")
        with open(os.path.join(root, "build", "sub", "README.md"), "w", encoding="utf-8") as f:
            f.write("[skipped: a build folder](nowhere.md)\n")
        with open(os.path.join(root, "tests", "t.cpp"), "w", encoding="utf-8") as f:
            f.write("TEST(Plain, Test) {}\nTEST(Plain,\n     DISABLED_Off) {}\nTYPED_TEST(Rib, Typed) {}\n"
                    "TEST_P(Param, Value) {}\n// TEST(Plain, Missing) commented out\n")
        problems, _ = check(root)
    missing = [p for p in SELF_TEST_EXPECTED if p not in problems]
    extra = [p for p in problems if p not in SELF_TEST_EXPECTED]
    for p in missing:
        print(f"self-test: not reported: {p}")
    for p in extra:
        print(f"self-test: reported wrongly: {p}")
    print(f"check_docs self-test: {len(SELF_TEST_EXPECTED) - len(missing)}/{len(SELF_TEST_EXPECTED)} planted "
          f"problems found, {len(extra)} false report(s)")
    return 1 if missing or extra else 0


def main(argv):
    if argv[1:] == ["--self-test"]:
        return self_test()
    if len(argv) > 2 or (len(argv) == 2 and argv[1].startswith("-")):
        print(__doc__, file=sys.stderr)
        return 2
    problems, counts = check(argv[1] if len(argv) > 1 else ROOT)
    for p in problems:
        print(p)
    summary = (f"check_docs: {counts['readmes']} READMEs, {counts['links']} links, {counts['citations']} test "
               f"citations ({counts['skipped']} not checkable, skipped), {counts['paths']} paths: ")
    print(summary + (f"{len(problems)} problem(s)" if problems else "all resolve"),
          file=sys.stderr if problems else sys.stdout)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
