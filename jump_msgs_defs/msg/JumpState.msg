# State of a simulated jump at one instant. header.stamp is in sim time (seconds since the
# run started). Heights are above the ground plane, velocities positive upwards.
uint8 PHASE_CROUCHED = 0   # at rest, stroke closed, actuator off
uint8 PHASE_STROKE = 1     # actuator pushing the body along the stroke, leg on the ground
uint8 PHASE_FLIGHT = 2     # caught at the end stop and off the ground
uint8 PHASE_LANDING = 3    # leg back on the ground, still moving
uint8 PHASE_SETTLED = 4    # at rest again (or the run stopped at the apex)
uint8 PHASE_ENDED = 5      # the run stopped before settling (diverged, cancelled, out of
                           # time, never left the ground): the JumpResult says why

std_msgs/Header header
string design_id
uint8 phase                # PHASE_*
float64 body_height        # height of the body's centre of mass [m]
float64 body_velocity      # [m/s]
float64 leg_height         # height of the leg's foot (bottom end of the column) [m]
float64 leg_velocity       # [m/s]
float64 stroke             # stroke extension, 0 = crouched, l_acc = full [m]
float64 com_height         # height of the robot's centre of mass [m]
float64 com_velocity       # [m/s]
float64 ground_force       # normal force of the ground on the foot [N]
float64 leg_force          # compressive axial force in the leg column at the foot [N]
float64 actuator_force     # force the actuator applies along the stroke [N]
