# The measured outcome of one simulated jump. Everything measured comes from MuJoCo's state,
# never from the model's equations. Times are sim time since the start of the run [s].
uint8 STATUS_OK = 0          # the jump ran to the end
uint8 STATUS_REJECTED = 1    # the goal was refused (invalid design or settings), see message
uint8 STATUS_NO_JUMP = 2     # the robot never left the ground
uint8 STATUS_DIVERGED = 3    # the simulation diverged (NaN, or a MuJoCo warning), see message
uint8 STATUS_CANCELLED = 4   # the goal was cancelled half way
uint8 STATUS_TIMEOUT = 5     # sim time ran out before the run ended
uint8 STATUS_FAILED = 6      # the sim node could not run the goal (a fault of its own), see message

std_msgs/Header header       # stamp: sim clock (/clock) at the end of the run; nothing ran: the sim clock then
string design_id
uint8 status                 # STATUS_*
string message
Design design                # the design simulated, echoed
SimSettings settings         # the settings used

float64 h_max                # apex of the centre of mass above its lift-off height [m]
float64 jump_rate            # h_max / l_acc [-]
float64 v_liftoff            # centre-of-mass velocity at lift-off [m/s]
float64 v_stroke_end         # body velocity just before the catch [m/s]
float64 e_los                # v_liftoff / v_stroke_end, velocity ratio across the catch [-]
float64 peak_leg_load_stroke   # peak compressive force in the leg column, stroke and catch [N]
float64 peak_leg_load_landing  # peak compressive force in the leg column at landing [N]; 0 without landing
float64 leg_load_margin_stroke   # buckling_load / peak_leg_load_stroke [-]
float64 leg_load_margin_landing  # buckling_load / peak_leg_load_landing [-]; 0 without landing

float64 t_stroke_start       # actuator on [s]
float64 t_catch              # end stop reached [s]
float64 stroke_time          # t_catch - t_stroke_start [s]
float64 peak_actuator_force  # largest actuator force along the stroke during the push [N]
float64 peak_actuator_power  # largest actuator power (force x stroke speed) during the push [W]
float64 t_liftoff            # foot leaves the ground [s]
float64 t_apex               # centre of mass at its highest [s]
float64 t_touchdown          # foot back on the ground [s]; 0 without landing
float64 t_settled            # at rest again [s]; 0 without landing: when both joints' speeds
                             # have stayed below 1e-4 of the lift-off speed for 50 ground-
                             # contact time constants (checked every 256 steps after impact)

uint32 steps                 # MuJoCo steps taken
uint32 flight_steps          # of which RK4 steps in free flight
float64 sim_time             # sim time the run covered [s]
float64 wall_time            # wall-clock time of the run [s]
uint32 commands              # outside control: commands applied, one a control period [-]; 0 under the sim's own
uint32 commands_clipped      # of which beyond what the actuator gives at that speed, applied at its limit [-]
string mujoco_version
