"""Where `jumpctl sweep` puts its rows, so that no finished row is lost: each row is written
and flushed as it completes, into OUT.partial beside OUT (with its index: Dask finishes rows
in any order); a finished sweep writes OUT anew in grid order under a temporary name and
renames it over the old one, so OUT is always a whole table, the previous one or the new.
An interrupted sweep (Ctrl-C, SIGTERM, a full disk, SIGKILL) leaves OUT.partial, and
`--resume` runs only the rows it lacks. Without --out, rows go to stdout in grid order as
soon as every row before them is done.

The partial file's first line names the sweep it belongs to (a digest of the grid and every
setting), so that --resume never mixes the rows of two different sweeps."""

from __future__ import annotations

import csv
import hashlib
import io
import json
import os
import sys
from typing import Optional, Sequence

from jump_design_pkg.errors import Refused

PARTIAL_SUFFIX = ".partial"
_FIRST_LINE = "# jumpctl sweep, interrupted; `jumpctl sweep ... --resume` continues it: "


def sweep_digest(grid, settings, json_lines: bool) -> str:
    """What makes two sweeps the same sweep: their grid, their settings and their format. The
    dataclasses' reprs carry every field (floats exactly)."""
    return hashlib.sha256(repr((grid, settings, json_lines)).encode()).hexdigest()[:16]


class WriteFailed(RuntimeError):
    """A row could not be written (a full disk, say); the sweep stops."""


