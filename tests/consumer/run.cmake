# Builds a tiny consumer of motif twice: through find_package after `cmake --install`, and
# through add_subdirectory. Run by ctest as `package_consumer`.
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})
set(prefix ${WORK_DIR}/prefix)

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed: ${ARGN}\n${out}\n${err}")
  endif()
endfunction()

# Install motif alone (no tests, examples, benchmarks).
run(${CMAKE_COMMAND} -S ${SOURCE_DIR} -B ${WORK_DIR}/motif-build -G ${GENERATOR}
    -DCMAKE_INSTALL_PREFIX=${prefix} -DMOTIF_BUILD_TESTS=OFF -DMOTIF_BUILD_EXAMPLES=OFF
    -DMOTIF_BUILD_BENCHMARKS=OFF)
run(${CMAKE_COMMAND} --install ${WORK_DIR}/motif-build)

foreach(mode find_package add_subdirectory)
  set(src ${WORK_DIR}/${mode}-src)
  file(MAKE_DIRECTORY ${src})
  if(mode STREQUAL "find_package")
    set(use "find_package(motif 0.1 REQUIRED)")
  else()
    set(use "add_subdirectory(${SOURCE_DIR} motif)")
  endif()
  file(WRITE ${src}/CMakeLists.txt "cmake_minimum_required(VERSION 3.20)
project(consumer LANGUAGES CXX)
${use}
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE motif::motif)
")
  file(WRITE ${src}/main.cpp "#include <motif/motif.hpp>
int main() {
  motif::Problem<2> p;
  p.start = Eigen::Vector2d(0.01, 0.01);
  p.goal = Eigen::Vector2d(0.99, 0.99);
  p.smoothness = motif::Smoothness{1, 0, 0};
  motif::PathCost2D cost(motif::CostMap2D::named(\"OFFSET\"));
  motif::StompParameters sp;
  sp.max_iterations = 20;
  motif::Stomp<2, motif::PathCost2D> stomp(p, cost, sp);
  const auto r = stomp.solve(p.straight_line(), 1);
  return r.iterations == 20 ? 0 : 1;
}
")
  run(${CMAKE_COMMAND} -S ${src} -B ${WORK_DIR}/${mode}-build -G ${GENERATOR}
      -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=Release)
  run(${CMAKE_COMMAND} --build ${WORK_DIR}/${mode}-build)
  run(${WORK_DIR}/${mode}-build/consumer)
  # add_subdirectory must not build motif's own tests.
  if(mode STREQUAL "add_subdirectory" AND EXISTS ${WORK_DIR}/${mode}-build/motif/tests)
    message(FATAL_ERROR "add_subdirectory built motif's tests")
  endif()
  # ... nor look for the optional dependencies of motif's tests and examples.
  if(mode STREQUAL "add_subdirectory")
    file(READ ${WORK_DIR}/${mode}-build/CMakeCache.txt cache)
    foreach(probe motif_mujoco_INCLUDE_DIR motif_reference_lbfgs_INCLUDE_DIR motif_reference_liblinear_INCLUDE_DIR)
      string(FIND "${cache}" "${probe}" found)
      if(NOT found EQUAL -1)
        message(FATAL_ERROR "add_subdirectory looked for ${probe}")
      endif()
    endforeach()
  endif()
endforeach()
message(STATUS "consumer builds via find_package and add_subdirectory")
