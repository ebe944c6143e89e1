// ParseBlock: a character scanner for one line, with a recursive-descent bracket evaluator.
#include "glidepath/host/gcode/block.h"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "glidepath/common/input_error.h"

namespace glidepath::host {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegree = kPi / 180;

class Scanner {
 public:
  Scanner(const std::string& text, const std::string& file, int line) : text_(text), file_(file), line_(line) {}

  Block Run() {
    Block block;
    block.line = line_;
    if (text_.size() > kMaxBlockLength) {
      Fail(static_cast<int>(kMaxBlockLength) + 1, "the line is longer than " + std::to_string(kMaxBlockLength) + " characters");
    }
    SkipBlanks();
    if (pos_ < text_.size() && text_[pos_] == '%') {
      block.percent = true;
      return block;
    }
    while (true) {
      SkipBlanks();
      if (pos_ >= text_.size()) break;
      const char c = text_[pos_];
      if (c == '(') {
        Comment();
        block.paren_comment = true;
      } else if (c == ';') {
        block.semicolon_comment = true;
        break;
      } else if (c == '*') {
        Checksum();
        block.checksum = true;
        break;
      } else if (std::isalpha(static_cast<unsigned char>(c))) {
        ReadWord(block);
      } else if (c == '#') {
        Fail(Column(), "parameters (#) are not supported");
      } else {
        Fail(Column(), std::string("unexpected character '") + Printable(c) + "'");
      }
    }
    return block;
  }

 private:
  [[noreturn]] void Fail(int column, const std::string& message) const { GcodeFail(file_, line_, column, message); }
  int Column() const { return static_cast<int>(pos_) + 1; }
  static std::string Printable(char c) {
    if (std::isprint(static_cast<unsigned char>(c))) return std::string(1, c);
    char hex[8];
    std::snprintf(hex, sizeof hex, "\\x%02X", static_cast<unsigned char>(c));
    return hex;
  }
  char Peek() const { return pos_ < text_.size() ? static_cast<char>(std::toupper(static_cast<unsigned char>(text_[pos_]))) : '\0'; }
  void SkipBlanks() {
    while (pos_ < text_.size() && (text_[pos_] == ' ' || text_[pos_] == '\t' || text_[pos_] == '\r')) ++pos_;
  }

  void Comment() {
    const int open = Column();
    for (++pos_; pos_ < text_.size(); ++pos_) {
      if (text_[pos_] == '(') Fail(Column(), "a comment inside a comment");
      if (text_[pos_] == ')') {
        ++pos_;
        return;
      }
    }
    Fail(open, "the comment is not closed on its line");
  }

  void Checksum() {
    const int star = Column();
    unsigned sum = 0;
    for (std::size_t i = 0; i < pos_; ++i) sum ^= static_cast<unsigned char>(text_[i]);
    ++pos_;
    std::size_t digits = 0;
    unsigned given = 0;
    while (pos_ < text_.size() && std::isdigit(static_cast<unsigned char>(text_[pos_])) && digits < 4) {
      given = given * 10 + static_cast<unsigned>(text_[pos_] - '0');
      ++pos_;
      ++digits;
    }
    SkipBlanks();
    if (digits == 0 || pos_ < text_.size()) Fail(star, "a checksum is \"*\" and a number at the end of the line");
    if (given != sum) {
      Fail(star, "checksum " + std::to_string(given) + " does not match the line's (" + std::to_string(sum) + ")");
    }
  }

  void ReadWord(Block& block) {
    const int column = Column();
    const char letter = Peek();
    ++pos_;
    if (letter == 'O') Fail(column, "O-word subroutines and control flow are not supported");
    SkipBlanks();
    const double value = Value(letter, column);
    if (letter == 'N') {
      if (!block.words.empty() || block.block_number) Fail(column, "a block number N must come first in the block");
      block.block_number = value;
      return;
    }
    block.words.push_back(Word{letter, value, column});
  }

  double Value(char letter, int column) {
    const char c = Peek();
    if (c == '[') return Bracket();
    if (c == '#') Fail(Column(), "parameters (#) are not supported");
    if (c == '+' || c == '-' || c == '.' || std::isdigit(static_cast<unsigned char>(c))) return Number(true);
    Fail(column, std::string("the word ") + letter + " has no value");
  }

  // A number: optional sign (for a word's value), digits with at most one point, spaces allowed.
  double Number(bool signed_number) {
    const int column = Column();
    std::string digits;
    if (signed_number && (Peek() == '+' || Peek() == '-')) {
      digits += Peek();
      ++pos_;
      SkipBlanks();
    }
    bool point = false, any = false;
    while (pos_ < text_.size()) {
      const char c = text_[pos_];
      if (std::isdigit(static_cast<unsigned char>(c))) {
        any = true;
      } else if (c == '.' && !point) {
        point = true;
      } else if (c != ' ' && c != '\t') {
        break;
      }
      if (c != ' ' && c != '\t') digits += c;
      ++pos_;
    }
    if (!any) Fail(column, "expected a number");
    const double value = std::strtod(digits.c_str(), nullptr);
    if (!std::isfinite(value)) Fail(column, "the number is too large");
    return value;
  }

