// The corridor table and the Banker's-style safety model of the Corridor Planner
// (mrpp/planners/corridor.hpp).

#include <algorithm>

#include "mrpp/planners/corridor.hpp"

namespace mrpp::planners {

CorridorTable::CorridorTable(const map::Map& m, bool share_dead_ends) : map_(&m) {
  const auto& cs = m.corridors();
  corridor_.assign(m.node_count(), -1);
  index_.assign(m.node_count(), -1);
  exclusive_.assign(cs.size(), 0);
  shared_.assign(cs.size(), 0);
  mouth_.assign(cs.size(), kNoNode);
  label_.resize(cs.size());
  for (std::size_t c = 0; c < cs.size(); ++c) {
    const map::Corridor& k = cs[c];
    for (std::size_t i = 0; i < k.nodes.size(); ++i) {
      corridor_[k.nodes[i]] = static_cast<int>(c);
      index_[k.nodes[i]] = static_cast<int>(i);
    }
    const bool dead_a = k.dead_at_a(), dead_b = k.dead_at_b();
    // Dead ends (entered and left by the same end) and loops off one node cannot be shared by
    // robots going different ways, and "the same way" has no meaning there: one robot at a time.
    exclusive_[c] = dead_a || dead_b || k.end_a == k.end_b;
    shared_[c] = share_dead_ends && k.dead_end_row();
    // A loop off one node is entered and left there too.
    mouth_[c] = k.end_a == k.end_b ? k.end_a : k.mouth();
    label_[c] = m.node(k.nodes.front()).name + ".." + m.node(k.nodes.back()).name;
  }
}

int CorridorTable::position(int c, NodeId v) const {
  if (corridor_of(v) == c) return index_[v] + 1;
  const map::Corridor& k = map_->corridors()[static_cast<std::size_t>(c)];
  if (v == k.end_a) return 0;
  if (v == k.end_b) return static_cast<int>(k.nodes.size()) + 1;
  return -1;
}

int CorridorTable::step_direction(int c, NodeId u, NodeId v) const {
  if (c < 0 || exclusive(c)) return 0;
  if (corridor_of(u) != c && corridor_of(v) != c) return 0;
  const int pu = position(c, u), pv = position(c, v);
  if (pu < 0 || pv < 0 || (pv - pu != 1 && pu - pv != 1)) return 0;
  return pv > pu ? 1 : -1;
}

int CorridorTable::way_direction(int c, std::span<const NodeId> way) const {
  for (std::size_t k = 0; k + 1 < way.size(); ++k) {
    if (const int d = step_direction(c, way[k], way[k + 1]); d != 0) return d;
  }
  return 0;
}

// ---- the safety model -------------------------------------------------------------------------

void CorridorSafety::reset(const CorridorTable& table, std::size_t robots) {
  table_ = &table;
  claim_.assign(robots, {});
  grants_.assign(robots, {});
  grant_dir_.assign(robots, {});
  holders_.assign(table.size(), {});
  standing_.assign(table.map() ? table.map()->node_count() : 0, kNoRobot);
  cover_.assign(standing_.size(), 0);
  colour_.assign(robots, 0);
  edges_.assign(robots, {});
  visited_.clear();
}

void CorridorSafety::set_claim(RobotId r, std::span<const NodeId> claim) {
  std::vector<NodeId>& mine = claim_[r];
  if (!mine.empty() && standing_[mine.front()] == r) standing_[mine.front()] = kNoRobot;
  for (std::size_t k = 1; k < mine.size(); ++k) --cover_[mine[k]];
  mine.assign(claim.begin(), claim.end());
  if (!claim.empty()) standing_[claim.front()] = r;
  for (std::size_t k = 1; k < mine.size(); ++k) ++cover_[mine[k]];
}

void CorridorSafety::grant(RobotId r, int corridor, int direction) {
  if (holds(r, corridor)) return;
  grants_[r].push_back(corridor);
  grant_dir_[r].push_back(direction);
  holders_[static_cast<std::size_t>(corridor)].push_back(r);
}

void CorridorSafety::release(RobotId r, int corridor) {
  auto& g = grants_[r];
  auto it = std::find(g.begin(), g.end(), corridor);
  if (it == g.end()) return;
  const auto i = it - g.begin();
  g.erase(it);
  grant_dir_[r].erase(grant_dir_[r].begin() + i);
  auto& h = holders_[static_cast<std::size_t>(corridor)];
  h.erase(std::find(h.begin(), h.end(), r));
}

bool CorridorSafety::holds(RobotId r, int corridor) const {
  return std::find(grants_[r].begin(), grants_[r].end(), corridor) != grants_[r].end();
}

int CorridorSafety::direction(RobotId r, int corridor) const {
  auto it = std::find(grants_[r].begin(), grants_[r].end(), corridor);
  return it == grants_[r].end() ? 0
                                : grant_dir_[r][static_cast<std::size_t>(it - grants_[r].begin())];
}

bool CorridorSafety::compatible(RobotId r, int corridor, int dir) const {
  if (table_->shared(corridor)) return true;
  for (RobotId j : holders_[static_cast<std::size_t>(corridor)]) {
    if (j == r) continue;
    if (table_->exclusive(corridor) || dir == 0 || direction(j, corridor) != dir) return false;
  }
  return true;
}

void CorridorSafety::waits_for(RobotId r, std::vector<RobotId>& out) const {
  out.clear();
  const std::vector<NodeId>& claim = claim_[r];
  // A robot at the end of its claim needs nothing more: it waits for nobody (as a finished
  // process in the Banker's algorithm), even where it stands in a corridor others hold.
  if (claim.size() < 2) return;
  for (std::size_t k = 1; k < claim.size(); ++k) {
    const RobotId j = standing_[claim[k]];
    if (j != kNoRobot && j != r) out.push_back(j);
  }
  // Corridors along the claim, each with the direction the claim first takes through it.
  int previous = -1;
  for (std::size_t k = 0; k < claim.size(); ++k) {
    const int c = table_->corridor_of(claim[k]);
    if (c < 0 || c == previous) {
      previous = c;
      continue;
    }
    previous = c;
    if (table_->shared(c)) continue;
    int dir = 0;
    if (k > 0) dir = table_->step_direction(c, claim[k - 1], claim[k]);
    if (dir == 0 && k + 1 < claim.size()) dir = table_->step_direction(c, claim[k], claim[k + 1]);
    for (RobotId j : holders_[static_cast<std::size_t>(c)]) {
      if (j == r) continue;
      const int dj = direction(j, c);
      if (table_->exclusive(c) || dir == 0 || dj == 0 || dj != dir) out.push_back(j);
    }
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
}

bool CorridorSafety::completable(RobotId r) {
  // Depth-first search of the wait-for relation: a robot reached again while still on the search
  // path closes a cycle. Colours: 0 unseen, 1 on the path, 2 finished (completable).
  bool ok = true;
  stack_.clear();
  auto enter = [&](RobotId x) {
    colour_[x] = 1;
    visited_.push_back(x);
    waits_for(x, edges_[x]);
    stack_.emplace_back(x, 0);
  };
  enter(r);
  while (!stack_.empty() && ok) {
    auto& [x, i] = stack_.back();
    if (i == edges_[x].size()) {
      colour_[x] = 2;
      stack_.pop_back();
      continue;
    }
    const RobotId y = edges_[x][i++];
    if (colour_[y] == 1) {
      ok = false;
    } else if (colour_[y] == 0) {
      enter(y);
    }
  }
  for (RobotId x : visited_) colour_[x] = 0;
  visited_.clear();
  return ok;
}

bool CorridorSafety::on_claim_of_other(RobotId self, NodeId v) const {
  const auto& c = claim_[self];
  const auto own = c.size() > 1 ? std::count(c.begin() + 1, c.end(), v) : 0;
  return cover_[v] > own;
}

bool CorridorSafety::safe() {
  for (RobotId r = 0; r < claim_.size(); ++r) {
    if (!completable(r)) return false;
  }
  return true;
}

}  // namespace mrpp::planners
