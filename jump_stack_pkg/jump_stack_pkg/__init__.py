"""What every node and client of the jump stack shares, and nothing of the physics.

- `wire`: every topic, service and action name beside its QoS (`qos`), and the parameters
  each node declares, so that nodes, clients and launchers agree on one contract.
- `runtime`: the Jazzy main() of every node (signals at any moment of start-up, the launcher's
  death).
- `diagnostics`: each node's status on /diagnostics, every second.
- `client`: the typed clients of the stack for scripts (`StackClient`: design, simulate,
  sweep, verdicts).
"""
