// libFuzzer target: skeletool_meshes reader (tests/fuzz/fuzz_input.h).
#include "fuzz_input.h"
#include "io/skeletool_meshes.h"

DEEPCAP_FUZZ_TARGET(deepcap::ParseSkeletoolMeshes("fuzz.meshes",
                                                  deepcap::fuzz::AsString(data, size)))
