# Every state sample of one jump, at the sim node's sample_rate of sim time, in one message
# published when the run ends: a subscriber that misses none of these has every sample.
# Between the samples on that grid, the states at each phase event (the run's last: SETTLED
# or ENDED) and at the landing's largest leg load (an impact the grid's samples miss).
# The arrays have one entry per state, in time order; each float64 array is the JumpState
# field of the same name.
std_msgs/Header header           # stamp: the sim clock at the run's end, as its JumpResult's
string design_id
builtin_interfaces/Time start    # the sim clock at the run's start (time[] counts from here)
float64 sample_period            # [s] of sim time between samples (0: the run took none)
float64[] time                   # sim time since the run started [s]
uint8[] phase                    # JumpState.PHASE_*
float64[] body_height            # [m]
float64[] body_velocity          # [m/s]
float64[] leg_height             # foot (bottom end of the column) [m]
float64[] leg_velocity           # [m/s]
float64[] stroke                 # [m]
float64[] com_height             # [m]
float64[] com_velocity           # [m/s]
float64[] ground_force           # [N]
float64[] leg_force              # compressive axial force in the column at the foot [N]
float64[] actuator_force         # [N]
