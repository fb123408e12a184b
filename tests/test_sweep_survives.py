"""What a `jumpctl sweep` survives: a Ctrl-C to its terminal's process group, SIGTERM or
SIGKILL keep every finished row in OUT.partial, `--resume` runs only the rest and gives the
table a sweep run at once gives; a full disk stops it at the first row it cannot write, with
one line, and leaves the previous table whole; a partial file is never overwritten silently
nor resumed by another sweep."""

import csv
import os
import pathlib
import signal
import subprocess

import pytest

from conftest import DEADLINE, run_jumpctl, wait_until

ROOT = pathlib.Path(__file__).resolve().parents[1]
# Slow enough rows (the braked landing is watched) that a signal finds the sweep running.
GRID = ["--jump-rate", "0.92", "--leg-length", "0.01:0.3:40:log", "--mass-rate", "1.9",
        "--landing", "brake"]


def _rows(path: pathlib.Path) -> list[dict]:
    """The table's rows, without the columns a run's timing changes."""
    with path.open(newline="") as table:
        return [{k: v for k, v in row.items() if k not in ("wall_time [s]", "design_id")}
                for row in csv.DictReader(table)]


def _partial_rows(path: pathlib.Path) -> int:
    """Rows in a partial file so far (its first two lines are its mark and the header)."""
    try:
        return max(0, path.read_text().count("\n") - 2)
    except FileNotFoundError:
        return 0


@pytest.mark.parametrize("sig, group, workers", [
    (signal.SIGINT, True, "1"),   # a terminal's Ctrl-C reaches the whole process group
    (signal.SIGINT, True, "2"),   # ... and a local Dask cluster's workers with it
    (signal.SIGTERM, False, "1"),
    (signal.SIGKILL, False, "1"),
])
def test_a_stopped_sweep_keeps_its_rows_and_resume_finishes_the_same_table(
        tmp_path, sig, group, workers):
    out = tmp_path / "table.csv"
    out.write_text("the previous table\n")
    partial = pathlib.Path(f"{out}.partial")
    sweep = subprocess.Popen([str(ROOT / "jumpctl"), "sweep", *GRID, "--workers", workers,
                              "--out", str(out)], stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE, text=True, start_new_session=True)
    try:
        assert wait_until(lambda: _partial_rows(partial) >= 3 or sweep.poll() is not None,
                          timeout=4 * DEADLINE)
        assert sweep.poll() is None, "the sweep ended before it could be stopped"
        (os.killpg if group else os.kill)(sweep.pid, sig)
        _, said = sweep.communicate(timeout=4 * DEADLINE)
    finally:
        if sweep.poll() is None:
            os.killpg(sweep.pid, signal.SIGKILL)
            sweep.wait()
    kept = _partial_rows(partial)
    assert sweep.returncode in (128 + sig, -sig), said
    assert out.read_text() == "the previous table\n"  # untouched until a table is whole
    assert 3 <= kept < 40, kept
    if sig != signal.SIGKILL:
        assert "Traceback" not in said, said
        assert f"sweep interrupted: {kept} of 40 rows done" in said, said
    resumed = run_jumpctl("sweep", *GRID, "--workers", "1", "--out", str(out), "--resume",
                          timeout=8 * DEADLINE)
    assert resumed.returncode == 0, resumed.stderr
    assert "sweep: resuming: " in resumed.stderr
    assert not partial.exists()
    at_once = tmp_path / "at_once.csv"
    whole = run_jumpctl("sweep", *GRID, "--workers", "1", "--out", str(at_once),
                        timeout=8 * DEADLINE)
    assert whole.returncode == 0, whole.stderr
    assert _rows(out) == _rows(at_once)  # every row once, in grid order, the same figures


def test_a_partial_file_is_neither_overwritten_nor_resumed_by_another_sweep(tmp_path):
    out = tmp_path / "table.csv"
    small = ["--jump-rate", "0.92", "--leg-length", "0.01:0.3:4:log", "--mass-rate", "1.9",
             "--landing", "none", "--workers", "1", "--out", str(out)]
    done = run_jumpctl("sweep", *small)
    assert done.returncode == 0, done.stderr
    partial = pathlib.Path(f"{out}.partial")
    lines = out.read_text().splitlines(keepends=True)
    # what an interrupted run of another sweep left: another digest in its first line
    mark = "# jumpctl sweep, interrupted; `jumpctl sweep ... --resume` continues it: "
    partial.write_text(mark + "0000000000000000\n" + "".join(lines[:3]))
    refused = run_jumpctl("sweep", *small)
    assert refused.returncode == 2 and "--resume continues it" in refused.stderr
    other = run_jumpctl("sweep", *small, "--resume")
    assert other.returncode == 2 and "is not this sweep's" in other.stderr, other.stderr
    assert partial.exists() and out.read_text() == "".join(lines)


def test_a_full_disk_stops_the_sweep_at_once_and_keeps_the_previous_table(tmp_path):
    disk = tmp_path / "disk"
    disk.mkdir()
    mounted = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=48k", "tmpfs", str(disk)],
                             capture_output=True, text=True)
    if mounted.returncode != 0:
        pytest.skip(f"no small filesystem here (mount tmpfs: {mounted.stderr.strip()})")
    try:
        out = disk / "table.csv"
        out.write_text("the previous table\n" * 500)  # some 9.5 kB of the 48 kB
        done = run_jumpctl("sweep", "--jump-rate", "0.92", "--leg-length", "0.01:0.3:400:log",
                           "--mass-rate", "1.9", "--landing", "none", "--workers", "1",
                           "--out", str(out), timeout=8 * DEADLINE)
        lines = [line for line in done.stderr.splitlines() if line.startswith("jumpctl:")]
        assert done.returncode == 1, done.stderr
        assert len(lines) == 1 and "No space left on device" in lines[0], done.stderr
        assert "the sweep stopped" in lines[0] and "Traceback" not in done.stderr
        assert out.read_text() == "the previous table\n" * 500
        kept = _partial_rows(pathlib.Path(f"{out}.partial"))
        assert 10 <= kept < 400, kept  # stopped at the first row it could not write
    finally:
        subprocess.run(["umount", str(disk)], check=False)


def test_a_sweep_refused_before_its_first_row_leaves_nothing_to_resume(tmp_path):
    out = tmp_path / "table.csv"
    # port 9 (discard): no Dask scheduler there
    done = run_jumpctl("sweep", "--jump-rate", "0.92", "--leg-length", "0.01", "--landing",
                       "none", "--scheduler", "tcp://127.0.0.1:9", "--out", str(out),
                       timeout=4 * DEADLINE)
    assert done.returncode == 1 and "cannot be reached" in done.stderr, done.stderr
    assert not out.exists() and not pathlib.Path(f"{out}.partial").exists()


def test_a_sweep_piped_into_a_reader_that_stops_early_ends_quietly():
    # rows on stdout as they complete: a `| head -2` closes the pipe while the sweep runs
    sweep = subprocess.Popen([str(ROOT / "jumpctl"), "sweep", "--jump-rate", "0.92",
                              "--leg-length", "0.01:0.3:40:log", "--landing", "none",
                              "--workers", "1"], stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE, text=True)
    try:
        header, first = sweep.stdout.readline(), sweep.stdout.readline()
        assert header.startswith("index,") and first.startswith("0,"), (header, first)
        sweep.stdout.close()
        said = sweep.stderr.read()
        assert sweep.wait(timeout=4 * DEADLINE) == 0, said
    finally:
        if sweep.poll() is None:
            sweep.kill()
            sweep.wait()
    assert "cannot be reached" not in said and "Traceback" not in said, said
