# The outcome of a call: one of the codes below (a service may add its own, from 101 on) and,
# where it helps, why.

uint8 RESULT_FEATURE_UNSUPPORTED = 0  # this simulator does not do that (GetSimulatorFeatures)
uint8 RESULT_OK = 1
uint8 RESULT_NOT_FOUND = 2            # no such entity, or nothing matches the input
uint8 RESULT_INCORRECT_STATE = 3      # not in this simulation state (e.g. a step while playing)
uint8 RESULT_OPERATION_FAILED = 4     # supported and well formed, but it failed: error_message

uint8 result
string error_message
