// Who hears whom. A topology gives every receiving agent K neighbour slots, each holding a
// sender's index or -1 (an empty slot, masked out), so messages batch as [agents, K, size] arrays
// whatever the graph. Agents are in the env's global order.
//
//   chain_topology(n, hops)   i hears every j with 0 < |i - j| <= hops, ascending (CACC's line
//                             graph is hops = 1; the end vehicles have one empty slot), K = 2*hops
//   all_to_all_topology(n)    i hears every other agent, ascending, K = n - 1
//   adjacency_topology(lists) i hears lists[i] in the order given, K = the longest list
//   parse_adjacency(text, n)  the lists written as text: receivers in order separated by ';', each
//                             the comma-separated agents it hears ("1; 0,2; 1" is a chain of 3;
//                             an empty entry hears no one)
//   hop_distances(t)          the fewest hops between every two agents, an edge either way
//   range_limited_senders()   recomputed each step from positions: the K nearest agents within
//                             `range` (Euclidean), nearest first, ties by index
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace covey::comm {

struct Topology {
  int agents = 0;
  int slots = 0;                 // K
  std::vector<int32_t> senders;  // [agents * slots], -1 = empty

  int32_t sender(int receiver, int slot) const { return senders[receiver * slots + slot]; }
};

Topology chain_topology(int agents, int hops);
Topology all_to_all_topology(int agents);
// InputError if a list names an agent out of range, the receiver itself, or one agent twice.
Topology adjacency_topology(const std::vector<std::vector<int>>& neighbours);
// InputError, naming `field` and the text, if it is not `agents` lists of integers or a list
// breaks adjacency_topology's rules.
Topology parse_adjacency(const std::string& text, int agents, const std::string& field);

// d[i * agents + j]: the fewest edges on a path between i and j, each edge "i hears j" taken in
// both directions (what one agent hears, it could tell); kUnreachable where no path joins them.
inline constexpr int kUnreachable = -1;
std::vector<int> hop_distances(const Topology& t);

// positions: [agents, dim]; writes senders [agents, slots]. `scratch` is reused between calls, so
// a step allocates nothing once it has grown.
void range_limited_senders(const float* positions, int agents, int dim, double range, int slots, int32_t* senders,
                           std::vector<std::pair<double, int>>& scratch);

}  // namespace covey::comm
