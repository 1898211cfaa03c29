# One test executable per <file>_test.cpp, named eval_<file>_test.
file(GLOB RLNAV_EVAL_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(source ${RLNAV_EVAL_TESTS})
  get_filename_component(stem ${source} NAME_WE)
  rlnav_add_test(eval_${stem} SOURCES ${source} LIBS rlnav::eval)
endforeach()
