# End-to-end tests of the occusim program.
add_test(NAME app_demo COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_demo.sh $<TARGET_FILE:occusim> ${PROJECT_SOURCE_DIR})
add_test(NAME app_negative_volume COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_failure.sh $<TARGET_FILE:occusim> ${PROJECT_SOURCE_DIR})
set_tests_properties(app_demo app_negative_volume PROPERTIES TIMEOUT 300)
# `occusim run` on a multibody scenario and an FE model (issue 5).
add_test(NAME app_run COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_run.sh $<TARGET_FILE:occusim> ${PROJECT_SOURCE_DIR})
set_tests_properties(app_run PROPERTIES TIMEOUT 300)
# `occusim run` on a hybrid occupant scenario, CI-sized (issue 6).
add_test(NAME app_run_hybrid COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_run_hybrid.sh $<TARGET_FILE:occusim> ${PROJECT_SOURCE_DIR})
set_tests_properties(app_run_hybrid PROPERTIES TIMEOUT 600)
# The whole 150 ms pulse on the hybrid occupant (organs on shared nodes): interface work pairing and
# the energy balance (issue 6).
add_test(NAME app_run_hybrid_pulse COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_run_hybrid_pulse.sh $<TARGET_FILE:occusim> ${PROJECT_SOURCE_DIR})
set_tests_properties(app_run_hybrid_pulse PROPERTIES TIMEOUT 1500)
