// libFuzzer target: skeletool_motion reader (tests/fuzz/fuzz_input.h).
#include "fuzz_input.h"
#include "io/skeletool_motion.h"

DEEPCAP_FUZZ_TARGET(deepcap::ParseSkeletoolMotion("fuzz.motion",
                                                  deepcap::fuzz::AsString(data, size)))
