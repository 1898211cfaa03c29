# rlnav::io — file plumbing shared by every module: located input errors, a strict CSV reader and
# writer, and atomic file output. No third-party dependency.
add_library(rlnav_io
  src/archive.cpp
  src/binary.cpp
  src/csv.cpp
  src/file_io.cpp
  src/input_error.cpp
  src/json.cpp
  src/same_file.cpp
  src/text.cpp
  src/training_log.cpp)
add_library(rlnav::io ALIAS rlnav_io)
set_target_properties(rlnav_io PROPERTIES EXPORT_NAME io OUTPUT_NAME rlnav_io)
target_include_directories(rlnav_io PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(rlnav_io PRIVATE $<BUILD_INTERFACE:rlnav_build_flags>)
install(TARGETS rlnav_io EXPORT rlnavTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
