"""One jump at l = 1 m: through the sim node (state at 1 kHz of sim time) against the same
MuJoCo model stepped in a bare Python loop, in one run; and `jumpctl jump` latency."""

import pathlib
import statistics
import subprocess
import time

import mujoco

import common  # noqa: F401  (domain and discovery range)
from jump_design_pkg import model
from jump_msgs_defs.msg import SimSettings
from jump_msgs_defs.srv import ComputeDesign
from jump_sim_pkg.client import StackClient
from jump_sim_pkg.jump import JumpOutcome, JumpSimulation, SimConfig, run_jump
from jump_sim_pkg.robot import RobotSpec
from jump_sim_pkg.stack import Stack

ROOT = pathlib.Path(__file__).resolve().parents[1]
REPEAT = 10


def robot() -> RobotSpec:
    d = model.solve_design(1.0, jump_rate=0.92, mass_rate=1.9)[0]
    return RobotSpec(1.0, float(d.l_acc), float(d.d), float(d.m_b), float(d.m_l), float(d.F),
                     float(d.k_leg), d.constants.g)


def bare_loop(run: JumpOutcome) -> float:
    """The same model stepped as often, with the same integrators and timesteps, as the run was:
    Euler steps then RK4 flight steps, in a Python loop, no measuring and no ROS. The robot just
    stands (actuator off): a step costs the same with or without its contact."""
    sim = JumpSimulation(robot(), SimConfig(flight_timestep=run.flight_timestep))
    m, d = sim.model, sim.data
    t0 = time.perf_counter()
    for _ in range(run.steps - run.flight_steps):
        mujoco.mj_step(m, d)
    sim.use_flight_steps(True)
    for _ in range(run.flight_steps):
        mujoco.mj_step(m, d)
    return time.perf_counter() - t0


def main() -> None:
    core = run_jump(robot(), SimConfig())  # samples at 1 kHz, as the node does, with no ROS
    bare = min(bare_loop(core) for _ in range(REPEAT))
    core_wall = min(run_jump(robot(), SimConfig(), on_sample=lambda sample: None).wall_time
                    for _ in range(REPEAT))  # every Sample built, none published
    quiet_wall = min(run_jump(robot(), SimConfig(sample_period=0.0)).wall_time
                     for _ in range(REPEAT))
    sim_time = core.sim_time
    print(f"one jump at l = 1 m: {sim_time:.3f} s sim time in {core.steps} steps: "
          f"{core.steps - core.flight_steps} Euler of {core.timestep:.3g} s, "
          f"{core.flight_steps} RK4 of {core.flight_timestep:.3g} s")
    print(f"bare Python loop of mj_step:          {bare * 1e3:7.1f} ms  "
          f"({sim_time / bare:.0f}x faster than real time)")
    print(f"pure core run_jump, no samples:       {quiet_wall * 1e3:7.1f} ms  ratio "
          f"{quiet_wall / bare:.2f}  (its flight steps are not capped at 1 ms: fewer of them)")
    print(f"pure core run_jump, Samples at 1 kHz: {core_wall * 1e3:7.1f} ms  ratio "
          f"{core_wall / bare:.2f}")
    for label, publish_rate in (("state at 1 kHz sim time", 1000.0),
                                ("publish_rate 0 (phases only)", 0.0)):
        with Stack(params={"sim_node": {"publish_rate": publish_rate}},
                   log_file=subprocess.DEVNULL):
            with StackClient("bench_sim") as client:
                assert client.stack_ready(30.0)
                node_walls, round_trips = node_runs(client)
                node, trip = min(node_walls), min(round_trips)
                print(f"sim node, {label + ':':29s}{node * 1e3:7.1f} ms  ratio {node / bare:.2f}"
                      f"  ({sim_time / node:.0f}x faster than real time); median of {REPEAT} "
                      f"{statistics.median(node_walls) * 1e3:.1f} ms")
                print(f"  action round trip from a client:  {trip * 1e3:7.1f} ms  ratio "
                      f"{trip / bare:.2f}")
                if publish_rate > 0.0:
                    jumpctl_latency()


def node_runs(client: StackClient) -> tuple[list[float], list[float]]:
    """REPEAT jumps through the sim node: its own wall times, and the action round trips."""
    node_walls, round_trips = [], []
    for _ in range(REPEAT):
        response = client.design(ComputeDesign.Request(jump_rate=0.92, leg_length=1.0,
                                                       mass_rate=1.9))
        t0 = time.perf_counter()
        result = client.simulate(response.design, SimSettings())
        round_trips.append(time.perf_counter() - t0)
        assert result.success
        node_walls.append(result.result.wall_time)
    return node_walls, round_trips


def jumpctl_latency() -> None:
    latencies = []
    for _ in range(REPEAT):
        t0 = time.perf_counter()
        done = subprocess.run([str(ROOT / "jumpctl"), "jump", "--jump-rate", "0.92",
                               "--leg-length", "1", "--mass-rate", "1.9", "--json"],
                              capture_output=True)
        latencies.append(time.perf_counter() - t0)
        assert done.returncode == 0, done.stderr
    print(f"./jumpctl jump with the stack up:     median {statistics.median(latencies):.2f} s"
          f" (min {min(latencies):.2f} s) over {REPEAT}")


if __name__ == "__main__":
    main()
