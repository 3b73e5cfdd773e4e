// rheodem/neighbor/verlet_list.hpp — half Verlet list (each pair once, i < j) with a skin,
// built from a cell grid, rebuilt on a maximum-displacement criterion.
//
// Each entry stores the partner j and the periodic image of j it refers to, so the force loop
// computes r_ij = x_i − (x_j + shift(image)) with no branches and no minimum-image search. The
// list is CSR: the partners of i are partner[offsets[i] .. offsets[i+1]). Listed pairs are those
// with |r_ij| < a_i + a_j + reach + skin at build time (reach: how far beyond contact the law acts).
// Along a periodic axis narrower than two cutoffs a partner can be within the cutoff through two
// images: the list then holds one entry per image (the nearest and its neighbour along that axis),
// each with its own contact record.
//
// Rebuild criterion: a pair not listed (|r0| ≥ a_i + a_j + skin) can touch only after the two
// particles have moved by a total of `skin` relative to each other. Each particle's displacement
// since the build is measured with the box's affine motion removed (Lees–Edwards: Δγ (y0 − y_c) x̂
// of the shear, and the y-scaling of a pressure-controlled height), and the affine deformation of
// the pair vector itself adds at most Δγ |r0| (and |f − 1| |r0|); so we rebuild when
// 2 max|d_i| + (deformation) · cutoff_max > skin. The boundary supplies both terms.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "rheodem/boundary/image.hpp"
#include "rheodem/core/error.hpp"
#include "rheodem/core/parallel.hpp"
#include "rheodem/core/particles.hpp"
#include "rheodem/neighbor/cell_grid.hpp"

namespace rheodem::neighbor {

class verlet_list {
public:
  double skin = 0.3;  // in units of length (particle diameters)
  /// How far beyond contact the law interacts (contact/law.hpp, range()): listed pairs are those
  /// within a_i + a_j + reach + skin. Set by the simulation from its law; 0 for contact-only laws.
  double reach = 0;
  /// Largest |image| along an axis that a listed pair may have (the force loop tabulates the
  /// shifts of images −2..2; wrapped positions never need more than ±1, ±2 along a sheared x).
  static constexpr int max_image = 2;

  std::vector<std::uint32_t> offsets;  // size n+1
  std::vector<std::uint32_t> partner;
  std::vector<pair_image> image;
  cell_grid grid;
  std::size_t builds = 0;
  /// The part of the box the grid covers (cell_grid.hpp): none, the whole box, on one process; a
  /// distributed domain sets it to its rank's share before each build. The list is the same
  /// either way; the grid's size is not.
  list_window window;

  std::size_t size() const noexcept { return partner.size(); }
  std::size_t particle_count() const noexcept { return offsets.empty() ? 0 : offsets.size() - 1; }

  double cutoff_max(const particles& p) const { return 2 * p.max_radius() + reach + skin; }

  /// The spatial sort (neighbours close in memory): bins the wrapped particles and writes into
  /// `order` the particle indices cell by cell (a counting sort by cell). Returns false where that
  /// order is the present one (nothing to permute).
  template <class Boundary>
  bool spatial_order(const particles& p, const Boundary& b, std::vector<std::uint32_t>& order) {
    bin(p, b);
    order.assign(grid.items.begin(), grid.items.end());
    for (std::size_t k = 0; k < order.size(); ++k)
      if (order[k] != k) return true;
    return false;
  }

