// libFuzzer target: sequence reader (tests/fuzz/fuzz_input.h).
#include "fuzz_input.h"
#include "io/sequence.h"

DEEPCAP_FUZZ_TARGET(deepcap::ParseSequenceInfo("fuzz.json", deepcap::fuzz::AsString(data, size)))
