# docs/parameters.md must be what `cliffhop params --markdown` prints for the built-in scenario,
# so that the reference cannot drift from the fields' declarations.
# cmake -DCLIFFHOP=<cliffhop> -DDOC=<docs/parameters.md> -P check_parameters_md.cmake
execute_process(COMMAND ${CLIFFHOP} params --markdown
  OUTPUT_VARIABLE generated RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "cliffhop params --markdown failed (${rc}): ${err}")
endif()
file(READ ${DOC} committed)
if(NOT generated STREQUAL committed)
  message(FATAL_ERROR "${DOC} differs from `cliffhop params --markdown`: a parameter's "
    "declaration changed. Regenerate it from the source directory with\n"
    "  build/release/apps/cliffhop params --markdown --out docs/parameters.md\n"
    "and commit the result.")
endif()
