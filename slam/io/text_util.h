// Small text helpers shared by the readers of slam/io: exact decimal-second timestamps,
// trimming and line reading with line numbers for error messages.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace abslam {

// "1305031102.175304" -> 1305031102175304000 exactly (no floating point); digits after the
// ninth decimal are rounded. Accepts a sign and exponent notation (via double). Empty on junk.
std::optional<int64_t> ParseSecondsToNs(const std::string& text);

// Strict integer: optional sign and digits only.
std::optional<int64_t> ParseInt64(const std::string& text);

// Strict floating-point number (whole string).
std::optional<double> ParseDouble(const std::string& text);

// Seconds with exactly 9 decimals from integer nanoseconds ("-0.000000001" for -1).
std::string FormatSeconds(int64_t timestamp_ns);

std::string Trim(const std::string& text);

// Whitespace-separated fields.
std::vector<std::string> SplitWhitespace(const std::string& text);

struct NumberedLine {
  int number = 0;    // 1-based
  std::string text;  // trailing CR removed
};

// All lines of a text file; throws InputError naming the file when it cannot be read.
std::vector<NumberedLine> ReadLines(const std::filesystem::path& path);

}  // namespace abslam
