#!/usr/bin/env python3
"""The option tables of README.md and docs/, written by the program itself.

A page holds a command's table between two marker lines:
    <!-- options: COMMAND [SUBCOMMAND] -->
    ...what `tres help-markdown COMMAND [SUBCOMMAND]` prints...
    <!-- end options -->

    scripts/update-option-tables.py [--tres build/tres]           # rewrite every table
    scripts/update-option-tables.py --check [--tres build/tres]   # exit 1 naming each stale one

Run it after changing a command's options or help texts; a test runs --check."""
import argparse
import pathlib
import re
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
TABLE = re.compile(r"(<!-- options: ([a-z0-9 -]+?) -->\n)(.*?)(<!-- end options -->)", re.DOTALL)


def pages():
    return [ROOT / "README.md"] + sorted((ROOT / "docs").rglob("*.md"))


def printed_table(tres, command):
    done = subprocess.run([tres, "help-markdown", *command.split()], capture_output=True, text=True)
    if done.returncode != 0:
        sys.exit(f"{tres} help-markdown {command} failed: {done.stderr.strip()}")
    return done.stdout


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true",
                        help="change nothing; exit 1 when a table differs from the program's")
    parser.add_argument("--tres", default=str(ROOT / "build" / "tres"), help="the program")
    a = parser.parse_args()
    stale, tables = [], 0
    for page in pages():
        text = page.read_text(encoding="utf-8")

        def replace(match):
            nonlocal tables
            tables += 1
            command, committed = match.group(2), match.group(3)
            printed = printed_table(a.tres, command)
            if committed != printed:
                stale.append(f"{page.relative_to(ROOT)}: the options of `tres {command}` differ "
                             f"from what `tres help-markdown {command}` prints")
            return match.group(1) + printed + match.group(4)

        updated = TABLE.sub(replace, text)
        if not a.check and updated != text:
            page.write_text(updated, encoding="utf-8")
    if a.check and stale:
        print("\n".join(stale))
        print("run scripts/update-option-tables.py (after building tres) and commit the pages")
        return 1
    verb = "checked" if a.check else "written"
    print(f"{tables} option tables {verb}" + ("" if a.check else f", {len(stale)} changed"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
