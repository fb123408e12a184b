# A simulation's state, as SetSimulationState asks for it and GetSimulationState reports it.

uint8 STATE_STOPPED = 0        # not stepping, at its start; may be played or paused
uint8 STATE_PLAYING = 1        # stepping
uint8 STATE_PAUSED = 2         # not stepping, where it stopped; may be stepped
uint8 STATE_QUITTING = 3       # the simulator is closing
uint8 STATE_NO_WORLD = 4       # no world loaded
uint8 STATE_LOADING_WORLD = 5  # a world loading
uint8 state
