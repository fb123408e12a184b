"""One jump at l = 1 m through the sim node against the same MuJoCo model stepped in a bare
Python loop, in one run; whether a Python subscriber gets every trajectory of 100 jumps in a
row; and `./jumpctl jump` latency with the stack up.

The sim node samples the state at 1 kHz of sim time (sample_rate) and publishes every sample
in the run's one JumpTrajectory, and the live streams at publish_rate. Measured with nobody
subscribed (a stream with no reader is skipped), with one idle reader of each stream in
another process (state_listener.py: /jump/state, /joint_states, /clock, /jump/trajectory),
where rmw_fastrtps delivers every message, at the default publish_rate of 100 Hz and at
1 kHz; and with sample_rate 0 (no samples at all).

The node and the bare loop take turns, one jump each per round, so both meet the same quick
and slow spells of a shared machine: each line gives the best of REPEAT and the median of
the per-round ratios. The bare loop repeats the node's own schedule (its Euler and RK4 steps
and timesteps, from the run's result), so each node setting is compared with its own steps.
"""

import json
import pathlib
import statistics
import subprocess
import sys
import time

import mujoco

from common import robot_of  # (and the domain and discovery range)
from jump_design_pkg import model
from jump_stack_pkg import wire
from jump_msgs_defs.action import SimulateJump
from jump_msgs_defs.msg import JumpResult, SimSettings
from jump_msgs_defs.srv import ComputeDesign
from jump_stack_pkg.client import StackClient
from jump_sim_pkg.core.jump import SimConfig, run_jump
from jump_sim_pkg.core.simulation import JumpSimulation
from jump_sim_pkg.core.robot import RobotSpec
from jump_sim_pkg.ros.stack import Stack

ROOT = pathlib.Path(__file__).resolve().parents[1]
REPEAT = 10
REQUEST = dict(jump_rate=0.92, leg_length=1.0, mass_rate=1.9)


def robot() -> RobotSpec:
    return robot_of(model.solve_design(REQUEST["leg_length"], jump_rate=REQUEST["jump_rate"],
                                       mass_rate=REQUEST["mass_rate"])[0])


def bare_loop(steps: int, flight_steps: int, flight_timestep: float) -> float:
    """The model stepped as often, with the same integrators and timesteps, as a run was:
    Euler steps then RK4 flight steps, one mj_step call each, no measuring and no ROS. The
    robot just stands (actuator off): a step costs the same with or without its contact."""
    sim = JumpSimulation(robot(), SimConfig(flight_timestep=flight_timestep))
    m, d = sim.model, sim.data
    t0 = time.perf_counter()
    for _ in range(steps - flight_steps):
        mujoco.mj_step(m, d)
    sim.use_flight_steps(True)
    for _ in range(flight_steps):
        mujoco.mj_step(m, d)
    return time.perf_counter() - t0


def line(label: str, walls: list[float], bares: list[float], sim_time: float) -> str:
    ratios = [wall / bare for wall, bare in zip(walls, bares)]
    best = min(walls)
    return (f"{label:36s}{best * 1e3:6.1f} ms, ratio {best / min(bares):.2f} "
            f"(median of rounds {statistics.median(ratios):.2f}), "
            f"{sim_time / best:.0f}x real time (median {sim_time / statistics.median(walls):.0f}x)")


def core_runs() -> None:
    """The core alone, no ROS, in turns with the bare loop of the same schedule."""
    for label, config, on_sample in (
            ("core, Samples at 1 kHz:", SimConfig(), lambda sample: None),
            ("core, no samples:", SimConfig(sample_period=0.0), None)):
        walls, bares = [], []
        for _ in range(REPEAT):
            out = run_jump(robot(), config, on_sample=on_sample)
            walls.append(out.wall_time)
            bares.append(bare_loop(out.steps, out.flight_steps, out.flight_timestep))
        print(line(label, walls, bares, out.sim_time))


def node_runs(client: StackClient) -> tuple[JumpResult, list[float], list[float], list[float]]:
    """REPEAT jumps through the sim node, each followed by the bare loop of its schedule:
    the node's own wall times, the action round trips, and the bare loop's times."""
    design = client.design(ComputeDesign.Request(**REQUEST)).design
    walls, trips, bares = [], [], []
    for _ in range(REPEAT):
        t0 = time.perf_counter()
        result = client.simulate(design, SimSettings())
        trips.append(time.perf_counter() - t0)
        assert result is not None and result.success, result
        run = result.result
        walls.append(run.wall_time)
        bares.append(bare_loop(run.steps, run.flight_steps, run.settings.flight_timestep))
    return run, walls, trips, bares


