# One benchmark binary; the robot benchmarks join it when Orocos KDL (their baseline) exists.
set(motif_bench_sources bench_stomp.cpp bench_executor.cpp bench_geometry.cpp bench_pi2.cpp bench_owlqn.cpp bench_irl.cpp bench_locomotion.cpp bench_planning.cpp)
find_package(orocos_kdl QUIET)
if(orocos_kdl_FOUND)
  list(APPEND motif_bench_sources bench_robot.cpp)
endif()
add_executable(motif_bench ${motif_bench_sources})
target_link_libraries(motif_bench PRIVATE motif::motif benchmark::benchmark)
target_include_directories(motif_bench PRIVATE ${PROJECT_SOURCE_DIR}/examples)  # the experiments' set-ups
if(orocos_kdl_FOUND)
  target_include_directories(motif_bench PRIVATE ${orocos_kdl_INCLUDE_DIRS})
  target_link_libraries(motif_bench PRIVATE ${orocos_kdl_LIBRARIES})
endif()

# The arm-planning benchmarks need FCL (to voxelise the shelf).
if(TARGET motif::fcl)
  target_sources(motif_bench PRIVATE bench_arm.cpp bench_irl_trajectory.cpp)
  target_link_libraries(motif_bench PRIVATE motif::fcl)
endif()

# The MuJoCo contact tasks (examples/) when MuJoCo is installed.
if(TARGET motif_mujoco)
  target_sources(motif_bench PRIVATE bench_mujoco.cpp)
  target_link_libraries(motif_bench PRIVATE motif_mujoco)
endif()

# OWL-QN's baselines, when installed: libLBFGS (the same algorithm) and liblinear.
target_include_directories(motif_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests)
foreach(ref motif_reference_lbfgs motif_reference_liblinear motif_reference_cgal)
  if(TARGET ${ref})
    target_link_libraries(motif_bench PRIVATE ${ref})
  endif()
endforeach()