  /// Lay out the grid and bin the (already wrapped) particles; also used for spatial sorting.
  template <class Boundary>
  void bin(const particles& p, const Boundary& b) {
    const double rc = cutoff_max(p);
    vec3 lo = b.lo, hi = b.hi;
    std::array<bool, 3> periodic = Boundary::periodic;
    double cell = rc;
    if (window.any()) {
      check_window(b);
      for (int a = 0; a < 3; ++a)
        if (window.active[a]) lo[a] = window.lo[a], hi[a] = window.hi[a], periodic[a] = false;
      // (cells a hair wider than the cutoff: a binned image is shifted by a box length, and its
      // rounding must not move a pair at the cutoff two cells apart)
      cell = rc * (1 + 1e-9);
    }
    grid.layout(lo, hi, periodic, cell);
    if constexpr (Boundary::tilted_images)
      if (grid.n[1] == 1 && !window.active[1]) grid.collapse(0, hi);
    // Narrow periodic axes (< 2 cutoffs): a partner may be listed through two images along them.
    any_narrow_ = false;
    for (int a = 0; a < 3; ++a) {
      narrow_[a] = Boundary::periodic[a] && b.length()[a] < 2 * rc;
      any_narrow_ = any_narrow_ || narrow_[a];
    }
    if constexpr (Boundary::tilted_images)
      if (narrow_[0])
        throw configuration_error(
            "a box with sliding (Lees-Edwards) images must be at least 2 neighbour cutoffs long along x: "
            "the second image of a partner along the sliding rows is not searched");
    // The minimum image by a multiplication with 1/L instead of a division (for_each_neighbour),
    // where that provably lists the same pairs with the same images. q = r/L and r·(1/L) differ by
    // a few ulps (|q| < 2.5: under 1e-15), so their rounded images differ only at a tie, q within
    // 1e-15 of a half-integer: then |r_a| is within ~1e-15 (|x| + L)/L relative of L/2 for either
    // image. Along a periodic axis that is not narrow, L ≥ 2 cutoffs: such a pair is never listed,
    // provided L/2 exceeds every cutoff by more than the rounding. So the reciprocal is used only
    // where each periodic, non-narrow axis has L ≥ 2 cutoffs (1 + 1e-6) and coordinates (and the
    // tilt) below 1e6 L; otherwise (a box exactly two cutoffs long, say) the division stays.
    // Narrow boxes list several images through narrow_images(), which divides as before.
    const vec3 L = b.length();
    double coord = 0;
    if constexpr (Boundary::tilted_images) coord = std::abs(b.tilt_xy());
    reciprocal_ = !any_narrow_;
    for (int a = 0; a < 3; ++a) {
      inv_length_[a] = 1.0 / L[a];
      if (!Boundary::periodic[a]) continue;
      const double x = std::max({std::abs(b.lo[a]), std::abs(b.hi[a]), coord});
      reciprocal_ = reciprocal_ && L[a] >= 2 * rc * (1 + 1e-6) && x <= 1e6 * L[a];
    }
    if (!window.any()) {
      grid.bin(p.position);
      return;
    }
    bin_position_.resize(p.size());
    for (std::size_t i = 0; i < p.size(); ++i) bin_position_[i] = image_in_window(b, p.position[i]);
    grid.bin(bin_position_);
  }

  /// Build from the current (wrapped, binned) positions. One pass over the particles: each thread
  /// lists a static block of i into its own buffers, which are then concatenated in thread
  /// order, so the list is identical for any thread count.
  template <class Boundary>
  void build(const particles& p, const Boundary& b, double time) {
    bin(p, b);
    // Rows of owned particles only: a ghost (index ≥ n_owned, parallel/slab_domain.hpp) is listed
    // as the partner j > i of an owned i, never as an i, so no pair of two ghosts is listed.
    const std::size_t n = p.size(), n_rows = p.n_owned();
    offsets.assign(n + 1, 0);
    const int nt = std::max(1, std::min(parallel::max_threads(), static_cast<int>(n / 512)));
    if (thread_partner_.size() < std::size_t(nt)) {
      thread_partner_.resize(nt);
      thread_image_.resize(nt);
    }
    std::vector<char> far_image(nt, 0);  // an image beyond ±2 boxes: positions were not wrapped
#pragma omp parallel num_threads(nt)
    {
      const int t = parallel::thread_id(), T = parallel::num_threads();
      const std::size_t i_begin = n_rows * t / T, i_end = n_rows * (t + 1) / T;
      // The buffers move to the thread's own stack for the loop (their capacity with them): the
      // vector objects of neighbouring threads share a cache line, and a push_back on one would
      // pull that line from the other core every time (measured: 1.14× instead of ≈ 1.9× on two
      // threads).
      std::vector<std::uint32_t> P = std::move(thread_partner_[t]);
      std::vector<pair_image> I = std::move(thread_image_[t]);
      P.clear();
      I.clear();
      for (std::size_t i = i_begin; i < i_end; ++i) {
        const std::size_t first = P.size();
        for_each_neighbour(p, b, i, [&](std::uint32_t j, pair_image s) {
          P.push_back(j);
          I.push_back(s);
          if (std::abs(s.sx) > max_image || std::abs(s.sy) > max_image || std::abs(s.sz) > max_image) far_image[t] = 1;
        });
        // Sort i's partners by index: a fixed order makes the force sums reproducible and walks
        // memory forward.
        sort_range(P.data() + first, I.data() + first, P.size() - first);
        offsets[i + 1] = static_cast<std::uint32_t>(P.size() - first);
      }
      thread_partner_[t] = std::move(P);
      thread_image_[t] = std::move(I);
    }
    if (std::find(far_image.begin(), far_image.end(), 1) != far_image.end())
      throw configuration_error("neighbour build: a listed pair is more than 2 box lengths apart "
                                "(positions must be wrapped into the box before the build)");
    for (std::size_t i = 0; i < n; ++i) offsets[i + 1] += offsets[i];
    partner.resize(offsets[n]);
    image.resize(offsets[n]);
#pragma omp parallel num_threads(nt)
    {
      const int t = parallel::thread_id(), T = parallel::num_threads();
      const std::size_t i_begin = n_rows * t / T;
      std::copy(thread_partner_[t].begin(), thread_partner_[t].end(), partner.begin() + offsets[i_begin]);
      std::copy(thread_image_[t].begin(), thread_image_[t].end(), image.begin() + offsets[i_begin]);
    }
    x_build_ = p.position;
    time_build_ = time;
    cutoff_ = cutoff_max(p);
    ++builds;
  }

