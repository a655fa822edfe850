// Flag parsing for the command-line tools:
//   for (sigma::ArgCursor args(argc, argv); args.next();) {
//     const std::string a = args.flag();
//     if (a == "--bag") bag = args.value(); ...
//   }
#pragma once
#include <initializer_list>
#include <stdexcept>
#include <string>

namespace sigma {

class ArgCursor {
 public:
  ArgCursor(int argc, char** argv) : argc_(argc), argv_(argv) {}
  // Moves to the next argument; false after the last one.
  bool next() { return ++i_ < argc_; }
  std::string flag() const { return argv_[i_]; }
  // Consumes the argument after the current flag; throws "<flag> needs a value" at the end.
  std::string value() {
    if (i_ + 1 >= argc_) throw std::invalid_argument(flag() + " needs a value");
    return argv_[++i_];
  }
  // The current argument is not a known flag: stores it in the first empty slot of
  // `positionals`; throws "unknown option -x" for a flag and "unexpected argument" when all
  // slots are full.
  void positional(std::initializer_list<std::string*> positionals) const {
    const std::string a = flag();
    if (!a.empty() && a[0] == '-') throw std::invalid_argument("unknown option " + a);
    for (std::string* slot : positionals)
      if (slot->empty()) {
        *slot = a;
        return;
      }
    throw std::invalid_argument("unexpected argument " + a);
  }

 private:
  int argc_;
  char** argv_;
  int i_ = 0;
};

}  // namespace sigma