def jumpctl_latency() -> None:
    latencies = []
    for _ in range(REPEAT):
        t0 = time.perf_counter()
        done = subprocess.run([str(ROOT / "jumpctl"), "jump", "--jump-rate", "0.92",
                               "--leg-length", "1", "--mass-rate", "1.9", "--json"],
                              capture_output=True)
        latencies.append(time.perf_counter() - t0)
        assert done.returncode == 0, done.stderr
    print(f"./jumpctl jump with a stack up that has no daemon (its own discovery):  median {statistics.median(latencies):.2f} s"
          f" (min {min(latencies):.2f} s) over {REPEAT}")


def trajectories_of_a_burst(client: StackClient, jumps: int = 100) -> None:
    """`jumps` goals sent at once, run back to back, with a Python subscriber of the
    trajectories in another process (trajectory_listener.py): did it get every sample?"""
    designs = [client.design(ComputeDesign.Request(jump_rate=0.92, leg_length=0.02 + 0.002 * k,
                                                   mass_rate=1.9)).design
               for k in range(jumps)]
    listening = subprocess.Popen([sys.executable, str(ROOT / "bench" / "trajectory_listener.py"),
                                  "120", str(jumps)], stdout=subprocess.PIPE, text=True)
    assert listening.stdout.readline().strip() == "subscribed"
    time.sleep(3.0)  # matched on its own
    goals = [client._action.send_goal_async(SimulateJump.Goal(design=d, settings=SimSettings(),
                                                              include_trajectory=True))
             for d in designs]
    t0 = time.perf_counter()
    assert all(client.wait(goal, 60.0) for goal in goals)
    answers = [goal.result().get_result_async() for goal in goals]
    assert all(client.wait(answer, 120.0) for answer in answers)
    wall = time.perf_counter() - t0
    runs = [answer.result().result.result for answer in answers]
    got = json.loads(listening.stdout.readline())
    listening.wait()
    # the samples each run took, as its goal's result carries them
    expected = {answer.result().result.result.design_id: len(answer.result().result.trajectory.time)
                for answer in answers}
    complete = [i for i, n in expected.items() if i in got and got[i]["samples"] == n]
    samples = sum(entry["samples"] for entry in got.values())
    print(f"trajectories of {jumps} jumps in a row ({wall:.2f} s for "
          f"{sum(r.sim_time for r in runs):.1f} s of sim time): {len(got)} received by a Python subscriber in another process, "
          f"{len(complete)} with every sample its goal's result has ({samples} samples, largest gap "
          f"{1e3 * max(e['largest_gap'] for e in got.values()):.2f} ms)")


def main() -> None:
    print(f"one jump at l = 1 m, Table II design; best of {REPEAT} in turns with a bare "
          f"Python loop of mj_step over the same steps")
    core_runs()
    every = (wire.STATE_TOPIC, wire.JOINT_STATES_TOPIC, wire.CLOCK_TOPIC, wire.TRAJECTORY_TOPIC)
    for label, params, read in (
            ("sim node, defaults, nobody subscribed:", {}, ()),
            ("  the same, each stream read:", {}, every),
            ("  publish_rate 1 kHz, each stream read:", {"publish_rate": 1000.0}, every),
            ("sim node, sample_rate 0:", {"sample_rate": 0.0}, ())):
        with Stack(params={"sim_node": params}, log_file=subprocess.DEVNULL):
            with StackClient("bench_sim") as client:
                assert client.stack_ready(30.0)
                if read:  # one reader per stream read, idle: the delivery cost alone
                    listening = subprocess.Popen(
                        [sys.executable, str(ROOT / "bench" / "state_listener.py"), "120", *read],
                        stdout=subprocess.PIPE, text=True)
                    assert listening.stdout.readline().strip() == "subscribed"
                    time.sleep(3.0)  # the sim node's discovery of it runs on its own
                run, walls, trips, bares = node_runs(client)
                if read:
                    listening.kill()
                    listening.wait()
                    print(line(label, walls, bares, run.sim_time))
                    continue
                print(line(label, walls, bares, run.sim_time))
                print(f"  its schedule: {run.sim_time:.3f} s of sim time in {run.steps} steps, "
                      f"{run.steps - run.flight_steps} Euler of {run.settings.timestep:.3g} s and "
                      f"{run.flight_steps} RK4 of {run.settings.flight_timestep:.3g} s; bare loop "
                      f"{min(bares) * 1e3:.1f} ms")
                print(line("  action round trip:", trips, bares, run.sim_time))
                if not params:
                    trajectories_of_a_burst(client)
                    jumpctl_latency()


if __name__ == "__main__":
    main()