  // "[" expression "]"
  double Bracket() {
    const int open = Column();
    ++pos_;
    const double value = Sum();
    SkipBlanks();
    if (Peek() != ']') Fail(pos_ < text_.size() ? Column() : open, "expected \"]\"");
    ++pos_;
    return value;
  }

  double Sum() {
    double value = Product();
    for (;;) {
      SkipBlanks();
      const char c = Peek();
      if (c != '+' && c != '-') return value;
      ++pos_;
      const double rhs = Product();
      value = c == '+' ? value + rhs : value - rhs;
      Check(value, Column());
    }
  }

  double Product() {
    double value = Power();
    for (;;) {
      SkipBlanks();
      const int column = Column();
      const char c = Peek();
      if (c == '*' && pos_ + 1 < text_.size() && text_[pos_ + 1] == '*') return value;  // Power's
      bool mod = false;
      if (c == 'M' && Keyword("MOD")) {
        mod = true;
      } else if (c == '*' || c == '/') {
        ++pos_;
      } else {
        return value;
      }
      const double rhs = Power();
      if ((c == '/' || mod) && rhs == 0) Fail(column, mod ? "MOD by zero" : "division by zero");
      value = mod ? value - rhs * std::floor(value / rhs) : (c == '*' ? value * rhs : value / rhs);
      Check(value, column);
    }
  }

  double Power() {
    double value = Unary();
    for (;;) {
      SkipBlanks();
      if (!(Peek() == '*' && pos_ + 1 < text_.size() && text_[pos_ + 1] == '*')) return value;
      const int column = Column();
      pos_ += 2;
      value = std::pow(value, Unary());
      Check(value, column);
    }
  }

  double Unary() {
    SkipBlanks();
    if (Peek() == '-') {
      ++pos_;
      return -Unary();
    }
    if (Peek() == '+') {
      ++pos_;
      return Unary();
    }
    return Primary();
  }

  bool Keyword(const char* word) {
    std::size_t i = 0;
    for (; word[i]; ++i) {
      if (pos_ + i >= text_.size() || std::toupper(static_cast<unsigned char>(text_[pos_ + i])) != word[i]) return false;
    }
    pos_ += i;
    return true;
  }

  double Primary() {
    SkipBlanks();
    const char c = Peek();
    if (c == '[') return Bracket();
    if (c == '#') Fail(Column(), "parameters (#) are not supported");
    if (c == '.' || std::isdigit(static_cast<unsigned char>(c))) return Number(false);
    if (!std::isalpha(static_cast<unsigned char>(c))) Fail(pos_ < text_.size() ? Column() : Column() - 1, "expected a number, \"[\" or a function");
    const int column = Column();
    std::string name;
    while (std::isalpha(static_cast<unsigned char>(Peek()))) {
      name += Peek();
      ++pos_;
    }
    SkipBlanks();
    if (Peek() != '[') Fail(column, "unknown function \"" + name + "\" (or \"[\" missing after it)");
    const double x = Bracket();
    if (name == "ATAN") {
      SkipBlanks();
      if (Peek() != '/') Fail(Column(), "ATAN takes two arguments: ATAN[y]/[x]");
      ++pos_;
      SkipBlanks();
      if (Peek() != '[') Fail(Column(), "ATAN takes two arguments: ATAN[y]/[x]");
      return std::atan2(x, Bracket()) / kDegree;
    }
    return Function(name, x, column);
  }

  double Function(const std::string& name, double x, int column) const {
    auto domain = [&](bool ok) {
      if (!ok) Fail(column, name + " of " + std::to_string(x) + " is undefined");
    };
    double value = 0;
    if (name == "ABS") value = std::fabs(x);
    else if (name == "ACOS") { domain(x >= -1 && x <= 1); value = std::acos(x) / kDegree; }
    else if (name == "ASIN") { domain(x >= -1 && x <= 1); value = std::asin(x) / kDegree; }
    else if (name == "COS") value = std::cos(x * kDegree);
    else if (name == "SIN") value = std::sin(x * kDegree);
    else if (name == "TAN") value = std::tan(x * kDegree);
    else if (name == "EXP") value = std::exp(x);
    else if (name == "LN") { domain(x > 0); value = std::log(x); }
    else if (name == "SQRT") { domain(x >= 0); value = std::sqrt(x); }
    else if (name == "FIX") value = std::floor(x);
    else if (name == "FUP") value = std::ceil(x);
    else if (name == "ROUND") value = std::round(x);
    else Fail(column, "unknown function \"" + name + "\"");
    Check(value, column);
    return value;
  }

  void Check(double value, int column) const {
    if (!std::isfinite(value)) Fail(column, "the expression's value is not a finite number");
  }

  const std::string& text_;
  const std::string& file_;
  int line_;
  std::size_t pos_ = 0;
};

}  // namespace

std::optional<int> CodeTenths(double value) {
  const double tenths = std::round(value * 10);
  if (std::fabs(value * 10 - tenths) > 1e-6 || std::fabs(tenths) > 1e6) return std::nullopt;
  return static_cast<int>(tenths);
}

void GcodeFail(const std::string& file, int line, int column, const std::string& message) {
  throw InputError(file + ":" + std::to_string(line) + ":" + std::to_string(column), "", message);
}

Block ParseBlock(const std::string& text, const std::string& file, int line) {
  return Scanner(text, file, line).Run();
}

}  // namespace glidepath::host
