// libFuzzer target: the OpenCV/EasyMocap camera reader; the input is intri.yml, a line "===",
// then extri.yml (without the line, both files get the whole input).
#include "fuzz_input.h"
#include "io/opencv_cameras.h"

DEEPCAP_FUZZ_TARGET({
  const std::string input = deepcap::fuzz::AsString(data, size);
  const size_t split = input.find("\n===\n");
  const std::string intri = split == std::string::npos ? input : input.substr(0, split);
  const std::string extri = split == std::string::npos ? input : input.substr(split + 5);
  const std::string intri_path = deepcap::fuzz::AsFile(
      reinterpret_cast<const uint8_t*>(intri.data()), intri.size(), "_intri.yml");
  const std::string extri_path = deepcap::fuzz::AsFile(
      reinterpret_cast<const uint8_t*>(extri.data()), extri.size(), "_extri.yml");
  deepcap::ReadOpenCvCameras(intri_path, extri_path);
})
