#include "synth/context_clustering.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <optional>
#include <string>
#include <utility>

#include "core/error.hpp"
#include "core/parallel.hpp"

namespace lasyn {
namespace {

const char* const kPlace = "context clustering";

// Pooled statistics of a set of items.
struct Pool {
  double occupancy = 0;
  std::vector<double> sum;
  std::vector<double> sum_squares;
  std::vector<double> zero_dim;
  std::size_t count = 0;

  Pool(std::size_t dims, std::size_t zero_spaces)
      : sum(dims, 0.0), sum_squares(dims, 0.0), zero_dim(zero_spaces, 0.0) {}

  void add(const ClusterItem& item) {
    occupancy += item.occupancy;
    for (std::size_t j = 0; j < sum.size(); ++j) {
      sum[j] += item.sum[j];
      sum_squares[j] += item.sum_squares[j];
    }
    for (std::size_t s = 0; s < zero_dim.size(); ++s) zero_dim[s] += item.zero_dim_occupancy[s];
    ++count;
  }

  double total() const {
    double t = occupancy;
    for (double g : zero_dim) t += g;
    return t;
  }
};

double floored_variance(const Pool& pool, std::size_t j, double floor) {
  const double mean = pool.sum[j] / pool.occupancy;
  return std::max(pool.sum_squares[j] / pool.occupancy - mean * mean, floor);
}

// g log(g / total), with 0 log 0 = 0.
double weight_term(double g, double total) { return g > 0 ? g * std::log(g / total) : 0.0; }

double log_likelihood(const Pool& pool, const std::vector<double>& floor) {
  double l = 0;
  if (pool.occupancy > 0) {
    double log_var = 0;
    for (std::size_t j = 0; j < pool.sum.size(); ++j) {
      log_var += std::log(floored_variance(pool, j, floor[j]));
    }
    const double dims = static_cast<double>(pool.sum.size());
    l = -pool.occupancy / 2 * (dims * (1 + std::log(2 * std::numbers::pi)) + log_var);
  }
  if (!pool.zero_dim.empty()) {
    const double total = pool.total();
    l += weight_term(pool.occupancy, total);
    for (double g : pool.zero_dim) l += weight_term(g, total);
  }
  return l;
}

struct Problem {
  const std::vector<ClusterItem>& items;
  const std::vector<std::vector<bool>>& questions;
  const ClusteringOptions& options;
  std::size_t dims;
  std::size_t zero_spaces;
};

void check_finite_non_negative(double v, std::size_t item, const char* what) {
  if (!std::isfinite(v) || v < 0) {
    throw Error(kPlace,
                fmt::format("item {}: {} is {:f}, expected a finite value >= 0", item, what, v));
  }
}

void validate_item(const Problem& p, std::size_t i) {
  const ClusterItem& item = p.items[i];
  if (item.sum.size() != p.dims || item.sum_squares.size() != p.dims ||
      item.zero_dim_occupancy.size() != p.zero_spaces) {
    throw Error(kPlace, fmt::format("item {} has other sizes than item 0", i));
  }
  check_finite_non_negative(item.occupancy, i, "occupancy");
  for (double g : item.zero_dim_occupancy) check_finite_non_negative(g, i, "space occupancy");
  for (std::size_t j = 0; j < p.dims; ++j) {
    check_finite_non_negative(item.sum_squares[j], i, "sum of squares");
    if (!std::isfinite(item.sum[j])) {
      throw Error(kPlace, fmt::format("item {}: sum is not finite", i));
    }
  }
}

void validate(const Problem& p) {
  for (std::size_t i = 0; i < p.items.size(); ++i) validate_item(p, i);
  for (std::size_t q = 0; q < p.questions.size(); ++q) {
    if (p.questions[q].size() != p.items.size()) {
      throw Error(kPlace, fmt::format("question {} answers for {} items, expected {}", q,
                                      p.questions[q].size(), p.items.size()));
    }
  }
  const ClusteringOptions& o = p.options;
  if (o.variance_floor.size() != p.dims) {
    throw Error(kPlace, fmt::format("variance floor has {} values, expected one per dimension ({})",
                                    o.variance_floor.size(), p.dims));
  }
  for (double f : o.variance_floor) {
    if (!(f > 0) || !std::isfinite(f)) throw Error(kPlace, "variance floor must be finite and > 0");
  }
  if (!(o.mdl_factor >= 0) || !std::isfinite(o.mdl_factor)) {
    throw Error(kPlace, "MDL factor must be finite and >= 0");
  }
  if (!(o.min_leaf_occupancy >= 0) || !std::isfinite(o.min_leaf_occupancy)) {
    throw Error(kPlace, "minimum leaf occupancy must be finite and >= 0");
  }
}

Pool pool_of(const Problem& p, const std::vector<int>& members) {
  Pool pool(p.dims, p.zero_spaces);
  for (int i : members) pool.add(p.items[static_cast<std::size_t>(i)]);
  return pool;
}

struct Split {
  int question = -1;
  double gain = 0;
};

// The gain of splitting `members` (log-likelihood `parent`) by question q, if the split is
// allowed. Children pool their items in ascending order, as the leaves they would become do,
// so the gain is exactly the difference of the leaves' log-likelihoods.
std::optional<double> split_gain(const Problem& p, const std::vector<int>& members, double parent,
                                 std::size_t q) {
  Pool yes(p.dims, p.zero_spaces);
  Pool no(p.dims, p.zero_spaces);
  const std::vector<bool>& answers = p.questions[q];
  for (int i : members) {
    const auto index = static_cast<std::size_t>(i);
    (answers[index] ? yes : no).add(p.items[index]);
  }
  const double min_occ = p.options.min_leaf_occupancy;
  if (yes.count == 0 || no.count == 0 || yes.total() < min_occ || no.total() < min_occ) {
    return std::nullopt;
  }
  const std::vector<double>& floor = p.options.variance_floor;
  return log_likelihood(yes, floor) + log_likelihood(no, floor) - parent;
}

// Best allowed question for a leaf: largest gain, lowest question index on ties. Each question
// is scored on its own, so the thread count cannot change the result.
Split best_split(const Problem& p, const ClusterNode& leaf) {
  std::vector<std::optional<double>> gains(p.questions.size());
  parallel_for(
      p.questions.size(),
      [&](std::size_t q) { gains[q] = split_gain(p, leaf.items, leaf.log_likelihood, q); },
      p.options.threads);
  Split best;
  for (std::size_t q = 0; q < gains.size(); ++q) {
    if (gains[q] && (best.question < 0 || *gains[q] > best.gain)) {
      best = {static_cast<int>(q), *gains[q]};
    }
  }
  return best;
}

ClusterNode make_leaf(const Problem& p, std::vector<int> members) {
  const Pool pool = pool_of(p, members);
  ClusterNode node;
  node.items = std::move(members);
  node.occupancy = pool.occupancy;
  node.total_occupancy = pool.total();
  node.mean.assign(p.dims, 0.0);
  node.variance = p.options.variance_floor;
  if (pool.occupancy > 0) {
    for (std::size_t j = 0; j < p.dims; ++j) {
      node.mean[j] = pool.sum[j] / pool.occupancy;
      node.variance[j] = floored_variance(pool, j, p.options.variance_floor[j]);
    }
  }
  if (p.zero_spaces > 0) {
    const double total = node.total_occupancy;
    node.space_weights.push_back(total > 0 ? pool.occupancy / total : 0.0);
    for (double g : pool.zero_dim) node.space_weights.push_back(total > 0 ? g / total : 0.0);
  }
  node.log_likelihood = log_likelihood(pool, p.options.variance_floor);
  return node;
}

void split_leaf(const Problem& p, ContextTree& tree, std::vector<Split>& splits, int leaf,
                const Split& split) {
  std::vector<int> yes_items;
  std::vector<int> no_items;
  const std::vector<bool>& answers = p.questions[static_cast<std::size_t>(split.question)];
  for (int i : tree.nodes[static_cast<std::size_t>(leaf)].items) {
    (answers[static_cast<std::size_t>(i)] ? yes_items : no_items).push_back(i);
  }
  const int yes = static_cast<int>(tree.nodes.size());
  tree.nodes.push_back(make_leaf(p, std::move(yes_items)));
  tree.nodes.push_back(make_leaf(p, std::move(no_items)));
  ClusterNode& parent = tree.nodes[static_cast<std::size_t>(leaf)];
  parent.question = split.question;
  parent.yes = yes;
  parent.no = yes + 1;
  parent.gain = split.gain;
  parent.items.clear();
  splits[static_cast<std::size_t>(leaf)] = Split{};
  splits.push_back(best_split(p, tree.nodes[static_cast<std::size_t>(yes)]));
  splits.push_back(best_split(p, tree.nodes[static_cast<std::size_t>(yes + 1)]));
}

// The (leaf, split) HHEd would make next: largest gain, then lowest question, then lowest leaf.
int next_leaf(const std::vector<Split>& splits) {
  int best = -1;
  for (std::size_t n = 0; n < splits.size(); ++n) {
    const Split& s = splits[n];
    if (s.question < 0) continue;
    const Split* b = best < 0 ? nullptr : &splits[static_cast<std::size_t>(best)];
    if (!b || s.gain > b->gain || (s.gain == b->gain && s.question < b->question)) {
      best = static_cast<int>(n);
    }
  }
  return best;
}

}  // namespace

std::vector<int> ContextTree::leaves() const {
  std::vector<int> result;
  for (std::size_t n = 0; n < nodes.size(); ++n) {
    if (nodes[n].question < 0) result.push_back(static_cast<int>(n));
  }
  return result;
}

ContextTree grow_context_tree(const std::vector<ClusterItem>& items,
                              const std::vector<std::vector<bool>>& questions,
                              const ClusteringOptions& options) {
  if (items.empty()) throw Error(kPlace, "no items to cluster");
  const Problem p{items, questions, options, items[0].sum.size(),
                  items[0].zero_dim_occupancy.size()};
  validate(p);
  std::vector<int> all(items.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);
  ContextTree tree;
  tree.nodes.push_back(make_leaf(p, std::move(all)));
  const double total = tree.nodes[0].total_occupancy;
  if (!(total > 0)) throw Error(kPlace, "total occupancy is zero");
  const double parameters = 2.0 * static_cast<double>(p.dims) + static_cast<double>(p.zero_spaces);
  tree.threshold = options.mdl_factor * parameters / 2 * std::log(total);
  std::vector<Split> splits{best_split(p, tree.nodes[0])};
  for (int leaf = next_leaf(splits); leaf >= 0; leaf = next_leaf(splits)) {
    const Split split = splits[static_cast<std::size_t>(leaf)];
    if (!(split.gain > tree.threshold)) break;
    split_leaf(p, tree, splits, leaf, split);
  }
  return tree;
}

int find_leaf(const ContextTree& tree, const std::vector<bool>& answers) {
  if (tree.nodes.empty()) throw Error(kPlace, "empty tree");
  std::size_t n = 0;
  while (tree.nodes[n].question >= 0) {
    const auto q = static_cast<std::size_t>(tree.nodes[n].question);
    if (q >= answers.size()) {
      throw Error(kPlace, fmt::format("the tree asks question {} but only {} answers were given", q,
                                      answers.size()));
    }
    n = static_cast<std::size_t>(answers[q] ? tree.nodes[n].yes : tree.nodes[n].no);
  }
  return static_cast<int>(n);
}

}  // namespace lasyn
