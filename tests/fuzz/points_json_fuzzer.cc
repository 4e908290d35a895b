// libFuzzer target: points_json reader (tests/fuzz/fuzz_input.h).
#include "fuzz_input.h"
#include "io/points_json.h"

DEEPCAP_FUZZ_TARGET(deepcap::ParseFramePoints("fuzz.json", deepcap::fuzz::AsString(data, size)))
