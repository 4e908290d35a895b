// libFuzzer target: skeletool_skin reader (tests/fuzz/fuzz_input.h).
#include "fuzz_input.h"
#include "io/skeletool_skin.h"

DEEPCAP_FUZZ_TARGET(deepcap::ParseSkeletoolSkin("fuzz.skin", deepcap::fuzz::AsString(data, size),
                                                deepcap::fuzz::SmallSkeleton()))
