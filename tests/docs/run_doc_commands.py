#!/usr/bin/env python3
"""The manual's commands, run: every shell block of README.md, docs/*.md and
tests/README.md is executed, so that what the pages show stays true
(ctest: Docs.CommandsRun, label `docs`). With --links it checks instead that
every relative link and image of those pages (and of every other tracked
Markdown file) names a file that exists, and every #anchor a heading there
(ctest: Docs.LinksResolve).

The rule (docs/development.md, "The doc test"):
- A fenced block opened by ```sh or ```bash is one shell script: it runs
  whole, under `bash -e -o pipefail`, so every command in it must exit with
  0, unless its comment says which status it ends with:
  `build/lcform run ... # exit 3: collision` must end with exactly 3. A ```console block runs its
  lines that start with `$ ` (and their `\\` continuations); the other lines
  are output and are not compared. Other fences (yaml, python, cpp, plain
  ```) are not run.
- A block whose first line is `# not run by the doc test: REASON` is not run;
  the reason is shown in the rendered page and counted here. A block must be
  marked so when it cannot run here: it needs root or installs packages,
  needs hardware, a network, a cluster or another repository, or takes
  longer than a minute (a block that uses more than 60 s of CPU fails and
  says to mark it: CPU time, which a loaded machine does not stretch). A
  block that uses the Python module (`PYTHONPATH=build/python`) is skipped
  where the build has no module.
- Commands run from the repository root: each page runs in a fresh copy of
  the source tree in a temporary folder, with `build` there naming the build
  tree and `lcform` and `python3` (the build's interpreter) first on PATH,
  so `--out out/...` writes into the copy, which is removed afterwards. A page's blocks run in order in its copy (a block
  may use what an earlier one of the same page wrote); pages run in
  parallel (--jobs).
"""
import argparse
import concurrent.futures
import os
import re
import resource
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

SKIP_MARK = re.compile(r"^\s*#\s*not run by the doc test:\s*(.+?)\s*$")
FENCE_OPEN = re.compile(r"^(\s*)```\s*([A-Za-z0-9_+-]*)\s*$")
BLOCK_LIMIT_S = 60  # CPU seconds: "longer than a minute" blocks must be marked skipped
SHELL_KINDS = {"sh", "bash", "console"}
EXPECTED_EXIT = re.compile(r"\s#\s*exit\s+(\d+)\b[^#]*$")


def logical_lines(lines):
    """The block's commands with their backslash continuations joined."""
    joined, current = [], []
    for line in lines:
        current.append(line)
        if not line.rstrip().endswith("\\"):
            joined.append("\n".join(current))
            current = []
    if current:
        joined.append("\n".join(current))
    return joined


def with_exit_checks(lines):
    """The script, where a command whose comment says `# exit N` must end with N."""
    out = []
    for command in logical_lines(lines):
        m = EXPECTED_EXIT.search(command)
        if not m or command.lstrip().startswith("#"):
            out.append(command)
            continue
        code, body = m.group(1), command[:m.start()].rstrip().rstrip("\\")
        out.append(f"if {body.strip()}\nthen doc_status=0; else doc_status=$?; fi\n"
                   f"[ \"$doc_status\" -eq {code} ] || {{ echo \"doc test: expected exit {code}, got $doc_status\" >&2; exit 1; }}")
    return out


def pages(source: Path):
    """The pages whose commands are run, in a fixed order."""
    found = [source / "README.md"] + sorted((source / "docs").glob("*.md"))
    tests_readme = source / "tests" / "README.md"
    if tests_readme.exists():
        found.append(tests_readme)
    return [p for p in found if p.exists()]


def fenced_blocks(text: str):
    """(kind, first line number, lines) of every fenced block."""
    lines = text.splitlines()
    i = 0
    while i < len(lines):
        m = FENCE_OPEN.match(lines[i])
        if not m:
            i += 1
            continue
        indent, kind = m.group(1), m.group(2).lower()
        body, j = [], i + 1
        while j < len(lines) and lines[j].strip() != "```":
            body.append(lines[j][len(indent):] if lines[j].startswith(indent) else lines[j])
            j += 1
        yield kind, i + 1, body
        i = j + 1


def console_commands(body):
    """The commands of a console block: `$ ` lines and their continuations."""
    script, continuing = [], False
    for line in body:
        if continuing:
            script.append(line)
        elif line.startswith("$ "):
            script.append(line[2:])
        else:
            continue
        continuing = line.rstrip().endswith("\\")
    return script


class Block:
    def __init__(self, page: Path, rel: str, line: int, kind: str, body):
        self.page, self.rel, self.line, self.kind, self.body = page, rel, line, kind, body
        first = next((b for b in body if b.strip()), "")
        m = SKIP_MARK.match(first)
        self.skip_reason = m.group(1) if m else None
        self.script = console_commands(body) if kind == "console" else list(body)

    def where(self):
        return f"{self.rel}:{self.line}"


