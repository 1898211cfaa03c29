# One test executable per <file>_test.cpp, named agents_<file>_test.
file(GLOB RLNAV_AGENTS_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(source ${RLNAV_AGENTS_TESTS})
  get_filename_component(stem ${source} NAME_WE)
  rlnav_add_test(agents_${stem} SOURCES ${source} LIBS rlnav::agents LABELS agents)
endforeach()
