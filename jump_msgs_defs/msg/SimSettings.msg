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
