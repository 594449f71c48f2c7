# Runs the generator into OUT and fails on any difference with the committed copies in COMMITTED.
file(MAKE_DIRECTORY "${OUT}")
execute_process(COMMAND "${PYTHON}" "${GENERATOR}" "${DBC}" "${OUT}" RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "generate_codec.py failed on ${DBC} (exit ${rc})")
endif()
foreach(header frames.h frame_catalog.h)
  execute_process(COMMAND "${CMAKE_COMMAND}" -E compare_files "${OUT}/${header}" "${COMMITTED}/${header}"
                  RESULT_VARIABLE differs)
  if(differs)
    message(FATAL_ERROR "${COMMITTED}/${header} is not what ${DBC} generates: run\n"
                        "  python3 firmware/protocol/generate_codec.py docs/cdpr.dbc firmware/protocol/public/protocol")
  endif()
endforeach()
