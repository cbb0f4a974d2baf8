#include "surfaces/obj_cage_reader.h"

#include "surfaces/text_tokens.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <utility>

namespace patchlight {
namespace {

using detail::NumberParse;
using detail::ParseNumber;

bool ParseInt(std::string_view token, int& value) {
  return detail::ParseInteger(token, value);
}

// Tokens of a line without its `#` comment.
std::vector<std::string_view> Tokenize(std::string_view line) {
  if (size_t hash = line.find('#'); hash != std::string_view::npos) line = line.substr(0, hash);
  return detail::SplitTokens(line);
}

std::string Quoted(std::string_view s) {
  return detail::QuoteToken(s);
}

// A `t` line kept until all faces are known (crease pairs are checked against the edges).
struct Tag {
  int line = 0;
  std::string name;
  std::vector<int> ints;
  std::vector<double> floats;
  std::vector<std::string> strings;
};

// One undirected edge: how often it was used in each direction, and where first.
struct EdgeUse {
  int forward = 0;   // as lo→hi
  int backward = 0;  // as hi→lo
  int firstLine = 0;
};

uint64_t EdgeKey(int a, int b) {
  if (a > b) std::swap(a, b);
  return (static_cast<uint64_t>(static_cast<uint32_t>(a)) << 32) | static_cast<uint32_t>(b);
}

class Parser {
 public:
  Parser(std::string_view name, std::string& error) : name_(name), error_(error) {
    cage_.name = std::string(name);
  }

  std::optional<ObjCage> Run(std::string_view text) {
    int lineNumber = 0;
    size_t pos = 0;
    while (pos <= text.size()) {
      size_t eol = text.find('\n', pos);
      if (eol == std::string_view::npos) eol = text.size();
      std::string_view line = text.substr(pos, eol - pos);
      ++lineNumber;
      if (!ParseLine(lineNumber, line)) return std::nullopt;
      pos = eol + 1;
    }
    if (cage_.faceSizes.empty()) return Fail(0, "no faces (expected `f` lines)");
    if (!ResolveFaces() || !CheckEdges() || !ApplyTags()) return std::nullopt;
    return std::move(cage_);
  }

 private:
  std::nullopt_t Fail(int line, const std::string& what) {
    error_.assign(name_);
    if (line > 0) error_.append(":").append(std::to_string(line));
    error_.append(": ").append(what);
    return std::nullopt;
  }

  bool ParseLine(int line, std::string_view text) {
    std::vector<std::string_view> tok = Tokenize(text);
    if (tok.empty()) return true;
    std::string_view kw = tok[0];
    if (kw == "v") return ParseVertex(line, tok);
    if (kw == "f") return ParseFace(line, tok);
    if (kw == "t") return ParseTag(line, tok);
    // Tolerated statements that carry nothing a subdivision cage needs.
    static constexpr std::string_view kIgnored[] = {"vt", "vn",     "vp",     "g", "o",
                                                    "s",  "usemtl", "mtllib", "l", "p"};
    for (std::string_view k : kIgnored)
      if (kw == k) return true;
    Fail(line, "unknown statement " + Quoted(kw) + " (expected v, f, t, vt, vn, g, o, s, ...)");
    return false;
  }

  bool ParseVertex(int line, const std::vector<std::string_view>& tok) {
    const size_t n = tok.size() - 1;
    if (n != 3 && n != 4 && n != 6) {
      Fail(line, "expected 3 or 4 numbers (x y z [w]), got " + std::to_string(n));
      return false;
    }
    double xyz[3];
    for (int k = 0; k < 3; ++k) {
      const NumberParse parsed = ParseNumber(tok[k + 1], xyz[k]);
      if (parsed == NumberParse::NotANumber) {
        Fail(line, "expected a number for vertex coordinate, got " + Quoted(tok[k + 1]));
        return false;
      }
      if (parsed == NumberParse::NotFinite) {
        Fail(line, "vertex coordinate " + Quoted(tok[k + 1]) + " is not finite");
        return false;
      }
    }
    for (size_t k = 4; k <= n; ++k) {
      double ignored;
      if (ParseNumber(tok[k], ignored) == NumberParse::NotANumber) {
        Fail(line, "expected a number, got " + Quoted(tok[k]));
        return false;
      }
    }
    cage_.positions.emplace_back(xyz[0], xyz[1], xyz[2]);
    return true;
  }

