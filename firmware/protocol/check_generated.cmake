# Expands TEMPLATE and runs the generator on the result into OUT; fails on any difference with the committed
# DBC (DBC) and headers (in COMMITTED).
file(MAKE_DIRECTORY "${OUT}")
execute_process(COMMAND "${PYTHON}" "${EXPANDER}" "${TEMPLATE}" "${OUT}/cdpr.dbc" RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "expand_dbc.py failed on ${TEMPLATE} (exit ${rc})")
endif()
execute_process(COMMAND "${CMAKE_COMMAND}" -E compare_files "${OUT}/cdpr.dbc" "${DBC}" RESULT_VARIABLE differs)
if(differs)
  message(FATAL_ERROR "${DBC} is not what ${TEMPLATE} expands to: run\n"
                      "  python3 firmware/protocol/expand_dbc.py docs/cdpr.dbc.in docs/cdpr.dbc")
endif()
execute_process(COMMAND "${PYTHON}" "${GENERATOR}" "${OUT}/cdpr.dbc" "${OUT}" RESULT_VARIABLE rc)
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
