"""jumpctl: the robot designer's command line into the jump stack.

  jumpctl design --jump-rate J --leg-length L [--mass-rate M] [--set NAME=VALUE ...]
                 [--sizing paper|strict] [--solve-foot] [--json] [--service]
  jumpctl export --jump-rate J --leg-length L [--mass-rate M] [--urdf FILE] [--mjcf FILE]
  jumpctl jump   --jump-rate J --leg-length L [--mass-rate M] [--force-scale S] [--strict]
                 [--render FILE.png|gif|mp4 [--slow-motion S]] [--record BAG]
                 [--trajectory FILE.csv] [--json] [--namespace NS]
                 [--control canned|external [--controller NODE] [--no-lockstep] ...]
  jumpctl sweep  --jump-rate V --leg-length V [--mass-rate V] [--workers N] [--out FILE.csv]
                 [--resume] [--record BAG] [--namespace NS]
  jumpctl sweep  --figure 5|8 [--out DIR]
  jumpctl up     [--auto] [--param NODE:NAME=VALUE] [--params-file FILE.yaml] [--record BAG]
                 [--namespace NS]
  jumpctl down   [--namespace NS]
  jumpctl plot   [--out DIR]

`design` and `export` answer from the design library in this process (`design --service`:
from the design node); `sweep` runs the sweep library (here or on a local Dask cluster, or
--scheduler). `jump` talks to the running stack over ROS 2; where none answers within a few
seconds it starts the nodes it needs for the one call. `down` stops the stack a `jumpctl up`
runs elsewhere. Exit status: 0 success (jump: the verdict passed), 1 the verdict failed, 2 the
input was refused.
"""

from __future__ import annotations

import argparse
import sys

from jump_design_pkg.errors import Refused
from jump_design_pkg.quantities import CONSTANT_FIELDS, SIZINGS
from jump_sim_pkg.cli.calls import EXIT_FAILED, EXIT_OK, EXIT_REFUSED
from jump_sim_pkg.cli.checks import number, ratio
from jump_sim_pkg.cli.commands import (cmd_design, cmd_down, cmd_export, cmd_jump, cmd_plot,
                                      cmd_sweep, cmd_up)
from jump_sim_pkg.core.outcome import CONTROL_NAMES, LANDING_NAMES


def design_args(p: argparse.ArgumentParser) -> None:
    """Add the options that state one design request, shared by design, export and jump."""
    p.add_argument("--jump-rate", type=number, help="J^ = h_max / l_acc to reach [-]")
    p.add_argument("--leg-length", type=number, required=True, help="leg length l [m]")
    p.add_argument("--mass-rate", type=number, default=0.0,
                   help="m^ = m_b / m_l [-]; omitted or 0: the optimum")
    p.add_argument("--force-mass-rate", type=number, default=0.0,
                   help="instead of --jump-rate: the F^ the actuator has [-]")
    p.add_argument("--set", action="append", metavar="NAME=VALUE",
                   help="a design constant for this request: "
                        + " ".join(CONSTANT_FIELDS))
    p.add_argument("--sizing", choices=SIZINGS, default="paper",
                   help="leg diameter: paper, eq. (13) (default), or strict: the smallest "
                        "that carries k_saf times the design, stroke and landing loads")
    p.add_argument("--solve-foot", action="store_true",
                   help="give the robot the stiffest foot (k_foot) that keeps its braked "
                        "landing load within P_buc / k_saf (0: it needs none)")
    motor_args(p)
    p.add_argument("--json", action="store_true", help="one JSON object, SI units")


def motor_args(p: argparse.ArgumentParser) -> None:
    """Add --motor and --ratio: a DC motor through a transmission instead of the ideal force."""
    p.add_argument("--motor", metavar="NAME|FILE.yaml",
                   help="a DC motor drives the stroke: a motor of the catalog by name, or a "
                        "YAML mapping of voltage [V], torque_constant [N m/A], resistance "
                        "[Ohm], rotor_inertia [kg m^2], mass [kg], optional peak_current [A], "
                        "inductance [H], gear_efficiency [-]")
    p.add_argument("--ratio", type=ratio, default=None, metavar="N|optimal",
                   help="the transmission's ratio [rad of motor per m of stroke], or optimal "
                        "(the default with --motor: the ratio that jumps highest)")


def namespace_arg(p: argparse.ArgumentParser) -> None:
    """Add --namespace, the stack a command that talks to the running stack addresses."""
    p.add_argument("--namespace", default="", metavar="NS",
                   help="the stack's namespace (jumpctl up --namespace NS), where its "
                        "relative names resolve: NS/jump/simulate, ...; default the root")


def _add_design_parser(sub) -> None:
    """Add `jumpctl design`: one design, from the library here or from the design node."""
    p = sub.add_parser("design", help="design a robot (the design library, in this process)")
    design_args(p)
    p.add_argument("--service", action="store_true",
                   help="ask the design node instead (its parameters are the defaults of "
                        "the constants; one is started for the call if none runs)")
    namespace_arg(p)
    p.set_defaults(func=cmd_design)