  /// Whether a partner can be listed through two images (a periodic axis narrower than 2 cutoffs).
  bool lists_several_images() const noexcept { return any_narrow_; }

  /// What the rebuild criterion compares against (checkpoints save and restore it with the list).
  struct build_state {
    std::vector<vec3> positions;  // particle positions at the last build
    double time = 0;              // simulation time of the last build
    double cutoff = 0;            // largest pair cutoff a_i + a_j + reach + skin at the last build
  };
  build_state state() const { return {x_build_, time_build_, cutoff_}; }
  /// Restore a saved build state (the lists offsets/partner/image are public and restored directly).
  void restore(build_state s) {
    x_build_ = std::move(s.positions);
    time_build_ = s.time;
    cutoff_ = s.cutoff;
  }
  const std::vector<vec3>& build_positions() const noexcept { return x_build_; }
  double build_time() const noexcept { return time_build_; }

  /// True once some unlisted pair could have come into contact (see the header comment). The
  /// boundary gives the affine map since the last rebuild (its on_rebuild() recorded the
  /// reference): the displacement it alone would cause, which is removed from the particles',
  /// and the change of a pair vector it causes, which is added (shear, a changing box height).
  template <class Boundary>
  bool needs_rebuild(const particles& p, const Boundary& b, double /*time*/) const {
    if (x_build_.size() != p.size()) return true;
    double dmax2 = 0;
    const std::size_t n = p.size();
#pragma omp parallel for reduction(max : dmax2) schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      vec3 d = p.position[i] - x_build_[i];
      d -= b.affine_displacement(x_build_[i]);  // (zero, and folded away, for a rigid box)
      dmax2 = std::max(dmax2, norm2(d));
    }
    return 2 * std::sqrt(dmax2) + b.pair_deformation(cutoff_) > skin;
  }

