// Helpers for reading JSON files with errors that name the file.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace deepcap {

// Arrays and objects nested deeper than this are refused by ParseJson (no format here nests more
// than a few levels; nlohmann's dump() and other recursive walks overflow the stack near 100 000).
constexpr int kMaxJsonDepth = 100;

// Parses `contents`; throws Error "NAME:LINE: expected valid JSON (...)" with the line of
// nlohmann's position for a syntax error or a number out of range (1e309), and
// "NAME:LINE: expected JSON nested at most 100 deep" for deeper nesting.
nlohmann::json ParseJson(const std::string& name, const std::string& contents);
nlohmann::json ReadJsonFile(const std::string& path);

// A short, printable description of a JSON value for the "found" part of an error: scalars and
// small containers as compact JSON text (non-ASCII escaped), cut to about `max_chars` with "...";
// the walk stops at the budget, so a huge or deep value costs no more than a small one.
std::string DescribeJson(const nlohmann::json& value, size_t max_chars = 60);

// For a reader's walk over parsed JSON: a nlohmann::json::exception it lets through (a get<T>()
// of the wrong type, a missing key of at()) becomes an Error "NAME: expected JSON of the
// documented types (...)", so the message names the file. Use in a catch block.
[[noreturn]] void ThrowJsonValueError(const std::string& name, const nlohmann::json::exception& e);

// Writes `value` with `indent` (-1: compact) atomically.
void WriteJsonFile(const std::string& path, const nlohmann::json& value, int indent = 1);

}  // namespace deepcap