  bool ParseFace(int line, const std::vector<std::string_view>& tok) {
    const int n = static_cast<int>(tok.size()) - 1;
    if (n < 3) {
      Fail(line, "a face needs at least 3 vertices, got " + std::to_string(n));
      return false;
    }
    const int vertexCount = static_cast<int>(cage_.positions.size());
    for (int k = 1; k <= n; ++k) {
      std::string_view corner = tok[k];
      int index = 0;
      if (!ParseCorner(corner, index)) {
        Fail(line,
             "expected a face corner v, v/vt, v//vn or v/vt/vn with a non-zero vertex "
             "index, got " +
                 Quoted(corner));
        return false;
      }
      // Negative indices count back from the last vertex defined so far (-1 = the last).
      if (index < 0) {
        if (-index > vertexCount) {
          Fail(line, "relative vertex index " + std::to_string(index) + " reaches before the " +
                         "first vertex (" + std::to_string(vertexCount) + " defined so far)");
          return false;
        }
        cage_.faceIndices.push_back(vertexCount + index);
      } else {
        cage_.faceIndices.push_back(index - 1);  // range-checked once all vertices are known
      }
    }
    cage_.faceSizes.push_back(n);
    cage_.faceLines.push_back(line);
    return true;
  }

  // One face corner: v, v/vt, v//vn or v/vt/vn. Only v is kept; vt and vn must be integers.
  static bool ParseCorner(std::string_view corner, int& index) {
    std::string_view parts[3];
    int count = 0;
    while (true) {
      if (count == 3) return false;
      size_t slash = corner.find('/');
      parts[count++] = corner.substr(0, slash);
      if (slash == std::string_view::npos) break;
      corner.remove_prefix(slash + 1);
    }
    int ignored;
    if (!ParseInt(parts[0], index) || index == 0) return false;
    if (count == 2 && !ParseInt(parts[1], ignored)) return false;
    if (count == 3 &&
        ((!parts[1].empty() && !ParseInt(parts[1], ignored)) || !ParseInt(parts[2], ignored)))
      return false;
    return true;
  }

  bool ParseTag(int line, const std::vector<std::string_view>& tok) {
    if (tok.size() < 3) {
      Fail(line, "expected `t <name> <nint>/<nfloat>/<nstring> values...`");
      return false;
    }
    Tag tag;
    tag.line = line;
    tag.name = std::string(tok[1]);
    int counts[3] = {0, 0, 0};
    {
      std::string_view spec = tok[2];
      for (int k = 0; k < 3; ++k) {
        size_t slash = spec.find('/');
        std::string_view part = k < 2 ? spec.substr(0, slash) : spec;
        if ((k < 2 && slash == std::string_view::npos) || !ParseInt(part, counts[k]) ||
            counts[k] < 0) {
          Fail(line, "expected tag counts <nint>/<nfloat>/<nstring>, got " + Quoted(tok[2]));
          return false;
        }
        if (k < 2) spec.remove_prefix(slash + 1);
      }
    }
    const size_t expected = 3 + static_cast<size_t>(counts[0]) + counts[1] + counts[2];
    if (tok.size() != expected) {
      Fail(line, "tag " + Quoted(tag.name) + " " + std::string(tok[2]) + " expects " +
                     std::to_string(expected - 3) + " values, got " +
                     std::to_string(tok.size() - 3));
      return false;
    }
    size_t t = 3;
    for (int k = 0; k < counts[0]; ++k, ++t) {
      int value;
      if (!ParseInt(tok[t], value)) {
        Fail(line, "expected an integer in tag " + Quoted(tag.name) + ", got " + Quoted(tok[t]));
        return false;
      }
      tag.ints.push_back(value);
    }
    for (int k = 0; k < counts[1]; ++k, ++t) {
      double value;
      const NumberParse parsed = ParseNumber(tok[t], value);
      if (parsed == NumberParse::NotANumber) {
        Fail(line, "expected a number in tag " + Quoted(tag.name) + ", got " + Quoted(tok[t]));
        return false;
      }
      if (parsed == NumberParse::NotFinite) {
        Fail(line, "value " + Quoted(tok[t]) + " in tag " + Quoted(tag.name) + " is not finite");
        return false;
      }
      tag.floats.push_back(value);
    }
    for (int k = 0; k < counts[2]; ++k, ++t) tag.strings.emplace_back(tok[t]);
    tags_.push_back(std::move(tag));
    return true;
  }

