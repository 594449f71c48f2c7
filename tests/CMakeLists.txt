# Cross-module and integration tests, and the support code (references in higher precision) tests share.
add_subdirectory(support)

# The in-repository robot data must stay identical to the shared originals when those are present.
add_test(NAME shared_data_matches_copy
         COMMAND sh -c "d='${CMAKE_SOURCE_DIR}/../shared/data'; if [ ! -d \"$d\" ]; then echo \"skipped: no $d beside the checkout to compare with\"; exit 77; fi; cmp \"$d/cogiro.json\" '${CDPR_SHARED_DATA_DIR}/cogiro.json' && cmp \"$d/camera_robot.json\" '${CDPR_SHARED_DATA_DIR}/camera_robot.json'")
set_tests_properties(shared_data_matches_copy PROPERTIES SKIP_RETURN_CODE 77)
add_subdirectory(fuzz)
add_subdirectory(sim)
add_subdirectory(bus)
add_subdirectory(hardening)
add_subdirectory(vm)
