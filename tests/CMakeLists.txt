find_package(GTest REQUIRED)
include(GoogleTest)

function(motif_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE motif::motif motif_warnings GTest::gtest GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

motif_test(test_core test_random.cpp test_exp.cpp test_executor.cpp test_checks.cpp)
motif_test(test_smoothing test_finite_difference.cpp test_banded.cpp test_sampler.cpp)
motif_test(test_stomp test_stomp.cpp)
motif_test(test_chomp test_chomp.cpp)
motif_test(test_cost_map_2d test_cost_map_2d.cpp)
motif_test(test_distance_field test_distance_field.cpp)
motif_test(test_littledog test_littledog.cpp)
motif_test(test_ik test_ik.cpp)
motif_test(test_configuration_features test_configuration_features.cpp)
motif_test(test_height_map test_height_map.cpp test_terrain.cpp)
motif_test(test_locomotion test_terrain_templates.cpp test_foothold_ranking.cpp test_pose_features.cpp test_foothold_features.cpp)
motif_test(test_body_trajectory test_body_trajectory.cpp)
motif_test(test_swing_trajectory test_swing_trajectory.cpp)
motif_test(test_body_path test_body_path.cpp)
motif_test(test_footstep_planner test_footstep_planner.cpp test_foot_contact.cpp)
motif_test(test_quadruped_planner test_quadruped_planner.cpp)
motif_test(test_quadruped_model test_quadruped_model.cpp)
motif_test(test_swing_chomp test_swing_chomp.cpp)
motif_test(test_fine_pose test_fine_pose.cpp)
motif_test(test_footstep_search test_footstep_search.cpp)
motif_test(test_foothold_model test_foothold_model.cpp)
motif_test(test_arm_costs test_arm_costs.cpp)
motif_test(test_arm_planner test_arm_planner.cpp)
motif_test(test_robot_models test_robot_models.cpp)
motif_test(test_bad_input test_bad_input.cpp)
motif_test(test_conformance test_conformance.cpp)
motif_test(test_seams test_seams.cpp)
motif_test(test_pi2 test_pi2.cpp)
motif_test(test_irl test_irl.cpp test_relent.cpp test_pi_opt.cpp test_cioc.cpp)
# The IK domain of Fig 4.3 (examples/irl_ik_setup.hpp).
motif_test(test_irl_ik test_irl_ik.cpp)
target_include_directories(test_irl_ik PRIVATE ${PROJECT_SOURCE_DIR}/examples)
# Its own executable: it replaces global operator new to count allocations and turns on
# Eigen's malloc guard.
motif_test(test_no_allocation test_no_allocation.cpp)
target_compile_definitions(test_no_allocation PRIVATE EIGEN_RUNTIME_NO_MALLOC)

# A consumer project built against the installed package and via add_subdirectory.
add_test(NAME package_consumer
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer
          -DGENERATOR=${CMAKE_GENERATOR} -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.cmake)

# Robot models, checked against Orocos KDL (a test-only dependency).
find_package(orocos_kdl QUIET)
if(orocos_kdl_FOUND)
  motif_test(test_robot test_robot.cpp)
  target_include_directories(test_robot PRIVATE ${orocos_kdl_INCLUDE_DIRS})
  target_link_libraries(test_robot PRIVATE ${orocos_kdl_LIBRARIES})
else()
  message(STATUS "motif: Orocos KDL not found; robot tests against KDL skipped")
endif()

if(TARGET motif::fcl)
  add_executable(test_collision test_collision.cpp)
  target_link_libraries(test_collision PRIVATE motif::fcl motif_warnings GTest::gtest GTest::gtest_main)
  gtest_discover_tests(test_collision DISCOVERY_TIMEOUT 60)
  # The shelf world of examples/motif_wam_shelf.
  add_executable(test_wam_shelf test_wam_shelf.cpp)
  target_include_directories(test_wam_shelf PRIVATE ${PROJECT_SOURCE_DIR}/examples)
  target_link_libraries(test_wam_shelf PRIVATE motif::fcl motif_warnings GTest::gtest GTest::gtest_main)
  gtest_discover_tests(test_wam_shelf DISCOVERY_TIMEOUT 60)
  # The trajectory domain of Fig 4.3(b) (examples/irl_trajectory_setup.hpp).
  add_executable(test_irl_trajectory test_irl_trajectory.cpp)
  target_include_directories(test_irl_trajectory PRIVATE ${PROJECT_SOURCE_DIR}/examples)
  target_link_libraries(test_irl_trajectory PRIVATE motif::fcl motif_warnings GTest::gtest GTest::gtest_main)
  gtest_discover_tests(test_irl_trajectory DISCOVERY_TIMEOUT 60)
endif()

# The MuJoCo contact tasks of motif_pi2_tasks and the LittleDog MJCF (examples/), when MuJoCo
# is installed.
if(TARGET motif_mujoco)
  motif_test(test_pi2_tasks test_pi2_tasks.cpp)
  target_link_libraries(test_pi2_tasks PRIVATE motif_mujoco)
  motif_test(test_littledog_mjcf test_littledog_mjcf.cpp)
  target_link_libraries(test_littledog_mjcf PRIVATE motif_mujoco)
  motif_test(test_mujoco_terrain test_mujoco_terrain.cpp)
  target_link_libraries(test_mujoco_terrain PRIVATE motif_mujoco)
  motif_test(test_littledog_sim test_littledog_sim.cpp)
  target_link_libraries(test_littledog_sim PRIVATE motif_mujoco)
  motif_test(test_viewer_scene test_viewer_scene.cpp)
  target_link_libraries(test_viewer_scene PRIVATE motif_mujoco)
  motif_test(test_littledog_walk test_littledog_walk.cpp)
  target_link_libraries(test_littledog_walk PRIVATE motif_mujoco)
  # The learned foothold models that motif_foothold_learning wrote (committed).
  target_compile_definitions(test_littledog_walk PRIVATE MOTIF_FIGURES="${PROJECT_SOURCE_DIR}/docs/figures")
endif()

# OWL-QN and the proximal Newton L1 logistic solver, checked against libLBFGS's OWL-QN and liblinear's L1 logistic regression when
# they are installed (tests/reference_l1.hpp wraps both).
motif_test(test_owlqn test_owlqn.cpp test_l1_logistic.cpp)
foreach(ref motif_reference_lbfgs motif_reference_liblinear)
  if(TARGET ${ref})
    target_link_libraries(test_owlqn PRIVATE ${ref})
  endif()
endforeach()
# The dense QP solver, against CGAL's exact QP solver when it is installed.
motif_test(test_qp test_qp.cpp)
if(TARGET motif_reference_cgal)
  target_link_libraries(test_qp PRIVATE motif_reference_cgal)
endif()
# The minimum-acceleration spline against GSL's natural cubic when it is installed.
if(TARGET motif_reference_gsl)
  target_link_libraries(test_swing_trajectory PRIVATE motif_reference_gsl)
endif()
# Graph search, against Boost Graph's Dijkstra (Debian's libboost-graph-dev, header-only).
find_path(motif_boost_graph_INCLUDE_DIR boost/graph/dijkstra_shortest_paths.hpp)
if(motif_boost_graph_INCLUDE_DIR)
  motif_test(test_graph_search test_graph_search.cpp)
  target_include_directories(test_graph_search PRIVATE ${motif_boost_graph_INCLUDE_DIR})
else()
  message(STATUS "motif: Boost Graph not found; graph search is not compared with it")
endif()
# The foothold ranking against liblinear's L1R_LR on the explicit pairs.
if(TARGET motif_reference_liblinear)
  target_link_libraries(test_locomotion PRIVATE motif_reference_liblinear)
endif()

# The README's sample is the quickstart program, verbatim.
add_test(NAME readme_sample COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/readme_sample.cmake)

# House rules: the include rules between rooms (docs/design.md) ...
find_package(Python3 COMPONENTS Interpreter QUIET)
if(Python3_FOUND)
  add_test(NAME room_rules COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/check_rooms.py)
endif()
# ... and every public header compiles on its own (one translation unit each, built with the
# tests; off in the asan preset, where it would only repeat the work).
option(MOTIF_CHECK_HEADERS "Compile every public header on its own" ON)
if(MOTIF_CHECK_HEADERS)
  file(GLOB_RECURSE motif_headers RELATIVE ${PROJECT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}/include/motif/*.hpp)
  set(motif_header_units)
  foreach(header ${motif_headers})
    if((header MATCHES "^motif/collision/" AND NOT TARGET motif::fcl) OR (header MATCHES "^motif/urdf/" AND NOT TARGET motif::urdf))
      continue()
    endif()
    string(MAKE_C_IDENTIFIER ${header} id)
    set(unit ${CMAKE_CURRENT_BINARY_DIR}/header_check/${id}.cpp)
    file(CONFIGURE OUTPUT ${unit} CONTENT "#include <${header}>\n#include <${header}>\nint motif_header_${id}() { return 0; }\n")
    list(APPEND motif_header_units ${unit})
  endforeach()
  add_library(motif_header_check OBJECT ${motif_header_units})
  target_link_libraries(motif_header_check PRIVATE motif::motif motif_warnings)
  foreach(dep motif::fcl motif::urdf)
    if(TARGET ${dep})
      target_link_libraries(motif_header_check PRIVATE ${dep})
    endif()
  endforeach()
endif()

# URDF robots (motif::urdf): the shipped URDFs against the C++ models, and bad files.
if(TARGET motif::urdf)
  add_executable(test_urdf test_urdf.cpp)
  target_link_libraries(test_urdf PRIVATE motif::urdf motif_warnings GTest::gtest GTest::gtest_main)
  target_compile_definitions(test_urdf PRIVATE MOTIF_URDF_DIR="${PROJECT_SOURCE_DIR}/robots/urdf")
  gtest_discover_tests(test_urdf DISCOVERY_TIMEOUT 60)
endif()

# A model missing a member is rejected with a message that names it.
get_target_property(motif_eigen_include Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
add_test(NAME compile_fail_robot_model
  COMMAND ${CMAKE_COMMAND} -DCOMPILER=${CMAKE_CXX_COMPILER} -DINCLUDE=${PROJECT_SOURCE_DIR}/include
          "-DEIGEN=${motif_eigen_include}" -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}/compile_fail/robot_model_missing_limits.cpp
          "-DEXPECT=the model needs `lower_limits()` and `upper_limits()`" -P ${CMAKE_CURRENT_SOURCE_DIR}/compile_fail/run.cmake)
