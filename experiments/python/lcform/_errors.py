"""The errors lcform raises (the C++ library's ScenarioError and OutputRefused)."""


class ScenarioError(ValueError):
    """A scenario, suite, tuning file or override that lcform refuses.

    Every problem found is in ``problems`` (a list of dicts with file, line,
    column, key, kind, reason and message); ``file``, ``line``, ``column``,
    ``key``, ``kind`` and ``reason`` are the first one's. ``line`` and
    ``column`` are None where the YAML parser does not know them. Nothing was
    run or written.
    """

    def __init__(self, problems):
        problems = [dict(p) for p in problems] or [
            {"file": "", "line": None, "column": None, "key": "", "kind": "", "reason": "", "message": ""}]
        self.problems = problems
        first = problems[0]
        self.file = first["file"]
        self.line = first["line"]
        self.column = first["column"]
        self.key = first["key"]
        self.kind = first["kind"]
        self.reason = first["reason"]
        super().__init__("\n".join(p["message"] for p in problems))


class OutputRefused(ValueError):
    """An output folder lcform may not write (it writes only into folders it made); nothing was written."""