  bool ResolveFaces() {
    const int vertexCount = cage_.NumVertices();
    size_t offset = 0;
    for (size_t f = 0; f < cage_.faceSizes.size(); ++f) {
      const int n = cage_.faceSizes[f];
      const int line = cage_.faceLines[f];
      for (int k = 0; k < n; ++k) {
        const int v = cage_.faceIndices[offset + k];
        if (v >= vertexCount) {
          Fail(line, "face vertex index " + std::to_string(v + 1) + " out of range (" +
                         std::to_string(vertexCount) + " vertices)");
          return false;
        }
        for (int j = 0; j < k; ++j) {
          if (cage_.faceIndices[offset + j] == v) {
            Fail(line, "face uses vertex " + std::to_string(v + 1) +
                           " twice (expected distinct vertices)");
            return false;
          }
        }
      }
      offset += n;
    }
    return true;
  }

  // Manifold, consistently oriented edges: each undirected edge at most once per direction.
  bool CheckEdges() {
    size_t offset = 0;
    for (size_t f = 0; f < cage_.faceSizes.size(); ++f) {
      const int n = cage_.faceSizes[f];
      const int line = cage_.faceLines[f];
      for (int k = 0; k < n; ++k) {
        const int a = cage_.faceIndices[offset + k];
        const int b = cage_.faceIndices[offset + (k + 1) % n];
        EdgeUse& use = edges_[EdgeKey(a, b)];
        if (use.firstLine == 0) use.firstLine = line;
        int& count = a < b ? use.forward : use.backward;
        const std::string edge = "edge " + std::to_string(a + 1) + "-" + std::to_string(b + 1);
        if (use.forward + use.backward >= 2) {
          Fail(line, "non-manifold " + edge + ": used by more than two faces (first on line " +
                         std::to_string(use.firstLine) + ")");
          return false;
        }
        if (count >= 1) {
          Fail(line, "non-manifold " + edge + ": used twice in the same direction (also on " +
                         "line " + std::to_string(use.firstLine) +
                         "), faces are inconsistently oriented");
          return false;
        }
        ++count;
      }
      offset += n;
    }
    return true;
  }

  bool CheckVertex(const Tag& tag, int v) {
    if (v < 0 || v >= cage_.NumVertices()) {
      Fail(tag.line, "tag " + Quoted(tag.name) + ": vertex " + std::to_string(v) +
                         " out of range (0-based, " + std::to_string(cage_.NumVertices()) +
                         " vertices)");
      return false;
    }
    return true;
  }

  bool CheckSharpness(const Tag& tag) {
    for (double s : tag.floats) {
      if (s < 0.0) {
        Fail(tag.line,
             "tag " + Quoted(tag.name) + ": expected sharpness >= 0, got " + std::to_string(s));
        return false;
      }
    }
    return true;
  }

  bool ExpectCounts(const Tag& tag, bool ok, const char* what) {
    if (!ok) Fail(tag.line, "tag " + Quoted(tag.name) + ": expected " + what);
    return ok;
  }

