// Place recognition without a vocabulary: an incremental index of the ORB descriptors of every
// keyframe of every map, queried with the descriptors of a keyframe or frame, scored by
// keyframe voting.
//
// Why this scheme (and not a trained vocabulary or iBoW-LCD's tree): the descriptors themselves
// are the words, as in iBoW-LCD, but they are found through multi-table bit-sampling LSH
// instead of a clustered tree. That keeps every property the SLAM needs at once:
// - nothing to train or ship, so no domain gap between rendered and real frames;
// - insertion and removal are O(descriptors) with no re-clustering, so the index grows with
//   the map as keyframes are created and culled;
// - the hash bits are drawn from a seeded engine once and buckets keep insertion order, so a
//   query's answer depends only on what was inserted (byte-identical runs);
// - exact Hamming distances are taken on the bucket candidates, so the 50-bit rule of ORB-SLAM3
//   applies unchanged.
// A query descriptor votes for every place that holds a descriptor within max_distance of it,
// weighted by an inverse document frequency (log of places over places matched), so repeated
// texture that matches everywhere counts for little. A place's score is its summed weight over
// the number of query descriptors. Grouping by covisibility and the choice of candidates
// belong to the caller, which knows the map.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <map>
#include <opencv2/core.hpp>
#include <vector>

namespace abslam::place {

// A keyframe of a map of the Atlas (keyframe ids are unique within a map only).
struct PlaceId {
  int map = 0;
  uint64_t keyframe = 0;
  bool operator==(const PlaceId& o) const { return map == o.map && keyframe == o.keyframe; }
  bool operator<(const PlaceId& o) const {
    return map != o.map ? map < o.map : keyframe < o.keyframe;
  }
};

struct PlaceIndexOptions {
  int num_tables = 4;             // independent hash tables (more: better recall, slower)
  int bits_per_key = 16;          // sampled descriptor bits per table key, 8..20
  bool probe_neighbours = false;  // also probe the keys one bit away (multi-probe LSH)
  int max_distance = 40;          // Hamming bits for a descriptor to vote (ORB-SLAM3's TH_LOW)
  int max_bucket = 128;           // a bucket larger than this is skipped (texture seen everywhere)
  uint32_t seed = 1;              // draws the sampled bits
  void Check() const;             // throws InputError naming the field when out of range
};

struct PlaceCandidate {
  PlaceId id;
  double score = 0.0;  // summed idf weight over query descriptors
  int votes = 0;       // query descriptors that matched the place
};

// Query descriptors that matched at most max(min_places, fraction x places) places.
std::vector<bool> DistinctiveMask(const std::vector<int>& places_matched, int places,
                                  double fraction = 0.1, int min_places = 4);

struct PlaceIndexStats {
  int places = 0;
  int64_t descriptors = 0;
};

class PlaceIndex {
 public:
  explicit PlaceIndex(const PlaceIndexOptions& options = {});

  // descriptors: N x 32 CV_8U (256-bit ORB). Adding an id twice replaces the first entry.
  void Add(const PlaceId& id, const cv::Mat& descriptors);
  // Removes a place (culled keyframe, discarded map). Unknown ids are ignored.
  void Remove(const PlaceId& id);
  void RemoveMap(int map);
  bool Contains(const PlaceId& id) const;

  // The best `max_results` places by score, best first (ties: smaller id), among those that
  // `accept` lets through (null: all) and that got at least `min_votes` votes. Not safe to call
  // from two threads at once (it reuses scratch buffers).
  // places_matched (optional) receives, per query descriptor, how many places it matched:
  // descriptors that match almost everywhere (road surface, tiled facades) tell nothing about
  // the place and are left out of a geometric check (DistinctiveMask).
  std::vector<PlaceCandidate> Query(const cv::Mat& descriptors, int max_results, int min_votes = 1,
                                    const std::function<bool(const PlaceId&)>& accept = {},
                                    std::vector<int>* places_matched = nullptr);

  PlaceIndexStats stats() const;
  const PlaceIndexOptions& options() const { return options_; }

 private:
  using Descriptor = std::array<uint64_t, 4>;
  struct Place {
    PlaceId id;
    bool alive = false;
    int64_t num_descriptors = 0;
  };
  uint32_t KeyOf(const Descriptor& d, int table) const;
  void Compact();

  PlaceIndexOptions options_;
  std::vector<std::vector<int>> sampled_bits_;               // per table: bit positions 0..255
  std::vector<std::vector<std::vector<uint32_t>>> buckets_;  // [table][key] -> descriptor ids
  std::vector<Descriptor> descriptors_;
  std::vector<int32_t> owner_;          // descriptor id -> place slot
  std::vector<Place> places_;           // slots; dead ones until compaction
  std::map<PlaceId, int32_t> slot_of_;  // live places -> slot
  int64_t dead_descriptors_ = 0;
  // Query scratch.
  std::vector<uint32_t> seen_stamp_;
  std::vector<uint32_t> place_stamp_;
  std::vector<uint8_t> place_best_;
  uint32_t stamp_ = 0;
};

}  // namespace abslam::place
