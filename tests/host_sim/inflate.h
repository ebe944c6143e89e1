// Inflate: a small zlib/DEFLATE decoder (RFC 1950/1951) for reading screenshots in tests, so
// that the suite needs no compression library (which the cross builds lack).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace glidepath::host::inflate {

class BitReader {
 public:
  BitReader(const uint8_t* data, size_t size) : data_(data), size_(size) {}
  // Reads `n` bits, least significant first; false past the end.
  bool Bits(int n, uint32_t* out) {
    uint32_t value = 0;
    for (int i = 0; i < n; ++i) {
      if (at_ >= size_) return false;
      value |= static_cast<uint32_t>((data_[at_] >> bit_) & 1u) << i;
      if (++bit_ == 8) {
        bit_ = 0;
        ++at_;
      }
    }
    *out = value;
    return true;
  }
  void AlignToByte() {
    if (bit_ != 0) {
      bit_ = 0;
      ++at_;
    }
  }
  size_t byte_position() const { return at_; }

 private:
  const uint8_t* data_;
  size_t size_;
  size_t at_ = 0;
  int bit_ = 0;
};

// A canonical Huffman code from its code lengths, decoded one bit at a time: codes of one length
// are consecutive integers, in symbol order.
class Huffman {
 public:
  bool Build(const uint8_t* lengths, int symbols) {
    count_.assign(16, 0);
    symbol_.clear();
    for (int s = 0; s < symbols; ++s) ++count_[lengths[s]];
    count_[0] = 0;
    for (int len = 1; len < 16; ++len) {
      for (int s = 0; s < symbols; ++s) {
        if (lengths[s] == len) symbol_.push_back(s);
      }
    }
    return true;
  }
  // The next symbol, or -1.
  int Decode(BitReader& in) const {
    int code = 0, first = 0, index = 0;
    for (int len = 1; len < 16; ++len) {
      uint32_t bit = 0;
      if (!in.Bits(1, &bit)) return -1;
      code |= static_cast<int>(bit);
      const int count = count_[len];
      if (code - first < count) return symbol_[index + code - first];
      index += count;
      first = (first + count) << 1;
      code <<= 1;
    }
    return -1;
  }

 private:
  std::vector<int> count_;
  std::vector<int> symbol_;
};

