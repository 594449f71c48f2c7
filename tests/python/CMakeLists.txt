# The pytest suite of the Python package cdpr (host_sim/python): the bindings against the CLIs that expose the
# same C++ (cable_eval, catenary, tension_compare, model_compare, cdpr_sim), the C++ tests' reference values, statuses
# and dtypes. Only where the package is built (not in the sanitized presets, host_sim/python/CMakeLists.txt).
if(NOT TARGET cdpr_python)
  return()
endif()

set(cdpr_python_test_environment
  "PYTHONPATH=${CDPR_PYTHON_BUILD_DIR};PYTHONDONTWRITEBYTECODE=1;CDPR_BUILD_DIR=${CMAKE_BINARY_DIR};CDPR_CABLE_EVAL=$<TARGET_FILE:cable_eval>;CDPR_CATENARY_CLI=$<TARGET_FILE:catenary>;CDPR_TENSION_COMPARE=$<TARGET_FILE:tension_compare>;CDPR_MODEL_COMPARE=$<TARGET_FILE:model_compare>;CDPR_SIM=$<TARGET_FILE:cdpr_sim>")
add_test(NAME python_bindings
         COMMAND ${CDPR_PYTHON3} -m pytest -q -rs -p no:cacheprovider -W error
                 --ignore=${CMAKE_CURRENT_SOURCE_DIR}/test_sweep.py ${CMAKE_CURRENT_SOURCE_DIR}
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(python_bindings PROPERTIES LABELS "python" TIMEOUT 300 ENVIRONMENT
  "${cdpr_python_test_environment}")

# cdpr.sweep on dask.distributed: clusters of worker processes, all on 127.0.0.1 (its own test: it starts
# processes, a scheduler and workers, and stops them at the end).
add_test(NAME python_sweep
         COMMAND ${CDPR_PYTHON3} -m pytest -q -rs -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/test_sweep.py
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(python_sweep PROPERTIES LABELS "python" TIMEOUT 300 ENVIRONMENT
  "${cdpr_python_test_environment};CDPR_SELF_CALIBRATION=$<TARGET_FILE:self_calibration>")
