// Helpers for reading JSON files with errors that name the file.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace deepcap {

// Parses `contents`; throws Error "NAME: expected valid JSON (...)" with nlohmann's position.
nlohmann::json ParseJson(const std::string& name, const std::string& contents);
nlohmann::json ReadJsonFile(const std::string& path);

// Writes `value` with `indent` (-1: compact) atomically.
void WriteJsonFile(const std::string& path, const nlohmann::json& value, int indent = 1);

}  // namespace deepcap
