#include "surfaces/bpt_reader.h"

#include "surfaces/text_tokens.h"

#include <charconv>
#include <cmath>
#include <system_error>
#include <vector>

namespace patchlight {
namespace {

// Splits text into lines and lines into whitespace-separated tokens, keeping 1-based line
// numbers for messages. Blank lines are skipped by Next().
class LineReader {
 public:
  explicit LineReader(std::string_view text) : text_(text) {}

  // Advances to the next non-blank line; false at end of text.
  bool Next(std::vector<std::string_view>& tokens) {
    while (pos_ < text_.size()) {
      size_t end = text_.find('\n', pos_);
      if (end == std::string_view::npos) end = text_.size();
      const std::string_view line = text_.substr(pos_, end - pos_);
      pos_ = end + 1;
      ++line_;
      detail::SplitTokens(line, tokens);
      if (!tokens.empty()) return true;
    }
    return false;
  }
  int Line() const { return line_; }
  // The line number an "unexpected end of file" refers to: one past the last line.
  int EndLine() const {
    int newlines = 0;
    for (char c : text_) newlines += c == '\n';
    const bool unterminated = !text_.empty() && text_.back() != '\n';
    return newlines + (unterminated ? 2 : 1);
  }

 private:
  std::string_view text_;
  size_t pos_ = 0;
  int line_ = 0;
};

std::string Quote(std::string_view token) {
  return detail::QuoteToken(token, 24);
}

using Parse = detail::NumberParse;
Parse ParseDouble(std::string_view token, double& out) {
  return detail::ParseNumber(token, out);
}

bool ParseInt(std::string_view token, long long& out) {
  return detail::ParseInteger(token, out);
}

class BptParser {
 public:
  BptParser(std::string_view text, const std::string& name) : reader_(text), name_(name) {}

  std::shared_ptr<BezierPatchSet> Run(std::string* error) {
    auto set = Parse();
    if (!set && error) *error = message_;
    return set;
  }

 private:
  std::nullptr_t Fail(int line, const std::string& what) {
    message_ = name_ + ":" + std::to_string(line) + ": " + what;
    return nullptr;
  }

  std::shared_ptr<BezierPatchSet> Parse() {
    std::vector<std::string_view> tok;

    // Header: the patch count.
    if (!reader_.Next(tok)) return Fail(1, "empty file, expected the patch count");
    long long count = 0;
    if (tok.size() != 1 || !ParseInt(tok[0], count))
      return Fail(reader_.Line(), "expected one integer (the patch count), got " + Describe(tok));
    if (count < 1)
      return Fail(reader_.Line(), "expected a positive patch count, got " + std::to_string(count));
    if (count > kMaxBptPatches)
      return Fail(reader_.Line(), "expected at most " + std::to_string(kMaxBptPatches) +
                                      " patches, got " + std::to_string(count));

    // Patches, appended as they are read: a huge declared count costs nothing until its data
    // is actually there.
    auto set = std::make_shared<BezierPatchSet>();
    for (long long p = 0; p < count; ++p) {
      const std::string which = "patch " + std::to_string(p);
      if (!reader_.Next(tok))
        return Fail(reader_.EndLine(), "unexpected end of file: expected the degrees of " + which +
                                           " of " + std::to_string(count));
      long long du = 0, dv = 0;
      if (tok.size() != 2 || !ParseInt(tok[0], du) || !ParseInt(tok[1], dv))
        return Fail(reader_.Line(),
                    "expected two integers (degU degV) for " + which + ", got " + Describe(tok));
      if (du < 1 || du > kMaxBezierDegree || dv < 1 || dv > kMaxBezierDegree)
        return Fail(reader_.Line(), "degree out of range 1.." + std::to_string(kMaxBezierDegree) +
                                        " for " + which + ", got " + std::to_string(du) + " " +
                                        std::to_string(dv));
      const int n = static_cast<int>((du + 1) * (dv + 1));
      std::vector<glm::dvec3> points;
      std::vector<double> weights;
      points.reserve(n);  // ≤ 256: bounded by the degree check above
      size_t arity = 0;   // 3 or 4, fixed by the patch's first point
      for (int k = 0; k < n; ++k) {
        if (!reader_.Next(tok))
          return Fail(reader_.EndLine(), "unexpected end of file: " + which + " needs " +
                                             std::to_string(n) + " points, got " +
                                             std::to_string(k));
        if (tok.size() != 3 && tok.size() != 4)
          return Fail(reader_.Line(),
                      "expected 3 or 4 numbers (x y z [w]), got " + std::to_string(tok.size()));
        if (k == 0) arity = tok.size();
        if (tok.size() != arity)
          return Fail(reader_.Line(), "expected " + std::to_string(arity) +
                                          " numbers like the first point of " + which +
                                          " (a patch is all 'x y z' or all 'x y z w'), got " +
                                          std::to_string(tok.size()));
        double c[4] = {0.0, 0.0, 0.0, 1.0};
        for (size_t t = 0; t < tok.size(); ++t) {
          switch (ParseDouble(tok[t], c[t])) {
            case Parse::Ok:
              break;
            case Parse::NotANumber:
              return Fail(reader_.Line(), "expected a number, got " + Quote(tok[t]));
            case Parse::NotFinite:
              return Fail(reader_.Line(), "expected a finite number, got " + Quote(tok[t]));
          }
        }
        if (arity == 4 && !(c[3] > 0.0))
          return Fail(reader_.Line(), "expected a positive weight, got " + Quote(tok[3]));
        points.emplace_back(c[0], c[1], c[2]);
        if (arity == 4) weights.push_back(c[3]);
      }
      set->Add(BezierPatch(static_cast<int>(du), static_cast<int>(dv), std::move(points),
                           std::move(weights)));
    }

    // Nothing but blank lines may follow.
    if (reader_.Next(tok))
      return Fail(reader_.Line(), "expected end of file after " + std::to_string(count) +
                                      " patches, got " + Describe(tok));
    return set;
  }

  static std::string Describe(const std::vector<std::string_view>& tok) {
    std::string s = std::to_string(tok.size()) + (tok.size() == 1 ? " token" : " tokens");
    if (!tok.empty()) s += " starting " + Quote(tok[0]);
    return s;
  }

  LineReader reader_;
  const std::string& name_;
  std::string message_;
};

}  // namespace

std::shared_ptr<BezierPatchSet> ReadBptText(std::string_view text, const std::string& displayName,
                                            std::string* error) {
  return BptParser(text, displayName).Run(error);
}

std::shared_ptr<BezierPatchSet> ReadBptFile(const std::string& path, std::string* error) {
  std::string text;
  if (!detail::ReadTextFile(path, &text, error)) return nullptr;
  return ReadBptText(text, path, error);
}

}  // namespace patchlight