// Decodes a zlib stream into `out`. Returns "" or what went wrong.
inline std::string Zlib(const std::vector<uint8_t>& in, std::vector<uint8_t>* out) {
  static const int kLengthBase[29] = {3, 4, 5, 6, 7, 8, 9, 10, 11, 13, 15, 17, 19, 23, 27, 31,
                                      35, 43, 51, 59, 67, 83, 99, 115, 131, 163, 195, 227, 258};
  static const int kLengthExtra[29] = {0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2, 2,
                                       3, 3, 3, 3, 4, 4, 4, 4, 5, 5, 5, 5, 0};
  static const int kDistBase[30] = {1, 2, 3, 4, 5, 7, 9, 13, 17, 25, 33, 49, 65, 97, 129,
                                    193, 257, 385, 513, 769, 1025, 1537, 2049, 3073, 4097,
                                    6145, 8193, 12289, 16385, 24577};
  static const int kDistExtra[30] = {0, 0, 0, 0, 1, 1, 2, 2, 3, 3, 4, 4, 5, 5, 6,
                                     6, 7, 7, 8, 8, 9, 9, 10, 10, 11, 11, 12, 12, 13, 13};
  static const int kCodeLengthOrder[19] = {16, 17, 18, 0, 8, 7, 9, 6, 10, 5, 11, 4, 12, 3, 13, 2, 14, 1, 15};
  if (in.size() < 2 || (in[0] & 0x0f) != 8 || ((in[0] << 8) | in[1]) % 31 != 0) return "not a zlib stream";
  BitReader bits(in.data() + 2, in.size() - 2);
  uint32_t last = 0, type = 0;
  do {
    if (!bits.Bits(1, &last) || !bits.Bits(2, &type)) return "truncated block header";
    if (type == 0) {
      bits.AlignToByte();
      const size_t at = 2 + bits.byte_position();
      if (at + 4 > in.size()) return "truncated stored block";
      const size_t len = in[at] | (in[at + 1] << 8);
      if (at + 4 + len > in.size()) return "truncated stored block";
      out->insert(out->end(), in.begin() + at + 4, in.begin() + at + 4 + len);
      bits = BitReader(in.data() + at + 4 + len, in.size() - at - 4 - len);
      continue;
    }
    if (type == 3) return "bad block type";
    uint8_t lengths[320] = {};
    int literal_count = 288, distance_count = 30;
    if (type == 1) {
      for (int s = 0; s < 288; ++s) lengths[s] = s < 144 ? 8 : s < 256 ? 9 : s < 280 ? 7 : 8;
      for (int s = 0; s < 30; ++s) lengths[288 + s] = 5;
    } else {
      uint32_t hlit = 0, hdist = 0, hclen = 0;
      if (!bits.Bits(5, &hlit) || !bits.Bits(5, &hdist) || !bits.Bits(4, &hclen)) return "truncated header";
      literal_count = static_cast<int>(hlit) + 257;
      distance_count = static_cast<int>(hdist) + 1;
      uint8_t code_lengths[19] = {};
      for (uint32_t i = 0; i < hclen + 4; ++i) {
        uint32_t v = 0;
        if (!bits.Bits(3, &v)) return "truncated code lengths";
        code_lengths[kCodeLengthOrder[i]] = static_cast<uint8_t>(v);
      }
      Huffman code_length_code;
      code_length_code.Build(code_lengths, 19);
      uint8_t all[320] = {};
      int n = 0;
      while (n < literal_count + distance_count) {
        const int sym = code_length_code.Decode(bits);
        if (sym < 0) return "bad code length code";
        uint32_t repeat = 0;
        if (sym < 16) {
          all[n++] = static_cast<uint8_t>(sym);
          continue;
        }
        uint8_t value = 0;
        if (sym == 16) {
          if (n == 0 || !bits.Bits(2, &repeat)) return "bad repeat";
          value = all[n - 1];
          repeat += 3;
        } else if (sym == 17) {
          if (!bits.Bits(3, &repeat)) return "bad repeat";
          repeat += 3;
        } else {
          if (!bits.Bits(7, &repeat)) return "bad repeat";
          repeat += 11;
        }
        if (n + static_cast<int>(repeat) > literal_count + distance_count) return "repeat overflows";
        for (uint32_t r = 0; r < repeat; ++r) all[n++] = value;
      }
      for (int s = 0; s < literal_count; ++s) lengths[s] = all[s];
      for (int s = 0; s < distance_count; ++s) lengths[288 + s] = all[literal_count + s];
    }
    Huffman literals, distances;
    literals.Build(lengths, literal_count);
    distances.Build(lengths + 288, distance_count);
    for (;;) {
      const int sym = literals.Decode(bits);
      if (sym < 0) return "bad literal/length code";
      if (sym < 256) {
        out->push_back(static_cast<uint8_t>(sym));
        continue;
      }
      if (sym == 256) break;
      if (sym > 285) return "bad length symbol";
      uint32_t extra = 0;
      if (!bits.Bits(kLengthExtra[sym - 257], &extra)) return "truncated length";
      const size_t length = static_cast<size_t>(kLengthBase[sym - 257]) + extra;
      const int dsym = distances.Decode(bits);
      if (dsym < 0 || dsym > 29) return "bad distance code";
      if (!bits.Bits(kDistExtra[dsym], &extra)) return "truncated distance";
      const size_t distance = static_cast<size_t>(kDistBase[dsym]) + extra;
      if (distance > out->size()) return "distance before the start";
      const size_t from = out->size() - distance;
      for (size_t k = 0; k < length; ++k) out->push_back((*out)[from + k]);
    }
  } while (last == 0);
  return "";
}

}  // namespace glidepath::host::inflate