  /// Visit every j > i within a_i + a_j + skin of i (any image), with the image of j (after bin()
  /// or build() with the same box).
  template <class Boundary, class F>
  void for_each_neighbour(const particles& p, const Boundary& b, std::size_t i, F&& f) const {
    neighbours(p, b, i, f);
  }

private:
  /// for_each_neighbour. The choice of r·(1/L) or r/L (see bin()) is a run-time flag, not a
  /// second instantiation of the search: it is taken the same way for every candidate, and the
  /// search is compiled once per boundary instead of twice in every TU that builds a list.
  template <class Boundary, class F>
  void neighbours(const particles& p, const Boundary& b, std::size_t i, F& f) const {
    const vec3 L = b.length();
    // r_a / L_a, or r_a · (1/L_a) where that gives the same image
    const bool reciprocal = reciprocal_;
    const auto quotient = [&](double r, int a) { return reciprocal ? r * inv_length_[a] : r / L[a]; };
    const vec3 xi = p.position[i];
    const double ai = p.radius[i];
    const vec3 xc = window.any() ? bin_position_[i] : xi;  // where i is binned
    const int ci[3] = {grid.index_along(0, xc.x), grid.index_along(1, xc.y), grid.index_along(2, xc.z)};
    // The grid wraps around along the periodic axes without a window (a window's cells do not).
    const bool wrap[3] = {Boundary::periodic[0] && !window.active[0], Boundary::periodic[1] && !window.active[1],
                          Boundary::periodic[2] && !window.active[2]};
    for (int dz = -1; dz <= 1; ++dz) {
      int cz = ci[2] + dz, sz_row = 0;
      if (!wrap_cell(2, cz, sz_row, wrap[2])) continue;
      if (grid.n[2] == 1 && dz != 0) continue;
      for (int dy = -1; dy <= 1; ++dy) {
        int cy = ci[1] + dy, sy_row = 0;
        if (!wrap_cell(1, cy, sy_row, wrap[1])) continue;
        if (grid.n[1] == 1 && dy != 0) continue;
        // Tilted images (Lees–Edwards): the y-image row slides by sy·tilt_xy in x; search around
        // the cell of the point that slides onto x_i.
        int cx0 = ci[0];
        if constexpr (Boundary::tilted_images) {
          if (sy_row != 0) {
            // j' = x_j + sy·tilt ≈ x_i, so x_j ≈ x_i − sy·tilt.
            double xs = xi.x - sy_row * b.tilt_xy();
            xs -= L.x * std::floor((xs - b.lo.x) / L.x);
            cx0 = grid.index_along(0, xs);
          }
        }
        for (int dx = -1; dx <= 1; ++dx) {
          int cx = cx0 + dx, sx_row = 0;
          if (!wrap_cell(0, cx, sx_row, wrap[0])) continue;
          if (grid.n[0] == 1 && dx != 0) continue;
          const auto c = grid.linear(cx, cy, cz);
          // The items of a cell are in increasing index order (stable counting sort), so scanning
          // backwards we can stop at the first j ≤ i: half the candidates are never looked at.
          for (std::uint32_t q = grid.start[c + 1]; q-- > grid.start[c];) {
            const std::uint32_t j = grid.items[q];
            if (j <= i) break;
            const double rc = ai + p.radius[j] + reach + skin;
            if (any_narrow_) {
              narrow_images(b, xi, p.position[j], rc, [&](pair_image s) { f(j, s); });
              continue;
            }
            // Minimum image, the y-row's tilt included.
            pair_image s{};
            vec3 r = xi - p.position[j];
            if (Boundary::periodic[2]) { s.sz = nearest_image(quotient(r.z, 2)); }
            if (Boundary::periodic[1]) { s.sy = nearest_image(quotient(r.y, 1)); }
            if constexpr (Boundary::tilted_images) r.x -= s.sy * b.tilt_xy();
            if (Boundary::periodic[0]) { s.sx = nearest_image(quotient(r.x, 0)); }
            r = xi - (p.position[j] + b.image_shift(s));
            if (norm2(r) < rc * rc) f(j, s);
          }
        }
      }
    }
  }

  /// The image of x inside the window along its axes (a periodic axis's window is at most a box
  /// length wide, so there is one), and wrapped into the box along a periodic axis without one. A
  /// sliding Lees-Edwards row takes its x-offset along: the point is where the particle's image
  /// lies, which is what the cells must see.
  template <class Boundary>
  vec3 image_in_window(const Boundary& b, vec3 x) const noexcept {
    const vec3 L = b.length();
    for (int a : {2, 1, 0}) {
      if (!Boundary::periodic[a]) continue;
      const double from = window.active[a] ? window.lo[a] : b.lo[a];
      const double s = -std::floor((x[a] - from) / L[a]);
      if (s == 0) continue;
      x[a] += s * L[a];
      if constexpr (Boundary::tilted_images)
        if (a == 1) x.x += s * b.tilt_xy();
    }
    return x;
  }
  /// What a window must satisfy (parallel::grid_domain::list_window gives one that does).
  template <class Boundary>
  void check_window(const Boundary& b) const {
    const vec3 L = b.length();
    for (int a = 0; a < 3; ++a)
      if (window.active[a] && (!(window.hi[a] > window.lo[a]) || (Boundary::periodic[a] && window.hi[a] - window.lo[a] > L[a])))
        throw configuration_error("neighbour list window along " + std::string(1, "xyz"[a]) +
                                  ": it must be a non-empty interval, no wider than the box along a periodic axis");
    if constexpr (Boundary::tilted_images)
      if (window.active[0] && !window.active[1])
        throw configuration_error("neighbour list window along x in a box with sliding (Lees-Edwards) images: "
                                  "needs a window along y too (a sliding row's x-offset would leave the window)");
  }

