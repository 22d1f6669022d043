#!/usr/bin/env python3
"""The repository stands alone: every document a file cites is in docs/, and every cited section exists.

Usage: check_citations.py SOURCE_DIR

Checks every file git knows of (tracked, or new and not ignored), text files only:
  * nothing cites the shared folder outside the repository (../shared, shared/docs);
  * outside docs/, the project's documents are cited by their path in the repository
    (docs/physics.md, not a bare physics.md), and every cited docs/ path exists;
  * every section cited by number, `docs/physics.md 2.4` or `docs/mr-sequence.md 3`, and every
    `hazard N`, is a heading of that file (hazards are the headings `11.N Hazard N` of
    docs/physics.md);
  * every practice cited, `docs/style.md practice 4`, is a numbered practice there;
  * every section cited by name, `docs/mr-sequence.md, "Grid"`, is a heading of that file;
  * the relative links of the Markdown files in docs/ point at files that exist.
Prints one line per problem, `file:line: what`, and exits 1 if there is any.
"""
import os
import re
import subprocess
import sys

SHARED = re.compile(r"(\.\./|/work/)" + r"shared\b|shared/" + "(docs|seed)")
BARE_DOC = re.compile(r"(?<![\w/.-])(physics|mr-sequence|design|style|frame1-notes)\.md\b", re.IGNORECASE)
DOC_PATH = re.compile(r"(?<![\w/.-])docs/[A-Za-z0-9_./-]*[A-Za-z0-9_]")
NUMBERS = r"(\d+(?:\.\d+)?(?:\s*(?:-|,|and)\s*\d+(?:\.\d+)?)*)"
NUMBERED = re.compile(r"docs/(physics|mr-sequence)\.md,?\s*(?:sections?\s+)?" + NUMBERS)
NAMED = re.compile(r'docs/([\w-]+\.md)((?:,?\s*"[^"\n]+")+)')
PRACTICE = re.compile(r"docs/style\.md,?\s*practices?\s+" + NUMBERS)
HAZARD = re.compile(r"\b[Hh]azards?\s+(\d+(?:\s*(?:-|,|and)\s*\d+)*)")
HEADING = re.compile(r"^#{1,4}\s+(.*)$")
LINK = re.compile(r"\]\(([^)#\s]+)(?:#[^)]*)?\)")
SELF = "tests/docs/check_citations.py"


def repository_files(src):
    out = subprocess.run(["git", "-C", src, "ls-files", "--cached", "--others", "--exclude-standard"],
                         capture_output=True, text=True, check=True).stdout
    return sorted(set(out.split()))


def read_text(path):
    try:
        with open(path, encoding="utf-8") as f:
            text = f.read()
    except (UnicodeDecodeError, OSError):
        return None
    return None if "\0" in text else text


def headings(path):
    text = read_text(path) or ""
    return [m.group(1).strip() for m in map(HEADING.match, text.splitlines()) if m]


def numbers_in(text):
    """'2.1 - 2.4, 5' -> ['2.1', '2.4', '5']; '1-3' -> ['1', '2', '3'] for whole numbers."""
    out = []
    for part in re.split(r"\s*(?:,|and)\s*", text):
        ends = [e.strip() for e in part.split("-")]
        if len(ends) == 2 and ends[0].isdigit() and ends[1].isdigit():
            out += [str(n) for n in range(int(ends[0]), int(ends[1]) + 1)]
        else:
            out += [e for e in ends if e]
    return out


def main(src):
    problems = []
    section_numbers = {}
    for doc in ("physics", "mr-sequence"):
        numbers = set()
        for h in headings(os.path.join(src, "docs", doc + ".md")):
            m = re.match(r"(\d+(?:\.\d+)?)[.\s]", h + " ")
            if m:
                numbers.add(m.group(1))
        section_numbers[doc] = numbers
    hazards = set()
    for h in headings(os.path.join(src, "docs", "physics.md")):
        m = re.match(r"11\.(\d+) Hazard (\d+):", h)
        if m and m.group(1) == m.group(2):
            hazards.add(m.group(1))

    style = read_text(os.path.join(src, "docs", "style.md")) or ""
    practices = set(re.findall(r"^(\d+)\. ", style, re.MULTILINE))

    for name in repository_files(src):
        if name == SELF:
            continue
        text = read_text(os.path.join(src, name))
        if text is None:
            continue
        in_docs = name.startswith("docs/")
        for lineno, line in enumerate(text.splitlines(), 1):
            where = f"{name}:{lineno}"
            if SHARED.search(line):
                problems.append(f"{where}: cites the shared folder outside the repository")
            if not in_docs:
                for m in BARE_DOC.finditer(line):
                    if line[max(0, m.start() - 5):m.start()] != "docs/":
                        problems.append(f"{where}: cites {m.group(0)} without its path (docs/...)")
            for m in DOC_PATH.finditer(line):
                if not os.path.exists(os.path.join(src, m.group(0))):
                    problems.append(f"{where}: cites {m.group(0)}, which does not exist")
            for m in NUMBERED.finditer(line):
                for n in numbers_in(m.group(2)):
                    if n not in section_numbers[m.group(1)]:
                        problems.append(f"{where}: cites docs/{m.group(1)}.md {n}, which has no such section")
            for m in PRACTICE.finditer(line):
                for n in numbers_in(m.group(1)):
                    if n not in practices:
                        problems.append(f"{where}: cites docs/style.md practice {n}, which has no such practice")
            for m in NAMED.finditer(line):
                titles = headings(os.path.join(src, "docs", m.group(1)))
                for title in re.findall(r'"([^"\n]+)"', m.group(2)):
                    if not any(title in h for h in titles):
                        problems.append(f'{where}: cites docs/{m.group(1)}, "{title}", which has no such heading')
            if not in_docs:
                for m in HAZARD.finditer(line):
                    for n in numbers_in(m.group(1)):
                        if n not in hazards:
                            problems.append(f"{where}: cites hazard {n}, which docs/physics.md 11 does not list")
            if in_docs and name.endswith(".md"):
                for m in LINK.finditer(line):
                    target = m.group(1)
                    if "://" in target:
                        continue
                    if not os.path.exists(os.path.normpath(os.path.join(src, os.path.dirname(name), target))):
                        problems.append(f"{where}: links to {target}, which does not exist")
    for p in problems:
        print(p)
    if problems:
        print(f"{len(problems)} citation problem(s)")
        return 1
    print(f"citations ok: {len(section_numbers['physics'])} sections and {len(hazards)} hazards in docs/physics.md, "
          f"{len(section_numbers['mr-sequence'])} sections in docs/mr-sequence.md")
    return 0


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    sys.exit(main(sys.argv[1]))
