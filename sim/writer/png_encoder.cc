// PNG (ISO/IEC 15948) with zlib/deflate (RFC 1950/1951) streams of dynamic-Huffman blocks
// holding literals only. Written from the specifications; zlib supplies adler32 and crc32.
#include "sim/writer/png_encoder.h"

#include <zlib.h>

#include <algorithm>
#include <array>
#include <cstring>
#include <stdexcept>
#include <string>

namespace abslam::sim {
namespace {

constexpr int kNumLit = 257;   // literals 0..255 and end-of-block; no length codes
constexpr int kNumDist = 2;    // two unused distance codes of length 1 (a complete code)
constexpr int kMaxBits = 15;   // deflate's limit for literal/length codes
constexpr int kMaxClBits = 7;  // and for the code-length code
constexpr int kEob = 256;
constexpr uint8_t kClOrder[19] = {16, 17, 18, 0, 8, 7, 9, 6, 10, 5, 11, 4, 12, 3, 13, 2, 14, 1, 15};

// Huffman code lengths for freq (0 = unused), none longer than max_bits. Ties are broken by
// symbol so that the result depends on the frequencies only. Frequencies are halved (keeping
// used symbols used) until the limit holds.
void CodeLengths(std::vector<uint32_t> freq, int max_bits, uint8_t* lengths) {
  const int n = static_cast<int>(freq.size());
  for (;;) {
    std::vector<int> leaves;
    for (int s = 0; s < n; ++s) {
      lengths[s] = 0;
      if (freq[s] > 0) leaves.push_back(s);
    }
    if (leaves.empty()) return;
    if (leaves.size() == 1) {
      lengths[leaves[0]] = 1;
      return;
    }
    std::stable_sort(leaves.begin(), leaves.end(), [&](int a, int b) { return freq[a] < freq[b]; });
    // Two-queue construction: leaves in order, internal nodes appended in creation order.
    const int num_leaves = static_cast<int>(leaves.size());
    std::vector<uint64_t> weight(2 * num_leaves);
    std::vector<int> parent(2 * num_leaves, -1);
    for (int i = 0; i < num_leaves; ++i) weight[i] = freq[leaves[i]];
    int next_leaf = 0, next_node = num_leaves, end_node = num_leaves;
    auto take = [&]() {
      if (next_leaf < num_leaves &&
          (next_node >= end_node || weight[next_leaf] <= weight[next_node]))
        return next_leaf++;
      return next_node++;
    };
    while (end_node < 2 * num_leaves - 1) {
      const int a = take(), b = take();
      weight[end_node] = weight[a] + weight[b];
      parent[a] = parent[b] = end_node;
      ++end_node;
    }
    std::vector<int> depth(end_node, 0);
    int longest = 0;
    for (int i = end_node - 2; i >= 0; --i) {
      depth[i] = depth[parent[i]] + 1;
      if (i < num_leaves) longest = std::max(longest, depth[i]);
    }
    if (longest <= max_bits) {
      for (int i = 0; i < num_leaves; ++i) lengths[leaves[i]] = static_cast<uint8_t>(depth[i]);
      return;
    }
    for (uint32_t& f : freq) f = f > 0 ? (f + 1) / 2 : 0;
  }
}

// Canonical codes (RFC 1951 3.2.2), bit-reversed for LSB-first output.
void CanonicalCodes(const uint8_t* lengths, int n, uint16_t* codes) {
  std::array<int, kMaxBits + 2> count{}, next{};
  for (int s = 0; s < n; ++s) ++count[lengths[s]];
  count[0] = 0;
  int code = 0;
  for (int bits = 1; bits <= kMaxBits; ++bits) {
    code = (code + count[bits - 1]) << 1;
    next[bits] = code;
  }
  for (int s = 0; s < n; ++s) {
    const int len = lengths[s];
    codes[s] = 0;
    if (len == 0) continue;
    const int c = next[len]++;
    int rev = 0;
    for (int b = 0; b < len; ++b) rev |= ((c >> b) & 1) << (len - 1 - b);
    codes[s] = static_cast<uint16_t>(rev);
  }
}

class BitWriter {
 public:
  explicit BitWriter(std::vector<uint8_t>* out) : out_(out) {}
  // Callers reserve room first (Reserve); Put then writes without checks.
  void Reserve(size_t bytes) {
    if (out_->size() < pos_ + bytes + 16) out_->resize(pos_ + bytes + 16);
  }
  void Put(uint32_t bits, int count) {
    acc_ |= static_cast<uint64_t>(bits) << filled_;
    filled_ += count;
    if (filled_ >= 32) {
      // Little-endian store of the low 32 bits (deflate packs bits LSB first).
      const uint32_t word = static_cast<uint32_t>(acc_);
      uint8_t bytes[4] = {uint8_t(word), uint8_t(word >> 8), uint8_t(word >> 16),
                          uint8_t(word >> 24)};
      std::memcpy(out_->data() + pos_, bytes, 4);
      pos_ += 4;
      acc_ >>= 32;
      filled_ -= 32;
    }
  }
  // Pads to a byte boundary and returns the number of bytes written.
  size_t Finish() {
    while (filled_ > 0) {
      (*out_)[pos_++] = uint8_t(acc_);
      acc_ >>= 8;
      filled_ = std::max(0, filled_ - 8);
    }
    out_->resize(pos_);
    return pos_;
  }
  size_t pos() const { return pos_; }

