// PNG (ISO/IEC 15948) with zlib/deflate (RFC 1950/1951) streams of dynamic-Huffman blocks
// holding literals only. Written from the specifications; zlib supplies adler32 and crc32.
#include "sim/writer/png_encoder.h"

#include <zlib.h>
#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#endif

#include <algorithm>
#include <array>
#include <cstring>
#include <memory>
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

// LSB-first bit packing (deflate's order) into a buffer with room reserved by the caller
// (Reserve). Whole bytes leave the 64-bit accumulator after each Flush, so that up to 56 bits can
// be added between flushes: three or four literal codes at a time.
class BitWriter {
 public:
  explicit BitWriter(std::vector<uint8_t>* out) : out_(out), pos_(out->size()) {}
  // Room for `bytes` more output (plus the 8-byte stores' slack), without zero-filling twice.
  void Reserve(size_t bytes) {
    if (out_->size() < pos_ + bytes + 16) out_->resize(pos_ + bytes + 16);
  }
  // Adds count bits (at most 56 since the last Flush); Flush before more.
  void Add(uint64_t bits, int count) {
    acc_ |= bits << filled_;
    filled_ += count;
  }
  void Flush() {
    Raw raw = Take();
    raw.Flush();
    Give(raw);
  }
  // The state as plain values for a hot loop (stores through the output pointer could alias
  // the members, which the compiler would then reload every step): Take, Add/Flush on it, Give.
  struct Raw {
    uint8_t* p;
    uint64_t acc;
    int filled;
    void Add(uint64_t bits, int count) {
      acc |= bits << filled;
      filled += count;
    }
    void Flush() {
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
      std::memcpy(p, &acc, 8);
#else
      for (int b = 0; b < 8; ++b) p[b] = uint8_t(acc >> (8 * b));
#endif
      const int bytes = filled >> 3;  // at most 7: filled <= 7 + 56
      p += bytes;
      acc >>= 8 * bytes;
      filled &= 7;
    }
  };
  Raw Take() const { return {out_->data() + pos_, acc_, filled_}; }
  void Give(const Raw& raw) {
    pos_ = static_cast<size_t>(raw.p - out_->data());
    acc_ = raw.acc;
    filled_ = raw.filled;
  }
  void Put(uint32_t bits, int count) {  // count <= 32
    Add(bits, count);
    Flush();
  }
  // Pads to a byte boundary; the output ends at the last byte written.
  void Finish() {
    Flush();
    if (filled_ > 0) (*out_)[pos_++] = uint8_t(acc_);
    acc_ = 0;
    filled_ = 0;
    out_->resize(pos_);
  }

 private:
  std::vector<uint8_t>* out_;
  size_t pos_ = 0;
  uint64_t acc_ = 0;
  int filled_ = 0;  // < 8 after Flush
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
  int longest = 0;
  for (int s = 0; s < 256; ++s) {
    data_bits += uint64_t(freq[s]) * lengths[s];
    if (freq[s] > 0) longest = std::max<int>(longest, lengths[s]);
  }
  bits.Reserve(static_cast<size_t>(data_bits / 8) + 400);

  bits.Put(final ? 1 : 0, 1);
  bits.Put(2, 2);  // BTYPE 10: dynamic Huffman codes
  bits.Put(kNumLit - 257, 5);
  bits.Put(kNumDist - 1, 5);
  bits.Put(static_cast<uint32_t>(hclen - 4), 4);
  for (int i = 0; i < hclen; ++i) bits.Put(cl_lengths[kClOrder[i]], 3);
  for (int s = 0; s < kNumLit + kNumDist; ++s)
    bits.Put(cl_codes[lengths[s]], cl_lengths[lengths[s]]);
  // Code and length in one table entry; four codes per flush when none is longer than 14 bits
  // (4 x 14 + 7 pending <= 64), else three (3 x 15). Codes are joined in pairs first, which
  // shortens the dependency chain through the accumulator.
  uint32_t entry[256];
  for (int s = 0; s < 256; ++s) entry[s] = uint32_t(codes[s]) | (uint32_t(lengths[s]) << 16);
  const auto join = [&entry](uint8_t s0, uint8_t s1, int* len) {
    const uint32_t e0 = entry[s0], e1 = entry[s1];
    *len = int(e0 >> 16) + int(e1 >> 16);
    return (e0 & 0xFFFF) | ((e1 & 0xFFFF) << (e0 >> 16));
  };
  size_t i = 0;
  BitWriter::Raw raw = bits.Take();
  if (longest <= 14) {
    for (; i + 4 <= size; i += 4) {
      int len01 = 0, len23 = 0;
      const uint64_t c01 = join(data[i], data[i + 1], &len01);
      const uint64_t c23 = join(data[i + 2], data[i + 3], &len23);
      raw.Add(c01 | (c23 << len01), len01 + len23);
      raw.Flush();
    }
  } else {
    for (; i + 3 <= size; i += 3) {
      int len01 = 0;
      const uint64_t c01 = join(data[i], data[i + 1], &len01);
      const uint32_t e2 = entry[data[i + 2]];
      raw.Add(c01 | (uint64_t(e2 & 0xFFFF) << len01), len01 + int(e2 >> 16));
      raw.Flush();
    }
  }
  bits.Give(raw);
  for (; i < size; ++i) bits.Put(codes[data[i]], lengths[data[i]]);
  bits.Put(codes[kEob], lengths[kEob]);
}

