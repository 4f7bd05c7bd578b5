// OBJ/MTL lexing: whitespace, words, quoting for messages, numbers.
#include "scene/obj_lexer.h"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>

namespace radmesh::obj {

bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }

std::string_view trim(std::string_view s) {
  while (!s.empty() && isSpace(s.front())) s.remove_prefix(1);
  while (!s.empty() && isSpace(s.back())) s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> splitWords(std::string_view s) {
  std::vector<std::string_view> words;
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && isSpace(s[i])) ++i;
    std::size_t start = i;
    while (i < s.size() && !isSpace(s[i])) ++i;
    if (i > start) words.push_back(s.substr(start, i - start));
  }
  return words;
}

std::string_view restAfterKeyword(std::string_view line, std::string_view keyword) {
  line = trim(line);
  return trim(line.substr(keyword.size()));
}

// Built by append: GCC 12 gives a false -Wrestrict on "'" + std::string(s) + "'".
std::string inQuotes(std::string_view s) {
  constexpr std::size_t kMaxShown = 64;
  std::string out;
  out.reserve(std::min(s.size(), kMaxShown) + 2);
  out.push_back('\'');
  for (std::size_t i = 0; i < s.size() && i < kMaxShown; ++i) {
    const auto byte = static_cast<unsigned char>(s[i]);
    if (byte < 0x20 || byte == 0x7F) {
      static constexpr char kHex[] = "0123456789ABCDEF";
      out += "\\x";
      out.push_back(kHex[byte >> 4]);
      out.push_back(kHex[byte & 0xF]);
    } else {
      out.push_back(s[i]);
    }
  }
  if (s.size() > kMaxShown) out += "...";
  out.push_back('\'');
  return out;
}

bool readLine(std::istream& in, std::string& line) {
  if (!std::getline(in, line)) return false;
  if (!line.empty() && line.back() == '\r') line.pop_back();
  return true;
}

double parseNumber(std::string_view token, const Where& where, const std::string& what) {
  std::string_view digits = token;
  if (digits.size() > 1 && digits[0] == '+' && digits[1] != '-' && digits[1] != '+') digits.remove_prefix(1);
  double value = 0;
  auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), value, std::chars_format::general);
  if (ec == std::errc::invalid_argument || end != digits.data() + digits.size()) {
    where.fail("cannot read " + inQuotes(token) + " as a number (" + what +
               "); expected a decimal number such as 0.5, -2 or 1e-3");
  }
  if (ec == std::errc::result_out_of_range) {
    // from_chars reports both overflow and underflow; underflow to ~0 is harmless, overflow is not.
    std::string copy(digits);
    errno = 0;
    double v = std::strtod(copy.c_str(), nullptr);
    if (std::isinf(v) || std::fabs(v) > 1e300) {
      where.fail(what + " " + inQuotes(token) + " overflows a double; numbers must be finite");
    }
    value = v;
  }
  if (!std::isfinite(value)) {
    where.fail(what + " " + inQuotes(token) + " is not finite; numbers must be finite (no nan or inf)");
  }
  return value;
}

}  // namespace radmesh::obj
