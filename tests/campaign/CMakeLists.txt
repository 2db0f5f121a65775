# Campaigns (fixtures/campaigns/README.md): the loader's errors, its scale
# (100,000 runs x 16 parameters), the truncnormal draws' moments, a local
# campaign with -j 1 and -j 2 and its reproduce commands, the drag
# sensitivity, and the same on a single-node Slurm cluster (label slurm,
# skipped without Slurm); the job pool's unit tests, and a campaign
# interrupted then resumed.
add_test(NAME campaign_loader
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/loader_errors.sh $<TARGET_FILE:hugbench>
          ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/loader)
add_test(NAME campaign_loader_scale
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/loader_scale.sh $<TARGET_FILE:hugbench>
          ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/scale)
add_test(NAME campaign_local
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/campaign_local.sh $<TARGET_FILE:hugbench>
          ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/local)
add_test(NAME campaign_sensitivity
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/sensitivity.sh $<TARGET_FILE:hugbench>
          ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/sensitivity)
# What a campaign refuses or does safely with hostile input (guards.sh: one
# case a test): terminal escapes, a 1103-byte working directory, a DIR in
# use, shard K/N, inputs changed since the plan, Slurm option values.
foreach(_case escape deep lock shard inputs slurm-args)
  add_test(NAME campaign_guard_${_case}
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/guards.sh $<TARGET_FILE:hugbench>
            ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/guard-${_case} ${_case})
  set_tests_properties(campaign_guard_${_case} PROPERTIES LABELS "cli" TIMEOUT 120)
endforeach()
# campaign run -j 2 interrupted (SIGINT, SIGTERM) while a run hangs: what
# ended is kept, resume gives the campaign.json of a run without a stop
foreach(_sig INT TERM)
  add_test(NAME campaign_interrupt_${_sig}
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/interrupt.sh $<TARGET_FILE:hugbench>
            ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/interrupt-${_sig} ${_sig})
  set_tests_properties(campaign_interrupt_${_sig} PROPERTIES LABELS "cli" TIMEOUT 180)
endforeach()
add_test(NAME campaign_baseline
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/baseline.sh $<TARGET_FILE:hugbench>
          ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/baseline)
set_tests_properties(campaign_loader campaign_loader_scale campaign_local campaign_sensitivity campaign_baseline PROPERTIES
  LABELS "cli" TIMEOUT 300)
add_test(NAME campaign_slurm
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/campaign_slurm.sh $<TARGET_FILE:hugbench>
          ${PROJECT_SOURCE_DIR})
set_tests_properties(campaign_slurm PROPERTIES LABELS "slurm" TIMEOUT 300 SKIP_RETURN_CODE 77)
# the job pool of suite -j and campaign run -j (hug/bench_pool.h): limits,
# every exit collected, order, shell commands, progress, signals, stops
hug_test(test_pool)
target_link_libraries(test_pool PRIVATE hug_bench_campaign)
# truncnormal draws against the truncated normal's analytic moments (GSL)
hug_test(test_truncnormal)
target_link_libraries(test_truncnormal PRIVATE hug_bench_campaign PkgConfig::GSL)

hug_costs()