#if defined(__x86_64__) && defined(__GNUC__)
#define ABSLAM_PNG_AVX2 1
bool HasAvx2() {
  static const bool has = __builtin_cpu_supports("avx2");
  return has;
}

// Paeth residuals of bytes [from, n) of a row (from >= bpp), 16 at a time, in 16-bit lanes;
// returns where it stopped. The same predictor as the scalar loop, so the same bytes.
__attribute__((target("avx2"))) size_t PaethAvx2(const uint8_t* row, const uint8_t* prev,
                                                 size_t from, size_t n, int bpp, uint8_t* out) {
  size_t i = from;
  for (; i + 16 <= n; i += 16) {
#define ABSLAM_LOAD16(p) _mm256_cvtepu8_epi16(_mm_loadu_si128(reinterpret_cast<const __m128i*>(p)))
    const __m256i a = ABSLAM_LOAD16(row + i - bpp), b = ABSLAM_LOAD16(prev + i);
    const __m256i c = ABSLAM_LOAD16(prev + i - bpp);
#undef ABSLAM_LOAD16
    const __m256i pa = _mm256_abs_epi16(_mm256_sub_epi16(b, c));
    const __m256i pb = _mm256_abs_epi16(_mm256_sub_epi16(a, c));
    const __m256i pc =
        _mm256_abs_epi16(_mm256_sub_epi16(_mm256_add_epi16(a, b), _mm256_add_epi16(c, c)));
    const __m256i ab = _mm256_blendv_epi8(a, b, _mm256_cmpgt_epi16(pa, pb));  // pb < pa ? b : a
    const __m256i pab = _mm256_min_epi16(pa, pb);
    const __m256i pred = _mm256_blendv_epi8(ab, c, _mm256_cmpgt_epi16(pab, pc));
    const __m128i pred8 =
        _mm_packus_epi16(_mm256_castsi256_si128(pred), _mm256_extracti128_si256(pred, 1));
    const __m128i x = _mm_loadu_si128(reinterpret_cast<const __m128i*>(row + i));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(out + i), _mm_sub_epi8(x, pred8));
  }
  return i;
}

// Adler-32 (RFC 1950) of n bytes, 32 at a time: per block the byte sum (SAD) and the sum
// weighted 32..1 (maddubs), the running sum of earlier blocks' sums for the 32 * a term;
// reduced modulo 65521 every 128 blocks (lanes stay far below 2^32).
__attribute__((target("avx2"))) uint32_t Adler32Avx2(const uint8_t* p, size_t n) {
  constexpr uint32_t kMod = 65521;
  uint64_t a = 1, b = 0;
  const __m256i weights =
      _mm256_setr_epi8(32, 31, 30, 29, 28, 27, 26, 25, 24, 23, 22, 21, 20, 19, 18, 17, 16, 15, 14,
                       13, 12, 11, 10, 9, 8, 7, 6, 5, 4, 3, 2, 1);
  const __m256i ones = _mm256_set1_epi16(1), zero = _mm256_setzero_si256();
  while (n >= 32) {
    const size_t blocks = std::min<size_t>(n / 32, 128);
    __m256i sums = zero, prefix = zero, weighted = zero;
    for (size_t k = 0; k < blocks; ++k, p += 32) {
      const __m256i x = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(p));
      prefix = _mm256_add_epi32(prefix, sums);
      sums = _mm256_add_epi32(sums, _mm256_sad_epu8(x, zero));
      weighted =
          _mm256_add_epi32(weighted, _mm256_madd_epi16(_mm256_maddubs_epi16(x, weights), ones));
    }
    alignas(32) uint32_t v[3][8];
    _mm256_store_si256(reinterpret_cast<__m256i*>(v[0]), sums);
    _mm256_store_si256(reinterpret_cast<__m256i*>(v[1]), prefix);
    _mm256_store_si256(reinterpret_cast<__m256i*>(v[2]), weighted);
    uint64_t s = 0, pre = 0, wsum = 0;
    for (int l = 0; l < 8; ++l) {
      s += v[0][l];
      pre += v[1][l];
      wsum += v[2][l];
    }
    b = (b + 32 * blocks * a + 32 * pre + wsum) % kMod;
    a = (a + s) % kMod;
    n -= 32 * blocks;
  }
  for (; n > 0; --n, ++p) {
    a += *p;
    b += a;
  }
  return static_cast<uint32_t>(((b % kMod) << 16) | (a % kMod));
}
#endif

