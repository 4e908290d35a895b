include(GoogleTest)

# One test program per library layer, labelled with the layer's name (ctest -L io).
function(deepcap_layer_tests layer lib)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/*_test.cc)
  if(NOT srcs)
    return()
  endif()
  add_executable(${layer}_tests ${srcs})
  target_link_libraries(${layer}_tests PRIVATE deepcap_${lib} GTest::gtest_main ${ARGN})
  target_include_directories(${layer}_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${layer}_tests PRIVATE
    DEEPCAP_SHARED_DIR="${DEEPCAP_SHARED_DIR}"
    DEEPCAP_ASSIMP_MODELS="${DEEPCAP_ASSIMP_MODELS}"
    DEEPCAP_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  gtest_discover_tests(${layer}_tests PROPERTIES LABELS ${layer} DISCOVERY_TIMEOUT 60
                       WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
endfunction()

deepcap_layer_tests(core core Ceres::ceres)
deepcap_layer_tests(model io opencv_calib3d Ceres::ceres)
deepcap_layer_tests(io io opencv_calib3d)
deepcap_layer_tests(layers layers Ceres::ceres)
deepcap_layer_tests(render render opencv_imgproc deepcap_synth)
deepcap_layer_tests(losses losses Ceres::ceres)
deepcap_layer_tests(synth synth)
deepcap_layer_tests(solve solve deepcap_synth deepcap_eval OpenMP::OpenMP_CXX)
deepcap_layer_tests(eval eval deepcap_synth)
deepcap_layer_tests(learn learn deepcap_synth)
# The data-parallel tests (tests/learn/data_parallel_test.cc) start `deepcap train` processes.
target_compile_definitions(learn_tests PRIVATE DEEPCAP_BINARY="$<TARGET_FILE:deepcap>")
add_dependencies(learn_tests deepcap)

add_subdirectory(benchmarks)

# End-to-end checks of the command-line program.
add_test(NAME cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/apps/cli_test.sh $<TARGET_FILE:deepcap>
         ${DEEPCAP_SHARED_DIR} ${DEEPCAP_ASSIMP_MODELS})
set_tests_properties(cli PROPERTIES LABELS apps)
# Issue 15: synth, mvbl and train killed at seeded random points resume to the same bytes; output
# folders that cannot be written and full disks are clear errors that leave no corrupt output.
add_test(NAME kill_resume COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/apps/kill_resume_test.sh
         $<TARGET_FILE:deepcap> ${DEEPCAP_SHARED_DIR} ${DEEPCAP_ASSIMP_MODELS})
set_tests_properties(kill_resume PROPERTIES LABELS apps TIMEOUT 600)
add_test(NAME write_errors COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/apps/write_errors_test.sh
         $<TARGET_FILE:deepcap> ${DEEPCAP_SHARED_DIR} ${DEEPCAP_ASSIMP_MODELS})
set_tests_properties(write_errors PROPERTIES LABELS apps)

# Issue 15: mutated inputs of every reader (scripts/mutation_check.py --quick).
add_test(NAME mutation_check COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/apps/mutation_check_test.sh
         $<TARGET_FILE:deepcap> ${DEEPCAP_SHARED_DIR})
set_tests_properties(mutation_check PROPERTIES LABELS apps TIMEOUT 600)
