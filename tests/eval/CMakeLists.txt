# One test executable per <file>_test.cpp, named eval_<file>_test.
file(GLOB RLNAV_EVAL_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(source ${RLNAV_EVAL_TESTS})
  get_filename_component(stem ${source} NAME_WE)
  rlnav_add_test(eval_${stem} SOURCES ${source} LIBS rlnav::eval)
endforeach()
# Appends do not allocate: counted with the replaced allocator of tests/support.
target_link_libraries(eval_episode_record_test PRIVATE rlnav_test_allocation_counter)
