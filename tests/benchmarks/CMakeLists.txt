# Google Benchmark programs; run them by hand (build/bin/<name>), never from ctest.
file(GLOB bench_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_benchmark.cc)
foreach(src ${bench_srcs})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE deepcap_solve deepcap_synth deepcap_eval deepcap_learn
                                        benchmark::benchmark
                                        OpenMP::OpenMP_CXX)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
  target_compile_definitions(${name} PRIVATE DEEPCAP_SHARED_DIR="${DEEPCAP_SHARED_DIR}"
    DEEPCAP_ASSIMP_MODELS="${DEEPCAP_ASSIMP_MODELS}" DEEPCAP_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endforeach()
