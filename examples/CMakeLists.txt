add_executable(motif_stomp_2d stomp_2d.cpp)
target_link_libraries(motif_stomp_2d PRIVATE motif::motif motif_warnings)

# An independent dense STOMP of the authors' 2-D test, run beside motif::Stomp (docs/stomp.md).
add_executable(motif_stomp_2d_reference stomp_2d_reference.cpp)
target_link_libraries(motif_stomp_2d_reference PRIVATE motif::motif motif_warnings)

add_executable(motif_quickstart quickstart.cpp)
target_link_libraries(motif_quickstart PRIVATE motif::motif motif_warnings)

if(MOTIF_BUILD_TESTS)
  # The examples run as tests too: the quickstart must clear the disc, and a one-run
  # reproduction must write every field that the issue and the plotting script read.
  add_test(NAME example_quickstart COMMAND motif_quickstart)
  add_test(NAME example_stomp_2d
    COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:motif_stomp_2d> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/smoke
            -P ${CMAKE_CURRENT_SOURCE_DIR}/check_stomp_2d.cmake)
  # Both optimisers clear OFFSET on two seeds (the reference is only worth reading if so).
  add_test(NAME example_stomp_2d_reference COMMAND motif_stomp_2d_reference --runs 2 --threads 2 --maps OFFSET)
  set_tests_properties(example_stomp_2d_reference PROPERTIES PASS_REGULAR_EXPRESSION "OFFSET +2/2 +[0-9.e-]+ +2/2")
endif()

add_executable(motif_wam_model wam_model.cpp)
target_link_libraries(motif_wam_model PRIVATE motif::motif motif_warnings)

add_executable(motif_littledog_model littledog_model.cpp)
target_link_libraries(motif_littledog_model PRIVATE motif::motif motif_warnings)

# The terrain classes of the seed's chapter 5 (Table 5.3), drawn at 1 mm.
# The quadruped planner walking a course kinematically (chapter 5, sec 5.3).
add_executable(motif_quadruped_plan quadruped_plan.cpp)
target_link_libraries(motif_quadruped_plan PRIVATE motif::motif motif_warnings)
if(MOTIF_BUILD_TESTS)
  add_test(NAME example_quadruped_plan
    COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:motif_quadruped_plan> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/smoke_quadruped
            -P ${CMAKE_CURRENT_SOURCE_DIR}/check_quadruped_plan.cmake)
endif()
add_executable(motif_terrains terrains.cpp)
target_link_libraries(motif_terrains PRIVATE motif::motif motif_warnings)
if(MOTIF_BUILD_TESTS)
  add_test(NAME example_terrains COMMAND motif_terrains --out ${CMAKE_CURRENT_BINARY_DIR}/smoke_terrains)
endif()

if(TARGET motif::fcl)
  add_executable(motif_wam_shelf wam_shelf.cpp)
  target_link_libraries(motif_wam_shelf PRIVATE motif::fcl motif_warnings)
  if(MOTIF_BUILD_TESTS)
    add_test(NAME example_wam_shelf
      COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:motif_wam_shelf> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/smoke_shelf
              -P ${CMAKE_CURRENT_SOURCE_DIR}/check_wam_shelf.cmake)
  endif()
else()
  message(STATUS "motif: FCL not found; motif_wam_shelf (the shelf experiment) is skipped")
endif()

if(TARGET motif_mujoco)
  # Foothold ranking learned from a synthetic expert (chapter 5, Table 5.1); its slip rule is
  # calibrated against a MuJoCo probe.
  add_executable(motif_foothold_learning foothold_learning.cpp)
  target_link_libraries(motif_foothold_learning PRIVATE motif_mujoco motif_warnings)
  if(MOTIF_BUILD_TESTS)
    add_test(NAME example_foothold_learning
      COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:motif_foothold_learning> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/smoke_footholds
              -P ${CMAKE_CURRENT_SOURCE_DIR}/check_foothold_learning.cmake)
  endif()
  # The probe itself against Coulomb's law on planes and an edge.
  add_executable(motif_foot_slip_probe_check foot_slip_probe_check.cpp)
  target_link_libraries(motif_foot_slip_probe_check PRIVATE motif_mujoco motif_warnings)
  if(MOTIF_BUILD_TESTS)
    add_test(NAME example_foot_slip_probe COMMAND motif_foot_slip_probe_check)
  endif()
  # LittleDog walking the terrain classes in MuJoCo (chapter 5, Tables 5.2 and 5.3).
  add_executable(motif_littledog_terrains littledog_terrains.cpp)
  target_link_libraries(motif_littledog_terrains PRIVATE motif_mujoco motif_warnings Threads::Threads)
  if(MOTIF_BUILD_TESTS)
    add_test(NAME example_littledog_terrains
      COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:motif_littledog_terrains> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/smoke_littledog
              -DMODELS=${PROJECT_SOURCE_DIR}/docs/figures -P ${CMAKE_CURRENT_SOURCE_DIR}/check_littledog_terrains.cmake)
  endif()
  add_executable(motif_pi2_tasks pi2_tasks.cpp)
  target_link_libraries(motif_pi2_tasks PRIVATE motif_mujoco motif_warnings)
  if(MOTIF_BUILD_TESTS)
    add_test(NAME example_pi2_tasks
      COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:motif_pi2_tasks> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/smoke_pi2
              -P ${CMAKE_CURRENT_SOURCE_DIR}/check_pi2_tasks.cmake)
  endif()
endif()

# Small programs that teach the plug-in points (docs/concepts.md), each run by ctest.
foreach(name custom_robot chomp_analytic dynamic_dof)
  add_executable(motif_${name} ${name}.cpp)
  target_link_libraries(motif_${name} PRIVATE motif::motif motif_warnings)
  if(MOTIF_BUILD_TESTS)
    add_test(NAME example_${name} COMMAND motif_${name})
  endif()
