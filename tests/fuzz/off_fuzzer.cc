// libFuzzer target: mesh_io reader (tests/fuzz/fuzz_input.h).
#include "fuzz_input.h"
#include "io/mesh_io.h"

DEEPCAP_FUZZ_TARGET(deepcap::ReadOff(deepcap::fuzz::AsFile(data, size, ".off")))
