#pragma once

// Decision-tree context clustering with the minimum description length (MDL) stopping rule, the
// way HTS ties full-context states (HHEd TB with -m; Shinoda and Watanabe, "MDL-based
// context-dependent subword modeling", 2000).
//
// Each item (one state of one full-context model, in one stream, or one duration model) brings
// the sufficient statistics of a single diagonal-covariance Gaussian. A question is a yes-set
// over the items, precomputed by whoever matches questions against labels. The tree grows from
// one root holding every item: each step makes the single best (leaf, question) split of the
// whole tree, and growth stops when no split gains more log-likelihood than one more leaf costs
// in description length.
//
// Log-likelihood of a leaf pooling occupancy G under its ML Gaussian (variance floored per
// dimension, as HHEd floors it before scoring):
//   L = -G/2 * (dims * (1 + log(2 pi)) + sum_j log var_j).
// MSD streams (log F0) add zero-dimensional spaces (unvoiced) next to the Gaussian's space; then
// L gains the space-weight term sum_s G_s log(G_s / G_total), with ML weights G_s / G_total.
//
// MDL threshold (the description length one more leaf adds):
//   mdl_factor * K/2 * log(W),  K = 2*dims + (spaces - 1),  W = total occupancy of the root,
// with K counting means, variances and the free space weights (they sum to one, so an MSD
// stream with S spaces has S - 1 of them; a plain stream has none).

#include <vector>

namespace lasyn {

// Occupancy-weighted statistics of one item. For a plain stream zero_dim_occupancy is empty.
struct ClusterItem {
  double occupancy = 0;                    // occupancy of the Gaussian's space (gamma)
  std::vector<double> sum;                 // sum of gamma * x, one per dimension
  std::vector<double> sum_squares;         // sum of gamma * x^2, one per dimension
  std::vector<double> zero_dim_occupancy;  // MSD: occupancy of each zero-dimensional space
};

struct ClusteringOptions {
  double mdl_factor = 1.0;        // HHEd -m alpha: > 1 gives smaller trees
  double min_leaf_occupancy = 0;  // no child may pool less (all spaces counted), as TB's threshold
  std::vector<double> variance_floor;  // one per dimension, each > 0 (HHEd's vFloor)
  unsigned threads = 0;  // questions are scored in parallel; results do not depend on it
};

// A node of the tree. Internal nodes have question >= 0 and both children; leaves have
// question == -1 and hold their items. Every node carries its pooled Gaussian so that a tree
// cut higher up could still be read.
struct ClusterNode {
  int question = -1;
  int yes = -1;  // child taken when the item answers yes
  int no = -1;
  double gain = 0;                    // internal: log-likelihood gained by this node's split
  std::vector<int> items;             // leaves only, ascending
  double occupancy = 0;               // the Gaussian's space
  double total_occupancy = 0;         // all spaces
  std::vector<double> mean;           // ML mean (0 where occupancy is 0)
  std::vector<double> variance;       // ML variance, floored
  std::vector<double> space_weights;  // MSD only: Gaussian's space first, then zero-dim spaces
  double log_likelihood = 0;          // L above
};

struct ContextTree {
  std::vector<ClusterNode> nodes;  // nodes[0] is the root; children come after their parent
  double threshold = 0;            // the MDL threshold used

  // Leaf node indices, ascending.
  std::vector<int> leaves() const;
};

// Grows the tree. questions[q][i] is true when item i answers yes to question q. A split is made
// only when its gain exceeds the threshold strictly, both children have items and at least
// min_leaf_occupancy. Among equal gains the lowest question index wins, then the lowest leaf.
// Throws Error on inconsistent sizes, negative or non-finite statistics, a missing or
// non-positive variance floor, or a total occupancy of zero.
ContextTree grow_context_tree(const std::vector<ClusterItem>& items,
                              const std::vector<std::vector<bool>>& questions,
                              const ClusteringOptions& options);

// The leaf (node index) an item with these answers (answers[q] for question q) reaches. Throws
// Error when answers is too short for a question the tree asks.
int find_leaf(const ContextTree& tree, const std::vector<bool>& answers);

}  // namespace lasyn
