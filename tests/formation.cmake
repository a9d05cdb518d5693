# Formation tests: the lockstep over DDS (docs/LOCKSTEP.md) with real processes. Driver:
# formation/formation.sh (one case per test), figures checked by formation/check.py.
#
# Isolation: every test has its own DDS domain (formation tests own 60-99; the launcher picks from
# 10-59 by itself, under a lock, when no --domain is given) and runs its processes in its own
# session, killed by pid on exit whatever happens. Bounds: ctest TIMEOUT per test, and every
# command in the driver has its own `timeout`; the processes have start-up and tick timeouts too.
# Simulated durations are those of the scenario files (100-400 s, i.e. 1 000-4 000 ticks); the
# real-time cases run at 6-40x. The whole set takes about 65-70 s on 2 cores with ctest -j2 (also
# with two CPU hogs running beside it).
if(NOT TARGET formsim-vehicle OR NOT TARGET formsim-coordinator OR NOT TARGET formsim-probe)
  return()
endif()

set(_fm_driver ${CMAKE_CURRENT_SOURCE_DIR}/formation/formation.sh)
set(_fm_next_domain 60)

# formsim_formation_test(<name> <timeout s> <case> [case arguments...])
function(formsim_formation_test name timeout case)
  add_test(NAME ${name}
           COMMAND bash ${_fm_driver} --case ${case} --build ${PROJECT_BINARY_DIR} --source ${PROJECT_SOURCE_DIR}
                   --domain ${_fm_next_domain} ${ARGN})
  set_tests_properties(${name} PROPERTIES LABELS "multiprocess;formation" TIMEOUT ${timeout})
  math(EXPR _next "${_fm_next_domain} + 1")
  set(_fm_next_domain ${_next} PARENT_SCOPE)
endfunction()

# In process, over Fast DDS, over Cyclone DDS and mixed: one telemetry_sha256.
formsim_formation_test(formation_hash_fastdds_cyclonedds_mixed_inprocess 240 hashes)

# Each strategy converges, over DDS as in process (same hash). Limits: final largest pairwise angle
# and every vehicle's final target error below 0.05 deg, five times Santos's MEKF attitude
# estimation RMS from a good start (0.0094 deg, §VIII): a vehicle cannot point better than it
# knows its attitude, and the paper's figures end at that noise floor (measured here 0.005-0.017
# deg and 0.001-0.013 deg). Alignment (every pair < 1 deg for good) before the stated time, a
# regression guard about 1.2-1.3x the measured 76.6 (converse), 119.8 (independent), 183.8
# (leader), 215.9 s (chief-first and deputies-relative), 115.2 s (six vehicles). The paper's order
# of the strategies (converse fastest, Fig. 18) is asserted, paired per seed, in process by
# tests/scenarios/scenario_figures_test.cpp (Figures.ConverseIsTheFastestStrategy...).
formsim_formation_test(formation_strategy_independent 120 strategy formation-independent cyclonedds
                       --max-angle 0.05 --target-error 0.05 --aligned-before 150 --phase 0)
formsim_formation_test(formation_strategy_leader_following 120 strategy formation-leader fastdds
                       --max-angle 0.05 --target-error 0.05 --aligned-before 250 --phase 0)
formsim_formation_test(formation_strategy_chief_first 120 strategy formation-chief-first mixed
                       --max-angle 0.05 --target-error 0.05 --aligned-before 250 --phase 2)
formsim_formation_test(formation_strategy_converse 120 strategy formation-converse cyclonedds
                       --max-angle 0.05 --target-error 0.05 --aligned-before 100 --phase 4)
formsim_formation_test(formation_strategy_deputies_relative 120 strategy formation-deputies-relative mixed
                       --max-angle 0.05 --target-error 0.05 --aligned-before 250 --phase 2)
formsim_formation_test(formation_strategy_six_vehicles 150 strategy formation-six mixed
                       --max-angle 0.05 --target-error 0.05 --aligned-before 150 --phase 4)
# formation-converse with a magnetometer in the chief's MEKF (issue 12): every process evaluates
# IGRF-14 itself; same hash over DDS, and the converse figures of formation-converse (76.6 s).
formsim_formation_test(formation_strategy_converse_magnetometer 120 strategy formation-magnetometer mixed
                       --max-angle 0.05 --target-error 0.05 --aligned-before 100 --phase 4)

