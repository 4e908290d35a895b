// libFuzzer target: skeletool_calibration reader (tests/fuzz/fuzz_input.h).
#include "fuzz_input.h"
#include "io/skeletool_calibration.h"

DEEPCAP_FUZZ_TARGET(deepcap::ParseSkeletoolCalibration("fuzz.calibration",
                                                       deepcap::fuzz::AsString(data, size)))
