// libFuzzer target: graph_io reader (tests/fuzz/fuzz_input.h).
#include "fuzz_input.h"
#include "io/graph_io.h"

DEEPCAP_FUZZ_TARGET(deepcap::ParseEmbeddedGraph("fuzz.json", deepcap::fuzz::AsString(data, size)))
