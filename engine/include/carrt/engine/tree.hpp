#pragma once
// The dual tree of CARRT*, as one structure-of-arrays arena.
#include <array>
#include <cstdint>
#include <limits>
#include <vector>

namespace carrt {

inline constexpr std::uint32_t kNoVertex = std::numeric_limits<std::uint32_t>::max();

/// Vertices of T_e indexed by uint32_t; T is the subset flagged `in_t`.
/// Because E is a subset of E_e and every vertex has one parent, a vertex's
/// parent is the same in both trees, so one parent array serves both and T is
/// closed under taking parents (Update_Tree keeps it so). Children are an
/// intrusive singly linked list (first_child / next_sibling). Costs only
/// decrease (rewiring needs a strict improvement), so no rewire can create a
/// cycle. Threading: one writer at a time, and readers only while nobody
/// writes (parallel growth reads it from all workers between commits).
template <int D>
struct TreeArena {
  using State = std::array<double, D>;

  std::vector<State> pos;
  std::vector<std::uint32_t> parent;
  std::vector<double> cost;       // cost-to-come from the root
  std::vector<double> edge_cost;  // cost of the edge parent -> v
  std::vector<std::uint32_t> first_child;
  std::vector<std::uint32_t> next_sibling;
  std::vector<std::uint8_t> in_t;
  std::vector<std::uint8_t> in_goal;

  std::uint32_t size() const { return static_cast<std::uint32_t>(pos.size()); }
  /// Heap bytes held (capacities, not sizes): what destroying the arena frees.
  std::size_t bytes() const {
    return pos.capacity() * sizeof(State) +
           (parent.capacity() + first_child.capacity() + next_sibling.capacity() +
            stack_.capacity()) *
               sizeof(std::uint32_t) +
           (cost.capacity() + edge_cost.capacity()) * sizeof(double) + in_t.capacity() +
           in_goal.capacity();
  }

  std::uint32_t add(const State& p, std::uint32_t par, double edge, bool t, bool goal) {
    const auto v = size();
    pos.push_back(p);
    parent.push_back(par);
    edge_cost.push_back(edge);
    cost.push_back(par == kNoVertex ? edge : cost[par] + edge);
    first_child.push_back(kNoVertex);
    next_sibling.push_back(kNoVertex);
    in_t.push_back(t ? 1 : 0);
    in_goal.push_back(goal ? 1 : 0);
    if (par != kNoVertex) link(par, v);
    return v;
  }

  /// Moves v under new_parent with the given edge cost and refreshes the cost
  /// of v's whole subtree; visit(u) is called for every vertex whose cost changed.
  template <class Visit>
  void reparent(std::uint32_t v, std::uint32_t new_parent, double edge, Visit&& visit) {
    unlink(parent[v], v);
    parent[v] = new_parent;
    edge_cost[v] = edge;
    link(new_parent, v);
    cost[v] = cost[new_parent] + edge;
    visit(v);
    stack_.clear();
    for (auto c = first_child[v]; c != kNoVertex; c = next_sibling[c]) stack_.push_back(c);
    while (!stack_.empty()) {
      const auto u = stack_.back();
      stack_.pop_back();
      cost[u] = cost[parent[u]] + edge_cost[u];
      visit(u);
      for (auto c = first_child[u]; c != kNoVertex; c = next_sibling[c]) stack_.push_back(c);
    }
  }

 private:
  void link(std::uint32_t par, std::uint32_t v) {
    next_sibling[v] = first_child[par];
    first_child[par] = v;
  }
  void unlink(std::uint32_t par, std::uint32_t v) {
    auto* slot = &first_child[par];
    while (*slot != v) slot = &next_sibling[*slot];
    *slot = next_sibling[v];
    next_sibling[v] = kNoVertex;
  }
  std::vector<std::uint32_t> stack_;
};

}  // namespace carrt
