# The pytest suite of the Python package cdpr (host_sim/python): the bindings against the CLIs that expose the
# same C++ (cable_eval, catenary, tension_compare, model_compare), the C++ tests' reference values, statuses
# and dtypes. Only where the package is built (not in the sanitized presets, host_sim/python/CMakeLists.txt).
if(NOT TARGET cdpr_python)
  return()
endif()

add_test(NAME python_bindings
         COMMAND ${CDPR_PYTHON3} -m pytest -q -rs -p no:cacheprovider -W error ${CMAKE_CURRENT_SOURCE_DIR}
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(python_bindings PROPERTIES LABELS "python" TIMEOUT 300 ENVIRONMENT
  "PYTHONPATH=${CDPR_PYTHON_BUILD_DIR};PYTHONDONTWRITEBYTECODE=1;CDPR_BUILD_DIR=${CMAKE_BINARY_DIR};CDPR_CABLE_EVAL=$<TARGET_FILE:cable_eval>;CDPR_CATENARY_CLI=$<TARGET_FILE:catenary>;CDPR_TENSION_COMPARE=$<TARGET_FILE:tension_compare>;CDPR_MODEL_COMPARE=$<TARGET_FILE:model_compare>")
