// MDL decision-tree clustering against hand-computed 1-D trees, a brute-force search over the
// questions, and a reference log-likelihood computed from the raw weighted points (two-pass
// mean and variance) rather than from the sufficient statistics the clusterer sees.
#include "synth/context_clustering.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <numbers>
#include <vector>

#include "core/error.hpp"
#include "core/rng.hpp"

namespace lasyn {
namespace {

const double kLog2Pi = std::log(2 * std::numbers::pi);

// An item as the raw weighted points its statistics summarise.
struct RawItem {
  std::vector<double> weights;
  std::vector<std::vector<double>> points;
};

ClusterItem stats_of(const RawItem& raw) {
  ClusterItem item;
  const std::size_t dims = raw.points.front().size();
  item.sum.assign(dims, 0.0);
  item.sum_squares.assign(dims, 0.0);
  for (std::size_t k = 0; k < raw.points.size(); ++k) {
    item.occupancy += raw.weights[k];
    for (std::size_t j = 0; j < dims; ++j) {
      item.sum[j] += raw.weights[k] * raw.points[k][j];
      item.sum_squares[j] += raw.weights[k] * raw.points[k][j] * raw.points[k][j];
    }
  }
  return item;
}

// Log-likelihood of the pooled points of `members` under their ML Gaussian, floored.
double reference_ll(const std::vector<RawItem>& raw, const std::vector<int>& members,
                    const std::vector<double>& floor) {
  const std::size_t dims = floor.size();
  double g = 0;
  std::vector<double> mean(dims, 0.0);
  for (int i : members) {
    for (std::size_t k = 0; k < raw[i].points.size(); ++k) {
      g += raw[i].weights[k];
      for (std::size_t j = 0; j < dims; ++j) mean[j] += raw[i].weights[k] * raw[i].points[k][j];
    }
  }
  double log_var = 0;
  for (std::size_t j = 0; j < dims; ++j) {
    mean[j] /= g;
    double var = 0;
    for (int i : members) {
      for (std::size_t k = 0; k < raw[i].points.size(); ++k) {
        const double d = raw[i].points[k][j] - mean[j];
        var += raw[i].weights[k] * d * d;
      }
    }
    log_var += std::log(std::max(var / g, floor[j]));
  }
  return -g / 2 * (dims * (1 + kLog2Pi) + log_var);
}

// Random items in `dims` dimensions, whose means depend on a few binary context factors so that
// some questions matter; questions are those factors plus random yes-sets.
struct Problem {
  std::vector<RawItem> raw;
  std::vector<ClusterItem> items;
  std::vector<std::vector<bool>> questions;
  std::vector<double> floor;
};

Problem random_problem(std::uint64_t seed, int n_items, int dims, int n_random_questions) {
  Rng rng(seed);
  Problem p;
  p.floor.assign(dims, 1e-3);
  const int factors = 3;
  p.questions.assign(factors + n_random_questions, std::vector<bool>(n_items));
  for (int i = 0; i < n_items; ++i) {
    std::vector<double> centre(dims, 0.0);
    for (int f = 0; f < factors; ++f) {
      const bool yes = rng.chance(0.5);
      p.questions[f][i] = yes;
      if (yes) centre[f % dims] += 1.5 / (f + 1);
    }
    RawItem raw;
    const int n_points = rng.integer(2, 6);
    for (int k = 0; k < n_points; ++k) {
      raw.weights.push_back(rng.uniform(0.5, 3.0));
      std::vector<double> x(dims);
      for (int j = 0; j < dims; ++j) x[j] = rng.normal(centre[j], 0.4);
      raw.points.push_back(x);
    }
    p.items.push_back(stats_of(raw));
    p.raw.push_back(std::move(raw));
  }
  for (int q = factors; q < factors + n_random_questions; ++q) {
    for (int i = 0; i < n_items; ++i) p.questions[q][i] = rng.chance(0.5);
  }
  return p;
}

ClusteringOptions options_for(const Problem& p, double mdl_factor) {
  ClusteringOptions o;
  o.mdl_factor = mdl_factor;
  o.variance_floor = p.floor;
  return o;
}

// An item of occupancy g whose points have mean m and variance v (1-D): two points m +- sqrt(v).
ClusterItem item_1d(double g, double m, double v) {
  return stats_of({{g / 2, g / 2}, {{m - std::sqrt(v)}, {m + std::sqrt(v)}}});
}

std::vector<bool> answers_of(const std::vector<std::vector<bool>>& questions, int item) {
  std::vector<bool> a;
  for (const auto& q : questions) a.push_back(q[item]);
  return a;
}

TEST(ContextClustering, SplitsTwoClearlyDifferentGroupsOnTheRightQuestion) {
  // Items 0, 1 at mean 0 and items 2, 3 at mean 10, each of occupancy 10 and variance 1.
  const std::vector<ClusterItem> items = {item_1d(10, 0, 1), item_1d(10, 0, 1), item_1d(10, 10, 1),
                                          item_1d(10, 10, 1)};
  const std::vector<std::vector<bool>> questions = {{true, false, true, false},  // mixes the groups
                                                    {false, false, true, true}};  // the groups
  ClusteringOptions o;
  o.variance_floor = {1e-6};
  const ContextTree tree = grow_context_tree(items, questions, o);
  // Root: G 40, variance 1 + 25; children: G 20, variance 1. Gain = 20 log 26.
  EXPECT_NEAR(tree.threshold, std::log(40.0), 1e-12);
  ASSERT_EQ(tree.nodes.size(), 3u);
  EXPECT_EQ(tree.nodes[0].question, 1);
  EXPECT_NEAR(tree.nodes[0].gain, 20 * std::log(26.0), 1e-9);
  EXPECT_NEAR(tree.nodes[0].log_likelihood, -20 * (1 + kLog2Pi + std::log(26.0)), 1e-9);
  const ClusterNode& yes = tree.nodes[tree.nodes[0].yes];
  const ClusterNode& no = tree.nodes[tree.nodes[0].no];
  EXPECT_EQ(yes.items, (std::vector<int>{2, 3}));
  EXPECT_EQ(no.items, (std::vector<int>{0, 1}));
  EXPECT_NEAR(yes.mean[0], 10, 1e-12);
  EXPECT_NEAR(no.mean[0], 0, 1e-12);
  EXPECT_NEAR(yes.variance[0], 1, 1e-9);
  EXPECT_NEAR(yes.occupancy, 20, 1e-12);
  EXPECT_NEAR(yes.log_likelihood, -10 * (1 + kLog2Pi), 1e-9);
  EXPECT_EQ(find_leaf(tree, {false, true}), tree.nodes[0].yes);
  EXPECT_EQ(find_leaf(tree, {true, false}), tree.nodes[0].no);
}

TEST(ContextClustering, DoesNotSplitWhenTheGainIsBelowTheDescriptionLength) {
  // Identical groups: gain 0. Nearly identical (means 0 and 0.1): gain 20 log(1.0025) = 0.05,
  // far below log 40 = 3.69, yet above 0, so an MDL factor of 0 splits it.
  const std::vector<std::vector<bool>> questions = {{false, false, true, true}};
  ClusteringOptions o;
  o.variance_floor = {1e-6};
  const std::vector<ClusterItem> same = {item_1d(10, 0, 1), item_1d(10, 0, 1), item_1d(10, 0, 1),
                                         item_1d(10, 0, 1)};
  EXPECT_EQ(grow_context_tree(same, questions, o).nodes.size(), 1u);
  const std::vector<ClusterItem> close = {item_1d(10, 0, 1), item_1d(10, 0, 1), item_1d(10, 0.1, 1),
                                          item_1d(10, 0.1, 1)};
  EXPECT_EQ(grow_context_tree(close, questions, o).nodes.size(), 1u);
  o.mdl_factor = 0;
  EXPECT_EQ(grow_context_tree(same, questions, o).nodes.size(), 1u);  // a zero gain never splits
  const ContextTree split = grow_context_tree(close, questions, o);
  ASSERT_EQ(split.nodes.size(), 3u);
  EXPECT_NEAR(split.nodes[0].gain, 20 * std::log(1.0025), 1e-9);
}

TEST(ContextClustering, FirstSplitMaximisesTheGainOverAllQuestions) {
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const Problem p = random_problem(seed, 40, 3, 12);
    const ContextTree tree = grow_context_tree(p.items, p.questions, options_for(p, 1.0));
    std::vector<int> all(p.items.size());
    for (std::size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);
    const double root = reference_ll(p.raw, all, p.floor);
    int best_q = -1;
    double best_gain = -1e300;
    for (std::size_t q = 0; q < p.questions.size(); ++q) {
      std::vector<int> yes, no;
      for (int i : all) (p.questions[q][i] ? yes : no).push_back(i);
      if (yes.empty() || no.empty()) continue;
      const double gain =
          reference_ll(p.raw, yes, p.floor) + reference_ll(p.raw, no, p.floor) - root;
      if (gain > best_gain) best_gain = gain, best_q = static_cast<int>(q);
    }
    ASSERT_GT(tree.nodes.size(), 1u) << "seed " << seed;
    EXPECT_EQ(tree.nodes[0].question, best_q) << "seed " << seed;
    EXPECT_NEAR(tree.nodes[0].gain, best_gain, 1e-8 * std::abs(root)) << "seed " << seed;
    EXPECT_NEAR(tree.nodes[0].log_likelihood, root, 1e-9 * std::abs(root));
  }
}

TEST(ContextClustering, LeafLikelihoodsAddUpToTheRootPlusTheSplitGains) {
  const Problem p = random_problem(11, 60, 4, 20);
  const ContextTree tree = grow_context_tree(p.items, p.questions, options_for(p, 0.5));
  const std::vector<int> leaves = tree.leaves();
  EXPECT_GE(leaves.size(), 4u);
  double leaf_sum = 0;
  std::vector<int> seen(p.items.size(), 0);
  for (int leaf : leaves) {
    const ClusterNode& node = tree.nodes[leaf];
    const double ref = reference_ll(p.raw, node.items, p.floor);
    EXPECT_NEAR(node.log_likelihood, ref, 1e-9 * std::abs(ref));
    leaf_sum += node.log_likelihood;
    for (int i : node.items) {
      ++seen[i];
      EXPECT_EQ(find_leaf(tree, answers_of(p.questions, i)), leaf) << "item " << i;
    }
  }
  for (int count : seen) EXPECT_EQ(count, 1);
  double gains = 0;
  for (const ClusterNode& node : tree.nodes) {
    if (node.question >= 0) {
      EXPECT_GT(node.gain, tree.threshold);
      gains += node.gain;
    }
  }
  const double root = tree.nodes[0].log_likelihood;
  EXPECT_LE(root, leaf_sum);
  EXPECT_NEAR(leaf_sum - root, gains, 1e-9 * std::abs(root));
  // Threshold: 4 dimensions give K = 8 parameters per leaf.
  double total = 0;
  for (const ClusterItem& item : p.items) total += item.occupancy;
  EXPECT_NEAR(tree.threshold, 0.5 * 8 / 2 * std::log(total), 1e-9);
}

TEST(ContextClustering, RespectsTheMinimumLeafOccupancy) {
  const Problem p = random_problem(21, 60, 2, 10);
  ClusteringOptions o = options_for(p, 0.0);
  const std::size_t free_leaves = grow_context_tree(p.items, p.questions, o).leaves().size();
  o.min_leaf_occupancy = 60;
  const ContextTree tree = grow_context_tree(p.items, p.questions, o);
  for (int leaf : tree.leaves()) EXPECT_GE(tree.nodes[leaf].total_occupancy, 60.0);
  EXPECT_LT(tree.leaves().size(), free_leaves);
  EXPECT_GT(tree.leaves().size(), 1u);

  // Hand case: the separating question would leave a child of occupancy 10 < 15, so only the
  // weaker balanced question may split.
  const std::vector<ClusterItem> items = {item_1d(10, 0, 1), item_1d(10, 5, 1), item_1d(10, 5, 1),
                                          item_1d(10, 5, 1)};
  const std::vector<std::vector<bool>> questions = {{true, true, false, false},
                                                    {true, false, false, false}};
  ClusteringOptions hand;
  hand.variance_floor = {1e-6};
  EXPECT_EQ(grow_context_tree(items, questions, hand).nodes[0].question, 1);
  hand.min_leaf_occupancy = 15;
  const ContextTree limited = grow_context_tree(items, questions, hand);
  EXPECT_EQ(limited.nodes[0].question, 0);
  EXPECT_EQ(limited.nodes.size(), 3u);
}

TEST(ContextClustering, LargerMdlFactorGivesNoMoreLeaves) {
  const Problem p = random_problem(31, 80, 3, 25);
  std::size_t previous = p.items.size() + 1;
  std::vector<std::size_t> counts;
  for (double factor : {0.0, 0.25, 0.5, 1.0, 2.0, 4.0, 16.0}) {
    const std::size_t leaves =
        grow_context_tree(p.items, p.questions, options_for(p, factor)).leaves().size();
    EXPECT_LE(leaves, previous) << "factor " << factor;
    previous = leaves;
    counts.push_back(leaves);
  }
  EXPECT_GT(counts.front(), counts.back());
  EXPECT_GT(counts.front(), 8u);
}

void expect_same_tree(const ContextTree& a, const ContextTree& b) {
  ASSERT_EQ(a.nodes.size(), b.nodes.size());
  for (std::size_t n = 0; n < a.nodes.size(); ++n) {
    EXPECT_EQ(a.nodes[n].question, b.nodes[n].question);
    EXPECT_EQ(a.nodes[n].items, b.nodes[n].items);
    EXPECT_EQ(std::memcmp(&a.nodes[n].gain, &b.nodes[n].gain, sizeof(double)), 0);
    EXPECT_EQ(a.nodes[n].mean, b.nodes[n].mean);
    EXPECT_EQ(a.nodes[n].variance, b.nodes[n].variance);
  }
}

TEST(ContextClustering, IsDeterministicWhateverTheThreadCount) {
  const Problem p = random_problem(41, 70, 3, 30);
  ClusteringOptions o = options_for(p, 0.5);
  o.threads = 1;
  const ContextTree one = grow_context_tree(p.items, p.questions, o);
  o.threads = 4;
  expect_same_tree(one, grow_context_tree(p.items, p.questions, o));
  o.threads = 0;
  expect_same_tree(one, grow_context_tree(p.items, p.questions, o));
}

TEST(ContextClustering, BreaksTiesOnTheLowestQuestion) {
  // Questions 1 and 2 are the same set, and question 0 mirrors it: all three split equally.
  const std::vector<ClusterItem> items = {item_1d(10, 0, 1), item_1d(10, 0, 1), item_1d(10, 10, 1),
                                          item_1d(10, 10, 1)};
  const std::vector<std::vector<bool>> questions = {
      {true, true, false, false}, {false, false, true, true}, {false, false, true, true}};
  ClusteringOptions o;
  o.variance_floor = {1e-6};
  EXPECT_EQ(grow_context_tree(items, questions, o).nodes[0].question, 0);
}

TEST(ContextClustering, BreaksTiesOnTheLowestLeaf) {
  // Means -10, -8, 8, 10: after the sign split both leaves gain exactly 10 log 2 from the
  // |mean| question (mirror images), so leaf 1 must be split first and own nodes 3 and 4.
  const std::vector<ClusterItem> items = {item_1d(10, -10, 1), item_1d(10, -8, 1),
                                          item_1d(10, 8, 1), item_1d(10, 10, 1)};
  const std::vector<std::vector<bool>> questions = {{false, false, true, true},
                                                    {true, false, false, true}};
  ClusteringOptions o;
  o.variance_floor = {1e-6};
  const ContextTree tree = grow_context_tree(items, questions, o);
  ASSERT_EQ(tree.nodes.size(), 7u);
  EXPECT_EQ(tree.nodes[0].question, 0);
  EXPECT_EQ(tree.nodes[1].gain, tree.nodes[2].gain);
  EXPECT_NEAR(tree.nodes[1].gain, 10 * std::log(2.0), 1e-9);
  EXPECT_EQ(tree.nodes[1].yes, 3);
  EXPECT_EQ(tree.nodes[2].yes, 5);
}

TEST(ContextClustering, FloorsAZeroVarianceLeaf) {
  // Each group is one repeated point (variance 0); the floor 0.01 takes its place.
  // Root: G 20, variance 25; children: G 10, variance floored. Gain = 10 log(25 / 0.01).
  auto point = [](double m) { return stats_of({{5}, {{m}}}); };
  const std::vector<ClusterItem> items = {point(0), point(0), point(10), point(10)};
  const std::vector<std::vector<bool>> questions = {{false, false, true, true}};
  ClusteringOptions o;
  o.variance_floor = {0.01};
  const ContextTree tree = grow_context_tree(items, questions, o);
  ASSERT_EQ(tree.nodes.size(), 3u);
  EXPECT_NEAR(tree.nodes[0].gain, 10 * std::log(2500.0), 1e-9);
  EXPECT_EQ(tree.nodes[1].variance[0], 0.01);
  EXPECT_EQ(tree.nodes[2].variance[0], 0.01);
  EXPECT_NEAR(tree.nodes[1].log_likelihood, -5 * (1 + kLog2Pi + std::log(0.01)), 1e-9);
}

TEST(ContextClustering, ScoresMsdSpaceWeights) {
  // Item 0 voiced only (G 10, mean 0, variance 1), item 1 unvoiced only (G 10).
  // Root: -5 (1 + log 2 pi) + 20 log 1/2; yes: -5 (1 + log 2 pi); no: 0. Gain = 20 log 2.
  // Threshold: K = 2 + 1 weight, W = 20.
  ClusterItem voiced = item_1d(10, 0, 1);
  voiced.zero_dim_occupancy = {0};
  ClusterItem unvoiced = item_1d(1, 0, 1);
  unvoiced.occupancy = 0;
  unvoiced.sum = {0};
  unvoiced.sum_squares = {0};
  unvoiced.zero_dim_occupancy = {10};
  ClusteringOptions o;
  o.variance_floor = {1e-6};
  const ContextTree tree = grow_context_tree({voiced, unvoiced}, {{true, false}}, o);
  EXPECT_NEAR(tree.threshold, 1.5 * std::log(20.0), 1e-12);
  EXPECT_NEAR(tree.nodes[0].log_likelihood, -5 * (1 + kLog2Pi) - 20 * std::log(2.0), 1e-9);
  EXPECT_EQ(tree.nodes[0].space_weights, (std::vector<double>{0.5, 0.5}));
  ASSERT_EQ(tree.nodes.size(), 3u);
  EXPECT_NEAR(tree.nodes[0].gain, 20 * std::log(2.0), 1e-9);
  EXPECT_EQ(tree.nodes[1].space_weights, (std::vector<double>{1, 0}));
  EXPECT_EQ(tree.nodes[2].space_weights, (std::vector<double>{0, 1}));
  EXPECT_EQ(tree.nodes[2].variance[0], 1e-6);
  EXPECT_EQ(tree.nodes[2].log_likelihood, 0);
  EXPECT_EQ(tree.nodes[2].total_occupancy, 10);
}

TEST(ContextClustering, RejectsInconsistentInput) {
  const std::vector<ClusterItem> items = {item_1d(10, 0, 1), item_1d(10, 1, 1)};
  ClusteringOptions o;
  o.variance_floor = {1e-6};
  EXPECT_THROW(grow_context_tree(items, {{true}}, o), Error);
  EXPECT_THROW(grow_context_tree({}, {}, o), Error);
  ClusteringOptions no_floor;
  EXPECT_THROW(grow_context_tree(items, {{true, false}}, no_floor), Error);
  std::vector<ClusterItem> negative = items;
  negative[1].occupancy = -1;
  EXPECT_THROW(grow_context_tree(negative, {{true, false}}, o), Error);
  const ContextTree tree = grow_context_tree(items, {{true, false}}, o);
  EXPECT_EQ(tree.nodes.size(), 1u);  // gain 10 log 1.25 = 2.2 is below log 20 = 3.0
  EXPECT_EQ(find_leaf(tree, {}), 0);
  o.mdl_factor = 0;
  const ContextTree split = grow_context_tree(items, {{true, false}}, o);
  ASSERT_EQ(split.nodes.size(), 3u);
  EXPECT_THROW(find_leaf(split, {}), Error);
}

}  // namespace
}  // namespace lasyn
