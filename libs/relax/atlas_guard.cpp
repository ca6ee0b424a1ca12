#include "relax/atlas_guard.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>

#include <Eigen/Geometry>
#include <tbb/parallel_for.h>

#include "warp/damping.h"
#include "warp/warped_padding.h"

namespace lm::relax::detail {
namespace {

// A failing spot keeps a quarter of its displacement a round: a warp map
// has no refined slivers to spare a gentler damping, and on the demo and
// living_room at 512² the error at transitions comes out as with halving
// (0.59x and 0.51x the standard's, against 0.60x and 0.51x) in a quarter
// fewer rounds.
constexpr double kDampingStep = 0.25;

// What a shader reading `shipped` would get wrong: old-UV boxes of the atlas
// around each failure, and one line on the first kind found.
struct Findings {
  std::vector<Eigen::AlignedBox2d> boxes;
  std::string description;
};

// Node indices of a warp (WarpGrid::node_index).
using Nodes = std::vector<std::uint32_t>;

// Sets node n of `w` to displacement d; returns whether that moved it.
bool move_node(warp::WarpGrid& w, std::size_t n, const Eigen::Vector2d& d) {
  if (w.du[n] == d.x() && w.dv[n] == d.y()) return false;
  w.du[n] = d.x();
  w.dv[n] = d.y();
  return true;
}

// The folded cells of a warp that changes in places between calls: only
// the cells around the nodes that moved are tested again.
class FoldedCells {
 public:
  // The folded cells of `w`, row by row, given the nodes that moved since
  // the last call (the first call tests every cell).
  std::vector<std::pair<int, int>> check(const warp::WarpGrid& w, const Nodes& moved) {
    const std::size_t cells = std::size_t(w.width) * std::size_t(w.height);
    if (folded_.empty()) {
      folded_.assign(cells, 0);
      retest_.assign(cells, 1);
    } else {
      mark_cells_around(w, moved);
    }
    tbb::parallel_for(std::size_t(0), cells, [&](std::size_t c) {
      if (retest_[c]) folded_[c] = !warp::is_convex_positive(w, int(c % std::size_t(w.width)), int(c / std::size_t(w.width)));
    });
    std::vector<std::pair<int, int>> out;
    for (std::size_t c = 0; c < cells; ++c)
      if (folded_[c]) out.emplace_back(int(c % std::size_t(w.width)), int(c / std::size_t(w.width)));
    return out;
  }

 private:
  // Marks for a test the cells with a corner in `nodes`, and only those.
  void mark_cells_around(const warp::WarpGrid& w, const Nodes& nodes) {
    std::fill(retest_.begin(), retest_.end(), 0);
    for (const std::uint32_t n : nodes)
      w.for_cells_at_node(n, [&](int i, int j) { retest_[std::size_t(j) * std::size_t(w.width) + std::size_t(i)] = 1; });
  }
  std::vector<char> folded_, retest_;  ///< per cell
};

// One form of the warp a shader may read, checked round after round: its
// folded cells and its padding (warp/warped_padding.h).
class FormCheck {
 public:
  FormCheck(const AtlasLayout& atlas, int cells_x, int cells_y, double slack, std::string name)
      : padding_(atlas.meshes, cells_x, cells_y, {atlas.width, atlas.height, atlas.padding, slack}), name_(std::move(name)) {}

  // Adds what is wrong with `w` to `f`, given the nodes that moved since the last call.
  void add_findings(const warp::WarpGrid& w, const Nodes& moved, Findings& f) {
    const std::vector<std::pair<int, int>> folded = folded_.check(w, moved);
    for (const auto& [i, j] : folded)
      f.boxes.emplace_back(Eigen::Vector2d(double(i) / w.width, double(j) / w.height),
                           Eigen::Vector2d(double(i + 1) / w.width, double(j + 1) / w.height));
    if (!folded.empty() && f.description.empty())
      f.description = std::to_string(folded.size()) + " cells of the " + name_ + " folded, first (" +
                      std::to_string(folded[0].first) + ", " + std::to_string(folded[0].second) + ")";
    const warp::WarpedPaddingReport r = padding_.check(w, moved);
    for (const warp::TooCloseUnderWarp& p : r.too_close) f.boxes.push_back(p.where);
    if (!r.is_valid() && f.description.empty()) f.description = name_ + ": " + r.describe();
  }

