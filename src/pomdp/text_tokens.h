// The tokenizer shared by the model readers (Cassandra .pomdp, SPUDD): words separated by
// white space, single-character punctuation tokens, line comments; each token keeps its
// line number for error messages.
#pragma once
#include <string>
#include <vector>

namespace sigma {
namespace pomdp {

struct Token {
  std::string text;
  int line;
};

// `punct`: characters that are tokens of their own (".pomdp": ":"; SPUDD: "()[]").
// `comment`: the line-comment opener ("#" or "//"), which also ends a word.
std::vector<Token> tokenize(const std::string& text, const std::string& punct,
                            const std::string& comment);

}  // namespace pomdp
}  // namespace sigma
