// OBJ/MTL lexing: lines, words, quoted tokens for messages, locale-independent numbers, file:line.
#pragma once

#include <istream>
#include <string>
#include <string_view>
#include <vector>

#include "core/error.h"

namespace radmesh::obj {

/// The whitespace of OBJ and MTL lines: space, tab, CR, FF, VT (not the locale's).
bool isSpace(char c);

/// s without leading and trailing isSpace() characters.
std::string_view trim(std::string_view s);

/// The words of s separated by runs of isSpace(); views into s. O(|s|).
std::vector<std::string_view> splitWords(std::string_view s);

/// Text after the keyword, trimmed: material names may contain spaces. Precondition: the
/// trimmed line starts with keyword.
std::string_view restAfterKeyword(std::string_view line, std::string_view keyword);

/// Quotes a token for a message. Control bytes (binary junk, a NUL that would cut the message
/// short) are escaped as \xNN; other bytes are kept, so UTF-8 names stay readable. Tokens longer
/// than 64 bytes are cut and end in "...".
std::string inQuotes(std::string_view s);

/// Reads one physical line; strips the CR of CRLF files. Returns false at end of input.
bool readLine(std::istream& in, std::string& line);

/// A position in one input file, used to build error messages and warnings.
struct Where {
  const std::string* file;
  std::size_t line;
  [[noreturn]] void fail(const std::string& message) const { throw InputError(*file, line, message); }
  std::string str() const { return *file + ":" + std::to_string(line); }
};

/// Parses a decimal floating-point number; `what` names the value in error messages. Throws
/// InputError at `where` unless the whole token is a finite number (from_chars: locale-independent,
/// unlike strtod, and it rejects trailing garbage).
double parseNumber(std::string_view token, const Where& where, const std::string& what);

}  // namespace radmesh::obj
