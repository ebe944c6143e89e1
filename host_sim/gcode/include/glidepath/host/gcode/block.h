// One G-code block (a line of RS274/NGC as LinuxCNC reads it) split into its words.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace glidepath::host {

// One word: an upper-case letter and its value (a number or an evaluated bracket expression).
struct Word {
  char letter = 0;
  double value = 0;
  int column = 0;  // from 1, of the letter
};

struct Block {
  int line = 0;
  std::vector<Word> words;  // in order, without the block number
  std::optional<double> block_number;  // N, first in the block
  bool percent = false;                // a "%" line (program start or end marker)
  bool paren_comment = false;          // held a ( ) comment
  bool semicolon_comment = false;      // held a ; comment
  bool checksum = false;               // ended in *NN, checked
};

// The longest line the reader takes (LinuxCNC's own limit is 256).
inline constexpr std::size_t kMaxBlockLength = 4096;

// G and M codes by tenths, as they are compared (G90.1 is 901, G1 is 10); nullopt when the value
// is not a whole number of tenths.
std::optional<int> CodeTenths(double value);

// Splits one line. Case-insensitive; spaces and tabs are skipped between and inside words;
// comments "( )" (not nested, closed on the line) and ";" to the end; "N" only as the first word;
// "*NN" at the end, the XOR of the bytes before "*" (Marlin's checksum), checked; a line whose
// first character is "%" is a marker. A value is a number ("-1.5", ".5", "3.") or a bracket
// expression: + - * / MOD ** with the usual precedence (** first, then * / MOD, then + -, left to
// right), unary - and +, and ABS ACOS ASIN ATAN[y]/[x] COS EXP FIX FUP LN ROUND SIN SQRT TAN
// (angles in degrees). Throws InputError("FILE:LINE:COLUMN", "", message) for a line too long,
// a parameter (#), an O-word, a letter without a value, a bad number or expression (division by
// zero, a function outside its domain, an unknown function, an unclosed bracket), an unclosed or
// nested comment, a wrong checksum, and any other character.
Block ParseBlock(const std::string& text, const std::string& file, int line);

// The reader's error: "FILE:LINE:COLUMN: message", exit status 2 at the CLI.
[[noreturn]] void GcodeFail(const std::string& file, int line, int column, const std::string& message);

}  // namespace glidepath::host
