# Cross-module and integration tests, and the support code (references in higher precision) tests share.
# The bus and log tests need Debian's own python3 (the one with python3-can and python3-canmatrix), not a
# python on PATH.
set(CDPR_SYSTEM_PYTHON /usr/bin/python3 CACHE FILEPATH "Debian's python3 with python3-can and python3-canmatrix")

add_subdirectory(support)

# The in-repository robot data must stay identical to the shared originals when those are present.
add_test(NAME shared_data_matches_copy
         COMMAND sh -c "d='${CMAKE_SOURCE_DIR}/../shared/data'; if [ ! -d \"$d\" ]; then echo \"skipped: no $d beside the checkout to compare with\"; exit 77; fi; cmp \"$d/cogiro.json\" '${CDPR_SHARED_DATA_DIR}/cogiro.json' && cmp \"$d/camera_robot.json\" '${CDPR_SHARED_DATA_DIR}/camera_robot.json'")
set_tests_properties(shared_data_matches_copy PROPERTIES SKIP_RETURN_CODE 77)
# Every mutant of the catalog (tests/mutation, docs/reliability.md) still applies: a refactoring that moves the
# code under one says so here, in a second, instead of in the next mutation run. No build, no mutant run.
add_test(NAME mutation_catalog_applies
         COMMAND ${CDPR_SYSTEM_PYTHON} ${CMAKE_SOURCE_DIR}/scripts/mutation_check.py --check-stale)
add_subdirectory(fuzz)
add_subdirectory(sim)
add_subdirectory(realtime)
add_subdirectory(bus)
add_subdirectory(hardening)
add_subdirectory(package)
add_subdirectory(python)  # only where host_sim/python builds the package
add_subdirectory(vm)
