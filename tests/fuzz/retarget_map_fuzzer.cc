// libFuzzer target: retarget reader (tests/fuzz/fuzz_input.h).
#include "fuzz_input.h"
#include "io/retarget.h"

DEEPCAP_FUZZ_TARGET(deepcap::ReadRetargetMap(deepcap::fuzz::AsFile(data, size, ".json")))
