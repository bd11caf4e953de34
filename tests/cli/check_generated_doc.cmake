# Regenerates a document and its figures with `subfdc COMMAND` into the build tree and fails,
# showing the difference, when the document or any figure the command wrote differs from the
# committed copy. Run with -DSUBFDC=... -DCOMMAND=robust-report (or reproduce, or recovery-report)
# -DCOMMITTED=path/of/committed.md -DGENERATED=path/of/generated.md; the figures go to a fresh
# figures/ beside GENERATED, as the committed ones lie in figures/ beside COMMITTED.
get_filename_component(generated_dir ${GENERATED} DIRECTORY)
get_filename_component(committed_dir ${COMMITTED} DIRECTORY)
# Emptied first, so that only what this command writes is compared.
file(REMOVE_RECURSE ${generated_dir}/figures)
execute_process(COMMAND ${SUBFDC} ${COMMAND} --quiet --out ${GENERATED}
                        --figures-dir ${generated_dir}/figures
                RESULT_VARIABLE status)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "subfdc ${COMMAND} failed with status ${status}")
endif()
set(stale "")
execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${COMMITTED} ${GENERATED}
                RESULT_VARIABLE different)
if(different)
  execute_process(COMMAND diff -u ${COMMITTED} ${GENERATED})
  list(APPEND stale ${COMMITTED})
endif()
file(GLOB figures RELATIVE ${generated_dir}/figures ${generated_dir}/figures/*.png)
if(NOT figures)
  message(FATAL_ERROR "subfdc ${COMMAND} wrote no figure")
endif()
foreach(figure ${figures})
  execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${committed_dir}/figures/${figure}
                          ${generated_dir}/figures/${figure}
                  RESULT_VARIABLE different)
  if(different)
    list(APPEND stale ${committed_dir}/figures/${figure})
  endif()
endforeach()
if(stale)
  message(FATAL_ERROR "not what the code produces: ${stale}; regenerate with "
                      "`build/bin/subfdc ${COMMAND}` and commit")
endif()
