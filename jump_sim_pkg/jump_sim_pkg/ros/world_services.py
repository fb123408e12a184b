"""The sim node's simulation_interfaces (the ROS simulation standard, version 2.0): the
world's calls (core/world.py) as the standard's services and its SimulateSteps action, with
the standard's result codes. The stepping (StepSimulation, SimulateSteps, play) runs on the
node's MuJoCo thread, as its jumps do, a control period at a time under the world's lock; the
other calls answer at once, waiting at most for the period under way. While a jump runs the
world is not touched (INCORRECT_STATE), and a jump is refused while the world plays.

A step call while not PAUSED answers RESULT_INCORRECT_STATE: Result.msg defines that code for
exactly this case ("a service requires paused state but the simulator is not paused"), where
the comments of StepSimulation.srv and SimulateSteps.action say RESULT_OPERATION_FAILED.

The robot's own topics and the calls about it: world_entities.py."""

from __future__ import annotations

import inspect
import math
import time
import traceback
from typing import Callable, Optional

import rclpy
from rclpy.action import ActionServer, CancelResponse, GoalResponse
from rclpy.callback_groups import ReentrantCallbackGroup
from rclpy.node import Node
from rclpy.task import Future
from rosgraph_msgs.msg import Clock
from simulation_interfaces.action import SimulateSteps
from simulation_interfaces.msg import Result, SimulationState, SimulatorFeatures
from simulation_interfaces.srv import (DeleteEntity, GetEntities, GetEntityState,
                                       GetSimulationState, GetSimulatorFeatures,
                                       ResetSimulation, SetSimulationState, SpawnEntity,
                                       StepSimulation)

from jump_stack_pkg.wire import SIMULATION_SERVICES, SIMULATE_STEPS_ACTION

from jump_sim_pkg.core import spawn
from jump_sim_pkg.core.spawn import SpawnRefused
from jump_sim_pkg.core.world import SCOPE_STATE, SCOPE_TIME, SimState, World, WorldError
from jump_sim_pkg.ros import convert
from jump_sim_pkg.ros.world_entities import EntityCalls, RobotTopics, result_of as _result

# StepSimulation runs at most this many steps in one call: it answers only when they are
# done, and a call of a billion would hold the sim for hours. SimulateSteps (with feedback
# and cancel) takes any number.
MAX_SERVICE_STEPS = 1_000_000  # [steps]
# While playing, the world steps one control period at a time and, where it runs ahead of
# wall time (times the real-time factor), sleeps; at most this long at once, so that a pause
# is seen at once [s].
PLAY_SLICE = 0.05  # [s]
# SimulateSteps' feedback: at most this often in wall time, and at the end [s].
STEPS_FEEDBACK_PERIOD = 0.1  # [s]
FEATURES = (SimulatorFeatures.SPAWNING, SimulatorFeatures.DELETING,
            SimulatorFeatures.SPAWNING_RESOURCE_STRING, SimulatorFeatures.ENTITY_STATE_GETTING,
            SimulatorFeatures.SIMULATION_RESET, SimulatorFeatures.SIMULATION_RESET_TIME,
            SimulatorFeatures.SIMULATION_RESET_STATE, SimulatorFeatures.SIMULATION_RESET_SPAWNED,
            SimulatorFeatures.SIMULATION_STATE_GETTING,
            SimulatorFeatures.SIMULATION_STATE_SETTING, SimulatorFeatures.SIMULATION_STATE_PAUSE,
            SimulatorFeatures.STEP_SIMULATION_SINGLE, SimulatorFeatures.STEP_SIMULATION_MULTIPLE,
            SimulatorFeatures.STEP_SIMULATION_ACTION)
CUSTOM_INFO = (
    "jump stack sim node: one robot at a time, spawned from a URDF or MJCF as `jumpctl export` "
    "writes it, or a design as JSON (`jumpctl design --json`); a step is one MuJoCo step of "
    "its model (its timestep); the state of entity NAME is its leg's (the root link), "
    "NAME/body its body's; the robot's joint_states and stroke_effort_controller/commands "
    "(one value [N]) are in its namespace; STOPPED resets time and state, keeps the robot")