 private:
  std::vector<uint8_t>* out_;
  size_t pos_ = 0;
  uint64_t acc_ = 0;
  int filled_ = 0;
};

// One dynamic-Huffman block of literals.
void WriteBlock(const uint8_t* data, size_t size, bool final, BitWriter& bits) {
  std::vector<uint32_t> freq(kNumLit, 0);
  {
    // Four tables break the store-to-load dependency of repeated bytes.
    std::array<std::array<uint32_t, 256>, 4> h{};
    size_t i = 0;
    for (; i + 4 <= size; i += 4) {
      ++h[0][data[i]];
      ++h[1][data[i + 1]];
      ++h[2][data[i + 2]];
      ++h[3][data[i + 3]];
    }
    for (; i < size; ++i) ++h[0][data[i]];
    for (int s = 0; s < 256; ++s) freq[s] = h[0][s] + h[1][s] + h[2][s] + h[3][s];
  }
  freq[kEob] = 1;
  uint8_t lengths[kNumLit + kNumDist];
  CodeLengths(freq, kMaxBits, lengths);
  lengths[kNumLit] = lengths[kNumLit + 1] = 1;
  uint16_t codes[kNumLit];
  CanonicalCodes(lengths, kNumLit, codes);

  // The code-length code, over the 259 lengths sent as plain symbols 0..15 (no run codes).
  std::vector<uint32_t> cl_freq(19, 0);
  for (int s = 0; s < kNumLit + kNumDist; ++s) ++cl_freq[lengths[s]];
  uint8_t cl_lengths[19];
  CodeLengths(cl_freq, kMaxClBits, cl_lengths);
  uint16_t cl_codes[19];
  CanonicalCodes(cl_lengths, 19, cl_codes);
  int hclen = 19;
  while (hclen > 4 && cl_lengths[kClOrder[hclen - 1]] == 0) --hclen;

  uint64_t data_bits = lengths[kEob];
  for (int s = 0; s < 256; ++s) data_bits += uint64_t(freq[s]) * lengths[s];
  bits.Reserve(static_cast<size_t>(data_bits / 8) + 400);

  bits.Put(final ? 1 : 0, 1);
  bits.Put(2, 2);  // BTYPE 10: dynamic Huffman codes
  bits.Put(kNumLit - 257, 5);
  bits.Put(kNumDist - 1, 5);
  bits.Put(static_cast<uint32_t>(hclen - 4), 4);
  for (int i = 0; i < hclen; ++i) bits.Put(cl_lengths[kClOrder[i]], 3);
  for (int s = 0; s < kNumLit + kNumDist; ++s)
    bits.Put(cl_codes[lengths[s]], cl_lengths[lengths[s]]);
  // Two literals per Put (codes are at most 15 bits each); code and length in one table entry.
  uint32_t entry[256];
  for (int s = 0; s < 256; ++s) entry[s] = uint32_t(codes[s]) | (uint32_t(lengths[s]) << 16);
  size_t i = 0;
  for (; i + 2 <= size; i += 2) {
    const uint32_t a = entry[data[i]], b = entry[data[i + 1]];
    const int len_a = int(a >> 16);
    bits.Put((a & 0xFFFF) | ((b & 0xFFFF) << len_a), len_a + int(b >> 16));
  }
  for (; i < size; ++i) bits.Put(codes[data[i]], lengths[data[i]]);
  bits.Put(codes[kEob], lengths[kEob]);
}

void FilterRow(PngFilter filter, const uint8_t* row, const uint8_t* prev, size_t n, int bpp,
               uint8_t* out) {
  switch (filter) {
    case PngFilter::kNone:
      std::memcpy(out, row, n);
      return;
    case PngFilter::kSub:
      for (size_t i = 0; i < n; ++i)
        out[i] = uint8_t(row[i] - (i >= size_t(bpp) ? row[i - bpp] : 0));
      return;
    case PngFilter::kUp:
      for (size_t i = 0; i < n; ++i) out[i] = uint8_t(row[i] - (prev ? prev[i] : 0));
      return;
    case PngFilter::kAverage:
      for (size_t i = 0; i < n; ++i) {
        const int a = i >= size_t(bpp) ? row[i - bpp] : 0, b = prev ? prev[i] : 0;
        out[i] = uint8_t(row[i] - ((a + b) >> 1));
      }
      return;
    case PngFilter::kPaeth: {
      // Branch-free predictor on the raw bytes (vectorises); the first pixel has a = c = 0.
      const size_t head = std::min(n, size_t(bpp));
      for (size_t i = 0; i < head; ++i) out[i] = uint8_t(row[i] - (prev ? prev[i] : 0));
      if (!prev) {
        for (size_t i = head; i < n; ++i) out[i] = uint8_t(row[i] - row[i - bpp]);
        return;
      }
      for (size_t i = head; i < n; ++i) {
        const int a = row[i - bpp], b = prev[i], c = prev[i - bpp];
        const int pa = std::abs(b - c), pb = std::abs(a - c), pc = std::abs(a + b - 2 * c);
        const int ab = pb < pa ? b : a;
        const int pab = pb < pa ? pb : pa;
        out[i] = uint8_t(row[i] - (pc < pab ? c : ab));
      }
      return;
    }
  }
}

void PutU32(std::vector<uint8_t>& out, uint32_t v) {
  out.insert(out.end(), {uint8_t(v >> 24), uint8_t(v >> 16), uint8_t(v >> 8), uint8_t(v)});
}

void PutChunk(std::vector<uint8_t>& out, const char* type, const uint8_t* data, size_t size) {
  PutU32(out, static_cast<uint32_t>(size));
  const size_t start = out.size();
  out.insert(out.end(), type, type + 4);
  if (size > 0) out.insert(out.end(), data, data + size);
  uLong crc = crc32(0L, Z_NULL, 0);
  crc = crc32(crc, out.data() + start, static_cast<uInt>(out.size() - start));
  PutU32(out, static_cast<uint32_t>(crc));
}

}  // namespace

void PngOptions::Check() const {
  if (rows_per_block < 1) throw std::invalid_argument("PngOptions: rows_per_block must be >= 1");
  if (static_cast<int>(filter) > 4) throw std::invalid_argument("PngOptions: unknown filter");
}

std::vector<uint8_t> EncodePng(const cv::Mat& image, const PngOptions& options) {
  options.Check();
  const int type = image.type();
  if (type != CV_8UC1 && type != CV_8UC3 && type != CV_16UC1) {
    throw std::invalid_argument("EncodePng: expected CV_8UC1, CV_8UC3 or CV_16UC1");
  }
  if (image.empty()) throw std::invalid_argument("EncodePng: empty image");
  const int w = image.cols, h = image.rows;
  const int bpp = type == CV_8UC1 ? 1 : (type == CV_16UC1 ? 2 : 3);
  const size_t row_bytes = static_cast<size_t>(w) * bpp;

  // Filtered scanlines (filter byte + row), the uncompressed zlib payload.
  std::vector<uint8_t> filtered(static_cast<size_t>(h) * (row_bytes + 1));
  std::vector<uint8_t> raw[2] = {std::vector<uint8_t>(row_bytes), std::vector<uint8_t>(row_bytes)};
  for (int y = 0; y < h; ++y) {
    const uint8_t* src = image.ptr<uint8_t>(y);
    const uint8_t* row = src;
    if (type == CV_8UC3) {  // BGR -> RGB
      uint8_t* r = raw[y & 1].data();
      for (int x = 0; x < w; ++x) {
        r[3 * x] = src[3 * x + 2];
        r[3 * x + 1] = src[3 * x + 1];
        r[3 * x + 2] = src[3 * x];
      }
      row = r;
    } else if (type == CV_16UC1) {  // big-endian samples
      uint8_t* r = raw[y & 1].data();
      const uint16_t* s16 = image.ptr<uint16_t>(y);
      for (int x = 0; x < w; ++x) {
        r[2 * x] = uint8_t(s16[x] >> 8);
        r[2 * x + 1] = uint8_t(s16[x]);
      }
      row = r;
    }
    const uint8_t* prev = nullptr;
    if (y > 0) prev = type == CV_8UC1 ? image.ptr<uint8_t>(y - 1) : raw[(y - 1) & 1].data();
    uint8_t* out = filtered.data() + static_cast<size_t>(y) * (row_bytes + 1);
    out[0] = static_cast<uint8_t>(options.filter);
    FilterRow(options.filter, row, prev, row_bytes, bpp, out + 1);
  }

  std::vector<uint8_t> zdata;
  zdata.reserve(filtered.size() + filtered.size() / 8 + 1024);
  zdata.push_back(0x78);  // deflate, 32 KiB window
  zdata.push_back(0x01);  // no dictionary, fastest; (0x78 * 256 + 0x01) % 31 == 0
  {
    std::vector<uint8_t> body;
    body.reserve(filtered.size() + filtered.size() / 8 + 1024);
    BitWriter bits(&body);
    const size_t block = static_cast<size_t>(options.rows_per_block) * (row_bytes + 1);
    for (size_t at = 0; at < filtered.size(); at += block) {
      const size_t n = std::min(block, filtered.size() - at);
      WriteBlock(filtered.data() + at, n, at + n >= filtered.size(), bits);
    }
    bits.Finish();
    zdata.insert(zdata.end(), body.begin(), body.end());
  }
  uLong adler = adler32(0L, Z_NULL, 0);
  adler = adler32(adler, filtered.data(), static_cast<uInt>(filtered.size()));
  PutU32(zdata, static_cast<uint32_t>(adler));

  std::vector<uint8_t> png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  png.reserve(zdata.size() + 64);
  uint8_t ihdr[13];
  const uint32_t dims[2] = {static_cast<uint32_t>(w), static_cast<uint32_t>(h)};
  for (int k = 0; k < 2; ++k) {
    for (int b = 0; b < 4; ++b) ihdr[4 * k + b] = uint8_t(dims[k] >> (24 - 8 * b));
  }
  ihdr[8] = type == CV_16UC1 ? 16 : 8;  // bit depth
  ihdr[9] = type == CV_8UC3 ? 2 : 0;    // colour type: truecolour or greyscale
  ihdr[10] = ihdr[11] = ihdr[12] = 0;   // deflate, adaptive filtering, no interlace
  PutChunk(png, "IHDR", ihdr, sizeof(ihdr));
  PutChunk(png, "IDAT", zdata.data(), zdata.size());
  PutChunk(png, "IEND", nullptr, 0);
  return png;
}

}  // namespace abslam::sim
