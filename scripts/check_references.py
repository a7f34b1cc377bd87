#!/usr/bin/env python3
"""Checks that every cross-reference of the sources and documents resolves (run by CTest, label `docs`):

1. every mention of docs/theory.md in src/, include/, tests/, benchmarks/, scripts/, examples/ and the
   documents (README.md, docs/*.md) names a section by its number, "docs/theory.md §13.4" (also
   "theory.md §2", "§§ 4.2, 4.3"), and that section exists: a heading "## 13." or "### 13.4" of
   docs/theory.md. A section named by words ("docs/theory.md, basin hopping") is an error: it cannot be
   checked and goes stale when a heading changes;
2. inside docs/theory.md, every "§N" or "§N.M" names one of its own headings;
3. every relative link of a Markdown document, [text](path) or [text](path#anchor), names an existing
   file, and an anchor into a Markdown file names one of its headings (GitHub's anchor rule).

Prints every broken reference with its file and line and exits 1 if there is one.
"""
import os
import re
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
THEORY = "docs/theory.md"
SOURCE_DIRS = ["src", "include", "tests", "benchmarks", "scripts", "examples", "cmake"]
SOURCE_EXT = (".cpp", ".hpp", ".h", ".py", ".sh", ".cmake", ".txt", ".toml")
SECTION = r"(\d+(?:\.\d+)*)"
# After "theory.md": the section numbers ("§13.4", "§§ 4.2, 4.3", "sec. 13.4", "14.1"), a section named by
# words (", basin hopping"), or nothing (a plain mention of the manual).
MENTION = re.compile(r"theory\.md")
NUMBERS = re.compile(r"^[),:]?\s*(?:§§?\s*|sec\.\s*|sections?\s+)?(?P<list>" + SECTION +
                     r"(?:\s*(?:,|and|to|–|-)\s*§?\s*" + SECTION + r")*)")
NAMED = re.compile(r"^,\s+(?!§)[a-z]")
# A "§N" of another document, as theory.md cites them: after a year or a standard's number ("Rasmussen &
# Williams 2006, §5.4", "EN 1993-1-1 §3.2.6", "Part 1-1* (§3.2.6").
CITED = re.compile(r"\d+(?:[-:]\d+)*\*?,?\s*\(?$")


def theory_sections():
    sections = set()
    with open(os.path.join(ROOT, THEORY), encoding="utf-8") as f:
        for line in f:
            m = re.match(r"^#{2,4}\s+" + SECTION + r"\.?\s", line)
            if m:
                sections.add(m.group(1))
    return sections


def anchors(path):
    """GitHub-style anchors of the headings of a Markdown file."""
    out = set()
    with open(path, encoding="utf-8") as f:
        for line in f:
            m = re.match(r"^#{1,6}\s+(.*?)\s*#*\s*$", line)
            if m:
                a = re.sub(r"[^\w\- ]", "", m.group(1).lower()).replace(" ", "-")
                out.add(a)
    return out


def source_files():
    for top in SOURCE_DIRS:
        for d, _, names in os.walk(os.path.join(ROOT, top)):
            for n in names:
                if n.endswith(SOURCE_EXT) or n == "CMakeLists.txt":
                    yield os.path.join(d, n)
    yield os.path.join(ROOT, "CMakeLists.txt")


def documents():
    yield os.path.join(ROOT, "README.md")
    for n in sorted(os.listdir(os.path.join(ROOT, "docs"))):
        if n.endswith(".md"):
            yield os.path.join(ROOT, "docs", n)


def main():
    sections = theory_sections()
    problems = []
    this = os.path.abspath(__file__)

    def check_mentions(path, text):
        if path.endswith(THEORY):
            return
        for m in MENTION.finditer(text):
            line = text.count("\n", 0, m.start()) + 1
            # The text after the mention, a comment continued on the next line joined to it.
            after = re.sub(r"\n\s*(?://+|#+|\*)?\s*", " ", text[m.end():m.end() + 120])
            where = f"{os.path.relpath(path, ROOT)}:{line}"
            n = NUMBERS.match(after)
            if n:
                for s in re.findall(SECTION, n.group("list")):
                    if s not in sections:
                        problems.append(f"{where}: docs/theory.md §{s} does not exist (no such heading)")
            elif NAMED.match(after):
                problems.append(f"{where}: 'theory.md{after[:40]}' names a section by words: give its number, "
                                "docs/theory.md §N")

    for path in source_files():
        if os.path.abspath(path) == this:
            continue
        with open(path, encoding="utf-8", errors="replace") as f:
            check_mentions(path, f.read())
    for path in documents():
        with open(path, encoding="utf-8") as f:
            text = f.read()
        check_mentions(path, text)
        if path.endswith(THEORY):
            for m in re.finditer(r"§\s?" + SECTION, text):
                if CITED.search(text[max(0, m.start() - 30):m.start()]):
                    continue
                if m.group(1) not in sections:
                    line = text.count("\n", 0, m.start()) + 1
                    problems.append(f"{THEORY}:{line}: §{m.group(1)} is not a section of the manual")
        for m in re.finditer(r"\[[^\]]*\]\(([^)\s]+)\)", text):
            target = m.group(1)
            if re.match(r"^[a-z]+:", target):
                continue  # a URL
            line = text.count("\n", 0, m.start()) + 1
            file_part, _, anchor = target.partition("#")
            dest = os.path.normpath(os.path.join(os.path.dirname(path), file_part)) if file_part else path
            if not os.path.exists(dest):
                problems.append(f"{os.path.relpath(path, ROOT)}:{line}: link to {target}: no such file")
            elif anchor and dest.endswith(".md") and anchor not in anchors(dest):
                problems.append(f"{os.path.relpath(path, ROOT)}:{line}: link to {target}: no such heading")

    for p in problems:
        print(p)
    if problems:
        print(f"check_references: {len(problems)} broken reference(s)")
        return 1
    print(f"check_references: every reference to {THEORY} ({len(sections)} sections) and every link resolves")
    return 0


if __name__ == "__main__":
    sys.exit(main())
