// libFuzzer target: bvh reader (tests/fuzz/fuzz_input.h).
#include "fuzz_input.h"
#include "io/bvh.h"

DEEPCAP_FUZZ_TARGET(deepcap::ReadBvh(deepcap::fuzz::AsFile(data, size, ".bvh")))
