# One executable per nn source file (tests/nn/<file>_test.cpp mirrors nn/src/<file>.cpp).
foreach(file activation dense init loss lstm optimizer parameters product_blocking sequential
             serialization)
  rlnav_add_test(nn_${file}_test SOURCES ${file}_test.cpp LIBS rlnav::nn LABELS nn)
endforeach()
# Replaces the process allocator to count allocations, so it gets its own binary.
rlnav_add_test(nn_sequential_alloc_test SOURCES sequential_alloc_test.cpp LIBS rlnav::nn LABELS nn)
target_link_libraries(nn_sequential_alloc_test PRIVATE rlnav_test_allocation_counter)
