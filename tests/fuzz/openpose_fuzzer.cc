// libFuzzer target: openpose reader (tests/fuzz/fuzz_input.h).
#include "fuzz_input.h"
#include "io/openpose.h"

DEEPCAP_FUZZ_TARGET(deepcap::ParseOpenPoseJson("fuzz.json", deepcap::fuzz::AsString(data, size)))
