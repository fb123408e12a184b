# How a jump was (or is to be) simulated. In a goal, 0 means "the sim node's parameter".
uint8 LANDING_DEFAULT = 0    # goal only: the sim node's parameter landing_mode
uint8 LANDING_NONE = 1       # stop at the apex, no landing simulated
uint8 LANDING_BRAKE = 2      # land with the stroke as shock absorber: body braked by the actuator at up to F
uint8 LANDING_LOCKED = 3     # land with the stroke locked: the whole robot strikes through the leg

float64 force_scale          # actuator delivers force_scale * F [-]; 0 = node parameter
float64 timestep             # MuJoCo timestep (Euler) on the ground and at impacts [s]; 0 = the node's policy (from the robot's time scales)
float64 flight_timestep      # MuJoCo timestep (RK4) in free flight [s]; 0 = the node's policy (sqrt(l/g)/100, at most the sample period)
uint8 landing_mode           # LANDING_*
float64 contact_stiffness    # ground contact stiffness used [N/m] (result only: the leg's axial stiffness E*A/l, in series with a foot's)
float64 stop_stiffness       # end-stop stiffness used [N/m] (result only: = leg axial stiffness E*A/l)
float64 contact_damping_ratio  # damping ratio of the end stops, and of the ground contact without a foot [-] (result only; 1 = critical; a foot's contact has the design's zeta_foot)
float64 max_sim_time         # sim time limit [s]; 0 = node's policy

# Who drives the stroke. Under outside control the sim settles the standing robot, then takes
# the stroke force [N] from commands on stroke_effort_controller/commands (std_msgs/
# Float64MultiArray, one value), one a control period, clipped to what the actuator gives;
# /joint_states goes out at the start of every period. The phases only observe and measure.
uint8 CONTROL_DEFAULT = 0    # goal only: the sim node's parameter control
uint8 CONTROL_CANNED = 1     # the sim pushes, catches, holds and brakes by itself
uint8 CONTROL_EXTERNAL = 2   # an outside controller commands the stroke force
uint8 control                # CONTROL_*
float64 control_rate         # commands taken per second of sim time [Hz]; 0 = node parameter
uint8 LOCKSTEP_DEFAULT = 0   # goal only: the sim node's parameter lockstep
uint8 LOCKSTEP_ON = 1        # the sim waits for the command that answers each period's state
uint8 LOCKSTEP_OFF = 2       # the newest command holds (a real-time run)
uint8 lockstep               # LOCKSTEP_*
float64 command_timeout      # wall time a run waits for a command, or runs without one, before it ends [s]; 0 = node parameter
string controller            # the controller node handed each run's URDF as its robot_description parameter, and awaited, before the run; "" = node parameter (its "" = none)
