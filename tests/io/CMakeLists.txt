rlnav_add_test(io_input_error_test SOURCES input_error_test.cpp LIBS rlnav::io)
rlnav_add_test(io_csv_test SOURCES csv_test.cpp LIBS rlnav::io)
rlnav_add_test(io_file_io_test SOURCES file_io_test.cpp LIBS rlnav::io)
