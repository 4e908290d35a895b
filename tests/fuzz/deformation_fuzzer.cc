// libFuzzer target: deformation_io reader (tests/fuzz/fuzz_input.h).
#include "fuzz_input.h"
#include "io/deformation_io.h"

DEEPCAP_FUZZ_TARGET(deepcap::ParseDeformation("fuzz.json", deepcap::fuzz::AsString(data, size)))
