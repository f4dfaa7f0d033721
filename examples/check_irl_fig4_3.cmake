# ctest: motif_irl_fig4_3 ik on one and two threads (two runs, K 1 and 5) must print the same
# per-run results, and the JSON must carry the fields the plotting script reads.
foreach(t 1 2)
  execute_process(COMMAND ${EXE} ik --runs 2 --samples 1,5 --threads ${t} --out ${OUT}/t${t}
                  OUTPUT_VARIABLE out_${t} RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "motif_irl_fig4_3 --threads ${t} exited with ${rc}")
  endif()
  string(REGEX REPLACE "wrote [^\n]*" "" out_${t} "${out_${t}}")
endforeach()
if(NOT out_1 STREQUAL out_2)
  message(FATAL_ERROR "one and two threads differ:\n${out_1}\n---\n${out_2}")
endif()
file(READ ${OUT}/t2/fig4_3_ik.json json)
foreach(path "sample_counts" "w_star" "feature_names" "setup;instances" "methods;pi_loc;5;cost_difference_mean"
        "methods;pi_loc;5;cost_difference_sd" "methods;pi_loc;1;weights_last_run")
  string(REPLACE ";" " " keys "${path}")
  separate_arguments(keys)
  string(JSON value ERROR_VARIABLE err GET "${json}" ${keys})
  if(err)
    message(FATAL_ERROR "fig4_3_ik.json lacks ${path}: ${err}")
  endif()
endforeach()
message(STATUS "motif_irl_fig4_3: one and two threads agree; JSON fields present")
