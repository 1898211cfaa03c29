# The binding-overhead benchmark (docs/python.md): one reset/step-sized call bound with nanobind and
# with pybind11, built against the Python that runs it. Configured by run.sh, not by the main tree.
cmake_minimum_required(VERSION 3.25)
project(rlnav_python_binding_bench LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(Python 3.11 REQUIRED COMPONENTS Interpreter Development.Module)
execute_process(COMMAND "${Python_EXECUTABLE}" -m nanobind --cmake_dir
                OUTPUT_VARIABLE nanobind_ROOT OUTPUT_STRIP_TRAILING_WHITESPACE COMMAND_ERROR_IS_FATAL ANY)
execute_process(COMMAND "${Python_EXECUTABLE}" -m pybind11 --cmakedir
                OUTPUT_VARIABLE pybind11_DIR OUTPUT_STRIP_TRAILING_WHITESPACE COMMAND_ERROR_IS_FATAL ANY)
find_package(nanobind CONFIG REQUIRED)
find_package(pybind11 CONFIG REQUIRED)

nanobind_add_module(nanobind_step NB_STATIC nanobind_module.cpp)
pybind11_add_module(pybind11_step pybind11_module.cpp)
foreach(t nanobind_step pybind11_step)
  target_compile_options(${t} PRIVATE -Wall -Wextra -Wpedantic)
endforeach()