  /// Every image of x_j within rc of x_i: the minimum image and, along the narrow axes, its
  /// neighbours ±1 (a box at least one cutoff wide needs no more), in a fixed order.
  template <class Boundary, class F>
  void narrow_images(const Boundary& b, const vec3& xi, const vec3& xj, double rc, F&& f) const {
    const vec3 L = b.length();
    const vec3 d = xi - xj;
    const int kz = narrow_[2] ? 1 : 0, ky = narrow_[1] ? 1 : 0, kx = narrow_[0] ? 1 : 0;
    const int sz0 = Boundary::periodic[2] ? nearest_image(d.z / L.z) : 0;
    const int sy0 = Boundary::periodic[1] ? nearest_image(d.y / L.y) : 0;
    for (int sz = sz0 - kz; sz <= sz0 + kz; ++sz)
      for (int sy = sy0 - ky; sy <= sy0 + ky; ++sy) {
        double dx = d.x;
        if constexpr (Boundary::tilted_images) dx -= sy * b.tilt_xy();
        const int sx0 = Boundary::periodic[0] ? nearest_image(dx / L.x) : 0;
        for (int sx = sx0 - kx; sx <= sx0 + kx; ++sx) {
          const pair_image s{static_cast<std::int8_t>(sx), static_cast<std::int8_t>(sy), static_cast<std::int8_t>(sz)};
          const vec3 r = xi - (xj + b.image_shift(s));
          if (norm2(r) < rc * rc) f(s);
        }
      }
  }

  /// std::lround(q) (halves away from zero) without the library call for |q| < 2.5, which is
  /// all that wrapped positions produce (|q| < 1, < 1.5 along x with the Lees–Edwards offset).
  static std::int8_t nearest_image(double q) noexcept {
    if (!(std::abs(q) < 2.5)) return static_cast<std::int8_t>(std::lround(q));
    return static_cast<std::int8_t>(int(q >= 0.5) + int(q >= 1.5) - int(q <= -0.5) - int(q <= -1.5));
  }
  bool wrap_cell(int a, int& c, int& s, bool periodic) const noexcept {
    s = 0;
    if (c < 0) {
      if (!periodic) return false;
      c += grid.n[a];
      s = -1;
    } else if (c >= grid.n[a]) {
      if (!periodic) return false;
      c -= grid.n[a];
      s = +1;
    }
    return true;
  }
  static void sort_range(std::uint32_t* partner_, pair_image* image_, std::size_t len) {
    // stable insertion sort by partner (a partner appears once, or once per image along a narrow
    // axis, in the order they were found); lists are short (~5–20)
    for (std::size_t k = 1; k < len; ++k) {
      const auto pj = partner_[k];
      const auto im = image_[k];
      std::size_t m = k;
      while (m > 0 && partner_[m - 1] > pj) {
        partner_[m] = partner_[m - 1];
        image_[m] = image_[m - 1];
        --m;
      }
      partner_[m] = pj;
      image_[m] = im;
    }
  }

  std::vector<std::vector<std::uint32_t>> thread_partner_;  // per-thread build buffers (reused)
  std::vector<std::vector<pair_image>> thread_image_;
  std::vector<vec3> x_build_;
  std::vector<vec3> bin_position_;  // with a window: where each particle is binned (its image inside)
  std::array<bool, 3> narrow_{};  // periodic axes narrower than 2 cutoffs (several images listed)
  bool any_narrow_ = false;
  vec3 inv_length_{};        // 1 / L per axis, at the last bin()
  bool reciprocal_ = false;  // the minimum image may use inv_length_ (bin())
  double time_build_ = 0;
  double cutoff_ = 0;
};

}  // namespace rheodem::neighbor
