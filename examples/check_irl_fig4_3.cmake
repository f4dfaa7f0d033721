# ctest: motif_irl_fig4_3 ik on one and two threads (two runs, K 1 and 5) must print the same
# per-run results, and the JSON must carry the fields the plotting script reads; then a
# reduced trajectory run.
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
# Every path (keys joined by ',') must be in the JSON text.
function(require_fields file json)
  foreach(path ${ARGN})
    string(REPLACE "," ";" keys "${path}")
    string(JSON value ERROR_VARIABLE err GET "${json}" ${keys})
    if(err)
      message(FATAL_ERROR "${file} lacks ${path}: ${err}")
    endif()
  endforeach()
endfunction()
require_fields(fig4_3_ik.json "${json}" sample_counts w_star feature_names setup,instances
               methods,pi_loc,5,cost_difference_mean methods,pi_loc,5,cost_difference_sd
               methods,pi_loc,1,weights_last_run methods,relent,5,ess_median methods,relent,5,zero_optimality methods,pi_opt,5,cost_difference_mean
               methods,cioc,1,cost_difference_mean methods,cioc,5,weights_last_run setup,cioc_skipped)
# The cost difference by feature and the samples' change by feature: one entry per feature.
function(require_per_feature file json)
  string(JSON f LENGTH "${json}" feature_names)
  foreach(path ${ARGN})
    string(REPLACE "," ";" keys "${path}")
    string(JSON n LENGTH "${json}" ${keys})
    if(NOT n EQUAL f)
      message(FATAL_ERROR "${file}: ${path} has ${n} entries, not one per feature (${f})")
    endif()
  endforeach()
endfunction()
require_per_feature(fig4_3_ik.json "${json}" setup,sample_true_cost_change_by_feature
                    methods,pi_loc,5,cost_difference_by_feature_mean methods,cioc,1,cost_difference_by_feature_mean)
if(NOT json MATCHES "\"lambda_path\": \"first-rise\"")
  message(FATAL_ERROR "fig4_3_ik.json does not record the seed's stopping rule of the lambda path")
endif()
if(NOT json MATCHES "\"pi_loc_lambda\": \"cross-validated\"")
  message(FATAL_ERROR "fig4_3_ik.json does not say that PI LOC's lambda was cross-validated")
endif()
# The fixed-lambda ablation: recorded in the setup, and the lambda every PI LOC fit used.
# The stopping rule of the lambda path: each value runs and is recorded in the setup.
foreach(rule first-rise whole)
  execute_process(COMMAND ${EXE} ik --runs 1 --samples 5 --methods pi_loc --lambda-path ${rule}
                          --out ${OUT}/path_${rule} RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "motif_irl_fig4_3 ik --lambda-path ${rule} exited with ${rc}")
  endif()
  file(READ ${OUT}/path_${rule}/fig4_3_ik.json path_json)
  string(JSON recorded GET "${path_json}" setup lambda_path)
  if(NOT recorded STREQUAL rule)
    message(FATAL_ERROR "--lambda-path ${rule}: the setup says ${recorded}")
  endif()
endforeach()
execute_process(COMMAND ${EXE} ik --runs 1 --samples 1,5 --methods pi_loc --pi-loc-lambda 0.0009765625
                        --out ${OUT}/fixed RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "motif_irl_fig4_3 ik --pi-loc-lambda exited with ${rc}")
endif()
file(READ ${OUT}/fixed/fig4_3_ik.json fixed)
string(JSON recorded GET "${fixed}" setup pi_loc_lambda)
foreach(k 1 5)
  string(JSON used GET "${fixed}" methods pi_loc ${k} lambda 0)
  if(NOT recorded EQUAL 0.0009765625 OR NOT used EQUAL 0.0009765625)
    message(FATAL_ERROR "--pi-loc-lambda 2^-10: setup says ${recorded}, the K ${k} fit used ${used}")
  endif()
endforeach()
# The trajectory domain, reduced: one run, K = 2, the sign-constrained method and CIOC.
execute_process(COMMAND ${EXE} trajectory --quick --samples 2 --methods pi_loc,cioc --out ${OUT}/traj
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "motif_irl_fig4_3 trajectory exited with ${rc}")
endif()
file(READ ${OUT}/traj/fig4_3_trajectory.json json)
require_fields(fig4_3_trajectory.json "${json}" sample_counts w_star feature_names setup,problems
               methods,pi_loc,2,cost_difference_mean methods,pi_loc,2,weights_last_run
               methods,pi_loc,2,samples_colliding_mean setup,sample_true_cost_change_by_problem
               methods,cioc,2,cost_difference_mean setup,cioc_lambdas)
require_per_feature(fig4_3_trajectory.json "${json}" setup,sample_true_cost_change_by_feature
                    methods,pi_loc,2,cost_difference_by_feature_mean)
string(JSON n LENGTH "${json}" feature_names)
if(NOT n EQUAL 36)
  message(FATAL_ERROR "fig4_3_trajectory.json has ${n} feature names, not 36")
endif()
message(STATUS "motif_irl_fig4_3: one and two threads agree; JSON fields present")
