// libFuzzer target: landmarks_io reader (tests/fuzz/fuzz_input.h).
#include "fuzz_input.h"
#include "io/landmarks_io.h"

DEEPCAP_FUZZ_TARGET(deepcap::ParseLandmarks("fuzz.json", deepcap::fuzz::AsString(data, size),
                                            deepcap::fuzz::SmallSkeleton()))
