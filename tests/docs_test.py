#!/usr/bin/env python3
"""Checks of the documentation, each named on the command line:
  links ROOT       every relative link of README.md and of the pages under docs/ points to a
                   file or folder that exists (fails naming each page, line and link);
  reachable ROOT   every page of docs/ and every README.md under docs/results (the pages
                   people write; tres writes the reports) is reached from README.md by links;
  ci-command ROOT  the README shows, as a command of its own, exactly the test command .ci/run
                   runs (the README's two commands are what CI checks)."""
import pathlib
import re
import sys

LINK = re.compile(r"\]\(([^)\s]+)\)")  # [text](target) and ![alt](target), text on any lines
EXTERNAL = ("http://", "https://", "mailto:")


def broken_links(page):
    text = page.read_text(encoding="utf-8")
    for match in LINK.finditer(text):
        target = match.group(1)
        if target.startswith(EXTERNAL) or target.startswith("#"):
            continue
        if not (page.parent / target.split("#", 1)[0]).exists():
            yield text.count("\n", 0, match.start()) + 1, target


def check_links(root):
    pages = [root / "README.md"] + sorted((root / "docs").rglob("*.md"))
    failures = [f"{page.relative_to(root)}:{line}: no such file: {target}"
                for page in pages for line, target in broken_links(page)]
    print("\n".join(failures + [f"{len(pages)} pages, {len(failures)} broken links"]))
    return not failures


def check_reachable(root):
    pages = sorted((root / "docs").glob("*.md")) + sorted((root / "docs").rglob("README.md"))
    reached, todo = set(), [(root / "README.md").resolve()]
    while todo:
        page = todo.pop()
        if page in reached or page.suffix != ".md" or not page.is_file():
            continue
        reached.add(page)
        for match in LINK.finditer(page.read_text(encoding="utf-8")):
            target = match.group(1).split("#", 1)[0]
            if target and not target.startswith(EXTERNAL):
                path = (page.parent / target).resolve()
                todo.append(path / "README.md" if path.is_dir() else path)
    missing = [f"{page.relative_to(root)}: no link leads there from README.md"
               for page in pages if page.resolve() not in reached]
    print("\n".join(missing + [f"{len(pages)} written pages under docs/, {len(missing)} not reached"]))
    return not missing


def check_ci_command(root):
    commands = [line for line in (root / ".ci" / "run").read_text().splitlines()
                if line and not line.startswith(("#", "set ", "cd "))]
    readme = (root / "README.md").read_text(encoding="utf-8").splitlines()
    if len(commands) != 1:
        print(f".ci/run: expected one command, found {len(commands)}")
        return False
    if commands[0] not in readme:
        print(f"README.md has no line that is .ci/run's command exactly:\n  {commands[0]}")
        return False
    print(f"README.md shows .ci/run's command: {commands[0]}")
    return True


CHECKS = {"links": check_links, "reachable": check_reachable, "ci-command": check_ci_command}

if __name__ == "__main__":
    if len(sys.argv) != 3 or sys.argv[1] not in CHECKS:
        sys.exit(__doc__)
    sys.exit(0 if CHECKS[sys.argv[1]](pathlib.Path(sys.argv[2])) else 1)
