// Multi-table bit-sampling LSH over ORB descriptors with keyframe voting (place_index.h).
#include "slam/place/place_index.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>

#include "slam/util/error.h"
#include "slam/util/popcount.h"

namespace abslam::place {

void PlaceIndexOptions::Check() const {
  Require(num_tables >= 1 && num_tables <= 16, "place index: num_tables must be in [1, 16]");
  Require(bits_per_key >= 8 && bits_per_key <= 18, "place index: bits_per_key must be in [8, 18]");
  Require(max_distance >= 0 && max_distance <= 256,
          "place index: max_distance must be in [0, 256]");
  Require(max_bucket >= 1, "place index: max_bucket must be >= 1");
}

PlaceIndex::PlaceIndex(const PlaceIndexOptions& options) : options_(options) {
  options_.Check();
  // Fisher-Yates with the raw engine output (std:: distributions differ between libraries).
  std::mt19937 engine(options_.seed);
  sampled_bits_.resize(options_.num_tables);
  buckets_.resize(options_.num_tables);
  for (int t = 0; t < options_.num_tables; ++t) {
    std::vector<int> bits(256);
    for (int i = 0; i < 256; ++i) bits[i] = i;
    for (int i = 255; i > 0; --i) std::swap(bits[i], bits[engine() % uint32_t(i + 1)]);
    bits.resize(options_.bits_per_key);
    std::sort(bits.begin(), bits.end());
    sampled_bits_[t] = bits;
    buckets_[t].resize(size_t(1) << options_.bits_per_key);
  }
}

uint32_t PlaceIndex::KeyOf(const Descriptor& d, int table) const {
  uint32_t key = 0;
  const std::vector<int>& bits = sampled_bits_[table];
  for (size_t i = 0; i < bits.size(); ++i) {
    const int b = bits[i];
    key |= uint32_t((d[b >> 6] >> (b & 63)) & 1u) << i;
  }
  return key;
}

namespace {

std::array<uint64_t, 4> Row(const cv::Mat& descriptors, int r) {
  std::array<uint64_t, 4> d;
  std::memcpy(d.data(), descriptors.ptr<uint8_t>(r), 32);
  return d;
}

void CheckDescriptors(const cv::Mat& descriptors) {
  Require(descriptors.empty() || (descriptors.type() == CV_8UC1 && descriptors.cols == 32),
          "place index: descriptors must be N x 32 CV_8U (256-bit ORB)");
}

}  // namespace

void PlaceIndex::Add(const PlaceId& id, const cv::Mat& descriptors) {
  CheckDescriptors(descriptors);
  Remove(id);
  const int32_t slot = static_cast<int32_t>(places_.size());
  places_.push_back({id, true, descriptors.rows});
  slot_of_[id] = slot;
  for (int r = 0; r < descriptors.rows; ++r) {
    const Descriptor d = Row(descriptors, r);
    const uint32_t did = static_cast<uint32_t>(descriptors_.size());
    descriptors_.push_back(d);
    owner_.push_back(slot);
    for (int t = 0; t < options_.num_tables; ++t) buckets_[t][KeyOf(d, t)].push_back(did);
  }
}

void PlaceIndex::Remove(const PlaceId& id) {
  const auto it = slot_of_.find(id);
  if (it == slot_of_.end()) return;
  Place& place = places_[it->second];
  place.alive = false;
  dead_descriptors_ += place.num_descriptors;
  slot_of_.erase(it);
  if (dead_descriptors_ > 4096 && 2 * dead_descriptors_ > int64_t(descriptors_.size())) Compact();
}

void PlaceIndex::RemoveMap(int map) {
  std::vector<PlaceId> ids;
  for (const auto& [id, slot] : slot_of_) {
    if (id.map == map) ids.push_back(id);
  }
  for (const PlaceId& id : ids) Remove(id);
}

bool PlaceIndex::Contains(const PlaceId& id) const { return slot_of_.count(id) > 0; }

// Drops dead places and their descriptors, keeping insertion order (so answers are unchanged).
void PlaceIndex::Compact() {
  std::vector<Descriptor> descriptors;
  std::vector<int32_t> owner;
  std::vector<Place> places;
  std::vector<int32_t> new_slot(places_.size(), -1);
  for (size_t s = 0; s < places_.size(); ++s) {
    if (!places_[s].alive) continue;
    new_slot[s] = static_cast<int32_t>(places.size());
    places.push_back(places_[s]);
  }
  for (size_t i = 0; i < descriptors_.size(); ++i) {
    const int32_t s = new_slot[owner_[i]];
    if (s < 0) continue;
    descriptors.push_back(descriptors_[i]);
    owner.push_back(s);
  }
  for (auto& table : buckets_) {
    for (auto& bucket : table) bucket.clear();
  }
  for (size_t i = 0; i < descriptors.size(); ++i) {
    for (int t = 0; t < options_.num_tables; ++t) {
      buckets_[t][KeyOf(descriptors[i], t)].push_back(static_cast<uint32_t>(i));
    }
  }
  descriptors_ = std::move(descriptors);
  owner_ = std::move(owner);
  places_ = std::move(places);
  for (auto& [id, slot] : slot_of_) slot = new_slot[slot];
  dead_descriptors_ = 0;
  seen_stamp_.assign(descriptors_.size(), 0);
  place_stamp_.assign(places_.size(), 0);
  stamp_ = 0;
}

ABSLAM_POPCNT_CLONES
std::vector<PlaceCandidate> PlaceIndex::Query(const cv::Mat& descriptors, int max_results,
                                              int min_votes,
                                              const std::function<bool(const PlaceId&)>& accept,
                                              std::vector<int>* places_matched) {
  CheckDescriptors(descriptors);
  std::vector<PlaceCandidate> out;
  if (places_matched) places_matched->assign(descriptors.rows, 0);
  if (descriptors.rows == 0 || places_.empty() || max_results <= 0) return out;
  const size_t n_places = places_.size();
  std::vector<uint8_t> allowed(n_places, 0);
  int n_allowed = 0;
  for (size_t s = 0; s < n_places; ++s) {
    allowed[s] = places_[s].alive && (!accept || accept(places_[s].id));
    n_allowed += allowed[s];
  }
  if (n_allowed == 0) return out;
  if (seen_stamp_.size() < descriptors_.size()) seen_stamp_.resize(descriptors_.size(), 0);
  if (place_stamp_.size() < n_places) place_stamp_.resize(n_places, 0);
  if (stamp_ > 0xFFFF0000u) {
    std::fill(seen_stamp_.begin(), seen_stamp_.end(), 0);
    std::fill(place_stamp_.begin(), place_stamp_.end(), 0);
    stamp_ = 0;
  }
  std::vector<double> score(n_places, 0.0);
  std::vector<int> votes(n_places, 0);
  std::vector<int32_t> matched;
  const size_t max_bucket = static_cast<size_t>(options_.max_bucket);
  for (int r = 0; r < descriptors.rows; ++r) {
    const Descriptor q = Row(descriptors, r);
    const uint32_t stamp = ++stamp_;
    matched.clear();
    auto visit = [&](const std::vector<uint32_t>& bucket) {
      if (bucket.size() > max_bucket) return;
      for (const uint32_t did : bucket) {
        if (seen_stamp_[did] == stamp) continue;
        seen_stamp_[did] = stamp;
        const int32_t slot = owner_[did];
        if (!allowed[slot] || place_stamp_[slot] == stamp) continue;
        const Descriptor& d = descriptors_[did];
        const int dist = Popcount64(d[0] ^ q[0]) + Popcount64(d[1] ^ q[1]) +
                         Popcount64(d[2] ^ q[2]) + Popcount64(d[3] ^ q[3]);
        if (dist > options_.max_distance) continue;
        place_stamp_[slot] = stamp;
        matched.push_back(slot);
      }
    };
    for (int t = 0; t < options_.num_tables; ++t) {
      const uint32_t key = KeyOf(q, t);
      visit(buckets_[t][key]);
      if (!options_.probe_neighbours) continue;
      for (int b = 0; b < options_.bits_per_key; ++b) visit(buckets_[t][key ^ (1u << b)]);
    }
    if (places_matched) (*places_matched)[r] = static_cast<int>(matched.size());
    if (matched.empty()) continue;
    const double weight = std::log(double(n_allowed) / double(matched.size()));
    if (weight <= 0.0) continue;
    for (const int32_t slot : matched) {
      score[slot] += weight;
      ++votes[slot];
    }
  }
  const double norm = 1.0 / descriptors.rows;
  for (size_t s = 0; s < n_places; ++s) {
    if (votes[s] >= std::max(1, min_votes))
      out.push_back({places_[s].id, score[s] * norm, votes[s]});
  }
  std::sort(out.begin(), out.end(), [](const PlaceCandidate& a, const PlaceCandidate& b) {
    return a.score != b.score ? a.score > b.score : a.id < b.id;
  });
  if (static_cast<int>(out.size()) > max_results) out.resize(max_results);
  return out;
}

std::vector<bool> DistinctiveMask(const std::vector<int>& places_matched, int places,
                                  double fraction, int min_places) {
  const double limit = std::max<double>(min_places, fraction * places);
  std::vector<bool> mask(places_matched.size());
  for (size_t i = 0; i < mask.size(); ++i) mask[i] = places_matched[i] <= limit;
  return mask;
}

PlaceIndexStats PlaceIndex::stats() const {
  PlaceIndexStats s;
  s.places = static_cast<int>(slot_of_.size());
  s.descriptors = static_cast<int64_t>(descriptors_.size()) - dead_descriptors_;
  return s;
}

}  // namespace abslam::place
