# rlnav_add_module(NAME [STATIC] [SOURCES file...] [PUBLIC lib...] [PRIVATE lib...]
# [DEFINITIONS def...]): the library rlnav_NAME of every src/*.cpp of the calling directory (or of
# the SOURCES given, for a directory that holds two libraries), with the alias rlnav::NAME (its export name NAME),
# NAME/include as its public headers, C++20 as a public compile feature, the project's warnings and
# flags (rlnav_build_flags, private), and its install rules in the rlnavTargets export set. PUBLIC
# libraries are those the module's public headers include; PRIVATE those only its sources use.
# Called from each module's CMakeLists.txt, which adds what is the module's own (data files,
# definitions).
# The libraries' precompiled header: the standard library and Eigen, parsed once per build instead
# of once per source (env/src/world.cpp compiles in 2.4 s instead of 4.0 s, release). GCC accepts a
# precompiled header only where it was made with the same flags: it is made by an object library
# (libraries and it get -fPIC) with the flags and Eigen definitions every module is given
# (privately: nn's set, a superset of the ABI ones), and -Winvalid-pch (with -Werror) makes any
# mismatch a build error instead of a silent fallback to the plain headers. GCC only (clang's
# precompiled headers refuse differing definitions, which the modules have). Every module source is
# thus compiled with these headers included first: a source missing one of their #includes still
# builds.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set(RLNAV_PRECOMPILED_HEADERS_DEFAULT ON)
else()
  set(RLNAV_PRECOMPILED_HEADERS_DEFAULT OFF)
endif()
option(RLNAV_PRECOMPILED_HEADERS "Precompile the standard library, Eigen (and GoogleTest for the tests)"
       ${RLNAV_PRECOMPILED_HEADERS_DEFAULT})
set(RLNAV_PRECOMPILED_STD_HEADERS
  <algorithm> <array> <cmath> <cstdint> <filesystem> <fstream> <functional> <limits> <memory>
  <numbers> <optional> <random> <span> <sstream> <stdexcept> <string> <utility> <vector>)
if(RLNAV_PRECOMPILED_HEADERS)
  add_library(rlnav_precompiled OBJECT ${CMAKE_CURRENT_LIST_DIR}/precompiled.cpp)
  target_link_libraries(rlnav_precompiled PRIVATE Eigen3::Eigen rlnav_build_flags)
  target_compile_definitions(rlnav_precompiled PRIVATE ${RLNAV_NN_EIGEN_DEFINITIONS})
  target_compile_options(rlnav_precompiled PRIVATE -Winvalid-pch)
  target_precompile_headers(rlnav_precompiled PRIVATE ${RLNAV_PRECOMPILED_STD_HEADERS} <Eigen/Core>)
endif()

function(rlnav_add_module name)
  cmake_parse_arguments(ARG "STATIC" "" "SOURCES;PUBLIC;PRIVATE;DEFINITIONS" ${ARGN})
  if(ARG_SOURCES)
    list(TRANSFORM ARG_SOURCES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/ OUTPUT_VARIABLE sources)
  else()
    file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
  endif()
  if(ARG_STATIC)
    add_library(rlnav_${name} STATIC ${sources})
  else()
    add_library(rlnav_${name} ${sources})
  endif()
  add_library(rlnav::${name} ALIAS rlnav_${name})
  set_target_properties(rlnav_${name} PROPERTIES EXPORT_NAME ${name} OUTPUT_NAME rlnav_${name})
  # The public headers are C++20 (std::span in rlnav/env/gym.h, ...): a consumer of the installed
  # package gets the standard from the targets, not from its own CMAKE_CXX_STANDARD.
  target_compile_features(rlnav_${name} PUBLIC cxx_std_20)
  target_include_directories(rlnav_${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(rlnav_${name}
    PUBLIC ${ARG_PUBLIC}
    PRIVATE ${ARG_PRIVATE} $<BUILD_INTERFACE:rlnav_build_flags>)
  if(ARG_DEFINITIONS)
    target_compile_definitions(rlnav_${name} PUBLIC ${ARG_DEFINITIONS})
  endif()
  # nn's Eigen definitions in every module, with or without the precompiled header, so that a GCC
  # and a clang build compile every module alike (and one precompiled header serves them all).
  target_link_libraries(rlnav_${name} PRIVATE Eigen3::Eigen)
  target_compile_definitions(rlnav_${name} PRIVATE ${RLNAV_NN_EIGEN_DEFINITIONS})
  if(RLNAV_PRECOMPILED_HEADERS)
    target_compile_options(rlnav_${name} PRIVATE -Winvalid-pch)
    target_precompile_headers(rlnav_${name} REUSE_FROM rlnav_precompiled)
  endif()
  install(TARGETS rlnav_${name} EXPORT rlnavTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()
