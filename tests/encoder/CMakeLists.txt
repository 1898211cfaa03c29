# One test executable per <file>_test.cpp, named encoder_<file>_test (the allocation test replaces
# the process allocator, so it must be a binary of its own anyway).
file(GLOB RLNAV_ENCODER_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(source ${RLNAV_ENCODER_TESTS})
  get_filename_component(stem ${source} NAME_WE)
  rlnav_add_test(encoder_${stem} SOURCES ${source} LIBS rlnav::encoder LABELS encoder)
endforeach()
# The allocation test counts with the replaced allocator of tests/support.
target_link_libraries(encoder_frozen_encoder_alloc_test PRIVATE rlnav_test_allocation_counter)
