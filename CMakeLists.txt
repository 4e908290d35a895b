cmake_minimum_required(VERSION 3.18)
project(deepcap LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
# BLAS: the system's libblas.so.3 (OpenBLAS through Debian's alternatives). FindBLAS would pick
# ATLAS's libf77blas first, and Debian's Ceres target names it too; its reference dgemm_ would
# then serve every SuiteSparse factorisation at a fraction of OpenBLAS's speed.
set(BLA_VENDOR Generic)
find_package(Ceres REQUIRED)
foreach(target Ceres::ceres SuiteSparse::CHOLMOD)
  if(TARGET ${target})
    get_target_property(link_libraries ${target} INTERFACE_LINK_LIBRARIES)
    list(FILTER link_libraries EXCLUDE REGEX "libf77blas|libatlas")
    set_target_properties(${target} PROPERTIES INTERFACE_LINK_LIBRARIES "${link_libraries}")
  endif()
endforeach()
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs calib3d videoio)
find_package(assimp REQUIRED)
find_package(gflags REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(OpenMP REQUIRED)  # to cap the OpenMP threads of SuiteSparse and OpenBLAS
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
find_package(Torch REQUIRED)  # lib/learn only: each translation unit with torch is slow to build
# The headers of Gloo, the backend of LibTorch's c10d (lib/learn/distributed.cc: data-parallel
# training); libtorch_cpu has the backend itself, Debian's libtorch-dev lacks the headers.
find_path(GLOO_INCLUDE_DIR gloo/config.h)
if(NOT GLOO_INCLUDE_DIR)
  message(FATAL_ERROR "gloo/config.h not found: install libgloo-dev (scripts/setup.sh does)")
endif()

# Where the shared data lives (../shared from the project root); tests skip when absent.
set(DEEPCAP_SHARED_DIR "${CMAKE_SOURCE_DIR}/../shared" CACHE PATH "Shared data folder")
set(DEEPCAP_ASSIMP_MODELS "/usr/share/assimp/models" CACHE PATH "assimp-testmodels folder")

# libFuzzer targets of the readers (tests/fuzz, scripts/fuzz.sh): every library built with ASan and
# UBSan and coverage instrumentation; needs clang (Debian: clang-14, libfuzzer-14-dev).
option(DEEPCAP_FUZZ "Build the readers' libFuzzer targets (clang, ASan, UBSan)" OFF)
if(DEEPCAP_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "DEEPCAP_FUZZ needs clang (-DCMAKE_CXX_COMPILER=clang++-14)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer -gline-tables-only)
  add_link_options(-fsanitize=address,undefined)
endif()

# Sanitized builds of the test suite (scripts/test.sh --sanitize=address,undefined | thread):
# every project file instrumented; the Debian libraries are not, which ASan and UBSan accept.
# TSan sees only the races in our code (OpenMP inside SuiteSparse and OpenBLAS is not
# instrumented, so the suite runs those single-threaded; see scripts/test.sh).
set(DEEPCAP_SANITIZE "" CACHE STRING "Sanitizers to build with: address,undefined or thread")
if(DEEPCAP_SANITIZE)
  add_compile_options(-fsanitize=${DEEPCAP_SANITIZE} -fno-omit-frame-pointer -g)
  if(DEEPCAP_SANITIZE MATCHES "undefined")
    add_compile_options(-fno-sanitize-recover=undefined)
  endif()
  add_link_options(-fsanitize=${DEEPCAP_SANITIZE})
endif()

add_subdirectory(lib)
add_subdirectory(apps)

enable_testing()
add_subdirectory(tests)
if(DEEPCAP_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