def _add_export_parser(sub) -> None:
    """Add `jumpctl export`: the designed robot written as URDF and/or MJCF files."""
    p = sub.add_parser("export", help="the designed robot as URDF and MJCF files, SI units")
    design_args(p)
    p.add_argument("--urdf", metavar="FILE.urdf", help="write the robot's URDF here")
    p.add_argument("--mjcf", metavar="FILE.xml", help="write the sim's MuJoCo model here")
    p.set_defaults(func=cmd_export)


def _add_jump_parser(sub) -> None:
    """Add `jumpctl jump`: design, simulate and judge one jump on the stack."""
    p = sub.add_parser("jump", help="design, simulate and judge one jump")
    design_args(p)
    p.add_argument("--force-scale", type=number, default=None,
                   help="the actuator delivers force_scale * F [-] (default: the node's, 1)")
    p.add_argument("--landing", choices=tuple(LANDING_NAMES), default=None,
                   help="landing model (default: the sim node's parameter, brake)")
    _control_args(p)
    p.add_argument("--render", metavar="FILE.png|gif|mp4",
                   help="also film the jump: a filmstrip and a height plot (.png) or a video "
                        "(.gif, .mp4, 30 frames a second)")
    p.add_argument("--slow-motion", type=number, default=1.0, metavar="S",
                   help="a video plays S times slower than real time (default 1)")
    p.add_argument("--trajectory", metavar="FILE.csv",
                   help="write every state sample of the run (the sim node's sample_rate, "
                        "1 kHz of sim time by default) as CSV, SI units")
    p.add_argument("--strict", action="store_true",
                   help="exit 0 only when the prediction held and the leg holds too")
    p.add_argument("--record", metavar="BAG[.mcap]",
                   help="record everything the stack publishes for this jump into a new "
                        "rosbag2 bag folder BAG (MCAP storage, BAG/BAG.mcap)")
    namespace_arg(p)
    p.set_defaults(func=cmd_jump)


def _control_args(p) -> None:
    """jumpctl jump's outside control: who drives the stroke and how it is met."""
    g = p.add_argument_group("outside control", "the stroke force from a controller of yours, "
                             "on stroke_effort_controller/commands (std_msgs/Float64MultiArray, "
                             "one value [N]), answering each /joint_states")
    g.add_argument("--control", choices=tuple(CONTROL_NAMES), default=None,
                   help="canned: the sim pushes, catches and brakes by itself; external: a "
                        "controller does (default: the sim node's parameter, canned)")
    g.add_argument("--control-rate", type=number, default=None, metavar="HZ",
                   help="control periods per second of sim time (default: the node's, 1000)")
    g.add_argument("--no-lockstep", action="store_true",
                   help="do not wait for each period's command: the newest holds")
    g.add_argument("--command-timeout", type=number, default=None, metavar="S",
                   help="wall seconds without a command that end the run (default: the "
                        "node's, 5)")
    g.add_argument("--controller", metavar="NODE",
                   help="a controller node handed each run's URDF as its robot_description, "
                        "and awaited, before the run (e.g. reference_controller, "
                        "python3 -m jump_sim_pkg.ros.reference_controller)")


