// How a suite's episodes are numbered, grouped and sliced. Private to src/compare.
//
// A group is one family seed: its world is drawn and checked once, and every
// method runs on it. Groups are numbered family-major (family 0's seeds,
// then family 1's, ...); episode n = method * groups + group is row n of
// results.csv (ordered method, family, seed). Shard K of N holds the groups
// g with g mod N = K - 1 (round robin, so that each shard gets every
// family's share and the shards take about equally long) and every method
// on each of them.
#pragma once

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "lcform/experiments/compare_suite.hpp"

namespace lcform::experiments::detail {

class SuitePlan {
 public:
  explicit SuitePlan(const Suite& suite);
  std::size_t groups() const { return group_family_.size(); }
  std::size_t methods() const { return methods_; }
  std::size_t episodes() const { return methods_ * groups(); }
  int family(std::size_t group) const { return group_family_[group]; }
  int seed_index(std::size_t group) const { return group_seed_[group]; }
  std::size_t group(int family, int seed_index) const {
    return first_group_[static_cast<std::size_t>(family)] + static_cast<std::size_t>(seed_index);
  }
  std::size_t episode(int method, std::size_t group) const { return static_cast<std::size_t>(method) * groups() + group; }
  int method_of(std::size_t episode) const { return static_cast<int>(episode / groups()); }
  std::size_t group_of(std::size_t episode) const { return episode % groups(); }

 private:
  std::size_t methods_ = 0;
  std::vector<int> group_family_, group_seed_;
  std::vector<std::size_t> first_group_;
};

/// `--shard K/N`: the K-th (1-based) of N slices; 1/1 is the whole suite.
struct ShardSpec {
  int index = 1;
  int count = 1;
  bool whole() const { return count == 1; }
  bool holds(std::size_t group) const { return static_cast<int>(group % static_cast<std::size_t>(count)) == index - 1; }
  std::string text() const { return std::to_string(index) + "/" + std::to_string(count); }
  bool operator==(const ShardSpec&) const = default;
};

/// Parses "K/N" (1 <= K <= N <= 100000); false if it is not one.
bool parse_shard(const std::string& text, ShardSpec* out);

/// The episodes of a slice, in episode order.
std::vector<std::size_t> slice_episodes(const SuitePlan& plan, const ShardSpec& shard);

}  // namespace lcform::experiments::detail
