# rlnav_add_module(NAME [STATIC] [SOURCES file...] [PUBLIC lib...] [PRIVATE lib...]
# [DEFINITIONS def...]): the library rlnav_NAME of every src/*.cpp of the calling directory (or of
# the SOURCES given, for a directory that holds two libraries), with the alias rlnav::NAME (its export name NAME),
# NAME/include as its public headers, C++20 as a public compile feature, the project's warnings and
# flags (rlnav_build_flags, private), and its install rules in the rlnavTargets export set. PUBLIC
# libraries are those the module's public headers include; PRIVATE those only its sources use.
# Called from each module's CMakeLists.txt, which adds what is the module's own (data files,
# definitions).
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
  install(TARGETS rlnav_${name} EXPORT rlnavTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()
