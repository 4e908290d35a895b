// Pieces shared by the Skeletool readers and writers (DESIGN.md 4.1): header and count lines,
// frame indices, and number formatting that reads back bit for bit.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "core/text_file.h"

namespace deepcap {

// Reads the first non-empty line and checks that it is `header` (words compared without regard
// to case or spacing, as files from different writers differ there). Throws naming the line.
void ExpectSkeletoolHeader(TextFile* file, std::string_view header);

// True when `tokens` start with the words of `keyword` ("scaling joints:").
bool TokensStartWith(const std::vector<std::string_view>& tokens, std::string_view keyword);

// Parses a count line `KEYWORD N` (N >= 0), e.g. "joints: 173"; throws naming the line.
int ParseSkeletoolCount(const TextFile& file, const std::vector<std::string_view>& tokens,
                        std::string_view keyword);

// A frame index: an integer, or an integral decimal ("12.0") as some Python writers emit.
int ParseFrameIndex(const TextFile& file, std::string_view token);

// The tokens joined by single spaces, for the "found '...'" part of an error.
std::string JoinTokens(const std::vector<std::string_view>& tokens, size_t first = 0);

// Appends the shortest decimal text that parses back to exactly `value`.
void AppendDouble(std::string* out, double value);
std::string FormatDouble(double value);

// Throws Error unless `name` is a non-empty token without spaces, tabs or line ends (the
// formats split on whitespace). `what` and `path` go into the message.
void CheckWritableName(const std::string& path, const std::string& what, const std::string& name);

}  // namespace deepcap