 private:
  warp::WarpedPaddingCheck padding_;
  FoldedCells folded_;
  std::string name_;
};

// The float32 warp as it is and the 16-bit warp map a shader may read
// instead, whose nodes move by up to half a step of 1/65535 (its slack).
// The 16-bit form follows the float32 one node by node.
class ShippedCheck {
 public:
  ShippedCheck(const AtlasLayout& atlas, const warp::WarpGrid& shipped)
      : float32_(atlas, shipped.width, shipped.height, check::kPaddingSlack, "warp"),
        unorm16_(atlas, shipped.width, shipped.height,
                 check::kPaddingSlack + double(std::max(atlas.width, atlas.height)) / 65535, "16-bit warp map"),
        unorm16_warp_(warp::unorm16_warp(shipped)) {}

  // What is wrong with `shipped`, whose nodes `moved` moved since the last call.
  Findings findings(const warp::WarpGrid& shipped, const Nodes& moved) {
    Findings f;
    float32_.add_findings(shipped, moved, f);
    Nodes& moved16 = moved16_;
    moved16.clear();
    const std::uint32_t row = std::uint32_t(shipped.width) + 1;
    for (const std::uint32_t n : moved)
      if (move_node(unorm16_warp_, n, warp::unorm16_displacement(shipped, int(n % row), int(n / row)))) moved16.push_back(n);
    unorm16_.add_findings(unorm16_warp_, moved16, f);
    return f;
  }

 private:
  FormCheck float32_, unorm16_;
  warp::WarpGrid unorm16_warp_;
  Nodes moved16_;  ///< reused from call to call
};

// The warp of the pass damped by `damping`, and the warp it ships as
// (shipped_warp), kept up to date at the nodes the damping moves.
class DampedPass {
 public:
  DampedPass(const warp::WarpGrid& free, const AtlasLayout& atlas)
      : free_(free), atlas_(atlas), pass_(free) {
    if (!atlas.previous) return;
    shipped_ = shipped_warp(free, atlas);
    index_previous_nodes();
  }
  const warp::WarpGrid& pass() const { return pass_; }
  const warp::WarpGrid& shipped() const { return atlas_.previous ? shipped_ : pass_; }

  // Moves the nodes damping.moved to their damped place; returns the nodes
  // of the shipped warp that moved.
  Nodes follow(const warp::Damping& damping) {
    Nodes moved;
    const std::uint32_t row = std::uint32_t(free_.width) + 1;
    for (const std::uint32_t n : damping.moved) {
      const Eigen::Vector2d rest = free_.rest(int(n % row), int(n / row));
      if (move_node(pass_, n, warp::float32_displacement(rest, warp::damped_displacement(free_, damping, n))))
        moved.push_back(n);
    }
    return atlas_.previous ? recompose(moved) : moved;
  }

 private:
  // For each cell of the pass, the nodes of atlas.previous that map into it
  // (warp::WarpGrid::cell_at): the shipped nodes a move of its corners moves.
  void index_previous_nodes() {
    const warp::WarpGrid& previous = *atlas_.previous;
    const std::size_t cells = std::size_t(pass_.width) * std::size_t(pass_.height);
    std::vector<std::size_t> cell(previous.du.size());
    cell_offsets_.assign(cells + 1, 0);
    for (int j = 0; j <= previous.height; ++j)
      for (int i = 0; i <= previous.width; ++i) {
        const warp::WarpGrid::CellPoint at = pass_.cell_at(previous.node(i, j));
        const std::size_t n = previous.node_index(i, j);
        cell[n] = std::size_t(at.j) * std::size_t(pass_.width) + std::size_t(at.i);
        ++cell_offsets_[cell[n] + 1];
      }
    for (std::size_t c = 0; c < cells; ++c) cell_offsets_[c + 1] += cell_offsets_[c];
    cell_nodes_.resize(previous.du.size());
    std::vector<std::size_t> next(cell_offsets_.begin(), cell_offsets_.end() - 1);
    for (std::size_t n = 0; n < cell.size(); ++n) cell_nodes_[next[cell[n]]++] = std::uint32_t(n);
  }

