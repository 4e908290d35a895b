// libFuzzer target: x_text_check, the token check of text .X files (tests/fuzz/fuzz_input.h).
#include "fuzz_input.h"
#include "io/x_text_check.h"

DEEPCAP_FUZZ_TARGET(deepcap::CheckXText("fuzz.x", deepcap::fuzz::AsString(data, size)))
