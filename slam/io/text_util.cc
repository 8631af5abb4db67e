#include "slam/io/text_util.h"

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "slam/util/error.h"

namespace abslam {

std::optional<int64_t> ParseInt64(const std::string& text) {
  const std::string t = Trim(text);
  if (t.empty()) return std::nullopt;
  size_t i = (t[0] == '-' || t[0] == '+') ? 1 : 0;
  if (i == t.size()) return std::nullopt;
  int64_t value = 0;
  for (; i < t.size(); ++i) {
    if (!std::isdigit(static_cast<unsigned char>(t[i]))) return std::nullopt;
    // EuRoC stamps have 19 digits: check the int64 range rather than the length.
    if (__builtin_mul_overflow(value, int64_t{10}, &value) ||
        __builtin_add_overflow(value, int64_t{t[i] - '0'}, &value)) {
      return std::nullopt;
    }
  }
  return t[0] == '-' ? -value : value;
}

std::optional<double> ParseDouble(const std::string& text) {
  const std::string t = Trim(text);
  if (t.empty()) return std::nullopt;
  char* end = nullptr;
  const double value = std::strtod(t.c_str(), &end);
  if (end != t.c_str() + t.size() || !std::isfinite(value)) return std::nullopt;
  return value;
}

std::optional<int64_t> ParseSecondsToNs(const std::string& text) {
  const std::string t = Trim(text);
  if (t.empty()) return std::nullopt;
  if (t.find_first_of("eE") != std::string::npos) {
    const std::optional<double> seconds = ParseDouble(t);
    if (!seconds || std::abs(*seconds) > 9.2e9) return std::nullopt;
    return static_cast<int64_t>(std::llround(*seconds * 1e9));
  }
  size_t i = 0;
  const bool negative = t[0] == '-';
  if (t[0] == '-' || t[0] == '+') ++i;
  int64_t whole = 0;
  int n_whole = 0;
  for (; i < t.size() && std::isdigit(static_cast<unsigned char>(t[i])); ++i, ++n_whole) {
    if (n_whole >= 10) return std::nullopt;  // beyond int64 nanoseconds
    whole = whole * 10 + (t[i] - '0');
  }
  int64_t frac = 0;
  int n_frac = 0;
  bool round_up = false;
  if (i < t.size() && t[i] == '.') {
    ++i;
    for (; i < t.size() && std::isdigit(static_cast<unsigned char>(t[i])); ++i, ++n_frac) {
      if (n_frac < 9) {
        frac = frac * 10 + (t[i] - '0');
      } else if (n_frac == 9) {
        round_up = t[i] >= '5';
      }
    }
  }
  if (i != t.size() || n_whole + n_frac == 0) return std::nullopt;
  if (whole > 9223372035LL) return std::nullopt;  // int64 nanoseconds end at 9223372036.85 s
  for (int k = std::min(n_frac, 9); k < 9; ++k) frac *= 10;
  const int64_t ns = whole * 1000000000LL + frac + (round_up ? 1 : 0);
  return negative ? -ns : ns;
}

std::string FormatSeconds(int64_t timestamp_ns) {
  const bool negative = timestamp_ns < 0;
  const uint64_t magnitude = negative ? static_cast<uint64_t>(-(timestamp_ns + 1)) + 1
                                      : static_cast<uint64_t>(timestamp_ns);
  char buffer[48];
  std::snprintf(buffer, sizeof(buffer), "%s%llu.%09llu", negative ? "-" : "",
                static_cast<unsigned long long>(magnitude / 1000000000ULL),
                static_cast<unsigned long long>(magnitude % 1000000000ULL));
  return buffer;
}

std::string Trim(const std::string& text) {
  size_t b = 0, e = text.size();
  while (b < e && std::isspace(static_cast<unsigned char>(text[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(text[e - 1]))) --e;
  return text.substr(b, e - b);
}

std::vector<std::string> SplitWhitespace(const std::string& text) {
  std::istringstream in(text);
  std::vector<std::string> fields;
  std::string field;
  while (in >> field) fields.push_back(field);
  return fields;
}

std::vector<NumberedLine> ReadLines(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw InputError("'" + path.string() + "': cannot be opened for reading");
  std::vector<NumberedLine> lines;
  std::string text;
  int number = 0;
  while (std::getline(in, text)) {
    ++number;
    if (!text.empty() && text.back() == '\r') text.pop_back();
    lines.push_back({number, text});
  }
  if (in.bad()) throw InputError("'" + path.string() + "': read error");
  return lines;
}

}  // namespace abslam
