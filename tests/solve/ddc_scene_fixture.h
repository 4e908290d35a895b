// A test fixture on the DDC frame of losses/ddc_frame_scene.h: skipped when the shared data is
// absent; one OpenMP thread (the sparse Cholesky's, as deepcap mvbl sets).
#pragma once

#include <gtest/gtest.h>
#include <omp.h>

#include "losses/ddc_frame_scene.h"

namespace deepcap::testing {

class DdcFrameSceneTest : public ::testing::Test {
 protected:
  void SetUp() override {
    omp_set_num_threads(1);
    scene_ = DdcFrameScene::Get();
    if (!scene_) GTEST_SKIP() << "shared DDC data not found (../shared/data/ddc)";
  }
  const DdcFrameScene* scene_ = nullptr;
};

}  // namespace deepcap::testing