endforeach()
if(TARGET motif::urdf)
  add_executable(motif_urdf_robot urdf_robot.cpp)
  target_link_libraries(motif_urdf_robot PRIVATE motif::urdf motif_warnings)
  target_compile_definitions(motif_urdf_robot PRIVATE MOTIF_URDF_DIR="${PROJECT_SOURCE_DIR}/robots/urdf")
  if(MOTIF_BUILD_TESTS)
    add_test(NAME example_urdf_robot COMMAND motif_urdf_robot)
  endif()
endif()

# Fig 4.3 (chapter 4): inverse RL on the IK and trajectory domains; the
# trajectory domain's collision flag needs FCL.
if(TARGET motif::fcl)
  add_executable(motif_irl_fig4_3 irl_fig4_3.cpp)
  target_link_libraries(motif_irl_fig4_3 PRIVATE motif::fcl motif_warnings)
  if(MOTIF_BUILD_TESTS)
    add_test(NAME example_irl_fig4_3
      COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:motif_irl_fig4_3> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/smoke_irl
              -P ${CMAKE_CURRENT_SOURCE_DIR}/check_irl_fig4_3.cmake)
    add_test(NAME example_irl_fig4_3_bad_flag COMMAND motif_irl_fig4_3 ik --runs 0)
    set_tests_properties(example_irl_fig4_3_bad_flag PROPERTIES WILL_FAIL TRUE)
    add_test(NAME example_irl_fig4_3_ablation_on_ik COMMAND motif_irl_fig4_3 ik --methods pi_loc_unsigned)
    set_tests_properties(example_irl_fig4_3_ablation_on_ik PROPERTIES WILL_FAIL TRUE)
    add_test(NAME example_irl_fig4_3_ablation_on_trajectories COMMAND motif_irl_fig4_3 trajectory --methods pi_loc_scaled)
    set_tests_properties(example_irl_fig4_3_ablation_on_trajectories PROPERTIES WILL_FAIL TRUE)
    add_test(NAME example_irl_fig4_3_lambda_on_trajectories COMMAND motif_irl_fig4_3 trajectory --pi-loc-lambda 0.5)
    set_tests_properties(example_irl_fig4_3_lambda_on_trajectories PROPERTIES WILL_FAIL TRUE)
    add_test(NAME example_irl_fig4_3_bad_lambda COMMAND motif_irl_fig4_3 ik --pi-loc-lambda 0)
    set_tests_properties(example_irl_fig4_3_bad_lambda PROPERTIES WILL_FAIL TRUE)
    add_test(NAME example_irl_fig4_3_bad_lambda_path COMMAND motif_irl_fig4_3 ik --lambda-path last)
    set_tests_properties(example_irl_fig4_3_bad_lambda_path PROPERTIES WILL_FAIL TRUE)
  endif()
else()
  message(STATUS "motif: FCL not found; motif_irl_fig4_3 (Fig 4.3) is skipped")
endif()

# viewer/ in a real browser (docs/viewer.md): headless Chromium opens every scene that the
# smoke runs above write and the screenshots are checked against the scene files. Needs
# Chromium, three.js in viewer/node_modules (scripts/vendor_three.sh) and a python3 with
# matplotlib; skipped with a message otherwise.
if(MOTIF_BUILD_TESTS)
  find_program(MOTIF_CHROMIUM NAMES chromium chromium-browser)
  find_program(MOTIF_PLOT_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
  set(viewer_three ${PROJECT_SOURCE_DIR}/viewer/node_modules/three/build/three.min.js)
  set(viewer_scenes "")
  set(viewer_producers "")
  if(TARGET motif_wam_shelf)
    list(APPEND viewer_scenes ${CMAKE_CURRENT_BINARY_DIR}/smoke_shelf/viewer_wam_shelf.json)
    list(APPEND viewer_producers example_wam_shelf)
  endif()
  if(TARGET motif_pi2_tasks)
    list(APPEND viewer_scenes ${CMAKE_CURRENT_BINARY_DIR}/smoke_pi2/viewer_pi2_door.json
         ${CMAKE_CURRENT_BINARY_DIR}/smoke_pi2/viewer_pi2_pen.json)
    list(APPEND viewer_producers example_pi2_tasks)
  endif()
  if(TARGET motif_littledog_terrains)
    list(APPEND viewer_scenes ${CMAKE_CURRENT_BINARY_DIR}/smoke_littledog/viewer_littledog_flat.json
         ${CMAKE_CURRENT_BINARY_DIR}/smoke_littledog/viewer_littledog_rocks.json)
    list(APPEND viewer_producers example_littledog_terrains)
  endif()
  if(MOTIF_CHROMIUM AND MOTIF_PLOT_PYTHON AND EXISTS ${viewer_three} AND viewer_scenes)
    add_test(NAME viewer_browser
      COMMAND ${MOTIF_PLOT_PYTHON} ${PROJECT_SOURCE_DIR}/tests/browser/check_viewer.py --chromium ${MOTIF_CHROMIUM}
              --viewer ${PROJECT_SOURCE_DIR}/viewer ${viewer_scenes})
    set_tests_properties(${viewer_producers} PROPERTIES FIXTURES_SETUP viewer_scenes)
    set_tests_properties(viewer_browser PROPERTIES FIXTURES_REQUIRED viewer_scenes TIMEOUT 600)
  else()
    message(STATUS "motif: the viewer's browser test is skipped (needs chromium, ${viewer_three} and /usr/bin/python3)")
  endif()
endif()
