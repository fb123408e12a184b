"""`jumpctl sweep` as a user runs it: the table, the JSON lines, exit codes, refusals, figures."""

import csv
import json

import pytest

from conftest import run_jumpctl

READY = 60.0  # [s] (a loaded 2-core machine)


def test_a_passing_sweep_writes_one_csv_row_per_design_with_units_and_exits_0(tmp_path):
    out = tmp_path / "table.csv"
    done = run_jumpctl("sweep", "--jump-rate", "0.92", "--leg-length", "0.01:0.1:3:log",
                       "--mass-rate", "1.9,0", "--landing", "none", "--workers", "1",
                       "--out", str(out))
    assert done.returncode == 0, done.stderr
    table = list(csv.DictReader(out.open()))
    assert len(table) == 6
    assert [float(row["requested_leg_length [m]"]) for row in table][::2] == pytest.approx(
        [0.01, 0.01 * 10 ** 0.5, 0.1])
    assert {row["status"] for row in table} == {"OK"} and {row["passed"] for row in table} == {
        "True"}
    assert float(table[1]["m_hat [-]"]) == pytest.approx(0.7, abs=0.05)  # the optimum
    assert "6 rows, 6 passed, 0 failed" in done.stderr.splitlines()[-1]


def test_a_failing_row_makes_the_exit_status_1_and_json_lines_carry_each_jump():
    done = run_jumpctl("sweep", "--jump-rate", "0.92", "--leg-length", "0.01", "--mass-rate",
                       "1.9", "--force-scale", "1,0.9", "--landing", "none", "--json",
                       "--workers", "1")
    assert done.returncode == 1, done.stderr
    rows = [json.loads(line) for line in done.stdout.splitlines()]
    assert [row["verdict"]["passed"] for row in rows] == [True, False]
    assert [row["sim"]["settings"]["force_scale"] for row in rows] == [1.0, 0.9]
    assert set(rows[0]) == {"index", "point", "design", "sim", "verdict"}
    assert [row["index"] for row in rows] == [0, 1]


@pytest.mark.parametrize("args, named", [
    (["--jump-rate", "0.92", "--leg-length", "0.1:1:0"], "--leg-length"),
    (["--jump-rate", "nan", "--leg-length", "0.1"], "jump_rate"),
    (["--leg-length", "0.1"], "jump_rate"),
    (["--jump-rate", "1", "--leg-length", "-1"], "leg_length"),
    (["--jump-rate", "1", "--leg-length", "0.1", "--set", "E=-3"], "constants.e"),
    (["--jump-rate", "1", "--leg-length", "0.1", "--out", "/nonexistent/x.csv"], "--out"),
    (["--jump-rate", "1", "--leg-length", "0.1", "--workers", "0"], "--workers"),
])
def test_a_refused_sweep_exits_2_with_one_line_naming_the_field(args, named):
    done = run_jumpctl("sweep", *args)
    assert done.returncode == 2, (done.stdout, done.stderr)
    lines = [line for line in done.stderr.splitlines() if line.startswith("jumpctl:")]
    assert len(lines) == 1 and named in lines[0], done.stderr
    assert "Traceback" not in done.stderr


def test_a_sweep_row_is_the_object_jumpctl_jump_prints_for_that_design(start_stack,
                                                                       stack_client):
    start_stack()
    assert stack_client.stack_ready(READY)
    design_args = ["--jump-rate", "0.92", "--leg-length", "0.01", "--mass-rate", "1.9"]
    jumped = run_jumpctl("jump", *design_args, "--json")
    swept = run_jumpctl("sweep", *design_args, "--json", "--workers", "1")
    assert jumped.returncode == 0 and swept.returncode == 0, (jumped.stderr, swept.stderr)
    one, row = json.loads(jumped.stdout), json.loads(swept.stdout)
    assert set(one) | {"index", "point"} == set(row)  # a row says where in its grid it is
    # The monitor notes when the design node's design reached it only echoed in the result (a
    # discovery race of the design topic); the figures it judged are the same either way.
    note = " (design not heard on the design topic; judged against the echoed design)"
    one["verdict"]["reason"] = one["verdict"]["reason"].removesuffix(note)
    for part in ("design", "sim", "verdict"):
        ignore = {"design_id", "wall_time"}
        assert {k: v for k, v in row[part].items() if k not in ignore} == {
            k: v for k, v in one[part].items() if k not in ignore}, part


def test_figure_5_by_simulation_draws_every_leg_length(tmp_path):
    done = run_jumpctl("sweep", "--figure", "5", "--out", str(tmp_path), "--workers", "1",
                       timeout=300.0)
    assert done.returncode == 0, done.stderr
    png = tmp_path / "fig5_sim_force_h_max.png"
    assert done.stdout.strip() == str(png) and png.read_bytes()[:4] == b"\x89PNG"
    assert "20 rows, 20 passed" in done.stderr


def test_a_recorded_sweep_runs_through_the_stack_and_its_bag_holds_every_row(start_stack,
                                                                            tmp_path):
    from mcap_ros2.reader import read_ros2_messages

    start_stack(nodes=("monitor_node", "sweep_node"))
    grid = ["--jump-rate", "0.92", "--leg-length", "0.01,0.02", "--mass-rate", "1.9",
            "--force-scale", "1,0.9", "--landing", "none", "--workers", "1"]
    recorded = run_jumpctl("sweep", *grid, "--out", str(tmp_path / "stack.csv"),
                           "--record", str(tmp_path / "sweep.mcap"))
    assert recorded.returncode == 1, recorded.stderr  # the 0.9 rows fail
    assert "recorded" in recorded.stderr and "4 rows, 2 passed, 2 failed" in recorded.stderr
    local = run_jumpctl("sweep", *grid, "--out", str(tmp_path / "local.csv"))
    assert local.returncode == 1, local.stderr
    stack_rows = list(csv.DictReader((tmp_path / "stack.csv").open()))
    local_rows = list(csv.DictReader((tmp_path / "local.csv").open()))
    # the same table through the sweep node as in this process, but for ids and wall times
    skip = {"design_id", "wall_time [s]"}
    assert [{k: v for k, v in row.items() if k not in skip} for row in stack_rows] == [
        {k: v for k, v in row.items() if k not in skip} for row in local_rows]
    messages: dict[str, list] = {}
    for message in read_ros2_messages(str(tmp_path / "sweep" / "sweep.mcap")):
        messages.setdefault(message.channel.topic, []).append(message.ros_msg)
    ids = [row["design_id"] for row in stack_rows]
    for topic in ("/jump/design", "/jump/result", "/jump/verdict"):
        assert sorted(m.design_id for m in messages[topic]) == sorted(ids), topic
    passed = {v.design_id: v.passed for v in messages["/jump/verdict"]}
    assert [passed[row["design_id"]] for row in stack_rows] == [
        row["passed"] == "True" for row in stack_rows]


def test_a_recorded_figure_is_refused():
    done = run_jumpctl("sweep", "--figure", "5", "--record", "/tmp/never")
    assert done.returncode == 2 and "--record" in done.stderr
