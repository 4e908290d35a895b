// libFuzzer target: skeletool_skeleton reader (tests/fuzz/fuzz_input.h).
#include "fuzz_input.h"
#include "io/skeletool_skeleton.h"

DEEPCAP_FUZZ_TARGET(deepcap::ParseSkeletoolSkeleton("fuzz.skeleton",
                                                    deepcap::fuzz::AsString(data, size)))
