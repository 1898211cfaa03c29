# One test executable per <file>_test.cpp, named env_<file>_test.
file(GLOB RLNAV_ENV_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(source ${RLNAV_ENV_TESTS})
  get_filename_component(stem ${source} NAME_WE)
  rlnav_add_test(env_${stem} SOURCES ${source} LIBS rlnav::env)
endforeach()
# The golden trajectory drives the robot with fidelity's mixed force/torque profile.
target_link_libraries(env_world_test PRIVATE rlnav::eval)
# Stepping does not allocate: counted with the replaced allocator of tests/support.
foreach(test world vector_env)
  if(TARGET env_${test}_test)
    target_link_libraries(env_${test}_test PRIVATE rlnav_test_allocation_counter)
  endif()
endforeach()
