#!/usr/bin/env python3
"""Every listing of a repository file in the user docs is that file, verbatim.

docs/*.md show some files in full (docs/extending.md, "The example in full"):
a fenced block right after a line `<!-- listing: PATH -->` must equal the
file PATH (relative to the repository root) byte for byte, so that a page
never shows code that the build no longer compiles.

  tests/repo/docs_listings_match.py [REPOSITORY_ROOT]            # check; exit 1 on a mismatch
  tests/repo/docs_listings_match.py [REPOSITORY_ROOT] --write    # rewrite the listings from the files
"""
import pathlib
import re
import sys

LISTING = re.compile(r"<!-- listing: (?P<path>[^ ]+) -->\n(?P<fence>```[a-z]*\n)(?P<body>.*?)```\n", re.S)


def main(argv):
    write = "--write" in argv
    args = [a for a in argv if a != "--write"]
    root = pathlib.Path(args[0] if args else pathlib.Path(__file__).resolve().parents[2])
    failures, count = [], 0
    for page in sorted((root / "docs").glob("*.md")):
        text = page.read_text()

        def check(m):
            nonlocal count
            count += 1
            source = root / m.group("path")
            if not source.is_file():
                failures.append(f"{page.relative_to(root)}: lists {m.group('path')}, which does not exist")
                return m.group(0)
            content = source.read_text()
            if write:
                return f"<!-- listing: {m.group('path')} -->\n{m.group('fence')}{content}```\n"
            if m.group("body") != content:
                failures.append(f"{page.relative_to(root)}: the listing of {m.group('path')} differs from the file "
                                f"(tests/repo/docs_listings_match.py --write rewrites it)")
            return m.group(0)

        new = LISTING.sub(check, text)
        if write and new != text:
            page.write_text(new)
    for f in failures:
        print(f, file=sys.stderr)
    if not write:
        print(f"{count} listings checked")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
