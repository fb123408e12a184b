"""The simulation of designed jumping robots, in three wings:

- `core`: the physics, with no ROS in it: the robot (MjSpec), the simulation's named
  readouts and controls, the stepper and the jump's phases, the outcome, judging, sweeps,
  export and rendering.
- `ros`: the nodes (sim, monitor, sweep), their message conversions, markers, recording and
  the stack launcher; each node imports the core and the wire contract
  (jump_stack_pkg.wire), never another node.
- `cli`: jumpctl, split by what it does (its commands, the calls it makes, how it prints),
  and its daemon.
"""
