// The object library that makes the modules' precompiled header (cmake/RlnavModule.cmake); it
// defines nothing.
