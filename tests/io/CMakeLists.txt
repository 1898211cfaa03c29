# One executable per io source file (tests/io/<file>_test.cpp mirrors io/src/<file>.cpp).
foreach(file archive binary csv file_io input_error same_file text training_log)
  rlnav_add_test(io_${file}_test SOURCES ${file}_test.cpp LIBS rlnav::io LABELS io)
endforeach()
