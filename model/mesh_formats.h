#pragma once
// Internal to apverify_model: the per-format mesh parsers behind ReadMesh.
// Each parses bytes already read (and size-checked) and throws MeshError
// with a message that does not name the file (ReadMesh adds it).
#include <charconv>
#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>

#include "model/mesh_io.h"

namespace apverify::model::internal {

TriangleMesh ParseStl(const std::string& bytes);
TriangleMesh ParseObj(const std::string& bytes);
TriangleMesh ParseOff(const std::string& bytes);
TriangleMesh ParsePly(const std::string& bytes);
TriangleMesh ParseCollada(const std::string& bytes);

/// Whitespace-separated tokens of text, with line numbers for messages.
class TextCursor {
 public:
  explicit TextCursor(std::string_view text) : p_(text.data()), end_(text.data() + text.size()) {}
  /// The next token on the current line ("" at the end of the line).
  std::string_view TokenOnLine() {
    while (p_ < end_ && (*p_ == ' ' || *p_ == '\t' || *p_ == '\r')) ++p_;
    const char* s = p_;
    while (p_ < end_ && !IsSpace(*p_)) ++p_;
    return std::string_view(s, static_cast<size_t>(p_ - s));
  }
  /// The next token, across lines ("" at the end of the text).
  std::string_view Token() {
    while (p_ < end_ && IsSpace(*p_)) {
      if (*p_ == '\n') ++line_;
      ++p_;
    }
    return TokenOnLine();
  }
  /// Skips the rest of the current line.
  void NextLine() {
    while (p_ < end_ && *p_ != '\n') ++p_;
    if (p_ < end_) ++p_, ++line_;
  }
  bool AtEnd() const { return p_ >= end_; }
  int line() const { return line_; }
  size_t remaining() const { return static_cast<size_t>(end_ - p_); }

 private:
  static bool IsSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }
  const char* p_;
  const char* end_;
  int line_{1};
};

/// A whole token as a finite double (a leading '+' allowed); false if not.
inline bool ParseNumber(std::string_view token, double* out) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  if (token.empty()) return false;
  const auto r = std::from_chars(token.data(), token.data() + token.size(), *out);
  return r.ec == std::errc() && r.ptr == token.data() + token.size() && std::isfinite(*out);
}

/// A whole token as a non-negative integer below 2^63; false if not.
inline bool ParseCount(std::string_view token, std::uint64_t* out) {
  if (token.empty()) return false;
  const auto r = std::from_chars(token.data(), token.data() + token.size(), *out);
  return r.ec == std::errc() && r.ptr == token.data() + token.size() &&
         *out < (std::uint64_t{1} << 63);
}

/// Appends the polygon `face` (indices into mesh->vertices) fanned into triangles.
template <typename Indices>
void AddPolygon(const Indices& face, TriangleMesh* mesh) {
  for (size_t k = 2; k < face.size(); ++k)
    mesh->triangles.emplace_back(static_cast<int>(face[0]), static_cast<int>(face[k - 1]),
                                 static_cast<int>(face[k]));
}

}  // namespace apverify::model::internal
