// libFuzzer target: easymocap_annots reader (tests/fuzz/fuzz_input.h).
#include "fuzz_input.h"
#include "io/easymocap_annots.h"

DEEPCAP_FUZZ_TARGET(deepcap::ParseEasyMocapAnnots("fuzz.json", deepcap::fuzz::AsString(data, size)))