class SweepOut:
    """The rows of one sweep of `points`, as they come (write), kept whole (finish)."""

    def __init__(self, path: Optional[str], json_lines: bool, points: Sequence,
                 digest: str, resume: bool, as_they_come: bool = True) -> None:
        from jump_sim_pkg.core import sweep
        self.path = path
        self.json_lines = json_lines
        self.points = points
        self.digest = digest
        self.partial = path + PARTIAL_SUFFIX if path else None
        self.lines: dict[int, str] = {}  # index -> the row's line, written or read back
        self.passed: dict[int, bool] = {}
        self.resumed = 0  # rows read back from the partial file
        self._next = 0  # stdout: the first index not yet printed
        self._header = self._line(sweep.header()) if not json_lines else ""
        self._file = None
        # False: the rows are only kept in memory until finish (a sweep through the stack gets
        # them all at once), and no partial file is made
        self._as_they_come = as_they_come
        if path is None:
            if resume:
                raise Refused("--resume", "needs --out FILE (the file an interrupted sweep "
                                          "left its rows in)")
            if self._header:
                sys.stdout.write(self._header)
            return
        if os.path.exists(self.partial) and as_they_come:
            if not resume:
                raise Refused("--out", f"{self.partial} holds the rows of an interrupted "
                                       "sweep: --resume continues it (the same grid and "
                                       "settings); delete it to start over")
            self._read_back()
            self._open_partial()  # the rows read back, anew (a row cut short dropped)
        # else the partial file is made with the first row: a sweep refused before its first
        # row (a cluster that cannot run it, say) leaves nothing to resume

    # -- the rows as they come --------------------------------------------------------------

    def write(self, row: dict) -> None:
        """One completed row; WriteFailed where it could not be written."""
        index, line = row["index"], self._row_line(row)
        if self.path is None:
            self.lines[index] = line
            while self._next in self.lines:
                sys.stdout.write(self.lines[self._next])
                self._next += 1
            sys.stdout.flush()
        elif self._as_they_come:
            if self._file is None:
                self._open_partial()
            try:
                self._file.write(line)
                self._file.flush()
            except OSError as error:
                raise WriteFailed(f"--out {self.path}: cannot write row {index}: {error}") \
                    from None
            self.lines[index] = line  # only once it is in the file: done is what is kept
        else:
            self.lines[index] = line
        self.passed[index] = bool(row["verdict"]["passed"])

    def done(self) -> set[int]:
        """The indices of the rows this sweep has, read back or written."""
        return set(self.lines)

    def all_passed(self) -> bool:
        return all(self.passed.values())

    # -- the end ----------------------------------------------------------------------------

    def finish(self) -> None:
        """Every row is done: OUT written whole in grid order, under a temporary name renamed
        over OUT, and the partial file removed. WriteFailed keeps the partial file."""
        if self.path is None:
            for index in sorted(self.lines):  # what a stop left out of grid order
                if index >= self._next:
                    sys.stdout.write(self.lines[index])
            sys.stdout.flush()
            return
        self._close()
        folder = os.path.dirname(os.path.abspath(self.path))
        temporary = os.path.join(folder, f".{os.path.basename(self.path)}.{os.getpid()}.tmp")
        try:
            with open(temporary, "w", encoding="utf-8", newline="") as out:
                out.write(self._header)
                for index in sorted(self.lines):
                    out.write(self.lines[index])
                out.flush()
                os.fsync(out.fileno())
            os.replace(temporary, self.path)
        except OSError as error:
            try:
                os.unlink(temporary)
            except OSError:
                pass
            raise WriteFailed(f"--out {self.path}: cannot write the table: {error}; "
                              f"{self.path} is as it was, the rows stay in {self.partial} "
                              "(--resume once there is room)") from None
        if os.path.exists(self.partial):
            os.unlink(self.partial)

    def stopped(self) -> str:
        """The sweep stopped before every row was done: where its rows are."""
        if self.path is None:
            self.finish()  # what is done goes out; stdout keeps nothing for later
            return "the rows done are above"
        self._close()
        if not self._as_they_come:
            return f"nothing written to {self.path} (a sweep through the stack runs whole)"
        return (f"{len(self.lines)} rows kept in {self.partial}; the same command with "
                "--resume runs the rest")

    # -- the partial file -------------------------------------------------------------------

    def _open_partial(self) -> None:
        """OUT.partial anew: its first line, the header, the rows read back (a row a SIGKILL
        cut short is gone from them)."""
        try:
            self._file = open(self.partial + ".new", "w", encoding="utf-8", newline="")
            self._file.write(f"{_FIRST_LINE}{self.digest}\n{self._header}")
            for index in sorted(self.lines):
                self._file.write(self.lines[index])
            self._file.flush()
            os.replace(self.partial + ".new", self.partial)
        except OSError as error:
            raise WriteFailed(f"--out {self.path}: cannot write {self.partial}: {error}") \
                from None

    def _read_back(self) -> None:
        """The rows of the partial file, each checked to be this sweep's: Refused where the
        file is another sweep's or not one at all."""
        try:
            with open(self.partial, encoding="utf-8", newline="") as stream:
                text = stream.read()
        except (OSError, UnicodeDecodeError) as error:
            raise Refused("--resume", f"{self.partial}: {error}") from None
        first, _, rest = text.partition("\n")
        if first != f"{_FIRST_LINE}{self.digest}":
            raise Refused("--resume", f"{self.partial} is not this sweep's (another grid, "
                                      "settings or format): run that sweep's command with "
                                      "--resume, or delete the file")
        complete = rest.endswith("\n")  # else its last row was cut short by a kill
        if self.json_lines:
            records = [json_line for json_line in rest.splitlines() if json_line.strip()]
        else:
            try:
                records = list(csv.reader(io.StringIO(rest)))
            except csv.Error as error:
                raise Refused("--resume", f"{self.partial}: not a sweep table: {error}") \
                    from None
            if not records or self._line(records[0]) != self._header:
                raise Refused("--resume", f"{self.partial}: not a sweep table of this "
                                          "version")
            records = records[1:]
        if records and not complete:
            records.pop()
        for number, record in enumerate(records, start=1):
            index, passed, status = self._parse(record, f"{self.partial} row {number}")
            if status == "ERROR":
                continue  # not simulated (its task was lost): run again
            self.lines[index] = (record + "\n" if self.json_lines else self._line(record))
            self.passed[index] = passed
        self.resumed = len(self.lines)

    def _parse(self, record, where: str) -> tuple[int, bool, str]:
        """(index, passed, status) of a row read back (a JSON line, or CSV cells), checked to
        be this grid's point at its index."""
        import dataclasses
        from jump_sim_pkg.core import sweep
        try:
            if self.json_lines:
                row = json.loads(record)
                index, point = row["index"], row["point"]
                passed, status = row["verdict"]["passed"], row["sim"]["status"]
                status = "ERROR" if status == sweep.ERROR_STATUS else str(status)
            else:
                cells = dict(zip(sweep.header(), record, strict=True))
                index = int(cells["index"])
                point = {c.key: float(cells[head]) for c, head in
                         zip(sweep.COLUMNS, sweep.header()) if c.section == "point"}
                passed, status = cells["passed"] == "True", cells["status"]
            own = (dataclasses.asdict(self.points[index])
                   if isinstance(index, int) and 0 <= index < len(self.points) else None)
            same = own is not None and all(own[name] == point[name] for name in own)
        except (ValueError, KeyError, TypeError, AttributeError):
            raise Refused("--resume", f"{where}: not a row of a sweep table") from None
        if not same:
            raise Refused("--resume", f"{where}: its index {index} is not this grid's point")
        return index, bool(passed), status

    def _row_line(self, row: dict) -> str:
        from jump_sim_pkg.core import sweep
        if self.json_lines:
            from jump_sim_pkg.cli.output import finite_or_none
            return json.dumps(finite_or_none({key: row[key] for key in
                                              ("index", "point", "design", "sim",
                                               "verdict")})) + "\n"
        return self._line(sweep.table_row(row))

    @staticmethod
    def _line(cells: list) -> str:
        text = io.StringIO()
        csv.writer(text).writerow(cells)
        return text.getvalue()

    def _close(self) -> None:
        if self._file is not None:
            try:
                self._file.close()
            except OSError:
                pass  # the rows it could write are there; the error was said at write
            self._file = None