  bool ApplyTags() {
    for (const Tag& tag : tags_) {
      const size_t ni = tag.ints.size(), nf = tag.floats.size(), ns = tag.strings.size();
      if (tag.name == "crease") {
        if (!ExpectCounts(tag, ni >= 2 && ni % 2 == 0 && (nf == 1 || nf == ni / 2) && ns == 0,
                          "vertex pairs and one sharpness or one per pair (2k/1/0 or 2k/k/0)") ||
            !CheckSharpness(tag))
          return false;
        for (size_t k = 0; k < ni; k += 2) {
          const int a = tag.ints[k], b = tag.ints[k + 1];
          if (!CheckVertex(tag, a) || !CheckVertex(tag, b)) return false;
          if (a == b || !edges_.contains(EdgeKey(a, b))) {
            Fail(tag.line, "crease pair " + std::to_string(a) + " " + std::to_string(b) +
                               " is not an edge of the mesh (tag indices are 0-based)");
            return false;
          }
          cage_.creases.push_back({a, b, nf == 1 ? tag.floats[0] : tag.floats[k / 2]});
        }
      } else if (tag.name == "corner") {
        if (!ExpectCounts(tag, ni >= 1 && (nf == 1 || nf == ni) && ns == 0,
                          "vertices and one sharpness or one per vertex (k/1/0 or k/k/0)") ||
            !CheckSharpness(tag))
          return false;
        for (size_t k = 0; k < ni; ++k) {
          if (!CheckVertex(tag, tag.ints[k])) return false;
          cage_.corners.push_back({tag.ints[k], nf == 1 ? tag.floats[0] : tag.floats[k]});
        }
      } else if (tag.name == "hole") {
        if (!ExpectCounts(tag, ni >= 1 && nf == 0 && ns == 0, "face indices only (k/0/0)"))
          return false;
        for (int f : tag.ints) {
          if (f < 0 || f >= cage_.NumFaces()) {
            Fail(tag.line, "tag 'hole': face " + std::to_string(f) + " out of range (0-based, " +
                               std::to_string(cage_.NumFaces()) + " faces)");
            return false;
          }
          cage_.holes.push_back(f);
        }
      } else if (tag.name == "interpolateboundary") {
        if (!ExpectCounts(tag, ni == 1 && nf == 0 && ns == 0, "one integer (1/0/0)")) return false;
        switch (tag.ints[0]) {
          case 0:
            cage_.boundary = BoundaryInterpolation::None;
            break;
          case 1:
            cage_.boundary = BoundaryInterpolation::EdgeAndCorner;
            break;
          case 2:
            cage_.boundary = BoundaryInterpolation::EdgeOnly;
            break;
          default:
            Fail(tag.line, "tag 'interpolateboundary': expected 0, 1 or 2, got " +
                               std::to_string(tag.ints[0]));
            return false;
        }
      } else if (tag.name == "creasemethod") {
        if (!ExpectCounts(tag, ni == 0 && nf == 0 && ns == 1, "one string (0/0/1)")) return false;
        if (tag.strings[0] == "normal" || tag.strings[0] == "uniform") {
          cage_.creaseMethod = CreaseMethod::Normal;
        } else if (tag.strings[0] == "chaikin") {
          cage_.creaseMethod = CreaseMethod::Chaikin;
        } else {
          Fail(tag.line,
               "tag 'creasemethod': expected normal or chaikin, got " + Quoted(tag.strings[0]));
          return false;
        }
      } else if (tag.name == "smoothtriangles") {
        if (!ExpectCounts(tag, ni == 0 && nf == 0 && ns == 1, "one string (0/0/1)")) return false;
        if (tag.strings[0] == "catmark" || tag.strings[0] == "smooth") {
          cage_.smoothTriangles = tag.strings[0] == "smooth";
        } else {
          Fail(tag.line,
               "tag 'smoothtriangles': expected catmark or smooth, got " + Quoted(tag.strings[0]));
          return false;
        }
      } else if (tag.name == "facevaryinginterpolateboundary" ||
                 tag.name == "facevaryingpropagatecorners") {
        // Face-varying data (UVs) is not read, so its options have nothing to act on.
      } else {
        Fail(tag.line, "unknown tag " + Quoted(tag.name) +
                           " (expected crease, corner, hole, interpolateboundary, creasemethod "
                           "or smoothtriangles)");
        return false;
      }
    }
    return true;
  }

  std::string_view name_;
  std::string& error_;
  ObjCage cage_;
  std::vector<Tag> tags_;
  std::unordered_map<uint64_t, EdgeUse> edges_;
};

}  // namespace

std::optional<ObjCage> ReadObjCageText(std::string_view text, std::string_view displayName,
                                       std::string& error) {
  Parser parser(displayName, error);
  return parser.Run(text);
}

std::optional<ObjCage> ReadObjCageFile(const std::string& path, std::string& error) {
  std::string text;
  if (!detail::ReadTextFile(path, &text, &error)) return std::nullopt;
  return ReadObjCageText(text, path, error);
}

}  // namespace patchlight
