# Layer 5: processes. Each is a thin adapter over the model libraries and the messaging layer.
add_subdirectory(cli)       # what every command line shares (bounded --config, decimal integers)
add_subdirectory(process)   # what the formation processes share (options, exit codes, scenario loading)
add_subdirectory(formsim)   # umbrella: formsim env …, formsim run …
add_subdirectory(probe)     # formsim-probe: publish/watch the formation topics
add_subdirectory(vehicle)     # formsim-vehicle: one spacecraft of a formation (docs/LOCKSTEP.md)
add_subdirectory(coordinator) # formsim-coordinator: group coordinator and lockstep time master