def collect(source: Path):
    blocks = []
    for page in pages(source):
        rel = page.relative_to(source).as_posix()
        for kind, line, body in fenced_blocks(page.read_text(encoding="utf-8")):
            if kind in SHELL_KINDS:
                blocks.append(Block(page, rel, line, kind, body))
    return blocks


def copy_source(source: Path, dest: Path):
    """The source tree without build trees, outputs or git's own folder."""
    def ignore(folder, names):
        if Path(folder) == source:
            return [n for n in names if n.startswith("build") or n in (".git", "out")]
        return [n for n in names if n == "__pycache__"]
    shutil.copytree(source, dest, ignore=ignore, symlinks=True)


BLOCK_WALL_LIMIT_S = 600  # a hung block; the minute's rule is on CPU time, which load does not stretch
_print_lock = threading.Lock()


def report(block, what, detail, seconds, cpu):
    with _print_lock:
        if what == "skip":
            print(f"skip    {block.where()}: {detail}", flush=True)
        else:
            extra = "" if what == "ran" else ": " + detail
            print(f"{what:7} {block.where()} ({seconds:.1f} s wall, {cpu:.1f} s CPU){extra}", flush=True)


def run_block(script, root, env):
    """(status, wall s, CPU s of the block and everything it started, output)."""
    start = time.monotonic()
    proc = subprocess.Popen(["bash", "-e", "-o", "pipefail", "-c", script], cwd=root, env=env,
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, start_new_session=True)
    killed = []
    def kill():
        killed.append(True)
        try:
            os.killpg(proc.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
    timer = threading.Timer(BLOCK_WALL_LIMIT_S, kill)
    timer.start()
    output = proc.stdout.read().decode(errors="replace")
    _, wait_status, usage = os.wait4(proc.pid, 0)
    timer.cancel()
    proc.returncode = os.waitstatus_to_exitcode(wait_status)
    seconds = time.monotonic() - start
    cpu = usage.ru_utime + usage.ru_stime
    if killed:
        status = f"still running after {BLOCK_WALL_LIMIT_S} s: stopped"
    elif proc.returncode != 0:
        status = f"exit {proc.returncode}"
    elif cpu > BLOCK_LIMIT_S:
        status = (f"{cpu:.0f} s of CPU, longer than a minute: make it shorter or mark it "
                  "`# not run by the doc test: longer than a minute`")
    else:
        status = "ok"
    return status, seconds, cpu, output


def run_page(source: Path, build: Path, lcform: Path, python: Path, blocks, python_built: bool):
    """Runs one page's blocks in order in a fresh copy; returns results."""
    results = []
    with tempfile.TemporaryDirectory(prefix="lcform-doc-") as tmp:
        tmp = Path(tmp)
        root = tmp / "repo"
        copy_source(source, root)
        (root / "build").symlink_to(build, target_is_directory=True)
        bindir = tmp / "bin"
        bindir.mkdir()
        (bindir / "lcform").symlink_to(lcform)
        (bindir / "python3").symlink_to(python)
        home = tmp / "home"
        home.mkdir()
        env = dict(os.environ)
        env.update(PATH=f"{bindir}{os.pathsep}{env.get('PATH', '')}", HOME=str(home),
                   MPLBACKEND="Agg", PYTHONDONTWRITEBYTECODE="1")
        for block in blocks:
            reason = block.skip_reason
            if not reason and not python_built and any("PYTHONPATH=build/python" in l for l in block.script):
                reason = "the Python module is not built"
            if reason:
                report(block, "skip", reason, 0.0, 0.0)
                results.append((block, "skip", reason, 0.0, "", 0.0))
                continue
            script = "\n".join(with_exit_checks(block.script)) + "\n"
            status, seconds, cpu, output = run_block(script, root, env)
            report(block, "ran" if status == "ok" else "failed", status, seconds, cpu)
            results.append((block, "ran" if status == "ok" else "failed", status, seconds, output, cpu))
    return results


def run_commands(args):
    source, build, lcform = Path(args.source).resolve(), Path(args.build).resolve(), Path(args.lcform).resolve()
    if not lcform.is_file():
        print(f"error: --lcform {lcform}: no such program", file=sys.stderr)
        return 2
    python = Path(args.python)
    package = build / "python" / "lcform"
    python_built = (package / "__init__.py").exists() and any(package.glob("_lcform*.so"))
    blocks = collect(source)
    if args.only:
        blocks = [b for b in blocks if any(b.rel == o or b.where() == o for o in args.only)]
    by_page = {}
    for b in blocks:
        by_page.setdefault(b.rel, []).append(b)
    start = time.monotonic()
    cpu_start = resource.getrusage(resource.RUSAGE_CHILDREN)
    results = []
    with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, args.jobs)) as pool:
        futures = [pool.submit(run_page, source, build, lcform, python, page_blocks, python_built)
                   for page_blocks in by_page.values()]
        for f in futures:
            results.extend(f.result())
    wall = time.monotonic() - start
    cpu_end = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (cpu_end.ru_utime - cpu_start.ru_utime) + (cpu_end.ru_stime - cpu_start.ru_stime)
    results.sort(key=lambda r: (r[0].rel, r[0].line))
    ran = [r for r in results if r[1] == "ran"]
    skipped = [r for r in results if r[1] == "skip"]
    failed = [r for r in results if r[1] == "failed"]
    for block, _, detail, _, output, _ in failed:
        print(f"\n==== {block.where()} failed ({detail}); the block:")
        print("\n".join(block.script))
        print("---- its output (last 60 lines):")
        print("\n".join(output.splitlines()[-60:]))
    reasons = {}
    for r in skipped:
        reasons[r[2]] = reasons.get(r[2], 0) + 1
    print(f"\n{len(ran)} blocks ran, {len(failed)} failed, {len(skipped)} skipped, "
          f"{len(by_page)} pages, {wall:.1f} s wall ({args.jobs} jobs), {cpu:.1f} s CPU")
    for reason, n in sorted(reasons.items(), key=lambda kv: (-kv[1], kv[0])):
        print(f"  skipped {n}: {reason}")
    return 1 if failed else 0


