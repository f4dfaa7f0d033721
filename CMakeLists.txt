cmake_minimum_required(VERSION 3.20)
project(motif VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Header-only C++20 motion generation with learned objective functions")

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)

# The library: header-only, Eigen only. No warning or -march flags here; they belong to
# the project's own targets.
add_library(motif INTERFACE)
add_library(motif::motif ALIAS motif)
target_compile_features(motif INTERFACE cxx_std_20)
target_include_directories(motif INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(motif INTERFACE Eigen3::Eigen)
find_package(Threads REQUIRED)
target_link_libraries(motif INTERFACE Threads::Threads)

# motif::fcl adds FCL for the collision/ room; motif::motif stays usable without it.
find_package(fcl 0.7 QUIET)
if(fcl_FOUND)
  add_library(motif_fcl INTERFACE)
  add_library(motif::fcl ALIAS motif_fcl)
  set_target_properties(motif_fcl PROPERTIES EXPORT_NAME fcl)
  target_link_libraries(motif_fcl INTERFACE motif fcl)
  install(TARGETS motif_fcl EXPORT motifTargets)
else()
  message(STATUS "motif: FCL not found; motif::fcl and the collision tests are not available")
endif()

# motif::urdf adds Debian's urdfdom for the urdf/ room (URDF robots); the rest never needs it.
find_package(urdfdom QUIET)
if(urdfdom_FOUND)
  add_library(motif_urdf INTERFACE)
  add_library(motif::urdf ALIAS motif_urdf)
  set_target_properties(motif_urdf PROPERTIES EXPORT_NAME urdf)
  target_link_libraries(motif_urdf INTERFACE motif urdfdom::urdfdom_model)
  install(TARGETS motif_urdf EXPORT motifTargets)
else()
  message(STATUS "motif: urdfdom not found; motif::urdf and its tests are not available")
endif()
install(DIRECTORY robots/urdf DESTINATION ${CMAKE_INSTALL_DATADIR}/motif)

# Tests, examples and benchmarks only when motif is the top-level project (or when asked).
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(MOTIF_TOP_LEVEL ON)
else()
  set(MOTIF_TOP_LEVEL OFF)
endif()
option(MOTIF_BUILD_TESTS "Build motif's tests" ${MOTIF_TOP_LEVEL})
option(MOTIF_BUILD_EXAMPLES "Build motif's examples" ${MOTIF_TOP_LEVEL})
option(MOTIF_BUILD_BENCHMARKS "Build motif's benchmarks" ${MOTIF_TOP_LEVEL})

# The optional dependencies of the examples, tests and benchmarks (never of the library),
# looked for only when those are built: a project that adds motif as a subdirectory gets
# none of these searches.
if(MOTIF_BUILD_TESTS OR MOTIF_BUILD_EXAMPLES OR MOTIF_BUILD_BENCHMARKS)
  # motif_optional(<target> <header> <library> <why>): an INTERFACE target when both are found.
  function(motif_optional target header library why)
    find_path(${target}_INCLUDE_DIR ${header})
    find_library(${target}_LIBRARY ${library})
    if(${target}_INCLUDE_DIR AND ${target}_LIBRARY)
      add_library(${target} INTERFACE)
      target_include_directories(${target} INTERFACE ${${target}_INCLUDE_DIR})
      target_link_libraries(${target} INTERFACE ${${target}_LIBRARY})
    else()
      message(STATUS "motif: ${header} not found; ${why}")
    endif()
  endfunction()

  # MuJoCo (Debian's libmujoco-dev) runs the contact tasks of motif_pi2_tasks.
  option(MOTIF_USE_MUJOCO "Build the MuJoCo examples, tests and benchmarks if MuJoCo is found" ON)
  if(MOTIF_USE_MUJOCO)
    motif_optional(motif_mujoco mujoco/mujoco.h mujoco "motif_pi2_tasks and its tests are skipped")
  endif()
  if(TARGET motif_mujoco)
    target_include_directories(motif_mujoco INTERFACE ${PROJECT_SOURCE_DIR}/examples)
    target_link_libraries(motif_mujoco INTERFACE motif)
    target_compile_definitions(motif_mujoco INTERFACE MOTIF_MUJOCO_MODELS="${PROJECT_SOURCE_DIR}/examples/mujoco")
  endif()
  # Reference solvers for optim/: libLBFGS (its OWL-QN) and liblinear (L1 logistic regression).
  motif_optional(motif_reference_lbfgs lbfgs.h lbfgs "OWL-QN is not compared with libLBFGS")
  if(TARGET motif_reference_lbfgs)
    target_compile_definitions(motif_reference_lbfgs INTERFACE MOTIF_HAVE_LIBLBFGS)
  endif()
  motif_optional(motif_reference_liblinear linear.h linear "OWL-QN is not compared with liblinear")
  if(TARGET motif_reference_liblinear)
    target_compile_definitions(motif_reference_liblinear INTERFACE MOTIF_HAVE_LIBLINEAR)
  endif()
  # CGAL's exact QP solver (Debian's libcgal-dev, header-only on GMP and MPFR): the oracle of
  # optim/qp.hpp.
  motif_optional(motif_reference_cgal CGAL/QP_functions.h gmp "the QP solver is not compared with CGAL")
  if(TARGET motif_reference_cgal)
    find_library(motif_reference_mpfr_LIBRARY mpfr)
    target_link_libraries(motif_reference_cgal INTERFACE ${motif_reference_mpfr_LIBRARY})
    target_compile_definitions(motif_reference_cgal INTERFACE MOTIF_HAVE_CGAL)
  endif()
  # GSL's natural cubic spline (Debian's libgsl-dev): the oracle of the minimum-acceleration spline.
  motif_optional(motif_reference_gsl gsl/gsl_spline.h gsl "the swing spline is not compared with GSL")
  if(TARGET motif_reference_gsl)
    find_library(motif_reference_gslcblas_LIBRARY gslcblas)
    target_link_libraries(motif_reference_gsl INTERFACE ${motif_reference_gslcblas_LIBRARY})
    target_compile_definitions(motif_reference_gsl INTERFACE MOTIF_HAVE_GSL)
  endif()
endif()

install(TARGETS motif EXPORT motifTargets)
install(DIRECTORY include/motif DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT motifTargets NAMESPACE motif:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/motif)
configure_package_config_file(cmake/motifConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/motifConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/motif)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/motifConfigVersion.cmake
  COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/motifConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/motifConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/motif)

if(MOTIF_BUILD_TESTS OR MOTIF_BUILD_EXAMPLES OR MOTIF_BUILD_BENCHMARKS)
  # Warnings for the project's own code only.
  add_library(motif_warnings INTERFACE)
  target_compile_options(motif_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                         -Wno-restrict)  # GCC 12 false positive inside std::string
endif()

if(MOTIF_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(MOTIF_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(MOTIF_BUILD_BENCHMARKS)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  else()
    message(STATUS "motif: Google Benchmark not found; benchmarks skipped")
  endif()
endif()
