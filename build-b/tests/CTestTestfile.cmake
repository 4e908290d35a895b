# CMake generated Testfile for 
# Source directory: /work/main/tests
# Build directory: /work/main/build-b/tests
# 
# This file includes the relevant testing commands required for 
# testing this directory and lists subdirectories to be tested as well.
include("/work/main/build-b/tests/core_tests[1]_include.cmake")
include("/work/main/build-b/tests/model_tests[1]_include.cmake")
include("/work/main/build-b/tests/io_tests[1]_include.cmake")
include("/work/main/build-b/tests/layers_tests[1]_include.cmake")
subdirs("benchmarks")
