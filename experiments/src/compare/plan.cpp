#include "plan.hpp"

#include <charconv>

namespace lcform::experiments::detail {

SuitePlan::SuitePlan(const Suite& suite) : methods_(suite.methods.size()) {
  for (std::size_t j = 0; j < suite.families.size(); ++j) {
    first_group_.push_back(group_family_.size());
    for (int k = 0; k < suite.families[j].seeds; ++k) {
      group_family_.push_back(static_cast<int>(j));
      group_seed_.push_back(k);
    }
  }
}

bool parse_shard(const std::string& text, ShardSpec* out) {
  const auto slash = text.find('/');
  if (slash == std::string::npos) return false;
  auto whole_number = [](const std::string& s, int* v) {
    if (s.empty() || s.size() > 6) return false;
    const auto r = std::from_chars(s.data(), s.data() + s.size(), *v);
    return r.ec == std::errc() && r.ptr == s.data() + s.size();
  };
  ShardSpec s;
  if (!whole_number(text.substr(0, slash), &s.index) || !whole_number(text.substr(slash + 1), &s.count)) return false;
  if (s.count < 1 || s.count > 100000 || s.index < 1 || s.index > s.count) return false;
  *out = s;
  return true;
}

std::vector<std::size_t> slice_episodes(const SuitePlan& plan, const ShardSpec& shard) {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < plan.methods(); ++i)
    for (std::size_t g = 0; g < plan.groups(); ++g)
      if (shard.holds(g)) out.push_back(plan.episode(static_cast<int>(i), g));
  return out;
}

}  // namespace lcform::experiments::detail
