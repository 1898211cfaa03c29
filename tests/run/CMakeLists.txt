# One test executable per <file>_test.cpp, named run_<file>_test.
file(GLOB RLNAV_RUN_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(source ${RLNAV_RUN_TESTS})
  get_filename_component(stem ${source} NAME_WE)
  rlnav_add_test(run_${stem} SOURCES ${source} LIBS rlnav::run rlnav::io)
endforeach()