uint32_t Adler32(const uint8_t* p, size_t n) {
#ifdef ABSLAM_PNG_AVX2
  if (HasAvx2()) return Adler32Avx2(p, n);
#endif
  uLong adler = adler32(0L, Z_NULL, 0);
  for (size_t at = 0; at < n;) {  // uInt lengths
    const size_t step = std::min<size_t>(n - at, 1u << 30);
    adler = adler32(adler, p + at, static_cast<uInt>(step));
    at += step;
  }
  return static_cast<uint32_t>(adler);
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
      size_t i = head;
#ifdef ABSLAM_PNG_AVX2
      if (HasAvx2()) i = PaethAvx2(row, prev, head, n, bpp, out);
#endif
      for (; i < n; ++i) {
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

  // Filtered scanlines (filter byte + row), the uncompressed zlib payload (not zero-filled:
  // every byte is written below).
  const size_t filtered_size = static_cast<size_t>(h) * (row_bytes + 1);
  std::unique_ptr<uint8_t[]> filtered(new uint8_t[filtered_size]);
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
    uint8_t* out = filtered.get() + static_cast<size_t>(y) * (row_bytes + 1);
    out[0] = static_cast<uint8_t>(options.filter);
    FilterRow(options.filter, row, prev, row_bytes, bpp, out + 1);
  }

  std::vector<uint8_t> png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  png.reserve(filtered_size + filtered_size / 8 + 1024);
  uint8_t ihdr[13];
  const uint32_t dims[2] = {static_cast<uint32_t>(w), static_cast<uint32_t>(h)};
  for (int k = 0; k < 2; ++k) {
    for (int b = 0; b < 4; ++b) ihdr[4 * k + b] = uint8_t(dims[k] >> (24 - 8 * b));
  }
  ihdr[8] = type == CV_16UC1 ? 16 : 8;  // bit depth
  ihdr[9] = type == CV_8UC3 ? 2 : 0;    // colour type: truecolour or greyscale
  ihdr[10] = ihdr[11] = ihdr[12] = 0;   // deflate, adaptive filtering, no interlace
  PutChunk(png, "IHDR", ihdr, sizeof(ihdr));
  // IDAT, deflated in place: length (filled in after), type, zlib stream, CRC.
  const size_t idat = png.size();
  PutU32(png, 0);
  png.insert(png.end(), {'I', 'D', 'A', 'T'});
  png.push_back(0x78);  // deflate, 32 KiB window
  png.push_back(0x01);  // no dictionary, fastest; (0x78 * 256 + 0x01) % 31 == 0
  {
    BitWriter bits(&png);
    const size_t block = static_cast<size_t>(options.rows_per_block) * (row_bytes + 1);
    for (size_t at = 0; at < filtered_size; at += block) {
      const size_t n = std::min(block, filtered_size - at);
      WriteBlock(filtered.get() + at, n, at + n >= filtered_size, bits);
    }
    bits.Finish();
  }
  PutU32(png, Adler32(filtered.get(), filtered_size));
  const uint32_t idat_size = static_cast<uint32_t>(png.size() - idat - 8);
  for (int b = 0; b < 4; ++b) png[idat + b] = uint8_t(idat_size >> (24 - 8 * b));
  uLong crc = crc32(0L, Z_NULL, 0);
  crc = crc32(crc, png.data() + idat + 4, static_cast<uInt>(idat_size + 4));
  PutU32(png, static_cast<uint32_t>(crc));
  PutChunk(png, "IEND", nullptr, 0);
  return png;
}

}  // namespace abslam::sim
