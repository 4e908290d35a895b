# Layers in dependency order: core <- model <- io <- layers <- render <- {losses, synth}
# <- solve, eval; learn (the only layer with LibTorch) sits on solve.
# Each layer only links the layers before it.
function(deepcap_layer name)
  cmake_parse_arguments(L "" "" "DEPS" ${ARGN})
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*.cc)
  if(NOT srcs)  # a header-only layer
    add_library(deepcap_${name} INTERFACE)
    target_include_directories(deepcap_${name} INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(deepcap_${name} INTERFACE ${L_DEPS})
    return()
  endif()
  add_library(deepcap_${name} STATIC ${srcs})
  target_include_directories(deepcap_${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(deepcap_${name} PUBLIC ${L_DEPS})
  target_compile_options(deepcap_${name} PRIVATE -Wall -Wextra)
endfunction()

deepcap_layer(core DEPS Eigen3::Eigen)
deepcap_layer(model DEPS deepcap_core)
deepcap_layer(io DEPS deepcap_model assimp::assimp nlohmann_json::nlohmann_json
              opencv_core opencv_imgcodecs opencv_videoio)
deepcap_layer(layers DEPS deepcap_io Ceres::ceres)
deepcap_layer(render DEPS deepcap_layers opencv_core opencv_imgproc opencv_imgcodecs opencv_videoio)
deepcap_layer(losses DEPS deepcap_render Ceres::ceres)
deepcap_layer(synth DEPS deepcap_render)
deepcap_layer(solve DEPS deepcap_losses SuiteSparse::CHOLMOD)
deepcap_layer(eval DEPS deepcap_render)
deepcap_layer(learn DEPS deepcap_solve opencv_imgcodecs ${TORCH_LIBRARIES})
# Lets readers find the project's own data (default landmark files) from any working directory.
target_compile_definitions(deepcap_io PRIVATE DEEPCAP_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
