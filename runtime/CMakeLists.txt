# fsmc: C99 runtime of fuzzysmc (sliding mode depth control with fuzzy tuning).
#
#   fsmc             controllers (FIS, surface, SMC / fuzzy-tuned SMC, PID, baselines) and
#                    estimators: what a vehicle links
#   fsmc_sim         host-only closed-loop simulation + batch entry point (links fsmc)
#   fsmc_sim_shared  SHARED library with both, for Python ctypes (FSMC_BUILD_SHARED_SIM=ON)
#
# Use with add_subdirectory(runtime) and target_link_libraries(app PRIVATE fsmc::fsmc); or
# find_package(fsmc CONFIG REQUIRED) with fsmc_DIR=runtime/cmake (builds from these sources; the
# fuzzysmc wheel ships them: fsmc_DIR=$(python -m fuzzysmc --cmake-dir)); or install and
# find_package(fsmc CONFIG REQUIRED) with the installed targets.
cmake_minimum_required(VERSION 3.15)
project(fsmc C)
set(FSMC_VERSION 0.1.0)

if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(FSMC_TOP_LEVEL ON)
else()
  set(FSMC_TOP_LEVEL OFF)
endif()

option(FSMC_USE_FLOAT "fsmc_real_t is float instead of double" OFF)
option(FSMC_WERROR "Treat compiler warnings as errors" ON)
option(FSMC_BUILD_SHARED_SIM "Build fsmc_sim_shared (SHARED, for Python ctypes)" OFF)
# The copy of the runtime inside the fuzzysmc wheel has no tests/ directory.
if(FSMC_TOP_LEVEL AND EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/tests/CMakeLists.txt")
  set(FSMC_TESTS_DEFAULT ON)
else()
  set(FSMC_TESTS_DEFAULT OFF)
endif()
option(FSMC_BUILD_TESTS "Build the CTest programs" ${FSMC_TESTS_DEFAULT})
option(FSMC_SANITIZE "Build everything with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(FSMC_STRICT_FP "Forbid FMA contraction (-ffp-contract=off) for parity with numpy" ON)
# Speed of the host library only (fsmc_sim_shared; the embedded fsmc target is untouched): link-time
# optimisation lets the batch loop inline the controller, plant and metrics steps across files.
# Neither changes a result bit: IEEE semantics are kept (no -ffast-math, no contraction).
option(FSMC_LTO "Link-time optimisation of fsmc_sim_shared (when the toolchain supports it)" ON)
option(FSMC_INSTALL "Generate install and package-config rules" ${FSMC_TOP_LEVEL})
option(FSMC_BUILD_EXAMPLES "Build the examples (tested when FSMC_BUILD_TESTS)" ${FSMC_TOP_LEVEL})

set(CMAKE_C_STANDARD 99)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)

include(GNUInstallDirs)

find_library(FSMC_LIBM m)

# Flags shared by every target of this project (PRIVATE: never forced on consumers).
function(fsmc_configure_target tgt)
  if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(${tgt} PRIVATE -std=c99 -Wall -Wextra -Wpedantic)
    if(FSMC_WERROR)
      target_compile_options(${tgt} PRIVATE -Werror)
    endif()
    if(FSMC_STRICT_FP)
      target_compile_options(${tgt} PRIVATE -ffp-contract=off)
    endif()
    if(FSMC_SANITIZE)
      target_compile_options(${tgt} PRIVATE -fsanitize=address,undefined
                                            -fno-sanitize-recover=all -fno-omit-frame-pointer)
      target_link_options(${tgt} PRIVATE -fsanitize=address,undefined)
    endif()
  elseif(MSVC)
    target_compile_options(${tgt} PRIVATE /W4)
    if(FSMC_WERROR)
      target_compile_options(${tgt} PRIVATE /WX)
    endif()
    if(FSMC_STRICT_FP)
      target_compile_options(${tgt} PRIVATE /fp:precise)
    endif()
  endif()
endfunction()

# The host library's speed flags (docs/benchmarks.md, "(c) Batch throughput"):
# -fno-semantic-interposition lets a PIC library inline and call its own exported functions
# directly (nobody interposes them: the library is loaded by path); LTO inlines across files.
function(fsmc_host_speed tgt)
  if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
    include(CheckCCompilerFlag)
    check_c_compiler_flag(-fno-semantic-interposition FSMC_HAS_NO_SEMANTIC_INTERPOSITION)
    if(FSMC_HAS_NO_SEMANTIC_INTERPOSITION)
      target_compile_options(${tgt} PRIVATE -fno-semantic-interposition)
    endif()
  endif()
  if(FSMC_LTO AND NOT FSMC_SANITIZE)
    include(CheckIPOSupported)
    check_ipo_supported(RESULT fsmc_ipo_ok OUTPUT fsmc_ipo_msg LANGUAGES C)
    if(fsmc_ipo_ok)
      set_property(TARGET ${tgt} PROPERTY INTERPROCEDURAL_OPTIMIZATION ON)
      if(FSMC_STRICT_FP AND CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
        target_link_options(${tgt} PRIVATE -ffp-contract=off) # code is generated at link time
      endif()
    endif()
  endif()
endfunction()

function(fsmc_public_usage tgt)
  target_include_directories(${tgt} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_compile_features(${tgt} PUBLIC c_std_99)
  if(FSMC_USE_FLOAT)
    target_compile_definitions(${tgt} PUBLIC FSMC_USE_FLOAT=1)
  endif()
  if(FSMC_LIBM)
    target_link_libraries(${tgt} PUBLIC m)
  endif()
  fsmc_configure_target(${tgt})
endfunction()

set(FSMC_CORE_SOURCES src/fis.c src/nominal.c src/smc.c src/pid.c src/estimators.c src/baselines.c
    src/thruster.c)
set(FSMC_SIM_SOURCES src/sim_models.c src/sim_metrics.c src/sim_batch.c src/sim_abi.c)
list(APPEND FSMC_SIM_SOURCES src/sim_ctrl.c src/sim_est.c) # incremental controller, estimator

add_library(fsmc ${FSMC_CORE_SOURCES})
fsmc_public_usage(fsmc)
add_library(fsmc::fsmc ALIAS fsmc)

list(APPEND FSMC_SIM_SOURCES src/sim_signals.c) # which signals each kind fills
add_library(fsmc_sim ${FSMC_SIM_SOURCES})
target_link_libraries(fsmc_sim PUBLIC fsmc)
fsmc_configure_target(fsmc_sim)
add_library(fsmc::fsmc_sim ALIAS fsmc_sim)

set(FSMC_EXPORT_TARGETS fsmc fsmc_sim)
if(FSMC_BUILD_SHARED_SIM)
  add_library(fsmc_sim_shared SHARED ${FSMC_CORE_SOURCES} ${FSMC_SIM_SOURCES})
  fsmc_public_usage(fsmc_sim_shared)
  # loaded with ctypes by path, never linked against: one unversioned file
  # (libfsmc_sim_shared.so / .dylib / fsmc_sim_shared.dll) that can be copied into fuzzysmc/_lib/
  set_target_properties(fsmc_sim_shared PROPERTIES
    POSITION_INDEPENDENT_CODE ON
    WINDOWS_EXPORT_ALL_SYMBOLS ON)
  add_library(fsmc::fsmc_sim_shared ALIAS fsmc_sim_shared)
  fsmc_host_speed(fsmc_sim_shared)
  # fsmc_sim.cdef next to the library: its declarations for the Python binding (cffi, ABI mode)
  add_custom_command(TARGET fsmc_sim_shared POST_BUILD
    COMMAND ${CMAKE_COMMAND} "-DCC=${CMAKE_C_COMPILER}" "-DCC_ID=${CMAKE_C_COMPILER_ID}"
            "-DINCLUDE=${CMAKE_CURRENT_SOURCE_DIR}/include" "-DUSE_FLOAT=${FSMC_USE_FLOAT}"
            "-DWORK=${CMAKE_CURRENT_BINARY_DIR}/cdef" "-DOUT=$<TARGET_FILE_DIR:fsmc_sim_shared>/fsmc_sim.cdef"
            -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/fsmc_cdef.cmake
    VERBATIM)
  list(APPEND FSMC_EXPORT_TARGETS fsmc_sim_shared)
endif()

if(FSMC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(FSMC_BUILD_EXAMPLES)
  add_executable(fsmc_example_depth_autopilot examples/depth_autopilot.c)
  target_link_libraries(fsmc_example_depth_autopilot PRIVATE fsmc)
  fsmc_configure_target(fsmc_example_depth_autopilot)
  if(FSMC_BUILD_TESTS)
    foreach(rate 10 50 1000)
      add_test(NAME example_autopilot_${rate}hz COMMAND fsmc_example_depth_autopilot ${rate})
    endforeach()
  endif()
endif()

if(FSMC_INSTALL)
  include(CMakePackageConfigHelpers)
  set(FSMC_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/fsmc)
  install(TARGETS ${FSMC_EXPORT_TARGETS} EXPORT fsmcTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
    INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(DIRECTORY include/fsmc DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(EXPORT fsmcTargets NAMESPACE fsmc:: DESTINATION ${FSMC_CMAKE_DIR})
  export(EXPORT fsmcTargets NAMESPACE fsmc::
    FILE ${CMAKE_CURRENT_BINARY_DIR}/fsmcTargets.cmake)
  configure_package_config_file(cmake/fsmcConfig.cmake.in
    ${CMAKE_CURRENT_BINARY_DIR}/fsmcConfig.cmake
    INSTALL_DESTINATION ${FSMC_CMAKE_DIR})
  write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/fsmcConfigVersion.cmake
    VERSION ${FSMC_VERSION} COMPATIBILITY SameMinorVersion)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/fsmcConfig.cmake
    ${CMAKE_CURRENT_BINARY_DIR}/fsmcConfigVersion.cmake DESTINATION ${FSMC_CMAKE_DIR})
endif()
