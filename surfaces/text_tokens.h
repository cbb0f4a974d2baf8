// patchlight — surfaces: the pieces every text model reader shares (.bpt, OBJ cages, OBJ
// free-form): reading the file, splitting a line into tokens, reading a whole token as a
// number, and quoting a token in a one-line error message.
#pragma once

#include <charconv>
#include <string>
#include <string_view>
#include <vector>

namespace patchlight::detail {

/// Reads the whole file at `path` into *text; false and "<path>: cannot open file" or
/// "<path>: read error" in *error otherwise.
bool ReadTextFile(const std::string& path, std::string* text, std::string* error);

/// The whitespace-separated tokens of `line`, as views into it (`tokens` is cleared first).
void SplitTokens(std::string_view line, std::vector<std::string_view>& tokens);
std::vector<std::string_view> SplitTokens(std::string_view line);

/// ParseNumber's outcome.
enum class NumberParse { Ok, NotANumber, NotFinite };

/// Reads the whole token as a double (a leading '+' is allowed). NotFinite for NaN, Inf and
/// values beyond the double range (then `value` is unspecified); NotANumber for anything else
/// that is not entirely a number.
NumberParse ParseNumber(std::string_view token, double& value);

/// Reads the whole token as an integer of type Int (a leading '+' is allowed); false if it is
/// not entirely an integer or does not fit.
template <class Int>
bool ParseInteger(std::string_view token, Int& value) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  const char* end = token.data() + token.size();
  const auto [ptr, ec] = std::from_chars(token.data(), end, value);
  return ec == std::errc() && ptr == end;
}

/// 'token' in quotes for a message: printable ASCII only (others shown as '?') and cut after
/// `maxLength` characters with "...", so a binary file still gives a one-line message.
std::string QuoteToken(std::string_view token, size_t maxLength = 40);

}  // namespace patchlight::detail
