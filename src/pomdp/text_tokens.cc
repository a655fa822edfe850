#include "pomdp/text_tokens.h"

#include <cctype>

namespace sigma {
namespace pomdp {

std::vector<Token> tokenize(const std::string& text, const std::string& punct,
                            const std::string& comment) {
  std::vector<Token> out;
  int line = 1;
  const size_t n = text.size();
  auto commentAt = [&](size_t i) { return !comment.empty() && text.compare(i, comment.size(), comment) == 0; };
  auto isPunct = [&](char c) { return punct.find(c) != std::string::npos; };
  for (size_t i = 0; i < n;) {
    const char c = text[i];
    if (c == '\n') ++line;
    if (std::isspace(static_cast<unsigned char>(c))) { ++i; continue; }
    if (commentAt(i)) {
      while (i < n && text[i] != '\n') ++i;
      continue;
    }
    if (isPunct(c)) {
      out.push_back({std::string(1, c), line});
      ++i;
      continue;
    }
    size_t j = i;
    while (j < n && !std::isspace(static_cast<unsigned char>(text[j])) && !isPunct(text[j]) &&
           !commentAt(j))
      ++j;
    out.push_back({text.substr(i, j - i), line});
    i = j;
  }
  return out;
}

}  // namespace pomdp
}  // namespace sigma
