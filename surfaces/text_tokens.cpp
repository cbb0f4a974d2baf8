// Tokens, numbers and quoting for the text model readers.
#include "surfaces/text_tokens.h"

#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>
#include <system_error>

namespace patchlight::detail {

bool ReadTextFile(const std::string& path, std::string* text, std::string* error) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    if (error) *error = path + ": cannot open file";
    return false;
  }
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) {
    if (error) *error = path + ": read error";
    return false;
  }
  *text = std::move(buffer).str();
  return true;
}

void SplitTokens(std::string_view line, std::vector<std::string_view>& tokens) {
  tokens.clear();
  auto space = [](char c) { return std::isspace(static_cast<unsigned char>(c)) != 0; };
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && space(line[i])) ++i;
    const size_t start = i;
    while (i < line.size() && !space(line[i])) ++i;
    if (i > start) tokens.push_back(line.substr(start, i - start));
  }
}

std::vector<std::string_view> SplitTokens(std::string_view line) {
  std::vector<std::string_view> tokens;
  SplitTokens(line, tokens);
  return tokens;
}

NumberParse ParseNumber(std::string_view token, double& value) {
  const char* first = token.data();
  const char* last = token.data() + token.size();
  if (first != last && *first == '+') ++first;  // from_chars rejects a leading '+'
  const auto [ptr, ec] = std::from_chars(first, last, value);
  if (ec == std::errc::result_out_of_range && ptr == last) return NumberParse::NotFinite;
  if (ec != std::errc() || ptr != last) return NumberParse::NotANumber;
  return std::isfinite(value) ? NumberParse::Ok : NumberParse::NotFinite;
}

std::string QuoteToken(std::string_view token, size_t maxLength) {
  std::string quoted = "'";
  for (char c : token.substr(0, maxLength)) quoted.push_back(c >= 32 && c < 127 ? c : '?');
  if (token.size() > maxLength) quoted.append("...");
  quoted.push_back('\'');
  return quoted;
}

}  // namespace patchlight::detail
