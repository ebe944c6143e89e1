// DecodePng: the least PNG decoder a screenshot check needs (8-bit RGB or RGBA, no interlace).
#pragma once

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "inflate.h"

namespace glidepath::host::png {

struct Image {
  uint32_t width = 0;
  uint32_t height = 0;
  std::vector<uint8_t> rgb;  // width * height * 3
};

inline uint32_t BigEndian32(const uint8_t* p) {
  return (uint32_t{p[0]} << 24) | (uint32_t{p[1]} << 16) | (uint32_t{p[2]} << 8) | p[3];
}

inline int Paeth(int a, int b, int c) {
  const int p = a + b - c;
  const int pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
  if (pa <= pb && pa <= pc) return a;
  return pb <= pc ? b : c;
}

// Returns "" and fills `out`, or says what it could not read.
inline std::string Decode(const std::vector<uint8_t>& file, Image* out) {
  static const uint8_t kSignature[8] = {137, 80, 78, 71, 13, 10, 26, 10};
  if (file.size() < 8 || !std::equal(kSignature, kSignature + 8, file.begin())) return "not a PNG";
  size_t at = 8;
  int channels = 0;
  std::vector<uint8_t> compressed;
  while (at + 12 <= file.size()) {
    const uint32_t length = BigEndian32(&file[at]);
    const std::string type(reinterpret_cast<const char*>(&file[at + 4]), 4);
    if (at + 12 + length > file.size()) return "truncated chunk " + type;
    const uint8_t* data = &file[at + 8];
    if (type == "IHDR") {
      out->width = BigEndian32(data);
      out->height = BigEndian32(data + 4);
      const int depth = data[8], color = data[9], interlace = data[12];
      if (depth != 8 || (color != 2 && color != 6) || interlace != 0) {
        return "unsupported PNG format (depth " + std::to_string(depth) + ", colour type " +
               std::to_string(color) + ", interlace " + std::to_string(interlace) + ")";
      }
      channels = color == 2 ? 3 : 4;
    } else if (type == "IDAT") {
      compressed.insert(compressed.end(), data, data + length);
    } else if (type == "IEND") {
      break;
    }
    at += 12 + length;
  }
  if (channels == 0) return "no IHDR";
  const size_t stride = static_cast<size_t>(out->width) * channels;
  std::vector<uint8_t> raw;
  raw.reserve((stride + 1) * out->height);
  const std::string inflated = inflate::Zlib(compressed, &raw);
  if (!inflated.empty()) return "cannot inflate the image data: " + inflated;
  if (raw.size() != (stride + 1) * out->height) return "image data of the wrong size";
  std::vector<uint8_t> pixels(stride * out->height);
  for (uint32_t y = 0; y < out->height; ++y) {
    const uint8_t filter = raw[y * (stride + 1)];
    const uint8_t* line = &raw[y * (stride + 1) + 1];
    uint8_t* row = &pixels[y * stride];
    const uint8_t* up = y > 0 ? &pixels[(y - 1) * stride] : nullptr;
    for (size_t x = 0; x < stride; ++x) {
      const int a = x >= static_cast<size_t>(channels) ? row[x - channels] : 0;
      const int b = up ? up[x] : 0;
      const int c = up && x >= static_cast<size_t>(channels) ? up[x - channels] : 0;
      int v = line[x];
      switch (filter) {
        case 0: break;
        case 1: v += a; break;
        case 2: v += b; break;
        case 3: v += (a + b) / 2; break;
        case 4: v += Paeth(a, b, c); break;
        default: return "bad filter type " + std::to_string(filter);
      }
      row[x] = static_cast<uint8_t>(v);
    }
  }
  out->rgb.resize(static_cast<size_t>(out->width) * out->height * 3);
  for (size_t p = 0; p < static_cast<size_t>(out->width) * out->height; ++p) {
    for (int k = 0; k < 3; ++k) out->rgb[p * 3 + k] = pixels[p * channels + k];
  }
  return "";
}

}  // namespace glidepath::host::png