def _add_sweep_parser(sub) -> None:
    """Add `jumpctl sweep`: a grid of designs (or a paper figure) simulated and judged."""
    p = sub.add_parser(
        "sweep", help="design, simulate and judge a grid of designs (CSV or JSON lines)",
        description="Each of --jump-rate, --force-mass-rate, --leg-length, --mass-rate, "
                    "--force-scale and (with --motor) --ratio takes a number, a comma list "
                    "(0.4,2) or a range START:STOP:COUNT[:lin|:log] (lin by default); the "
                    "grid is their product. "
                    "By default it times its first designs in this process and goes on "
                    "here, or on a local Dask cluster of one worker per core where that "
                    "finishes sooner, its start included (the summary line says which and "
                    "why); --workers N asks for N local workers (1: this process), "
                    "--scheduler ADDR (or $DASK_SCHEDULER_ADDRESS) for a cluster already up. "
                    "Exit 0 when every row passed, 1 when any failed, 2 when refused.")
    p.add_argument("--jump-rate", metavar="V", help="J^ values [-]")
    p.add_argument("--force-mass-rate", metavar="V", help="instead of --jump-rate: F^ values [-]")
    p.add_argument("--leg-length", metavar="V", help="l values [m]")
    p.add_argument("--mass-rate", metavar="V", help="m^ values [-]; 0 or omitted: the optimum")
    p.add_argument("--force-scale", metavar="V", help="force_scale values [-] (default 1)")
    p.add_argument("--motor", metavar="NAME|FILE.yaml",
                   help="a DC motor drives every row's stroke (as `design --motor`)")
    p.add_argument("--ratio", metavar="V",
                   help="with --motor: transmission ratios [rad/m], an axis like the others "
                        "(20:400:30:log), or optimal (the default)")
    p.add_argument("--set", action="append", metavar="NAME=VALUE",
                   help="a design constant for every row: " + " ".join(CONSTANT_FIELDS))
    p.add_argument("--landing", choices=tuple(LANDING_NAMES), default=None,
                   help="landing model (default brake)")
    p.add_argument("--sizing", choices=SIZINGS, default="paper",
                   help="every row's leg: paper, eq. (13) (default), or strict")
    p.add_argument("--workers", type=int, default=None,
                   help="local Dask workers; 1 = in this process (default: chosen, in this "
                        "process or on a local cluster of one worker per core, whichever its "
                        "first designs' pace says finishes sooner; the summary line says "
                        "which and why)")
    p.add_argument("--scheduler", metavar="ADDR", default=None,
                   help="an existing Dask scheduler, e.g. tcp://host:8786")
    p.add_argument("--out", metavar="FILE.csv",
                   help="write the table here, FILE.csv (with --json: FILE.jsonl; with "
                        "--figure: the folder of the PNG). Rows go into FILE.csv.partial as "
                        "they complete; FILE.csv is replaced whole once every row is done")
    p.add_argument("--resume", action="store_true",
                   help="continue the interrupted sweep whose rows FILE.csv.partial holds "
                        "(the same grid and settings): only the rows it lacks are run")
    p.add_argument("--json", action="store_true",
                   help="one JSON object per row, as `jumpctl jump --json` prints")
    p.add_argument("--figure", type=int, choices=[5, 8], default=None,
                   help="the paper's Fig. 5 or Fig. 8 by simulation (PNG into --out DIR)")
    p.add_argument("--record", metavar="BAG[.mcap]",
                   help="run the grid through the stack's sweep node (the stack's monitor "
                        "judges each row too, on /jump/verdict) and record everything the "
                        "stack publishes meanwhile into a new rosbag2 bag folder BAG (MCAP "
                        "storage)")
    namespace_arg(p)
    p.set_defaults(func=cmd_sweep)


def _add_up_parser(sub) -> None:
    """Add `jumpctl up`: the whole stack in the foreground."""
    p = sub.add_parser("up", help="run the whole stack in the foreground until Ctrl-C")
    p.add_argument("--auto", action="store_true", help="simulate every design answered")
    p.add_argument("--param", action="append", default=[], metavar="NODE:NAME=VALUE")
    p.add_argument("--params-file", metavar="FILE.yaml",
                   help="ROS 2 parameters YAML (node names or /** with ros__parameters), as "
                        "the launch file's params_file takes; --param items override it")
    p.add_argument("--record", metavar="BAG[.mcap]",
                   help="record everything the stack publishes, until it stops, into a new "
                        "rosbag2 bag folder BAG (MCAP storage, BAG/BAG.mcap)")
    namespace_arg(p)
    p.set_defaults(func=cmd_up)


def _add_down_parser(sub) -> None:
    """Add `jumpctl down`: stop the stack a `jumpctl up` runs elsewhere."""
    p = sub.add_parser("down", help="stop the stack `jumpctl up` runs (another terminal, a "
                                    "background job) in this ROS domain and namespace")
    namespace_arg(p)
    p.set_defaults(func=cmd_down)


def _add_plot_parser(sub) -> None:
    """Add `jumpctl plot`: the paper's figures from the design library, and the motors'."""
    p = sub.add_parser("plot", help="PNGs of the paper's figures 4, 6, 7 and 8 (the design "
                                    "library), and the gear-ratio study and the constant-W/kg "
                                    "motor families (prediction and MuJoCo jumps)")
    p.add_argument("--out", default="out/plots", help="output folder")
    p.set_defaults(func=cmd_plot)


def build_parser() -> argparse.ArgumentParser:
    """jumpctl's argument parser: one subcommand each, in the order --help lists them."""
    parser = argparse.ArgumentParser(prog="jumpctl", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = parser.add_subparsers(dest="command", required=True)
    for add_parser in (_add_design_parser, _add_export_parser, _add_jump_parser,
                       _add_sweep_parser, _add_up_parser, _add_down_parser,
                       _add_plot_parser):
        add_parser(sub)
    return parser


def main(argv=None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return args.func(args)
    except Refused as error:
        print(f"jumpctl: refused: {error}", file=sys.stderr)
        return EXIT_REFUSED
    except RuntimeError as error:
        print(f"jumpctl: {error}", file=sys.stderr)
        return EXIT_FAILED
    except KeyboardInterrupt:
        return 130
    except BrokenPipeError:  # output piped into e.g. `head`, which closed early
        sys.stderr.close()
        return EXIT_OK


def jump_stack(argv=None) -> int:
    """The jump_stack executable (`ros2 run jump_sim_pkg jump_stack`): `jumpctl up`."""
    return main(["up", *(sys.argv[1:] if argv is None else argv)])


if __name__ == "__main__":
    sys.exit(main())
