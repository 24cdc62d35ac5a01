#include "covey/comm/topology.h"

#include <algorithm>
#include <charconv>
#include <string>
#include <utility>

#include "covey/core/error.h"

namespace covey::comm {

Topology chain_topology(int agents, int hops) {
  Topology t{agents, 2 * hops, std::vector<int32_t>(static_cast<size_t>(agents) * 2 * hops, -1)};
  for (int i = 0; i < agents; ++i) {
    int k = 0;
    for (int j = std::max(0, i - hops); j <= std::min(agents - 1, i + hops); ++j) {
      if (j != i) t.senders[i * t.slots + k++] = j;
    }
  }
  return t;
}

std::vector<int> hop_distances(const Topology& t) {
  const size_t n = static_cast<size_t>(t.agents);
  std::vector<std::vector<int>> linked(n);
  for (int i = 0; i < t.agents; ++i) {
    for (int k = 0; k < t.slots; ++k) {
      const int j = t.sender(i, k);
      if (j < 0) continue;
      linked[static_cast<size_t>(i)].push_back(j);
      linked[static_cast<size_t>(j)].push_back(i);
    }
  }
  std::vector<int> d(n * n, kUnreachable), queue;
  for (size_t from = 0; from < n; ++from) {
    int* row = &d[from * n];
    row[from] = 0;
    queue.assign(1, static_cast<int>(from));
    for (size_t q = 0; q < queue.size(); ++q) {
      const int at = queue[q];
      for (int next : linked[static_cast<size_t>(at)]) {
        if (row[next] != kUnreachable) continue;
        row[next] = row[at] + 1;
        queue.push_back(next);
      }
    }
  }
  return d;
}

Topology all_to_all_topology(int agents) {
  Topology t{agents, agents - 1, std::vector<int32_t>(static_cast<size_t>(agents) * (agents - 1), -1)};
  for (int i = 0; i < agents; ++i) {
    int k = 0;
    for (int j = 0; j < agents; ++j) {
      if (j != i) t.senders[i * t.slots + k++] = j;
    }
  }
  return t;
}

Topology adjacency_topology(const std::vector<std::vector<int>>& neighbours) {
  const int agents = static_cast<int>(neighbours.size());
  size_t longest = 0;
  for (const auto& list : neighbours) longest = std::max(longest, list.size());
  Topology t{agents, static_cast<int>(longest), std::vector<int32_t>(agents * longest, -1)};
  for (int i = 0; i < agents; ++i) {
    std::vector<int> seen;
    for (size_t k = 0; k < neighbours[i].size(); ++k) {
      const int j = neighbours[i][k];
      const std::string at = "adjacency[" + std::to_string(i) + "][" + std::to_string(k) + "]";
      if (j < 0 || j >= agents) throw InputError(at + " is " + std::to_string(j) + ", not an agent index in [0, " + std::to_string(agents) + ")");
      if (j == i) throw InputError(at + " is the receiver itself");
      if (std::find(seen.begin(), seen.end(), j) != seen.end()) throw InputError(at + " repeats agent " + std::to_string(j));
      seen.push_back(j);
      t.senders[i * t.slots + k] = j;
    }
  }
  return t;
}

namespace {

std::string trimmed(const std::string& s) {
  const auto first = s.find_first_not_of(" \t");
  if (first == std::string::npos) return "";
  return s.substr(first, s.find_last_not_of(" \t") - first + 1);
}

std::vector<std::string> split(const std::string& s, char separator) {
  std::vector<std::string> parts;
  size_t start = 0;
  for (size_t at; (at = s.find(separator, start)) != std::string::npos; start = at + 1) {
    parts.push_back(s.substr(start, at - start));
  }
  parts.push_back(s.substr(start));
  return parts;
}

}  // namespace

Topology parse_adjacency(const std::string& text, int agents, const std::string& field) {
  const std::string where = field + "=\"" + text + "\"";
  const std::vector<std::string> lists = split(text, ';');
  if (static_cast<int>(lists.size()) != agents) {
    throw InputError(where + ": gives " + std::to_string(lists.size()) + " neighbour lists separated by ';', the env has " +
                     std::to_string(agents) + " agents (\"1; 0,2; 1\" is a chain of 3)");
  }
  std::vector<std::vector<int>> neighbours(agents);
  for (int i = 0; i < agents; ++i) {
    const std::string list = trimmed(lists[i]);
    if (list.empty()) continue;
    for (const std::string& item : split(list, ',')) {
      const std::string number = trimmed(item);
      int j = 0;
      const auto [end, error] = std::from_chars(number.data(), number.data() + number.size(), j);
      if (number.empty() || error != std::errc() || end != number.data() + number.size()) {
        throw InputError(where + ": agent " + std::to_string(i) + "'s list has '" + number + "', not an agent index");
      }
      neighbours[i].push_back(j);
    }
  }
  try {
    return adjacency_topology(neighbours);
  } catch (const InputError& e) {
    throw InputError(where + ": " + e.what());
  }
}

void range_limited_senders(const float* positions, int agents, int dim, double range, int slots, int32_t* senders,
                           std::vector<std::pair<double, int>>& near) {
  for (int i = 0; i < agents; ++i) {
    near.clear();
    for (int j = 0; j < agents; ++j) {
      if (j == i) continue;
      double d2 = 0;
      for (int k = 0; k < dim; ++k) {
        const double d = static_cast<double>(positions[j * dim + k]) - positions[i * dim + k];
        d2 += d * d;
      }
      if (d2 <= range * range) near.emplace_back(d2, j);
    }
    std::sort(near.begin(), near.end());
    for (int k = 0; k < slots; ++k) senders[i * slots + k] = k < static_cast<int>(near.size()) ? near[k].second : -1;
  }
}

}  // namespace covey::comm
