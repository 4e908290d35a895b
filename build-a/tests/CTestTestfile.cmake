# CMake generated Testfile for 
# Source directory: /work/main/tests
# Build directory: /work/main/build-a/tests
# 
# This file includes the relevant testing commands required for 
# testing this directory and lists subdirectories to be tested as well.
include("/work/main/build-a/tests/core_tests[1]_include.cmake")
include("/work/main/build-a/tests/model_tests[1]_include.cmake")
include("/work/main/build-a/tests/io_tests[1]_include.cmake")
subdirs("benchmarks")
