// SHA-256 (FIPS 180-4) of byte strings and files, as lowercase hex, for manifest.json.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>

namespace abslam::sim {

class Sha256 {
 public:
  Sha256();
  void Update(const void* data, size_t size);
  std::string HexDigest();  // finalises; the object is then spent

 private:
  void Block(const uint8_t* p);
  uint32_t h_[8];
  uint8_t buffer_[64];
  size_t buffered_ = 0;
  uint64_t total_ = 0;
};

std::string Sha256Hex(const std::string& bytes);
std::string Sha256Hex(const void* data, size_t size);

}  // namespace abslam::sim
