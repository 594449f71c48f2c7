# Python bindings: the package `cdpr` (cdpr.cable, cdpr.catenary, cdpr.robot, cdpr.tension) = the extension
# module cdpr._core (pybind11, Debian's pybind11-dev) + the Python files in cdpr/. Built into
# <build>/host_sim/python/cdpr, so `PYTHONPATH=<build>/host_sim/python python3 -c 'import cdpr'` works from the
# build tree; `cmake --install` puts the package in <prefix>/${CDPR_PYTHON_INSTALL_DIR}. Tests: tests/python.
#
# Not in sanitized builds (host-asan, fuzz): an ASan/UBSan-instrumented extension cannot be loaded into the
# uninstrumented python3 without preloading the sanitizer runtimes into the interpreter.
if(CDPR_SANITIZE OR CDPR_FUZZ)
  message(STATUS "cdpr Python bindings: not built with CDPR_SANITIZE or CDPR_FUZZ (python3 is not instrumented)")
  return()
endif()

# Debian's interpreter, whose python3-numpy and python3-pytest the package and its tests use; a pyenv or venv
# python3 first on PATH usually has neither.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.10 REQUIRED CONFIG)

# For tests/python: the interpreter and the folder to put on PYTHONPATH.
set(CDPR_PYTHON3 "${Python3_EXECUTABLE}" CACHE INTERNAL "")
set(CDPR_PYTHON_BUILD_DIR "${CMAKE_CURRENT_BINARY_DIR}" CACHE INTERNAL "")

set(CDPR_PYTHON_INSTALL_DIR "lib/python3/dist-packages" CACHE PATH
    "Where cmake --install puts the cdpr package, relative to the prefix (Debian's layout)")

set(cdpr_python_package_dir "${CMAKE_CURRENT_BINARY_DIR}/cdpr")
pybind11_add_module(cdpr_python MODULE
  module.cc cable_bindings.cc catenary_bindings.cc robot_bindings.cc tension_bindings.cc)
set_target_properties(cdpr_python PROPERTIES OUTPUT_NAME _core LIBRARY_OUTPUT_DIRECTORY "${cdpr_python_package_dir}")
# The host libraries it links are static; a shared module needs them position-independent. Debian builds PIE
# by default, and -fno-semantic-interposition keeps the PIE code generation (inlining across a TU's global
# functions), so the simulator and the benchmarks that link the same libraries run the same code as before.
set(cdpr_python_linked_libraries cdpr_robot cdpr_statics cdpr_tension cdpr_model_compare)
set_target_properties(${cdpr_python_linked_libraries} PROPERTIES POSITION_INDEPENDENT_CODE ON)
foreach(library IN LISTS cdpr_python_linked_libraries)
  target_compile_options(${library} PRIVATE -fno-semantic-interposition)
endforeach()
target_link_libraries(cdpr_python PRIVATE
  cdpr_cable cdpr_catenary cdpr_robot cdpr_statics cdpr_tension cdpr_model_compare cdpr_warnings)

set(cdpr_python_sources __init__.py _arrays.py cable.py catenary.py robot.py tension.py)
foreach(f IN LISTS cdpr_python_sources)
  configure_file(cdpr/${f} "${cdpr_python_package_dir}/${f}" COPYONLY)
  list(APPEND cdpr_python_installed "${CMAKE_CURRENT_SOURCE_DIR}/cdpr/${f}")
endforeach()

install(TARGETS cdpr_python LIBRARY DESTINATION "${CDPR_PYTHON_INSTALL_DIR}/cdpr" COMPONENT python)
install(FILES ${cdpr_python_installed} DESTINATION "${CDPR_PYTHON_INSTALL_DIR}/cdpr" COMPONENT python)
# The installed package finds its robots here (cdpr.robot.load), not in this source tree.
install(FILES "${CDPR_SHARED_DATA_DIR}/cogiro.json" "${CDPR_SHARED_DATA_DIR}/camera_robot.json"
        DESTINATION "${CDPR_PYTHON_INSTALL_DIR}/cdpr/data" COMPONENT python)

# The C++ baseline of the Python benchmark (benchmark/evaluate_benchmark.py): the same points through the same loop.
if(CDPR_BUILD_BENCHMARKS)
  add_executable(cdpr_python_evaluate_loop benchmark/evaluate_loop.cc)
  target_link_libraries(cdpr_python_evaluate_loop PRIVATE cdpr_cable cdpr_warnings)
endif()