  // Composes the shipped nodes again that the pass nodes `moved` reach; returns those that moved.
  Nodes recompose(const Nodes& moved) {
    const warp::WarpGrid& previous = *atlas_.previous;
    std::vector<char> taken(shipped_.du.size(), 0);
    Nodes out;
    const std::uint32_t shipped_row = std::uint32_t(shipped_.width) + 1;
    for (const std::uint32_t n : moved)
      pass_.for_cells_at_node(n, [&](int i, int j) {
        const std::size_t c = std::size_t(j) * std::size_t(pass_.width) + std::size_t(i);
        for (std::size_t k = cell_offsets_[c]; k < cell_offsets_[c + 1]; ++k) {
          const std::uint32_t m = cell_nodes_[k];
          if (taken[m]) continue;
          taken[m] = 1;
          const int mi = int(m % shipped_row), mj = int(m / shipped_row);
          const Eigen::Vector2d d = warp::composed_displacement(previous, pass_, mi, mj);
          if (move_node(shipped_, m, warp::float32_displacement(shipped_.rest(mi, mj), d))) out.push_back(m);
        }
      });
    return out;
  }

  const warp::WarpGrid& free_;
  const AtlasLayout& atlas_;
  warp::WarpGrid pass_;
  warp::WarpGrid shipped_;  ///< with atlas.previous; else the pass is what ships
  std::vector<std::size_t> cell_offsets_;  ///< previous's nodes in pass cell c: cell_nodes_[offsets[c], offsets[c + 1])
  std::vector<std::uint32_t> cell_nodes_;
};

// The old-UV boxes as the gradient's lattice sees them: through
// atlas.previous, where there is one.
std::vector<warp::UvBox> seen_by_pass(const AtlasLayout& atlas, const std::vector<Eigen::AlignedBox2d>& boxes) {
  std::vector<warp::UvBox> seen;
  for (const Eigen::AlignedBox2d& box : boxes) {
    Eigen::AlignedBox2d b;
    for (double s : {0.0, 0.5, 1.0})
      for (double t : {0.0, 0.5, 1.0}) {
        const Eigen::Vector2d p = box.min() + (box.max() - box.min()).cwiseProduct(Eigen::Vector2d(s, t));
        b.extend(atlas.previous ? atlas.previous->map(p) : p);
      }
    seen.push_back({b.min(), b.max()});
  }
  return seen;
}

// Puts the nodes of `L` where `w` has them.
void set_nodes(Lattice& L, const warp::WarpGrid& w) {
  for (int j = 0; j <= L.H; ++j)
    for (int i = 0; i <= L.W; ++i) {
      const Eigen::Vector2d p = w.node(i, j);
      L.x[L.node(i, j)] = L.x0 + p.x() * L.W;
      L.y[L.node(i, j)] = L.y0 + p.y() * L.H;
    }
  update_geometry(L);
}

}  // namespace

warp::WarpGrid lattice_warp(const Lattice& L) {
  warp::WarpGrid w = warp::identity_warp(L.W, L.H);
  for (int j = 0; j <= L.H; ++j)
    for (int i = 0; i <= L.W; ++i) {
      const std::size_t n = L.node(i, j);
      w.du[n] = (L.x[n] - L.x0) / L.W - w.rest(i, j).x();
      w.dv[n] = (L.y[n] - L.y0) / L.H - w.rest(i, j).y();
    }
  return warp::stored_as_float32(w);
}

warp::WarpGrid shipped_warp(const warp::WarpGrid& pass, const AtlasLayout& atlas) {
  return atlas.previous ? warp::stored_as_float32(warp::composed(*atlas.previous, pass)) : pass;
}

AtlasGuard keep_atlas_valid(Lattice& L, const AtlasLayout& atlas, int max_rounds, const Deadline& deadline) {
  AtlasGuard guard;
  const warp::WarpGrid free = lattice_warp(L);
  warp::Damping damping = warp::no_damping(free);
  damping.step = kDampingStep;
  DampedPass damped(free, atlas);
  ShippedCheck shipped(atlas, damped.shipped());
  Nodes moved;  // the first checks measure everything
  for (;; ++guard.rounds) {
    const Findings f = shipped.findings(damped.shipped(), moved);
    if (f.boxes.empty()) break;
    guard.out_of_time = deadline.has_passed();
    if (guard.rounds == max_rounds || guard.out_of_time || !warp::damp_around(damping, free, seen_by_pass(atlas, f.boxes))) {
      guard.kept_previous = true;
      guard.failure = f.description;
      break;
    }
    moved = damped.follow(damping);
  }
  for (std::size_t n = 0; n < damping.kept.size(); ++n) guard.damped_nodes += damping.kept[n] < 1;
  set_nodes(L, guard.kept_previous ? warp::identity_warp(L.W, L.H) : damped.pass());
  return guard;
}

}  // namespace lm::relax::detail