# --- links --------------------------------------------------------------------

LINK = re.compile(r"!?\[(?:[^\]\[]|\[[^\]]*\])*\]\(\s*<?([^)\s>]+)>?(?:\s+\"[^\"]*\")?\s*\)")


def github_slug(heading: str) -> str:
    """The anchor GitHub gives a heading: lower case, punctuation dropped, spaces to -."""
    text = re.sub(r"`", "", heading.strip().lower())
    text = re.sub(r"[^\w\- ]", "", text)
    return text.replace(" ", "-")


def anchors(path: Path):
    found, seen = set(), {}
    in_fence = False
    for line in path.read_text(encoding="utf-8").splitlines():
        if line.lstrip().startswith("```"):
            in_fence = not in_fence
            continue
        m = re.match(r"^#{1,6}\s+(.*?)\s*#*\s*$", line)
        if m and not in_fence:
            slug = github_slug(m.group(1))
            n = seen.get(slug, 0)
            seen[slug] = n + 1
            found.add(slug if n == 0 else f"{slug}-{n}")
    return found


def markdown_files(source: Path):
    try:
        listed = subprocess.run(["git", "-C", str(source), "ls-files", "-co", "--exclude-standard", "*.md"],
                                stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True, check=True)
        files = [source / p for p in listed.stdout.split()]
    except (OSError, subprocess.CalledProcessError):
        files = [p for p in source.rglob("*.md") if not any(part.startswith("build") for part in
                                                            p.relative_to(source).parts)]
    return sorted(p for p in files if p.exists())


def check_links(args):
    source = Path(args.source).resolve()
    problems, checked = [], 0
    for md in markdown_files(source):
        in_fence = False
        for number, line in enumerate(md.read_text(encoding="utf-8").splitlines(), 1):
            if line.lstrip().startswith("```"):
                in_fence = not in_fence
            if in_fence:
                continue
            for target in LINK.findall(re.sub(r"`[^`]*`", "", line)):
                if re.match(r"^[a-z][a-z0-9+.-]*:", target):
                    continue  # https:, mailto: ...: not checked (no network)
                checked += 1
                file_part, _, anchor = target.partition("#")
                dest = (md.parent / file_part).resolve() if file_part else md
                where = f"{md.relative_to(source)}:{number}"
                if not dest.exists():
                    problems.append(f"{where}: {target}: no such file")
                elif anchor and dest.suffix == ".md" and anchor not in anchors(dest):
                    problems.append(f"{where}: {target}: no heading with the anchor #{anchor}")
    for p in problems:
        print(p)
    print(f"{checked} relative links checked, {len(problems)} broken")
    return 1 if problems else 0


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--source", required=True, help="the repository root")
    parser.add_argument("--build", help="the build tree (named `build` in each page's copy)")
    parser.add_argument("--lcform", help="the lcform program of that build")
    parser.add_argument("--python", default=sys.executable,
                        help="the interpreter `python3` names in the commands (the build's, Debian's /usr/bin/python3)")
    parser.add_argument("--jobs", type=int, default=2, help="pages run at once (default 2)")
    parser.add_argument("--links", action="store_true", help="check the relative links instead")
    parser.add_argument("--list", action="store_true", help="list the blocks and whether they run")
    parser.add_argument("only", nargs="*", help="run only these pages (README.md) or blocks (README.md:16)")
    args = parser.parse_args()
    if args.links:
        return check_links(args)
    if args.list:
        for b in collect(Path(args.source).resolve()):
            print(f"{b.where():32} {'skip: ' + b.skip_reason if b.skip_reason else 'run'}")
        return 0
    if not args.build or not args.lcform:
        parser.error("--build and --lcform are needed to run the commands")
    return run_commands(args)


if __name__ == "__main__":
    sys.exit(main())