# 32 vehicles (the largest formation: 31 LOS per state, 32 targets per sample), 300 ticks, on Cyclone:
# the in-process hash. Not mixed or on Fast DDS at this size: there a Fast DDS vehicle stalled (alive,
# no state for 30 s) in 3 of 5 runs at 32, and 24 mixed hung for 240 s in a CI run
# (docs/LOCKSTEP.md "Scale"; not diagnosed). That a state with more than 16 lines of sight crosses
# vendors bit for bit is a messaging unit test (31 LOS, Fast DDS <-> Cyclone).
formsim_formation_test(formation_scale_thirtytwo_vehicles 300 scale bench/formation/formation-thirtytwo.toml cyclonedds)

# Relative attitude (Fig. 15) within a factor 2 of σ21, σ13, σ32 = 0.0015, 0.0015, 0.0014 deg.
formsim_formation_test(formation_relative_attitude_rms 120 relative)

# Start order: coordinator last, and shuffled (seed 5: vehicle-3, vehicle-1, coordinator, vehicle-2; seed 7
# would shuffle into the default order, which the order case refuses), 0.4 s apart.
formsim_formation_test(formation_start_order_reverse 120 order --order reverse --start-stagger 0.4)
formsim_formation_test(formation_start_order_random 120 order --order random --order-seed 5 --start-stagger 0.4)

# A vehicle killed mid-run: noticed within 1 s (coordinator's clock), decision in coordinator.csv,
# the other two finish.
formsim_formation_test(formation_vehicle_lost 120 vehicle-lost)
# Alone: its 0.7 s loss timeout judges wall-clock silence, and a CPU-heavy neighbour (the docker
# test) once starved a live vehicle for 0.51 s under the former 0.5 s.
set_tests_properties(formation_vehicle_lost PROPERTIES RUN_SERIAL TRUE)
# Faults (docs/LOCKSTEP.md "Faults"): the acceptance command on each vendor setting: the active
# coordinator and two vehicles SIGKILLed, the standby takes over, the vehicles resume from their
# journals; three recovered faults, the in-process hash.
formsim_formation_test(formation_faults_mixed 180 faults mixed)
formsim_formation_test(formation_faults_cyclonedds 180 faults cyclonedds)
formsim_formation_test(formation_faults_fastdds 180 faults fastdds)
# Seeded chaos: six random kills (both coordinators among them), one at a time -> the in-process hash.
formsim_formation_test(formation_chaos_seeded 240 chaos 1 mixed)
# The standby and then the primary killed, no restarts: the vehicles stop by themselves, telemetry intact.
formsim_formation_test(formation_no_coordinator_left 120 no-coordinator-left)
# A vehicle that never starts: the coordinator fails after its start-up timeout naming it.
formsim_formation_test(formation_vehicle_missing 90 vehicle-missing)
# Forged samples of every kind and a duplicate vehicle process: rejected, counted, logged; same hash.
formsim_formation_test(formation_bad_samples_rejected 150 bad-samples)
set_tests_properties(formation_bad_samples_rejected PROPERTIES RUN_SERIAL TRUE)  # real time + hash: as the loss test
# Ctrl-C stops every process.
formsim_formation_test(formation_launcher_interrupt 90 interrupt)
# The README's main command, verbatim.
formsim_formation_test(formation_readme_command 120 readme)
# `formsim run … | cat`: progress lines during the run, decisions as they happen, -q.
formsim_formation_test(formation_progress_lines 150 progress)

# Unit tests without DDS traffic: the processes' conversions carry sim/ values bit for bit; a
# summary after a vehicle was lost.
formsim_unit_test(formation_unit_test
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/formation/convert_test.cpp
          ${CMAKE_CURRENT_SOURCE_DIR}/formation/summary_after_loss_test.cpp
          ${PROJECT_SOURCE_DIR}/apps/vehicle/convert.cpp
          ${PROJECT_SOURCE_DIR}/apps/coordinator/convert.cpp
  DEPS formsim::sim formsim::messaging
  LABELS formation)
if(TARGET formation_unit_test)
  target_include_directories(formation_unit_test PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(formation_unit_test PRIVATE FORMSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

# No process of a run writes over another's outputs (a second launcher or coordinator on one --out).
# Domain 99: the last of the formation tests' range, not taken by formsim_formation_test above.
add_test(NAME formation_outputs_not_overwritten
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/formation/outputs.sh --build ${PROJECT_BINARY_DIR}
                 --source ${PROJECT_SOURCE_DIR} --domain 99)
set_tests_properties(formation_outputs_not_overwritten PROPERTIES LABELS "multiprocess;formation" TIMEOUT 240)