class WorldServices:
    """The standard's services and action on `node`, over `world`. `on_worker(fn)` runs fn on
    the node's MuJoCo thread (a Future of its return); `jumping()` says whether a jump is
    queued or under way; `control_rate()` the control periods' rate [Hz of sim time]."""

    def __init__(self, node: Node, world: World, on_worker: Callable[[Callable], Future],
                 jumping: Callable[[], bool], control_rate: Callable[[], float],
                 real_time_factor: Callable[[], float], clock_pub) -> None:
        self._node, self._world = node, world
        self._on_worker, self._jumping = on_worker, jumping
        self._control_rate, self._real_time_factor = control_rate, real_time_factor
        self._clock_pub = clock_pub  # /clock, the world's time at every control period
        self._stepping = 0  # StepSimulation and SimulateSteps calls under way
        self._playing: Optional[Future] = None  # the play loop's, while it runs
        self._changing = False  # a SetSimulationState awaiting the play loop's end
        self._topics = RobotTopics(node, world)
        entities = EntityCalls(node, world, self._topics, self._busy)
        handlers = {"get_simulator_features": (GetSimulatorFeatures, self._features),
                    "get_simulation_state": (GetSimulationState, self._get_state),
                    "set_simulation_state": (SetSimulationState, self._set_state),
                    "reset_simulation": (ResetSimulation, entities.reset),
                    "step_simulation": (StepSimulation, self._step),
                    "spawn_entity": (SpawnEntity, entities.spawn),
                    "delete_entity": (DeleteEntity, entities.delete),
                    "get_entities": (GetEntities, entities.entities),
                    "get_entity_state": (GetEntityState, entities.entity_state)}
        # Their own group, reentrant: a call that awaits the MuJoCo thread must not hold the
        # node's default (mutually exclusive) group, whose guard condition wakes the executor
        # when that thread is done (the await would wait forever).
        group = ReentrantCallbackGroup()
        for key, (kind, handler) in handlers.items():
            node.create_service(kind, SIMULATION_SERVICES[key], self._answering(handler),
                                callback_group=group)
        self._action = ActionServer(node, SimulateSteps, SIMULATE_STEPS_ACTION,
                                    self._simulate_steps, callback_group=group,
                                    goal_callback=lambda _: GoalResponse.ACCEPT,
                                    cancel_callback=lambda _: CancelResponse.ACCEPT)

    def _answering(self, handler: Callable) -> Callable:
        """A service's handler that answers whatever happens: a refusal it raises (WorldError,
        SpawnRefused) with its code; any other exception (a bug, the log says where)
        OPERATION_FAILED naming it, never left unanswered (rclpy would re-raise it out of the
        node's spin)."""
        async def answer(request, response):
            try:
                answered = handler(request, response)
                return await answered if inspect.isawaitable(answered) else answered
            except (WorldError, SpawnRefused) as refusal:  # the standard's code, and why
                response.result = _result(refusal.code, str(refusal))
                return response
            except Exception as error:  # noqa: BLE001 - answered, and logged with its trace
                self._node.get_logger().error(f"{handler.__name__} failed: "
                                              f"{traceback.format_exc()}")
                if hasattr(response, "result"):
                    response.result = _result("OPERATION_FAILED", f"the sim node failed: "
                                              f"{type(error).__name__}: {error}")
                return response
        return answer

    def stop(self) -> None:
        """The node is shutting down: a playing world pauses (its loop ends after the period
        under way), so that the MuJoCo thread can end."""
        if self._world.state == SimState.PLAYING:
            self._world.state = SimState.PAUSED

    @property
    def refused(self) -> int:
        """Commands to the spawned robot refused since the node started."""
        return self._topics.refused

    # --- state ------------------------------------------------------------------------------

    def _features(self, _request, response):
        response.features.features = list(FEATURES)
        response.features.spawn_formats = list(spawn.FORMATS)
        response.features.custom_info = CUSTOM_INFO
        return response

    def _get_state(self, _request, response):
        response.state.state = int(self._world.state)
        response.result = _result("OK")
        return response

    def _busy(self) -> str:
        """Why the world may not be changed now ("" where it may)."""
        if self._jumping():
            return "a jump of the jump/simulate action is queued or under way; wait or cancel it"
        if self._stepping:
            return "steps are under way (StepSimulation, SimulateSteps); wait or cancel them"
        return ""

    async def _set_state(self, request, response):
        world, target = self._world, request.state.state
        if target == SimulationState.STATE_QUITTING:
            response.result = _result("FEATURE_UNSUPPORTED", "state: QUITTING: the sim node "
                                      "is a node of the stack; stop the stack instead")
            return response
        if target not in tuple(SimState):
            response.result = Result(result=SetSimulationState.Response.INCORRECT_TRANSITION,
                                     error_message=f"state: {target} is not one to set "
                                     "(STOPPED 0, PLAYING 1, PAUSED 2)")
            return response
        if target == world.state:
            response.result = Result(result=SetSimulationState.Response.ALREADY_IN_TARGET_STATE,
                                     error_message=f"already {SimState(target).name}")
            return response
        busy = self._busy() or ("a change of state is under way (the play loop ending its "
                                "period); call again" if self._changing else "")
        if busy:
            response.result = _result("INCORRECT_STATE", busy)
            return response
        self._changing = True
        try:
            await self._change_to(SimState(target))
        finally:
            self._changing = False
        response.result = _result("OK")
        return response

    async def _change_to(self, target: SimState) -> None:
        """Play (the world steps on the MuJoCo thread until it is told otherwise), pause (that
        thread done with its last period when this returns) or stop (paused, its time and the
        robot's state back to their start)."""
        world = self._world
        was_playing = world.state == SimState.PLAYING
        world.state = target
        if target == SimState.PLAYING:
            self._playing = self._on_worker(self._play)
            return
        if was_playing and self._playing is not None:
            playing, self._playing = self._playing, None
            await playing
        if target == SimState.STOPPED:
            world.reset(SCOPE_TIME | SCOPE_STATE)  # the robot stays

    def _play(self) -> None:
        """The MuJoCo thread while playing: a control period at a time, paced to wall time
        times the real-time factor (on the sim time it stepped itself, so that a reset of the
        clock meanwhile changes nothing); a diverging robot, or any failure, pauses the world
        (the log says why)."""
        world = self._world
        started, played = time.monotonic(), 0.0  # [s] wall time; sim time stepped
        while world.state == SimState.PLAYING and self._running():
            factor = self._real_time_factor() or 1.0
            ahead = played / factor - (time.monotonic() - started)
            entity = world.entity
            if ahead > 0.0 or entity is None:
                time.sleep(min(max(ahead, 0.0), PLAY_SLICE) or PLAY_SLICE)
                continue
            try:
                played += self._run_steps(self._period_steps(entity)) * entity.timestep
            except Exception as error:  # noqa: BLE001 - the world pauses, the log says why
                world.state = SimState.PAUSED
                if self._running():  # else the node shut down under the period: nothing to say
                    self._node.get_logger().error(f"world paused: {error}")

    # --- stepping ---------------------------------------------------------------------------

    def _period_steps(self, entity) -> int:
        """The robot's steps in a control period (at least 1)."""
        return max(1, round(1.0 / (self._control_rate() * entity.timestep)))

    def _running(self) -> bool:
        return rclpy.ok(context=self._node.context)

    def _run_steps(self, steps: int, stop: Callable[[], bool] = lambda: False,
                   progress: Callable[[int], None] = lambda done: None) -> int:
        """`steps` steps, the robot's state and /clock out at the end of each control period
        and of the last steps; the steps done (fewer where `stop` said so, or the node shuts
        down, between periods). A period runs under the world's lock, its state published
        with it: a spawn, delete or reset comes between two periods."""
        world, done = self._world, 0
        while done < steps and not stop() and self._running():
            with world.lock:
                entity = world.entity
                if entity is None:
                    raise WorldError("OPERATION_FAILED", "steps: no robot to step; spawn one")
                chunk = min(self._period_steps(entity), steps - done)
                try:
                    world.advance(chunk)
                except WorldError as error:
                    raise WorldError(error.code, f"{error}; {done} of {steps} steps had "
                                     "run") from None
                done += chunk
                self._topics.publish(entity)
                self._clock_pub.publish(Clock(clock=convert.stamp(world.time)))
            progress(done)
        return done

    def _step_refusal(self, steps: int, limit: float) -> tuple[str, str]:
        """Why `steps` steps may not run now: the result code and message ("" where they may)."""
        if self._world.state != SimState.PAUSED:
            return "INCORRECT_STATE", (f"the simulation is {self._world.state.name}: it steps "
                                       "only while PAUSED (SetSimulationState)")
        if self._jumping():
            return "INCORRECT_STATE", self._busy()
        if steps < 1 or self._world.entity is None or steps > limit:
            return "OPERATION_FAILED", self._bad_steps(steps)
        return "", ""

    async def _step(self, request, response):
        steps = int(request.steps)
        code, refusal = self._step_refusal(steps, MAX_SERVICE_STEPS)
        if code:
            response.result = _result(code, refusal)
            return response
        self._stepping += 1
        try:
            await self._on_worker(lambda: self._run_steps(steps))
            response.result = _result("OK")
        except WorldError as error:
            response.result = _result(error.code, str(error))
        finally:
            self._stepping -= 1
        return response

    def _bad_steps(self, steps: int) -> str:
        if steps < 1:
            return "steps: 0 asks for nothing; give 1 or more"
        if self._world.entity is None:
            return "steps: no robot to step; spawn one (SpawnEntity)"
        return (f"steps: {steps} is more than one call runs ({MAX_SERVICE_STEPS}); use the "
                f"SimulateSteps action, which reports its progress and can be cancelled")

    async def _simulate_steps(self, goal_handle):
        steps = int(goal_handle.request.steps)
        result = SimulateSteps.Result()
        code, refusal = self._step_refusal(steps, math.inf)
        if code:
            result.result = _result(code, refusal)
            goal_handle.abort()
            return result
        next_feedback = [0.0]

        def progress(done: int) -> None:
            if time.monotonic() >= next_feedback[0] or done == steps:
                next_feedback[0] = time.monotonic() + STEPS_FEEDBACK_PERIOD
                goal_handle.publish_feedback(SimulateSteps.Feedback(
                    completed_steps=done, remaining_steps=steps - done))

        self._stepping += 1
        try:
            done = await self._on_worker(lambda: self._run_steps(
                steps, lambda: goal_handle.is_cancel_requested, progress))
        except WorldError as error:
            result.result = _result(error.code, str(error))
            goal_handle.abort()
            return result
        finally:
            self._stepping -= 1
        if done < steps:
            result.result = _result("OPERATION_FAILED", f"cancelled after {done} of {steps} "
                                    "steps")
            goal_handle.canceled()
        else:
            result.result = _result("OK")
            goal_handle.succeed()
        return result

