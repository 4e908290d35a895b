file(GLOB app_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_executable(deepcap ${app_srcs})
target_link_libraries(deepcap PRIVATE deepcap_synth deepcap_solve deepcap_losses deepcap_eval deepcap_learn gflags
                                      OpenMP::OpenMP_CXX)
target_compile_options(deepcap PRIVATE -Wall -Wextra)
target_include_directories(deepcap PRIVATE ${CMAKE_SOURCE_DIR})
